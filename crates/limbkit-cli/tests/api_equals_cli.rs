//! The library's api (`limbkit::study::api`, used by the Python package and `limbkit serve`)
//! gives the CLI's `--format json` document for the same input, for every command: the CLI's
//! built-in default, and one set of flags. Wall-clock timings are the only fields allowed to
//! differ (they are dropped before comparing).

use std::process::Command as Process;

use limbkit::optimize::pso::Control;
use limbkit::progress::NoProgress;
use limbkit::study::api::{self, Command, Files};
use serde_json::{Value, json};

fn cli(args: &[&str]) -> Value {
    let out = Process::new(env!("CARGO_BIN_EXE_limbkit"))
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn api(cmd: Command, body: Value) -> Value {
    let control = Control {
        cancel: None,
        progress: &NoProgress,
    };
    api::run_value(cmd, &body, &Files::new(), control, false)
        .unwrap()
        .json
}

/// Drops wall-clock fields (`time_per_run_ms`, `…elapsed…`, `…wall…`) at any depth.
fn untimed(mut v: Value) -> Value {
    fn strip(v: &mut Value) {
        match v {
            Value::Object(m) => {
                m.retain(|k, _| {
                    !(k.contains("time_per") || k.contains("elapsed") || k.contains("wall"))
                });
                m.values_mut().for_each(strip);
            }
            Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

#[test]
fn every_default_study_gives_the_cli_document() {
    let cases: [(Command, &[&str]); 8] = [
        (Command::Battery, &["battery"]),
        (Command::CycloidDesign, &["cycloid", "design"]),
        (Command::FourbarAnalyze, &["fourbar", "analyze"]),
        (Command::LegSimulate, &["leg", "simulate"]),
        (Command::LegOptimize, &["leg", "optimize"]),
        (Command::LegPareto, &["leg", "pareto"]),
        (Command::KneeStudy, &["knee", "study"]),
        (Command::KneePareto, &["knee", "pareto"]),
    ];
    for (cmd, args) in cases {
        let a = untimed(api(cmd, json!({})));
        let c = untimed(cli(args));
        assert!(a == c, "{cmd}: the api's document differs from the CLI's");
    }
}

#[test]
fn flags_give_the_cli_document() {
    let a = api(
        Command::FourbarAnalyze,
        json!({"r1": "32 mm", "rb": "0.1 m", "branch": "minus", "theta1": "0, 40 deg", "input_torque": "39.35 N m"}),
    );
    let c = cli(&[
        "fourbar",
        "analyze",
        "--r1",
        "32 mm",
        "--rb",
        "0.1 m",
        "--branch",
        "minus",
        "--theta1",
        "0, 40 deg",
        "--input-torque",
        "39.35 N m",
    ]);
    assert_eq!(a, c);
    let a = api(
        Command::CycloidDesign,
        json!({"eccentricity": "1.4 mm", "lobes": 12, "points": 12, "configuration": "carrier-fixed"}),
    );
    let c = cli(&[
        "cycloid",
        "design",
        "--eccentricity",
        "1.4 mm",
        "--lobes",
        "12",
        "--points",
        "12",
        "--configuration",
        "carrier-fixed",
    ]);
    assert_eq!(a, c);
}
