//! `limbkit serve`: the local web app (the `limbkit-serve` crate) on a port of this machine.

use std::net::{IpAddr, SocketAddr};

use clap::Args;

use crate::cli::common::CliError;

/// Arguments of `limbkit serve`.
#[derive(Debug, Args)]
pub(crate) struct ServeArgs {
    /// TCP port; 0 picks a free one. The URL is printed on stdout as one line.
    #[arg(long, default_value_t = 8765)]
    pub port: u16,
    /// Address to listen on. Anything but loopback exposes the app (and its results) to the
    /// network, without authentication: a warning is printed.
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: IpAddr,
    /// Open the app in the desktop's browser (`xdg-open`, `open` on macOS).
    #[arg(long)]
    pub open: bool,
}

pub(crate) fn run(args: &ServeArgs) -> Result<(), CliError> {
    let addr = SocketAddr::new(args.bind, args.port);
    if !limbkit_serve::is_loopback(&addr) {
        eprintln!(
            "warning: --bind {} is not a loopback address: anyone who can reach this machine can use the app and download its results (there is no authentication)",
            args.bind
        );
    }
    let open = args.open;
    limbkit_serve::serve_blocking(addr, limbkit_serve::Limits::default(), |bound| {
        let host = if bound.ip().is_unspecified() {
            SocketAddr::new(IpAddr::from([127, 0, 0, 1]), bound.port())
        } else {
            bound
        };
        let url = format!("http://{host}/");
        outln!("{url}");
        // The URL is the line tests and scripts wait for: flush it now, not at exit.
        let _ = crate::cli::common::finish_stdout();
        eprintln!("limbkit serve: listening on {bound}; Ctrl-C stops");
        if open {
            open_browser(&url);
        }
    })
    .map_err(|e| CliError::Input(format!("cannot serve on {addr}: {e}")))
}

fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener).arg(url).spawn() {
        eprintln!("warning: --open: cannot start {opener}: {e}; open {url} yourself");
    }
}
