//! End-to-end tests of `limbkit fourbar`: JSON shape, exit codes and messages, outputs.

use std::path::PathBuf;

mod common;
use common::{json, limbkit, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("fourbar", tag)
}

#[test]
fn analyze_defaults_to_table5_and_matches_the_reference_pose() {
    // drivetrain_public.json, paper_table5_spot, plus branch, θ1 = 0.7:
    // θ2 = −1.271283384265, θ3 = −1.883733665632, dθ2/dθ1 = −0.487874485807.
    let v = json(&limbkit(&[
        "fourbar", "analyze", "--theta1", "0.7rad", "--format", "json",
    ]));
    assert_eq!(v["grashof"]["class"], "Grashof crank-rocker");
    assert_eq!(v["input_range"]["full_rotation"], true);
    let p = &v["poses"][0];
    assert_eq!(p["assembled"], true);
    let f = |k: &str| p[k].as_f64().unwrap();
    assert!((f("theta2") + 1.271283384265).abs() < 1e-9);
    assert!((f("theta3") + 1.883733665632).abs() < 1e-9);
    // Coupler is the default knee link: velocity_ratio = dθ2/dθ1, torque ratio its inverse.
    assert!((f("velocity_ratio") + 0.487874485807).abs() < 1e-7);
    assert!((f("torque_ratio") * f("velocity_ratio") - 1.0).abs() < 1e-9);
    assert!((f("torque_ratio_eq19") - 1.264723034616).abs() < 1e-7);
    for k in ["theta1", "theta2", "theta3", "mu"] {
        let a = f(k);
        assert!(
            a > -std::f64::consts::PI && a <= std::f64::consts::PI,
            "{k} = {a}"
        );
    }
}

#[test]
fn analyze_rocker_and_branch_flags() {
    // Reference, minus branch, θ1 = 0.7: dθ3/dθ1 = −0.678838059132, τ3/τ1 = −1.473105384337.
    let v = json(&limbkit(&[
        "fourbar",
        "analyze",
        "--theta1",
        "0.7rad",
        "--branch",
        "minus",
        "--knee-link",
        "rocker",
        "--format",
        "json",
    ]));
    let p = &v["poses"][0];
    assert!((p["velocity_ratio"].as_f64().unwrap() + 0.678838059132).abs() < 1e-7);
    assert!((p["torque_ratio"].as_f64().unwrap() + 1.473105384337).abs() < 1e-7);
    assert_eq!(v["branch"], "minus");
    assert_eq!(v["knee_link"], "rocker");
}

#[test]
fn non_assembling_poses_are_null_and_sweeps_have_n_poses() {
    let v = json(&limbkit(&[
        "fourbar",
        "analyze",
        "--r1",
        "40mm",
        "--r2",
        "50mm",
        "--r3",
        "45mm",
        "--rb",
        "60mm",
        "--theta0",
        "0.1rad",
        "--theta1",
        "-2.8, 0 rad",
        "--format",
        "json",
    ]));
    let p = &v["poses"][0];
    assert_eq!(p["assembled"], false);
    assert!(p["theta2"].is_null() && p["theta3"].is_null() && p["mu"].is_null());
    assert_eq!(v["poses"][1]["assembled"], true);
    assert_eq!(v["grashof"]["class"], "non-Grashof triple rocker");
    let v = json(&limbkit(&[
        "fourbar", "analyze", "--sweep", "7", "--format", "json",
    ]));
    assert_eq!(v["poses"].as_array().unwrap().len(), 7);
}

#[test]
fn bad_linkages_and_values_exit_2_with_a_clear_message() {
    let cases: [(&[&str], &str); 6] = [
        (&["--r1", "-30mm"], "r1"),
        (&["--r2", "0mm"], "r2"),
        (&["--r3", "nan"], "--r3"),
        (&["--theta1", "0.1, nan"], "--theta1"),
        (
            &["--r1", "100mm", "--r2", "10mm", "--r3", "10mm"],
            "does not assemble",
        ),
        (&["--rb", "3 kg"], "mass"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["fourbar", "analyze"];
        args.extend_from_slice(extra);
        let o = limbkit(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn analyze_out_writes_curves_plots_drawing_and_report() {
    let d = tmp("analyze");
    let o = limbkit(&[
        "fourbar",
        "analyze",
        "--input-torque",
        "39.35Nm",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "summary.json",
        "curves.csv",
        "dimensions.csv",
        "linkage.svg",
        "linkage.png",
        "knee_angle.png",
        "transmission_angle.png",
        "torque_ratio.png",
        "knee_torque.png",
        "report.html",
    ] {
        assert!(d.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

fn small_study(tag: &str, edit: &[(&str, &str)]) -> PathBuf {
    let o = limbkit(&["fourbar", "synthesize", "--print-default"]);
    assert!(o.status.success());
    let mut text = String::from_utf8(o.stdout).unwrap();
    for (from, to) in [
        ("generations = 100", "generations = 15"),
        ("repeats = 10", "repeats = 2"),
    ]
    .iter()
    .chain(edit)
    {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    let p = tmp(tag).with_extension("toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn synthesize_json_reports_best_linkage_runs_and_constraints() {
    let p = small_study("synth", &[]);
    let v = json(&limbkit(&[
        "fourbar",
        "synthesize",
        p.to_str().unwrap(),
        "--format",
        "json",
    ]));
    assert_eq!(v["runs"].as_array().unwrap().len(), 2);
    assert_eq!(v["evaluations_per_run"], 40 * 16);
    let best = &v["best"];
    assert_eq!(best["linkage"]["r1_mm"], 30.0);
    assert_eq!(best["constraints"].as_array().unwrap().len(), 4);
    assert!(best["rms_error_deg"].as_f64().unwrap() > 8.5899);
    assert!(v["table5"]["rms_error_deg"].is_number());
    assert!(v["analysis"]["poses"].as_array().unwrap().len() == 36);
    let _ = std::fs::remove_file(&p);
}

#[test]
fn synthesize_out_writes_fit_convergence_and_drawing() {
    let p = small_study("synth-out", &[]);
    let d = tmp("synth-out-dir");
    let o = limbkit(&[
        "fourbar",
        "synthesize",
        p.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "summary.json",
        "fit.csv",
        "runs.csv",
        "convergence.png",
        "knee_fit.png",
        "best_linkage.svg",
        "best_curves.csv",
        "report.html",
    ] {
        assert!(d.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_file(&p);
}

#[test]
fn synthesize_bad_study_exits_2() {
    let p = small_study(
        "synth-bad",
        &[("mu_min = \"40 deg\"", "mu_min = \"40 mm\"")],
    );
    let o = limbkit(&["fourbar", "synthesize", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("mu_min"), "{}", stderr(&o));
    let _ = std::fs::remove_file(&p);
    let o = limbkit(&["fourbar", "synthesize", "/nonexistent/study.toml"]);
    assert_eq!(o.status.code(), Some(2));
}
