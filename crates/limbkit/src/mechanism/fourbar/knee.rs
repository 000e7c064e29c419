//! The four-bar as a knee: one assembly branch, one link carrying the shank, the knee angle
//! from a stated reference, transmission and toggle flags, knee torque from crank torque, and
//! continuous sweeps with exact swings (seed 000 Eqs 18–20, seed000.eq18, seed000.eq19,
//! seed000.eq20; ERRATA.md items 7–9).
//!
//! A [`KneeLinkage`] fixes everything the paper leaves open: the [`Branch`] (Eq 18 picks one
//! root without saying so), the [`KneeMap`] (which link is the shank, its straight-knee angle
//! and flexion sense: Eqs 18/20 use the coupler, Eq 19 the rocker), the efficiency η applied to
//! torque, the transmission-angle limit μ_min (40° by default, the usual design rule) and the
//! angular tolerance within which a pose counts as a toggle.

use std::f64::consts::PI;

use super::{Assembly, Branch, FourBar, FourBarError, InputRange, KneeLink, KneeMap, wrap_angle};

/// The default transmission-angle limit μ_min: 40° (a common design rule for linkages).
pub const DEFAULT_MU_MIN: f64 = 40.0 * PI / 180.0;
/// The default toggle tolerance: a pose within 1° of a toggle is flagged.
pub const DEFAULT_TOGGLE_TOLERANCE: f64 = PI / 180.0;

/// A four-bar used as a knee, with every convention stated.
///
/// Knee torque and the torque ratio are positive in the flexion sense of the knee angle (see
/// [`KneeMap`]); the crank torque is positive counter-clockwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeLinkage {
    /// The geometry.
    pub fourbar: FourBar,
    /// The assembly branch, fixed for every pose.
    pub branch: Branch,
    /// How the knee angle is read.
    pub knee: KneeMap,
    efficiency: f64,
    mu_min: f64,
    toggle_tolerance: f64,
}

/// The knee at one crank angle, on the linkage's branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeState {
    /// The pose.
    pub assembly: Assembly,
    /// Transmission angle μ (rad, [0, π]).
    pub mu: f64,
    /// Knee angle (rad, flexion positive, wrapped to (−π, π]).
    pub knee_angle: f64,
    /// dθ2/dθ1 (`None`: infinite, input dead point).
    pub dtheta2_dtheta1: Option<f64>,
    /// dθ3/dθ1 (`None`: infinite, input dead point).
    pub dtheta3_dtheta1: Option<f64>,
    /// d(knee angle)/dθ1 (`None`: infinite).
    pub velocity_ratio: Option<f64>,
    /// τ_knee/τ1 = η·dθ1/d(knee angle) by virtual work (`None`: infinite, output toggle).
    pub torque_ratio: Option<f64>,
    /// The paper's Eq 19 ratio η·(r3/r1)·cos(θ2 − θ3 − π/2), as printed (no knee sign).
    pub torque_ratio_eq19: f64,
    /// min(μ, π − μ) < μ_min: poor force transmission.
    pub low_transmission: bool,
    /// Within the toggle tolerance of an input dead point (coupler along the rocker): the
    /// crank cannot drive the knee here.
    pub input_dead_point: bool,
    /// Within the toggle tolerance of an output toggle (the knee link momentarily at rest):
    /// the torque ratio grows without bound.
    pub output_toggle: bool,
}

impl KneeState {
    /// Knee torque (N·m, flexion-positive) for crank torque `tau_in` (N·m, CCW-positive);
    /// `None` at an output toggle.
    pub fn knee_torque(&self, tau_in: f64) -> Option<f64> {
        self.torque_ratio.map(|r| r * tau_in)
    }
}

/// The extreme values of an angle over one connected motion of the crank on one branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Swing {
    /// Start of the crank interval (rad); −π for a full turn.
    pub theta1_start: f64,
    /// Width of the crank interval (rad); 2π for a full turn.
    pub theta1_width: f64,
    /// Smallest value of the (unwrapped) angle (rad), wrapped to (−π, π].
    pub min: f64,
    /// Largest value (rad) = `min` + `range` (so it may exceed π).
    pub max: f64,
    /// `max − min` (rad).
    pub range: f64,
    /// Crank angle at the minimum (rad).
    pub theta1_at_min: f64,
    /// Crank angle at the maximum (rad).
    pub theta1_at_max: f64,
    /// The angle makes full turns over the crank motion (then `range` = 2π).
    pub full_turn: bool,
}

