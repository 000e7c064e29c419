//! The four-bar synthesis study: fit a four-bar knee to a gait knee curve with PSO (seed 000
//! Section 3.2, Eq 20 made well-posed as [`crate::mechanism::fourbar::fit`] states,
//! seed000.eq20; ERRATA.md item 10).
//!
//! The walk, in one direction: study file ([`super::spec`], [`super::spec::load`]) →
//! [`setup`] (the gait targets from [`crate::gait`], turned into the plain knee target of the
//! fit by [`knee_target`]; the torque demand; the design space) → [`run`] (R PSO repeats from
//! one master seed over [`SynthesisProblem`], [`crate::optimize`], each design evaluated by
//! [`crate::mechanism::fourbar::fit::Evaluator`]) → [`SynthesisOutcome`] (best linkage, its
//! curves and constraint values, per-run results, convergence, Table 5 under the same
//! objective) → tables, JSON, or the output files ([`super::report`]).
//!
//! **Scale.** Every angle of a four-bar, and so the knee curve and the torque ratio, is
//! unchanged when all four lengths are scaled together: the paper's five-variable problem has a
//! one-parameter family of equal optima. The default study therefore fixes r1 = 30 mm (Table 5's
//! crank, set by the belt pulley) and lets the other lengths vary; any variable can be given as
//! a single value (fixed) or as `[lo, hi]` (free).

use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

use serde::Serialize;

use super::spec::{BuiltinTarget, SynthesisStudy, at_key, checked_optimizer};
use crate::error::InvalidInput;
use crate::gait::{DesignTargets, builtin};
use crate::mechanism::fourbar::analysis::{self, Analysis, AnalysisOptions, LinkageRecord};
use crate::mechanism::fourbar::fit::{
    CONSTRAINT_NAMES, CrankDirection, DesignEvaluation, Evaluator, KneeTarget, N_CONSTRAINTS,
    N_VARIABLES, Objective, SynthesisSpec, VARIABLE_NAMES,
};
use crate::mechanism::fourbar::knee::{DEFAULT_TOGGLE_TOLERANCE, KneeSweep};
use crate::mechanism::fourbar::{Flexion, FourBar, KneeMap, wrap_angle};
use crate::optimize::{
    Control, Outcome, Problem, Pso, Space, repeat::RepeatOutcome, repeat::Repeats, space::Point,
    space::Variable,
};
use crate::progress::Progress;
use crate::report::fmt_num;
use crate::study::error::Error;

/// The knee target of the fit from gait design targets: their mean knee curve (the `gait`
/// module's [`DesignTargets::knee_curve`], flexion positive, 0 = straight, phase 0 = heel
/// strike, a final 100 % point dropped), with its SD.
///
/// # Errors
/// [`Error::FourBar`] as [`KneeTarget::from_percent`] (fewer than 4 points, percentages not
/// increasing, non-finite angles).
pub fn knee_target(targets: &DesignTargets) -> Result<KneeTarget, Error> {
    let c = targets.knee_curve();
    Ok(KneeTarget::from_percent(
        targets.source.clone(),
        &c.pct,
        &c.values,
        c.sd.as_deref(),
    )?)
}

