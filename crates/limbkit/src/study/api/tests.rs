//! The api against hand calculations and against the studies' own loaders: the same input as
//! TOML text and as JSON tables gives the same document; bad input names the field.

use serde_json::json;

use super::*;
use crate::progress::NoProgress;

fn control() -> Control<'static> {
    Control {
        cancel: None,
        progress: &NoProgress,
    }
}

fn value(cmd: Command, body: serde_json::Value) -> Result<Run, Error> {
    run_value(cmd, &body, &Files::new(), control(), false)
}

#[test]
fn command_names_round_trip() {
    for c in Command::ALL {
        assert_eq!(c.name().parse::<Command>().unwrap(), c);
    }
    assert_eq!(
        "cycloid".parse::<Command>().unwrap(),
        Command::CycloidDesign
    );
    let e = "knee_study".parse::<Command>().unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("leg_simulate"),
        "{e}"
    );
}

/// 5000 mAh at 29.6 V, all usable: 5 Ah × 29.6 V = 148 Wh; at 32.07 W that lasts
/// 148 / 32.07 = 4.614905 h (hand calculation).
#[test]
fn battery_from_json_tables_is_the_hand_calculation() {
    let body = json!({
        "battery": {"capacity": "5000 mAh", "nominal_voltage": "29.6 V", "usable_fraction": "100 %"},
        "gait": {"cycle_time": "2.52 s", "steps_per_cycle": 2},
        "load": [{"name": "optimized", "average_power": "32.07 W"}],
    });
    let run = value(Command::Battery, body).unwrap();
    let j = &run.json;
    assert!((j["battery"]["usable_energy_wh"].as_f64().unwrap() - 148.0).abs() < 1e-9);
    let h = j["loads"][0]["runtime_h"].as_f64().unwrap();
    assert!((h - 148.0 / 32.07).abs() < 1e-9, "{h}");
    assert!(run.files.is_none());
}

#[test]
fn empty_body_is_the_default_study_and_equals_its_toml_text() {
    let from_json = value(Command::Battery, json!({})).unwrap();
    let from_toml = run_toml(
        Command::Battery,
        battery::DEFAULT_STUDY,
        &Files::new(),
        control(),
        true,
    )
    .unwrap();
    assert_eq!(from_json.json, from_toml.json);
    let files = from_toml.files.unwrap();
    assert!(files.get("report.html").is_some() && files.get("summary.json").is_some());
    // The default study is seed 001 Table 7: 3.6919 h for the optimized design.
    let h = from_json.json["loads"][0]["runtime_h"].as_f64().unwrap();
    assert!((h - 3.6919).abs() < 1e-4, "{h}");
}

#[test]
fn json_study_errors_name_the_key_without_a_line() {
    let body = json!({
        "battery": {"capacity": "4 kg", "nominal_voltage": "29.6 V"},
        "gait": {"cycle_time": "2.52 s", "steps_per_cycle": 2},
        "load": [{"name": "x", "average_power": "30 W"}],
    });
    let e = value(Command::Battery, body).unwrap_err();
    let msg = e.to_string();
    assert!(e.is_input_error());
    assert!(
        msg.starts_with("<request body>: in `battery.capacity`"),
        "{msg}"
    );
    assert!(msg.contains("mass"), "{msg}");
    let e = value(Command::Battery, json!([1, 2])).unwrap_err();
    assert!(e.is_input_error(), "{e}");
    let e = value(Command::Battery, json!({"battery": null})).unwrap_err();
    assert!(e.is_input_error() && e.to_string().contains("null"), "{e}");
}

/// Units and SI numbers give the same linkage; the default is Table 5 (r1 = 30 mm).
#[test]
fn fourbar_flags_accept_units_and_si_numbers() {
    let with_units = value(
        Command::FourbarAnalyze,
        json!({"r1": "30 mm", "theta1": ["0 deg", "40 deg"]}),
    )
    .unwrap();
    let si = value(
        Command::FourbarAnalyze,
        json!({"r1": 0.03, "theta1": "0, 0.6981317007977318 rad"}),
    )
    .unwrap();
    let default = value(
        Command::FourbarAnalyze,
        json!({"theta1": [0.0, 40.0_f64.to_radians()]}),
    )
    .unwrap();
    assert_eq!(with_units.json, si.json);
    assert_eq!(with_units.json, default.json);
    let poses = with_units.json["poses"].as_array().unwrap();
    assert_eq!(poses.len(), 2);
}

