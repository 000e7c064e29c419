//! Progress reporting for long work, without tying the library to a terminal.
//!
//! Long-running routines (optimizer repeats, design sweeps, whole studies) take a
//! `&dyn Progress`; the CLI passes an `indicatif` bar on stderr, tests and library users pass
//! [`NoProgress`]. Implementations must be cheap and thread-safe: `inc` may be called from rayon
//! workers.

/// Receives progress of one piece of work at a time.
pub trait Progress: Sync {
    /// Work named `label` begins, with `total` units to do (0 if unknown).
    fn start(&self, label: &str, total: u64);
    /// `n` more units are done.
    fn inc(&self, n: u64);
    /// The current piece of work is finished.
    fn finish(&self);
}

/// A [`Progress`] that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _label: &str, _total: u64) {}
    fn inc(&self, _n: u64) {}
    fn finish(&self) {}
}
