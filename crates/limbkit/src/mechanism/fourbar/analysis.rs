//! Everything `limbkit fourbar analyze` reports about one linkage, as plain data: Grashof
//! class, exact input range, swings, transmission range, per-pose angles and ratios, and the
//! knee torque from a crank torque (seed 000 Eqs 5–19; ERRATA.md items 5, 7, 8).
//!
//! [`Analysis`] serializes to the JSON documented for the CLI: angles in rad wrapped to
//! (−π, π], lengths in mm (`*_mm`), torque in N·m (`*_nm`); a pose that does not assemble has
//! `"assembled": false` and `null` angles and ratios; a ratio that is infinite at a toggle is
//! `null` with the toggle flag set. [`Analysis::outputs`] renders the curves (CSV), plots, the
//! linkage drawing, the dimension table and `report.html`.

use std::f64::consts::PI;

use serde::Serialize;

use super::draw;
use super::grashof::InputRangeRecord;
use super::knee::{KneeSweep, Output, Swing};
use super::{
    Branch, Flexion, FourBar, FourBarError, Grashof, KneeLink, KneeLinkage, KneeMap, KneeState,
    wrap_angle,
};
use crate::report::{
    Axis, Block, Figure, OutputSet, PlotError, Report, Section, Series, Style, Table, fmt_num,
};

