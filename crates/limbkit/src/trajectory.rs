//! Joint trajectories: the quintic of seed 001 Eqs 22–23, quintic splines through via points,
//! periodic gait trajectories, and joint-limit checks.
//!
//! * [`Quintic`]: `θ(t) = Σ s_k t^k` between `(t0, θ0, θ̇0, θ̈0)` and `(tf, θf, θ̇f, θ̈f)` (Eq 23).
//!   [`Quintic::coefficients`] returns the paper's **absolute-time** coefficients `s0..s5`
//!   (Eq 22 is written in `t`, not `t − t0`); evaluation uses the local time `t − t0`, which is
//!   better conditioned and equal in exact arithmetic.
//! * [`QuinticSpline`]: segments of quintics. [`QuinticSpline::from_states`] joins given
//!   position/velocity/acceleration states (continuous θ, θ̇, θ̈ by construction);
//!   [`QuinticSpline::interpolate`] passes through positions only and chooses each via point's
//!   velocity and acceleration so that jerk and snap are continuous too (the quintic spline,
//!   C⁴), with clamped ends or periodic wrap-around.
//! * [`Trajectory`]: one profile per joint; [`Trajectory::from_gait_cycle`] builds a periodic
//!   trajectory from a gait-cycle curve (phase in % and angle per joint, plain arrays) and a
//!   cycle duration; [`Trajectory::seed001_preset`] is the paper's Fig. 2 case.
//! * [`Samples`]: a trajectory on a time grid, with [`Samples::violations`] against joint limits
//!   (reported as data, never clamped).
//!
//! **Why a periodic quintic spline for gait curves.** A gait cycle repeats, so the trajectory's
//! position, velocity and acceleration must be continuous across 100 % → 0 %, and a
//! researcher's mean curve must be passed through, not smoothed away. The periodic quintic
//! spline interpolates every sample and is C⁴ everywhere including the wrap-around, so even the
//! motor jerk (θ⃛) is continuous; a periodic cubic spline would leave jerk discontinuous at every
//! sample, and a truncated Fourier series does not pass through the data.
//!
//! Seed 001 plans each joint with one rest-to-rest quintic over the 2.52 s cycle (Section 2.7),
//! but its Table 2 velocity and acceleration maxima are far above what that gives
//! (ERRATA.md "Trajectory"); the preset here goes min → max over the first half and back over
//! the second, as the reference implementation does, and `limbkit reproduce` shows the gap.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

use crate::chain::JointLimits;
use crate::error::InvalidInput;

/// Position, velocity and acceleration of one joint at one instant (rad, rad/s, rad/s² or
/// m, m/s, m/s²).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct State {
    /// Position.
    pub position: f64,
    /// Velocity.
    pub velocity: f64,
    /// Acceleration.
    pub acceleration: f64,
}

impl State {
    /// A state at rest at `position`.
    pub fn rest(position: f64) -> Self {
        Self {
            position,
            velocity: 0.0,
            acceleration: 0.0,
        }
    }

    fn finite(&self) -> bool {
        self.position.is_finite() && self.velocity.is_finite() && self.acceleration.is_finite()
    }
}

/// A fifth-order polynomial between two boundary states (seed 001 Eqs 22–23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic {
    t0: f64,
    tf: f64,
    /// Coefficients in local time τ = t − t0.
    c: [f64; 6],
}

impl Quintic {
    /// The quintic from `start` at `t0` to `end` at `tf` (s).
    ///
    /// # Errors
    /// [`InvalidInput`] unless `t0 < tf` and everything is finite.
    pub fn new(t0: f64, tf: f64, start: State, end: State) -> Result<Self, InvalidInput> {
        if !(t0.is_finite() && tf.is_finite() && tf > t0) {
            return Err(InvalidInput::new(
                "quintic times",
                format!("t0 = {t0} s, tf = {tf} s"),
                "need finite t0 < tf",
            ));
        }
        if !(start.finite() && end.finite()) {
            return Err(InvalidInput::new(
                "quintic boundary states",
                "",
                "must be finite",
            ));
        }
        Ok(Self {
            t0,
            tf,
            c: hermite5(tf - t0, &start, &end),
        })
    }

