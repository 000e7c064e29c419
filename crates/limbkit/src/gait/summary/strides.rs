//! Step 5 of the pipeline: strides between consecutive heel strikes, each checked against the
//! [`StrideBounds`] and the unfilled gaps, its figures measured over the recorded samples and
//! its signals time-normalised ([`crate::gait::stride`]). No equation of the seed papers is
//! implemented here.

use super::{AnalysisOptions, StrideSummary};
use crate::gait::error::GaitError;
use crate::gait::events::HeelStrikeSpec;
use crate::gait::recording::Recording;
use crate::gait::stride::{self, ExcludedStride, StrideBounds};

/// A signal used by the analysis, per sample, in SI, with its output key and unit.
#[derive(Debug, Clone)]
pub(super) struct Signal {
    /// Output key stem (`knee`, `knee_speed`, `knee_moment`).
    pub key: String,
    /// What it is, for exclusion messages (`knee angle`).
    pub what: String,
    /// Output unit suffix (`deg`, `deg_s`, `n_m_per_kg`).
    pub unit_out: &'static str,
    /// Factor from SI to the output unit.
    pub to_out: f64,
    /// Samples (SI).
    pub values: Vec<f64>,
}

/// What the stride builder reads.
pub(super) struct Inputs<'a> {
    /// The recording (time axis).
    pub rec: &'a Recording,
    /// The bounds a stride must satisfy.
    pub bounds: &'a StrideBounds,
    /// Points of the normalised grid.
    pub n_points: usize,
    /// The signals, in output order.
    pub signals: &'a [Signal],
    /// Knee flexion per sample (rad).
    pub knee: &'a [f64],
    /// Unfilled gaps per source (`marker RHEE`), as time intervals (s).
    pub long_gaps: &'a [(String, Vec<(f64, f64)>)],
    /// Toe-offs (s).
    pub toe_offs: &'a [f64],
}

/// The strides of a recording: included ones with their normalised signals, excluded ones with
/// the reason.
pub(super) struct Split {
    /// Included strides, in time order.
    pub strides: Vec<StrideSummary>,
    /// Strides left out, with the reason.
    pub excluded: Vec<ExcludedStride>,
    /// Per signal (in [`Inputs::signals`] order), per included stride, the normalised curve.
    pub normalized: Vec<Vec<Vec<f64>>>,
}

/// Cuts the strides between consecutive heel strikes `hs`.
pub(super) fn split(inp: &Inputs<'_>, hs: &[f64]) -> Split {
    let mut out = Split {
        strides: Vec::new(),
        excluded: Vec::new(),
        normalized: vec![Vec::new(); inp.signals.len()],
    };
    for w in hs.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        match stride_summary(inp, t0, t1) {
            Ok(s) => {
                for (si, sig) in inp.signals.iter().enumerate() {
                    out.normalized[si].push(stride::normalize(
                        &inp.rec.time_s,
                        &sig.values,
                        t0,
                        t1,
                        inp.n_points,
                    ));
                }
                out.strides.push(s);
            }
            Err(reason) => out.excluded.push(ExcludedStride {
                t_start_s: t0,
                t_end_s: t1,
                duration_s: t1 - t0,
                reason,
            }),
        }
    }
    out
}