/// Which angle a [`Swing`] is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Output {
    /// The coupler angle θ2.
    Coupler,
    /// The rocker angle θ3.
    Rocker,
    /// The knee angle (see [`KneeMap`]).
    Knee,
}

/// States along a list of crank angles, on one branch.
#[derive(Debug, Clone, PartialEq)]
pub struct KneeSweep {
    /// Crank angles asked for (rad, as given).
    pub theta1: Vec<f64>,
    /// The state at each, `None` where the linkage does not assemble.
    pub states: Vec<Option<KneeState>>,
}

impl KneeSweep {
    /// `n` crank angles equally spaced over (−π, π]: θ1_k = −π + 2π·(k + 1)/n.
    pub fn uniform_angles(n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| -PI + 2.0 * PI * (k as f64 + 1.0) / n as f64)
            .collect()
    }

    /// The largest loop-closure residual along the sweep (m), 0 if nothing assembles.
    pub fn max_loop_residual(&self, fb: &FourBar) -> f64 {
        self.states
            .iter()
            .flatten()
            .map(|s| s.assembly.loop_residual(fb))
            .fold(0.0, f64::max)
    }
}

impl KneeLinkage {
    /// A knee linkage with efficiency 1, μ_min = 40° and a 1° toggle tolerance.
    ///
    /// # Errors
    /// [`FourBarError::NeverAssembles`] if no crank angle closes the loop, and
    /// [`FourBarError::NotFinite`] for a non-finite knee zero.
    pub fn new(fourbar: FourBar, branch: Branch, knee: KneeMap) -> Result<Self, FourBarError> {
        fourbar.require_assembly()?;
        if !knee.zero.is_finite() {
            return Err(FourBarError::NotFinite {
                field: "knee_zero",
                value: knee.zero,
            });
        }
        Ok(Self {
            fourbar,
            branch,
            knee,
            efficiency: 1.0,
            mu_min: DEFAULT_MU_MIN,
            toggle_tolerance: DEFAULT_TOGGLE_TOLERANCE,
        })
    }

    /// The same linkage with efficiency η ∈ (0, 1] applied to torque (power in at the crank,
    /// η of it out at the knee).
    ///
    /// # Errors
    /// [`FourBarError::Setting`] outside (0, 1].
    pub fn with_efficiency(mut self, eta: f64) -> Result<Self, FourBarError> {
        if !(eta > 0.0 && eta <= 1.0) {
            return Err(FourBarError::Setting {
                field: "efficiency",
                value: eta.to_string(),
                reason: "must lie in (0, 1] (write e.g. \"95 %\")",
            });
        }
        self.efficiency = eta;
        Ok(self)
    }

    /// The same linkage with transmission-angle limit μ_min ∈ [0, 90°] (rad).
    ///
    /// # Errors
    /// [`FourBarError::Setting`] outside [0, π/2].
    pub fn with_mu_min(mut self, mu_min: f64) -> Result<Self, FourBarError> {
        if !(0.0..PI / 2.0).contains(&mu_min) {
            return Err(FourBarError::Setting {
                field: "mu_min",
                value: format!("{} deg", mu_min.to_degrees()),
                reason: "must lie in [0, 90) deg (at 90 deg every pose is flagged)",
            });
        }
        self.mu_min = mu_min;
        Ok(self)
    }

    /// The same linkage with toggle tolerance ∈ [0, 45°] (rad).
    ///
    /// # Errors
    /// [`FourBarError::Setting`] outside [0, π/4].
    pub fn with_toggle_tolerance(mut self, tol: f64) -> Result<Self, FourBarError> {
        if !(0.0..=PI / 4.0).contains(&tol) {
            return Err(FourBarError::Setting {
                field: "toggle_tolerance",
                value: format!("{tol} rad"),
                reason: "must lie in [0, 45 deg]",
            });
        }
        self.toggle_tolerance = tol;
        Ok(self)
    }

    /// The efficiency η.
    pub fn efficiency(&self) -> f64 {
        self.efficiency
    }
    /// The transmission-angle limit μ_min (rad).
    pub fn mu_min(&self) -> f64 {
        self.mu_min
    }
    /// The toggle tolerance (rad).
    pub fn toggle_tolerance(&self) -> f64 {
        self.toggle_tolerance
    }

    /// The absolute angle (rad) of the knee link in `p`.
    #[inline]
    pub fn link_angle(&self, p: &Assembly) -> f64 {
        match self.knee.link {
            KneeLink::Coupler => p.theta2,
            KneeLink::Rocker => p.theta3,
        }
    }