    /// Rest-to-rest quintic from `theta0` to `thetaf` (zero velocity and acceleration at both
    /// ends), as seed 001 Section 2.7 assumes.
    ///
    /// # Errors
    /// As [`Quintic::new`].
    pub fn rest_to_rest(t0: f64, tf: f64, theta0: f64, thetaf: f64) -> Result<Self, InvalidInput> {
        Self::new(t0, tf, State::rest(theta0), State::rest(thetaf))
    }

    /// Start time (s).
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End time (s).
    pub fn tf(&self) -> f64 {
        self.tf
    }

    /// The absolute-time coefficients `[s0, …, s5]` of Eq 22, `θ(t) = Σ s_k t^k`, i.e. the
    /// solution of Eq 23's 6 × 6 system.
    pub fn coefficients(&self) -> [f64; 6] {
        // Expand Σ c_k (t − t0)^k with binomial coefficients.
        let binom = [
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            [1.0, 2.0, 1.0, 0.0, 0.0, 0.0],
            [1.0, 3.0, 3.0, 1.0, 0.0, 0.0],
            [1.0, 4.0, 6.0, 4.0, 1.0, 0.0],
            [1.0, 5.0, 10.0, 10.0, 5.0, 1.0],
        ];
        let mut s = [0.0; 6];
        for (k, row) in binom.iter().enumerate() {
            for (j, b) in row.iter().enumerate().take(k + 1) {
                s[j] += self.c[k] * b * (-self.t0).powi((k - j) as i32);
            }
        }
        s
    }

    /// θ, θ̇, θ̈ at time `t` (s). The polynomial is evaluated as is, also outside [t0, tf].
    pub fn eval(&self, t: f64) -> State {
        eval_poly(&self.c, t - self.t0)
    }

    /// Third derivative θ⃛ at `t`.
    pub fn jerk(&self, t: f64) -> f64 {
        let c = &self.c;
        let x = t - self.t0;
        6.0 * c[3] + x * (24.0 * c[4] + x * 60.0 * c[5])
    }
}

fn eval_poly(c: &[f64; 6], x: f64) -> State {
    State {
        position: c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5])))),
        velocity: c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5]))),
        acceleration: 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5])),
    }
}

/// Local coefficients of the quintic Hermite segment of duration `h`.
fn hermite5(h: f64, a: &State, b: &State) -> [f64; 6] {
    let d = b.position - a.position;
    let (v0, v1, a0, a1) = (a.velocity, b.velocity, a.acceleration, b.acceleration);
    let h2 = h * h;
    let h3 = h2 * h;
    [
        a.position,
        v0,
        a0 / 2.0,
        (20.0 * d - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
        (-30.0 * d + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h3 * h),
        (12.0 * d - 6.0 * (v1 + v0) * h + (a1 - a0) * h2) / (2.0 * h3 * h2),
    ]
}

/// Jerk and snap at both ends of a Hermite segment, as linear functionals of
/// `[p0, v0, a0, p1, v1, a1]`: rows `jerk(0), jerk(h), snap(0), snap(h)`.
fn end_derivatives(h: f64) -> [[f64; 6]; 4] {
    let mut rows = [[0.0; 6]; 4];
    for k in 0..6 {
        let mut x = [0.0; 6];
        x[k] = 1.0;
        let a = State {
            position: x[0],
            velocity: x[1],
            acceleration: x[2],
        };
        let b = State {
            position: x[3],
            velocity: x[4],
            acceleration: x[5],
        };
        let c = hermite5(h, &a, &b);
        rows[0][k] = 6.0 * c[3];
        rows[1][k] = 6.0 * c[3] + 24.0 * c[4] * h + 60.0 * c[5] * h * h;
        rows[2][k] = 24.0 * c[4];
        rows[3][k] = 24.0 * c[4] + 120.0 * c[5] * h;
    }
    rows
}

/// End conditions of [`QuinticSpline::interpolate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ends {
    /// Given velocity and acceleration at the first and last point.
    Clamped {
        /// State derivatives at the start (position ignored).
        start: State,
        /// State derivatives at the end (position ignored).
        end: State,
    },
    /// The last point equals the first and the curve repeats with period `t_last − t_first`.
    Periodic,
}

/// A piecewise quintic `θ(t)` on `[t_first, t_last]` with continuous θ, θ̇, θ̈.
#[derive(Debug, Clone, PartialEq)]
pub struct QuinticSpline {
    segments: Vec<Quintic>,
}

