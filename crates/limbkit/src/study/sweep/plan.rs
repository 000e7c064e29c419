//! `sweep plan`: the sweep file expanded into case study files and a manifest.
//!
//! Each case's study file is the base study (the default, or `base`) with `[set]`, the case's
//! axis values and its seed written at their dotted paths. Its **content hash** is the 64-bit
//! FNV-1a hash of that text (a fingerprint against stale or edited files, not a cryptographic
//! hash), and its **seed** is SplitMix64(master seed ⊕ FNV-1a of the axis values), so a case's
//! seed depends on what it is, not where it sits in the list. A case's result depends only on
//! its study text (hash) and seed; that is why N shards merged equal one run.
//!
//! Directory layout written by [`write_plan`]:
//! `manifest.json` ([`Manifest`]), `cases/<id>.toml` (a study file that re-runs the case with
//! `limbkit knee study` / `limbkit leg simulate`), `sweep.toml` (the sweep file as given);
//! `sweep run` adds `results/<id>.json`, `sweep merge` adds `merged/`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::case;
use super::spec::{ParetoSpec, SweepSpec, SweepStudy, load, samples, set_path};
use crate::error::InvalidInput;
use crate::report::output::{OutputSet, write_dir};
use crate::study::StudySource;
use crate::study::error::Error;

/// The manifest's format tag.
pub const FORMAT: &str = "limbkit-sweep/1";

/// FNV-1a, 64 bit.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// SplitMix64's output function (Steele, Lea & Flood 2014).
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// One planned case.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CaseEntry {
    /// `c000000`, … (also the file names).
    pub id: String,
    /// FNV-1a of the case's study text, 16 hex digits.
    pub hash: String,
    /// The case's seed.
    pub seed: u64,
    /// Axis values in axis order: a string as itself, anything else as TOML text.
    pub values: Vec<String>,
}

/// The manifest of a planned sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: String,
    /// The study.
    pub study: SweepStudy,
    /// Directory the case studies' file names are relative to (the sweep file's).
    pub base_dir: PathBuf,
    /// The axes' dotted paths.
    pub axes: Vec<String>,
    /// The metrics' dotted paths into the outcome JSON.
    pub metrics: Vec<String>,
    /// The front over cases.
    pub pareto: ParetoSpec,
    /// The cases.
    pub cases: Vec<CaseEntry>,
}

/// A planned sweep: the manifest and each case's study text.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The manifest.
    pub manifest: Manifest,
    /// Each case's study text, in case order.
    pub texts: Vec<String>,
    /// The sweep file's text.
    pub sweep_text: String,
}

/// Plans the sweep `src`, whose files (`base`, files the studies name) are relative to
/// `base_dir`; every case study is parsed and checked.
///
/// # Errors
/// Parse errors of the sweep file or the base study, [`Error::Invalid`] for a bad axis, metric
/// or pareto name, or the first case study the study refuses (naming the case).
pub fn plan(src: &StudySource, base_dir: &Path) -> Result<Plan, Error> {
    let spec: SweepSpec = load(src)?;
    let base_text = match &spec.base {
        Some(b) => String::from_utf8(case::read_named(base_dir, "base", b)?)
            .map_err(|_| InvalidInput::new("base", b, "is not UTF-8 text"))?,
        None => spec.study.default_text().to_string(),
    };
    let mut base: toml::Table = toml::from_str(&base_text).map_err(|e| {
        InvalidInput::new(
            "base",
            spec.base.as_deref().unwrap_or("default"),
            e.to_string(),
        )
    })?;
    for (k, v) in &spec.set {
        set_path(&mut base, k, v.clone())?;
    }
    let metrics = if spec.output.metrics.is_empty() {
        spec.study.default_metrics()
    } else {
        spec.output.metrics.clone()
    };
    for name in spec.pareto.minimize.iter().chain(&spec.pareto.maximize) {
        if !metrics.contains(name) {
            return Err(
                InvalidInput::new("pareto", name, "must be one of [output] metrics").into(),
            );
        }
    }
    let rows = samples(&spec)?;
    let mut cases = Vec::with_capacity(rows.len());
    let mut texts = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let id = format!("c{i:06}");
        let mut doc = base.clone();
        let mut values = Vec::with_capacity(row.len());
        for (axis, v) in spec.axis.iter().zip(row) {
            set_path(&mut doc, &axis.field, v.clone())?;
            values.push(match v {
                toml::Value::String(s) => s.clone(),
                v => v.to_string(),
            });
        }
        let seed = splitmix64(spec.seed ^ fnv1a(values.join("\u{1f}").as_bytes()));
        for f in spec.study.seed_fields() {
            set_path(&mut doc, f, toml::Value::Integer((seed >> 1) as i64))?;
        }
        let body = toml::to_string(&doc).map_err(|e| Error::Internal(format!("case {id}: {e}")))?;
        let hash = format!("{:016x}", fnv1a(body.as_bytes()));
        case::check(
            spec.study,
            &StudySource::new(format!("case {id}"), body.clone()),
        )?;
        texts.push(body);
        cases.push(CaseEntry {
            id,
            hash,
            seed: seed >> 1,
            values,
        });
    }
    Ok(Plan {
        manifest: Manifest {
            format: FORMAT.to_string(),
            study: spec.study,
            base_dir: base_dir.to_path_buf(),
            axes: spec.axis.iter().map(|a| a.field.clone()).collect(),
            metrics,
            pareto: spec.pareto,
            cases,
        },
        texts,
        sweep_text: src.text.clone(),
    })
}

