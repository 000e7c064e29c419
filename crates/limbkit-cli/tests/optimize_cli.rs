//! End-to-end tests of `limbkit optimize bench`.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::{json, limbkit, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("opt", tag)
}

#[test]
fn help_lists_optimize_bench() {
    let o = limbkit(&["--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("optimize"));
    let o = limbkit(&["optimize", "bench", "--help"]);
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    for flag in [
        "--function",
        "--problem",
        "--dim",
        "--particles",
        "--generations",
        "--seeds",
        "--variant",
        "--shift",
        "--format",
        "--out",
    ] {
        assert!(s.contains(flag), "{flag}");
    }
}

#[test]
fn function_bench_json_has_per_seed_runs_and_statistics() {
    let v = json(&limbkit(&[
        "optimize",
        "bench",
        "--function",
        "rastrigin",
        "--dim",
        "4",
        "--particles",
        "12",
        "--generations",
        "30",
        "--seeds",
        "3",
        "--shift",
        "--format",
        "json",
    ]));
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    for (k, r) in runs.iter().enumerate() {
        assert_eq!(r["seed"], k as u64);
        assert!(r["best_value"].as_f64().unwrap() >= 0.0);
        assert_eq!(r["best_x"].as_array().unwrap().len(), 4);
        assert_eq!(r["feasible"], true);
        assert_eq!(r["evaluations"], 12 * 31);
    }
    for k in [
        "median_best",
        "time_per_run_ms",
        "success_rate",
        "evaluations_per_run",
    ] {
        assert!(v.get(k).is_some(), "{k}");
    }
    assert_eq!(v["evaluations_per_run"], 372);
    assert_eq!(v["shifted"], true);
}

#[test]
fn same_command_same_numbers() {
    let args = [
        "optimize",
        "bench",
        "--function",
        "ackley",
        "--dim",
        "3",
        "--generations",
        "20",
        "--seeds",
        "2",
        "--format",
        "json",
    ];
    let (a, b) = (json(&limbkit(&args)), json(&limbkit(&args)));
    assert_eq!(a["runs"][0]["best_x"], b["runs"][0]["best_x"]);
    assert_eq!(a["runs"][1]["best_value"], b["runs"][1]["best_value"]);
}

#[test]
fn problem_bench_reports_feasible_constrained_designs_and_writes_outputs() {
    let d = tmp("spring");
    let v = json(&limbkit(&[
        "optimize",
        "bench",
        "--problem",
        "spring",
        "--seeds",
        "2",
        "--generations",
        "100",
        "--format",
        "json",
        "--out",
        d.to_str().unwrap(),
    ]));
    assert_eq!(v["best_known"], 0.012665);
    for r in v["runs"].as_array().unwrap() {
        assert_eq!(r["best_x"].as_array().unwrap().len(), 3);
        assert_eq!(r["constraints"].as_array().unwrap().len(), 4);
        if r["feasible"] == true {
            assert!(r["best_value"].as_f64().unwrap() >= 0.012665 * (1.0 - 1e-5));
        }
    }
    for f in [
        "summary.json",
        "runs.csv",
        "convergence.csv",
        "convergence_runs.csv",
        "convergence.svg",
        "convergence.png",
        "report.html",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(d.join("convergence.csv")).unwrap();
    assert!(csv.starts_with("generation,evaluations,best_f_median"));
    assert_eq!(csv.lines().count(), 1 + 101);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn table_output_names_what_ran() {
    let o = limbkit(&[
        "optimize",
        "bench",
        "--function",
        "sphere",
        "--dim",
        "2",
        "--generations",
        "10",
        "--seeds",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(
        s.contains("sphere, D = 2") && s.contains("median best"),
        "{s}"
    );
}

#[test]
fn bad_flags_exit_2_with_a_clear_message() {
    for (args, needle) in [
        (
            vec!["optimize", "bench", "--function", "rastrigin", "--dim", "0"],
            "--dim",
        ),
        (vec!["optimize", "bench", "--function", "nope"], "rastrigin"),
        (
            vec![
                "optimize",
                "bench",
                "--function",
                "sphere",
                "--particles",
                "0",
            ],
            "--particles",
        ),
        (
            vec!["optimize", "bench", "--function", "sphere", "--seeds", "0"],
            "--seeds",
        ),
        (
            vec!["optimize", "bench", "--problem", "spring", "--shift"],
            "--shift",
        ),
        (
            vec!["optimize", "bench", "--function", "sphere", "--dim", "-3"],
            "--dim",
        ),
    ] {
        let o = limbkit(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn ctrl_c_returns_the_best_so_far_as_cancelled() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_limbkit"))
        .args([
            "optimize",
            "bench",
            "--function",
            "rastrigin",
            "--dim",
            "1000",
            "--generations",
            "100000",
            "--seeds",
            "2",
            "--format",
            "json",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn limbkit");
    // Give the program time to install its handler, then interrupt it.
    std::thread::sleep(Duration::from_millis(1500));
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("run kill");
    assert!(kill.success());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "limbkit did not stop after Ctrl-C"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    let mut out = String::new();
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut out)
        .unwrap();
    assert!(status.success(), "{status:?}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    assert_eq!(v["cancelled"], true);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 1, "no further seeds after Ctrl-C");
    assert_eq!(runs[0]["status"], "cancelled");
    assert!(runs[0]["best_value"].as_f64().unwrap().is_finite());
}
