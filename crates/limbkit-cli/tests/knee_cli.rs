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
    for k in [
        "gait",
        "cycloid",
        "chain",
        "synthesis",
        "design",
        "drive",
        "paper",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    // The catalog motor's torque at the driver's 30 A: Kt 20.6 mN·m/A × 30 A = 0.618 N·m
    // (below its 3.52 N·m stall torque), × 12 × 0.89 × 4 at the crank.
    let crank = v["chain"]["crank_torque_n_m"].as_f64().unwrap();
    assert!(
        (crank - 0.0206 * 30.0 * 12.0 * 0.89 * 4.0).abs() < 1e-9,
        "{crank}"
    );
    let d = &v["drive"];
    assert_eq!(d["motor"]["id"], "maxon_ec4pole30_305014");
    assert_eq!(d["motor_to_crank_ratio"], -48.0);
    for k in ["reversals", "turns_per_stride", "rom_error_deg"] {
        assert!(d["schedule"].get(k).is_some(), "schedule lacks {k}");
    }
    let row = &d["cycle"][0];
    for k in [
        "phase_pct",
        "knee_target_deg",
        "knee_deg",
        "crank_rad",
        "motor_rpm",
        "motor_torque_nm",
        "current_a",
        "voltage_v",
        "electrical_power_w",
    ] {
        assert!(row.get(k).is_some(), "cycle row lacks {k}");
    }
    for k in [
        "walk_min",
        "winding_max_c",
        "winding_steady_c",
        "minutes_to_limit",
    ] {
        assert!(d["thermal"].get(k).is_some(), "thermal lacks {k}");
    }
    for k in [
        "electrical_j",
        "copper_j",
        "mechanical_j",
        "regenerated_j",
        "strides_per_charge",
    ] {
        assert!(d["energy"].get(k).is_some(), "energy lacks {k}");
    }
    for k in ["can_walk", "failed", "not_checked"] {
        assert!(d["verdict"].get(k).is_some(), "verdict lacks {k}");
    }
    assert_eq!(d["thermal"]["walk_min"], 10.0);
    assert_eq!(v["paper"]["stance_pose_reachable"], false);
    for f in [
        "report.html",
        "summary.json",
        "cycle.csv",
        "drive.csv",
        "thermal.csv",
        "crank_schedule.svg",
        "motor_envelope.png",
        "winding_temperature.svg",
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
        s.replace(
            "catalog = \"maxon_ec4pole30_305014\"",
            "peak_torque = \"nan N m\"",
        )
    });
    let o = limbkit(&["knee", "study", nan.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    // An unknown motor, an impossible walk: exit 2 naming the motor or the flag.
    let light = light_study(&dir, "light.toml", |s| s);
    let o = limbkit(&[
        "knee",
        "study",
        light.to_str().unwrap(),
        "--motor",
        "nosuch",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("nosuch"), "{}", text(&o.stderr));
    // A motor file of the user's: read relative to the study file; a bad value exits 2 naming
    // the field and its line.
    let good = std::fs::read_to_string(format!(
        "{REPO}/crates/limbkit/data/motors/maxon_ec45flat_70w_24v.toml"
    ))
    .unwrap();
    std::fs::write(dir.join("mine.toml"), &good).unwrap();
    let own = light_study(&dir, "own.toml", |s| {
        s.replace(
            "catalog = \"maxon_ec4pole30_305014\"",
            "file = \"mine.toml\"",
        )
    });
    let o = limbkit(&["knee", "study", own.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["drive"]["motor"]["name"]
            .as_str()
            .unwrap()
            .contains("EC 45 flat")
    );
    std::fs::write(
        dir.join("mine.toml"),
        good.replace(
            "terminal_resistance = \"0.573 ohm\"",
            "terminal_resistance = \"-0.573 ohm\"",
        ),
    )
    .unwrap();
    let o = limbkit(&["knee", "study", own.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("terminal_resistance"),
        "{}",
        text(&o.stderr)
    );
    std::fs::remove_file(dir.join("mine.toml")).unwrap();
    let o = limbkit(&["knee", "study", own.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("motor.file"),
        "{}",
        text(&o.stderr)
    );
    for walk in ["0min", "-3 min", "5 kg", "nan s"] {
        let o = limbkit(&["knee", "study", light.to_str().unwrap(), "--walk", walk]);
        assert_eq!(o.status.code(), Some(2), "{walk}: {}", text(&o.stderr));
        assert!(text(&o.stderr).contains("walk"), "{}", text(&o.stderr));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The drive's crank angles, mapped back through `limbkit fourbar analyze --theta1` with the
/// designed linkage, give the reported knee angles to 1e-6°.
#[test]
fn drive_crank_angles_map_back_through_fourbar_analyze() {
    let dir = tmp("mapback");
    let study = light_study(&dir, "knee.toml", |s| s);
    let o = limbkit(&["knee", "study", study.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let l = &v["design"]["design"]["linkage"];
    let mm = |k: &str| format!("{}mm", l[k].as_f64().unwrap());
    let rows: Vec<&serde_json::Value> = v["drive"]["cycle"].as_array().unwrap().iter().collect();
    assert_eq!(rows.len(), 100);
    let picked: Vec<&serde_json::Value> = rows.iter().step_by(7).copied().collect();
    let list = picked
        .iter()
        .map(|r| format!("{}rad", r["crank_rad"].as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",");
    let theta0 = format!("{}rad", l["theta0_rad"].as_f64().unwrap());
    let a = limbkit(&[
        "fourbar",
        "analyze",
        "--r1",
        &mm("r1_mm"),
        "--r2",
        &mm("r2_mm"),
        "--r3",
        &mm("r3_mm"),
        "--rb",
        &mm("rb_mm"),
        "--theta0",
        &theta0,
        "--branch",
        "plus",
        "--knee-link",
        "coupler",
        "--knee-zero",
        "0deg",
        "--knee-flexion",
        "cw",
        "--theta1",
        &list,
        "--format",
        "json",
    ]);
    assert!(a.status.success(), "{}", text(&a.stderr));
    let av: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    let poses = av["poses"].as_array().unwrap();
    assert_eq!(poses.len(), picked.len());
    for (p, r) in poses.iter().zip(&picked) {
        let q = p["knee_angle"].as_f64().unwrap().to_degrees();
        let want = r["knee_deg"].as_f64().unwrap();
        assert!((q - want).abs() < 1e-6, "{q} vs {want}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
