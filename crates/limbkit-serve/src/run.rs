//! The one call into the library: `limbkit::study::api::run_value`, with the request's cancel
//! flag. The four-bar analysis, the cycloid design, the battery, leg simulate and the knee
//! study do not look at the flag (they end on their own, in milliseconds to seconds); leg
//! optimize checks it between PSO generations.

use std::sync::atomic::AtomicBool;

use limbkit::optimize::pso::Control;
use limbkit::progress::NoProgress;
use limbkit::report::OutputSet;
use limbkit::study::api::{self, Command, Files};

/// Runs `cmd` on `body` and `files`: the JSON text of the CLI's `--format json` document and,
/// when `want_files`, the files `--out DIR` would write.
pub(crate) fn run(
    cmd: Command,
    body: &serde_json::Value,
    files: &Files,
    want_files: bool,
    cancel: &AtomicBool,
) -> Result<(String, Option<OutputSet>), limbkit::Error> {
    let control = Control {
        cancel: Some(cancel),
        progress: &NoProgress,
    };
    let run = api::run_value(cmd, body, files, control, want_files)?;
    let text = serde_json::to_string(&run.json)
        .map_err(|e| limbkit::Error::Internal(format!("cannot write the JSON document: {e}")))?;
    Ok((text, run.files))
}

/// The built-in study of `cmd` as the JSON tables a request body takes (POSTing it back runs
/// the default study), or `None` for a command without one.
pub(crate) fn default_tables(cmd: Command) -> Option<Result<serde_json::Value, String>> {
    let text = cmd.default_study()?;
    Some(
        toml::from_str::<toml::Value>(text)
            .map_err(|e| format!("the built-in {cmd} study is not TOML: {e}"))
            .and_then(|v| {
                serde_json::to_value(v).map_err(|e| format!("the built-in {cmd} study: {e}"))
            }),
    )
}
