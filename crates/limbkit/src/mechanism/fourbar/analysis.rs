//! Everything `limbkit fourbar analyze` reports about one linkage, as plain data: Grashof
//! class, exact input range, swings, transmission range, per-pose angles and ratios, and the
//! knee torque from a crank torque (seed 000 Eqs 5–19, seed000.eq5 … seed000.eq19; ERRATA.md
//! items 5, 7, 8).
//!
//! [`Analysis`] serializes to the JSON documented for the CLI: angles in rad wrapped to
//! (−π, π], lengths in mm (`*_mm`), torque in N·m (`*_nm`); a pose that does not assemble has
//! `"assembled": false` and `null` angles and ratios; a ratio that is infinite at a toggle is
//! `null` with the toggle flag set. Its tables and figures are here; the files of
//! `limbkit fourbar analyze --out` (curves as CSV, plots, the linkage drawing, the dimension
//! table and `report.html`) are built by the study layer, `crate::study::fourbar::analyze`.

use serde::Serialize;

use super::curves::{CURVE_POINTS, curve_figures, dense_curves};
use super::draw;
use super::grashof::InputRangeRecord;
use super::knee::{KneeSweep, Output, Swing};
use super::{
    Branch, Flexion, FourBar, FourBarError, Grashof, KneeLink, KneeLinkage, KneeMap, KneeState,
    wrap_angle,
};
use crate::report::{Figure, Table, fmt_num};

/// What to analyse, beyond the geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    /// Assembly branch.
    pub branch: Branch,
    /// Knee link, straight-knee angle and flexion sense.
    pub knee: KneeMap,
    /// Efficiency η applied to torque (1 = lossless).
    pub efficiency: f64,
    /// Transmission-angle limit (rad).
    pub mu_min: f64,
    /// Toggle tolerance (rad).
    pub toggle_tolerance: f64,
    /// Crank torque (N·m), for the knee torque; `None` for ratios only.
    pub input_torque: Option<f64>,
    /// Crank angles of the pose table (rad).
    pub theta1: Vec<f64>,
}

impl Default for AnalysisOptions {
    /// Plus branch, knee = coupler angle (raw), η = 1, μ_min = 40°, 1° toggle tolerance, no
    /// torque, 36 crank angles every 10°.
    fn default() -> Self {
        Self {
            branch: Branch::Plus,
            knee: KneeMap::raw(KneeLink::Coupler),
            efficiency: 1.0,
            mu_min: super::knee::DEFAULT_MU_MIN,
            toggle_tolerance: super::knee::DEFAULT_TOGGLE_TOLERANCE,
            input_torque: None,
            theta1: KneeSweep::uniform_angles(36),
        }
    }
}

/// The link dimensions in mm and the ground angle in rad.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkageRecord {
    /// Crank r1 (mm).
    pub r1_mm: f64,
    /// Coupler r2 (mm).
    pub r2_mm: f64,
    /// Rocker r3 (mm).
    pub r3_mm: f64,
    /// Ground rb = r4 (mm).
    pub rb_mm: f64,
    /// Ground angle θ0 = q0 (rad).
    pub theta0_rad: f64,
}

impl From<&FourBar> for LinkageRecord {
    fn from(f: &FourBar) -> Self {
        Self {
            r1_mm: f.r1() * 1e3,
            r2_mm: f.r2() * 1e3,
            r3_mm: f.r3() * 1e3,
            rb_mm: f.rb() * 1e3,
            theta0_rad: f.theta0(),
        }
    }
}

/// One pose of the table. Angles in rad, ratios dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PoseRecord {
    /// Crank angle θ1 (rad, wrapped).
    pub theta1: f64,
    /// The loop closes at this crank angle.
    pub assembled: bool,
    /// Coupler angle θ2 (rad).
    pub theta2: Option<f64>,
    /// Rocker angle θ3 (rad).
    pub theta3: Option<f64>,
    /// Transmission angle μ (rad, [0, π]).
    pub mu: Option<f64>,
    /// Knee angle (rad, flexion positive).
    pub knee_angle: Option<f64>,
    /// d(knee angle)/dθ1 for the chosen knee link and sense.
    pub velocity_ratio: Option<f64>,
    /// τ_knee/τ1 by virtual work, with η, signed in the flexion sense.
    pub torque_ratio: Option<f64>,
    /// The paper's Eq 19 ratio η·(r3/r1)·cos(θ2 − θ3 − π/2) (the paper's approximation,
    /// seed000.eq19).
    pub torque_ratio_eq19: Option<f64>,
    /// dθ2/dθ1.
    pub dtheta2_dtheta1: Option<f64>,
    /// dθ3/dθ1.
    pub dtheta3_dtheta1: Option<f64>,
    /// Knee torque (N·m) for the given crank torque.
    pub knee_torque_nm: Option<f64>,
    /// min(μ, π − μ) below μ_min.
    pub low_transmission: bool,
    /// Within the toggle tolerance of an input dead point.
    pub input_dead_point: bool,
    /// Within the toggle tolerance of an output toggle.
    pub output_toggle: bool,
}

