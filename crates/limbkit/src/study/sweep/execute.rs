//! `sweep run`: one shard's share of the cases, each result written atomically, done cases
//! skipped.
//!
//! Shard I of N (0 ≤ I < N) owns the cases whose index k has k mod N = I, so two shards never
//! own the same case. A case's result goes to `results/<id>.json.tmp-<pid>-<I>` and is then
//! renamed to `results/<id>.json` (a rename within one directory is atomic on POSIX file
//! systems, so a reader sees either no file or the whole file). A killed shard leaves at most
//! temporary files, which are ignored and removed when the shard runs again; a case whose
//! result file exists with the manifest's hash is skipped. Even if the same shard were started
//! twice at once, both would write the same bytes (a case's result is a function of its study
//! text and seed) and the last rename wins.

use std::path::Path;
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::case;
use super::plan::{CaseEntry, Manifest, read_case, read_manifest};
use crate::error::InvalidInput;
use crate::progress::Progress;
use crate::report::output::OutputError;
use crate::study::StudySource;
use crate::study::error::Error;

/// The largest shard count.
pub const MAX_SHARDS: usize = 100_000;

/// Shard I of N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index I < N.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl Shard {
    /// The whole sweep (0/1).
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// [`Error::Invalid`] unless 1 ≤ count ≤ [`MAX_SHARDS`] and index < count.
    pub fn new(index: usize, count: usize) -> Result<Self, Error> {
        if !(1..=MAX_SHARDS).contains(&count) || index >= count {
            return Err(InvalidInput::new(
                "shard",
                format!("{index}/{count}"),
                format!("give I/N with 0 <= I < N <= {MAX_SHARDS}"),
            )
            .into());
        }
        Ok(Self { index, count })
    }

    /// The shard from Slurm's job-array variables (`SLURM_ARRAY_TASK_ID` of
    /// `SLURM_ARRAY_TASK_COUNT`, the array written by `sweep slurm` counting from 0), read
    /// through `var`; `None` when they are not set.
    ///
    /// # Errors
    /// [`Error::Invalid`] when they are set but not numbers or out of range.
    pub fn from_env(var: impl Fn(&str) -> Option<String>) -> Result<Option<Self>, Error> {
        let (Some(id), Some(n)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let parse = |k: &str, v: &str| {
            v.trim()
                .parse::<usize>()
                .map_err(|_| Error::from(InvalidInput::new(k, v, "must be a whole number")))
        };
        Ok(Some(Self::new(
            parse("SLURM_ARRAY_TASK_ID", &id)?,
            parse("SLURM_ARRAY_TASK_COUNT", &n)?,
        )?))
    }

    /// `true` when case `k` belongs to this shard.
    pub fn owns(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = Error;
    /// `I/N`, e.g. `0/3`.
    fn from_str(s: &str) -> Result<Self, Error> {
        let bad = || {
            Error::from(InvalidInput::new(
                "--shard",
                s,
                "give I/N, e.g. 0/3 (0 <= I < N)",
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        Self::new(
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        )
    }
}

/// A case's stored result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The case id.
    pub id: String,
    /// The case's content hash when it ran.
    pub hash: String,
    /// The case's seed.
    pub seed: u64,
    /// `ok` or `failed`.
    pub status: String,
    /// Why it failed (the study's error message).
    pub error: Option<String>,
    /// One value per manifest metric (`null` when absent from the outcome).
    pub metrics: Vec<Option<f64>>,
    /// Wall time of the case (s); not part of the merged table.
    pub elapsed_s: f64,
}

/// What one shard did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunReport {
    /// Shard index.
    pub shard: usize,
    /// Shard count.
    pub shards: usize,
    /// Cases the shard owns.
    pub assigned: usize,
    /// Already done before this run.
    pub skipped: usize,
    /// Run now and succeeded.
    pub ok: usize,
    /// Run now and failed (recorded as failed results).
    pub failed: usize,
    /// Stale temporary files removed.
    pub stale_removed: usize,
    /// `true` when the cancel flag stopped the shard early.
    pub cancelled: bool,
    /// Wall time (s).
    pub elapsed_s: f64,
}

fn io(path: &Path, e: std::io::Error) -> Error {
    OutputError::Io {
        path: path.to_path_buf(),
        source: e,
    }
    .into()
}

/// Reads `results/<id>.json` if it exists and belongs to this case (same hash).
pub fn done(dir: &Path, c: &CaseEntry) -> Option<CaseResult> {
    let p = dir.join("results").join(format!("{}.json", c.id));
    let r: CaseResult = serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()?;
    (r.hash == c.hash && r.id == c.id).then_some(r)
}

/// Runs one case and returns its result (a failure is a result, not an error).
pub fn run_case(m: &Manifest, study_text: &str, c: &CaseEntry) -> CaseResult {
    let t0 = Instant::now();
    let src = StudySource::new(format!("case {}", c.id), study_text);
    let (status, error, metrics) = match case::run(m.study, &src, &m.base_dir) {
        Ok(case::CaseRun {
            failure: Some(why), ..
        }) => ("failed", Some(why), vec![None; m.metrics.len()]),
        Ok(case::CaseRun { json: v, .. }) => (
            "ok",
            None,
            m.metrics.iter().map(|p| case::metric(&v, p)).collect(),
        ),
        Err(e) => ("failed", Some(e.to_string()), vec![None; m.metrics.len()]),
    };
    CaseResult {
        id: c.id.clone(),
        hash: c.hash.clone(),
        seed: c.seed,
        status: status.to_string(),
        error,
        metrics,
        elapsed_s: t0.elapsed().as_secs_f64(),
    }
}

fn write_atomic(dir: &Path, shard: Shard, r: &CaseResult) -> Result<(), Error> {
    let results = dir.join("results");
    let fin = results.join(format!("{}.json", r.id));
    let tmp = results.join(format!(
        "{}.json.tmp-{}-{}",
        r.id,
        std::process::id(),
        shard.index
    ));
    let text = serde_json::to_string_pretty(r).map_err(|e| Error::Internal(e.to_string()))? + "\n";
    std::fs::write(&tmp, text).map_err(|e| io(&tmp, e))?;
    std::fs::rename(&tmp, &fin).map_err(|e| io(&fin, e))
}

/// Removes temporary result files of this shard's cases left by a killed run.
fn remove_stale(dir: &Path, m: &Manifest, shard: Shard) -> usize {
    let Ok(rd) = std::fs::read_dir(dir.join("results")) else {
        return 0;
    };
    let mut n = 0;
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some((id, _)) = name.split_once(".json.tmp-") else {
            continue;
        };
        let owned = id
            .strip_prefix('c')
            .and_then(|k| k.parse::<usize>().ok())
            .is_some_and(|k| k < m.cases.len() && shard.owns(k));
        if owned && std::fs::remove_file(e.path()).is_ok() {
            n += 1;
        }
    }
    n
}

/// Runs shard `shard` of the sweep in `dir` (cases in parallel with rayon), skipping done
/// cases; stops between cases when `cancel` is raised.
///
/// # Errors
/// [`Error::Invalid`] for a missing or foreign manifest or an edited case file;
/// [`Error::Output`] when a result cannot be written.
pub fn run(
    dir: &Path,
    shard: Shard,
    cancel: Option<&AtomicBool>,
    progress: &dyn Progress,
) -> Result<RunReport, Error> {
    let t0 = Instant::now();
    let m = read_manifest(dir)?;
    let results = dir.join("results");
    std::fs::create_dir_all(&results).map_err(|e| io(&results, e))?;
    let stale_removed = remove_stale(dir, &m, shard);
    let owned: Vec<&CaseEntry> = m
        .cases
        .iter()
        .enumerate()
        .filter(|(k, _)| shard.owns(*k))
        .map(|(_, c)| c)
        .collect();
    let todo: Vec<&CaseEntry> = owned
        .iter()
        .copied()
        .filter(|c| done(dir, c).is_none())
        .collect();
    let texts: Vec<String> = todo
        .iter()
        .map(|c| read_case(dir, c))
        .collect::<Result<_, _>>()?;
    progress.start("sweep cases", todo.len() as u64);
    let outcomes: Vec<Option<Result<bool, Error>>> = todo
        .par_iter()
        .zip(&texts)
        .map(|(c, t)| {
            if cancel.is_some_and(|f| f.load(Ordering::Relaxed)) {
                return None;
            }
            let r = run_case(&m, t, c);
            let ok = r.status == "ok";
            let w = write_atomic(dir, shard, &r).map(|()| ok);
            progress.inc(1);
            Some(w)
        })
        .collect();
    progress.finish();
    let (mut ok, mut failed, mut cancelled) = (0, 0, false);
    for o in outcomes {
        match o {
            None => cancelled = true,
            Some(r) => {
                if r? {
                    ok += 1
                } else {
                    failed += 1
                }
            }
        }
    }
    Ok(RunReport {
        shard: shard.index,
        shards: shard.count,
        assigned: owned.len(),
        skipped: owned.len() - todo.len(),
        ok,
        failed,
        stale_removed,
        cancelled,
        elapsed_s: t0.elapsed().as_secs_f64(),
    })
}
