//! The end of the pipeline: mean ± SD curves over the included strides on the normalised grid
//! (seed000.fig6: knee angle and angular speed, plus hip, ankle and moments where given), the
//! per-stride means, and the [`DesignTargets`] in SI (the knee moment demand measured when the
//! recording has knee moments per kg, else the walking range of seed 000's introduction).

use super::result::mean_sd;
use super::strides::Signal;
use super::{
    Curves, DesignTargets, MeanCurve, MomentDemand, MomentSource, PeriodicCurve, StrideSummary,
};
use crate::gait::recording::Side;

/// Mean ± SD (sample SD, n − 1) of each signal at each of the `n` grid points, in the output
/// units; `normalized[signal][stride]` are the normalised curves of the included strides.
pub(super) fn mean_curves(signals: &[Signal], normalized: &[Vec<Vec<f64>>], n: usize) -> Curves {
    let mut curves = Vec::new();
    for (si, s) in signals.iter().enumerate() {
        let rows = &normalized[si];
        let mut mean = Vec::with_capacity(n);
        let mut sd = Vec::with_capacity(n);
        for i in 0..n {
            let col: Vec<f64> = rows.iter().map(|r| r[i] * s.to_out).collect();
            let (m, d) = mean_sd(&col);
            mean.push(m);
            sd.push(d);
        }
        curves.push(MeanCurve {
            key: s.key.clone(),
            unit: s.unit_out,
            mean,
            sd,
        });
    }
    let pct: Vec<f64> = (0..n).map(|i| 100.0 * i as f64 / (n - 1) as f64).collect();
    Curves { pct, curves }
}

/// Mean and SD over the included strides of their figures.
pub(super) struct StrideFigures {
    /// Knee range of motion (deg).
    pub knee_rom: (f64, Option<f64>),
    /// Peak swing knee flexion (deg).
    pub peak_swing: (f64, Option<f64>),
    /// Stride duration (s).
    pub duration: (f64, Option<f64>),
    /// Mean stance share (%), if every stride has a toe-off.
    pub stance_mean_pct: Option<f64>,
}

impl StrideFigures {
    /// The figures of `strides`.
    pub(super) fn of(strides: &[StrideSummary]) -> Self {
        let knee_rom = mean_sd(&strides.iter().map(|s| s.knee_rom_deg).collect::<Vec<_>>());
        let peak_swing = mean_sd(
            &strides
                .iter()
                .map(|s| s.peak_swing_knee_flexion_deg)
                .collect::<Vec<_>>(),
        );
        let duration = mean_sd(&strides.iter().map(|s| s.duration_s).collect::<Vec<_>>());
        let stances: Vec<f64> = strides.iter().filter_map(|s| s.stance_pct).collect();
        let stance_mean_pct = (stances.len() == strides.len()).then(|| mean_sd(&stances).0);
        Self {
            knee_rom,
            peak_swing,
            duration,
            stance_mean_pct,
        }
    }
}

/// The design targets of a summary of `source`: the knee curve and speed (SI) over a cycle of
/// `cycle_time_s` (the mean stride), and the knee moment demand.
pub(super) fn design_targets(
    source: &str,
    side: Side,
    curves: &Curves,
    strides: &[StrideSummary],
    channels_used: &[(String, String)],
    cycle_time_s: f64,
) -> DesignTargets {
    let deg = 180.0 / std::f64::consts::PI;
    let kc = curves.get("knee").expect("the knee curve always exists");
    let ks = curves
        .get("knee_speed")
        .expect("the knee speed curve always exists");
    let rad = |v: &[f64]| v.iter().map(|x| x / deg).collect::<Vec<_>>();
    let rad_sd = |v: &[Option<f64>]| {
        v.iter()
            .map(|x| x.map(|y| y / deg))
            .collect::<Option<Vec<f64>>>()
    };
    let knee_moment = match (curves.get("knee_moment"), strides.first()) {
        (Some(_), Some(_)) => measured_demand(source, strides, channels_used),
        _ => MomentDemand::normative_walking(),
    };
    DesignTargets {
        source: format!("{source} ({side} leg, {} strides)", strides.len()),
        n_strides: strides.len(),
        knee: PeriodicCurve {
            unit: "rad",
            pct: curves.pct.clone(),
            values: rad(&kc.mean),
            sd: rad_sd(&kc.sd),
            cycle_time_s: Some(cycle_time_s),
        },
        knee_speed: Some(PeriodicCurve {
            unit: "rad/s",
            pct: curves.pct.clone(),
            values: rad(&ks.mean),
            sd: rad_sd(&ks.sd),
            cycle_time_s: Some(cycle_time_s),
        }),
        knee_moment,
    }
}

/// The measured knee moment demand: mean, smallest and largest over the strides of the
/// per-stride peak |knee moment| (N·m/kg).
fn measured_demand(
    source: &str,
    strides: &[StrideSummary],
    channels_used: &[(String, String)],
) -> MomentDemand {
    let peaks: Vec<f64> = strides
        .iter()
        .map(|s| {
            s.knee_moment_min_n_m_per_kg
                .unwrap_or(0.0)
                .abs()
                .max(s.knee_moment_max_n_m_per_kg.unwrap_or(0.0).abs())
        })
        .collect();
    let column = channels_used
        .iter()
        .find(|(k, _)| k == "knee_moment")
        .map_or(String::new(), |c| c.1.clone());
    MomentDemand {
        peak_n_m_per_kg: mean_sd(&peaks).0,
        low_n_m_per_kg: peaks.iter().copied().fold(f64::INFINITY, f64::min),
        high_n_m_per_kg: peaks.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        source: MomentSource::Measured {
            dataset: format!("{source}, {column}"),
            n_strides: strides.len(),
        },
    }
}
