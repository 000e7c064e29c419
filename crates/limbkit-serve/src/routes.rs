//! The router and its handlers.
//!
//! Every API route is one [`limbkit::study::api::Command`]: the handler checks the body's size
//! and JSON syntax, takes a concurrency permit, runs `run_value` on the blocking pool with a
//! cancel flag that is raised when the client goes away, and answers with the run's JSON. The
//! body is the command's own body (its flags as snake_case fields, or the study file's tables);
//! files the study names (a gait recording, a motor file) come in the reserved top-level key
//! `"$files"`, an object of name → base64 content, kept in memory and never written to disk. No
//! study key or flag starts with `$`, so the key cannot collide with one.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use axum::Router;
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{DefaultBodyLimit, Path, RawQuery, State as AxState};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{MethodRouter, get, post};
use base64::Engine;
use limbkit::study::api::{Command, Files};

use crate::error::ApiError;
use crate::limits::fmt_bytes;
use crate::{State, assets, run};

/// The key of a request body that carries uploaded files (name → base64).
pub const FILES_KEY: &str = "$files";

/// The HTTP route of each API command (under `/api/v1`).
pub fn api_path(cmd: Command) -> Option<&'static str> {
    Some(match cmd {
        Command::FourbarAnalyze => "/api/v1/fourbar/analyze",
        Command::CycloidDesign => "/api/v1/cycloid/design",
        Command::KneeStudy => "/api/v1/knee/study",
        Command::KneePareto => "/api/v1/knee/pareto",
        Command::LegSimulate => "/api/v1/leg/simulate",
        Command::LegOptimize => "/api/v1/leg/optimize",
        Command::LegPareto => "/api/v1/leg/pareto",
        Command::Battery => "/api/v1/battery",
        _ => return None,
    })
}

/// `true` for the commands that take seconds (one permit each of the heavy semaphore).
pub fn is_heavy(cmd: Command) -> bool {
    matches!(
        cmd,
        Command::KneeStudy
            | Command::KneePareto
            | Command::LegSimulate
            | Command::LegOptimize
            | Command::LegPareto
    )
}

/// The server's routes over `state`.
pub fn router(state: Arc<State>) -> Router {
    let mut r = Router::new()
        .route("/", get(|| async { assets::page("index.html") }))
        .route("/fourbar", get(|| async { assets::page("fourbar.html") }))
        .route("/cycloid", get(|| async { assets::page("cycloid.html") }))
        .route("/knee", get(|| async { assets::page("knee.html") }))
        .route("/leg", get(|| async { assets::page("leg.html") }))
        .route("/assets/{*path}", get(asset))
        .route("/api/v1/health", get(health))
        .route("/api/v1/runs/{id}", get(run_index))
        .route("/api/v1/runs/{id}/files/{*name}", get(run_file));
    for cmd in Command::ALL {
        let Some(path) = api_path(cmd) else { continue };
        let cap = if matches!(cmd, Command::KneeStudy | Command::KneePareto) {
            state.limits.upload_body_bytes
        } else {
            state.limits.small_body_bytes
        };
        r = r.route(path, api_route(cmd, cap));
        if cmd.default_study().is_some() {
            r = r.route(&format!("{path}/default"), get(move || default_study(cmd)));
        }
    }
    r.fallback(|| async { ApiError::new(StatusCode::NOT_FOUND, "no such page or route") })
        .with_state(state)
}

async fn health() -> Response {
    json_response(r#"{"ok":true}"#.to_owned())
}

/// `GET {route}/default`: the command's built-in study as the JSON tables its POST takes.
async fn default_study(cmd: Command) -> Response {
    match run::default_tables(cmd) {
        Some(Ok(v)) => json_response(v.to_string()),
        Some(Err(e)) => ApiError::new(StatusCode::INTERNAL_SERVER_ERROR, e).into_response(),
        None => {
            ApiError::new(StatusCode::NOT_FOUND, format!("{cmd} has no study file")).into_response()
        }
    }
}

async fn asset(Path(path): Path<String>) -> Response {
    assets::asset(&path)
}

fn api_route(cmd: Command, cap: usize) -> MethodRouter<Arc<State>> {
    post(
        move |AxState(st): AxState<Arc<State>>,
              RawQuery(q): RawQuery,
              body: Result<Bytes, BytesRejection>| async move {
            match handle(cmd, cap, st, q, body).await {
                Ok(r) => r,
                Err(e) => e.into_response(),
            }
        },
    )
    .layer(DefaultBodyLimit::max(cap))
}

/// Raises its flag when dropped before [`CancelOnDrop::disarm`]: the handler's future is dropped
/// when the client closes the connection, and the run then stops at its next check.
struct CancelOnDrop {
    flag: Arc<AtomicBool>,
    state: Arc<State>,
    armed: bool,
}

impl CancelOnDrop {
    fn disarm(mut self) {
        self.armed = false;
    }
}

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        if self.armed {
            self.flag.store(true, Ordering::Relaxed);
            self.state.cancelled.fetch_add(1, Ordering::Relaxed);
        }
    }
}