    /// The knee at crank angle `theta1` (rad), `None` where the linkage does not assemble.
    /// Allocation-free.
    #[inline]
    pub fn state(&self, theta1: f64) -> Option<KneeState> {
        let fb = &self.fourbar;
        let p = *fb.pose(theta1, self.branch).assembly()?;
        Some(self.state_of(p))
    }

    /// The knee in the given pose (which must be of this linkage), with the virtual-work torque
    /// ratio and, beside it, the paper's seed000.eq19 ratio.
    pub fn state_of(&self, p: Assembly) -> KneeState {
        let fb = &self.fourbar;
        let s = self.knee.flexion.sign();
        let mu = fb.transmission_angle(&p);
        let sin_tol = self.toggle_tolerance.sin();
        let out_sine = match self.knee.link {
            KneeLink::Coupler => (p.theta1 - p.theta3).sin(),
            KneeLink::Rocker => (p.theta1 - p.theta2).sin(),
        };
        KneeState {
            mu,
            knee_angle: self.knee.knee_angle(self.link_angle(&p)),
            dtheta2_dtheta1: fb.dtheta2_dtheta1(&p),
            dtheta3_dtheta1: fb.dtheta3_dtheta1(&p),
            velocity_ratio: fb.velocity_ratio(&p, self.knee.link).map(|v| s * v),
            torque_ratio: fb
                .torque_ratio(&p, self.knee.link)
                .map(|t| s * self.efficiency * t),
            torque_ratio_eq19: self.efficiency * fb.torque_ratio_eq19(&p),
            low_transmission: mu.min(PI - mu) < self.mu_min,
            input_dead_point: (p.theta3 - p.theta2).sin().abs() <= sin_tol,
            output_toggle: out_sine.abs() <= sin_tol,
            assembly: p,
        }
    }

    /// The states at each of `theta1` (rad), all on this linkage's branch.
    pub fn sweep(&self, theta1: &[f64]) -> KneeSweep {
        KneeSweep {
            theta1: theta1.to_vec(),
            states: theta1.iter().map(|&t| self.state(t)).collect(),
        }
    }

    /// The exact extremes of `output` over each connected crank motion on this branch: one
    /// entry for a full crank turn or a single interval, two for a double rocker's two
    /// intervals. Interior extremes are located where the closed-form velocity ratio vanishes
    /// (bisection to ~1e-15 rad); end extremes are at the exact input limits.
    pub fn swings(&self, output: Output) -> Vec<Swing> {
        let range = self.fourbar.input_range();
        let spans: Vec<(f64, f64)> = match &range {
            InputRange::FullRotation => vec![(-PI, 2.0 * PI)],
            InputRange::Never => Vec::new(),
            r => r
                .intervals()
                .iter()
                .map(|i| (i.start_rad, i.width_rad))
                .collect(),
        };
        let full = range.is_full();
        spans
            .into_iter()
            .filter_map(|(start, width)| self.swing_over(output, start, width, full))
            .collect()
    }

    fn angle_of(&self, output: Output, p: &Assembly) -> f64 {
        match output {
            Output::Coupler => p.theta2,
            Output::Rocker => p.theta3,
            Output::Knee => self.knee.knee_angle(self.link_angle(p)),
        }
    }

    fn rate_of(&self, output: Output, p: &Assembly) -> Option<f64> {
        let fb = &self.fourbar;
        match output {
            Output::Coupler => fb.dtheta2_dtheta1(p),
            Output::Rocker => fb.dtheta3_dtheta1(p),
            Output::Knee => fb
                .velocity_ratio(p, self.knee.link)
                .map(|v| v * self.knee.flexion.sign()),
        }
    }

