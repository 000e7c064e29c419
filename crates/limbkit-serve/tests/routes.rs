//! Every API route against the library's own answer for the same input
//! (`limbkit::study::api::run_value`, the entry point the CLI's `--format json` shares), and
//! bad input answered 400 with the library's message.

mod common;

use std::io::Write;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use base64::Engine;
use common::{get, post_json, server, server_with};
use limbkit::optimize::pso::Control;
use limbkit::study::api::{self, Command, Files};
use limbkit_serve::Limits;
use serde_json::{Value, json};

/// The library's document for `body` (files as the server decodes them).
fn library(cmd: Command, body: &Value, files: &Files) -> Result<api::Run, limbkit::Error> {
    let cancel = AtomicBool::new(false);
    api::run_value(cmd, body, files, Control::with_cancel(&cancel), true)
}

/// POSTs `body` to `cmd`'s route and checks the answer equals the library's document.
fn same_as_library(cmd: Command, body: Value) -> common::Reply {
    let (srv, _) = server();
    let path = limbkit_serve::routes::api_path(cmd).unwrap();
    let r = post_json(&srv, path, &body);
    assert_eq!(
        r.status,
        200,
        "{path}: {}",
        String::from_utf8_lossy(&r.body)
    );
    let want = library(cmd, &body, &Files::new()).unwrap();
    assert_eq!(r.json(), want.json, "{path}");
    r
}

#[test]
fn fourbar_analyze_is_the_library_document() {
    let r = same_as_library(
        Command::FourbarAnalyze,
        json!({ "r1": "32 mm", "theta1": ["0 deg", "30 deg", "1 rad"], "branch": "minus" }),
    );
    // and it is the analysis asked for: three poses of the minus branch, r1 = 32 mm
    let j = r.json();
    assert_eq!(j["linkage"]["r1_mm"], json!(32.0));
    assert_eq!(j["branch"], json!("minus"));
    assert_eq!(j["poses"].as_array().unwrap().len(), 3);
}

#[test]
fn cycloid_design_is_the_library_document() {
    let r = same_as_library(
        Command::CycloidDesign,
        json!({ "eccentricity": "1.4 mm", "output_pins": 5, "points": 36 }),
    );
    assert_eq!(r.json()["valid"], json!(true));
    assert_eq!(r.json()["profile"].as_array().unwrap().len(), 36);
}

#[test]
fn battery_and_leg_simulate_are_the_library_documents() {
    same_as_library(Command::Battery, json!({}));
    same_as_library(Command::LegSimulate, json!({}));
}

#[test]
fn leg_optimize_is_the_library_document() {
    same_as_library(Command::LegOptimize, json!({}));
}

#[test]
fn the_default_tables_run_the_default_study() {
    let (srv, _) = server();
    let tables = get(&srv, "/api/v1/battery/default").json();
    assert_eq!(tables["battery"]["capacity"], json!("4000 mAh"));
    let a = post_json(&srv, "/api/v1/battery", &tables).json();
    let b = post_json(&srv, "/api/v1/battery", &json!({})).json();
    assert_eq!(a, b);
    assert_eq!(get(&srv, "/api/v1/fourbar/analyze/default").status, 404);
}