impl PoseRecord {
    /// The record of `state` at `theta1` (rad) for crank torque `tau_in` (N·m).
    pub fn new(theta1: f64, state: Option<&KneeState>, tau_in: Option<f64>) -> Self {
        match state {
            None => Self {
                theta1: wrap_angle(theta1),
                assembled: false,
                theta2: None,
                theta3: None,
                mu: None,
                knee_angle: None,
                velocity_ratio: None,
                torque_ratio: None,
                torque_ratio_eq19: None,
                dtheta2_dtheta1: None,
                dtheta3_dtheta1: None,
                knee_torque_nm: None,
                low_transmission: false,
                input_dead_point: false,
                output_toggle: false,
            },
            Some(s) => Self {
                theta1: s.assembly.theta1,
                assembled: true,
                theta2: Some(s.assembly.theta2),
                theta3: Some(s.assembly.theta3),
                mu: Some(s.mu),
                knee_angle: Some(s.knee_angle),
                velocity_ratio: s.velocity_ratio,
                torque_ratio: s.torque_ratio,
                torque_ratio_eq19: Some(s.torque_ratio_eq19),
                dtheta2_dtheta1: s.dtheta2_dtheta1,
                dtheta3_dtheta1: s.dtheta3_dtheta1,
                knee_torque_nm: tau_in.and_then(|t| s.knee_torque(t)),
                low_transmission: s.low_transmission,
                input_dead_point: s.input_dead_point,
                output_toggle: s.output_toggle,
            },
        }
    }
}

/// A [`Swing`] in rad and deg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SwingRecord {
    /// Smallest value (rad).
    pub min_rad: f64,
    /// Largest value (rad, = min + range).
    pub max_rad: f64,
    /// Range (rad).
    pub range_rad: f64,
    /// Range (deg).
    pub range_deg: f64,
    /// Crank angle at the minimum (rad).
    pub theta1_at_min_rad: f64,
    /// Crank angle at the maximum (rad).
    pub theta1_at_max_rad: f64,
    /// The angle turns fully.
    pub full_turn: bool,
}

impl From<&Swing> for SwingRecord {
    fn from(s: &Swing) -> Self {
        Self {
            min_rad: s.min,
            max_rad: s.max,
            range_rad: s.range,
            range_deg: s.range.to_degrees(),
            theta1_at_min_rad: s.theta1_at_min,
            theta1_at_max_rad: s.theta1_at_max,
            full_turn: s.full_turn,
        }
    }
}

/// Exact ranges over every assembling crank angle of the branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RangesRecord {
    /// Coupler angle θ2, one entry per connected crank motion.
    pub theta2: Vec<SwingRecord>,
    /// Rocker angle θ3.
    pub theta3: Vec<SwingRecord>,
    /// Knee angle.
    pub knee_angle: Vec<SwingRecord>,
    /// Smallest transmission angle (rad).
    pub mu_min_rad: f64,
    /// Largest transmission angle (rad).
    pub mu_max_rad: f64,
}

/// The analysis of one knee linkage.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    /// Dimensions.
    pub linkage: LinkageRecord,
    /// Assembly branch.
    pub branch: Branch,
    /// Link carrying the shank.
    pub knee_link: KneeLink,
    /// Knee-link angle at the straight knee (rad).
    pub knee_zero_rad: f64,
    /// Flexion sense of the knee link.
    pub knee_flexion: Flexion,
    /// Efficiency η applied to both torque ratios.
    pub efficiency: f64,
    /// Transmission-angle limit (rad).
    pub mu_limit_rad: f64,
    /// Toggle tolerance (rad).
    pub toggle_tolerance_rad: f64,
    /// Crank torque (N·m), if given.
    pub input_torque_nm: Option<f64>,
    /// Grashof's criterion.
    pub grashof: Grashof,
    /// Exact input range.
    pub input_range: InputRangeRecord,
    /// Exact swings and the transmission range.
    pub ranges: RangesRecord,
    /// The pose table.
    pub poses: Vec<PoseRecord>,
    /// Largest loop-closure residual over the poses and the dense curves (mm).
    pub max_loop_residual_mm: f64,
    /// The knee linkage analysed.
    #[serde(skip)]
    pub knee_linkage: KneeLinkage,
    /// The dense curves: [`CURVE_POINTS`] crank angles over each assembling interval (the full
    /// turn for a crank), crank angles unwrapped from the interval start.
    #[serde(skip)]
    pub curves: Vec<KneeSweep>,
}

