//! The crank schedule that makes the knee follow a gait: θ1(t) with knee(θ1(t)) = q(t), found
//! by inverting the linkage (seed 000 Section 3.2 and Eq 20's intent, `seed000.eq20`;
//! `limbkit.schedule.inversion`).
//!
//! Seed 000's four-bar lets the motor keep turning one way while the knee flexes and extends:
//! over one crank turn of a crank-rocker the knee angle K(θ1) rises from its minimum to its
//! maximum and falls back, each extreme being a dead centre of the knee link (an output toggle,
//! where the linkage's mechanical advantage is unbounded). Eq 20 asks that this swing match the
//! knee's range of motion; it does not ask a constant-speed crank to trace the gait curve. This
//! module computes the crank path that traces the gait exactly.
//!
//! ## The inversion
//! * **Arcs.** The crank's connected motion on the linkage's branch (a full turn, or a rocking
//!   interval between two input limits) is split at the critical points of K(θ1) (where the
//!   knee's velocity ratio vanishes, located by bisection) into *arcs* on which K is strictly
//!   monotone. A crank-rocker has two: the rising and the falling arc. Each knee angle inside
//!   an arc's range has exactly one crank angle on it (found by safeguarded Newton on the
//!   closed-form velocity ratio to 1e-13 rad).
//! * **Clipping.** The target q is clipped to the swing [K_min, K_max]; the clipping error is the
//!   *range-of-motion coverage error* ([`CrankSchedule::rom_error_rms_rad`],
//!   [`CrankSchedule::rom_error_max_rad`]).
//! * **The path.** At every sample the crank is on one arc. It may pass from one arc to the next
//!   only at their junction, a dead centre, where the knee is at the end of the swing: at a
//!   sample whose (clipped) target equals the junction's knee angle, or between two samples
//!   when the target turns there (one of the two is a local extremum of the sampled target of
//!   the junction's kind, within [`ScheduleOptions::dead_centre_tolerance_rad`] of the
//!   junction's knee angle; the knee then reaches the swing's end between the samples,
//!   reported as [`CrankSchedule::max_pass_deviation_rad`]). Everywhere else a reversal of the
//!   knee forces the crank to reverse. Among the admissible periodic arc sequences, dynamic
//!   programming over the samples (state: the arcs of two consecutive samples) picks the one
//!   of least cost **Σ a_k² Δt_k**, the discrete integral of the squared crank *acceleration*
//!   a_k (second differences of θ1). This is stated as the cost because the rotor's inertial
//!   torque J·G²·α1 dominates the motor current at the high reduction of a knee drive, and
//!   because it prefers what a motor prefers: passing a dead centre at speed over stopping
//!   and reversing there. It needs no motor data, so the schedule depends on the linkage and
//!   the gait only. Ties go to the lower arc index.
//! * **Derivatives.** The unwrapped crank angle, less its mean drift (full turns × 2π over the
//!   period), is interpolated by a periodic cubic spline through every sample; its derivatives
//!   give ω1 and α1 (C² across the wrap-around). Where the target is clipped the crank dwells at
//!   the dead centre and the spline smooths the corner.
//!
//! The schedule reports the number of crank reversals and the net full turns per stride.

use std::f64::consts::PI;

use super::{FourBarError, InputRange, KneeLinkage, wrap_angle};
use crate::trajectory::cubic::periodic_cubic_derivatives;

/// Samples per crank motion used to locate the critical points of K(θ1) (the default of
/// [`ScheduleOptions::critical_samples`]).
pub const CRITICAL_SAMPLES: usize = 2048;
/// Knee-angle tolerance (rad) within which a clipped target counts as being at a junction.
const JUNCTION_TOL: f64 = 1e-9;
/// Crank-angle tolerance of the inversion (rad).
const INVERSION_TOL: f64 = 1e-13;
/// Increments smaller than this (rad) do not count when reversals are counted.
const STILL: f64 = 1e-9;

/// Settings of [`schedule`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScheduleOptions {
    /// How far (rad) a local extremum of the sampled target may lie from a dead centre's knee
    /// angle for the crank to pass that dead centre between two samples (default 1°).
    pub dead_centre_tolerance_rad: f64,
    /// Crank angles per crank motion on which the critical points of K(θ1) are bracketed
    /// before bisection on the rate (16 to 65 536, default [`CRITICAL_SAMPLES`]). Two critical
    /// points closer than one sample spacing can be missed; a synthesis that evaluates many
    /// designs may take fewer and check its choice with the default.
    pub critical_samples: usize,
}

impl Default for ScheduleOptions {
    fn default() -> Self {
        Self {
            dead_centre_tolerance_rad: PI / 180.0,
            critical_samples: CRITICAL_SAMPLES,
        }
    }
}

/// One monotone piece of K(θ1): the crank between two consecutive critical points (or input
/// limits).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// Crank angle at the start (rad, unwrapped: `theta_end` > `theta_start`).
    pub theta_start: f64,
    /// Crank angle at the end (rad).
    pub theta_end: f64,
    /// Knee angle at the start (rad, flexion positive).
    pub knee_start: f64,
    /// Knee angle at the end (rad).
    pub knee_end: f64,
}