fn check_times(times: &[f64], field: &str) -> Result<(), InvalidInput> {
    if times.len() < 2 {
        return Err(InvalidInput::new(
            field,
            times.len(),
            "need at least two points",
        ));
    }
    for w in times.windows(2) {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(InvalidInput::new(
                field,
                format!("{} then {}", w[0], w[1]),
                "times must be finite and strictly increasing",
            ));
        }
    }
    Ok(())
}

impl QuinticSpline {
    /// Joins the states `states[k]` at `times[k]` (s) with quintic segments: θ, θ̇ and θ̈ are
    /// continuous and equal the given states at every via point.
    ///
    /// # Errors
    /// [`InvalidInput`] for fewer than two points, unequal lengths, times not strictly
    /// increasing, or non-finite values.
    pub fn from_states(times: &[f64], states: &[State]) -> Result<Self, InvalidInput> {
        check_times(times, "via times")?;
        if states.len() != times.len() {
            return Err(InvalidInput::new(
                "via states",
                states.len(),
                format!("need one state per time ({})", times.len()),
            ));
        }
        let segments = (0..times.len() - 1)
            .map(|k| Quintic::new(times[k], times[k + 1], states[k], states[k + 1]))
            .collect::<Result<_, _>>()?;
        Ok(Self { segments })
    }

    /// The quintic spline through `positions[k]` at `times[k]` (s): velocities and
    /// accelerations at the via points are chosen so that jerk and snap are continuous as well
    /// (C⁴). With [`Ends::Periodic`] the last position must equal the first, and the spline is
    /// C⁴ across the wrap-around.
    ///
    /// Solves a dense linear system of size 2 × (number of unknown via states): meant for up
    /// to a few hundred points.
    ///
    /// # Errors
    /// [`InvalidInput`] as [`QuinticSpline::from_states`], a periodic curve whose ends differ,
    /// or a singular system.
    pub fn interpolate(times: &[f64], positions: &[f64], ends: Ends) -> Result<Self, InvalidInput> {
        check_times(times, "via times")?;
        let k = times.len();
        if positions.len() != k || positions.iter().any(|p| !p.is_finite()) {
            return Err(InvalidInput::new(
                "via positions",
                positions.len(),
                format!("need {k} finite positions"),
            ));
        }
        let mut states: Vec<State> = positions.iter().map(|&p| State::rest(p)).collect();
        let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let rows: Vec<[[f64; 6]; 4]> = h.iter().map(|&hh| end_derivatives(hh)).collect();
        // Unknown (v, a) per knot index; `unknown[i] = Some(column)`.
        let (unknown, eq_knots): (Vec<Option<usize>>, Vec<usize>) = match ends {
            Ends::Clamped { start, end } => {
                states[0].velocity = start.velocity;
                states[0].acceleration = start.acceleration;
                states[k - 1].velocity = end.velocity;
                states[k - 1].acceleration = end.acceleration;
                let u = (0..k)
                    .map(|i| (i > 0 && i < k - 1).then(|| 2 * (i - 1)))
                    .collect();
                (u, (1..k - 1).collect())
            }
            Ends::Periodic => {
                let span = (positions[k - 1] - positions[0]).abs();
                let scale = positions.iter().fold(1.0_f64, |m, p| m.max(p.abs()));
                if span > 1e-9 * scale {
                    return Err(InvalidInput::new(
                        "periodic positions",
                        format!("first {} last {}", positions[0], positions[k - 1]),
                        "a periodic curve must end where it starts",
                    ));
                }
                let u = (0..k).map(|i| Some(2 * (i % (k - 1)))).collect();
                (u, (0..k - 1).collect())
            }
        };
        let nu = 2 * eq_knots.len();
        if nu > 0 {
            let mut a = DMatrix::<f64>::zeros(nu, nu);
            let mut rhs = DVector::<f64>::zeros(nu);
            let nseg = k - 1;
            for (e, &knot) in eq_knots.iter().enumerate() {
                // Segment L ends at `knot`, segment R starts there.
                let (l, r) = match ends {
                    Ends::Periodic => ((knot + nseg - 1) % nseg, knot),
                    Ends::Clamped { .. } => (knot - 1, knot),
                };
                // jerk_L(h) − jerk_R(0) = 0 and snap_L(h) − snap_R(0) = 0.
                for (row, (li, ri)) in [(1usize, 0usize), (3, 2)].into_iter().enumerate() {
                    let eq = 2 * e + row;
                    for (seg, fi, sign) in [(l, li, 1.0), (r, ri, -1.0)] {
                        let coef = &rows[seg][fi];
                        for (side, knot_idx) in [(0usize, seg), (1, seg + 1)] {
                            let base = 3 * side;
                            // Position is known.
                            rhs[eq] -= sign * coef[base] * states[knot_idx].position;
                            match unknown[knot_idx] {
                                Some(col) => {
                                    a[(eq, col)] += sign * coef[base + 1];
                                    a[(eq, col + 1)] += sign * coef[base + 2];
                                }
                                None => {
                                    rhs[eq] -= sign
                                        * (coef[base + 1] * states[knot_idx].velocity
                                            + coef[base + 2] * states[knot_idx].acceleration);
                                }
                            }
                        }
                    }
                }
            }
            // Scale rows for conditioning.
            for r in 0..nu {
                let m = a.row(r).amax();
                if m > 0.0 {
                    a.row_mut(r).scale_mut(1.0 / m);
                    rhs[r] /= m;
                }
            }
            let x = a.lu().solve(&rhs).ok_or_else(|| {
                InvalidInput::new("via points", k, "the spline system is singular")
            })?;
            for (i, s) in states.iter_mut().enumerate() {
                if let Some(col) = unknown[i] {
                    s.velocity = x[col];
                    s.acceleration = x[col + 1];
                }
            }
        }
        Self::from_states(times, &states)
    }