/// Analyses `fourbar` with `opts`.
///
/// # Errors
/// [`FourBarError::NeverAssembles`] if the linkage assembles nowhere; [`FourBarError::Setting`]
/// and [`FourBarError::NotFinite`] for invalid options.
pub fn analyze(fourbar: &FourBar, opts: &AnalysisOptions) -> Result<Analysis, FourBarError> {
    let kl = KneeLinkage::new(*fourbar, opts.branch, opts.knee)?
        .with_efficiency(opts.efficiency)?
        .with_mu_min(opts.mu_min)?
        .with_toggle_tolerance(opts.toggle_tolerance)?;
    if let Some(t) = opts.input_torque
        && !t.is_finite()
    {
        return Err(FourBarError::NotFinite {
            field: "input_torque",
            value: t,
        });
    }
    if let Some(t) = opts.input_torque
        && t < 0.0
    {
        return Err(FourBarError::Setting {
            field: "input_torque",
            value: format!("{t} N m"),
            reason: "give the crank torque's magnitude, >= 0 N m (the knee torque takes the sign of the torque ratio)",
        });
    }
    if opts.theta1.len() > crate::limits::MAX_SWEEP_POINTS {
        return Err(FourBarError::Setting {
            field: "theta1",
            value: format!("{} crank angles", opts.theta1.len()),
            reason: "at most 1,000,000 crank angles (limits::MAX_SWEEP_POINTS)",
        });
    }
    if let Some(&t) = opts.theta1.iter().find(|t| !t.is_finite()) {
        return Err(FourBarError::NotFinite {
            field: "theta1",
            value: t,
        });
    }
    let sweep = kl.sweep(&opts.theta1);
    let poses = sweep
        .theta1
        .iter()
        .zip(&sweep.states)
        .map(|(&t, s)| PoseRecord::new(t, s.as_ref(), opts.input_torque))
        .collect();
    let curves = dense_curves(&kl, CURVE_POINTS);
    let curve_residual = curves
        .iter()
        .map(|c| c.max_loop_residual(fourbar))
        .fold(0.0, f64::max);
    let rec = |o: Output| kl.swings(o).iter().map(SwingRecord::from).collect();
    let (mu_lo, mu_hi) = kl.mu_range();
    Ok(Analysis {
        linkage: fourbar.into(),
        branch: opts.branch,
        knee_link: opts.knee.link,
        knee_zero_rad: opts.knee.zero,
        knee_flexion: opts.knee.flexion,
        efficiency: opts.efficiency,
        mu_limit_rad: opts.mu_min,
        toggle_tolerance_rad: opts.toggle_tolerance,
        input_torque_nm: opts.input_torque,
        grashof: fourbar.grashof(),
        input_range: (&fourbar.input_range()).into(),
        ranges: RangesRecord {
            theta2: rec(Output::Coupler),
            theta3: rec(Output::Rocker),
            knee_angle: rec(Output::Knee),
            mu_min_rad: mu_lo,
            mu_max_rad: mu_hi,
        },
        poses,
        max_loop_residual_mm: sweep.max_loop_residual(fourbar).max(curve_residual) * 1e3,
        knee_linkage: kl,
        curves,
    })
}

fn deg(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| fmt_num(x.to_degrees(), sig))
}

fn num(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "∞".to_string(), |x| fmt_num(x, sig))
}