impl Arc {
    /// Smallest knee angle on the arc (rad).
    pub fn knee_min(&self) -> f64 {
        self.knee_start.min(self.knee_end)
    }
    /// Largest knee angle on the arc (rad).
    pub fn knee_max(&self) -> f64 {
        self.knee_start.max(self.knee_end)
    }
    /// `true` if the knee angle rises along the arc (as θ1 increases).
    pub fn rising(&self) -> bool {
        self.knee_end > self.knee_start
    }
}

/// A connected crank motion split into arcs: a full turn (`cyclic`: the last arc ends where the
/// first begins, one turn later) or a rocking interval (the crank stops at both ends).
#[derive(Debug, Clone, PartialEq)]
pub struct CrankMotion {
    /// The arcs in order of increasing crank angle.
    pub arcs: Vec<Arc>,
    /// The crank turns fully.
    pub cyclic: bool,
}

impl CrankMotion {
    /// The knee's swing over this motion: (min, max) (rad).
    pub fn swing(&self) -> (f64, f64) {
        self.arcs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), a| {
                (lo.min(a.knee_min()), hi.max(a.knee_max()))
            })
    }
}

/// The crank path for a periodic knee trajectory, and what it costs.
///
/// Sample `k` is at time `time_s[k]` in [0, `period_s`); the stride repeats with the period.
/// Angles are in radians: crank angles absolute in the linkage's ground frame (counter-clockwise
/// from +x, see [`super::FourBar`]) and **unwrapped** (continuous along the path, so they may
/// leave (−π, π]); knee angles flexion-positive as [`super::KneeMap`] reads them.
#[derive(Debug, Clone, PartialEq)]
pub struct CrankSchedule {
    /// Sample times (s), strictly increasing, in [0, `period_s`).
    pub time_s: Vec<f64>,
    /// The stride period (s).
    pub period_s: f64,
    /// The knee target as given (rad).
    pub knee_target_rad: Vec<f64>,
    /// The knee angle the schedule produces: the target clipped to the swing (rad).
    pub knee_rad: Vec<f64>,
    /// Crank angle θ1 (rad, unwrapped).
    pub theta1_rad: Vec<f64>,
    /// Crank speed ω1 = dθ1/dt (rad/s), from the periodic spline.
    pub omega1_rad_s: Vec<f64>,
    /// Crank acceleration α1 = d²θ1/dt² (rad/s²), from the periodic spline.
    pub alpha1_rad_s2: Vec<f64>,
    /// The arc (index into [`CrankSchedule::motion`]'s arcs) the crank is on at each sample.
    pub arc: Vec<usize>,
    /// The crank motion the path runs on.
    pub motion: CrankMotion,
    /// Sign changes of the crank's motion over one stride (periodic count).
    pub reversals: usize,
    /// Net full crank turns per stride (signed: positive counter-clockwise).
    pub turns: i64,
    /// RMS of target − clipped target (rad): how much of the gait's range the swing misses.
    pub rom_error_rms_rad: f64,
    /// Largest |target − clipped target| (rad).
    pub rom_error_max_rad: f64,
    /// Largest distance (rad) between a dead centre the crank passes between two samples and
    /// the target's extremum there (0 when every pass is at a sample).
    pub max_pass_deviation_rad: f64,
    /// The path's cost Σ a_k² Δt_k over the squared crank accelerations (rad²/s³).
    pub cost_rad2_s3: f64,
}

/// The crank motions of `linkage` (one per connected crank interval on its branch), each split
/// into monotone arcs of the knee angle.
///
/// # Errors
/// [`FourBarError::NeverAssembles`] (through [`KneeLinkage::new`]'s guarantee it cannot happen
/// for a built linkage), [`FourBarError::Setting`] if the knee link turns fully (no swing: not a
/// knee) or an arc's swing reaches π.
pub fn crank_motions(linkage: &KneeLinkage) -> Result<Vec<CrankMotion>, FourBarError> {
    crank_motions_sampled(linkage, CRITICAL_SAMPLES)
}

/// [`crank_motions`] with the critical points bracketed on `samples` crank angles per motion.
fn crank_motions_sampled(
    linkage: &KneeLinkage,
    samples: usize,
) -> Result<Vec<CrankMotion>, FourBarError> {
    let range = linkage.fourbar.input_range();
    let spans: Vec<(f64, f64, bool)> = match &range {
        InputRange::FullRotation => vec![(-PI, 2.0 * PI, true)],
        InputRange::Never => Vec::new(),
        r => r
            .intervals()
            .iter()
            .map(|i| (i.start_rad, i.width_rad, false))
            .collect(),
    };
    spans
        .into_iter()
        .map(|(start, width, cyclic)| motion_over(linkage, start, width, cyclic, samples))
        .collect()
}

/// Knee angle and its rate dK/dθ1 at crank angle `t` (rad), or `None` where the linkage does
/// not assemble (or, for the rate, at an input dead point).
fn knee_at(linkage: &KneeLinkage, t: f64) -> Option<(f64, Option<f64>)> {
    let s = linkage.state(t)?;
    Some((s.knee_angle, s.velocity_ratio))
}