    /// The segments, in time order.
    pub fn segments(&self) -> &[Quintic] {
        &self.segments
    }

    /// First time (s).
    pub fn start(&self) -> f64 {
        self.segments[0].t0
    }

    /// Last time (s).
    pub fn end(&self) -> f64 {
        self.segments[self.segments.len() - 1].tf
    }

    fn segment_at(&self, t: f64) -> &Quintic {
        let i = self.segments.partition_point(|s| s.tf < t);
        &self.segments[i.min(self.segments.len() - 1)]
    }

    /// θ, θ̇, θ̈ at `t` (s); outside the spline's span the first or last segment's polynomial
    /// is continued.
    pub fn eval(&self, t: f64) -> State {
        self.segment_at(t).eval(t)
    }

    /// θ⃛ at `t` (s).
    pub fn jerk(&self, t: f64) -> f64 {
        self.segment_at(t).jerk(t)
    }
}

/// One joint's profile in a [`Trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// A spline over its own span; outside it the end segments are continued.
    Spline(QuinticSpline),
    /// A spline that repeats with period `end − start` (time wrapped into the span).
    Periodic(QuinticSpline),
}

impl Profile {
    /// θ, θ̇, θ̈ at `t` (s).
    pub fn eval(&self, t: f64) -> State {
        match self {
            Profile::Spline(s) => s.eval(t),
            Profile::Periodic(s) => {
                let (a, b) = (s.start(), s.end());
                let tw = a + (t - a).rem_euclid(b - a);
                s.eval(tw)
            }
        }
    }

    fn span(&self) -> (f64, f64) {
        match self {
            Profile::Spline(s) | Profile::Periodic(s) => (s.start(), s.end()),
        }
    }

    fn knots(&self) -> Vec<f64> {
        match self {
            Profile::Spline(s) | Profile::Periodic(s) => {
                let mut k: Vec<f64> = s.segments.iter().map(|q| q.t0).collect();
                k.push(s.end());
                k
            }
        }
    }
}

/// A trajectory for every joint of a chain over `[start, end]` (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    profiles: Vec<Profile>,
    start: f64,
    end: f64,
}

impl Trajectory {
    /// A trajectory from one profile per joint; its span is the intersection of theirs.
    ///
    /// # Errors
    /// [`InvalidInput`] for no profile or profiles with no common span.
    pub fn new(profiles: Vec<Profile>) -> Result<Self, InvalidInput> {
        if profiles.is_empty() {
            return Err(InvalidInput::new(
                "trajectory",
                0,
                "needs at least one joint",
            ));
        }
        let start = profiles.iter().map(|p| p.span().0).fold(f64::MIN, f64::max);
        let end = profiles.iter().map(|p| p.span().1).fold(f64::MAX, f64::min);
        if end <= start {
            return Err(InvalidInput::new(
                "trajectory",
                format!("[{start}, {end}] s"),
                "the joints' profiles do not overlap in time",
            ));
        }
        Ok(Self {
            profiles,
            start,
            end,
        })
    }