#[test]
fn knee_study_on_an_uploaded_recording_is_the_library_document() {
    let raw = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/gait/csu_hmc_treadmill_2d/rawdata.txt"
    ))
    .unwrap();
    let (srv, _) = server();
    let mut study = get(&srv, "/api/v1/knee/study/default").json();
    study["gait"] = json!({
        "file": "walk.txt", "markers": "leg2d,unit=m",
        "heel_strike": "force:FP2.ForY>20N", "lowpass": "6 Hz"
    });
    let mut body = study.clone();
    body["$files"] = json!({ "walk.txt": base64::engine::general_purpose::STANDARD.encode(&raw) });
    let r = post_json(&srv, "/api/v1/knee/study?files=1", &body);
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let files = Files::from([("walk.txt".to_string(), raw)]);
    let want = library(Command::KneeStudy, &study, &files).unwrap();
    assert_eq!(r.json(), want.json);
    // the run's files: the same names as the library's output set, report.html byte for byte
    let id = r.run.clone().expect("x-limbkit-run");
    let index = get(&srv, &format!("/api/v1/runs/{id}")).json();
    let want_files = want.files.unwrap();
    let names: Vec<&str> = want_files.names().collect();
    assert_eq!(index["files"], json!(names));
    let report = get(&srv, &format!("/api/v1/runs/{id}/files/report.html"));
    assert_eq!(report.status, 200);
    assert_eq!(
        report.content_type.as_deref(),
        Some("text/html; charset=utf-8")
    );
    assert_eq!(report.body, want_files.get("report.html").unwrap());
    // a study that names a file the request did not attach: 400 with the library's message
    let r = post_json(&srv, "/api/v1/knee/study", &study);
    assert_eq!(r.status, 400);
    let e = library(Command::KneeStudy, &study, &Files::new()).unwrap_err();
    assert_eq!(r.error(), e.to_string());
}

#[test]
fn bad_input_is_400_with_the_library_message() {
    let (srv, _) = server();
    for (cmd, body) in [
        (Command::FourbarAnalyze, json!({ "r1": "32 parsecs" })),
        (Command::FourbarAnalyze, json!({ "r1": "32 deg" })),
        (Command::FourbarAnalyze, json!({ "radius": "32 mm" })),
        (Command::CycloidDesign, json!({ "eccentricity": "4 kg" })),
        (
            Command::Battery,
            json!({ "battery": { "capacity": "4000 parsecs" } }),
        ),
        (
            Command::LegSimulate,
            json!({ "design": { "infill": "lots" } }),
        ),
    ] {
        let path = limbkit_serve::routes::api_path(cmd).unwrap();
        let r = post_json(&srv, path, &body);
        assert_eq!(r.status, 400, "{path} {body}");
        let e = library(cmd, &body, &Files::new()).unwrap_err();
        assert!(e.is_input_error());
        assert_eq!(r.error(), e.to_string(), "{path} {body}");
    }
    // e.g. the unit message, naming the field as the request spells it
    let r = post_json(
        &srv,
        "/api/v1/fourbar/analyze",
        &json!({ "r1": "32 parsecs" }),
    );
    assert!(
        r.error()
            .starts_with("r1: '32 parsecs': unknown unit 'parsecs'"),
        "{}",
        r.error()
    );
}

#[test]
fn a_client_that_goes_away_cancels_its_run_and_frees_its_permit() {
    let (srv, state) = server_with(Limits {
        heavy_concurrency: 1,
        ..Limits::default()
    });
    // leg optimize runs for seconds and checks the cancel flag between PSO generations
    let mut s = std::net::TcpStream::connect(srv.addr).unwrap();
    write!(
        s,
        "POST /api/v1/leg/optimize HTTP/1.1\r\nhost: x\r\ncontent-type: application/json\r\ncontent-length: 2\r\n\r\n{{}}"
    )
    .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    // while it runs, the one heavy permit is taken
    let busy = post_json(&srv, "/api/v1/leg/simulate", &json!({}));
    assert_eq!(busy.status, 503);
    drop(s);
    let t0 = Instant::now();
    while state.cancelled_runs() == 0 && t0.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(
        state.cancelled_runs(),
        1,
        "the disconnect raised the cancel flag"
    );
    // the cancelled run ends and gives its permit back
    let t0 = Instant::now();
    loop {
        let r = post_json(&srv, "/api/v1/battery", &json!({}));
        assert_eq!(r.status, 200);
        let r = post_json(&srv, "/api/v1/leg/simulate", &json!({}));
        if r.status == 200 {
            break;
        }
        assert_eq!(r.status, 503);
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "the permit never came back"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}
