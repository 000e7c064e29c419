//! Results for people: plots, tables, the HTML report, and the output directory writer.
//!
//! * [`plot`]: line plots with unit-carrying axes, SVG and PNG (font shipped in `assets/fonts`).
//! * [`html`]: tables (CSV/HTML) and the self-contained `report.html`.
//! * [`output`]: an in-memory set of files written to `--out DIR` atomically.
//! * [`render`]: one SVG/PNG rendering helper for every figure and drawing.
//! * [`finite`]: the guard that every number of a result is finite before it is printed.
//! * [`sto`]: OpenSim storage files (`.sto`) of time series.
//!
//! This is the edge of the library: numeric modules return plain data, studies turn it into a
//! [`output::OutputSet`], and only [`output::write_dir`] touches the file system.

pub mod finite;
pub mod html;
pub mod output;
pub mod plot;
pub mod render;
pub mod sto;

pub use html::{Block, Report, Section, Table, fmt_num};
pub use output::{OutputError, OutputSet};
pub use plot::{Axis, Band, Colors, Figure, PlotError, Rgb, Series, Stack, Style};
pub use render::{render_png, render_svg};