/// An objective computed beyond the four-bar's geometry, with constraints of its own: the
/// knee study's drive along the gait for [`Objective::Energy`]. The PSO evaluates it after the
/// geometry's constraints on every design it tries; designs are compared by Deb's rules on
/// all constraints together ([`crate::optimize::problem`]).
pub trait DesignObjective: std::fmt::Debug + Send + Sync {
    /// Names of the extra constraints, in the order [`DesignObjective::evaluate`] writes them.
    fn constraint_names(&self) -> &[&'static str];

    /// The objective (SI: J for [`Objective::Energy`]) of design `x` = (r1, r2, r3, rb, θ0, φ0)
    /// (m, rad), whose geometry evaluated to `geometry`, or `None` where the design cannot be
    /// evaluated (it then writes violated constraints); writes the extra constraints
    /// (dimensionless, ≤ 0 when met) into `g` (length = the number of names).
    fn evaluate(
        &self,
        x: &[f64; N_VARIABLES],
        geometry: &DesignEvaluation,
        g: &mut [f64],
    ) -> Option<f64>;
}

/// The study resolved to SI: the evaluator, the design space and the optimizer.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Objective and constraints of the geometry.
    pub evaluator: Evaluator,
    /// The objective and extra constraints beyond the geometry (required by, and only used
    /// with, [`Objective::Energy`]).
    pub design_objective: Option<Arc<dyn DesignObjective>>,
    /// Designs (r1, r2, r3, rb, θ0, φ0; m, rad) where each run's first particles start (a warm
    /// start; fixed variables are ignored, values outside the bounds clamped); empty: a random
    /// swarm.
    pub start: Vec<[f64; N_VARIABLES]>,
    /// Bounds (lo, hi) of the six design variables (m, rad); lo = hi is fixed.
    pub bounds: [(f64, f64); N_VARIABLES],
    /// Knee moment demand (N·m) = demand per kg × body mass.
    pub knee_demand_nm: f64,
    /// Crank torque (N·m).
    pub crank_torque_nm: f64,
    /// Body mass (kg).
    pub body_mass_kg: f64,
    /// The optimizer.
    pub pso: Pso,
    /// Independent runs.
    pub repeats: usize,
    /// Master seed.
    pub seed: u64,
}

/// Resolves a study: target from the gait module, demand, bounds, optimizer.
///
/// # Errors
/// [`Error::Invalid`] for empty or reversed bounds, non-positive lengths, a torque or mass that
/// is not positive, zero particles, generations or repeats; [`Error::FourBar`] for invalid
/// constraint settings; [`Error::Gait`] if the target cannot be built.
pub fn setup(study: &SynthesisStudy) -> Result<Setup, Error> {
    let targets = match study.target.builtin {
        BuiltinTarget::Schwartz2008Free => builtin::schwartz2008_free_targets(None)?,
        BuiltinTarget::Treadmill => builtin::treadmill_targets()?,
    };
    let target = knee_target(&targets)?;
    let c = &study.constraints;
    let positive = |field: &str, v: f64, unit: &str| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(InvalidInput::new(
                field,
                format!("{v} {unit}"),
                "must be positive",
            ))
        }
    };
    let body_mass = positive("constraints.body_mass", c.body_mass.si(), "kg")?;
    let crank_torque = positive("constraints.crank_torque", c.crank_torque.si(), "N m")?;
    let demand = targets.knee_moment_demand().peak_n_m_per_kg * body_mass;
    let bounds = study.bounds.si();
    let pso = checked_optimizer(&bounds, &study.pso, "")?;
    if study.objective.kind == Objective::Energy {
        return Err(InvalidInput::new(
            "objective.kind",
            "energy",
            "the energy objective needs a motor, a driver and the knee moment: use `limbkit knee study` with [fourbar] objective = \"energy\"",
        )
        .into());
    }
    let evaluator = Evaluator::new(SynthesisSpec {
        target,
        objective: study.objective.kind,
        branch: study.linkage.branch,
        knee: KneeMap {
            link: study.linkage.knee_link,
            zero: study.linkage.knee_zero.si(),
            flexion: study.linkage.knee_flexion,
        },
        crank_direction: study.linkage.crank_direction,
        mu_min: c.mu_min.si(),
        stance: (c.stance[0].si(), c.stance[1].si()),
        required_torque_ratio: demand / crank_torque,
        efficiency: c.efficiency.si(),
        grashof: c.grashof,
    })
    .map_err(|e| {
        at_key(
            e,
            &[
                ("stance", "constraints.stance"),
                ("mu_min", "constraints.mu_min"),
                ("efficiency", "constraints.efficiency"),
            ],
        )
    })?;
    Ok(Setup {
        evaluator,
        design_objective: None,
        start: Vec::new(),
        bounds,
        knee_demand_nm: demand,
        crank_torque_nm: crank_torque,
        body_mass_kg: body_mass,
        pso,
        repeats: study.pso.repeats,
        seed: study.pso.seed,
    })
}

/// The synthesis as an [`crate::optimize::Problem`]: the free variables are the PSO's,
/// fixed ones are filled in.
#[derive(Debug, Clone)]
pub struct SynthesisProblem {
    evaluator: Evaluator,
    design_objective: Option<Arc<dyn DesignObjective>>,
    /// Start points in the free variables.
    start: Vec<Vec<f64>>,
    space: Space,
    /// For each of the six variables: `Ok(index into the free variables)` or `Err(value)`.
    map: [Result<usize, f64>; N_VARIABLES],
}

