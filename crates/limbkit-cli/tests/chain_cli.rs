//! End-to-end tests of `limbkit chain`: JSON fields against the peer reference vectors, units on
//! flags, many states from CSV, URDF export and re-import, exit codes.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{json, limbkit, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::tmp("chain", tag)
}

const REFS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../limbkit/tests/refs/serial_public.json"
));

fn simple() -> Value {
    let r: Value = serde_json::from_str(REFS).unwrap();
    r["models"]["prosthesis3"]["configs"][0].clone()
}

fn csv(v: &Value) -> String {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{:e}", x.as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",")
}

fn assert_close(got: &Value, want: &Value, what: &str) {
    match (got, want) {
        (Value::Array(a), Value::Array(b)) => {
            assert_eq!(a.len(), b.len(), "{what}");
            for (x, y) in a.iter().zip(b) {
                assert_close(x, y, what);
            }
        }
        _ => {
            let (x, y) = (got.as_f64().unwrap(), want.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-9 * y.abs().max(1.0),
                "{what}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn help_lists_chain() {
    let o = limbkit(&["--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("chain"));
    let o = limbkit(&["chain", "--help"]);
    let s = String::from_utf8_lossy(&o.stdout).into_owned();
    for sub in [
        "fk",
        "jacobian",
        "ik",
        "dynamics",
        "compliance",
        "export-urdf",
    ] {
        assert!(s.contains(sub), "{s}");
    }
}

#[test]
fn dynamics_json_matches_the_reference() {
    let c = simple();
    let o = limbkit(&[
        "chain",
        "dynamics",
        "--q",
        &csv(&c["q"]),
        "--qd",
        &csv(&c["qd"]),
        "--qdd",
        &csv(&c["qdd"]),
        "--format",
        "json",
    ]);
    let v = json(&o);
    for k in ["tau", "M", "G", "Cqd"] {
        assert_close(&v[k], &c[k], k);
    }
    assert_eq!(v["model"], "prosthesis3");
    assert_eq!(
        v["units"]["tau"]
            .as_str()
            .unwrap()
            .split(' ')
            .take(2)
            .collect::<Vec<_>>(),
        ["N", "m"]
    );
}

#[test]
fn fk_jacobian_compliance_ik_json_fields() {
    let c = simple();
    let q = csv(&c["q"]);
    let v = json(&limbkit(&["chain", "fk", "--q", &q, "--format", "json"]));
    assert_close(&v["T_end"], &c["T_end"], "T_end");
    let v = json(&limbkit(&[
        "chain", "jacobian", "--q", &q, "--format", "json",
    ]));
    assert_close(&v["J0"], &c["J0"], "J0");
    assert_close(&v["Jp"], &c["Jp"], "Jp");
    let v = json(&limbkit(&[
        "chain",
        "compliance",
        "--q",
        &q,
        "--stiffness",
        "107875,107875,107875",
        "--force",
        "117.68,117.68,1176.8",
        "--format",
        "json",
    ]));
    assert_close(&v["deflection"], &c["deflection"], "deflection");
    let t = &c["T_end"];
    let target = format!(
        "{:e},{:e},{:e}",
        t[0][3].as_f64().unwrap(),
        t[1][3].as_f64().unwrap(),
        t[2][3].as_f64().unwrap()
    );
    let v = json(&limbkit(&[
        "chain", "ik", "--target", &target, "--format", "json",
    ]));
    assert_eq!(v["method"], "closed_form");
    let sols = v["ik_solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 4);
    assert!(sols.iter().any(|s| s["within_limits"] == true));
}

#[test]
fn flags_take_units() {
    let a = json(&limbkit(&[
        "chain",
        "fk",
        "--q",
        "0.5,-0.1,0.1",
        "--format",
        "json",
    ]));
    let b = json(&limbkit(&[
        "chain",
        "fk",
        "--q",
        "28.64788975654116 deg,-0.1 rad,100 mrad",
        "--format",
        "json",
    ]));
    assert_close(&a["T_end"], &b["T_end"], "deg vs rad");
    let o = limbkit(&["chain", "fk", "--q", "0.5 kg,0,0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("mass"), "{}", stderr(&o));
}

#[test]
fn many_states_from_csv() {
    let p = tmp("states.csv");
    std::fs::write(
        &p,
        "t,q1,q2,q3,qd1,qd2,qd3\n0,0,0,0,0,0,0\n1,0.3,-0.1,0.1,1,-0.5,0.25\n",
    )
    .unwrap();
    let v = json(&limbkit(&[
        "chain",
        "dynamics",
        "--states",
        p.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let s = v["states"].as_array().unwrap();
    assert_eq!(s.len(), 2);
    let c = simple();
    assert_close(&s[1]["Cqd"], &c["Cqd"], "Cqd from CSV");
    std::fs::write(&p, "q1,q2\n0,0\n").unwrap();
    let o = limbkit(&["chain", "fk", "--states", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("q3"), "{}", stderr(&o));
    std::fs::remove_file(&p).unwrap();
}

#[test]
fn urdf_export_loads_back_with_the_same_dynamics() {
    let o = limbkit(&["chain", "export-urdf"]);
    assert!(o.status.success());
    let p = tmp("p3.urdf");
    std::fs::write(&p, &o.stdout).unwrap();
    let c = simple();
    let args = |model: &str| {
        vec![
            "chain".to_string(),
            "dynamics".into(),
            "--model".into(),
            model.into(),
            "--q".into(),
            csv(&c["q"]),
            "--qd".into(),
            csv(&c["qd"]),
            "--qdd".into(),
            csv(&c["qdd"]),
            "--gravity".into(),
            "9.80665,0,0".into(),
            "--format".into(),
            "json".into(),
        ]
    };
    let run = |a: Vec<String>| json(&limbkit(&a.iter().map(String::as_str).collect::<Vec<_>>()));
    let v = run(args(p.to_str().unwrap()));
    assert_close(&v["tau"], &c["tau"], "tau via exported URDF");
    // The reference URDF shipped with the tests gives the same.
    let refs = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../limbkit/tests/refs/prosthesis3.urdf"
    );
    let v = run(args(refs));
    assert_close(&v["tau"], &c["tau"], "tau via reference URDF");
    std::fs::remove_file(&p).unwrap();
}

#[test]
fn printed_model_round_trips_through_a_file() {
    let o = limbkit(&["chain", "show", "--print-model"]);
    assert!(o.status.success());
    let p = tmp("model.toml");
    std::fs::write(&p, &o.stdout).unwrap();
    let a = json(&limbkit(&[
        "chain",
        "dynamics",
        "--q",
        "0.2,0.1,0.05",
        "--format",
        "json",
    ]));
    let b = json(&limbkit(&[
        "chain",
        "dynamics",
        "--model",
        p.to_str().unwrap(),
        "--q",
        "0.2,0.1,0.05",
        "--format",
        "json",
    ]));
    assert_eq!(a["tau"], b["tau"]);
    let bad = String::from_utf8_lossy(&o.stdout).replace("[tool]", "[tool]\nlength = 1");
    std::fs::write(&p, bad).unwrap();
    let o = limbkit(&[
        "chain",
        "fk",
        "--model",
        p.to_str().unwrap(),
        "--q",
        "0,0,0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("length"), "{}", stderr(&o));
    std::fs::remove_file(&p).unwrap();
}

#[test]
fn bad_inputs_exit_2_with_a_message() {
    for (args, needle) in [
        (vec!["chain", "fk", "--q", "0,0"], "3 joints"),
        (
            vec!["chain", "fk", "--model", "builtin:nope", "--q", "0"],
            "prosthesis3",
        ),
        (
            vec!["chain", "fk", "--model", "/nonexistent/m.toml", "--q", "0"],
            "/nonexistent/m.toml",
        ),
        (vec!["chain", "fk"], "--q"),
        (vec!["chain", "ik", "--target", "1,0,0"], "unreachable"),
        (
            vec![
                "chain",
                "compliance",
                "--q",
                "0,0,0",
                "--stiffness",
                "1,0,1",
            ],
            "stiffness",
        ),
        (
            vec![
                "chain",
                "ik",
                "--model",
                "builtin:puma560",
                "--target",
                "5,0,0",
            ],
            "not reached",
        ),
    ] {
        let o = limbkit(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn puma_numeric_ik_in_table_mode() {
    let o = limbkit(&[
        "chain",
        "ik",
        "--model",
        "builtin:puma560",
        "--target",
        "0.5,0.2,0.4",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("damped_least_squares"));
}