/// Writes a plan into `dir` (atomically, through a staging directory; a non-empty `dir` only
/// with `force`).
///
/// # Errors
/// [`Error::Output`] when the directory cannot be written or is not empty.
pub fn write_plan(dir: &Path, plan: &Plan, force: bool) -> Result<(), Error> {
    let mut set = OutputSet::new();
    let manifest = serde_json::to_string_pretty(&plan.manifest)
        .map_err(|e| Error::Internal(format!("manifest: {e}")))?;
    set.add("manifest.json", manifest + "\n")?;
    set.add("sweep.toml", plan.sweep_text.clone())?;
    for (c, t) in plan.manifest.cases.iter().zip(&plan.texts) {
        let header = format!(
            "# limbkit sweep case {} (hash {}, seed {}): {}\n",
            c.id,
            c.hash,
            c.seed,
            plan.manifest
                .axes
                .iter()
                .zip(&c.values)
                .map(|(a, v)| format!("{a} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        set.add(format!("cases/{}.toml", c.id), header + t)?;
    }
    write_dir(dir, &set, force)?;
    Ok(())
}

/// Reads `dir/manifest.json`.
///
/// # Errors
/// [`Error::Invalid`] when it is missing, unreadable or not a limbkit sweep manifest.
pub fn read_manifest(dir: &Path) -> Result<Manifest, Error> {
    let p = dir.join("manifest.json");
    let text = std::fs::read_to_string(&p).map_err(|e| {
        InvalidInput::new(
            "DIR",
            p.display(),
            format!("has no readable manifest ({e}); run `limbkit sweep plan` first"),
        )
    })?;
    let m: Manifest = serde_json::from_str(&text).map_err(|e| {
        InvalidInput::new("DIR", p.display(), format!("is not a sweep manifest: {e}"))
    })?;
    if m.format != FORMAT {
        return Err(
            InvalidInput::new("manifest.format", &m.format, format!("expected {FORMAT}")).into(),
        );
    }
    Ok(m)
}

/// A case's study text from `dir/cases/<id>.toml`, checked against its manifest hash.
///
/// # Errors
/// [`Error::Invalid`] when the file is missing or its content hash differs from the manifest's.
pub fn read_case(dir: &Path, c: &CaseEntry) -> Result<String, Error> {
    let p = dir.join("cases").join(format!("{}.toml", c.id));
    let text = std::fs::read_to_string(&p)
        .map_err(|e| InvalidInput::new("case", p.display(), format!("cannot be read: {e}")))?;
    let body = text.split_once('\n').map_or("", |(_, b)| b).to_string();
    let hash = format!("{:016x}", fnv1a(body.as_bytes()));
    if hash != c.hash {
        return Err(InvalidInput::new(
            "case",
            p.display(),
            format!(
                "content hash {hash} differs from the manifest's {} (edited after planning?)",
                c.hash
            ),
        )
        .into());
    }
    Ok(body)
}
