//! End-to-end tests of `limbkit knee study`: no-argument run, JSON, a user's gait file through
//! the study file, output files, exit codes.

use std::path::{Path, PathBuf};

mod common;
use common::limbkit;

fn tmp(tag: &str) -> PathBuf {
    let d = common::tmp("knee", tag);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn default_study() -> String {
    let o = limbkit(&["knee", "study", "--print-default"]);
    assert!(o.status.success());
    text(&o.stdout)
}

/// The default study with a smaller PSO budget, written to `dir/name`.
fn light_study(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let s = edit(
        default_study()
            .replace("generations = 100", "generations = 30")
            .replace("repeats = 10", "repeats = 2"),
    );
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

#[test]
fn runs_with_no_arguments_and_reports_both_designs() {
    let o = limbkit(&["knee", "study"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("designed knee:"), "{out}");
    assert!(out.contains("the paper's Tables 4–5:"), "{out}");
    // ERRATA.md item 4 and 9, Eq 19 vs virtual work.
    assert!(out.contains("K1 = 1.905"), "{out}");
    assert!(out.contains("does not close"), "{out}");
    assert!(out.contains("82.249") && out.contains("84.626"), "{out}");
}

#[test]
fn json_and_output_directory() {
    let dir = tmp("json");
    let study = light_study(&dir, "knee.toml", |s| s);
    let out_dir = dir.join("out");
    let o = limbkit(&[
        "knee",
        "study",
        study.to_str().unwrap(),
        "--format",
        "json",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    for k in ["gait", "cycloid", "chain", "synthesis", "design", "paper"] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // 0.94 × 0.98 × 12 × 0.89 × 4 = 39.354 N·m at the crank (ERRATA.md, torque chain).
    let crank = v["chain"]["crank_torque_n_m"].as_f64().unwrap();
    assert!((crank - 39.354).abs() < 5e-4);
    assert_eq!(v["paper"]["stance_pose_reachable"], false);
    for f in [
        "report.html",
        "summary.json",
        "cycle.csv",
        "knee_demand.png",
        "knee_torque_angle.svg",
        "linkage.png",
        "cycloid/disc.stl",
        "cycloid/disc.dxf",
        "fourbar/report.html",
    ] {
        assert!(out_dir.join(f).is_file(), "{f} not written");
    }
    // A non-empty directory is refused without --force (exit 2).
    let o = limbkit(&[
        "knee",
        "study",
        study.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_users_recording_replaces_the_built_in_target() {
    let dir = tmp("gait");
    // The shipped treadmill recording, as a user's file next to the study file.
    std::fs::copy(
        format!("{REPO}/data/gait/csu_hmc_treadmill_2d/rawdata.txt"),
        dir.join("walk.txt"),
    )
    .unwrap();
    let study = light_study(&dir, "mine.toml", |s| {
        s.replace(
            "builtin = \"schwartz2008-free\"\ncycle_time = \"1.2 s\"",
            "file = \"walk.txt\"\nmarkers = \"leg2d,unit=m\"\nheel_strike = \"force:FP2.ForY>20N\"\nlowpass = \"6 Hz\"",
        )
    });
    let o = limbkit(&["knee", "study", study.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["gait"]["input"], "walk.txt");
    assert!(
        v["gait"]["target_source"]
            .as_str()
            .unwrap()
            .contains("walk.txt")
    );
    // The recording's own stride time (2 strides of about 1.2 s), not the 1.2 s default.
    let t = v["gait"]["cycle_time_s"].as_f64().unwrap();
    assert_eq!(v["gait"]["cycle_time_assumed"], false);
    assert!(t > 0.9 && t < 1.5, "{t}");
    // The motor turns 48 times per stride.
    let w = v["chain"]["motor_speed_rad_s"].as_f64().unwrap();
    assert!((w.abs() - 48.0 * std::f64::consts::TAU / t).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2() {
    let dir = tmp("bad");
    let missing = light_study(&dir, "missing.toml", |s| {
        s.replace(
            "builtin = \"schwartz2008-free\"\ncycle_time = \"1.2 s\"",
            "file = \"nowhere.csv\"",
        )
    });
    let o = limbkit(&["knee", "study", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("nowhere.csv"),
        "{}",
        text(&o.stderr)
    );
    let unknown = light_study(&dir, "unknown.toml", |s| {
        s.replace("[belt]\n", "[belt]\nteeth = 40\n")
    });
    let o = limbkit(&["knee", "study", unknown.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("teeth"), "{}", text(&o.stderr));
    let nan = light_study(&dir, "nan.toml", |s| {
        s.replace("peak_torque = \"0.94 N m\"", "peak_torque = \"nan N m\"")
    });
    let o = limbkit(&["knee", "study", nan.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}
