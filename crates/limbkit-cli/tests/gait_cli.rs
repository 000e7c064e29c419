//! End-to-end tests of `limbkit gait summarize`: JSON fields, outputs, exit codes, messages.

use std::path::PathBuf;
use std::process::Output;

mod common;
use common::{limbkit, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("gait", tag)
}

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/gait");

fn data(rel: &str) -> String {
    format!("{DATA}/{rel}")
}

fn write(tag: &str, name: &str, bytes: &[u8]) -> String {
    let d = tmp(tag);
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, bytes).unwrap();
    p.display().to_string()
}

fn treadmill(extra: &[&str]) -> Output {
    let f = data("csu_hmc_treadmill_2d/rawdata.txt");
    let mut args = vec![
        "gait",
        "summarize",
        f.as_str(),
        "--markers",
        "leg2d,unit=m",
        "--heel-strike",
        "force:FP2.ForY>20N",
    ];
    args.extend_from_slice(extra);
    limbkit(&args)
}

#[test]
fn summarize_json_has_the_issue_fields() {
    let o = treadmill(&["--lowpass", "6Hz", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    let strides = v["strides"].as_array().unwrap();
    assert_eq!(strides.len(), 2);
    for k in [
        "t_start_s",
        "duration_s",
        "stance_pct",
        "knee_min_deg",
        "knee_max_deg",
        "knee_rom_deg",
        "peak_swing_knee_flexion_deg",
    ] {
        assert!(strides[0][k].is_number(), "stride lacks {k}");
    }
    assert!((strides[0]["t_start_s"].as_f64().unwrap() - 7.21).abs() < 0.005);
    assert!(v["knee_rom_mean_deg"].is_number());
    assert!(v["knee_rom_sd_deg"].is_number());
    let c = &v["curves"];
    assert_eq!(c["pct"].as_array().unwrap().len(), 101);
    for k in [
        "knee_mean_deg",
        "knee_sd_deg",
        "knee_speed_mean_deg_s",
        "hip_mean_deg",
        "ankle_sd_deg",
    ] {
        assert_eq!(c[k].as_array().map(Vec::len), Some(101), "curves lack {k}");
    }
    assert_eq!(v["lowpass_hz"], 6.0);
}

#[test]
fn summarize_out_writes_figure_tables_and_report() {
    let d = tmp("out");
    let o = treadmill(&["--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "summary.json",
        "strides.csv",
        "curves.csv",
        "gait_summary.svg",
        "gait_summary.png",
        "report.html",
    ] {
        assert!(d.join(f).is_file(), "{f}");
    }
    let svg = std::fs::read_to_string(d.join("gait_summary.svg")).unwrap();
    assert!(svg.contains("knee angular speed [deg/s]") && svg.contains("knee flexion [deg]"));
    assert!(String::from_utf8_lossy(&o.stdout).contains("design targets"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn summarize_normative_table_and_kinematic_detector() {
    let o = limbkit(&[
        "gait",
        "summarize",
        &data("schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv"),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["strides"].as_array().unwrap().len(), 0);
    assert_eq!(v["curves"]["pct"].as_array().unwrap().len(), 51);
    // gait_public.json: Free knee mean 5.5537° at 0 %.
    assert!((v["curves"]["knee_mean_deg"][0].as_f64().unwrap() - 5.5537).abs() < 1e-3);

    let o = limbkit(&[
        "gait",
        "summarize",
        &data("fukuchi2018_gaitkit_example/landmarks_xy_mm.csv"),
        "--markers",
        "gaitkit",
        "--heel-strike",
        "kinematic",
        "--side",
        "left",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // gait_public.json: left stride 1.0733–2.16 s.
    assert!((v["strides"][0]["t_start_s"].as_f64().unwrap() - 1.0733).abs() < 0.02);
}

fn expect_input_error(o: &Output, want: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let e = stderr(o);
    for w in want {
        assert!(e.contains(w), "expected '{w}' in: {e}");
    }
}

#[test]
fn bad_input_exits_2_naming_the_problem() {
    let raw = std::fs::read(data("csu_hmc_treadmill_2d/rawdata.txt")).unwrap();
    // Truncated file.
    let cut = write("cut", "cut.txt", &raw[..raw.len() - 25]);
    let o = limbkit(&[
        "gait",
        "summarize",
        &cut,
        "--markers",
        "leg2d,unit=m",
        "--heel-strike",
        "force:FP2.ForY>20N",
    ]);
    expect_input_error(&o, &["truncated", "cut.txt"]);
    // Corrupt cell.
    let text = String::from_utf8(raw.clone())
        .unwrap()
        .replacen("0.83456", "0.8x456", 1);
    let bad = write("bad", "bad.txt", text.as_bytes());
    let o = limbkit(&[
        "gait",
        "summarize",
        &bad,
        "--markers",
        "leg2d,unit=m",
        "--heel-strike",
        "force:FP2.ForY>20N",
    ]);
    expect_input_error(&o, &["line 2", "RLEK.PosX", "0.8x456"]);
    // Corrupt C3D.
    let c3d = std::fs::read(data("csu_hmc_treadmill_2d/rawdata.c3d")).unwrap();
    let cutc3d = write("c3d", "cut.c3d", &c3d[..c3d.len() / 2]);
    let o = limbkit(&["gait", "summarize", &cutc3d, "--markers", "leg2d"]);
    expect_input_error(&o, &["C3D", "truncated"]);
    // Missing column (the force named does not exist).
    let o = treadmill(&[]);
    assert!(o.status.success());
    let f = data("csu_hmc_treadmill_2d/rawdata.txt");
    let o = limbkit(&[
        "gait",
        "summarize",
        &f,
        "--markers",
        "leg2d,unit=m",
        "--heel-strike",
        "force:FP9.ForY>20N",
    ]);
    expect_input_error(&o, &["FP9.ForY", "FP2.ForY"]);
    // Missing knee angle.
    let o = limbkit(&[
        "gait",
        "summarize",
        &f,
        "--heel-strike",
        "force:FP2.ForY>20N",
    ]);
    expect_input_error(&o, &["knee", "--column"]);
    // Wrong unit: a force unit for an angle column; degrees declared as radians by omission.
    let mot = data("fukuchi2018_gaitkit_example/angles_sagittal.csv");
    let o = limbkit(&[
        "gait",
        "summarize",
        &mot,
        "--column",
        "knee=right_knee_flexion_deg:N",
        "--heel-strike",
        "times:0.54,1.6133",
    ]);
    expect_input_error(&o, &["--column", "force", "angle"]);
    let o = limbkit(&[
        "gait",
        "summarize",
        &mot,
        "--column",
        "knee=right_knee_flexion_deg:rad",
        "--heel-strike",
        "times:0.54,1.6133",
    ]);
    expect_input_error(&o, &["right_knee_flexion_deg", "deg"]);
    let o = limbkit(&[
        "gait",
        "summarize",
        &f,
        "--markers",
        "leg2d,unit=mm",
        "--heel-strike",
        "force:FP2.ForY>20N",
    ]);
    expect_input_error(&o, &["thigh", "unit"]);
    let o = treadmill(&["--lowpass", "6 deg"]);
    expect_input_error(&o, &["--lowpass", "frequency"]);
    // All-NaN column.
    let nan = "time_s,knee_flexion_deg\n0,NaN\n0.01,NaN\n0.02,NaN\n";
    let p = write("nan", "nan.csv", nan.as_bytes());
    let o = limbkit(&["gait", "summarize", &p, "--heel-strike", "times:0,0.02"]);
    expect_input_error(&o, &["knee_flexion_deg", "no finite value"]);
    // Too few strides: one heel strike.
    let o = limbkit(&[
        "gait",
        "summarize",
        &f,
        "--markers",
        "leg2d,unit=m",
        "--heel-strike",
        "times:7.21",
    ]);
    expect_input_error(&o, &["too few strides", "1 right heel strike"]);
    // A stride touching an unfilled gap is excluded with the reason (the other one remains).
    let o = treadmill(&["--max-gap", "0 s", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["strides"].as_array().unwrap().len(), 1);
    let why = v["excluded_strides"][0]["reason"].as_str().unwrap();
    assert!(why.contains("gap in marker"), "{why}");
    // Bad option syntax.
    let o = treadmill(&["--side", "middle"]);
    expect_input_error(&o, &["--side"]);
    let o = limbkit(&["gait", "summarize", &f, "--markers", "elbow=X"]);
    expect_input_error(&o, &["--markers", "elbow"]);
    let o = limbkit(&[
        "gait",
        "summarize",
        "/nonexistent/walk.csv",
        "--heel-strike",
        "kinematic",
    ]);
    expect_input_error(&o, &["cannot read"]);
}

#[test]
fn option_errors_name_the_flag_not_the_field() {
    // The library names the field (`heel_strike`, `markers`); the CLI spells it as the flag.
    let mot = data("fukuchi2018_gaitkit_example/angles_sagittal.csv");
    let o = limbkit(&[
        "gait",
        "summarize",
        &mot,
        "--column",
        "knee=right_knee_flexion_deg",
        "--heel-strike",
        "kinematic",
    ]);
    expect_input_error(&o, &["--heel-strike: kinematic detection needs --markers"]);
    let e = stderr(&o);
    assert!(!e.contains("heel_strike") && !e.contains('`'), "{e}");
    // No method and no stored events: the hint names the flags.
    let o = limbkit(&[
        "gait",
        "summarize",
        &mot,
        "--column",
        "knee=right_knee_flexion_deg",
    ]);
    expect_input_error(
        &o,
        &[
            "--heel-strike: ",
            "stores no right heel-strike events",
            "(with --markers)",
        ],
    );
    // A negative longest gap.
    let o = treadmill(&["--max-gap=-0.1s"]);
    expect_input_error(&o, &["--max-gap: -0.1 s is negative"]);
    // A normative table without a cycle time: the warning names --cycle-time.
    let o = limbkit(&[
        "gait",
        "summarize",
        &data("schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv"),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let warnings = v["warnings"].to_string();
    assert!(warnings.contains("gait cycle (--cycle-time)"), "{warnings}");
}

#[test]
fn an_opensim_pair_with_moment_and_force_files() {
    let t = |f: &str| data(&format!("horst2019_s01/trials/{f}"));
    let (ik, id, fo) = (
        t("S01_0002_IK.mot"),
        t("S01_0002_ID.sto"),
        t("S01_0002_Gait_forces.sto"),
    );
    let other = t("S01_0003_ID.sto");
    let run = |moment: &str, extra: &[&str]| {
        let mut args = vec![
            "gait",
            "summarize",
            ik.as_str(),
            "--moment-file",
            moment,
            "--force-file",
            fo.as_str(),
            "--subject-mass",
            "68.9 kg",
            "--heel-strike",
            "force:ground_force_1_v_2>20N+knee",
        ];
        args.extend_from_slice(extra);
        limbkit(&args)
    };
    let v = common::json(&run(&id, &["--format", "json"]));
    assert_eq!(v["n_strides"], 1);
    // The plate strike of trial 0002 (PROVENANCE.md): 0.094 s.
    assert!((v["strides"][0]["t_start_s"].as_f64().unwrap() - 0.094).abs() < 1e-9);
    assert!(v["curves"]["knee_moment_mean_n_m_per_kg"].is_array());
    // Another trial's moment file, a missing column, no stride: exit 2 naming the problem.
    expect_input_error(&run(&other, &[]), &["--moment-file", "time base"]);
    expect_input_error(
        &run(&id, &["--column", "knee=knee_angle_x"]),
        &["knee_angle_x"],
    );
    let o = limbkit(&[
        "gait",
        "summarize",
        ik.as_str(),
        "--force-file",
        fo.as_str(),
        "--heel-strike",
        "force:ground_force_1_v_2>20N",
    ]);
    expect_input_error(&o, &["too few strides"]);
    // N·m moments without the subject's mass.
    let o = limbkit(&[
        "gait",
        "summarize",
        ik.as_str(),
        "--moment-file",
        id.as_str(),
        "--heel-strike",
        "knee",
    ]);
    expect_input_error(&o, &["--subject-mass"]);
}
