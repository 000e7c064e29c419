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
    // The default gait: one adult's knee angle and moment (Horst et al. 2019, S01).
    assert!(out.contains("Horst et al. 2019 subject S01"), "{out}");
}

#[test]
fn the_default_gait_source_is_horst2019_and_schwartz_is_childrens() {
    let dir = tmp("source");
    let study = light_study(&dir, "knee.toml", |s| s);
    let o = limbkit(&["knee", "study", study.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let g = &v["gait"];
    for k in ["input", "target_source", "moment_source"] {
        assert!(
            g[k].as_str().unwrap().contains("Horst et al. 2019"),
            "{k}: {}",
            g[k]
        );
    }
    assert_eq!(g["cycle_time_assumed"], false);
    let kids = light_study(&dir, "kids.toml", |s| {
        s.replace(
            "builtin = \"horst2019-s01\"",
            "builtin = \"schwartz2008-free\"\ncycle_time = \"1.2 s\"",
        )
    });
    let o = limbkit(&["knee", "study", kids.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("children"), "{}", text(&o.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_opensim_trial_with_moment_and_force_files() {
    let dir = tmp("opensim");
    let trials = format!("{REPO}/data/gait/horst2019_s01/trials");
    for (from, to) in [
        ("S01_0002_IK.mot", "t_IK.mot"),
        ("S01_0002_ID.sto", "t_ID.sto"),
        ("S01_0003_ID.sto", "other_ID.sto"),
        ("S01_0002_Gait_forces.sto", "t_forces.sto"),
    ] {
        std::fs::copy(format!("{trials}/{from}"), dir.join(to)).unwrap();
    }
    let keys = "file = \"t_IK.mot\"\nmoment_file = \"t_ID.sto\"\nforce_file = \"t_forces.sto\"\n\
                columns = [\"knee=knee_angle_r\", \"knee_moment=knee_angle_r_moment\"]\n\
                subject_mass = \"68.9 kg\"\nheel_strike = \"force:ground_force_1_v_2>20N+knee\"";
    let study = light_study(&dir, "trial.toml", |s| {
        s.replace("builtin = \"horst2019-s01\"", keys)
    });
    let o = limbkit(&["knee", "study", study.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["gait"]["input"], "t_IK.mot");
    assert!(
        v["gait"]["moment_source"]
            .as_str()
            .unwrap()
            .contains("t_IK.mot")
    );
    // Another trial's moments: another time base, exit 2 naming the key.
    let other = light_study(&dir, "other.toml", |s| {
        s.replace(
            "builtin = \"horst2019-s01\"",
            &keys.replace("t_ID.sto", "other_ID.sto"),
        )
    });
    let o = limbkit(&["knee", "study", other.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("gait.moment_file"),
        "{}",
        text(&o.stderr)
    );
    // A moment file that is not there: exit 2 naming the key.
    let gone = light_study(&dir, "gone.toml", |s| {
        s.replace(
            "builtin = \"horst2019-s01\"",
            &keys.replace("t_ID.sto", "gone_ID.sto"),
        )
    });
    let o = limbkit(&["knee", "study", gone.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("gait.moment_file"),
        "{}",
        text(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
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
            "builtin = \"horst2019-s01\"",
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
        s.replace("builtin = \"horst2019-s01\"", "file = \"nowhere.csv\"")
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