/// For each of the six design variables: `Ok(index of its free variable)` or `Err(its fixed
/// value)`.
pub type VariableMap = [Result<usize, f64>; N_VARIABLES];

/// The free variables of `bounds` (r1, r2, r3, rb, θ0, φ0; m, rad; lo = hi is fixed) as
/// continuous design variables, and for each of the six `Ok(index of its free variable)` or
/// `Err(its fixed value)`.
///
/// # Errors
/// [`Error::Invalid`] naming `bounds.<variable>` for a range the optimizer refuses.
pub fn free_variables(
    bounds: &[(f64, f64); N_VARIABLES],
) -> Result<(Vec<Variable>, VariableMap), Error> {
    let mut vars = Vec::new();
    let mut map = [Err(0.0); N_VARIABLES];
    for (k, &(lo, hi)) in bounds.iter().enumerate() {
        if lo == hi {
            map[k] = Err(lo);
        } else {
            map[k] = Ok(vars.len());
            vars.push(
                Variable::continuous(VARIABLE_NAMES[k], lo, hi).map_err(|e| {
                    InvalidInput::new(format!("bounds.{}", VARIABLE_NAMES[k]), "", e.to_string())
                })?,
            );
        }
    }
    Ok((vars, map))
}

impl SynthesisProblem {
    /// The problem for `setup`.
    ///
    /// # Errors
    /// [`Error::Invalid`] if every variable is fixed or a range is rejected by the optimizer, or
    /// if [`Objective::Energy`] comes without its [`DesignObjective`].
    pub fn new(setup: &Setup) -> Result<Self, Error> {
        if (setup.evaluator.spec().objective == Objective::Energy)
            != setup.design_objective.is_some()
        {
            return Err(Error::Internal(
                "the energy objective needs its drive objective, and only it takes one".into(),
            ));
        }
        let (vars, map) = free_variables(&setup.bounds)?;
        if vars.is_empty() {
            return Err(InvalidInput::new(
                "bounds",
                "all fixed",
                "leave at least one variable free",
            )
            .into());
        }
        let space = Space::new(vars).map_err(|e| InvalidInput::new("bounds", "", e.to_string()))?;
        let start = setup
            .start
            .iter()
            .map(|x| {
                map.iter()
                    .zip(x)
                    .filter(|(m, _)| m.is_ok())
                    .map(|(_, &v)| v)
                    .collect()
            })
            .collect();
        Ok(Self {
            evaluator: setup.evaluator.clone(),
            design_objective: setup.design_objective.clone(),
            start,
            space,
            map,
        })
    }

    /// The full design for the free-variable values `free`, with θ0 and φ0 wrapped to
    /// (−π, π] (the same linkage and schedule), for reporting.
    pub fn canonical(&self, free: &[f64]) -> [f64; N_VARIABLES] {
        let mut x = self.full(free);
        x[4] = wrap_angle(x[4]);
        x[5] = wrap_angle(x[5]);
        x
    }

    /// The full design (r1, r2, r3, rb, θ0, φ0) for the free-variable values `free`.
    #[inline]
    pub fn full(&self, free: &[f64]) -> [f64; N_VARIABLES] {
        let mut x = [0.0; N_VARIABLES];
        for (k, m) in self.map.iter().enumerate() {
            x[k] = match *m {
                Ok(i) => free[i],
                Err(v) => v,
            };
        }
        x
    }
}

impl Problem for SynthesisProblem {
    fn space(&self) -> &Space {
        &self.space
    }
    fn constraints(&self) -> usize {
        N_CONSTRAINTS
            + self
                .design_objective
                .as_ref()
                .map_or(0, |d| d.constraint_names().len())
    }
    fn constraint_name(&self, k: usize) -> String {
        constraint_names(self.design_objective.as_deref())
            .get(k)
            .map_or_else(|| format!("g{}", k + 1), |s| s.to_string())
    }
    fn start_points(&self) -> Vec<Vec<f64>> {
        self.start.clone()
    }
    #[inline]
    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        let full = self.full(x.as_slice());
        match &self.design_objective {
            None => self.evaluator.evaluate(&full, g),
            Some(d) => {
                let e = self.evaluator.evaluate_design(&full);
                let (geometry, extra) = g.split_at_mut(N_CONSTRAINTS);
                geometry.copy_from_slice(&e.constraints);
                // A design that cannot be evaluated has violated constraints: Deb's rules
                // never compare its objective.
                d.evaluate(&full, &e, extra).unwrap_or(0.0)
            }
        }
    }
}