/// Number of crank angles in the dense curves of [`Analysis::outputs`].
pub const CURVE_POINTS: usize = 721;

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
    /// The paper's Eq 19 ratio η·(r3/r1)·cos(θ2 − θ3 − π/2) (the paper's approximation).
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
                theta1: super::wrap_angle(theta1),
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
            field: "input torque",
            value: t,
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

    /// `summary.json`, `poses.csv`, `curves.csv`, `dimensions.csv`, the plots (SVG and PNG),
    /// `linkage.svg`/`linkage.png` and `report.html`.
    ///
    /// # Errors
    /// [`PlotError`] if a figure cannot be drawn.
    pub fn outputs(&self) -> Result<OutputSet, PlotError> {
        let err = |e: &dyn std::fmt::Display| PlotError {
            figure: "fourbar".into(),
            reason: e.to_string(),
        };
        let mut set = OutputSet::new();
        let json = serde_json::to_string_pretty(self).map_err(|e| err(&e))?;
        set.add("summary.json", json + "\n").map_err(|e| err(&e))?;
        set.add("poses.csv", self.pose_table().to_csv())
            .map_err(|e| err(&e))?;
        set.add("curves.csv", self.curve_table().to_csv())
            .map_err(|e| err(&e))?;
        set.add("dimensions.csv", self.dimension_table().to_csv())
            .map_err(|e| err(&e))?;
        let drawing = draw::LinkageDrawing::over_knee_range(&self.knee_linkage, 5);
        set.add("linkage.svg", drawing.svg()?)
            .map_err(|e| err(&e))?;
        set.add("linkage.png", drawing.png()?)
            .map_err(|e| err(&e))?;
        let figs = self.figures();
        for f in &figs {
            set.add(format!("{}.svg", f.id), f.svg()?)
                .map_err(|e| err(&e))?;
            set.add(format!("{}.png", f.id), f.png()?)
                .map_err(|e| err(&e))?;
        }
        let mut plots = Section::new("Curves over the crank turn");
        for f in &figs {
            plots = plots.figure(f)?;
        }
        let report = Report::new(
            "limbkit four-bar analysis",
            format!(
                "limbkit {} · four-bar knee linkage (seed 000 Section 3.2, Eqs 5–19)",
                crate::VERSION
            ),
        )
        .section({
            let mut s = Section::new("Linkage")
                .paragraph(self.summary_text())
                .table("Dimensions and ranges", self.dimension_table());
            s.blocks.push(Block::Svg {
                caption: "The linkage at five poses over its knee range (ground frame, mm)".into(),
                svg: drawing.svg()?,
            });
            s
        })
        .section(plots)
        .section(Section::new("Poses").table(
            "Pose table (angles in deg; ∞ = infinite at a toggle)",
            self.pose_table(),
        ));
        set.add("report.html", report.to_html())
            .map_err(|e| err(&e))?;
        Ok(set)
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

/// Dense sweeps over each assembling crank interval, crank angles unwrapped so that a curve is
/// one run: for a crank that turns fully, one turn starting at the most extended knee pose
/// (so the knee flexes over the first part and extends over the rest); else each interval
/// from its start, 1e-9 rad inside its flat end poses.
pub fn dense_curves(kl: &KneeLinkage, n: usize) -> Vec<KneeSweep> {
    let range = kl.fourbar.input_range();
    let n = n.max(2);
    let spans: Vec<(f64, f64)> = if range.is_full() {
        let start = kl
            .swings(Output::Knee)
            .first()
            .filter(|s| !s.full_turn)
            .map_or(-PI, |s| s.theta1_at_min);
        vec![(start, 2.0 * PI)]
    } else {
        range
            .intervals()
            .iter()
            .map(|i| (i.start_rad + 1e-9, i.width_rad - 2e-9))
            .collect()
    };
    spans
        .into_iter()
        .map(|(a, w)| {
            let t: Vec<f64> = (0..n).map(|k| a + w * k as f64 / (n - 1) as f64).collect();
            kl.sweep(&t)
        })
        .collect()
}

/// Adds `f(state)` against crank angle (deg) as series: one per run where the knee angle moves
/// one way as θ1 grows (named "knee flexing"/"knee extending"; the torque ratio's poles are the
/// knee's extremes, so they fall at run ends), split also where the linkage does not assemble,
/// where `f` is `None`, or where `f` jumps by more than 90 (a wrap). Neighbouring runs share
/// their boundary point.
fn add_curves(
    mut fig: Figure,
    name: &str,
    curves: &[KneeSweep],
    style: Style,
    f: impl Fn(&KneeState) -> Option<f64>,
) -> Figure {
    struct Run {
        flexing: Option<bool>,
        x: Vec<f64>,
        y: Vec<f64>,
    }
    let mut runs: Vec<Run> = Vec::new();
    for c in curves {
        // (x, y, knee angle) of the previous usable point, if the run is still open.
        let mut prev: Option<(f64, f64, f64)> = None;
        for (t, s) in c.theta1.iter().zip(&c.states) {
            let Some((s, y)) = s.as_ref().and_then(|s| f(s).map(|y| (s, y))) else {
                prev = None;
                continue;
            };
            let x = t.to_degrees();
            match prev {
                None => runs.push(Run {
                    flexing: None,
                    x: vec![x],
                    y: vec![y],
                }),
                Some((px, py, pq)) => {
                    let flexing = wrap_angle(s.knee_angle - pq) >= 0.0;
                    let jump = (y - py).abs() > 90.0;
                    let run = runs
                        .last_mut()
                        .filter(|r| !jump && r.flexing.is_none_or(|d| d == flexing));
                    match run {
                        Some(r) => {
                            r.flexing = Some(flexing);
                            r.x.push(x);
                            r.y.push(y);
                        }
                        None => runs.push(Run {
                            flexing: Some(flexing),
                            x: if jump { vec![x] } else { vec![px, x] },
                            y: if jump { vec![y] } else { vec![py, y] },
                        }),
                    }
                }
            }
            prev = Some((x, y, s.knee_angle));
        }
    }
    let runs: Vec<Run> = runs.into_iter().filter(|r| r.x.len() > 1).collect();
    let n_flex = runs.iter().filter(|r| r.flexing != Some(false)).count();
    let n_ext = runs.len() - n_flex;
    let (mut k_flex, mut k_ext) = (0, 0);
    for r in runs {
        let (label, k, n) = if r.flexing == Some(false) {
            ("knee extending", &mut k_ext, n_ext)
        } else {
            ("knee flexing", &mut k_flex, n_flex)
        };
        *k += 1;
        let mut label = format!("{name}, {label}");
        if n > 1 {
            label = format!("{label} ({})", *k);
        }
        fig = fig.with_series(Series::line(label, r.x, r.y).with_style(style));
    }
    fig
}

/// Adds `f(state)` against crank angle (deg) as one series per assembling interval.
fn add_plain(
    mut fig: Figure,
    name: &str,
    curves: &[KneeSweep],
    style: Style,
    f: impl Fn(&KneeState) -> Option<f64>,
) -> Figure {
    for (k, c) in curves.iter().enumerate() {
        let (x, y): (Vec<f64>, Vec<f64>) = c
            .theta1
            .iter()
            .zip(&c.states)
            .filter_map(|(t, s)| s.as_ref().and_then(&f).map(|y| (t.to_degrees(), y)))
            .unzip();
        let label = if curves.len() > 1 {
            format!("{name}, interval {}", k + 1)
        } else {
            name.to_string()
        };
        if !x.is_empty() {
            fig = fig.with_series(Series::line(label, x, y).with_style(style));
        }
    }
    fig
}

/// Knee angle, transmission angle and torque ratio against crank angle; knee torque against
/// knee angle if `tau_in` (N·m at the crank) is given.
pub fn curve_figures(kl: &KneeLinkage, curves: &[KneeSweep], tau_in: Option<f64>) -> Vec<Figure> {
    let mut figs = Vec::new();
    let theta1_axis = || Axis::new("crank angle θ1", "deg");
    figs.push(add_curves(
        Figure::new(
            "knee_angle",
            format!(
                "Knee angle, shank on the {} ({} branch)",
                kl.knee.link, kl.branch
            ),
            theta1_axis(),
            Axis::new("knee angle (flexion +)", "deg"),
        ),
        "knee angle",
        curves,
        Style::Line,
        |s| Some(s.knee_angle.to_degrees()),
    ));
    let mu_lim = kl.mu_min().to_degrees();
    figs.push(add_curves(
        Figure::new(
            "transmission_angle",
            "Transmission angle μ",
            theta1_axis(),
            Axis::new("transmission angle μ", "deg"),
        )
        .with_hline(format!("μ_min = {}°", fmt_num(mu_lim, 3)), mu_lim),
        "μ",
        curves,
        Style::Line,
        |s| Some(s.mu.to_degrees()),
    ));
    // Clip the torque ratio near toggles so the plot stays readable; the CSV has every value.
    let cap = 4.0 * kl.fourbar.r3().max(kl.fourbar.r2()) / kl.fourbar.r1();
    let clip = move |v: Option<f64>| v.filter(|x| x.abs() <= cap);
    let tr = add_curves(
        Figure::new(
            "torque_ratio",
            format!(
                "Torque ratio τ_knee/τ1 (η = {}; |ratio| > {} not drawn)",
                fmt_num(kl.efficiency(), 3),
                fmt_num(cap, 3)
            ),
            theta1_axis(),
            Axis::new("torque ratio", "1"),
        ),
        "virtual work η·dθ1/dθ_knee",
        curves,
        Style::Line,
        |s| clip(s.torque_ratio),
    );
    figs.push(add_plain(
        tr,
        "paper's Eq 19 (approximation)",
        curves,
        Style::Dashed,
        |s| clip(Some(s.torque_ratio_eq19)),
    ));
    if let Some(tau) = tau_in {
        // Knee torque against knee angle, separately for the part of the crank turn that
        // flexes the knee (velocity ratio > 0) and the part that extends it.
        let mut flex = Vec::new();
        let mut ext = Vec::new();
        for s in curves.iter().flat_map(|c| c.states.iter().flatten()) {
            let (Some(t), Some(v)) = (clip(s.torque_ratio), s.velocity_ratio) else {
                continue;
            };
            let dst = if v >= 0.0 { &mut flex } else { &mut ext };
            dst.push((s.knee_angle.to_degrees(), t * tau));
        }
        let mut f = Figure::new(
            "knee_torque",
            format!("Knee torque from {} N·m at the crank", fmt_num(tau, 4)),
            Axis::new("knee angle (flexion +)", "deg"),
            Axis::new("knee torque (flexion +)", "N m"),
        );
        for (mut pts, name, style) in [
            (flex, "poses where the knee flexes as θ1 grows", Style::Line),
            (
                ext,
                "poses where the knee extends as θ1 grows",
                Style::Dashed,
            ),
        ] {
            if pts.is_empty() {
                continue;
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
            f = f.with_series(Series::line(name, x, y).with_style(style));
        }
        figs.push(f);
    }
    figs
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
    fn outputs_contain_the_files() {
        let a = analyze(
            &FourBar::al_kouzbary_2022(),
            &AnalysisOptions {
                input_torque: Some(39.35),
                ..AnalysisOptions::default()
            },
        )
        .unwrap();
        let set = a.outputs().unwrap();
        for f in [
            "summary.json",
            "poses.csv",
            "curves.csv",
            "dimensions.csv",
            "linkage.svg",
            "linkage.png",
            "knee_angle.png",
            "transmission_angle.svg",
            "torque_ratio.png",
            "knee_torque.svg",
            "report.html",
        ] {
            assert!(set.get(f).is_some(), "{f}");
        }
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
