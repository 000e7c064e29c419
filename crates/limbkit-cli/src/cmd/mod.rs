//! One module per subcommand: its arguments (clap derive) and its `run`, which turns them into
//! library types, calls the library and prints. Imports only [`crate::cli::common`].

pub(crate) mod battery;
pub(crate) mod chain;
pub(crate) mod cycloid;
pub(crate) mod fourbar;
pub(crate) mod gait;
pub(crate) mod knee;
pub(crate) mod leg;
pub(crate) mod motor;
pub(crate) mod optimize;
pub(crate) mod reproduce;
pub(crate) mod serve;
pub(crate) mod sweep;
