//! Fitting a four-bar knee to a knee target: the well-posed form of seed 000's Eq 20
//! (seed000.eq20; ERRATA.md item 10) as an objective with constraints g(x) ≤ 0, evaluated
//! without allocation by [`Evaluator`]. The target is a plain [`KneeTarget`] (gait phase, knee
//! angle); the study that builds it from a gait recording and runs the particle swarm on the
//! evaluator is `crate::study::fourbar::synthesize`.
//!
//! # What Eq 20 leaves open, and what limbkit states
//! Eq 20, f = Knee_rom − θ2, has no norm, no map from gait phase to crank angle and no branch.
//!
//! * **Design variables** x = (r1, r2, r3, rb, θ0, φ0): the paper's five (Table 5) plus the
//!   crank angle φ0 at heel strike (gait phase 0), which fixes where on the crank circle the
//!   cycle starts. Box bounds on each are the link-length bounds.
//! * **Crank schedule** (phase → crank angle): the crank turns **once per gait cycle at
//!   constant speed**, θ1(p) = φ0 + s·2π·p for gait phase p ∈ [0, 1), s = +1 for a
//!   counter-clockwise crank. This is the drive the paper's hardware implies: a BLDC motor
//!   through a fixed-ratio cycloid and belt, running steadily, with the linkage (not the motor)
//!   shaping the knee's non-linear trajectory (Section 2: linkages are chosen "for their ability
//!   to produce a nonlinear profile"). It needs a crank that turns fully, which is what Table 5
//!   is (a Grashof crank-rocker). If the crank instead followed an arbitrary motor profile, any
//!   knee curve inside the linkage's range could be tracked exactly and the fit would say
//!   nothing about the linkage; only the range-of-motion objective would remain.
//! * **Branch**: fixed (the study's [`Branch`]); every sample is on it.
//! * **Objective** ([`Objective::KneeCurveRms`], default): the RMS error (rad) between the
//!   target knee angle q*(p_k) and the linkage's knee angle q(θ1(p_k)) over the target's phase
//!   samples p_k. A sample where the linkage does not assemble counts as an error of π.
//!   [`Objective::RomCover`] is the paper's reading: the RMS of the differences between the
//!   linkage's knee extremes over a crank turn and the target's (min, max) at the sampled
//!   phases. [`Objective::Rom`] is Eq 20's intent with the crank on its schedule by inversion
//!   ([`super::schedule`]): the exact swing's ends (the knee link's dead centres, located on
//!   [`ROM_SAMPLES`] crank angles and refined by false position on the closed-form rate) against
//!   the target's range; its stance torque constraint is taken over the crank angles whose
//!   knee angle lies in the stance window's knee range.
//!   [`Objective::Energy`] judges the geometry as `Rom` does; its objective and the drive's
//!   constraints come from the knee study (`crate::study::knee::design`).
//! * **Constraints** (each scaled to be dimensionless, ≤ 0 when met):
//!   1. assembly over the whole schedule: the crank turns fully, i.e.
//!      max(r1 + rb − (r2 + r3), |r2 − r3| − |r1 − rb|)/(r2 + r3) ≤ 0 (exact, see
//!      [`super::grashof`]);
//!   2. transmission: μ_min − min over the turn of min(μ, π − μ) ≤ 0 (rad; exact, from the
//!      extremes of |A − C|);
//!   3. torque at stance: 1 − min over the stance window of |τ_knee/τ1| / (required ratio) ≤ 0,
//!      with the required ratio = knee moment demand / crank torque (0 when no demand is set);
//!   4. optional Grashof type ([`GrashofRequirement`]): crank-rocker or any Grashof, as
//!      (s + l − p − q)/(sum of links) ≤ 0 and, for a crank-rocker, (r1 − min(r2, r3, rb))/r1 ≤ 0.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::{Branch, FourBar, FourBarError, KneeLink, KneeMap, wrap_angle};

/// Number of constraint values [`Evaluator::evaluate`] writes.
pub const N_CONSTRAINTS: usize = 4;
/// Names of the constraints, in order.
pub const CONSTRAINT_NAMES: [&str; N_CONSTRAINTS] = [
    "assembly over the whole crank turn",
    "transmission angle >= mu_min",
    "torque ratio at stance >= demand",
    "Grashof type",
];
/// Crank angles per turn on which [`Objective::Rom`] brackets the swing's ends.
pub const ROM_SAMPLES: usize = 48;
/// Number of design variables.
pub const N_VARIABLES: usize = 6;
/// Names of the design variables, in order (SI: m and rad).
pub const VARIABLE_NAMES: [&str; N_VARIABLES] = ["r1", "r2", "r3", "rb", "theta0", "phase0"];

