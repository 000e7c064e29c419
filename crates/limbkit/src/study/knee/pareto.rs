//! `limbkit knee pareto`: the knee's trade-offs as a Pareto front by NSGA-II
//! ([`crate::optimize::Nsga2`]) over the knee's design: the four-bar's free dimensions of
//! `[fourbar.bounds]` (continuous), the belt ratio when `[belt] ratios` offers others (a level
//! variable), the motor when `[pareto] motors` names several (a level variable), with 2 or 3
//! objectives of `[pareto]` ([`super::pareto_spec`]): battery energy per stride, peak torque
//! utilisation, knee tracking error, device mass.
//!
//! Every design is evaluated as the knee study's drive stage evaluates one
//! ([`super::design::DriveObjective`]): the geometry's constraints (crank turns, transmission
//! angle, stance torque, Grashof; [`crate::mechanism::fourbar::fit`]), then the crank schedule by
//! inversion, the motor along it, the walk's winding temperature and the hot cycle on the
//! design grid, with the drive's six constraints (range of motion covered, torque, current,
//! voltage, speed, heat). With `tracking_error` among the objectives the range-of-motion
//! constraint is lifted (the error is traded instead). A design the drive cannot follow has no
//! objective value (NaN, infeasible). The population starts from the best designs of the
//! study's geometry synthesis (`[fourbar.pso]`, the knee study's first stage), the rest at
//! random.
//!
//! Each front point's study file is the study with every design variable pinned: the bounds
//! as single values (bare SI numbers, exactly the design's), `[belt] ratio` and the motor;
//! `limbkit knee pareto` on it evaluates that one design ([`run_pareto`] without a search) and
//! gives the same objective values bit for bit.

use std::sync::atomic::AtomicBool;

use super::design::{
    CONSTRAINT_NAMES as DRIVE_CONSTRAINTS, DriveObjective, DriveObjectiveInputs, UNDRIVEN,
};
use super::gait::GaitBytes;
use super::pareto_spec::{KneeObjective, KneeParetoSection};
use super::pipeline::{
    CycleLoad, Demand, DriveStep, GaitStep, demand_peaks, evaluator, synthesis_spec, synthesis_step,
};
use super::spec::{KneeStudy, MotorSection};
use crate::actuator::catalog::Field;
use crate::error::InvalidInput;
use crate::mechanism::fourbar::fit::{
    CONSTRAINT_NAMES as GEOMETRY_CONSTRAINTS, Evaluator, N_CONSTRAINTS, N_VARIABLES, VARIABLE_NAMES,
};
use crate::optimize::pso::Control;
use crate::optimize::space::{Point, Space, Variable};
use crate::optimize::{MultiProblem, Nsga2, Status};
use crate::progress::Progress;
use crate::report::html::fmt_num;
use crate::study::error::Error;
use crate::study::fourbar::synthesize::free_variables;
use crate::study::pareto::front::{
    DesignValue, FrontMeta, FrontPoint, ObjectiveInfo, ParetoStudyOutcome,
};
use crate::study::sweep::spec::set_path;

/// One drive the design may use: a belt ratio and a motor, with the geometry's evaluator (its
/// stance torque constraint depends on the chain's crank torque) and the drive objective.
#[derive(Debug)]
struct DriveOption {
    ratio: f64,
    motor: String,
    evaluator: Evaluator,
    drive: DriveObjective,
    motor_mass_kg: Option<f64>,
}

/// The knee's design problem for NSGA-II (see the module documentation).
#[derive(Debug)]
pub struct KneeParetoProblem {
    space: Option<Space>,
    /// For each of the six four-bar variables: `Ok(index of the free variable)` or `Err(value)`.
    map: [Result<usize, f64>; N_VARIABLES],
    ratio_var: Option<usize>,
    motor_var: Option<usize>,
    ratios: Vec<f64>,
    motors: Vec<String>,
    /// Index `ratio × motors.len() + motor`.
    options: Vec<DriveOption>,
    objectives: Vec<KneeObjective>,
    link_mass_per_length: f64,
    fixed_mass: f64,
    start: Vec<Vec<f64>>,
}

