//! Helpers shared by the CLI integration tests: run the built `limbkit` binary, read its
//! output, and make per-test scratch paths.

#![allow(dead_code)] // each test crate uses a subset

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the `limbkit` binary built for this test with `args`.
pub(crate) fn limbkit(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_limbkit"))
        .args(args)
        .output()
        .expect("run limbkit")
}

/// Standard error as text.
pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Standard output as text.
pub(crate) fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Standard output as one JSON document, whatever the exit status.
pub(crate) fn parse_json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).expect("stdout is one JSON document")
}

/// Standard output as one JSON document of a successful run.
pub(crate) fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    parse_json(o)
}

/// A scratch path `limbkit-{area}-{pid}-{tag}` in the temporary directory (the tag last, so
/// that it may carry a file extension), with anything left there by an earlier run removed.
pub(crate) fn tmp(area: &str, tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("limbkit-{area}-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let _ = std::fs::remove_file(&d);
    d
}
