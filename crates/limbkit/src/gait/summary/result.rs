//! What the pipeline returns: [`GaitSummary`] with its per-stride figures ([`StrideSummary`])
//! and mean ± SD curves over the gait cycle ([`Curves`], seed000.fig6). SD is the sample standard
//! deviation (n − 1), undefined for one stride.

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use super::DesignTargets;
use crate::gait::Side;
use crate::gait::angles::HipReference;
use crate::gait::error::spell_references;
use crate::gait::stride::ExcludedStride;

/// One stride's figures (angles in degrees, times in seconds).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrideSummary {
    /// The trial it comes from: an index into [`GaitSummary::trials`] (0 for one recording).
    pub trial: usize,
    /// Heel strike that starts the stride (s, on its trial's time axis).
    pub t_start_s: f64,
    /// Next heel strike of the same side (s).
    pub t_end_s: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// Toe-off within the stride (s), if known.
    pub toe_off_s: Option<f64>,
    /// Stance as a share of the stride (%), if the toe-off is known.
    pub stance_pct: Option<f64>,
    /// Smallest knee flexion over the stride's samples (deg).
    pub knee_min_deg: f64,
    /// Largest knee flexion (deg).
    pub knee_max_deg: f64,
    /// knee_max − knee_min (deg).
    pub knee_rom_deg: f64,
    /// Largest knee flexion in swing (deg).
    pub peak_swing_knee_flexion_deg: f64,
    /// Its time as a share of the stride (%).
    pub peak_swing_time_pct: f64,
    /// Where swing was taken from: `"toe-off"` or `"second half of stride"`.
    pub swing_from: &'static str,
    /// Most negative (extension) knee moment (N·m/kg), if moments are given.
    pub knee_moment_min_n_m_per_kg: Option<f64>,
    /// Most positive (flexion) knee moment (N·m/kg), if moments are given.
    pub knee_moment_max_n_m_per_kg: Option<f64>,
}

/// Mean ± SD of one signal over the included strides, on the normalised grid.
#[derive(Debug, Clone, PartialEq)]
pub struct MeanCurve {
    /// Output key stem (`knee`, `knee_speed`, `knee_moment`).
    pub key: String,
    /// Output unit suffix (`deg`, `deg_s`, `n_m_per_kg`).
    pub unit: &'static str,
    /// Mean at each grid point, in the output unit.
    pub mean: Vec<f64>,
    /// SD at each grid point (output unit); `None` with fewer than 2 strides.
    pub sd: Vec<Option<f64>>,
}

/// The mean ± SD curves, serialised as `{"pct": […], "knee_mean_deg": […], "knee_sd_deg": […], …}`.
#[derive(Debug, Clone, PartialEq)]
pub struct Curves {
    /// Gait-cycle percentages of the grid.
    pub pct: Vec<f64>,
    /// One entry per signal, in a stable order (knee, hip, ankle; angle, speed, moment).
    pub curves: Vec<MeanCurve>,
}

impl Curves {
    /// The curve with key `key` (`knee`, `knee_speed`, …).
    pub fn get(&self, key: &str) -> Option<&MeanCurve> {
        self.curves.iter().find(|c| c.key == key)
    }
}

impl Serialize for Curves {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(1 + 2 * self.curves.len()))?;
        m.serialize_entry("pct", &self.pct)?;
        for c in &self.curves {
            m.serialize_entry(&format!("{}_mean_{}", c.key, c.unit), &c.mean)?;
            m.serialize_entry(&format!("{}_sd_{}", c.key, c.unit), &c.sd)?;
        }
        m.end()
    }
}

/// The result of [`crate::gait::summarize`] (and [`super::analyze`]): what `limbkit gait
/// summarize` prints as JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitSummary {
    /// The input file (or the name of the set of trials).
    pub source: String,
    /// The recordings the strides come from, in order (one for a single file, none for a
    /// normative table).
    pub trials: Vec<String>,
    /// The leg analysed.
    pub side: Side,
    /// Sample rate of the recording (Hz), or `null` for a normative table (no recording).
    pub sample_rate_hz: Option<f64>,
    /// Low-pass cutoff (Hz, −3 dB of the zero-phase filter), or `null` if not filtered.
    pub lowpass_hz: Option<f64>,
    /// Longest gap filled by interpolation (s).
    pub max_gap_s: f64,
    /// How heel strikes were found.
    pub heel_strike_method: String,
    /// Where each angle came from (`"knee": "markers RGTRO, RLEK, RLM"`, …), serialised as an
    /// object.
    #[serde(serialize_with = "pairs_as_map")]
    pub channels: Vec<(String, String)>,
    /// What "hip" is measured against, if computed from markers.
    pub hip_reference: Option<HipReference>,
    /// Heel strikes found (s), of every trial in trial order.
    pub heel_strikes_s: Vec<f64>,
    /// Toe-offs found (s), of every trial in trial order.
    pub toe_offs_s: Vec<f64>,
    /// Included strides.
    pub strides: Vec<StrideSummary>,
    /// Strides left out, with the reason.
    pub excluded_strides: Vec<ExcludedStride>,
    /// Number of included strides.
    pub n_strides: usize,
    /// Mean knee RoM over strides (deg); `null` for a normative table (no strides).
    pub knee_rom_mean_deg: Option<f64>,
    /// SD of the knee RoM (deg); `null` for one stride.
    pub knee_rom_sd_deg: Option<f64>,
    /// Mean peak swing knee flexion over strides (deg); `null` for a normative table.
    pub peak_swing_knee_flexion_mean_deg: Option<f64>,
    /// Its SD (deg).
    pub peak_swing_knee_flexion_sd_deg: Option<f64>,
    /// Mean stride duration (s).
    pub stride_duration_mean_s: f64,
    /// Its SD (s).
    pub stride_duration_sd_s: Option<f64>,
    /// Mean stance share (%), if toe-offs are known.
    pub stance_mean_pct: Option<f64>,
    /// Mean ± SD curves.
    pub curves: Curves,
    /// Targets for the design modules (SI).
    pub design_targets: DesignTargets,
    /// Things the user should know (assumptions taken, signals not found).
    pub warnings: Vec<String>,
}

fn pairs_as_map<S: Serializer>(v: &[(String, String)], s: S) -> Result<S::Ok, S::Error> {
    let mut m = s.serialize_map(Some(v.len()))?;
    for (k, x) in v {
        m.serialize_entry(k, x)?;
    }
    m.end()
}

/// Mean and sample standard deviation (n − 1) of `v`; the SD is `None` for fewer than 2
/// values, the mean NaN for none.
pub(super) fn mean_sd(v: &[f64]) -> (f64, Option<f64>) {
    let n = v.len();
    if n == 0 {
        return (f64::NAN, None);
    }
    let m = v.iter().sum::<f64>() / n as f64;
    if n < 2 {
        return (m, None);
    }
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1) as f64;
    (m, Some(var.sqrt()))
}

impl GaitSummary {
    /// The summary with the options its warnings name spelled by `spell` (as
    /// [`crate::gait::GaitError::spell_options`] does for an error: `` `cycle_time` `` →
    /// `--cycle-time` on the command line).
    #[must_use]
    pub fn spell_options(mut self, spell: impl Fn(&str) -> String) -> Self {
        for w in &mut self.warnings {
            *w = spell_references(w, &spell);
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sd_is_the_sample_sd() {
        let (m, s) = mean_sd(&[1.0, 2.0, 3.0, 4.0]);
        assert!((m - 2.5).abs() < 1e-15);
        assert!((s.unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean_sd(&[1.0]).1, None);
    }
}
