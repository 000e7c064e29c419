//! End-to-end tests of `limbkit leg simulate|optimize`: JSON shape, outputs, exit codes.

use std::path::PathBuf;

mod common;
use common::{limbkit, parse_json, stderr, stdout};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("leg", tag)
}

fn default_study() -> String {
    let o = limbkit(&["leg", "simulate", "--print-default"]);
    assert!(o.status.success());
    stdout(&o)
}

fn study_file(tag: &str, from: &str, to: &str) -> PathBuf {
    let text = default_study();
    assert!(text.contains(from), "{from}");
    let p = tmp(tag).with_extension("toml");
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p
}

fn sorted_keys(v: &serde_json::Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

fn sorted(a: &[&str]) -> Vec<String> {
    let mut k: Vec<String> = a.iter().map(|s| s.to_string()).collect();
    k.sort();
    k
}

#[test]
fn simulate_json_and_table() {
    let o = limbkit(&["leg", "simulate", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    assert_eq!(
        sorted_keys(&v),
        sorted(&[
            "design",
            "mode",
            "status",
            "actuators",
            "total_energy_j",
            "total_avg_power_w",
            "battery",
            "battery_design",
            "energy_balance_closes",
            "link_energy_change_j"
        ])
    );
    assert_eq!(v["energy_balance_closes"], true);
    // With Ke = Kt (the default preset) the back-EMF energy is the shaft work.
    for a in v["actuators"].as_array().unwrap() {
        let e = &a["energy_audit"];
        let (emf, shaft) = (
            e["back_emf_j"].as_f64().unwrap(),
            e["shaft_work_j"].as_f64().unwrap(),
        );
        assert!((emf - shaft).abs() <= 1e-6 * e["electrical_j"].as_f64().unwrap().abs());
    }
    assert_eq!(v["design"]["infill_pct"], serde_json::json!([60.0, 60.0]));
    assert_eq!(v["status"], "ok");
    assert_eq!(v["actuators"].as_array().unwrap().len(), 3);
    // --infill picks the design: Table 3 grid at 70 % is 3028 g / 1287 g.
    let o = limbkit(&[
        "leg",
        "simulate",
        "--infill",
        "70,70",
        "--mode",
        "load-disturbance",
        "--motor",
        "ege_kucuk_2023_printed_kb",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    // The reference used Table 5's printed Kb (La in mH): its balance does not close.
    assert_eq!(v["energy_balance_closes"], false);
    assert_eq!(
        v["design"]["masses_kg"],
        serde_json::json!([3.028, 1.287, 1.287])
    );
    // Reference vectors: 105.074779292 J for this design (tests/refs in the library).
    let e = v["total_energy_j"].as_f64().unwrap();
    assert!((e - 105.074779292).abs() < 1e-6, "{e}");
    let o = limbkit(&["leg", "simulate"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("max_tracking_error_rad") || stdout(&o).contains("max_tracking"));
}

#[test]
fn simulate_writes_plots_and_report() {
    let dir = tmp("sim-out");
    let o = limbkit(&["leg", "simulate", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "summary.json",
        "actuators.csv",
        "trace.csv",
        "trajectories.png",
        "tracking_errors.png",
        "torques.svg",
        "currents.png",
        "power.png",
        "report.html",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn printed_motor_and_coupled_mode() {
    let o = limbkit(&[
        "leg",
        "simulate",
        "--motor",
        "ege_kucuk_2023_printed",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    assert_eq!(v["status"], "diverged");
    assert!(v["total_energy_j"].is_null() && v["battery"].is_null());
    assert!(!stdout(&o).contains("NaN"));
    let o = limbkit(&["leg", "simulate", "--motor", "ege_kucuk_2023_printed"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("DIVERGED"), "{}", stdout(&o));
    let o = limbkit(&["leg", "simulate", "--mode", "coupled", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(parse_json(&o)["mode"], "coupled");
    assert_eq!(parse_json(&o)["status"], "ok");
    // A catalog motor runs; an unknown name exits 2 listing presets and catalog.
    let o = limbkit(&[
        "leg",
        "simulate",
        "--motor",
        "maxon_ec45flat_70w_24v",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("NaN"));
    let o = limbkit(&["leg", "simulate", "--motor", "nosuch_motor"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("motor.preset")
            && e.contains("maxon_ec45flat_70w_24v")
            && e.contains("ege_kucuk_2023_printed_kb"),
        "{e}"
    );
    // A motor whose datasheet lacks the model's values exits 2 naming them.
    let o = limbkit(&["leg", "simulate", "--motor", "dephy_actpack41_direct_drive"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("rotor_inertia"), "{}", stderr(&o));
}

#[test]
fn tune_prints_a_study_fragment_and_rejects_bad_numbers() {
    let o = limbkit(&[
        "leg",
        "tune",
        "--mode",
        "load-disturbance",
        "--particles",
        "4",
        "--generations",
        "1",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    assert!(
        v["fragment"]
            .as_str()
            .unwrap()
            .contains("[[controller.joint]]")
    );
    assert_eq!(v["tuned"]["gains"].as_array().unwrap().len(), 3);
    assert!(
        v["tuned"]["spectral_radius"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r.as_f64().unwrap() <= 0.98)
    );
    for args in [
        &["leg", "tune", "--particles", "1"][..],
        &["leg", "tune", "--energy-weight", "-1"][..],
        &["leg", "tune", "--mode", "hybrid"][..],
    ] {
        let o = limbkit(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn optimize_json_and_outputs() {
    let dir = tmp("opt-out");
    let o = limbkit(&[
        "leg",
        "optimize",
        "--space",
        "paper",
        "--format",
        "json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    assert_eq!(
        sorted_keys(&v),
        sorted(&["pso", "exhaustive", "table6", "table7"])
    );
    assert_eq!(
        sorted_keys(&v["pso"]["best"]),
        sorted(&["infill_pct", "energy_j", "feasible"])
    );
    assert_eq!(
        sorted_keys(&v["exhaustive"]),
        sorted(&["best", "n_feasible"])
    );
    assert_eq!(v["pso"]["repeats"].as_array().unwrap().len(), 10);
    let found = v["pso"]["found_true_optimum"].as_u64().unwrap();
    assert!(found >= 6, "{found}");
    assert_eq!(
        v["exhaustive"]["best"]["infill_pct"],
        serde_json::json!([50.0, 50.0])
    );
    for f in [
        "summary.json",
        "designs.csv",
        "repeats.csv",
        "table6.csv",
        "table7.csv",
        "convergence.png",
        "energy_landscape.png",
        "optimum/tracking_errors.png",
        "report.html",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let o = limbkit(&["leg", "optimize", "--quiet", "--space", "paper"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("Table 6"));
    // The paper's problem says plainly how many designs are feasible and what excludes the rest.
    assert!(
        stdout(&o).contains("1 of the 676 designs is feasible (50/50 % grid); the other 675 are excluded by: torque joint 1 (675 designs, 675 by it alone)."),
        "{}",
        stdout(&o)
    );
}

#[test]
fn optimize_drive_space_by_default() {
    let dir = tmp("opt-drive");
    let o = limbkit(&[
        "leg",
        "optimize",
        "--format",
        "json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    assert_eq!(v["space"], "drive");
    assert_eq!(v["oracle"]["designs"], 676 * 32 * 32 * 32);
    let joints = v["optimum"]["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 3);
    assert!(joints.iter().any(|j| j["ratio_interior"] == true), "{v}");
    assert!(v["pso_found"].as_u64().unwrap() >= 1);
    for f in [
        "summary.json",
        "optimum.csv",
        "repeats.csv",
        "convergence.csv",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let o = limbkit(&["leg", "optimize", "--quiet"]);
    assert!(o.status.success());
    let out = stdout(&o);
    assert!(out.contains("drive space: exhaustive optimum"), "{out}");
    assert!(out.contains("strictly inside the range"), "{out}");
    assert!(out.contains("found the oracle's optimum"), "{out}");
}

#[test]
fn bad_drive_motor_exits_2_naming_the_entry() {
    let motors = "motors = [\"ege_kucuk_2023\", \"maxon_ec45flat_50w_24v\", \"maxon_ec45flat_70w_24v\", \"maxon_ec4pole30_305013\"]";
    for (name, to, want) in [
        (
            "unknown-drive-motor",
            "motors = [\"ege_kucuk_2023\", \"no_such_motor\"]",
            "optimize.motors[1]",
        ),
        (
            "drive-motor-without-inductance",
            "motors = [\"dephy_actpack41_direct_drive\"]",
            "optimize.motors[0]",
        ),
    ] {
        let p = study_file(name, motors, to);
        let o = limbkit(&["leg", "optimize", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{name}: {}", stderr(&o));
    }
    // The preset without the study's assumed rating: the missing field is named.
    let p = study_file(
        "preset-without-rating",
        "continuous_torque = \"134 mN m\"\n",
        "",
    );
    let o = limbkit(&["leg", "optimize", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("optimize.motors[0]")
            && stderr(&o).contains("has no continuous_torque"),
        "{}",
        stderr(&o)
    );
    let o = limbkit(&["leg", "optimize", "--space", "hybrid"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn bad_input_exits_2() {
    let p = study_file(
        "unknown-motor-field",
        "preset = \"ege_kucuk_2023\"",
        "preset = \"ege_kucuk_2023\"\nbrush_drop = \"1 V\"",
    );
    let o = limbkit(&["leg", "simulate", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("brush_drop"), "{}", stderr(&o));
    let p = study_file(
        "negative-resistance",
        "preset = \"ege_kucuk_2023\"",
        "preset = \"ege_kucuk_2023\"\nresistance = \"-0.346 ohm\"",
    );
    let o = limbkit(&["leg", "optimize", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("motor.resistance"), "{}", stderr(&o));
    for args in [
        &["leg", "simulate", "--infill", "61,60"][..],
        &["leg", "simulate", "--infill", "60"][..],
        &["leg", "simulate", "--motor", "maxon"][..],
        &["leg", "simulate", "--mode", "hybrid"][..],
        &["leg", "simulate", "/nonexistent/leg.toml"][..],
    ] {
        let o = limbkit(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    // Unstable gains are an outcome, not an input error.
    let p = study_file("unstable", "kp = 400 ", "kp = 50000 ");
    let o = limbkit(&["leg", "simulate", p.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(parse_json(&o)["status"], "diverged");
}

#[test]
fn study_with_relative_table_files() {
    let dir = tmp("tables");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("masses.csv"),
        "infill_pct,m1_pla_g,m3_pla_g\n40,2800,1000\n60,2910,1080\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("k.csv"),
        "infill_pct,k_theta1_n_m_per_rad,k_theta2_n_m_per_rad,k_theta3_n_m_per_rad\n40,90000,90000,90000\n60,107875,107875,107875\n",
    )
    .unwrap();
    let text = default_study()
        .replace(
            "masses = \"builtin:ege_kucuk_2023_table3\"",
            "masses = \"masses.csv\"",
        )
        .replace(
            "stiffness = \"builtin:ege_kucuk_2023_table4\"",
            "stiffness = \"k.csv\"",
        )
        .replace("pattern = \"grid\"", "pattern = \"pla\"")
        .replace("patterns = [\"grid\"]", "patterns = [\"pla\"]");
    let p = dir.join("study.toml");
    std::fs::write(&p, text).unwrap();
    let o = limbkit(&[
        "leg",
        "optimize",
        p.to_str().unwrap(),
        "--space",
        "paper",
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = parse_json(&o);
    assert_eq!(
        v["table6"][0]["infill_pct"],
        serde_json::json!([40.0, 40.0])
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pareto_writes_the_front_and_its_study_files_rerun() {
    // Relaxed torque limits (the default's leave one feasible design), energy and deflection.
    let study = study_file(
        "pareto-study",
        r#"torque_limit = ["7.5 N m", "7.5 N m", "5.4 N m"]"#,
        r#"torque_limit = ["20 N m", "20 N m", "20 N m"]"#,
    );
    let dir = tmp("pareto-out");
    let _ = std::fs::remove_dir_all(&dir);
    let o = limbkit(&[
        "leg",
        "pareto",
        study.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = stdout(&o);
    assert!(
        table.contains("energy_j") && table.contains("deflection_mm"),
        "{table}"
    );
    assert!(table.contains("hypervolume"), "{table}");
    for f in [
        "summary.json",
        "front.csv",
        "report.html",
        "evaluated.csv",
        "hypervolume.png",
        "hypervolume.svg",
        "scatter_energy_deflection.png",
        "scatter_energy_mass.png",
        "scatter_deflection_mass.svg",
        "studies/p01.toml",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["study"], "leg");
    let p01 = &summary["front"][0];
    let o = limbkit(&[
        "leg",
        "pareto",
        dir.join("studies/p01.toml").to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again = parse_json(&o);
    assert_eq!(again["front"].as_array().unwrap().len(), 1);
    assert_eq!(again["evaluations"], 1);
    assert_eq!(again["front"][0]["objectives"], p01["objectives"]);
    assert_eq!(again["front"][0]["design"], p01["design"]);
    // Bad [pareto] input: exit 2, the field named.
    let bad = study_file(
        "pareto-bad",
        r#"objectives = ["energy", "deflection", "mass"]"#,
        r#"objectives = ["energy", "energy"]"#,
    );
    let o = limbkit(&["leg", "pareto", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("pareto.objectives[1]"),
        "{}",
        stderr(&o)
    );
}