    /// Seed 001's gait-cycle preset (Section 2.7, Fig. 2): every joint goes rest-to-rest by one
    /// quintic from `theta_min` to `theta_max` over the first half of `period` (s) and back over
    /// the second half. Periodic, with θ, θ̇, θ̈ continuous (all zero at the turning points).
    /// The paper's values: Table 2's limits and T = 2.52 s
    /// ([`Trajectory::seed001_table2`]).
    ///
    /// # Errors
    /// [`InvalidInput`] for unequal lengths, a non-positive period or non-finite angles.
    pub fn seed001_preset(
        theta_min: &[f64],
        theta_max: &[f64],
        period: f64,
    ) -> Result<Self, InvalidInput> {
        if theta_min.len() != theta_max.len() {
            return Err(InvalidInput::new(
                "theta_max",
                theta_max.len(),
                format!("need one entry per theta_min ({})", theta_min.len()),
            ));
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(InvalidInput::new("period", period, "must be positive"));
        }
        let times = [0.0, period / 2.0, period];
        let profiles = theta_min
            .iter()
            .zip(theta_max)
            .map(|(&lo, &hi)| {
                QuinticSpline::from_states(
                    &times,
                    &[State::rest(lo), State::rest(hi), State::rest(lo)],
                )
                .map(Profile::Periodic)
            })
            .collect::<Result<_, _>>()?;
        Self::new(profiles)
    }

    /// The preset with seed 001 Table 2's position ranges and the paper's 2.52 s cycle.
    pub fn seed001_table2() -> Self {
        Self::seed001_preset(&SEED001_THETA_MIN, &SEED001_THETA_MAX, SEED001_CYCLE_S)
            .unwrap_or_else(|_| unreachable!("constant, valid preset"))
    }

    /// A periodic trajectory from gait-cycle curves: `phase_pct` (0–100 %, strictly
    /// increasing, shared by all joints), `angles[j]` the angle of joint `j` at each phase (rad
    /// or m), and the cycle duration (s). Time is `phase / 100 · duration`. A sample at 100 %
    /// must repeat the 0 % sample (it is then the same point); without it, the curve closes
    /// from the last sample back to the first. Interpolated by the periodic quintic spline
    /// (see the module documentation).
    ///
    /// # Errors
    /// [`InvalidInput`] for fewer than three distinct phases, phases outside [0, 100] or not
    /// increasing, unequal lengths, non-finite values, a 100 % sample that differs from the 0 %
    /// one, or a non-positive duration.
    pub fn from_gait_cycle(
        phase_pct: &[f64],
        angles: &[Vec<f64>],
        cycle_duration: f64,
    ) -> Result<Self, InvalidInput> {
        if !(cycle_duration.is_finite() && cycle_duration > 0.0) {
            return Err(InvalidInput::new(
                "cycle_duration",
                cycle_duration,
                "must be positive (s)",
            ));
        }
        if phase_pct.iter().any(|p| !(0.0..=100.0).contains(p)) {
            return Err(InvalidInput::new(
                "phase_pct",
                "",
                "phases must lie in [0, 100] %",
            ));
        }
        check_times(phase_pct, "phase_pct")?;
        let closes = phase_pct.last() == Some(&100.0);
        if closes && phase_pct[0] != 0.0 {
            return Err(InvalidInput::new(
                "phase_pct",
                phase_pct[0],
                "a curve with a 100 % sample must start at 0 %",
            ));
        }
        let distinct = phase_pct.len() - usize::from(closes);
        if distinct < 3 {
            return Err(InvalidInput::new(
                "phase_pct",
                distinct,
                "need at least three distinct phases",
            ));
        }
        let mut times: Vec<f64> = phase_pct[..distinct]
            .iter()
            .map(|p| p / 100.0 * cycle_duration)
            .collect();
        times.push(times[0] + cycle_duration);
        let mut profiles = Vec::with_capacity(angles.len());
        for (j, a) in angles.iter().enumerate() {
            if a.len() != phase_pct.len() || a.iter().any(|v| !v.is_finite()) {
                return Err(InvalidInput::new(
                    format!("angles[{j}]"),
                    a.len(),
                    format!("need {} finite values, one per phase", phase_pct.len()),
                ));
            }
            if closes {
                let d = (a[a.len() - 1] - a[0]).abs();
                if d > 1e-6 {
                    return Err(InvalidInput::new(
                        format!("angles[{j}]"),
                        format!("{} at 0 %, {} at 100 %", a[0], a[a.len() - 1]),
                        "the 100 % sample must equal the 0 % sample (within 1e-6); drop it to let the periodic spline close the cycle",
                    ));
                }
            }
            let mut pos: Vec<f64> = a[..distinct].to_vec();
            pos.push(a[0]);
            let s = QuinticSpline::interpolate(&times, &pos, Ends::Periodic)?;
            profiles.push(Profile::Periodic(s));
        }
        Self::new(profiles)
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.profiles.len()
    }