/// What the synthesis minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// RMS error between the target knee curve and the linkage's knee angle over the
    /// constant-speed crank schedule (rad); also spelled `constant_speed_fit`.
    #[default]
    #[serde(alias = "constant_speed_fit", alias = "constant-speed-fit")]
    KneeCurveRms,
    /// The paper's range-of-motion reading on the constant-speed schedule: RMS of the errors of
    /// the knee's min and max over the sampled phases (rad).
    RomCover,
    /// Eq 20's intent with the crank on its schedule by inversion: the linkage's exact swing
    /// over a full crank turn (its ends are the knee link's dead centres) against the target's
    /// range, RMS of the two end errors (rad). Phase-free; the stance torque constraint takes
    /// the smallest torque ratio over the crank angles whose knee angle lies in the stance
    /// window's knee range (either arc: the schedule may use both).
    Rom,
    /// The battery energy per stride of the whole drive (J): motor, reducer, belt and linkage
    /// along the crank's schedule by inversion. The geometry is judged as for [`Objective::Rom`]
    /// (its constraints, phase-free), but the objective and the drive's own constraints
    /// (range of motion covered, torque, current, voltage, speed, winding temperature) come
    /// from the knee study, which knows the motor, the driver and the knee moment; this
    /// evaluator's own objective value is then the swing error of [`Objective::Rom`].
    Energy,
}

impl Objective {
    /// The unit the synthesis reports this objective in: `deg` for the angle objectives
    /// (computed in rad), `J` for [`Objective::Energy`].
    pub fn unit(self) -> &'static str {
        match self {
            Objective::Energy => "J",
            _ => "deg",
        }
    }

    /// The factor from the objective's SI value (rad or J) to [`Objective::unit`].
    pub fn to_report(self) -> f64 {
        match self {
            Objective::Energy => 1.0,
            _ => 180.0 / PI,
        }
    }
}

/// Sense in which the crank turns as the gait cycle advances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum CrankDirection {
    /// θ1 increases with phase.
    #[default]
    Ccw,
    /// θ1 decreases with phase.
    Cw,
}

impl CrankDirection {
    /// +1 for counter-clockwise.
    pub fn sign(self) -> f64 {
        match self {
            CrankDirection::Ccw => 1.0,
            CrankDirection::Cw => -1.0,
        }
    }
}

/// An optional Grashof-type requirement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GrashofRequirement {
    /// s + l ≤ p + q.
    Grashof,
    /// s + l ≤ p + q and the crank is the shortest link.
    CrankRocker,
}

/// The knee curve to fit: knee angle (rad, flexion positive) at gait phases in [0, 1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KneeTarget {
    /// Where it comes from.
    pub source: String,
    /// Gait phases, in [0, 1), increasing (0 = heel strike).
    pub phase: Vec<f64>,
    /// Mean knee angle at each phase (rad).
    pub knee: Vec<f64>,
    /// SD at each phase (rad), if known.
    pub sd: Option<Vec<f64>>,
}

