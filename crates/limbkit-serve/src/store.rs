//! Output files of finished runs, kept in memory under an unguessable id, bounded in count and
//! bytes (oldest dropped first). Nothing is written to disk.

use std::collections::VecDeque;
use std::hash::{BuildHasher, Hasher};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use limbkit::report::OutputSet;

/// The stored runs of one server.
#[derive(Debug)]
pub struct Store {
    runs: Mutex<VecDeque<(String, Arc<OutputSet>, usize)>>,
    max_runs: usize,
    max_bytes: usize,
    counter: AtomicU64,
    salt: std::collections::hash_map::RandomState,
}

impl Store {
    /// An empty store keeping at most `max_runs` runs and `max_bytes` bytes.
    pub fn new(max_runs: usize, max_bytes: usize) -> Self {
        Self {
            runs: Mutex::new(VecDeque::new()),
            max_runs,
            max_bytes,
            counter: AtomicU64::new(0),
            salt: std::collections::hash_map::RandomState::new(),
        }
    }

    /// Keeps `files` and returns their id (32 hex digits), or `None` when the set alone is
    /// larger than the store.
    pub fn insert(&self, files: OutputSet) -> Option<String> {
        let bytes: usize = files
            .names()
            .filter_map(|n| files.get(n))
            .map(<[u8]>::len)
            .sum();
        if bytes > self.max_bytes || self.max_runs == 0 {
            return None;
        }
        let n = self.counter.fetch_add(1, Ordering::Relaxed);
        let id = format!("{:016x}{:016x}", self.hash(n, 1), self.hash(n, 2));
        let mut runs = self.runs.lock().ok()?;
        let mut total: usize = runs.iter().map(|r| r.2).sum::<usize>() + bytes;
        while runs.len() >= self.max_runs || total > self.max_bytes {
            match runs.pop_front() {
                Some(old) => total -= old.2,
                None => break,
            }
        }
        runs.push_back((id.clone(), Arc::new(files), bytes));
        Some(id)
    }

    /// The files of run `id`, if still kept.
    pub fn get(&self, id: &str) -> Option<Arc<OutputSet>> {
        let runs = self.runs.lock().ok()?;
        runs.iter().find(|r| r.0 == id).map(|r| Arc::clone(&r.1))
    }

    fn hash(&self, n: u64, lane: u64) -> u64 {
        let mut h = self.salt.build_hasher();
        h.write_u64(n);
        h.write_u64(lane);
        h.finish()
    }
}