    /// Start of the common span (s).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// End of the common span (s).
    pub fn end(&self) -> f64 {
        self.end
    }

    /// The per-joint profiles.
    pub fn profiles(&self) -> &[Profile] {
        &self.profiles
    }

    /// Joint positions, velocities and accelerations at `t` (s) into the slices (one entry per
    /// joint). Allocates nothing.
    pub fn eval_into(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        for (j, p) in self.profiles.iter().enumerate() {
            let s = p.eval(t);
            q[j] = s.position;
            qd[j] = s.velocity;
            qdd[j] = s.acceleration;
        }
    }

    /// The trajectory on the grid `start, start + dt, …, end` (the end included).
    ///
    /// # Errors
    /// [`InvalidInput`] for a non-positive or non-finite `dt`, or more than 10⁷ samples.
    pub fn sample(&self, dt: f64) -> Result<Samples, InvalidInput> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(InvalidInput::new("dt", dt, "must be positive (s)"));
        }
        let steps = ((self.end - self.start) / dt - 1e-9).ceil();
        if steps > 1e7 {
            return Err(InvalidInput::new("dt", dt, "more than 10^7 samples"));
        }
        let steps = steps.max(1.0) as usize;
        let times: Vec<f64> = (0..=steps)
            .map(|k| (self.start + k as f64 * dt).min(self.end))
            .collect();
        Ok(self.sample_at(&times))
    }

    /// The trajectory at the given times (s).
    pub fn sample_at(&self, times: &[f64]) -> Samples {
        let n = self.dof();
        let mut s = Samples {
            t: times.to_vec(),
            q: Vec::with_capacity(times.len()),
            qd: Vec::with_capacity(times.len()),
            qdd: Vec::with_capacity(times.len()),
            tau: None,
        };
        for &t in times {
            let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            self.eval_into(t, &mut q, &mut qd, &mut qdd);
            s.q.push(q);
            s.qd.push(qd);
            s.qdd.push(qdd);
        }
        s
    }

    /// Checks every joint against `limits` on the grid of step `dt` (s) plus every via point,
    /// and returns the worst excess per joint and quantity (position, velocity, acceleration).
    ///
    /// # Errors
    /// [`InvalidInput`] for a wrong number of limits or a bad `dt`.
    pub fn check_limits(
        &self,
        limits: &[JointLimits],
        dt: f64,
    ) -> Result<Vec<LimitViolation>, InvalidInput> {
        if limits.len() != self.dof() {
            return Err(InvalidInput::new(
                "limits",
                limits.len(),
                format!("need one per joint ({})", self.dof()),
            ));
        }
        let mut s = self.sample(dt)?;
        let mut extra: Vec<f64> = self
            .profiles
            .iter()
            .flat_map(Profile::knots)
            .filter(|t| *t >= self.start && *t <= self.end)
            .collect();
        extra.sort_by(f64::total_cmp);
        let more = self.sample_at(&extra);
        s.t.extend(more.t);
        s.q.extend(more.q);
        s.qd.extend(more.qd);
        s.qdd.extend(more.qdd);
        Ok(s.violations(limits))
    }
}

/// Relative slack for limit checks (round-off of trajectories that touch a limit).
const ROUND_OFF: f64 = 1e-12;

/// Seed 001 Table 2 lower position limits (rad).
pub const SEED001_THETA_MIN: [f64; 3] = [0.0, -0.32, 0.0];
/// Seed 001 Table 2 upper position limits (rad).
pub const SEED001_THETA_MAX: [f64; 3] = [0.58, 0.15, 0.18];
/// Seed 001's gait-cycle duration (s), Section 2.7.
pub const SEED001_CYCLE_S: f64 = 2.52;

