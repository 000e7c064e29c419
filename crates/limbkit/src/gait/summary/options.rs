//! The options of the pipeline on a recording, [`AnalysisOptions`]: side, columns, markers,
//! heel-strike method, low-pass, grid points, stride bounds, subject mass. No equation of the seed papers is
//! implemented here.

use super::ColumnSpec;
use crate::gait::Side;
use crate::gait::angles::MarkerSpec;
use crate::gait::events::HeelStrikeSpec;
use crate::gait::filter::LowPass;
use crate::gait::stride::{DEFAULT_POINTS, StrideBounds};

/// Options of [`super::analyze`] on a recording, with every default filled in (built from a
/// [`crate::gait::GaitOptions`] by [`crate::gait::GaitOptions::analysis`], or directly).
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    /// The leg to analyse.
    pub side: Side,
    /// Explicit columns.
    pub columns: Vec<ColumnSpec>,
    /// Markers to compute angles from.
    pub markers: Option<MarkerSpec>,
    /// How to find heel strikes; `None` = events stored in the file, if any.
    pub heel_strike: Option<HeelStrikeSpec>,
    /// Zero-phase low-pass; `None` = no filtering.
    pub lowpass: Option<LowPass>,
    /// Points per normalised stride (≥ 2; default 101).
    pub n_points: usize,
    /// Stride bounds and the longest fillable gap.
    pub bounds: StrideBounds,
    /// Fewest included strides accepted (default 1).
    pub min_strides: usize,
    /// Body mass of the recorded subject (kg), dividing moment columns in N·m to N·m/kg;
    /// `None` = moment columns must be per kg.
    pub subject_mass_kg: Option<f64>,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            side: Side::Right,
            columns: Vec::new(),
            markers: None,
            heel_strike: None,
            lowpass: None,
            n_points: DEFAULT_POINTS,
            bounds: StrideBounds::default(),
            min_strides: 1,
            subject_mass_kg: None,
        }
    }
}