impl KneeParetoProblem {
    /// The four-bar design (r1, r2, r3, rb, θ0, φ0; m, rad) and the drive option of a decoded
    /// point.
    fn decode(&self, x: &[f64]) -> ([f64; N_VARIABLES], usize) {
        let mut full = [0.0; N_VARIABLES];
        for (k, m) in self.map.iter().enumerate() {
            full[k] = match *m {
                Ok(i) => x[i],
                Err(v) => v,
            };
        }
        let level = |v: Option<usize>| v.map_or(0, |i| x[i] as usize);
        (
            full,
            level(self.ratio_var) * self.motors.len() + level(self.motor_var),
        )
    }

    /// Objectives `f` and constraints `g` of design `full` with drive option `opt`.
    fn evaluate_full(&self, full: &[f64; N_VARIABLES], opt: usize, f: &mut [f64], g: &mut [f64]) {
        let o = &self.options[opt];
        let e = o.evaluator.evaluate_design(full);
        let (geometry, extra) = g.split_at_mut(N_CONSTRAINTS);
        geometry.copy_from_slice(&e.constraints);
        extra.fill(UNDRIVEN);
        let figures = if e.constraints[0] > 0.0 {
            None
        } else {
            o.drive
                .linkage(full)
                .and_then(|kl| o.drive.figures(&kl, extra))
        };
        let Some(d) = figures else {
            extra.fill(UNDRIVEN);
            f.fill(f64::NAN);
            return;
        };
        if self.objectives.contains(&KneeObjective::TrackingError) {
            extra[0] = -1.0;
        }
        for (fj, obj) in f.iter_mut().zip(&self.objectives) {
            *fj = match obj {
                KneeObjective::Energy => d.energy_j,
                KneeObjective::TorqueUtilisation => d.torque_utilisation,
                KneeObjective::TrackingError => d.rom_error_rms_rad.to_degrees(),
                KneeObjective::Mass => {
                    (full[0] + full[1] + full[2] + full[3]) * self.link_mass_per_length
                        + o.motor_mass_kg.unwrap_or(f64::NAN)
                        + self.fixed_mass
                }
            };
        }
    }
}

impl MultiProblem for KneeParetoProblem {
    fn space(&self) -> &Space {
        // Only called by NSGA-II, which runs only with a space (see `run_pareto`).
        self.space
            .as_ref()
            .unwrap_or_else(|| unreachable!("no free variable"))
    }
    fn objectives(&self) -> usize {
        self.objectives.len()
    }
    fn constraints(&self) -> usize {
        N_CONSTRAINTS + DRIVE_CONSTRAINTS.len()
    }
    fn objective_name(&self, k: usize) -> String {
        self.objectives[k].key().into()
    }
    fn constraint_name(&self, k: usize) -> String {
        GEOMETRY_CONSTRAINTS
            .iter()
            .chain(&DRIVE_CONSTRAINTS)
            .nth(k)
            .map_or(format!("g{}", k + 1), |s| s.to_string())
    }
    fn evaluate(&self, x: Point<'_>, f: &mut [f64], g: &mut [f64]) {
        let (full, opt) = self.decode(x.as_slice());
        self.evaluate_full(&full, opt, f, g);
    }
    fn start_points(&self) -> Vec<Vec<f64>> {
        self.start.clone()
    }
}