/// Which quantity a limit bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// Joint position range.
    Position,
    /// |q̇|.
    Velocity,
    /// |q̈|.
    Acceleration,
    /// |τ| (torque or force).
    Effort,
}

impl std::fmt::Display for LimitKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            LimitKind::Position => "position",
            LimitKind::Velocity => "velocity",
            LimitKind::Acceleration => "acceleration",
            LimitKind::Effort => "effort",
        })
    }
}

/// The worst excess of one joint over one limit along a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitViolation {
    /// 0-based joint index.
    pub joint: usize,
    /// Which limit.
    pub kind: LimitKind,
    /// Time of the worst excess (s).
    pub t_s: f64,
    /// The value there (joint SI unit).
    pub value: f64,
    /// The bound it exceeds (the nearer position bound, or the magnitude limit).
    pub limit: f64,
    /// Number of samples outside the limit.
    pub samples: usize,
}

/// A trajectory at discrete times: `q[k]`, `qd[k]`, `qdd[k]` at `t[k]`, optionally with the
/// joint efforts `tau[k]` (filled by [`crate::chain::Chain::torques_along`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Samples {
    /// Times (s).
    pub t: Vec<f64>,
    /// Positions per time.
    pub q: Vec<Vec<f64>>,
    /// Velocities per time.
    pub qd: Vec<Vec<f64>>,
    /// Accelerations per time.
    pub qdd: Vec<Vec<f64>>,
    /// Efforts per time (N·m or N), if computed.
    pub tau: Option<Vec<Vec<f64>>>,
}

impl Samples {
    /// Largest |value| of joint `j`'s `kind` over the samples (0 if none).
    pub fn max_abs(&self, j: usize, kind: LimitKind) -> f64 {
        let rows: &[Vec<f64>] = match kind {
            LimitKind::Position => &self.q,
            LimitKind::Velocity => &self.qd,
            LimitKind::Acceleration => &self.qdd,
            LimitKind::Effort => self.tau.as_deref().unwrap_or(&[]),
        };
        rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max)
    }

    /// The worst excess per joint and limit (position, velocity, acceleration, and effort when
    /// efforts are present); empty if everything is within limits. An excess below 1e-12 of
    /// max(1, |limit|) is round-off of a trajectory that touches its limit and is not reported.
    /// Limits beyond the samples' joints are ignored.
    pub fn violations(&self, limits: &[JointLimits]) -> Vec<LimitViolation> {
        let mut out = Vec::new();
        for (j, l) in limits.iter().enumerate() {
            let mut check =
                |kind: LimitKind, rows: &[Vec<f64>], bound: &dyn Fn(f64) -> (f64, f64)| {
                    let mut worst: Option<LimitViolation> = None;
                    let mut count = 0;
                    for (k, r) in rows.iter().enumerate() {
                        let Some(&v) = r.get(j) else { continue };
                        let (excess, lim) = bound(v);
                        if excess > ROUND_OFF * lim.abs().max(1.0) {
                            count += 1;
                            let old = worst.map_or(0.0, |w| bound(w.value).0);
                            if worst.is_none() || excess > old {
                                worst = Some(LimitViolation {
                                    joint: j,
                                    kind,
                                    t_s: self.t[k],
                                    value: v,
                                    limit: lim,
                                    samples: 0,
                                });
                            }
                        }
                    }
                    if let Some(mut w) = worst {
                        w.samples = count;
                        out.push(w);
                    }
                };
            if let Some([lo, hi]) = l.position {
                check(LimitKind::Position, &self.q, &|v| {
                    if v < lo { (lo - v, lo) } else { (v - hi, hi) }
                });
            }
            for (kind, rows, lim) in [
                (LimitKind::Velocity, &self.qd, l.velocity),
                (LimitKind::Acceleration, &self.qdd, l.acceleration),
            ] {
                if let Some(m) = lim {
                    check(kind, rows, &|v| (v.abs() - m, m));
                }
            }
            if let (Some(m), Some(tau)) = (l.effort, &self.tau) {
                check(LimitKind::Effort, tau, &|v| (v.abs() - m, m));
            }
        }
        out
    }
}