async fn handle(
    cmd: Command,
    cap: usize,
    st: Arc<State>,
    query: Option<String>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let body = body.map_err(|e| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::new(
                StatusCode::PAYLOAD_TOO_LARGE,
                format!(
                    "request body larger than the {} limit of {}",
                    fmt_bytes(cap),
                    api_path(cmd).unwrap_or("this route")
                ),
            )
        } else {
            ApiError::bad_request(format!("cannot read the request body: {e}"))
        }
    })?;
    let want_files = wants_files(query.as_deref())?;
    let (value, files) = parse_body(&body)?;
    let permit = if is_heavy(cmd) {
        Arc::clone(st.heavy_sem()).try_acquire_owned().map_err(|_| {
            ApiError::busy(format!(
                "busy: {} heavy runs (knee study, leg simulate/optimize) are in progress, the limit; try again when one ends",
                st.limits.heavy_concurrency
            ))
        })?
    } else {
        if st.light_waiting.fetch_add(1, Ordering::Relaxed) >= st.limits.light_queue {
            st.light_waiting.fetch_sub(1, Ordering::Relaxed);
            return Err(ApiError::busy(format!(
                "busy: {} requests are already waiting",
                st.limits.light_queue
            )));
        }
        let p = Arc::clone(st.light_sem()).acquire_owned().await;
        st.light_waiting.fetch_sub(1, Ordering::Relaxed);
        p.map_err(|_| ApiError::busy("the server is shutting down"))?
    };
    let flag = Arc::new(AtomicBool::new(false));
    let guard = CancelOnDrop {
        flag: Arc::clone(&flag),
        state: Arc::clone(&st),
        armed: true,
    };
    let task = tokio::task::spawn_blocking(move || {
        let _permit = permit;
        run::run(cmd, &value, &files, want_files, &flag)
    });
    let joined = task.await;
    guard.disarm();
    let outcome = joined.map_err(|e| {
        ApiError::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("internal error (please report): the run panicked: {e}"),
        )
    })?;
    let (json, out_files) = outcome.map_err(|e| ApiError::from_library(&e))?;
    let mut resp = json_response(json);
    if let Some(files) = out_files {
        if let Some(id) = st.store.insert(files) {
            if let Ok(v) = HeaderValue::from_str(&id) {
                resp.headers_mut().insert("x-limbkit-run", v);
            }
        }
    }
    Ok(resp)
}

/// `?files=1` (or `files=true`) asks for the run's output files; anything else in the query is
/// refused so that a typo does not pass unnoticed.
fn wants_files(query: Option<&str>) -> Result<bool, ApiError> {
    let mut want = false;
    for pair in query.unwrap_or("").split('&').filter(|p| !p.is_empty()) {
        match pair {
            "files=1" | "files=true" => want = true,
            "files=0" | "files=false" => want = false,
            _ => {
                return Err(ApiError::bad_request(format!(
                    "unknown query parameter {pair:?}; the only one is files=1 (keep the run's output files for download)"
                )));
            }
        }
    }
    Ok(want)
}

/// The JSON body without its `"$files"` key, and the decoded files.
fn parse_body(body: &[u8]) -> Result<(serde_json::Value, Files), ApiError> {
    let mut value: serde_json::Value = if body.iter().all(u8::is_ascii_whitespace) {
        serde_json::Value::Object(serde_json::Map::new())
    } else {
        serde_json::from_slice(body)
            .map_err(|e| ApiError::bad_request(format!("request body is not valid JSON: {e}")))?
    };
    let mut files = Files::new();
    let Some(obj) = value.as_object_mut() else {
        return Err(ApiError::bad_request(
            "request body must be a JSON object (the command's fields or the study's tables)",
        ));
    };
    if let Some(up) = obj.remove(FILES_KEY) {
        let Some(up) = up.as_object() else {
            return Err(ApiError::bad_request(format!(
                "{FILES_KEY} must be an object of file name → base64 content"
            )));
        };
        for (name, content) in up {
            let text = content.as_str().ok_or_else(|| {
                ApiError::bad_request(format!("{FILES_KEY}.{name}: must be a base64 string"))
            })?;
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(text.trim())
                .map_err(|e| {
                    ApiError::bad_request(format!("{FILES_KEY}.{name}: not base64: {e}"))
                })?;
            files.insert(name.clone(), bytes);
        }
    }
    Ok((value, files))
}

fn json_response(body: String) -> Response {
    let mut r = body.into_response();
    r.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    r
}

async fn run_index(
    AxState(st): AxState<Arc<State>>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let files = st.store.get(&id).ok_or_else(|| unknown_run(&id))?;
    let names: Vec<&str> = files.names().collect();
    Ok(json_response(
        serde_json::json!({ "id": id, "files": names }).to_string(),
    ))
}

async fn run_file(
    AxState(st): AxState<Arc<State>>,
    Path((id, name)): Path<(String, String)>,
) -> Result<Response, ApiError> {
    let files = st.store.get(&id).ok_or_else(|| unknown_run(&id))?;
    let bytes = files.get(&name).ok_or_else(|| {
        ApiError::new(
            StatusCode::NOT_FOUND,
            format!("run {id} has no file {name:?}"),
        )
    })?;
    let mut r = Bytes::copy_from_slice(bytes).into_response();
    let h = r.headers_mut();
    let (ty, attachment) = assets::content_type(&name);
    h.insert(header::CONTENT_TYPE, HeaderValue::from_static(ty));
    h.insert(
        header::X_CONTENT_TYPE_OPTIONS,
        HeaderValue::from_static("nosniff"),
    );
    if attachment {
        let base = name.rsplit('/').next().unwrap_or("download");
        let safe: String = base
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || "._-".contains(c) {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        if let Ok(v) = HeaderValue::from_str(&format!("attachment; filename=\"{safe}\"")) {
            h.insert(header::CONTENT_DISPOSITION, v);
        }
    }
    Ok(r)
}

fn unknown_run(id: &str) -> ApiError {
    ApiError::new(
        StatusCode::NOT_FOUND,
        format!(
            "no stored run {id:?} (runs are kept in memory, the newest few only; run it again with ?files=1)"
        ),
    )
}
