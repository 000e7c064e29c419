//! `limbkit sweep` end to end (issue 17): merging 2 or 3 shards (by `--shard` and by Slurm's
//! array variables) gives the unsharded table byte for byte; a shard killed mid-way and run
//! again completes without duplicates; a knee case's study file re-runs to the same metrics;
//! the Slurm scripts name the array and the afterok merge. Cases are kept cheap (coarse leg
//! simulation, tiny knee swarms) so the file runs in seconds.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{json, limbkit, stderr, tmp};

/// Six leg cases: three infills × two motors, 2 RK4 substeps per 1 ms sample (~0.05 s a case).
const LEG_SWEEP: &str = r#"study = "leg"
seed = 17
[set]
"simulation.substeps" = 2
[[axis]]
field = "design.infill"
values = [[50, 50], [70, 70], [90, 90]]
[[axis]]
field = "motor.preset"
values = ["ege_kucuk_2023", "maxon_ec45flat_70w_24v"]
[output]
metrics = ["total_energy_j", "total_avg_power_w", "battery_design.with_regeneration.steps"]
[pareto]
minimize = ["total_energy_j"]
maximize = ["battery_design.with_regeneration.steps"]
"#;

fn plan(area: &str, tag: &str, sweep: &str) -> std::path::PathBuf {
    let root = tmp(area, tag);
    std::fs::create_dir_all(&root).unwrap();
    std::fs::write(root.join("sweep.toml"), sweep).unwrap();
    let dir = root.join("dir");
    let o = limbkit(&[
        "sweep",
        "plan",
        root.join("sweep.toml").to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    dir
}

fn run(dir: &Path, shard: Option<&str>, env: &[(&str, &str)]) -> serde_json::Value {
    let mut args = vec![
        "-q",
        "sweep",
        "run",
        dir.to_str().unwrap(),
        "--format",
        "json",
    ];
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    let o = Command::new(env!("CARGO_BIN_EXE_limbkit"))
        .args(&args)
        .env_remove("SLURM_ARRAY_TASK_ID")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .envs(env.iter().copied())
        .output()
        .unwrap();
    json(&o)
}

fn merge(dir: &Path) -> serde_json::Value {
    json(&limbkit(&[
        "sweep",
        "merge",
        dir.to_str().unwrap(),
        "--format",
        "json",
    ]))
}

fn table(dir: &Path) -> [Vec<u8>; 3] {
    ["cases.csv", "cases.parquet", "pareto.csv"]
        .map(|f| std::fs::read(dir.join("merged").join(f)).unwrap())
}

#[test]
fn merged_shards_equal_one_run_byte_for_byte() {
    let one = plan("sweep", "one", LEG_SWEEP);
    let r = run(&one, None, &[]);
    assert_eq!(
        (r["assigned"].as_u64(), r["ok"].as_u64()),
        (Some(6), Some(6))
    );
    let m = merge(&one);
    assert_eq!(m["ok"], 6);
    assert!(m["missing"].as_array().unwrap().is_empty());
    let reference = table(&one);

    // Two shards by flag.
    let two = plan("sweep", "two", LEG_SWEEP);
    let a = run(&two, Some("0/2"), &[]);
    let b = run(&two, Some("1/2"), &[]);
    assert_eq!(
        (a["assigned"].as_u64(), b["assigned"].as_u64()),
        (Some(3), Some(3))
    );
    merge(&two);
    assert_eq!(table(&two), reference, "2 shards");

    // Three shards from Slurm's job-array variables.
    let three = plan("sweep", "three", LEG_SWEEP);
    for i in ["0", "1", "2"] {
        let r = run(
            &three,
            None,
            &[("SLURM_ARRAY_TASK_ID", i), ("SLURM_ARRAY_TASK_COUNT", "3")],
        );
        assert_eq!(r["shards"], 3);
        assert_eq!(r["assigned"], 2);
    }
    merge(&three);
    assert_eq!(table(&three), reference, "3 shards");

    // The front, recomputed here: minimise energy, maximise steps; row 1 of the CSV is the
    // header. A case is on the front when no other case is at least as good in both and
    // better in one.
    let csv = String::from_utf8(reference[0].clone()).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplitn(8, ',').collect())
        .collect();
    let pts: Vec<(f64, f64, bool)> = rows
        .iter()
        .map(|r| (r[4].parse().unwrap(), r[2].parse().unwrap(), r[1] == "1"))
        .collect();
    for (i, p) in pts.iter().enumerate() {
        let dominated = pts
            .iter()
            .enumerate()
            .any(|(j, q)| j != i && q.0 <= p.0 && q.1 >= p.1 && (q.0 < p.0 || q.1 > p.1));
        assert_eq!(p.2, !dominated, "case {i}: {p:?}");
    }
    assert!(pts.iter().any(|p| p.2));
}

#[test]
fn a_killed_shard_resumes_without_duplicates() {
    let sweep = LEG_SWEEP.replace(
        r#""simulation.substeps" = 2"#,
        r#""simulation.substeps" = 20"#,
    );
    let dir = plan("sweep", "kill", &sweep);
    let mut child = Command::new(env!("CARGO_BIN_EXE_limbkit"))
        .args(["-q", "sweep", "run", dir.to_str().unwrap()])
        .env("RAYON_NUM_THREADS", "1")
        .env_remove("SLURM_ARRAY_TASK_ID")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let results = dir.join("results");
    let count = |ext: &str| {
        std::fs::read_dir(&results)
            .map(|d| {
                d.flatten()
                    .filter(|e| e.file_name().to_string_lossy().ends_with(ext))
                    .count()
            })
            .unwrap_or(0)
    };
    let t0 = Instant::now();
    while count(".json") == 0 && t0.elapsed() < Duration::from_secs(120) {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = count(".json");
    assert!(
        (1..6).contains(&before),
        "killed after {before} of 6 cases (expected mid-way)"
    );
    // What the killed shard left is whole: every result file parses.
    for e in std::fs::read_dir(&results).unwrap().flatten() {
        if e.file_name().to_string_lossy().ends_with(".json") {
            let v: serde_json::Value =
                serde_json::from_slice(&std::fs::read(e.path()).unwrap()).unwrap();
            assert_eq!(v["status"], "ok");
        }
    }
    let r = run(&dir, None, &[]);
    assert_eq!(r["skipped"].as_u64(), Some(before as u64));
    assert_eq!(r["ok"].as_u64(), Some(6 - before as u64));
    assert_eq!(count(".json"), 6, "one result per case");
    assert_eq!(count(""), 6, "no temporary files left");
    // A third run has nothing to do.
    let again = run(&dir, None, &[]);
    assert_eq!(
        (again["skipped"].as_u64(), again["ok"].as_u64()),
        (Some(6), Some(0))
    );
    let m = merge(&dir);
    assert_eq!(m["ok"], 6);
    let csv = std::fs::read_to_string(dir.join("merged/cases.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7, "header + one row per case");
}

#[test]
fn missing_and_failed_cases_are_named_and_slurm_scripts_chain_the_merge() {
    // Infill 51 % is not a row of the mass table: that case fails at run time with the study's
    // message; shard 1/2 never runs, so its cases are missing.
    let sweep = LEG_SWEEP.replace(
        "[[50, 50], [70, 70], [90, 90]]",
        "[[51, 51], [70, 70], [90, 90]]",
    );
    let dir = plan("sweep", "fail", &sweep);
    run(&dir, Some("0/2"), &[]);
    let m = merge(&dir);
    assert_eq!(
        m["missing"],
        serde_json::json!(["c000001", "c000003", "c000005"])
    );
    let failed = m["failed"].as_array().unwrap();
    assert_eq!(failed.len(), 1, "{m}");
    assert_eq!(failed[0]["id"], "c000000");
    assert!(failed[0]["error"].as_str().unwrap().contains("51"), "{m}");
    let report = std::fs::read_to_string(dir.join("merged/report.html")).unwrap();
    assert!(report.contains("c000000") && report.contains("c000003"));

    let o = limbkit(&[
        "sweep",
        "slurm",
        dir.to_str().unwrap(),
        "--array",
        "3",
        "--cpus",
        "2",
        "--time",
        "10",
        "--partition",
        "short",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = |f: &str| std::fs::read_to_string(dir.join("slurm").join(f)).unwrap();
    let run_script = s("run.sbatch");
    assert!(run_script.contains("#SBATCH --array=0-2"));
    assert!(run_script.contains("#SBATCH --cpus-per-task=2"));
    assert!(run_script.contains("#SBATCH --partition=short"));
    assert!(run_script.contains("sweep run"));
    assert!(s("merge.sbatch").contains("sweep merge"));
    assert!(s("submit.sh").contains("--dependency=afterok:"));
    let too_many = limbkit(&["sweep", "slurm", dir.to_str().unwrap(), "--array", "7"]);
    assert_eq!(too_many.status.code(), Some(2), "{}", stderr(&too_many));
    let bad = limbkit(&["sweep", "run", dir.to_str().unwrap(), "--shard", "2/2"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn a_knee_case_study_file_reruns_to_the_same_metrics() {
    let sweep = r#"study = "knee"
seed = 3
[set]
"fourbar.pso.particles" = 8
"fourbar.pso.generations" = 4
"fourbar.pso.repeats" = 1
"fourbar.drive_pso.particles" = 4
"fourbar.drive_pso.generations" = 2
"fourbar.drive_pso.repeats" = 1
[[axis]]
field = "demand.body_mass"
range = ["80 kg", "100 kg"]
[sampling]
kind = "lhs"
n = 2
[output]
metrics = ["drive.energy.battery_with_regen_j", "synthesis.best_objective"]
"#;
    let dir = plan("sweep", "knee", sweep);
    run(&dir, None, &[]);
    let m = merge(&dir);
    assert_eq!(m["cases"], 2);
    let csv = std::fs::read_to_string(dir.join("merged/cases.csv")).unwrap();
    let row: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    let mass = row[4];
    assert!(
        mass.ends_with(" kg") && mass != "80 kg",
        "an LHS sample inside the range: {mass}"
    );
    let o = limbkit(&[
        "knee",
        "study",
        dir.join("cases/c000001.toml").to_str().unwrap(),
        "--format",
        "json",
    ]);
    let v = json(&o);
    let energy = v["drive"]["energy"]["battery_with_regen_j"].as_f64();
    assert_eq!(energy.map(|e| format!("{e}")), Some(row[5].to_string()));
}

#[test]
fn a_diverged_leg_case_is_failed_with_the_reason() {
    // kp = 1e7 V/rad makes the discrete loop unstable: the simulation stops (energy null).
    let sweep = LEG_SWEEP
        .replace(
            "[[50, 50], [70, 70], [90, 90]]",
            "[[60, 60]]\n[[axis]]\nfield = \"controller.kp\"\nvalues = [400, 1e7]",
        )
        .replace(
            "values = [\"ege_kucuk_2023\", \"maxon_ec45flat_70w_24v\"]",
            "values = [\"ege_kucuk_2023\"]",
        );
    let dir = plan("sweep", "diverged", &sweep);
    let r = run(&dir, None, &[]);
    assert_eq!(r["ok"], 1, "{r}");
    assert_eq!(r["failed"], 1, "{r}");
    let m = merge(&dir);
    let failed = m["failed"].as_array().unwrap();
    assert_eq!(failed.len(), 1, "{m}");
    assert_eq!(failed[0]["id"], "c000001");
    let why = failed[0]["error"].as_str().unwrap();
    assert!(
        why.contains("the simulation diverged at t = ") && why.contains("on joint"),
        "{why}"
    );
}