/// The motors of the front: `[pareto] motors`, else the `[motor]` section's own.
fn motor_sections(study: &KneeStudy, p: &KneeParetoSection) -> Vec<(String, MotorSection)> {
    if p.motors.is_empty() {
        let id = study
            .motor
            .catalog
            .clone()
            .or_else(|| study.motor.file.clone())
            .unwrap_or_else(|| "motor".into());
        return vec![(id, study.motor.clone())];
    }
    p.motors
        .iter()
        .map(|m| {
            let s = if study.motor.catalog.as_deref() == Some(m) {
                study.motor.clone()
            } else {
                MotorSection::catalog(m)
            };
            (m.clone(), s)
        })
        .collect()
}

/// What every drive option shares: the gait, the stance demand (N·m), the offered ratios and
/// motors.
struct OptionInputs<'a> {
    gait: &'a GaitStep,
    stance: f64,
    ratios: &'a [f64],
    motors: &'a [(String, MotorSection)],
}

/// The drive options, ratio-major: the chain, the geometry's evaluator and the drive objective
/// of each belt ratio and motor.
fn drive_options(
    study: &KneeStudy,
    p: &KneeParetoSection,
    objectives: &[KneeObjective],
    x: &OptionInputs<'_>,
) -> Result<Vec<DriveOption>, Error> {
    let (gait, stance, ratios, motors) = (x.gait, x.stance, x.ratios, x.motors);
    let n = study.report.samples;
    let mut options = Vec::with_capacity(ratios.len() * motors.len());
    for &ratio in ratios {
        for (k, (id, section)) in motors.iter().enumerate() {
            let mut s = study.clone();
            s.belt.ratio = ratio;
            s.belt.ratios.clear();
            s.motor = section.clone();
            let field = |f: &str| {
                if p.motors.is_empty() {
                    format!("motor.{f}")
                } else {
                    format!("pareto.motors[{k}]")
                }
            };
            s.check()?;
            let drive = DriveStep::new(&s)?;
            let spec = s.motor.spec()?;
            let motor_mass_kg = spec.get(Field::Mass);
            if objectives.contains(&KneeObjective::Mass) && motor_mass_kg.is_none() {
                return Err(InvalidInput::new(
                    field("catalog"),
                    id,
                    "the mass objective needs the motor's mass (its datasheet gives none)",
                )
                .into());
            }
            let obj = DriveObjective::new(&DriveObjectiveInputs {
                study: &s,
                dt: &drive.dt,
                motor: &spec,
                target: &gait.target,
                moment: &gait.moment,
                mass: gait.mass,
                cycle_time: gait.cycle_time,
                samples: n,
            })?;
            if objectives.contains(&KneeObjective::TorqueUtilisation) && !obj.has_torque_limit() {
                return Err(InvalidInput::new(
                    field("catalog"),
                    id,
                    "the torque_utilisation objective needs the motor's peak torque",
                )
                .into());
            }
            options.push(DriveOption {
                ratio,
                motor: id.clone(),
                evaluator: evaluator(&synthesis_spec(
                    &s,
                    &gait.target,
                    stance,
                    drive.crank_torque,
                ))?,
                drive: obj,
                motor_mass_kg,
            });
        }
    }
    Ok(options)
}

