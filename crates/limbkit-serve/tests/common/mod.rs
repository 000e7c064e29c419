//! A server on port 0 in this process and a small blocking client.
#![allow(dead_code, unreachable_pub)]

use std::sync::Arc;

use limbkit_serve::{Limits, Running, State};

/// A server with the default limits; dropped at the end of the test.
pub fn server() -> (Running, Arc<State>) {
    server_with(Limits::default())
}

/// A server with `limits`.
pub fn server_with(limits: Limits) -> (Running, Arc<State>) {
    let state = State::new(limits);
    let running = limbkit_serve::spawn("127.0.0.1:0".parse().unwrap(), Arc::clone(&state))
        .expect("bind 127.0.0.1:0");
    (running, state)
}

/// A response: status, headers we look at, body.
pub struct Reply {
    /// HTTP status.
    pub status: u16,
    /// The `x-limbkit-run` header (the id of the stored files).
    pub run: Option<String>,
    /// The `content-type` header.
    pub content_type: Option<String>,
    /// The body.
    pub body: Vec<u8>,
}

impl Reply {
    /// The body as JSON.
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| {
            panic!(
                "not JSON ({e}): {}",
                String::from_utf8_lossy(&self.body[..self.body.len().min(300)])
            )
        })
    }

    /// The `error` field of a JSON error body.
    pub fn error(&self) -> String {
        self.json()["error"]
            .as_str()
            .expect("an error message")
            .to_owned()
    }
}

fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

fn reply(r: ureq::http::Response<ureq::Body>) -> Reply {
    let status = r.status().as_u16();
    let h = |n: &str| {
        r.headers()
            .get(n)
            .and_then(|v| v.to_str().ok())
            .map(str::to_owned)
    };
    let run = h("x-limbkit-run");
    let content_type = h("content-type");
    let body = r
        .into_body()
        .into_with_config()
        .limit(256 << 20)
        .read_to_vec()
        .expect("read body");
    Reply {
        status,
        run,
        content_type,
        body,
    }
}

/// POST `body` (raw bytes) to `path`.
pub fn post(srv: &Running, path: &str, body: &[u8]) -> Reply {
    let r = agent()
        .post(&format!("{}{path}", srv.url()))
        .header("content-type", "application/json")
        .send(body)
        .expect("request");
    reply(r)
}

/// POST a JSON value to `path`.
pub fn post_json(srv: &Running, path: &str, body: &serde_json::Value) -> Reply {
    post(srv, path, body.to_string().as_bytes())
}

/// GET `path`.
pub fn get(srv: &Running, path: &str) -> Reply {
    let r = agent()
        .get(&format!("{}{path}", srv.url()))
        .call()
        .expect("request");
    reply(r)
}