/// The names of every constraint: the geometry's, then `extra`'s.
fn constraint_names(extra: Option<&dyn DesignObjective>) -> Vec<&'static str> {
    let mut names = CONSTRAINT_NAMES.to_vec();
    if let Some(d) = extra {
        names.extend_from_slice(d.constraint_names());
    }
    names
}

/// One PSO run's result.
#[derive(Debug, Clone, Serialize)]
pub struct RunRecord {
    /// The run's seed.
    pub seed: u64,
    /// Best objective, in the outcome's `objective_unit` (deg or J); `null` where the run's
    /// best design cannot be driven along the gait (objective `energy`).
    pub best_objective: Option<f64>,
    /// Best design feasible.
    pub feasible: bool,
    /// Total constraint violation at the best design.
    pub violation: f64,
    /// How the run ended.
    pub status: String,
    /// Evaluations used.
    pub evaluations: u64,
    /// The best design.
    pub linkage: LinkageRecord,
    /// Crank angle at heel strike (rad).
    pub phase0_rad: f64,
}

/// A constraint's value at a design.
#[derive(Debug, Clone, Serialize)]
pub struct ConstraintRecord {
    /// What it requires.
    pub name: &'static str,
    /// g (≤ 0 met; dimensionless or rad, see the synthesis module docs).
    pub value: f64,
    /// Met.
    pub met: bool,
}

/// A design evaluated under the study: objective, constraints, curve.
#[derive(Debug, Clone, Serialize)]
pub struct DesignRecord {
    /// Dimensions.
    pub linkage: LinkageRecord,
    /// Crank angle at heel strike (rad).
    pub phase0_rad: f64,
    /// Objective, in `objective_unit`: an angle error (deg) or the battery energy per stride
    /// (J); `null` where the drive cannot follow the gait (objective `energy`).
    pub objective: Option<f64>,
    /// Unit of `objective`.
    pub objective_unit: &'static str,
    /// RMS knee-angle error over the cycle (deg), whatever the objective.
    pub rms_error_deg: f64,
    /// Largest knee-angle error over the cycle (deg).
    pub max_error_deg: f64,
    /// Every constraint met.
    pub feasible: bool,
    /// Constraint values.
    pub constraints: Vec<ConstraintRecord>,
    /// Smallest min(μ, 180° − μ) over the crank turn (deg).
    pub mu_worst_deg: Option<f64>,
    /// Transmission-angle range over the crank turn (deg).
    pub mu_range_deg: Option<(f64, f64)>,
    /// Smallest |τ_knee/τ1| in the stance window.
    pub stance_torque_ratio_min: Option<f64>,
    /// Grashof class.
    pub grashof_class: String,
    /// Linkage knee angle at each target phase (rad), `None` where it does not assemble.
    #[serde(skip)]
    pub knee: Vec<Option<f64>>,
}