/// The figures of the stride from heel strike `t0` to `t1`, or why it is excluded: a duration
/// outside the bounds, fewer than 2 samples, an unfilled gap, a signal missing within it, or a
/// knee range of motion outside the bounds.
fn stride_summary(inp: &Inputs<'_>, t0: f64, t1: f64) -> Result<StrideSummary, String> {
    let (rec, b, knee) = (inp.rec, inp.bounds, inp.knee);
    let deg = 180.0 / std::f64::consts::PI;
    let dur = t1 - t0;
    if dur < b.min_duration_s || dur > b.max_duration_s {
        return Err(format!(
            "duration {dur:.3} s outside {}–{} s",
            b.min_duration_s, b.max_duration_s
        ));
    }
    let r = stride::sample_range(&rec.time_s, t0, t1);
    if r.len() < 2 {
        return Err("fewer than 2 samples".into());
    }
    if let Some((what, gaps)) = inp.long_gaps.iter().find_map(|(what, gaps)| {
        let g: Vec<&(f64, f64)> = gaps
            .iter()
            .filter(|(a, bb)| *a <= t1 && *bb >= t0)
            .collect();
        (!g.is_empty()).then(|| (what.clone(), g))
    }) {
        let (a, bb) = gaps[0];
        return Err(format!(
            "gap in {what} at {a:.3}–{bb:.3} s longer than {} s (not filled)",
            b.max_gap_s
        ));
    }
    if let Some(s) = inp.signals.iter().find(|s| {
        rec.time_s[r.clone()]
            .iter()
            .zip(&s.values[r.clone()])
            .any(|(_, v)| !v.is_finite())
    }) {
        return Err(format!("{} missing within the stride", s.what));
    }
    let ks = &knee[r.clone()];
    let kmin = ks.iter().copied().fold(f64::INFINITY, f64::min);
    let kmax = ks.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let rom = kmax - kmin;
    if rom < b.min_knee_rom_rad || rom > b.max_knee_rom_rad {
        return Err(format!(
            "knee range of motion {:.1}° outside {:.0}–{:.0}°",
            rom * deg,
            b.min_knee_rom_rad * deg,
            b.max_knee_rom_rad * deg
        ));
    }
    let toe_off = inp.toe_offs.iter().copied().find(|&t| t > t0 && t < t1);
    let (swing_start, swing_from) = match toe_off {
        Some(t) => (t, "toe-off"),
        None => (t0 + 0.5 * dur, "second half of stride"),
    };
    let mut peak = (f64::NEG_INFINITY, t0);
    for k in r.clone() {
        let t = rec.time_s[k];
        if t >= swing_start - 1e-9 && knee[k] > peak.0 {
            peak = (knee[k], t);
        }
    }
    let (mmin, mmax) = match inp.signals.iter().find(|s| s.key == "knee_moment") {
        Some(s) => {
            let m = &s.values[r.clone()];
            (
                Some(m.iter().copied().fold(f64::INFINITY, f64::min)),
                Some(m.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
            )
        }
        None => (None, None),
    };
    Ok(StrideSummary {
        trial: 0,
        t_start_s: t0,
        t_end_s: t1,
        duration_s: dur,
        toe_off_s: toe_off,
        stance_pct: toe_off.map(|t| (t - t0) / dur * 100.0),
        knee_min_deg: kmin * deg,
        knee_max_deg: kmax * deg,
        knee_rom_deg: rom * deg,
        peak_swing_knee_flexion_deg: peak.0 * deg,
        peak_swing_time_pct: (peak.1 - t0) / dur * 100.0,
        swing_from,
        knee_moment_min_n_m_per_kg: mmin,
        knee_moment_max_n_m_per_kg: mmax,
    })
}

/// The error for too few included strides: the heel strikes found, by which method, and why
/// each stride was excluded.
pub(super) fn too_few(
    split: &Split,
    opts: &AnalysisOptions,
    method: &HeelStrikeSpec,
    hs: &[f64],
) -> GaitError {
    let side = opts.side;
    let mut detail = format!(
        "{} {side} heel strike(s) found by {}",
        hs.len(),
        method.describe()
    );
    if !hs.is_empty() {
        let list: Vec<String> = hs.iter().map(|t| format!("{t:.3}")).collect();
        detail.push_str(&format!(" at {} s", list.join(", ")));
    }
    if hs.len() < 2 {
        detail.push_str("; a stride needs two consecutive heel strikes of the same side");
    }
    for e in &split.excluded {
        detail.push_str(&format!(
            "; stride {:.3}–{:.3} s excluded: {}",
            e.t_start_s, e.t_end_s, e.reason
        ));
    }
    GaitError::TooFewStrides {
        found: split.strides.len(),
        needed: opts.min_strides.max(1),
        detail,
    }
}
