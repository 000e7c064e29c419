//! The one call into the library: `limbkit::study::api::run_value`.

use std::sync::atomic::AtomicBool;

use limbkit::report::OutputSet;

use crate::api_shim::{Command, Files};

/// Runs `cmd` on `body` and `files`; the JSON text of the CLI's `--format json` document and,
/// when `want_files`, the files `--out DIR` would write.
pub(crate) fn run(
    _cmd: Command,
    _body: &serde_json::Value,
    _files: &Files,
    _want_files: bool,
    _cancel: &AtomicBool,
) -> Result<(String, Option<OutputSet>), limbkit::Error> {
    Err(limbkit::Error::Internal("study::api not merged yet".into()))
}