impl KneeTarget {
    /// The knee angle (rad) at gait phase `phase` (taken modulo 1), linear between the samples
    /// and across the wrap from the last sample to the first one a cycle later.
    pub fn at_phase(&self, phase: f64) -> f64 {
        let n = self.phase.len();
        if n == 0 {
            return f64::NAN;
        }
        let p = phase.rem_euclid(1.0);
        let k = self.phase.partition_point(|&q| q <= p);
        let (i0, i1, p0, p1) = if k == 0 {
            (n - 1, 0, self.phase[n - 1] - 1.0, self.phase[0])
        } else if k == n {
            (n - 1, 0, self.phase[n - 1], self.phase[0] + 1.0)
        } else {
            (k - 1, k, self.phase[k - 1], self.phase[k])
        };
        let f = if p1 > p0 {
            ((p - p0) / (p1 - p0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.knee[i0] + f * (self.knee[i1] - self.knee[i0])
    }

    /// A target from gait-cycle percentages (0–100) and knee angles (rad). A final point at
    /// 100 % (the next heel strike, equal to 0 %) is dropped so each phase counts once.
    ///
    /// # Errors
    /// [`FourBarError::Setting`] for fewer than 4 points, mismatched lengths, percentages that
    /// are not increasing within [0, 100], or non-finite angles.
    pub fn from_percent(
        source: impl Into<String>,
        pct: &[f64],
        knee: &[f64],
        sd: Option<&[f64]>,
    ) -> Result<Self, FourBarError> {
        let bad = |reason: &'static str| FourBarError::Setting {
            field: "target",
            value: format!("{} points", pct.len()),
            reason,
        };
        if pct.len() != knee.len() || sd.is_some_and(|s| s.len() != pct.len()) {
            return Err(bad(
                "percentages, knee angles and SD must have the same length",
            ));
        }
        let mut n = pct.len();
        if n > 1 && (pct[n - 1] - 100.0).abs() < 1e-9 && (pct[0]).abs() < 1e-9 {
            n -= 1;
        }
        if n < 4 {
            return Err(bad("need at least 4 points over the gait cycle"));
        }
        let ok_pct = pct[..n].iter().all(|p| (0.0..100.0).contains(p))
            && pct[..n].windows(2).all(|w| w[1] > w[0]);
        if !ok_pct {
            return Err(bad("percentages must increase within [0, 100)"));
        }
        if !knee.iter().chain(sd.unwrap_or(&[])).all(|v| v.is_finite()) {
            return Err(bad("knee angles and SD must be finite"));
        }
        Ok(Self {
            source: source.into(),
            phase: pct[..n].iter().map(|p| p / 100.0).collect(),
            knee: knee[..n].to_vec(),
            sd: sd.map(|s| s[..n].to_vec()),
        })
    }

    /// Smallest and largest target knee angle (rad).
    pub fn range(&self) -> (f64, f64) {
        self.knee
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &q| {
                (a.min(q), b.max(q))
            })
    }
}

/// Everything the synthesis objective and constraints need, in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisSpec {
    /// The target curve.
    pub target: KneeTarget,
    /// What to minimise.
    pub objective: Objective,
    /// The assembly branch, fixed.
    pub branch: Branch,
    /// How the knee angle is read.
    pub knee: KneeMap,
    /// Crank sense over the gait cycle.
    pub crank_direction: CrankDirection,
    /// Transmission-angle limit (rad).
    pub mu_min: f64,
    /// The stance window of gait phase where the torque demand applies, [start, end) in [0, 1].
    pub stance: (f64, f64),
    /// Required |τ_knee/τ1| in the stance window (0: no torque constraint). Includes η if the
    /// ratio is computed with one: see [`SynthesisSpec::efficiency`].
    pub required_torque_ratio: f64,
    /// Efficiency η applied to the torque ratio.
    pub efficiency: f64,
    /// Optional Grashof requirement.
    pub grashof: Option<GrashofRequirement>,
}

/// The evaluation of one design: objective, constraint values and what they came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignEvaluation {
    /// Objective value (rad).
    pub objective: f64,
    /// Constraint values g_k (≤ 0 met), in [`CONSTRAINT_NAMES`] order.
    pub constraints: [f64; N_CONSTRAINTS],
    /// Smallest min(μ, π − μ) over the turn (rad), if the crank turns fully.
    pub mu_worst: Option<f64>,
    /// Smallest |τ_knee/τ1| in the stance window (`None`: no stance samples assemble, or
    /// infinite).
    pub stance_torque_ratio_min: Option<f64>,
}

impl DesignEvaluation {
    /// `true` if every constraint is met.
    pub fn feasible(&self) -> bool {
        self.constraints.iter().all(|&g| g <= 0.0)
    }
}

/// Evaluates designs for a [`SynthesisSpec`]: allocation-free after construction (the
/// well-posed seed000.eq20).
#[derive(Debug, Clone)]
pub struct Evaluator {
    spec: SynthesisSpec,
    /// (phase, target knee) pairs.
    samples: Vec<(f64, f64)>,
    /// Indices of samples in the stance window.
    stance_idx: Vec<usize>,
    target_min: f64,
    target_max: f64,
    /// Knee range of the target inside the stance window (rad).
    stance_knee: (f64, f64),
}