/// Builds the problem: the gait, per drive option the chain, the geometry's evaluator and the
/// drive objective, the space, and the warm start from the geometry synthesis.
fn problem(
    study: &KneeStudy,
    p: &KneeParetoSection,
    gait_bytes: GaitBytes<'_>,
    progress: &dyn Progress,
) -> Result<KneeParetoProblem, Error> {
    study.check()?;
    let objectives = p.objectives()?;
    let gait = GaitStep::new(study, gait_bytes)?;
    let n = study.report.samples;
    let load = CycleLoad {
        moment: &gait.moment,
        mass: gait.mass,
        n,
    };
    let (stance, _) = demand_peaks(study, load);
    let offered: Vec<f64> = if p.belt_ratios.is_empty() {
        std::iter::once(study.belt.ratio)
            .chain(study.belt.ratios.iter().copied())
            .collect()
    } else {
        p.belt_ratios.clone()
    };
    let mut ratios: Vec<f64> = Vec::new();
    for r in offered {
        if !ratios.contains(&r) {
            ratios.push(r);
        }
    }
    let motors = motor_sections(study, p);
    let options = drive_options(
        study,
        p,
        &objectives,
        &OptionInputs {
            gait: &gait,
            stance,
            ratios: &ratios,
            motors: &motors,
        },
    )?;
    let (mut vars, map) = free_variables(&study.fourbar.bounds.si()).map_err(|e| match e {
        Error::Invalid(mut i) => {
            i.field = format!("fourbar.{}", i.field);
            Error::Invalid(i)
        }
        e => e,
    })?;
    let continuous = vars.len();
    let level = |name: &str,
                 labels: Vec<String>,
                 vars: &mut Vec<Variable>|
     -> Result<Option<usize>, Error> {
        if labels.len() < 2 {
            return Ok(None);
        }
        vars.push(
            Variable::levels(name, labels)
                .map_err(|e| InvalidInput::new(name, "", e.to_string()))?,
        );
        Ok(Some(vars.len() - 1))
    };
    let ratio_var = level(
        "belt.ratio",
        ratios.iter().map(|r| format!("{r}")).collect(),
        &mut vars,
    )?;
    let motor_var = level(
        "motor",
        motors.iter().map(|m| m.0.clone()).collect(),
        &mut vars,
    )?;
    let space = if vars.is_empty() {
        None
    } else {
        Some(Space::new(vars).map_err(|e| InvalidInput::new("fourbar.bounds", "", e.to_string()))?)
    };
    // The warm start: the geometry synthesis on the first drive option, its designs spread
    // over the belt ratios and motors.
    let mut start = Vec::new();
    if continuous > 0 {
        let mut first = study.clone();
        first.belt.ratio = ratios[0];
        first.belt.ratios.clear();
        first.motor = motors[0].1.clone();
        let base = DriveStep::new(&first)?;
        let (_, so) = synthesis_step(
            &first,
            &gait.target,
            Demand {
                stance,
                crank_torque: base.crank_torque,
                mass: gait.mass,
            },
            None,
            progress,
        )?;
        let (nr, nm) = (ratios.len(), motors.len());
        for (k, r) in so.runs.iter().enumerate() {
            let d = r.design();
            let mut x: Vec<f64> = map
                .iter()
                .zip(d)
                .filter(|(m, _)| m.is_ok())
                .map(|(_, v)| v)
                .collect();
            if ratio_var.is_some() {
                x.push((k % nr) as f64);
            }
            if motor_var.is_some() {
                x.push(((k / nr) % nm) as f64);
            }
            start.push(x);
        }
    }
    Ok(KneeParetoProblem {
        space,
        map,
        ratio_var,
        motor_var,
        ratios,
        motors: motors.into_iter().map(|m| m.0).collect(),
        options,
        objectives,
        link_mass_per_length: p.link_mass_per_length.si(),
        fixed_mass: p.fixed_mass.si(),
        start,
    })
}

/// The front point's design as text with units.
fn design_values(
    pr: &KneeParetoProblem,
    full: &[f64; N_VARIABLES],
    opt: usize,
) -> Vec<DesignValue> {
    let mut v: Vec<DesignValue> = (0..4)
        .map(|k| DesignValue {
            name: VARIABLE_NAMES[k].into(),
            value: format!("{} mm", fmt_num(full[k] * 1e3, 5)),
        })
        .collect();
    for k in 4..6 {
        let a = full[k].to_degrees().rem_euclid(360.0);
        let a = if a > 180.0 { a - 360.0 } else { a };
        v.push(DesignValue {
            name: VARIABLE_NAMES[k].into(),
            value: format!("{} deg", fmt_num(a, 5)),
        });
    }
    let o = &pr.options[opt];
    v.push(DesignValue {
        name: "belt.ratio".into(),
        value: format!("{}", o.ratio),
    });
    v.push(DesignValue {
        name: "motor".into(),
        value: o.motor.clone(),
    });
    v
}

