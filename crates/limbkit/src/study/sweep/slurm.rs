//! `sweep slurm`: the `sbatch` scripts of a Slurm job array that runs a planned sweep, and of
//! the merge job that waits for it (`--dependency=afterok:<array job>`).
//!
//! Written into `DIR/slurm/`: `run.sbatch` (array `0-(N−1)`; each task runs
//! `limbkit sweep run DIR`, which reads its shard from `SLURM_ARRAY_TASK_ID` of
//! `SLURM_ARRAY_TASK_COUNT`), `merge.sbatch` (`limbkit sweep merge DIR`), and `submit.sh`,
//! which submits the array with `sbatch --parsable`, then the merge job depending on it, and
//! prints both job ids. Task logs go to `DIR/slurm/logs/`.

use std::path::Path;

use crate::error::InvalidInput;
use crate::report::output::OutputError;
use crate::study::error::Error;

use super::execute::MAX_SHARDS;
use super::plan::read_manifest;

/// What the job array asks Slurm for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmOptions {
    /// Array tasks N (shards), 1..=[`MAX_SHARDS`].
    pub array: usize,
    /// `--partition`, if any.
    pub partition: Option<String>,
    /// `--time` per task (Slurm's format, `HH:MM:SS` or minutes), if any.
    pub time: Option<String>,
    /// `--cpus-per-task` (the cases of a task run in parallel on these).
    pub cpus: usize,
    /// The `limbkit` program the tasks run (an absolute path on the cluster's file system).
    pub program: String,
}

fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn safe(field: &str, v: &str) -> Result<(), Error> {
    if v.is_empty()
        || v.chars()
            .any(|c| !(c.is_ascii_alphanumeric() || "-_:.,".contains(c)))
    {
        return Err(InvalidInput::new(field, v, "letters, digits and - _ : . , only").into());
    }
    Ok(())
}

/// The three scripts for the sweep in `dir` (`dir` as the tasks will see it), in order
/// `run.sbatch`, `merge.sbatch`, `submit.sh`.
///
/// # Errors
/// [`Error::Invalid`] for an array size out of range or more tasks than cases, zero CPUs, or a
/// partition/time with characters Slurm does not use.
pub fn scripts(dir: &Path, o: &SlurmOptions) -> Result<[String; 3], Error> {
    let m = read_manifest(dir)?;
    if !(1..=MAX_SHARDS).contains(&o.array) || o.array > m.cases.len().max(1) {
        return Err(InvalidInput::new(
            "--array",
            o.array,
            format!(
                "give 1 to {} tasks (the sweep has {} cases)",
                m.cases.len().min(MAX_SHARDS),
                m.cases.len()
            ),
        )
        .into());
    }
    if !(1..=4096).contains(&o.cpus) {
        return Err(InvalidInput::new("--cpus", o.cpus, "give 1 to 4096").into());
    }
    let mut head = String::new();
    if let Some(p) = &o.partition {
        safe("--partition", p)?;
        head += &format!("#SBATCH --partition={p}\n");
    }
    if let Some(t) = &o.time {
        safe("--time", t)?;
        head += &format!("#SBATCH --time={t}\n");
    }
    let d = dir.display().to_string();
    let (qd, qp) = (quote(&d), quote(&o.program));
    let logs = dir.join("slurm").join("logs").display().to_string();
    let run = format!(
        "#!/bin/bash\n# limbkit sweep: {n} cases of the {study} study in {d}, as a job array of {a} tasks.\n\
         #SBATCH --job-name=limbkit-sweep\n#SBATCH --array=0-{last}\n#SBATCH --cpus-per-task={c}\n{head}\
         #SBATCH --output={logs}/run-%A_%a.out\n\
         # Each task runs its shard SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT (case k goes to task k mod {a}).\n\
         export RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-{c}}}\"\n\
         exec {qp} sweep run {qd}\n",
        n = m.cases.len(),
        study = m.study.name(),
        a = o.array,
        last = o.array - 1,
        c = o.cpus,
    );
    let merge = format!(
        "#!/bin/bash\n# limbkit sweep: merge the results in {d} once every array task has succeeded.\n\
         #SBATCH --job-name=limbkit-merge\n#SBATCH --cpus-per-task=1\n{head}\
         #SBATCH --output={logs}/merge-%j.out\n\
         exec {qp} sweep merge {qd}\n"
    );
    let sl = dir.join("slurm");
    let (qr, qm) = (
        quote(&sl.join("run.sbatch").display().to_string()),
        quote(&sl.join("merge.sbatch").display().to_string()),
    );
    let submit = format!(
        "#!/bin/bash\n# Submits the array, then the merge job that runs after every task succeeded.\nset -euo pipefail\n\
         mkdir -p {ql}\n\
         array=$(sbatch --parsable {qr})\narray=${{array%%;*}}\n\
         merge=$(sbatch --parsable --dependency=afterok:\"$array\" {qm})\n\
         echo \"array $array merge ${{merge%%;*}}\"\n",
        ql = quote(&logs)
    );
    Ok([run, merge, submit])
}

/// Writes the scripts of [`scripts`] into `dir/slurm/` (replacing earlier ones) and creates
/// `dir/slurm/logs/`.
///
/// # Errors
/// As [`scripts`], and [`Error::Output`] when they cannot be written.
pub fn write_scripts(dir: &Path, o: &SlurmOptions) -> Result<(), Error> {
    let s = scripts(dir, o)?;
    let sl = dir.join("slurm");
    let logs = sl.join("logs");
    let io = |p: &Path, e| {
        Error::from(OutputError::Io {
            path: p.to_path_buf(),
            source: e,
        })
    };
    std::fs::create_dir_all(&logs).map_err(|e| io(&logs, e))?;
    for (name, text) in ["run.sbatch", "merge.sbatch", "submit.sh"].iter().zip(s) {
        let p = sl.join(name);
        std::fs::write(&p, text).map_err(|e| io(&p, e))?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755))
                .map_err(|e| io(&p, e))?;
        }
    }
    Ok(())
}