    fn swing_over(&self, output: Output, start: f64, width: f64, full: bool) -> Option<Swing> {
        const N: usize = 1440;
        let at = |t: f64| self.fourbar.pose(t, self.branch).assembly().copied();
        // Sample the closed interval; the ends of a rocking interval are exact limits where the
        // pose is flat; `at` accepts them (FLAT_TOL), but guard by nudging inwards if needed.
        let mut ts = Vec::with_capacity(N + 1);
        let mut vals = Vec::with_capacity(N + 1);
        let mut prev: Option<f64> = None;
        let mut acc = 0.0;
        for k in 0..=N {
            let t0 = start + width * k as f64 / N as f64;
            let (mut t, mut p) = (t0, at(t0));
            // The ends of a rocking interval are flat poses; if rounding puts one a hair
            // outside, step inwards.
            let inward = if k == 0 { 1.0 } else { -1.0 };
            for nudge in [1e-12, 1e-10, 1e-8] {
                if p.is_some() || full {
                    break;
                }
                t = t0 + inward * nudge;
                p = at(t);
            }
            let p = p?;
            let v = self.angle_of(output, &p);
            acc = match prev {
                None => v,
                Some(pv) => acc + wrap_angle(v - pv),
            };
            prev = Some(v);
            ts.push(t);
            vals.push(acc);
        }
        if full && (vals[N] - vals[0]).abs() > PI {
            return Some(Swing {
                theta1_start: start,
                theta1_width: width,
                min: wrap_angle(vals[0]),
                max: wrap_angle(vals[0]) + 2.0 * PI,
                range: 2.0 * PI,
                theta1_at_min: start,
                theta1_at_max: start,
                full_turn: true,
            });
        }
        let imax = (0..=N).max_by(|&a, &b| vals[a].total_cmp(&vals[b]))?;
        let imin = (0..=N).min_by(|&a, &b| vals[a].total_cmp(&vals[b]))?;
        let refine = |i: usize, sign: f64| -> (f64, f64) {
            // Interior (or periodic) extremum: bisect the rate between the neighbours.
            let interior = full || (i > 0 && i < N);
            if !interior {
                return (ts[i], vals[i]);
            }
            let (lo_i, hi_i) = if full {
                (
                    i.checked_sub(1).unwrap_or(N - 1),
                    if i == N { 1 } else { i + 1 },
                )
            } else {
                (i - 1, i + 1)
            };
            let mut lo = ts[lo_i];
            let mut hi = ts[hi_i];
            if hi < lo {
                hi += 2.0 * PI;
            }
            let rate = |t: f64| at(t).and_then(|p| self.rate_of(output, &p));
            // The rate is positive before a maximum and negative after (sign = +1), and the
            // opposite around a minimum.
            for _ in 0..200 {
                let m = 0.5 * (lo + hi);
                if m <= lo || m >= hi {
                    break;
                }
                match rate(m) {
                    Some(r) if r * sign > 0.0 => lo = m,
                    Some(_) => hi = m,
                    None => break,
                }
            }
            let t = 0.5 * (lo + hi);
            let v = at(t).map_or(vals[i], |p| {
                vals[i] + wrap_angle(self.angle_of(output, &p) - wrap_angle(vals[i]))
            });
            (t, v)
        };
        let (t_max, v_max) = refine(imax, 1.0);
        let (t_min, v_min) = refine(imin, -1.0);
        let min = wrap_angle(v_min);
        Some(Swing {
            theta1_start: start,
            theta1_width: width,
            min,
            max: min + (v_max - v_min),
            range: v_max - v_min,
            theta1_at_min: wrap_angle(t_min),
            theta1_at_max: wrap_angle(t_max),
            full_turn: false,
        })
    }