/// Design `x` evaluated under the study: the geometry by `ev`, then `extra`'s objective and
/// constraints when there is one.
fn design_record(
    ev: &Evaluator,
    extra: Option<&dyn DesignObjective>,
    x: &[f64; N_VARIABLES],
) -> DesignRecord {
    let e: DesignEvaluation = ev.evaluate_design(x);
    let mut values = e.constraints.to_vec();
    let objective = match extra {
        None => Some(e.objective),
        Some(d) => {
            let mut g = vec![0.0; d.constraint_names().len()];
            let f = d.evaluate(x, &e, &mut g);
            values.extend(g);
            f
        }
    };
    let kind = ev.spec().objective;
    let knee = ev.knee_curve(x);
    let t = &ev.spec().target;
    let errs: Vec<f64> = knee
        .iter()
        .zip(&t.knee)
        .map(|(q, tq)| q.map_or(PI, |q| wrap_angle(q - tq).abs()))
        .collect();
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len().max(1) as f64).sqrt();
    let fb = Evaluator::linkage(x);
    let mu_range = fb.and_then(|f| {
        f.diagonal_range().map(|(lo, hi)| {
            let (r2, r3) = (f.r2(), f.r3());
            let mu = |d: f64| {
                ((r2 * r2 + r3 * r3 - d * d) / (2.0 * r2 * r3))
                    .clamp(-1.0, 1.0)
                    .acos()
            };
            (mu(lo).to_degrees(), mu(hi).to_degrees())
        })
    });
    DesignRecord {
        linkage: linkage_record(x),
        phase0_rad: x[5],
        objective: objective.map(|f| f * kind.to_report()),
        objective_unit: kind.unit(),
        rms_error_deg: rms.to_degrees(),
        max_error_deg: errs.iter().copied().fold(0.0, f64::max).to_degrees(),
        feasible: values.iter().all(|v| *v <= 0.0),
        constraints: constraint_names(extra)
            .into_iter()
            .zip(values)
            .map(|(name, value)| ConstraintRecord {
                name,
                value,
                met: value <= 0.0,
            })
            .collect(),
        mu_worst_deg: e.mu_worst.map(f64::to_degrees),
        mu_range_deg: mu_range,
        stance_torque_ratio_min: e.stance_torque_ratio_min,
        grashof_class: fb.map_or_else(|| "invalid".into(), |f| f.grashof().class.to_string()),
        knee,
    }
}

/// The synthesis result.
#[derive(Debug, Clone, Serialize)]
pub struct SynthesisOutcome {
    /// Where the target comes from.
    pub target_source: String,
    /// Objective kind.
    pub objective: Objective,
    /// Unit of every objective value of the outcome (`deg` or `J`).
    pub objective_unit: &'static str,
    /// Branch, knee link and crank schedule, as text.
    pub conventions: String,
    /// Knee moment demand (N·m) = demand per kg × body mass.
    pub knee_demand_nm: f64,
    /// Body mass (kg).
    pub body_mass_kg: f64,
    /// Crank torque (N·m).
    pub crank_torque_nm: f64,
    /// Required |τ_knee/τ1| in stance.
    pub required_torque_ratio: f64,
    /// Particles × (1 + generations) evaluations per run.
    pub evaluations_per_run: u64,
    /// Wall time of one run, mean over the repeats run one after another (ms; this machine,
    /// not deterministic).
    pub time_per_run_ms: f64,
    /// Wall time of all repeats (ms).
    pub total_time_ms: f64,
    /// Runs that ended feasible.
    pub feasible_runs: usize,
    /// Best final objective over the runs (`objective_unit`; `null` when no run's best design
    /// has an objective value).
    pub best_objective: Option<f64>,
    /// Median final objective (`objective_unit`).
    pub median_objective: Option<f64>,
    /// Worst final objective (`objective_unit`).
    pub worst_objective: Option<f64>,
    /// Each run.
    pub runs: Vec<RunRecord>,
    /// The best design of all runs (feasible first).
    pub best: DesignRecord,
    /// Table 5 under the same objective and constraints, with its best crank phase.
    pub table5: DesignRecord,
    /// The best linkage analysed (poses every 10°, exact ranges).
    pub analysis: Analysis,
    /// The repeats, for the convergence history.
    #[serde(skip)]
    pub repeats: RepeatOutcome,
    /// The target curve.
    #[serde(skip)]
    pub target: KneeTarget,
}

/// Table 5 with the crank phase at heel strike that minimises the objective (a 0.1° scan).
fn table5_best_phase(ev: &Evaluator) -> [f64; N_VARIABLES] {
    let fb = FourBar::al_kouzbary_2022();
    let mut best = (f64::INFINITY, 0.0);
    for k in 0..3600 {
        let p = -PI + 2.0 * PI * f64::from(k) / 3600.0;
        let x = [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), p];
        let f = ev.evaluate_design(&x).objective;
        if f < best.0 {
            best = (f, p);
        }
    }
    [fb.r1(), fb.r2(), fb.r3(), fb.rb(), fb.theta0(), best.1]
}