/// The study file that re-runs one design: `text` with every design variable pinned.
fn pinned_study(
    text: &str,
    source: &str,
    id: &str,
    pr: &KneeParetoProblem,
    full: &[f64; N_VARIABLES],
    opt: usize,
) -> Result<String, Error> {
    let mut doc: toml::Table =
        toml::from_str(text).map_err(|e| Error::Internal(format!("re-reading the study: {e}")))?;
    let tv = |v: f64| toml::Value::Float(v);
    for k in 0..N_VARIABLES {
        set_path(
            &mut doc,
            &format!("fourbar.bounds.{}", VARIABLE_NAMES[k]),
            tv(full[k]),
        )?;
    }
    let o = &pr.options[opt];
    set_path(&mut doc, "belt.ratio", tv(o.ratio))?;
    if let Some(toml::Value::Table(b)) = doc.get_mut("belt") {
        b.remove("ratios");
    }
    if let Some(toml::Value::Table(p)) = doc.get_mut("pareto") {
        p.remove("belt_ratios");
    }
    if pr.motors.len() > 1 {
        let mut m = toml::Table::new();
        m.insert("catalog".into(), toml::Value::String(o.motor.clone()));
        doc.insert("motor".into(), toml::Value::Table(m));
        if let Some(toml::Value::Table(p)) = doc.get_mut("pareto") {
            p.remove("motors");
        }
    }
    let body = toml::to_string(&doc).map_err(|e| Error::Internal(e.to_string()))?;
    Ok(format!(
        "# limbkit knee pareto: front point {id} of {source}, every design variable pinned\n# (lengths in m, angles in rad). `limbkit knee pareto` on this file evaluates this one\n# design and gives the front's objective values.\n\n{body}"
    ))
}

/// Runs `limbkit knee pareto` on `study` (its text `text`, named `source`, for the front
/// points' study files), with the bytes of the gait files it names. A study whose every design
/// variable is pinned is evaluated without a search: a front of that one design.
///
/// # Errors
/// Input errors for the study's values and `[pareto]` (field-named), a motor the objectives
/// cannot use (no mass, no peak torque, no electrical model), or NSGA-II settings out of range
/// (`pareto.population`, `pareto.generations`).
pub fn run_pareto(
    study: &KneeStudy,
    text: &str,
    source: &str,
    gait_bytes: GaitBytes<'_>,
    progress: &dyn Progress,
    cancel: Option<&AtomicBool>,
) -> Result<ParetoStudyOutcome, Error> {
    let p = study.pareto.clone().unwrap_or_default();
    let pr = problem(study, &p, gait_bytes, progress)?;
    let meta = FrontMeta {
        study: "knee".into(),
        objectives: pr
            .objectives
            .iter()
            .map(|o| ObjectiveInfo {
                key: o.key().into(),
                label: o.label().into(),
                unit: o.unit().into(),
            })
            .collect(),
        variables: variables(&pr),
        population: p.population,
        notes: notes(&pr, &p),
    };
    let point = |id: String,
                 full: &[f64; N_VARIABLES],
                 opt: usize,
                 f: Vec<f64>|
     -> Result<FrontPoint, Error> {
        Ok(FrontPoint {
            design: design_values(&pr, full, opt),
            objectives: f,
            study_file: format!("studies/{id}.toml"),
            study_text: pinned_study(text, source, &id, &pr, full, opt)?,
            id,
        })
    };
    let Some(space) = &pr.space else {
        let (full, opt) = pr.decode(&[]);
        let mut f = vec![0.0; pr.objectives.len()];
        let mut g = vec![0.0; pr.constraints()];
        pr.evaluate_full(&full, opt, &mut f, &mut g);
        if f.iter().any(|v| !v.is_finite()) {
            return Err(InvalidInput::new(
                "fourbar.bounds",
                "(every variable pinned)",
                "the pinned linkage cannot be driven along the gait (its crank does not turn, or no crank motion follows the knee curve)",
            )
            .into());
        }
        let violated: Vec<String> = g
            .iter()
            .enumerate()
            .filter(|(_, v)| **v > 0.0)
            .map(|(k, _)| pr.constraint_name(k))
            .collect();
        return ParetoStudyOutcome::single(meta, point("p01".into(), &full, opt, f)?, &violated);
    };
    let _ = space;
    let settings = Nsga2::builder()
        .population(p.population)
        .generations(p.generations)
        .archive(true)
        .build()
        .map_err(|e| at_pareto(e.into()))?;
    let out = settings.minimize_with(&pr, p.seed, Control { cancel, progress })?;
    if out.status == Status::NoFeasiblePoint {
        let best = out
            .population
            .iter()
            .min_by(|a, b| a.violation.total_cmp(&b.violation));
        let violated: Vec<String> = best
            .map(|b| {
                b.g.iter()
                    .enumerate()
                    .filter(|(_, v)| **v > 0.0)
                    .map(|(k, _)| pr.constraint_name(k))
                    .collect()
            })
            .unwrap_or_default();
        return Err(InvalidInput::new(
            "pareto",
            format!("{} evaluations", out.evaluations),
            format!(
                "no design met every constraint (the least violating one breaks: {}); offer other motors or belt ratios ([pareto] motors, belt_ratios), lower [demand] body_mass, widen [fourbar.bounds], or raise the generations",
                if violated.is_empty() { "its drive cannot follow the gait".to_string() } else { violated.join("; ") }
            ),
        )
        .into());
    }
    let front = out
        .front
        .iter()
        .enumerate()
        .map(|(k, ind)| {
            let (full, opt) = pr.decode(&ind.x);
            point(format!("p{:02}", k + 1), &full, opt, ind.f.clone())
        })
        .collect::<Result<Vec<_>, Error>>()?;
    ParetoStudyOutcome::from_run(meta, &out, front)
}

