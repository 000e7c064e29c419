//! The limits a server enforces, with their defaults and why.
//!
//! - **Body size.** A route's body is read up to its cap and refused with 413 and a message
//!   beyond it: [`Limits::upload_body_bytes`] (20 MiB) for the knee study, whose body may carry
//!   a gait recording as base64 (so a recording of up to ~15 MiB), [`Limits::small_body_bytes`]
//!   (64 KiB) for every other route, whose body is a handful of flags or a study file's
//!   tables. The library's own limits (`limbkit::limits`: samples, particles, generations, file
//!   bytes) apply on top, exactly as in the CLI.
//! - **Concurrency.** The heavy routes (knee study, leg simulate, leg optimize) take a permit of
//!   a semaphore of [`Limits::heavy_concurrency`] permits (one per core) without waiting: when
//!   all are taken the answer is 503 with `retry-after: 1`, not a queue, so a user who clicks
//!   "run" twice learns at once that the machine is busy instead of waiting behind an invisible
//!   queue. The light routes (four-bar analyze, cycloid design, battery: milliseconds each)
//!   queue on a semaphore of [`Limits::light_concurrency`] permits, so a burst of slider moves
//!   is served in order; beyond [`Limits::light_queue`] waiting requests they too answer 503.
//!   All work runs on tokio's blocking pool (`spawn_blocking`), never on the async workers.
//! - **Stored runs.** Output files of runs asked for with `?files=1` stay in memory (never on
//!   disk), at most [`Limits::stored_runs`] runs and [`Limits::stored_bytes`] bytes; the oldest
//!   run is dropped first.

/// The limits of one server (see the module docs for the defaults and their reasons).
#[derive(Debug, Clone)]
pub struct Limits {
    /// Largest request body of the upload route (`/api/v1/knee/study`), in bytes.
    pub upload_body_bytes: usize,
    /// Largest request body of every other route, in bytes.
    pub small_body_bytes: usize,
    /// Heavy runs at once; more are refused with 503.
    pub heavy_concurrency: usize,
    /// Light runs at once; more wait.
    pub light_concurrency: usize,
    /// Light requests waiting at once; more are refused with 503.
    pub light_queue: usize,
    /// Runs whose output files are kept.
    pub stored_runs: usize,
    /// Bytes of output files kept over all stored runs.
    pub stored_bytes: usize,
}

impl Default for Limits {
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self {
            upload_body_bytes: 20 * 1024 * 1024,
            small_body_bytes: 64 * 1024,
            heavy_concurrency: cores,
            light_concurrency: 2 * cores,
            light_queue: 256,
            stored_runs: 16,
            stored_bytes: 256 * 1024 * 1024,
        }
    }
}

/// A byte count for messages: `64 KiB`, `20 MiB`.
pub(crate) fn fmt_bytes(n: usize) -> String {
    if n >= 1024 * 1024 && n % (1024 * 1024) == 0 {
        format!("{} MiB", n / (1024 * 1024))
    } else if n >= 1024 && n % 1024 == 0 {
        format!("{} KiB", n / 1024)
    } else {
        format!("{n} bytes")
    }
}
