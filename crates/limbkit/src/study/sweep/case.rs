//! Running one sweep case: its study file through the knee or leg study, and the metrics
//! picked from the outcome's JSON by dotted path.
//!
//! Files a case's study names (`[gait] file`, `[motor] file`, the leg's model and tables) are
//! read relative to the sweep's base directory (the sweep file's), with the study's size caps.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::Value;

use super::spec::SweepStudy;
use crate::error::InvalidInput;
use crate::progress::NoProgress;
use crate::study::error::Error;
use crate::study::{StudySource, knee, leg};

/// Reads a file a case's study names, relative to `base` (capped at `limits::MAX_FILE_BYTES`).
///
/// # Errors
/// [`Error::Invalid`] naming the study key when the file cannot be read or is too large.
pub fn read_named(base: &Path, key: &str, name: &str) -> Result<Vec<u8>, Error> {
    let p = base.join(name);
    let meta = std::fs::metadata(&p)
        .map_err(|e| InvalidInput::new(key, p.display(), format!("cannot be read: {e}")))?;
    if meta.len() > crate::limits::MAX_FILE_BYTES {
        return Err(
            InvalidInput::new(key, p.display(), "is larger than the file size limit").into(),
        );
    }
    std::fs::read(&p)
        .map_err(|e| InvalidInput::new(key, p.display(), format!("cannot be read: {e}")).into())
}

/// Parses and checks a case study without running it (the plan does this for every case).
///
/// # Errors
/// The study's own parse and check errors.
pub fn check(study: SweepStudy, src: &StudySource) -> Result<(), Error> {
    match study {
        SweepStudy::Knee => knee::load(src)?.check(),
        SweepStudy::Leg => leg::load(src).map(|_| ()),
    }
}

/// A case that ran: its outcome as JSON (what `--format json` prints) and, when the study ran
/// but its result is not usable (a leg simulation that diverged), why the case failed.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRun {
    /// The outcome's JSON.
    pub json: Value,
    /// Why the case failed although the study returned (`None`: the case is `ok`).
    pub failure: Option<String>,
}

/// Runs a case study and returns its outcome ([`CaseRun`]).
///
/// # Errors
/// Whatever the study returns (bad values, a design that cannot be built).
pub fn run(study: SweepStudy, src: &StudySource, base: &Path) -> Result<CaseRun, Error> {
    let json = |v: Result<Value, serde_json::Error>| {
        v.map_err(|e| Error::Internal(format!("serialising the outcome: {e}")))
    };
    match study {
        SweepStudy::Knee => {
            let s = knee::load(src)?;
            let g = &s.gait;
            let read = |key: &str, f: Option<&String>| -> Result<Option<Vec<u8>>, Error> {
                f.map(|f| read_named(base, &format!("gait.{key}"), f))
                    .transpose()
            };
            let file = read("file", g.file.as_ref())?;
            let moment = read("moment_file", g.moment_file.as_ref())?;
            let force = read("force_file", g.force_file.as_ref())?;
            let mut s = s.clone();
            if let Some(f) = s.motor.file.clone() {
                let bytes = read_named(base, "motor.file", &f)?;
                let text = String::from_utf8(bytes)
                    .map_err(|_| InvalidInput::new("motor.file", &f, "is not UTF-8 text"))?;
                s.motor
                    .attach_file(&text, &base.join(&f).display().to_string())?;
            }
            let bytes = knee::GaitBytes {
                file: file.as_deref(),
                moment_file: moment.as_deref(),
                force_file: force.as_deref(),
            };
            let out = knee::run(&s, bytes, &NoProgress)?;
            Ok(CaseRun {
                json: json(serde_json::to_value(&out))?,
                failure: None,
            })
        }
        SweepStudy::Leg => {
            let s = leg::load(src)?;
            let mut files = BTreeMap::new();
            for f in s.files() {
                let bytes = read_named(base, &f, &f)?;
                let text = String::from_utf8(bytes)
                    .map_err(|_| InvalidInput::new(f.as_str(), &f, "is not UTF-8 text"))?;
                files.insert(f, text);
            }
            let case = s.prepare(&files)?;
            let design = case.design_with(None)?;
            let sim = case.simulate(&design, case.mode, false)?;
            // A diverged simulation has no energy: the case failed, with the study's reason.
            let failure = sim.outcome.divergence.as_ref().map(|d| {
                format!(
                    "the simulation diverged at t = {:.4} s on joint {}: {}",
                    d.t_s,
                    d.joint + 1,
                    d.reason
                )
            });
            Ok(CaseRun {
                json: json(serde_json::to_value(&sim))?,
                failure,
            })
        }
    }
}

/// The value at dotted `path` of `v` (numeric segments index arrays): a number, `1`/`0` for a
/// boolean, `None` when absent or null or not a number.
pub fn metric(v: &Value, path: &str) -> Option<f64> {
    let mut cur = v;
    for seg in path.split('.') {
        cur = match cur {
            Value::Object(m) => m.get(seg)?,
            Value::Array(a) => a.get(seg.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    match cur {
        Value::Number(n) => n.as_f64().filter(|x| x.is_finite()),
        Value::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
        _ => None,
    }
}