/// The dimensions of design `x` = (r1, r2, r3, rb, θ0, φ0) (m, rad) in mm and rad.
fn linkage_record(x: &[f64; N_VARIABLES]) -> LinkageRecord {
    LinkageRecord {
        r1_mm: x[0] * 1e3,
        r2_mm: x[1] * 1e3,
        r3_mm: x[2] * 1e3,
        rb_mm: x[3] * 1e3,
        theta0_rad: x[4],
    }
}

impl RunRecord {
    /// The run's best design (r1, r2, r3, rb, θ0, φ0) (m, rad), from its record.
    pub fn design(&self) -> [f64; N_VARIABLES] {
        let l = &self.linkage;
        [
            l.r1_mm * 1e-3,
            l.r2_mm * 1e-3,
            l.r3_mm * 1e-3,
            l.rb_mm * 1e-3,
            l.theta0_rad,
            self.phase0_rad,
        ]
    }
}

/// One run's record, with its best design `x` (canonical: angles wrapped), its objective
/// (`objective`, in the report's unit).
fn run_record(o: &Outcome, x: &[f64; N_VARIABLES], objective: Option<f64>) -> RunRecord {
    RunRecord {
        seed: o.seed,
        best_objective: objective,
        feasible: o.feasible,
        violation: o.violation,
        status: o.status.as_str().to_string(),
        evaluations: o.evaluations,
        linkage: linkage_record(x),
        phase0_rad: x[5],
    }
}

/// The best design analysed under the study's conventions: poses every 10°, exact ranges,
/// knee torque from the crank torque `crank_torque` (N·m).
fn best_analysis(
    spec: &SynthesisSpec,
    best_x: &[f64; N_VARIABLES],
    crank_torque: f64,
) -> Result<Analysis, Error> {
    let fb = Evaluator::linkage(best_x)
        .ok_or_else(|| Error::Internal("best design has a non-positive length".into()))?;
    Ok(analysis::analyze(
        &fb,
        &AnalysisOptions {
            branch: spec.branch,
            knee: spec.knee,
            efficiency: spec.efficiency,
            mu_min: spec.mu_min,
            toggle_tolerance: DEFAULT_TOGGLE_TOLERANCE,
            input_torque: Some(crank_torque),
            theta1: KneeSweep::uniform_angles(36),
        },
    )?)
}

/// Branch, knee link and crank schedule of `spec`, in words.
fn conventions(spec: &SynthesisSpec) -> String {
    let schedule = if spec.objective == Objective::Rom {
        "objective rom: the swing over a full crank turn against the knee's range, phase-free (the crank then follows the gait by inversion; φ0 only places the constant-speed reference curve)".to_string()
    } else if spec.objective == Objective::Energy {
        "objective energy: the battery energy per stride of the drive with the crank on its schedule by inversion, phase-free (φ0 only places the constant-speed reference curve)".to_string()
    } else {
        format!(
            "crank turns once per gait cycle at constant speed ({}), θ1 = φ0 {} 2π·phase",
            match spec.crank_direction {
                CrankDirection::Ccw => "counter-clockwise",
                CrankDirection::Cw => "clockwise",
            },
            match spec.crank_direction {
                CrankDirection::Ccw => "+",
                CrankDirection::Cw => "−",
            },
        )
    };
    format!(
        "branch {}; shank on the {}; knee = {}·(θ_link − {}°); {schedule}",
        spec.branch,
        spec.knee.link,
        if spec.knee.flexion == Flexion::Cw {
            "−1"
        } else {
            "+1"
        },
        fmt_num(spec.knee.zero.to_degrees(), 4),
    )
}