/// Evaluates the knee at `t`, nudging inwards at the ends of a rocking interval (flat poses a
/// rounding error may put outside).
fn knee_near(linkage: &KneeLinkage, t: f64, inward: f64) -> Option<(f64, f64)> {
    for nudge in [0.0, 1e-12, 1e-10, 1e-8] {
        let tt = t + inward * nudge;
        if let Some((k, _)) = knee_at(linkage, tt) {
            return Some((tt, k));
        }
    }
    None
}

fn motion_over(
    linkage: &KneeLinkage,
    start: f64,
    width: f64,
    cyclic: bool,
    n: usize,
) -> Result<CrankMotion, FourBarError> {
    let not_knee = |reason: &'static str| FourBarError::Setting {
        field: "knee_link",
        value: format!("{:?}", linkage.knee.link),
        reason,
    };
    // Sample the motion; unwrap the knee angle along it.
    let mut ts = Vec::with_capacity(n + 1);
    let mut ks = Vec::with_capacity(n + 1);
    let mut prev: Option<f64> = None;
    let mut acc = 0.0;
    for i in 0..=n {
        let t0 = start + width * i as f64 / n as f64;
        let inward = if i == 0 { 1.0 } else { -1.0 };
        let (t, k) = knee_near(linkage, t0, inward).ok_or_else(|| FourBarError::Setting {
            field: "branch",
            value: format!("{:?}", linkage.branch),
            reason: "the linkage does not assemble along its crank interval",
        })?;
        acc = match prev {
            None => k,
            Some(p) => acc + wrap_angle(k - p),
        };
        prev = Some(k);
        ts.push(t);
        ks.push(acc);
    }
    if cyclic && (ks[n] - ks[0]).abs() > PI {
        return Err(not_knee(
            "the knee link turns fully with the crank: there is no swing",
        ));
    }
    // Critical points: sign changes of the sampled increments, refined by bisection on the rate.
    let sign = |d: f64| {
        if d > 0.0 {
            1
        } else if d < 0.0 {
            -1
        } else {
            0
        }
    };
    let mut crit: Vec<f64> = Vec::new();
    let mut last = 0;
    for i in 0..n {
        let s = sign(ks[i + 1] - ks[i]);
        if s == 0 {
            continue;
        }
        if last != 0 && s != last {
            crit.push(refine_critical(linkage, ts[i - 1], ts[i + 1], last as f64));
        }
        last = s;
    }
    if cyclic {
        // The sign change across the wrap (from the last increment to the first).
        let first = (0..n)
            .map(|i| sign(ks[i + 1] - ks[i]))
            .find(|&s| s != 0)
            .unwrap_or(0);
        if last != 0 && first != 0 && first != last {
            let c = refine_critical(linkage, ts[n - 1], ts[1] + 2.0 * PI, last as f64);
            crit.push(if c > start + width { c - 2.0 * PI } else { c });
        }
        crit.sort_by(f64::total_cmp);
        if crit.len() < 2 {
            return Err(not_knee(
                "the knee angle has no dead centres over the crank turn",
            ));
        }
    }
    // Boundaries of the arcs (unwrapped crank angles, increasing).
    let mut bounds: Vec<f64> = Vec::new();
    if cyclic {
        bounds.extend(crit.iter().copied());
        bounds.push(crit[0] + 2.0 * PI);
    } else {
        bounds.push(ts[0]);
        bounds.extend(crit.iter().copied().filter(|&c| c > ts[0] && c < ts[n]));
        bounds.push(ts[n]);
    }
    let knee_of = |t: f64, inward: f64| knee_near(linkage, t, inward).map(|(_, k)| k);
    let mut arcs = Vec::with_capacity(bounds.len() - 1);
    let mut knee_prev: Option<f64> = None;
    for w in bounds.windows(2) {
        let (a, b) = (w[0], w[1]);
        let ka = knee_of(a, 1.0).ok_or_else(|| not_knee("an arc end does not assemble"))?;
        let kb = knee_of(b, -1.0).ok_or_else(|| not_knee("an arc end does not assemble"))?;
        // Keep the knee values continuous from arc to arc.
        let ka = match knee_prev {
            None => ka,
            Some(p) => p + wrap_angle(ka - p),
        };
        let kb = ka + wrap_angle(kb - ka);
        if (kb - ka).abs() >= PI {
            return Err(not_knee("an arc of the knee swing reaches 180 deg"));
        }
        knee_prev = Some(kb);
        arcs.push(Arc {
            theta_start: a,
            theta_end: b,
            knee_start: ka,
            knee_end: kb,
        });
    }
    if cyclic {
        // The last arc ends where the first began: use the same knee value there.
        let k0 = arcs[0].knee_start;
        if let Some(l) = arcs.last_mut() {
            l.knee_end = k0 + 2.0 * PI * ((l.knee_end - k0) / (2.0 * PI)).round();
        }
    }
    Ok(CrankMotion { arcs, cyclic })
}

/// The crank angle in (lo, hi) where the knee rate changes sign from `sign_before` (bisection on
/// the closed-form velocity ratio).
fn refine_critical(linkage: &KneeLinkage, mut lo: f64, mut hi: f64, sign_before: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if m <= lo || m >= hi {
            break;
        }
        match knee_at(linkage, m).and_then(|(_, r)| r) {
            Some(r) if r * sign_before > 0.0 => lo = m,
            _ => hi = m,
        }
    }
    0.5 * (lo + hi)
}