    /// The exact range of the transmission angle μ over all assembling crank angles (rad),
    /// from the range of |A − C| (μ grows with it): `(μ_min, μ_max)`.
    pub fn mu_range(&self) -> (f64, f64) {
        let fb = &self.fourbar;
        let (r2, r3) = (fb.r2(), fb.r3());
        let mu = |d: f64| {
            ((r2 * r2 + r3 * r3 - d * d) / (2.0 * r2 * r3))
                .clamp(-1.0, 1.0)
                .acos()
        };
        match fb.diagonal_range() {
            Some((lo, hi)) => (mu(lo), mu(hi)),
            None => (0.0, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::fourbar::Flexion;

    fn table5(link: KneeLink) -> KneeLinkage {
        KneeLinkage::new(
            FourBar::al_kouzbary_2022(),
            Branch::Plus,
            KneeMap::raw(link),
        )
        .unwrap()
    }

    #[test]
    fn a_full_crank_turn_stays_on_one_branch_and_closes_the_loop() {
        // Independent check of continuity: follow the linkage by Newton steps on the loop
        // equations from the previous pose (no closed form) and compare at every step.
        let kl = table5(KneeLink::Coupler);
        let fb = kl.fourbar;
        let n = 3600;
        let ts: Vec<f64> = (0..=n)
            .map(|k| -PI + 2.0 * PI * f64::from(k) / f64::from(n))
            .collect();
        let sw = kl.sweep(&ts);
        assert!(
            sw.max_loop_residual(&fb) * 1e3 < 1e-9,
            "{}",
            sw.max_loop_residual(&fb)
        );
        let first = sw.states[0].unwrap().assembly;
        let (mut t2, mut t3) = (first.theta2, first.theta3);
        for (t1, s) in ts.iter().zip(&sw.states) {
            let s = s.unwrap();
            for _ in 0..20 {
                // F(t2, t3) = r1 e^{jt1} + r2 e^{jt2} − r3 e^{jt3} − rb e^{jt0} = 0
                let fx = fb.r1() * t1.cos() + fb.r2() * t2.cos()
                    - fb.r3() * t3.cos()
                    - fb.rb() * fb.theta0().cos();
                let fy = fb.r1() * t1.sin() + fb.r2() * t2.sin()
                    - fb.r3() * t3.sin()
                    - fb.rb() * fb.theta0().sin();
                let (j11, j12) = (-fb.r2() * t2.sin(), fb.r3() * t3.sin());
                let (j21, j22) = (fb.r2() * t2.cos(), -fb.r3() * t3.cos());
                let det = j11 * j22 - j12 * j21;
                t2 -= (j22 * fx - j12 * fy) / det;
                t3 -= (-j21 * fx + j11 * fy) / det;
            }
            assert!(wrap_angle(t2 - s.assembly.theta2).abs() < 1e-9, "θ1 = {t1}");
            assert!(wrap_angle(t3 - s.assembly.theta3).abs() < 1e-9, "θ1 = {t1}");
            assert_eq!(s.assembly.side_sign(&fb), 1.0);
        }
        // After a full turn the linkage is back where it started.
        let last = sw.states[n as usize].unwrap().assembly;
        assert!(wrap_angle(last.theta2 - first.theta2).abs() < 1e-12);
    }

    #[test]
    fn knee_sign_follows_the_flexion_sense() {
        let raw = table5(KneeLink::Coupler);
        let cw = KneeLinkage::new(
            raw.fourbar,
            Branch::Plus,
            KneeMap {
                flexion: Flexion::Cw,
                ..raw.knee
            },
        )
        .unwrap();
        let (a, b) = (raw.state(0.7).unwrap(), cw.state(0.7).unwrap());
        assert_eq!(b.knee_angle, -a.knee_angle);
        assert_eq!(b.velocity_ratio.unwrap(), -a.velocity_ratio.unwrap());
        assert_eq!(b.torque_ratio.unwrap(), -a.torque_ratio.unwrap());
        // Power balance with losses: τ_knee·ω_knee = η·τ1·ω1.
        let eta = raw.with_efficiency(0.95).unwrap().state(0.7).unwrap();
        assert!((eta.torque_ratio.unwrap() * eta.velocity_ratio.unwrap() - 0.95).abs() < 1e-12);
    }

    #[test]
    fn flags_mark_low_transmission_and_toggles() {
        let kl = table5(KneeLink::Rocker);
        // μ is smallest where |A − C| is smallest, at θ1 = θ0: Table 5 gives 33.2° < 40°.
        let s = kl.state(kl.fourbar.theta0()).unwrap();
        assert!(s.low_transmission && s.mu < 40f64.to_radians());
        // Rocker extreme ⇔ crank along the coupler: output toggle of the rocker.
        let sw = kl.swings(Output::Rocker);
        let s = kl.state(sw[0].theta1_at_max).unwrap();
        assert!(s.output_toggle, "{s:?}");
        assert!(s.torque_ratio.is_none_or(|r| r.abs() > 1e6));
        assert!(!s.input_dead_point);
        // A Grashof double rocker's input limit is an input dead point.
        let dr = FourBar::new(0.05, 0.02, 0.06, 0.07, 0.3).unwrap();
        let kl = KneeLinkage::new(dr, Branch::Plus, KneeMap::raw(KneeLink::Rocker)).unwrap();
        let lim = dr.input_range().limit_angles()[0];
        assert!(kl.state(lim).unwrap().input_dead_point);
    }

    #[test]
    fn settings_are_validated() {
        let kl = table5(KneeLink::Coupler);
        assert!(kl.with_efficiency(0.0).is_err());
        assert!(kl.with_efficiency(1.2).is_err());
        assert!(kl.with_efficiency(f64::NAN).is_err());
        assert!(kl.with_mu_min(2.0).is_err());
        assert!(kl.with_toggle_tolerance(-0.1).is_err());
        let never = FourBar::new(0.1, 0.01, 0.01, 0.05, 0.0).unwrap();
        assert!(matches!(
            KneeLinkage::new(never, Branch::Plus, KneeMap::raw(KneeLink::Coupler)),
            Err(FourBarError::NeverAssembles { .. })
        ));
    }
}
