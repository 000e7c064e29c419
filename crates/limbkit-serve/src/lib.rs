//! `limbkit serve`: a local web app for designing a knee, over the same library entry point as
//! the CLI.
//!
//! The server is an edge like the CLI: it parses nothing of its own and computes nothing. Every
//! API route hands its JSON body to `limbkit::study::api::run_value` and answers with that run's
//! `json`, which is exactly the document `limbkit <command> --format json` prints for the same
//! input; a bad input is a 400 carrying the library's message (the text the CLI prints after
//! `error: `). The pages (plain HTML, CSS, JavaScript and SVG) are compiled into the binary
//! ([`assets`]): nothing is fetched from a CDN and the app works offline.
//!
//! Routes ([`router`]):
//! - `GET /` and the pages `/fourbar`, `/cycloid`, `/knee`, `/leg`, their `/assets/*`.
//! - `GET /api/v1/health` → `{"ok": true}`.
//! - `POST /api/v1/fourbar/analyze`, `/cycloid/design`, `/knee/study`, `/leg/simulate`,
//!   `/leg/optimize`, `/battery`: the command's body ([`routes`]); with `?files=1` the run's
//!   output files (report, plots, CAD) are kept in memory ([`store`]) under the id sent back in
//!   the `x-limbkit-run` header.
//! - `GET {route}/default` of the study routes: the built-in study
//!   (`Command::default_study`) as the JSON tables the route takes; the pages edit it and send
//!   it back (a non-empty body is a whole study file, not a patch of the default).
//! - `GET /api/v1/runs/{id}` (the file names) and `GET /api/v1/runs/{id}/files/{*name}`.
//!
//! Limits ([`limits`]): body caps (413), bounded concurrency (503 for the heavy routes when
//! full), work on tokio's blocking pool, cancellation when the client goes away, no request
//! ever touching the file system.

pub mod assets;
pub mod limits;
pub mod routes;
pub mod store;

mod error;
mod run;

use std::net::SocketAddr;
use std::sync::Arc;

pub use error::ApiError;
pub use limits::Limits;
pub use routes::router;

/// What a server shares between its requests: its limits, the admission semaphores and the
/// store of finished runs.
#[derive(Debug)]
pub struct State {
    /// The limits this server enforces.
    pub limits: Limits,
    heavy: Arc<tokio::sync::Semaphore>,
    light: Arc<tokio::sync::Semaphore>,
    pub(crate) light_waiting: std::sync::atomic::AtomicUsize,
    pub(crate) cancelled: std::sync::atomic::AtomicU64,
    pub(crate) store: store::Store,
}

impl State {
    /// A fresh state with `limits`.
    pub fn new(limits: Limits) -> Arc<Self> {
        Arc::new(Self {
            heavy: Arc::new(tokio::sync::Semaphore::new(limits.heavy_concurrency)),
            light: Arc::new(tokio::sync::Semaphore::new(limits.light_concurrency)),
            light_waiting: Default::default(),
            cancelled: Default::default(),
            store: store::Store::new(limits.stored_runs, limits.stored_bytes),
            limits,
        })
    }

    /// Runs whose client went away before the answer, so that their cancel flag was raised.
    pub fn cancelled_runs(&self) -> u64 {
        self.cancelled.load(std::sync::atomic::Ordering::Relaxed)
    }

    pub(crate) fn heavy_sem(&self) -> &Arc<tokio::sync::Semaphore> {
        &self.heavy
    }

    pub(crate) fn light_sem(&self) -> &Arc<tokio::sync::Semaphore> {
        &self.light
    }
}

/// `true` when `addr` is a loopback address (the default, and the only one `limbkit serve`
/// binds without a warning).
pub fn is_loopback(addr: &SocketAddr) -> bool {
    addr.ip().is_loopback()
}

/// Binds `addr` (port 0 picks a free port), calls `ready` with the bound address, then serves
/// until the process ends. Builds its own multi-threaded tokio runtime; this is what
/// `limbkit serve` calls.
///
/// # Errors
/// The OS error when the address cannot be bound or the runtime cannot start.
pub fn serve_blocking(
    addr: SocketAddr,
    limits: Limits,
    ready: impl FnOnce(SocketAddr),
) -> std::io::Result<()> {
    let rt = runtime()?;
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        ready(listener.local_addr()?);
        axum::serve(listener, router(State::new(limits))).await
    })
}

/// A server running on a background thread (for tests and embedding); stopped when dropped.
#[derive(Debug)]
pub struct Running {
    /// The bound address (`http://{addr}/`).
    pub addr: SocketAddr,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<std::io::Result<()>>>,
}

impl Running {
    /// The base URL, `http://127.0.0.1:PORT`.
    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Starts a server over `state` on `addr` (port 0 picks a free port) on a background thread and returns once
/// it listens.
///
/// # Errors
/// The OS error when the address cannot be bound or the runtime cannot start.
pub fn spawn(addr: SocketAddr, state: Arc<State>) -> std::io::Result<Running> {
    let listener = std::net::TcpListener::bind(addr)?;
    listener.set_nonblocking(true)?;
    let addr = listener.local_addr()?;
    let rt = runtime()?;
    let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
    let thread = std::thread::spawn(move || {
        rt.block_on(async move {
            let listener = tokio::net::TcpListener::from_std(listener)?;
            axum::serve(listener, router(state))
                .with_graceful_shutdown(async move {
                    let _ = stopped.await;
                })
                .await
        })
    });
    Ok(Running {
        addr,
        stop: Some(stop),
        thread: Some(thread),
    })
}

fn runtime() -> std::io::Result<tokio::runtime::Runtime> {
    tokio::runtime::Builder::new_multi_thread()
        .enable_io()
        .thread_name("limbkit-serve")
        .build()
}