/// The crank angle on `arc` where the knee angle equals `q` (rad, inside the arc's range).
fn invert_on_arc(linkage: &KneeLinkage, arc: &Arc, q: f64) -> f64 {
    if q == arc.knee_start {
        return arc.theta_start;
    }
    if q == arc.knee_end {
        return arc.theta_end;
    }
    let rising = arc.rising();
    let (mut lo, mut hi) = (arc.theta_start, arc.theta_end);
    let knee = |t: f64| {
        knee_at(linkage, t).map(|(k, r)| (arc.knee_start + wrap_angle(k - arc.knee_start), r))
    };
    let mut t =
        lo + (hi - lo) * ((q - arc.knee_start) / (arc.knee_end - arc.knee_start)).clamp(0.0, 1.0);
    for _ in 0..100 {
        let Some((k, rate)) = knee(t) else {
            t = 0.5 * (lo + hi);
            continue;
        };
        let f = k - q;
        // Keep the bracket: below the root on a rising arc means the root is to the right.
        if (f < 0.0) == rising {
            lo = t;
        } else {
            hi = t;
        }
        let newton = rate.filter(|r| r.abs() > 1e-12).map(|r| t - f / r);
        let next = match newton {
            Some(x) if x > lo && x < hi => x,
            _ => 0.5 * (lo + hi),
        };
        if (next - t).abs() <= INVERSION_TOL || hi - lo <= INVERSION_TOL {
            return next;
        }
        t = next;
    }
    t
}

/// The schedule of `linkage` that makes the knee follow `knee_rad` (rad) sampled at `time_s`
/// (s, strictly increasing in [0, `period_s`)); the trajectory repeats with `period_s`.
///
/// # Errors
/// [`FourBarError::Setting`] for fewer than 4 samples, mismatched lengths, non-finite values,
/// times outside [0, period) or not increasing, a linkage whose knee link has no swing (see
/// [`crank_motions`]), or a target that no crank motion of the linkage can follow.
pub fn schedule(
    linkage: &KneeLinkage,
    time_s: &[f64],
    knee_rad: &[f64],
    period_s: f64,
    options: &ScheduleOptions,
) -> Result<CrankSchedule, FourBarError> {
    check_samples(time_s, knee_rad, period_s)?;
    let tol = options.dead_centre_tolerance_rad;
    if !(tol.is_finite() && (0.0..=PI / 4.0).contains(&tol)) {
        return Err(FourBarError::Setting {
            field: "dead_centre_tolerance",
            value: format!("{tol} rad"),
            reason: "must lie in [0, 45 deg]",
        });
    }
    let mut best: Option<CrankSchedule> = None;
    if !(16..=65_536).contains(&options.critical_samples) {
        return Err(FourBarError::Setting {
            field: "critical_samples",
            value: options.critical_samples.to_string(),
            reason: "give 16 to 65536 crank angles per motion",
        });
    }
    for motion in crank_motions_sampled(linkage, options.critical_samples)? {
        let Some(s) = schedule_on(linkage, &motion, time_s, knee_rad, period_s, tol) else {
            continue;
        };
        let better = match &best {
            None => true,
            Some(b) => {
                (s.rom_error_rms_rad, s.cost_rad2_s3) < (b.rom_error_rms_rad, b.cost_rad2_s3)
            }
        };
        if better {
            best = Some(s);
        }
    }
    best.ok_or(FourBarError::Setting {
        field: "knee_target",
        value: format!("{} samples", knee_rad.len()),
        reason: "no crank motion of this linkage can follow it",
    })
}

fn check_samples(time_s: &[f64], knee_rad: &[f64], period_s: f64) -> Result<(), FourBarError> {
    let bad = |field: &'static str, value: String, reason: &'static str| {
        Err(FourBarError::Setting {
            field,
            value,
            reason,
        })
    };
    if !(period_s.is_finite() && period_s > 0.0) {
        return bad(
            "period",
            format!("{period_s} s"),
            "must be positive and finite",
        );
    }
    if time_s.len() != knee_rad.len() {
        return bad(
            "knee_target",
            format!("{} angles for {} times", knee_rad.len(), time_s.len()),
            "needs one knee angle per sample time",
        );
    }
    if time_s.len() < 4 {
        return bad(
            "knee_target",
            format!("{} samples", time_s.len()),
            "needs at least 4 samples per stride",
        );
    }
    if knee_rad.iter().any(|q| !q.is_finite()) {
        return bad(
            "knee_target",
            "a non-finite angle".into(),
            "every knee angle must be finite",
        );
    }
    let increasing = time_s.windows(2).all(|w| w[1] > w[0]);
    if !(increasing && time_s[0] >= 0.0 && time_s[time_s.len() - 1] < period_s) {
        return bad(
            "time",
            format!("[{}, {}] s", time_s[0], time_s[time_s.len() - 1]),
            "sample times must increase strictly within [0, period)",
        );
    }
    Ok(())
}