impl Analysis {
    /// The pose table for people: angles in degrees.
    pub fn pose_table(&self) -> Table {
        let mut t = Table::new([
            "theta1_deg",
            "theta2_deg",
            "theta3_deg",
            "knee_angle_deg",
            "mu_deg",
            "velocity_ratio",
            "torque_ratio",
            "torque_ratio_eq19",
            "knee_torque_nm",
            "flags",
        ]);
        for p in &self.poses {
            if !p.assembled {
                t.push([
                    fmt_num(p.theta1.to_degrees(), 5),
                    "does not assemble".into(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                ]);
                continue;
            }
            let mut flags = Vec::new();
            if p.low_transmission {
                flags.push("mu<limit");
            }
            if p.input_dead_point {
                flags.push("input dead point");
            }
            if p.output_toggle {
                flags.push("output toggle");
            }
            t.push([
                fmt_num(p.theta1.to_degrees(), 5),
                deg(p.theta2, 5),
                deg(p.theta3, 5),
                deg(p.knee_angle, 5),
                deg(p.mu, 4),
                num(p.velocity_ratio, 5),
                num(p.torque_ratio, 5),
                num(p.torque_ratio_eq19, 5),
                p.knee_torque_nm.map_or_else(String::new, |v| fmt_num(v, 5)),
                flags.join(", "),
            ]);
        }
        t
    }

    /// The dimension table: each link's symbol, role and length, then the ground angle, the
    /// Grashof class and the exact ranges.
    pub fn dimension_table(&self) -> Table {
        draw::dimension_table(&self.knee_linkage)
    }

    /// The dense curves as CSV columns (angles in deg).
    pub fn curve_table(&self) -> Table {
        let mut t = Table::new([
            "theta1_deg",
            "assembled",
            "theta2_deg",
            "theta3_deg",
            "knee_angle_deg",
            "mu_deg",
            "velocity_ratio",
            "torque_ratio",
            "torque_ratio_eq19",
            "knee_torque_nm",
        ]);
        let f = |v: Option<f64>| v.map_or_else(String::new, |x| format!("{x:.9}"));
        for (th, s) in self
            .curves
            .iter()
            .flat_map(|c| c.theta1.iter().zip(&c.states))
        {
            let p = PoseRecord::new(*th, s.as_ref(), self.input_torque_nm);
            t.push([
                format!("{:.6}", th.to_degrees()),
                p.assembled.to_string(),
                f(p.theta2.map(f64::to_degrees)),
                f(p.theta3.map(f64::to_degrees)),
                f(p.knee_angle.map(f64::to_degrees)),
                f(p.mu.map(f64::to_degrees)),
                f(p.velocity_ratio),
                f(p.torque_ratio),
                f(p.torque_ratio_eq19),
                f(p.knee_torque_nm),
            ]);
        }
        t
    }

    /// The figures: knee angle, transmission angle and torque ratio against crank angle, and
    /// (with a crank torque) knee torque against knee angle.
    pub fn figures(&self) -> Vec<Figure> {
        curve_figures(&self.knee_linkage, &self.curves, self.input_torque_nm)
    }

    /// A paragraph stating the conventions and the main figures.
    pub fn summary_text(&self) -> String {
        let knee = self.ranges.knee_angle.first();
        format!(
            "{}; branch {}; knee on the {} with the straight knee at {}° and flexion {}; η = {}. \
             Knee range {}°, transmission angle {}°–{}° (limit {}°). Torque ratios by virtual \
             work τ_knee/τ1 = η·dθ1/dθ_knee; the paper's Eq 19 value is shown beside them as the \
             paper's approximation (ERRATA.md item 8).",
            self.grashof.class,
            self.branch,
            self.knee_link,
            fmt_num(self.knee_zero_rad.to_degrees(), 5),
            match self.knee_flexion {
                Flexion::Ccw => "counter-clockwise",
                Flexion::Cw => "clockwise",
            },
            fmt_num(self.efficiency, 4),
            knee.map_or_else(|| "—".into(), |k| fmt_num(k.range_deg, 5)),
            fmt_num(self.ranges.mu_min_rad.to_degrees(), 4),
            fmt_num(self.ranges.mu_max_rad.to_degrees(), 4),
            fmt_num(self.mu_limit_rad.to_degrees(), 3),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_shape_has_null_angles_where_the_linkage_does_not_assemble() {
        let fb = FourBar::new(0.040, 0.050, 0.045, 0.060, 0.1).unwrap();
        let opts = AnalysisOptions {
            theta1: vec![-2.8, 0.0],
            ..AnalysisOptions::default()
        };
        let a = analyze(&fb, &opts).unwrap();
        let v = serde_json::to_value(&a).unwrap();
        let p0 = &v["poses"][0];
        assert_eq!(p0["assembled"], false);
        assert!(p0["theta2"].is_null() && p0["mu"].is_null() && p0["torque_ratio"].is_null());
        let p1 = &v["poses"][1];
        assert_eq!(p1["assembled"], true);
        for k in [
            "theta1",
            "theta2",
            "theta3",
            "mu",
            "velocity_ratio",
            "torque_ratio",
            "torque_ratio_eq19",
        ] {
            assert!(p1[k].is_number(), "{k}");
        }
        assert_eq!(v["grashof"]["class"], "non-Grashof triple rocker");
        assert_eq!(v["input_range"]["full_rotation"], false);
    }

    #[test]
    fn nan_options_are_rejected() {
        let fb = FourBar::al_kouzbary_2022();
        let o = AnalysisOptions {
            theta1: vec![f64::NAN],
            ..AnalysisOptions::default()
        };
        assert!(analyze(&fb, &o).is_err());
        let o = AnalysisOptions {
            input_torque: Some(f64::INFINITY),
            ..AnalysisOptions::default()
        };
        assert!(analyze(&fb, &o).is_err());
    }
}