impl Evaluator {
    /// An evaluator for `spec`.
    ///
    /// # Errors
    /// [`FourBarError::Setting`] for an invalid stance window, μ_min, efficiency or torque
    /// requirement.
    pub fn new(spec: SynthesisSpec) -> Result<Self, FourBarError> {
        let (a, b) = spec.stance;
        if !(0.0..=1.0).contains(&a) || !(0.0..=1.0).contains(&b) || b <= a {
            return Err(FourBarError::Setting {
                field: "stance",
                value: format!("[{a}, {b}]"),
                reason: "the stance window must satisfy 0 <= start < end <= 100 %",
            });
        }
        if !(0.0..=PI / 2.0).contains(&spec.mu_min) {
            return Err(FourBarError::Setting {
                field: "mu_min",
                value: format!("{} rad", spec.mu_min),
                reason: "must lie in [0, 90 deg]",
            });
        }
        if !(spec.efficiency > 0.0 && spec.efficiency <= 1.0) {
            return Err(FourBarError::Setting {
                field: "efficiency",
                value: spec.efficiency.to_string(),
                reason: "must lie in (0, 1]",
            });
        }
        if !(spec.required_torque_ratio >= 0.0 && spec.required_torque_ratio.is_finite()) {
            return Err(FourBarError::Setting {
                field: "required_torque_ratio",
                value: spec.required_torque_ratio.to_string(),
                reason: "must be finite and >= 0",
            });
        }
        let samples: Vec<(f64, f64)> = spec
            .target
            .phase
            .iter()
            .copied()
            .zip(spec.target.knee.iter().copied())
            .collect();
        let stance_idx: Vec<usize> = samples
            .iter()
            .enumerate()
            .filter(|(_, (p, _))| *p >= a && *p < b)
            .map(|(i, _)| i)
            .collect();
        let (target_min, target_max) = spec.target.range();
        let stance_knee = stance_idx
            .iter()
            .map(|&i: &usize| samples[i].1)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
                (lo.min(q), hi.max(q))
            });
        Ok(Self {
            spec,
            samples,
            stance_idx,
            target_min,
            target_max,
            stance_knee,
        })
    }

    /// The specification.
    pub fn spec(&self) -> &SynthesisSpec {
        &self.spec
    }

    /// The crank angle (rad, unwrapped) at gait phase `p` for crank angle `phase0` at heel
    /// strike: θ1 = φ0 + s·2π·p.
    #[inline]
    pub fn crank_angle(&self, phase0: f64, p: f64) -> f64 {
        phase0 + self.spec.crank_direction.sign() * 2.0 * PI * p
    }

    /// The linkage of design `x` (m, rad), or `None` if a length is not positive.
    #[inline]
    pub fn linkage(x: &[f64]) -> Option<FourBar> {
        FourBar::new(x[0], x[1], x[2], x[3], x[4]).ok()
    }

    /// Objective and constraints of design `x` = (r1, r2, r3, rb, θ0, φ0) (m, rad): the
    /// well-posed Eq 20 (seed000.eq20) with the constraints of the module docs. Allocation-free.
    pub fn evaluate_design(&self, x: &[f64]) -> DesignEvaluation {
        let Some(fb) = Self::linkage(x) else {
            return DesignEvaluation {
                objective: PI,
                constraints: [1.0; N_CONSTRAINTS],
                mu_worst: None,
                stance_torque_ratio_min: None,
            };
        };
        let (r1, r2, r3, rb) = (fb.r1(), fb.r2(), fb.r3(), fb.rb());
        let phase0 = x[5];
        let mut g = [0.0; N_CONSTRAINTS];

        // 1. The crank turns fully: |A − C| ∈ [|r1 − rb|, r1 + rb] ⊂ [|r2 − r3|, r2 + r3].
        g[0] = ((r1 + rb) - (r2 + r3)).max((r2 - r3).abs() - (r1 - rb).abs()) / (r2 + r3);
        let turns = g[0] <= 0.0;

        // 2. Transmission angle over the turn, from the extremes of |A − C| (μ grows with it).
        let mu = |d: f64| {
            ((r2 * r2 + r3 * r3 - d * d) / (2.0 * r2 * r3))
                .clamp(-1.0, 1.0)
                .acos()
        };
        let mu_worst = turns.then(|| mu((r1 - rb).abs()).min(PI - mu(r1 + rb)));
        g[1] = match mu_worst {
            Some(w) => self.spec.mu_min - w,
            None => self.spec.mu_min,
        };

        // 4. Grashof type.
        let lens = [r1, r2, r3, rb];
        let (s, l) = lens
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(s, l), &v| (s.min(v), l.max(v)));
        let sum: f64 = lens.iter().sum();
        let spl = (2.0 * (s + l) - sum) / sum;
        g[3] = match self.spec.grashof {
            None => 0.0,
            Some(GrashofRequirement::Grashof) => spl,
            Some(GrashofRequirement::CrankRocker) => spl.max((r1 - r2.min(r3).min(rb)) / r1),
        };

        if matches!(self.spec.objective, Objective::Rom | Objective::Energy) {
            return self.evaluate_rom(&fb, g, mu_worst, turns);
        }
        // Objective and the stance torque ratio over the schedule.
        let link = self.spec.knee.link;
        let mut sq = 0.0;
        let (mut qmin, mut qmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut stance_min = f64::INFINITY;
        let mut stance_seen = false;
        let mut si = 0;
        for (k, &(p, target)) in self.samples.iter().enumerate() {
            let in_stance = self.stance_idx.get(si) == Some(&k);
            if in_stance {
                si += 1;
            }
            let pose = fb.pose(self.crank_angle(phase0, p), self.spec.branch);
            let Some(a) = pose.assembly() else {
                sq += PI * PI;
                if in_stance {
                    stance_seen = true;
                    stance_min = 0.0;
                }
                continue;
            };
            let theta = match link {
                KneeLink::Coupler => a.theta2,
                KneeLink::Rocker => a.theta3,
            };
            let q = self.spec.knee.knee_angle(theta);
            let e = wrap_angle(q - target);
            sq += e * e;
            qmin = qmin.min(q);
            qmax = qmax.max(q);
            if in_stance {
                stance_seen = true;
                if let Some(t) = fb.torque_ratio(a, link) {
                    stance_min = stance_min.min((self.spec.efficiency * t).abs());
                }
            }
        }
        let n = self.samples.len().max(1) as f64;
        let objective = match self.spec.objective {
            Objective::KneeCurveRms => (sq / n).sqrt(),
            Objective::RomCover | Objective::Rom | Objective::Energy => {
                if qmin.is_finite() {
                    (((qmin - self.target_min).powi(2) + (qmax - self.target_max).powi(2)) / 2.0)
                        .sqrt()
                } else {
                    PI
                }
            }
        };

        // 3. Torque ratio at stance.
        let req = self.spec.required_torque_ratio;
        g[2] = if req > 0.0 && stance_seen {
            1.0 - stance_min.min(1e6 * req) / req
        } else {
            0.0
        };
        DesignEvaluation {
            objective,
            constraints: g,
            mu_worst,
            stance_torque_ratio_min: (stance_seen && stance_min.is_finite()).then_some(stance_min),
        }
    }

    /// The knee angle and its rate dK/dθ1 at crank angle `t` (rad), if the linkage assembles.
    #[inline]
    fn knee_at(&self, fb: &FourBar, t: f64) -> Option<(f64, Option<f64>, Option<f64>)> {
        let a = *fb.pose(t, self.spec.branch).assembly()?;
        let link = self.spec.knee.link;
        let theta = match link {
            KneeLink::Coupler => a.theta2,
            KneeLink::Rocker => a.theta3,
        };
        let s = self.spec.knee.flexion.sign();
        Some((
            self.spec.knee.knee_angle(theta),
            fb.velocity_ratio(&a, link).map(|v| s * v),
            fb.torque_ratio(&a, link),
        ))
    }

    /// The crank angle in (`lo`, `hi`) where the knee rate changes sign (Illinois false
    /// position on the closed-form rate, to 1e-12 rad), and the knee angle there.
    fn extreme_between(&self, fb: &FourBar, lo: f64, hi: f64, rate_lo: f64) -> Option<f64> {
        let rate = |t: f64| self.knee_at(fb, t).and_then(|k| k.1);
        let (mut a, mut b) = (lo, hi);
        let (mut fa, mut fb_) = (rate_lo, rate(hi)?);
        let mut side = 0i8;
        for _ in 0..60 {
            if (b - a).abs() < 1e-12 {
                break;
            }
            let m = (a * fb_ - b * fa) / (fb_ - fa);
            let m = if m > a.min(b) && m < a.max(b) {
                m
            } else {
                0.5 * (a + b)
            };
            let fm = rate(m)?;
            if fm == 0.0 {
                a = m;
                b = m;
                break;
            }
            if (fm > 0.0) == (fa > 0.0) {
                a = m;
                fa = fm;
                if side == -1 {
                    fb_ *= 0.5;
                }
                side = -1;
            } else {
                b = m;
                fb_ = fm;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        Some(self.knee_at(fb, 0.5 * (a + b))?.0)
    }

    /// [`Objective::Rom`]: the exact swing over a full turn against the target's range, and the
    /// stance torque constraint over the crank angles inside the stance knee range.
    fn evaluate_rom(
        &self,
        fb: &FourBar,
        mut g: [f64; N_CONSTRAINTS],
        mu_worst: Option<f64>,
        turns: bool,
    ) -> DesignEvaluation {
        let fail = |mut g: [f64; N_CONSTRAINTS]| {
            g[2] = g[2].max(if self.spec.required_torque_ratio > 0.0 {
                1.0
            } else {
                0.0
            });
            DesignEvaluation {
                objective: PI,
                constraints: g,
                mu_worst,
                stance_torque_ratio_min: None,
            }
        };
        if !turns {
            return fail(g);
        }
        let n = ROM_SAMPLES;
        let step = 2.0 * PI / n as f64;
        let (mut qmin, mut qmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut prev: Option<(f64, f64)> = None;
        let mut first: Option<(f64, f64)> = None;
        let mut samples_ok = true;
        let mut stance_min = f64::INFINITY;
        let (slo, shi) = self.stance_knee;
        let refine = |t0: f64, r0: f64, t1: f64, r1: f64, qmin: &mut f64, qmax: &mut f64| {
            if (r0 > 0.0) != (r1 > 0.0) {
                if let Some(q) = self.extreme_between(fb, t0, t1, r0) {
                    *qmin = qmin.min(q);
                    *qmax = qmax.max(q);
                }
            }
        };
        for k in 0..n {
            let t = -PI + step * k as f64;
            let Some((q, rate, tr)) = self.knee_at(fb, t) else {
                samples_ok = false;
                break;
            };
            qmin = qmin.min(q);
            qmax = qmax.max(q);
            if q >= slo && q <= shi {
                if let Some(tr) = tr {
                    stance_min = stance_min.min((self.spec.efficiency * tr).abs());
                }
            }
            let Some(r) = rate else { continue };
            if let Some((tp, rp)) = prev {
                refine(tp, rp, t, r, &mut qmin, &mut qmax);
            }
            if first.is_none() {
                first = Some((t, r));
            }
            prev = Some((t, r));
        }
        if !samples_ok {
            return fail(g);
        }
        if let (Some((tp, rp)), Some((tf, rf))) = (prev, first) {
            refine(tp, rp, tf + 2.0 * PI, rf, &mut qmin, &mut qmax);
        }
        let objective =
            (((qmin - self.target_min).powi(2) + (qmax - self.target_max).powi(2)) / 2.0).sqrt();
        let req = self.spec.required_torque_ratio;
        let stance_seen = !self.stance_idx.is_empty();
        g[2] = if req > 0.0 && stance_seen {
            1.0 - stance_min.min(1e6 * req) / req
        } else {
            0.0
        };
        DesignEvaluation {
            objective,
            constraints: g,
            mu_worst,
            stance_torque_ratio_min: (stance_seen && stance_min.is_finite()).then_some(stance_min),
        }
    }

    /// Objective of `x`, writing the constraint values into `g` (length [`N_CONSTRAINTS`]).
    #[inline]
    pub fn evaluate(&self, x: &[f64], g: &mut [f64]) -> f64 {
        let e = self.evaluate_design(x);
        for (dst, v) in g.iter_mut().zip(e.constraints) {
            *dst = v;
        }
        e.objective
    }

    /// The linkage's knee angle (rad) at each target phase for design `x`, `None` where it
    /// does not assemble.
    pub fn knee_curve(&self, x: &[f64]) -> Vec<Option<f64>> {
        let Some(fb) = Self::linkage(x) else {
            return vec![None; self.samples.len()];
        };
        self.samples
            .iter()
            .map(|&(p, _)| {
                fb.pose(self.crank_angle(x[5], p), self.spec.branch)
                    .assembly()
                    .map(|a| {
                        self.spec.knee.knee_angle(match self.spec.knee.link {
                            KneeLink::Coupler => a.theta2,
                            KneeLink::Rocker => a.theta3,
                        })
                    })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::fourbar::Flexion;

    fn spec(target: KneeTarget) -> SynthesisSpec {
        SynthesisSpec {
            target,
            objective: Objective::KneeCurveRms,
            branch: Branch::Plus,
            knee: KneeMap {
                link: KneeLink::Coupler,
                zero: 0.0,
                flexion: Flexion::Cw,
            },
            crank_direction: CrankDirection::Ccw,
            mu_min: 40f64.to_radians(),
            stance: (0.0, 0.2),
            required_torque_ratio: 0.0,
            efficiency: 1.0,
            grashof: None,
        }
    }

    /// A target made by hand: q = 0.6 + 0.5·sin(2πp) rad at 50 phases.
    fn sine_target() -> KneeTarget {
        let pct: Vec<f64> = (0..=50).map(|k| 2.0 * f64::from(k)).collect();
        let q: Vec<f64> = pct
            .iter()
            .map(|p| 0.6 + 0.5 * (2.0 * PI * p / 100.0).sin())
            .collect();
        KneeTarget::from_percent("hand-made sine", &pct, &q, None).unwrap()
    }

    #[test]
    fn target_at_phase_interpolates_and_wraps() {
        // Four samples at 0, 25, 50, 75 %: values by hand.
        let t = KneeTarget::from_percent(
            "hand",
            &[0.0, 25.0, 50.0, 75.0],
            &[0.0, 1.0, 3.0, 2.0],
            None,
        )
        .unwrap();
        assert_eq!(t.at_phase(0.25), 1.0);
        assert!((t.at_phase(0.375) - 2.0).abs() < 1e-12);
        // Between 75 % and the next 0 %: 2 → 0.
        assert!((t.at_phase(0.875) - 1.0).abs() < 1e-12);
        assert!((t.at_phase(1.875) - 1.0).abs() < 1e-12);
        assert!((t.at_phase(-0.125) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn target_drops_the_repeated_100_percent_point() {
        let t = sine_target();
        assert_eq!(t.phase.len(), 50);
        assert!((t.phase[49] - 0.98).abs() < 1e-12);
        assert!(KneeTarget::from_percent("x", &[0.0, 50.0], &[0.0, 1.0], None).is_err());
        assert!(KneeTarget::from_percent("x", &[0.0, 10.0, 5.0, 20.0], &[0.0; 4], None).is_err());
    }

    #[test]
    fn a_linkage_fits_its_own_curve_exactly() {
        // Property: a target generated by a linkage under the stated schedule is fitted with
        // zero error by that linkage and phase offset.
        let fb = FourBar::al_kouzbary_2022();
        let knee = spec(sine_target()).knee;
        let phase0 = 0.3;
        let pct: Vec<f64> = (0..40).map(|k| 2.5 * f64::from(k)).collect();
        let q: Vec<f64> = pct
            .iter()
            .map(|p| {
                let a = *fb
                    .pose(phase0 + 2.0 * PI * p / 100.0, Branch::Plus)
                    .assembly()
                    .unwrap();
                knee.knee_angle(a.theta2)
            })
            .collect();
        let t = KneeTarget::from_percent("Table 5", &pct, &q, None).unwrap();
        let ev = Evaluator::new(spec(t)).unwrap();
        let x = [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), phase0];
        let e = ev.evaluate_design(&x);
        assert!(e.objective < 1e-12, "{}", e.objective);
        // Table 5 turns fully, but its μ goes down to 33.2° < 40°: constraint 2 is violated
        // by 40° − 33.23° = 6.77° (ERRATA.md: 33.2°–103.1°).
        assert!(e.constraints[0] <= 0.0);
        assert!((e.constraints[1].to_degrees() - (40.0 - 33.227)).abs() < 0.01);
        assert!(!e.feasible());
        // A shifted phase fits worse.
        let x2 = [x[0], x[1], x[2], x[3], x[4], phase0 + 0.5];
        assert!(ev.evaluate_design(&x2).objective > 0.05);
    }

    #[test]
    fn constraints_measure_assembly_torque_and_grashof() {
        let mut s = spec(sine_target());
        s.required_torque_ratio = 2.0;
        s.grashof = Some(GrashofRequirement::CrankRocker);
        let ev = Evaluator::new(s).unwrap();
        // Triple rocker: the crank cannot turn, constraint 1 > 0: (r1 + rb − r2 − r3)/(r2 + r3)
        // = (100 − 95)/95.
        let x = [0.040, 0.050, 0.045, 0.060, 0.1, 0.0];
        let e = ev.evaluate_design(&x);
        assert!((e.constraints[0] - 5.0 / 95.0).abs() < 1e-12);
        assert!(e.constraints[3] > 0.0);
        // Non-positive lengths: every constraint violated, objective π.
        let e = ev.evaluate_design(&[0.0, 0.05, 0.05, 0.05, 0.0, 0.0]);
        assert_eq!(e.objective, PI);
        assert!(e.constraints.iter().all(|&g| g > 0.0));
        // The torque constraint is 1 − min|ratio|/required over the stance samples.
        let fb = FourBar::al_kouzbary_2022();
        let x = [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), 0.3];
        let e = ev.evaluate_design(&x);
        let m = e.stance_torque_ratio_min.unwrap();
        assert!((e.constraints[2] - (1.0 - m / 2.0)).abs() < 1e-12);
        assert!(e.constraints[3] <= 0.0, "Table 5 is a crank-rocker");
        let mut g = [0.0; N_CONSTRAINTS];
        assert_eq!(ev.evaluate(&x, &mut g), e.objective);
        assert_eq!(g, e.constraints);
    }

    #[test]
    fn exact_rom_objective_uses_the_swing_and_ignores_the_phase() {
        // The swing from `KneeLinkage::swings` (1440 samples + bisection, an independent path).
        let mut s = spec(sine_target());
        let (tl, th) = s.target.range();
        s.objective = Objective::Rom;
        let fb = FourBar::al_kouzbary_2022();
        let kl = super::super::KneeLinkage::new(fb, s.branch, s.knee).unwrap();
        let sw = kl.swings(super::super::knee::Output::Knee)[0];
        let want = (((sw.min - tl).powi(2) + (sw.max - th).powi(2)) / 2.0).sqrt();
        let ev = Evaluator::new(s.clone()).unwrap();
        for phase0 in [0.0, 1.3, -2.9] {
            let x = [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), phase0];
            let got = ev.evaluate_design(&x).objective;
            assert!((got - want).abs() < 1e-9, "{got} vs {want}");
        }
        // A linkage whose swing equals the target's range scores zero: the target made from
        // the swing's own ends.
        let pct: Vec<f64> = (0..50).map(|k| 2.0 * f64::from(k)).collect();
        let q: Vec<f64> = pct
            .iter()
            .map(|p| {
                let u = 0.5 - 0.5 * (2.0 * PI * p / 100.0).cos();
                sw.min + (sw.max - sw.min) * u
            })
            .collect();
        s.target = KneeTarget::from_percent("swing", &pct, &q, None).unwrap();
        let ev = Evaluator::new(s).unwrap();
        let x = [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), 0.0];
        assert!(ev.evaluate_design(&x).objective < 1e-9);
        // Objective names: `constant_speed_fit` is the old `knee_curve_rms`.
        let o: Objective = serde_json::from_str("\"constant_speed_fit\"").unwrap();
        assert_eq!(o, Objective::KneeCurveRms);
        let o: Objective = serde_json::from_str("\"rom\"").unwrap();
        assert_eq!(o, Objective::Rom);
    }

    #[test]
    fn rom_objective_compares_extremes() {
        let mut s = spec(sine_target());
        let (tl, th) = s.target.range();
        s.objective = Objective::RomCover;
        let ev = Evaluator::new(s).unwrap();
        let fb = FourBar::al_kouzbary_2022();
        let x = [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), 0.0];
        let curve: Vec<f64> = ev.knee_curve(&x).into_iter().map(Option::unwrap).collect();
        let lo = curve.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = curve.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let want = (((lo - tl).powi(2) + (hi - th).powi(2)) / 2.0).sqrt();
        assert!((ev.evaluate_design(&x).objective - want).abs() < 1e-12);
    }
}