/// The dynamic programme on one crank motion; `None` if some sample is on no arc.
fn schedule_on(
    linkage: &KneeLinkage,
    motion: &CrankMotion,
    time_s: &[f64],
    knee_rad: &[f64],
    period_s: f64,
    tol: f64,
) -> Option<CrankSchedule> {
    let n = time_s.len();
    let (lo, hi) = motion.swing();
    let q: Vec<f64> = knee_rad.iter().map(|&v| v.clamp(lo, hi)).collect();
    // Crank angle of each sample on each arc (None: off the arc's range).
    let theta: Vec<Vec<Option<f64>>> = q
        .iter()
        .map(|&qk| {
            motion
                .arcs
                .iter()
                .map(|a| {
                    (qk >= a.knee_min() - JUNCTION_TOL && qk <= a.knee_max() + JUNCTION_TOL)
                        .then(|| invert_on_arc(linkage, a, qk.clamp(a.knee_min(), a.knee_max())))
                })
                .collect()
        })
        .collect();
    let dt: Vec<f64> = (0..n)
        .map(|k| {
            if k + 1 < n {
                time_s[k + 1] - time_s[k]
            } else {
                period_s - time_s[k] + time_s[0]
            }
        })
        .collect();
    let graph = ArcGraph::new(motion, &q, tol);
    let (cost, arcs) = least_acceleration_path(&graph, &theta, &dt)?;
    Some(assemble(
        motion, &graph, &theta, &q, knee_rad, time_s, period_s, arcs, cost,
    ))
}

/// Where two arcs meet: (θ in the first arc's coordinates, θ in the second's, knee angle, `true`
/// at the knee's maximum).
type Junction = (f64, f64, f64, bool);

/// Which arcs meet, at which crank angles (in each arc's own coordinates) and knee angles, and
/// between which samples the crank may pass from one to the other.
struct ArcGraph<'a> {
    /// `junction[a][b]`: every (θ in a's coordinates, θ in b's coordinates, knee angle, at the
    /// knee's maximum) where arc a meets arc b (two arcs of a full turn meet twice).
    junction: Vec<Vec<Vec<Junction>>>,
    q: &'a [f64],
    tol: f64,
}

impl<'a> ArcGraph<'a> {
    fn new(motion: &CrankMotion, q: &'a [f64], tol: f64) -> Self {
        let m = motion.arcs.len();
        let mut junction = vec![vec![Vec::new(); m]; m];
        #[allow(clippy::needless_range_loop)]
        for a in 0..m {
            let next = if a + 1 < m {
                Some(a + 1)
            } else if motion.cyclic && m > 1 {
                Some(0)
            } else {
                None
            };
            if let Some(b) = next {
                let (ea, sb) = (motion.arcs[a].theta_end, motion.arcs[b].theta_start);
                let k = motion.arcs[a].knee_end;
                let mx = motion.arcs[a].rising();
                junction[a][b].push((ea, sb, k, mx));
                junction[b][a].push((sb, ea, k, mx));
            }
        }
        Self { junction, q, tol }
    }

    /// `true` if sample `k` of the target is a local extremum of the kind `max` (periodic).
    fn extremum(&self, k: usize, max: bool) -> bool {
        let n = self.q.len();
        let (p, c, x) = (self.q[(k + n - 1) % n], self.q[k], self.q[(k + 1) % n]);
        if max {
            c >= p && c >= x
        } else {
            c <= p && c <= x
        }
    }

    /// The crank increment (rad) from sample k on arc `a` (crank angle `ta`) to sample k+1 on
    /// arc `b` (`tb`), and the deviation of a dead-centre pass between the samples, or `None`
    /// if the move is not allowed.
    fn step(&self, k: usize, a: usize, b: usize, ta: f64, tb: f64) -> Option<(f64, f64)> {
        if a == b {
            return Some((tb - ta, 0.0));
        }
        let k1 = (k + 1) % self.q.len();
        let (qa, qb) = (self.q[k], self.q[k1]);
        // The allowed pass with the shortest crank move (two arcs of a full turn meet twice).
        let mut best: Option<(f64, f64)> = None;
        for &(ja, jb, kj, max) in &self.junction[a][b] {
            let d = (ja - ta) + (tb - jb);
            let dev = if (qa - kj).abs() <= JUNCTION_TOL || (qb - kj).abs() <= JUNCTION_TOL {
                0.0
            } else {
                [(k, qa), (k1, qb)]
                    .iter()
                    .filter(|(i, _)| self.extremum(*i, max))
                    .map(|(_, v)| (v - kj).abs())
                    .fold(f64::INFINITY, f64::min)
            };
            if dev <= self.tol && best.is_none_or(|(bd, _)| d.abs() < bd.abs()) {
                best = Some((d, dev));
            }
        }
        best
    }
}

/// A path cost: the acceleration integral, then (to break ties, e.g. at a dwell on a dead
/// centre where going on and turning back cost the same) the number of crank reversals.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cost {
    accel: f64,
    reversals: u32,
}

impl Cost {
    fn better_than(&self, other: &Cost) -> bool {
        let scale = self.accel.abs().max(other.accel.abs()).max(1e-300);
        if (self.accel - other.accel).abs() > 1e-9 * scale {
            self.accel < other.accel
        } else {
            self.reversals < other.reversals
        }
    }
}