/// Runs the study: `setup.repeats` PSO runs, then the best design's analysis.
///
/// # Errors
/// [`Error::Invalid`] for an unusable design space; [`Error::FourBar`] if the best design
/// cannot be analysed (it does not assemble: no run found a linkage that turns).
pub fn run(setup: &Setup, progress: &dyn Progress) -> Result<SynthesisOutcome, Error> {
    let problem = SynthesisProblem::new(setup)?;
    let control = Control {
        cancel: None,
        progress,
    };
    let t0 = Instant::now();
    // Runs one after another (each run evaluates its swarm in parallel when that pays), so the
    // wall time per run is a single run's latency; results are the same either way.
    let reps = Repeats::from_master(setup.seed, setup.repeats)
        .parallel_runs(false)
        .run(&setup.pso, &problem, control);
    let total_ms = t0.elapsed().as_secs_f64() * 1e3;
    let ev = &setup.evaluator;
    let best_run: &Outcome = reps
        .runs
        .iter()
        .min_by(|a, b| {
            (!a.feasible, a.violation, a.best_value)
                .partial_cmp(&(!b.feasible, b.violation, b.best_value))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .ok_or_else(|| Error::Internal("no PSO runs".into()))?;
    let best_x = problem.canonical(&best_run.best_x);
    let extra = setup.design_objective.as_deref();
    let best = design_record(ev, extra, &best_x);
    let table5 = design_record(ev, extra, &table5_best_phase(ev));
    let kind = ev.spec().objective;
    let runs: Vec<RunRecord> = reps
        .runs
        .iter()
        .map(|o| {
            let x = problem.canonical(&o.best_x);
            let f = match extra {
                None => Some(o.best_value * kind.to_report()),
                Some(_) => design_record(ev, extra, &x).objective,
            };
            run_record(o, &x, f)
        })
        .collect();
    let mut finals: Vec<f64> = runs.iter().filter_map(|r| r.best_objective).collect();
    finals.sort_by(f64::total_cmp);
    let spec = ev.spec();
    let analysis = best_analysis(spec, &best_x, setup.crank_torque_nm)?;
    Ok(SynthesisOutcome {
        target_source: spec.target.source.clone(),
        objective: spec.objective,
        objective_unit: spec.objective.unit(),
        conventions: conventions(spec),
        knee_demand_nm: setup.knee_demand_nm,
        body_mass_kg: setup.body_mass_kg,
        crank_torque_nm: setup.crank_torque_nm,
        required_torque_ratio: spec.required_torque_ratio,
        evaluations_per_run: setup.pso.evaluations_per_run(),
        time_per_run_ms: total_ms / setup.repeats as f64,
        total_time_ms: total_ms,
        feasible_runs: reps.feasible_runs,
        best_objective: finals.first().copied(),
        median_objective: finals.get(finals.len() / 2).copied(),
        worst_objective: finals.last().copied(),
        runs,
        best,
        table5,
        analysis,
        repeats: reps,
        target: spec.target.clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::NoProgress;
    use crate::study::StudySource;
    use crate::study::fourbar::spec::{DEFAULT_STUDY, load};

    #[test]
    fn schwartz_free_speed_curve_is_a_target() {
        let t = crate::gait::builtin::schwartz2008_free_targets(None).unwrap();
        let k = knee_target(&t).unwrap();
        assert!(k.phase.len() >= 50 && k.sd.is_some());
        // Normal walking: knee between about 0° and 65° of flexion.
        let (lo, hi) = k.range();
        assert!(lo.to_degrees() > -5.0 && lo.to_degrees() < 15.0, "{lo}");
        assert!(hi.to_degrees() > 50.0 && hi.to_degrees() < 75.0, "{hi}");
    }

    fn default_setup() -> Setup {
        let src = StudySource::builtin("fourbar", DEFAULT_STUDY);
        setup(&load(&src).unwrap()).unwrap()
    }

    #[test]
    fn default_study_converges_to_a_feasible_linkage_from_10_seeds() {
        let s = default_setup();
        // Demand: 0.7 N·m/kg (normative walking, the target has no moments) × 120 kg = 84 N·m;
        // 84 / 39.354 = 2.1345 at the crank.
        assert!((s.knee_demand_nm - 84.0).abs() < 1e-9);
        assert!((s.evaluator.spec().required_torque_ratio - 84.0 / 39.354).abs() < 1e-9);
        let out = run(&s, &NoProgress).unwrap();
        assert_eq!(out.runs.len(), 10);
        assert_eq!(out.feasible_runs, 10);
        assert!(out.best.feasible);
        assert_eq!(out.evaluations_per_run, 40 * 101);
        // An independent solution of the same problem (scipy differential evolution,
        // tests/tools/fourbar_synthesis_scipy.py) reaches RMS 8.58999°: PSO cannot beat it and
        // its best run comes within 0.25°.
        assert!(
            out.best.rms_error_deg > 8.5899,
            "{}",
            out.best.rms_error_deg
        );
        assert!(
            out.best.rms_error_deg < 8.59 + 0.25,
            "{}",
            out.best.rms_error_deg
        );
        // The same script: Table 5 at its best crank phase (0.1° scan) gives RMS 19.2375° and
        // violates μ ≥ 40° (its μ goes down to 33.2°, ERRATA.md) and the stance torque demand.
        assert!((out.table5.rms_error_deg - 19.2375).abs() < 1e-3);
        assert!(!out.table5.feasible);
        assert!(!out.table5.constraints[1].met && !out.table5.constraints[2].met);
        // The best design respects μ_min: its transmission range lies within [40°, 140°].
        let (lo, hi) = out.best.mu_range_deg.unwrap();
        assert!(lo >= 40.0 - 1e-9 && hi <= 140.0 + 1e-9, "{lo} {hi}");
        let files = out
            .outputs(&StudySource::builtin("fourbar", DEFAULT_STUDY))
            .unwrap();
        for f in [
            "summary.json",
            "fit.csv",
            "runs.csv",
            "convergence.csv",
            "knee_fit.png",
            "convergence.svg",
            "best_linkage.svg",
            "best_knee_angle.png",
            "best_transmission_angle.png",
            "best_torque_ratio.png",
            "best_curves.csv",
            "report.html",
        ] {
            assert!(files.get(f).is_some(), "{f}");
        }
    }

    #[test]
    fn same_seed_same_result() {
        let mut s = default_setup();
        s.repeats = 2;
        s.pso = s.pso.to_builder().generations(10).build().unwrap();
        let a = run(&s, &NoProgress).unwrap();
        let b = run(&s, &NoProgress).unwrap();
        for (x, y) in a.runs.iter().zip(&b.runs) {
            assert_eq!(
                x.best_objective.map(f64::to_bits),
                y.best_objective.map(f64::to_bits)
            );
            assert_eq!(x.linkage, y.linkage);
        }
    }

    #[test]
    fn bad_study_files_are_input_errors() {
        let bad = |from: &str, to: &str| {
            let text = DEFAULT_STUDY.replace(from, to);
            assert_ne!(text, DEFAULT_STUDY, "{from}");
            let src = StudySource::new("s.toml", text);
            load(&src).and_then(|s| setup(&s)).unwrap_err()
        };
        let e = bad("[pso]", "[pso]\nswarm = 3");
        assert!(e.is_input_error() && e.to_string().contains("swarm"), "{e}");
        let e = bad(
            "r2 = [\"20 mm\", \"150 mm\"]",
            "r2 = [\"150 mm\", \"20 mm\"]",
        );
        assert!(
            e.is_input_error() && e.to_string().contains("bounds.r2"),
            "{e}"
        );
        let e = bad("r1 = \"30 mm\"", "r1 = \"-30 mm\"");
        assert!(
            e.is_input_error() && e.to_string().contains("bounds.r1"),
            "{e}"
        );
        let e = bad("mu_min = \"40 deg\"", "mu_min = \"40 kg\"");
        assert!(
            e.is_input_error() && e.to_string().contains("mu_min"),
            "{e}"
        );
        let e = bad(
            "stance = [\"0 %\", \"20 %\"]",
            "stance = [\"30 %\", \"20 %\"]",
        );
        assert!(
            e.is_input_error() && e.to_string().contains("stance"),
            "{e}"
        );
        // The study names its key, not the library's field.
        assert!(e.to_string().contains("constraints.stance"), "{e}");
        let e = bad("repeats = 10", "repeats = 0");
        assert!(e.is_input_error(), "{e}");
    }

    #[test]
    fn fixed_variables_are_left_out_of_the_search() {
        let s = default_setup();
        let p = SynthesisProblem::new(&s).unwrap();
        assert_eq!(p.space().dim(), 5);
        let x = p.full(&[0.08, 0.04, 0.09, 0.1, 2.0]);
        assert_eq!(x, [0.030, 0.08, 0.04, 0.09, 0.1, 2.0]);
        let c = p.canonical(&[0.08, 0.04, 0.09, 7.0, -4.0]);
        assert!((c[4] - (7.0 - 2.0 * PI)).abs() < 1e-12 && (c[5] - (2.0 * PI - 4.0)).abs() < 1e-12);
    }
}