/// An NSGA-II settings error named by the study file's key.
fn at_pareto(e: Error) -> Error {
    match e {
        Error::Optimize(crate::optimize::OptimizeError::Setting {
            field,
            value,
            reason,
        }) => InvalidInput::new(format!("pareto.{field}"), value, reason).into(),
        e => e,
    }
}

fn variables(pr: &KneeParetoProblem) -> Vec<String> {
    let mut v: Vec<String> = pr
        .space
        .iter()
        .flat_map(|s| s.variables())
        .map(|x| x.name().to_string())
        .collect();
    if v.is_empty() {
        v.push("nothing (every design variable pinned)".into());
    }
    v
}

fn notes(pr: &KneeParetoProblem, p: &KneeParetoSection) -> Vec<String> {
    let mut n = vec![format!(
        "Each design is driven along the gait as the knee study's drive stage drives it (schedule by inversion, motor, walk temperature, hot cycle) on the design grid; constraints: {} and {}.",
        GEOMETRY_CONSTRAINTS.join(", "),
        DRIVE_CONSTRAINTS.join(", ")
    )];
    if pr.objectives.contains(&KneeObjective::TrackingError) {
        n.push("tracking_error is an objective, so the range-of-motion constraint is lifted: the front trades coverage of the knee's range against the other objectives.".into());
    }
    if pr.objectives.contains(&KneeObjective::Mass) {
        n.push(format!(
            "Device mass = the four bars' lengths x {} kg/m + the motor's catalog mass + {} kg fixed (cycloid, belt, housing, bearings are not modelled; set [pareto] fixed_mass).",
            p.link_mass_per_length.si(),
            p.fixed_mass.si()
        ));
    }
    n.push(format!(
        "Drive options: belt ratios {:?}, motors {}.",
        pr.ratios,
        pr.motors.join(", ")
    ));
    n
}