/// The least-cost periodic arc sequence: state = (arc at sample k−1, arc at sample k, sense of
/// the last crank motion), cost Σ a_k² Δt̄_k with a_k the second difference of the crank angle
/// at sample k, ties broken by fewer reversals.
fn least_acceleration_path(
    g: &ArcGraph<'_>,
    theta: &[Vec<Option<f64>>],
    dt: &[f64],
) -> Option<(f64, Vec<usize>)> {
    let n = theta.len();
    let m = theta[0].len();
    let inc = |k: usize, a: usize, b: usize| -> Option<f64> {
        let k1 = (k + 1) % n;
        g.step(k, a, b, theta[k][a]?, theta[k1][b]?).map(|(d, _)| d)
    };
    // Squared acceleration at sample k from the increments before (d0 over dt[k−1]) and after.
    let accel_cost = |k: usize, d0: f64, d1: f64| {
        let (h0, h1) = (dt[(k + n - 1) % n], dt[k]);
        let a = 2.0 * (d1 / h1 - d0 / h0) / (h0 + h1);
        a * a * 0.5 * (h0 + h1)
    };
    // The sense (0: negative, 1: positive) after an increment, given the sense before.
    let sense = |d: f64, before: usize| {
        if d > STILL {
            1
        } else if d < -STILL {
            0
        } else {
            before
        }
    };
    let idx = |p: usize, a: usize, dir: usize| (p * m + a) * 2 + dir;
    let mut best: Option<(Cost, Vec<usize>)> = None;
    for last in 0..m {
        for first in 0..m {
            // The wrap increment d_{n−1}: sample n−1 on `last` to sample 0 on `first`.
            let Some(d_wrap) = inc(n - 1, last, first) else {
                continue;
            };
            for dir0 in 0..2 {
                if sense(d_wrap, dir0) != dir0 {
                    continue;
                }
                let found = path_from(
                    n,
                    m,
                    &inc,
                    &accel_cost,
                    &sense,
                    &idx,
                    last,
                    first,
                    dir0,
                    d_wrap,
                );
                if let Some((c, path)) = found {
                    if best.as_ref().is_none_or(|(cb, _)| c.better_than(cb)) {
                        best = Some((c, path));
                    }
                }
            }
        }
    }
    best.map(|(c, p)| (c.accel, p))
}

/// One run of the dynamic programme from the wrap state (`last` at n−1, `first` at 0, sense
/// `dir0`, wrap increment `d_wrap`); the path must close on `last` with sense `dir0`.
#[allow(clippy::too_many_arguments)]
fn path_from(
    n: usize,
    m: usize,
    inc: &dyn Fn(usize, usize, usize) -> Option<f64>,
    accel_cost: &dyn Fn(usize, f64, f64) -> f64,
    sense: &dyn Fn(f64, usize) -> usize,
    idx: &dyn Fn(usize, usize, usize) -> usize,
    last: usize,
    first: usize,
    dir0: usize,
    d_wrap: f64,
) -> Option<(Cost, Vec<usize>)> {
    let states = m * m * 2;
    // cost of state (arc_{k−1}, arc_k, sense), with its last increment.
    let mut cost: Vec<Option<(Cost, f64)>> = vec![None; states];
    cost[idx(last, first, dir0)] = Some((
        Cost {
            accel: 0.0,
            reversals: 0,
        },
        d_wrap,
    ));
    let mut from = vec![vec![usize::MAX; states]; n];
    for k in 0..n - 1 {
        let mut next: Vec<Option<(Cost, f64)>> = vec![None; states];
        for p in 0..m {
            for a in 0..m {
                for dir in 0..2 {
                    let Some((c, d0)) = cost[idx(p, a, dir)] else {
                        continue;
                    };
                    for b in 0..m {
                        if k + 1 == n - 1 && b != last {
                            continue;
                        }
                        let Some(d1) = inc(k, a, b) else { continue };
                        let dir1 = sense(d1, dir);
                        let c1 = Cost {
                            accel: c.accel + accel_cost(k, d0, d1),
                            reversals: c.reversals + u32::from(dir1 != dir),
                        };
                        let s = idx(a, b, dir1);
                        if next[s].is_none_or(|(cb, _)| c1.better_than(&cb)) {
                            next[s] = Some((c1, d1));
                            from[k + 1][s] = idx(p, a, dir);
                        }
                    }
                }
            }
        }
        cost = next;
    }
    // Close the loop: accelerations at sample n−1 (d_{n−2}, d_wrap) and at 0 (d_wrap, d_0).
    let mut best: Option<(Cost, Vec<usize>)> = None;
    for p in 0..m {
        for dir in 0..2 {
            let Some((c, d0)) = cost[idx(p, last, dir)] else {
                continue;
            };
            let path = walk_back(&from, m, n, idx(p, last, dir), first);
            let Some(d_first) = inc(0, first, path[1]) else {
                continue;
            };
            let wrap_rev = u32::from(sense(d_wrap, dir) != dir);
            let total = Cost {
                accel: c.accel + accel_cost(n - 1, d0, d_wrap) + accel_cost(0, d_wrap, d_first),
                reversals: c.reversals + wrap_rev,
            };
            if best.as_ref().is_none_or(|(cb, _)| total.better_than(cb)) {
                best = Some((total, path));
            }
        }
    }
    best
}

