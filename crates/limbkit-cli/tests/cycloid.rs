//! End-to-end tests of `limbkit cycloid design`: JSON shape, exit codes, exports.

use std::path::PathBuf;

mod common;
use common::{limbkit, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("cycloid", tag)
}

const VALID: [&str; 10] = [
    "cycloid",
    "design",
    "--lobes",
    "12",
    "--pin-circle-diameter",
    "54.6mm",
    "--eccentricity",
    "1.4mm",
    "--pin-radius",
    "3.175mm",
];

#[test]
fn json_has_exactly_the_documented_keys() {
    let mut args = VALID.to_vec();
    args.extend(["--format", "json"]);
    let o = limbkit(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON document");
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "findings",
            "k1",
            "output_hole_diameter_mm",
            "ratio",
            "rho_min_mm",
            "valid"
        ]
    );
    // ERRATA item 4's valid design: K1 = 0.667, ρ_min = 6.99 mm, d_h = 9.15 mm; ratio −12.
    assert_eq!(v["valid"], true);
    assert!((v["k1"].as_f64().unwrap() - 2.0 / 3.0).abs() < 1e-12);
    assert!((v["rho_min_mm"].as_f64().unwrap() - 6.99).abs() < 0.005);
    assert!((v["output_hole_diameter_mm"].as_f64().unwrap() - 9.15).abs() < 1e-9);
    assert_eq!(v["ratio"], -12.0);

    args.extend(["--points", "8"]);
    let v: serde_json::Value = serde_json::from_slice(&limbkit(&args).stdout).unwrap();
    let p = v["profile"].as_array().unwrap();
    assert_eq!(p.len(), 8);
    // [phi, x_mm, y_mm]; φ = 0 is the lobe tip at R + e − ε = 25.525 mm.
    assert_eq!(p[0][0], 0.0);
    assert!((p[0][1].as_f64().unwrap() - 25.525).abs() < 1e-9);
}

#[test]
fn table4_default_is_invalid_with_reasons_and_suggestions() {
    let o = limbkit(&["cycloid", "design", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["valid"], false);
    assert!((v["k1"].as_f64().unwrap() - 1.905).abs() < 5e-4);
    assert!((v["rho_min_mm"].as_f64().unwrap() - 0.94).abs() < 0.005);
    let findings = v["findings"].as_array().unwrap();
    for f in findings {
        for k in ["code", "severity", "message", "parameter", "suggested"] {
            assert!(f.get(k).is_some(), "finding lacks {k}: {f}");
        }
    }
    let k1 = findings
        .iter()
        .find(|f| f["code"] == "k1_not_below_one")
        .unwrap();
    assert_eq!(k1["severity"], "error");
    assert_eq!(k1["parameter"], "eccentricity");
    assert_eq!(k1["suggested"], "1.4 mm");
    assert!(findings.iter().any(|f| f["code"] == "undercut"));
}

#[test]
fn bad_parameters_exit_2_with_a_message() {
    for (flag, value, needle) in [
        ("--lobes", "1", "lobes"),
        ("--lobes", "100000", "lobes"),
        ("--points", "2", "points"),
        ("--eccentricity", "0mm", "eccentricity"),
        ("--eccentricity", "-1mm", "eccentricity"),
        ("--pin-radius", "27.3mm", "pin_radius"),
        ("--pin-radius", "nan", "finite"),
        ("--pin-circle-diameter", "NaN mm", "finite"),
        ("--eccentricity", "2 kg", "length"),
    ] {
        let o = limbkit(&["cycloid", "design", flag, value]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(needle) && !e.contains("panicked"),
            "{flag} {value}: {e}"
        );
    }
}

#[test]
fn invalid_design_is_not_exported_unless_forced_and_then_marked() {
    let d = tmp("invalid");
    let ds = d.to_str().unwrap();
    let o = limbkit(&["cycloid", "design", "--out", ds]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert!(!d.exists());
    let o = limbkit(&["cycloid", "design", "--out", ds, "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let txt = std::fs::read_to_string(d.join("INVALID_DESIGN.txt")).unwrap();
    assert!(txt.contains("k1_not_below_one"));
    let svg = std::fs::read_to_string(d.join("disc.svg")).unwrap();
    assert!(svg.contains("INVALID DESIGN"));
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn valid_design_exports_every_file() {
    let d = tmp("valid");
    let mut args = VALID.to_vec();
    args.extend(["--thickness", "6mm", "--out", d.to_str().unwrap()]);
    let o = limbkit(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "design.json",
        "profile.csv",
        "disc.svg",
        "disc.png",
        "disc.dxf",
        "disc.stl",
        "report.html",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    assert!(!d.join("INVALID_DESIGN.txt").exists());
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    assert!(
        html.contains("--eccentricity 1.4mm"),
        "overrides recorded in the report"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn print_default_round_trips() {
    let o = limbkit(&["cycloid", "design", "--print-default"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("eccentricity = \"4 mm\""));
    let p = tmp("study").with_extension("toml");
    std::fs::write(&p, text.replace("\"4 mm\"", "\"1.4 mm\"")).unwrap();
    let o = limbkit(&["cycloid", "design", p.to_str().unwrap(), "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["valid"], true);
    std::fs::remove_file(&p).unwrap();
}
