//! The server's own behaviour, independent of any study: health, pages, body caps (413),
//! malformed requests (400), busy (503), unknown runs (404).

mod common;

use common::{get, post, post_json, server, server_with};
use limbkit_serve::Limits;

#[test]
fn health_answers_ok() {
    let (srv, _) = server();
    let r = get(&srv, "/api/v1/health");
    assert_eq!(r.status, 200);
    assert_eq!(r.json(), serde_json::json!({ "ok": true }));
    assert_eq!(r.content_type.as_deref(), Some("application/json"));
}

#[test]
fn every_page_and_asset_is_embedded() {
    let (srv, _) = server();
    for page in ["/", "/fourbar", "/cycloid", "/knee", "/leg"] {
        let r = get(&srv, page);
        assert_eq!(r.status, 200, "{page}");
        let text = String::from_utf8(r.body).unwrap();
        assert!(text.starts_with("<!doctype html>"), "{page}");
        // Nothing from another origin: every src/href is local (or a data: URL).
        for attr in ["src=\"", "href=\""] {
            for (i, _) in text.match_indices(attr) {
                let v = &text[i + attr.len()..];
                assert!(
                    v.starts_with('/') || v.starts_with("data:") || v.starts_with('#'),
                    "{page}: external reference {}",
                    &v[..v.find('"').unwrap_or(v.len()).min(60)]
                );
            }
        }
    }
    for (name, _) in limbkit_serve::assets::FILES {
        if name.ends_with(".html") {
            continue;
        }
        let r = get(&srv, &format!("/assets/{name}"));
        assert_eq!(r.status, 200, "{name}");
        assert!(!r.body.is_empty(), "{name}");
    }
    assert_eq!(get(&srv, "/assets/../Cargo.toml").status, 404);
    assert_eq!(get(&srv, "/assets/nope.js").status, 404);
    assert_eq!(get(&srv, "/nope").status, 404);
}

#[test]
fn malformed_json_is_400_with_the_parser_message() {
    let (srv, _) = server();
    let r = post(&srv, "/api/v1/battery", b"{\"battery\": ");
    assert_eq!(r.status, 400);
    let msg = r.error();
    assert!(
        msg.starts_with("request body is not valid JSON: EOF while parsing"),
        "{msg}"
    );
    let r = post(&srv, "/api/v1/fourbar/analyze", b"[1, 2]");
    assert_eq!(r.status, 400);
    assert!(r.error().contains("must be a JSON object"), "{}", r.error());
}

#[test]
fn oversize_bodies_are_413_with_the_limit() {
    let (srv, _) = server();
    let limits = Limits::default();
    // A small route: one byte over its cap.
    let big = vec![b' '; limits.small_body_bytes + 1];
    let r = post(&srv, "/api/v1/fourbar/analyze", &big);
    assert_eq!(r.status, 413);
    assert_eq!(
        r.error(),
        "request body larger than the 64 KiB limit of /api/v1/fourbar/analyze"
    );
    // The upload route takes that much, but not more than 20 MiB.
    let ok = format!("{{\"x\": \"{}\"}}", "a".repeat(limits.small_body_bytes));
    let r = post(&srv, "/api/v1/knee/study", ok.as_bytes());
    assert_ne!(r.status, 413, "{}", String::from_utf8_lossy(&r.body));
    let huge = vec![b' '; limits.upload_body_bytes + 1];
    let r = post(&srv, "/api/v1/knee/study", &huge);
    assert_eq!(r.status, 413);
    assert_eq!(
        r.error(),
        "request body larger than the 20 MiB limit of /api/v1/knee/study"
    );
}

#[test]
fn bad_query_and_bad_uploads_are_400() {
    let (srv, _) = server();
    let r = post(&srv, "/api/v1/battery?file=1", b"{}");
    assert_eq!(r.status, 400);
    assert!(r.error().starts_with("unknown query parameter \"file=1\""));
    let r = post_json(
        &srv,
        "/api/v1/knee/study",
        &serde_json::json!({ "$files": { "walk.csv": "not base64!" } }),
    );
    assert_eq!(r.status, 400);
    assert!(
        r.error().starts_with("$files.walk.csv: not base64"),
        "{}",
        r.error()
    );
    let r = post_json(
        &srv,
        "/api/v1/knee/study",
        &serde_json::json!({ "$files": ["walk.csv"] }),
    );
    assert_eq!(r.status, 400);
}

#[test]
fn heavy_routes_answer_503_when_every_permit_is_taken() {
    // No heavy permits at all: the first heavy request is already over the limit.
    let (srv, _) = server_with(Limits {
        heavy_concurrency: 0,
        ..Limits::default()
    });
    for path in [
        "/api/v1/knee/study",
        "/api/v1/leg/simulate",
        "/api/v1/leg/optimize",
    ] {
        let r = post(&srv, path, b"{}");
        assert_eq!(r.status, 503, "{path}");
        assert!(r.error().starts_with("busy: 0 heavy runs"), "{}", r.error());
    }
}

#[test]
fn unknown_runs_and_files_are_404() {
    let (srv, _) = server();
    let r = get(&srv, "/api/v1/runs/0123/files/report.html");
    assert_eq!(r.status, 404);
    assert!(r.error().contains("no stored run"));
    assert_eq!(get(&srv, "/api/v1/runs/0123").status, 404);
}

#[test]
fn the_pages_motor_list_is_the_library_catalog() {
    let (_, js) = limbkit_serve::assets::FILES
        .iter()
        .find(|(n, _)| *n == "common.js")
        .unwrap();
    let start = js.find("export const MOTORS = [").unwrap();
    let list = &js[start..start + js[start..].find("];").unwrap()];
    let mut page: Vec<&str> = list.split('\'').skip(1).step_by(2).collect();
    let mut catalog: Vec<String> = limbkit::actuator::catalog::catalog()
        .unwrap()
        .into_iter()
        .map(|m| m.id)
        .collect();
    page.sort_unstable();
    catalog.sort_unstable();
    assert_eq!(page, catalog);
}
