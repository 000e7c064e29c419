//! End-to-end tests of the `limbkit` binary: exit codes, messages, outputs.

use std::path::PathBuf;

mod common;
use common::{limbkit, stderr, stdout};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("cli", tag)
}

fn write_study(tag: &str, text: &str) -> PathBuf {
    let p = tmp(tag).with_extension("toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn default_battery() -> String {
    let o = limbkit(&["battery", "--print-default"]);
    assert!(o.status.success());
    stdout(&o)
}

#[test]
fn help_lists_subcommands() {
    let o = limbkit(&["--help"]);
    assert!(o.status.success());
    let s = stdout(&o);
    for c in ["reproduce", "battery"] {
        assert!(s.contains(c), "{s}");
    }
}

#[test]
fn reproduce_table_and_json() {
    let o = limbkit(&["reproduce"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("seed001.table7.optimized.battery_life"));

    let o = limbkit(&["reproduce", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value =
        serde_json::from_slice(&o.stdout).expect("stdout is one JSON document");
    let rows = v["rows"].as_array().unwrap();
    assert!(!rows.is_empty());
    for r in rows {
        for k in [
            "id", "quantity", "paper", "limbkit", "unit", "status", "note",
        ] {
            assert!(r.get(k).is_some(), "row lacks {k}: {r}");
        }
        let s = r["status"].as_str().unwrap();
        assert!(["match", "differs", "not reproducible"].contains(&s));
    }
    let steps = rows
        .iter()
        .find(|r| r["id"] == "seed001.table7.optimized.steps")
        .unwrap();
    assert_eq!(steps["paper"], 10543.0);
}

#[test]
fn reproduce_out_writes_every_study() {
    let d = tmp("repro");
    let o = limbkit(&[
        "reproduce",
        "--out",
        d.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "reproduce.json",
        "reproduce.csv",
        "battery/summary.json",
        "battery/report.html",
        "battery/battery_life.png",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn default_study_round_trips_through_a_file() {
    let p = write_study("roundtrip", &default_battery());
    let o = limbkit(&["battery", p.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let h = v["loads"][0]["runtime_h"].as_f64().unwrap();
    assert!((h - 118.4 / 32.07).abs() < 1e-9);
}

#[test]
fn unknown_key_exits_2_naming_key_and_line_and_writes_nothing() {
    let text = default_battery().replace("[gait]", "[gait]\nwalking_speed = \"1.2 m/s\"");
    let p = write_study("unknown", &text);
    let d = tmp("unknown-out");
    let o = limbkit(&["battery", p.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("walking_speed"), "{e}");
    let line = text
        .lines()
        .position(|l| l.starts_with("walking_speed"))
        .unwrap()
        + 1;
    assert!(e.contains(&format!(":{line}:")), "{e}");
    assert!(!d.exists(), "no output directory may be left behind");
}

#[test]
fn missing_field_exits_2() {
    let text = default_battery().replace("nominal_voltage = \"29.6 V\"", "");
    let p = write_study("missing", &text);
    let o = limbkit(&["battery", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nominal_voltage"), "{}", stderr(&o));
}

#[test]
fn wrong_dimension_exits_2_naming_field_value_and_dimension() {
    let text = default_battery().replace("cycle_time = \"2.52 s\"", "cycle_time = \"2.52 kg\"");
    let p = write_study("wrongdim", &text);
    let o = limbkit(&["battery", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("gait.cycle_time") && e.contains("2.52 kg") && e.contains("time"),
        "{e}"
    );
}

#[test]
fn invalid_value_exits_2() {
    let text = default_battery().replace("\"66 W\"", "\"0 W\"");
    let p = write_study("invalid", &text);
    let o = limbkit(&["battery", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("average_power"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
}

#[test]
fn missing_file_and_bad_flags_exit_2() {
    let o = limbkit(&["battery", "/nonexistent/study.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/study.toml"));
    let o = limbkit(&["battery", "--format", "yaml"]);
    assert_eq!(o.status.code(), Some(2));
    let o = limbkit(&["no-such-command"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn out_dir_refused_when_not_empty_unless_force() {
    let d = tmp("force");
    let ds = d.to_str().unwrap();
    assert!(limbkit(&["battery", "--out", ds]).status.success());
    let summary = d.join("summary.json");
    assert!(summary.exists());
    let o = limbkit(&["battery", "--out", ds]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let o = limbkit(&["battery", "--out", ds, "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("capacity = &quot;4000 mAh&quot;"));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn json_mode_prints_only_json() {
    let d = tmp("jsononly");
    let o = limbkit(&["battery", "--format", "json", "--out", d.to_str().unwrap()]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["battery"]["usable_energy_wh"].as_f64().unwrap() > 118.0);
    std::fs::remove_dir_all(&d).unwrap();
}