/// The arcs of samples 0..n from the back-pointers (`from[j + 1][state(arc_j, arc_{j+1}, ·)]`
/// = the state at j), ending in state `end` = (arc at n−2, arc at n−1, ·); sample 0 is `first`.
fn walk_back(from: &[Vec<usize>], m: usize, n: usize, end: usize, first: usize) -> Vec<usize> {
    let arcs_of = |s: usize| ((s / 2) / m, (s / 2) % m);
    let mut path = vec![first; n];
    let (p, last) = arcs_of(end);
    path[n - 1] = last;
    path[n - 2] = p;
    let mut s = end;
    for j in (1..n - 1).rev() {
        let prev = from[j + 1][s];
        if prev == usize::MAX {
            break;
        }
        path[j - 1] = arcs_of(prev).0;
        s = prev;
    }
    path
}

#[allow(clippy::too_many_arguments)]
fn assemble(
    motion: &CrankMotion,
    g: &ArcGraph<'_>,
    theta: &[Vec<Option<f64>>],
    q: &[f64],
    target: &[f64],
    time_s: &[f64],
    period_s: f64,
    arcs: Vec<usize>,
    cost: f64,
) -> CrankSchedule {
    let n = q.len();
    // Unwrapped crank angle along the path.
    let mut unwrapped = Vec::with_capacity(n);
    let mut incs = Vec::with_capacity(n);
    let mut cur = theta[0][arcs[0]].unwrap_or(0.0);
    let mut max_dev: f64 = 0.0;
    for k in 0..n {
        unwrapped.push(cur);
        let k1 = (k + 1) % n;
        let (a, b) = (arcs[k], arcs[k1]);
        let (d, dev) = match (theta[k][a], theta[k1][b]) {
            (Some(ta), Some(tb)) => g.step(k, a, b, ta, tb).unwrap_or((0.0, 0.0)),
            _ => (0.0, 0.0),
        };
        max_dev = max_dev.max(dev);
        incs.push(d);
        cur += d;
    }
    let total = cur - unwrapped[0];
    let turns = (total / (2.0 * PI)).round() as i64;
    let moving: Vec<f64> = incs.iter().copied().filter(|d| d.abs() > STILL).collect();
    let reversals = (0..moving.len())
        .filter(|&i| moving[i].signum() != moving[(i + 1) % moving.len()].signum())
        .count();
    let drift = turns as f64 * 2.0 * PI / period_s;
    let detrended: Vec<f64> = unwrapped
        .iter()
        .zip(time_s)
        .map(|(th, t)| th - drift * t)
        .collect();
    let (d1, d2) = periodic_cubic_derivatives(time_s, &detrended, period_s);
    let err: Vec<f64> = target.iter().zip(q).map(|(t, c)| t - c).collect();
    CrankSchedule {
        time_s: time_s.to_vec(),
        period_s,
        knee_target_rad: target.to_vec(),
        knee_rad: q.to_vec(),
        theta1_rad: unwrapped,
        omega1_rad_s: d1.iter().map(|v| v + drift).collect(),
        alpha1_rad_s2: d2,
        arc: arcs,
        motion: motion.clone(),
        reversals,
        turns,
        rom_error_rms_rad: (err.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt(),
        rom_error_max_rad: err.iter().fold(0.0, |m: f64, e| m.max(e.abs())),
        max_pass_deviation_rad: max_dev,
        cost_rad2_s3: cost,
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::*;
    use crate::mechanism::fourbar::{Branch, Flexion, FourBar, KneeLink, KneeMap};

    fn linkage() -> KneeLinkage {
        // seed 000's Table 5 crank-rocker, knee on the coupler, flexion clockwise.
        let fb = FourBar::al_kouzbary_2022();
        let zero = fb.pose(0.0, Branch::Plus).assembly().unwrap().theta2;
        let map = KneeMap {
            link: KneeLink::Coupler,
            zero,
            flexion: Flexion::Cw,
        };
        KneeLinkage::new(fb, Branch::Plus, map).unwrap()
    }

    fn uniform(n: usize, period: f64) -> Vec<f64> {
        (0..n).map(|k| period * k as f64 / n as f64).collect()
    }

    #[test]
    fn a_crank_rocker_has_two_arcs_whose_ends_are_dead_centres() {
        let kl = linkage();
        let motions = crank_motions(&kl).unwrap();
        assert_eq!(motions.len(), 1);
        let m = &motions[0];
        assert!(m.cyclic);
        assert_eq!(m.arcs.len(), 2);
        assert_ne!(m.arcs[0].rising(), m.arcs[1].rising());
        // The velocity ratio vanishes at every arc end (a dead centre of the knee link).
        for a in &m.arcs {
            let r = kl.state(a.theta_start).unwrap().velocity_ratio.unwrap();
            assert!(r.abs() < 1e-9, "rate {r} at an arc end");
        }
        // The arcs' knee ends equal the exact swing.
        let sw = kl.swings(crate::mechanism::fourbar::knee::Output::Knee)[0];
        let (lo, hi) = m.swing();
        assert!(
            (lo - sw.min).abs() < 1e-9 && (hi - sw.max).abs() < 1e-9,
            "{lo} {hi} vs {sw:?}"
        );
    }

    #[test]
    fn a_constant_speed_crank_is_recovered_with_one_turn_and_no_reversal() {
        let kl = linkage();
        let (n, period) = (120, 1.2);
        let t = uniform(n, period);
        let w = 2.0 * PI / period;
        let knee: Vec<f64> = t
            .iter()
            .map(|&ti| kl.state(0.3 + w * ti).unwrap().knee_angle)
            .collect();
        let s = schedule(&kl, &t, &knee, period, &ScheduleOptions::default()).unwrap();
        assert_eq!(s.turns.abs(), 1);
        assert_eq!(s.reversals, 0);
        assert!(s.rom_error_max_rad < 1e-9);
        for k in 0..n {
            // The same physical crank angle, and the knee it gives equals the target.
            let d = wrap_angle(s.theta1_rad[k] - (0.3 + w * t[k]));
            assert!(d.abs() < 1e-9, "sample {k}: {d}");
            let back = kl.state(s.theta1_rad[k]).unwrap().knee_angle;
            assert!((back - knee[k]).abs() < 1e-10);
            // A straight line is reproduced exactly by the spline.
            assert!(
                (s.omega1_rad_s[k].abs() - w).abs() < 1e-6 * w,
                "{}",
                s.omega1_rad_s[k]
            );
            assert!(s.alpha1_rad_s2[k].abs() < 1e-6 * w * w);
        }
    }

    #[test]
    fn a_knee_that_reverses_inside_the_swing_makes_the_crank_reverse() {
        let kl = linkage();
        let m = &crank_motions(&kl).unwrap()[0];
        let (lo, hi) = m.swing();
        let (mid, amp) = (0.5 * (lo + hi), 0.25 * (hi - lo));
        let (n, period) = (100, 1.0);
        let t = uniform(n, period);
        let knee: Vec<f64> = t
            .iter()
            .map(|&ti| mid + amp * (2.0 * PI * ti).sin())
            .collect();
        let s = schedule(&kl, &t, &knee, period, &ScheduleOptions::default()).unwrap();
        assert_eq!(s.turns, 0);
        assert_eq!(s.reversals, 2);
        assert_eq!(s.rom_error_max_rad, 0.0);
        assert!(s.arc.iter().all(|&a| a == s.arc[0]), "stays on one arc");
        for k in 0..n {
            let back = kl.state(s.theta1_rad[k]).unwrap().knee_angle;
            assert!((back - knee[k]).abs() < 1e-10);
        }
    }

    #[test]
    fn a_target_beyond_the_swing_is_clipped_and_followed_exactly_inside_it() {
        let kl = linkage();
        let m = &crank_motions(&kl).unwrap()[0];
        let (lo, hi) = m.swing();
        let (mid, amp) = (0.5 * (lo + hi), 0.6 * (hi - lo));
        let (n, period) = (200, 1.0);
        let t = uniform(n, period);
        let knee: Vec<f64> = t
            .iter()
            .map(|&ti| mid + amp * (2.0 * PI * ti).cos())
            .collect();
        let s = schedule(&kl, &t, &knee, period, &ScheduleOptions::default()).unwrap();
        // Hand calculation of the clipping error, sample by sample.
        let err: Vec<f64> = knee.iter().map(|q| q - q.clamp(lo, hi)).collect();
        let rms = (err.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
        assert!((s.rom_error_rms_rad - rms).abs() < 1e-12);
        assert_eq!(
            s.knee_rad,
            knee.iter().map(|q| q.clamp(lo, hi)).collect::<Vec<_>>()
        );
        // The crank dwells at each dead centre while the target is clipped; going on and
        // turning back are both admissible there (the cost decides), so only the parity holds.
        assert!(s.turns.abs() <= 1);
        assert_eq!(s.reversals % 2, 0);
        assert_eq!(s.max_pass_deviation_rad, 0.0);
        for k in 0..n {
            let back = kl.state(s.theta1_rad[k]).unwrap().knee_angle;
            assert!((back - s.knee_rad[k]).abs() < 1e-9, "sample {k}");
        }
    }

    #[test]
    fn bad_samples_are_refused_naming_the_field() {
        let kl = linkage();
        let e = schedule(
            &kl,
            &[0.0, 0.1],
            &[0.1, 0.2],
            1.0,
            &ScheduleOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("knee_target"), "{e}");
        let e = schedule(
            &kl,
            &[0.0, 0.1, 0.2, 1.5],
            &[0.1; 4],
            1.0,
            &ScheduleOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("time"), "{e}");
        let e = schedule(
            &kl,
            &[0.0, 0.1, 0.2, 0.3],
            &[0.1, f64::NAN, 0.1, 0.1],
            1.0,
            &ScheduleOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("knee_target"), "{e}");
        let e = schedule(
            &kl,
            &[0.0, 0.1, 0.2, 0.3],
            &[0.1; 4],
            0.0,
            &ScheduleOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("period"), "{e}");
    }
}