#[test]
fn fourbar_flag_errors_name_the_field() {
    let cases = [
        (json!({"r1": "30 kg"}), "r1"),
        (json!({"r2": -0.01}), "r2"),
        (json!({"sweep": 0}), "sweep"),
        (json!({"sweep": 10, "theta1": [0.1]}), "sweep"),
        (json!({"branch": "up"}), "branch"),
        (json!({"r5": "1 mm"}), "r5"),
        (json!({"theta1": ["0.1", "x deg"]}), "theta1[1]"),
        (json!({"mu_min": "90 deg"}), "mu_min"),
    ];
    for (body, field) in cases {
        let e = value(Command::FourbarAnalyze, body.clone()).unwrap_err();
        assert!(e.is_input_error(), "{body}: {e}");
        assert!(e.to_string().contains(field), "{body}: {e}");
        assert!(
            !e.to_string().contains("--"),
            "field naming, not flags: {e}"
        );
    }
}

/// Table 4's disc (n = 12 lobes, D = 54.6 mm, e = 4 mm) is invalid as printed (K1 = 1.905);
/// the corrected eccentricity 1.4 mm from the study file's tables or the flags gives the same
/// document, and the flags override the study.
#[test]
fn cycloid_flags_over_study_tables() {
    let flags_only = value(Command::CycloidDesign, json!({"eccentricity": "1.4 mm"})).unwrap();
    let default: toml::Value = toml::from_str(cycloid::DEFAULT_STUDY).unwrap();
    let mut tables = serde_json::to_value(default).unwrap();
    tables["disc"]["eccentricity"] = json!("1.4 mm");
    let study = value(Command::CycloidDesign, json!({"study": tables.clone()})).unwrap();
    assert_eq!(flags_only.json, study.json);
    let table4 = value(Command::CycloidDesign, json!({})).unwrap();
    assert_eq!(table4.json["valid"], json!(false));
    assert_eq!(flags_only.json["valid"], json!(true));
    // K1 = e N / R with N = 13 pins, R = 27.3 mm: 4 × 13 / 27.3 and 1.4 × 13 / 27.3.
    let k1 = |r: &Run| r.json["k1"].as_f64().unwrap();
    assert!((k1(&table4) - 4.0 * 13.0 / 27.3).abs() < 1e-9);
    assert!((k1(&flags_only) - 1.4 * 13.0 / 27.3).abs() < 1e-9);
    let over = value(
        Command::CycloidDesign,
        json!({"study": tables.clone(), "eccentricity": "1.905 mm", "points": 10}),
    )
    .unwrap();
    assert_eq!(over.json["valid"], json!(false));
    assert_eq!(over.json["profile"].as_array().unwrap().len(), 10);
    let e = value(Command::CycloidDesign, json!({"lobes": 1})).unwrap_err();
    assert!(e.to_string().contains("lobes") && e.is_input_error(), "{e}");
    let mut no_load = tables.clone();
    no_load.as_object_mut().unwrap().remove("load");
    let e = value(
        Command::CycloidDesign,
        json!({"study": no_load, "pin_material": "steel"}),
    )
    .unwrap_err();
    assert!(e.to_string().contains("output_torque"), "{e}");
}

#[test]
fn a_named_file_must_be_attached() {
    let text = knee::DEFAULT_STUDY.replace("builtin = \"horst2019-s01\"", "file = \"walk.c3d\"");
    assert_ne!(text, knee::DEFAULT_STUDY);
    let e = run_toml(Command::KneeStudy, &text, &Files::new(), control(), false).unwrap_err();
    assert!(e.is_input_error(), "{e}");
    assert!(
        e.to_string().contains("gait.file") && e.to_string().contains("walk.c3d"),
        "{e}"
    );
}
