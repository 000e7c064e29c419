//! The knee study's pipeline, [`run`], as named steps: gait target and demand → cycloid and
//! chain → four-bar synthesis (seed000.eq20 made well-posed) → the designed knee over the gait
//! cycle → the paper's design (Tables 4–5, seed000.table4, seed000.table5, with seed000.eq19's
//! chain) evaluated the same way.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use super::design::{DriveObjective, DriveObjectiveInputs};
use super::drive::{self, DriveInputs, DriveReport};
use super::gait::{GaitBytes, GaitInput, MomentCurve};
use super::outcome::{
    BeltOption, ChainRecord, DesignCheck, GaitRecord, KneeOutcome, PaperDesign, RomPoint,
    SynthesisSummary,
};
use super::rows;
use super::spec::KneeStudy;
use crate::actuator::catalog::{MotorSpec, by_name};
use crate::gait::builtin::DEFAULT_CYCLE_TIME_S;
use crate::mechanism::cycloid::Severity;
use crate::mechanism::drivetrain::check::{self, CycleSample, SamplePose};
use crate::mechanism::drivetrain::{
    Drivetrain, Efficiency, PERRY_PHASES, Stage, StageRatio, StageTorque, Verdict,
};
use crate::mechanism::fourbar::fit::{
    CrankDirection, Evaluator, KneeTarget, Objective, SynthesisSpec,
};
use crate::mechanism::fourbar::{FourBar, KneeLinkage, KneeMap};
use crate::progress::Progress;
use crate::report::fmt_num;
use crate::study::StudySource;
use crate::study::cycloid::{self as cyc, CycloidOutcome, CycloidStudy, LoadSection};
use crate::study::error::Error;
use crate::study::fourbar::rows::reachable_stance_pose;
use crate::study::fourbar::spec::{at_key, checked_optimizer};
use crate::study::fourbar::synthesize::{
    self, DesignObjective, DesignRecord, Setup, SynthesisOutcome, knee_target,
};
use crate::units::Torque;

/// The catalog name of seed 000's motor (only its 0.94 N·m peak torque is known).
const PAPER_MOTOR: &str = "al_kouzbary_2022_outrunner";

/// Runs the study; `gait_bytes` are the contents of the files `[gait]` names (`file`,
/// `moment_file`, `force_file`), if it names any.
///
/// The steps, in order: the settings ([`KneeStudy::check`]); 1. the gait target and demand
/// (`GaitStep`); 2. the cycloid and the chain (`DriveStep`); 3. the four-bar synthesis
/// (`synthesis_step`); 4–5. the designed knee over the cycle (`check_design`); 6. the paper's
/// design (`paper_design`).
///
/// # Errors
/// Input errors for bad study values, a gait file the gait pipeline refuses, a disc that cannot
/// be built, or a design space the synthesis refuses; [`Error::Internal`] for failures of the
/// built-in paper data.
pub fn run(
    study: &KneeStudy,
    gait_bytes: GaitBytes<'_>,
    progress: &dyn Progress,
) -> Result<KneeOutcome, Error> {
    study.check()?;
    if study.belt.ratios.is_empty() {
        return run_one(study, gait_bytes, progress);
    }
    let mut ratios = vec![study.belt.ratio];
    for r in &study.belt.ratios {
        if !ratios.contains(r) {
            ratios.push(*r);
        }
    }
    let mut outcomes = Vec::with_capacity(ratios.len());
    for r in ratios {
        let mut s = study.clone();
        s.belt.ratio = r;
        s.belt.ratios.clear();
        outcomes.push((r, run_one(&s, gait_bytes, progress)?));
    }
    let options: Vec<BeltOption> = outcomes
        .iter()
        .map(|(r, o)| BeltOption::of(*r, o))
        .collect();
    let best = (0..options.len())
        .min_by(|&a, &b| options[a].cmp_preference(&options[b]))
        .unwrap_or(0);
    let mut out = outcomes.swap_remove(best).1;
    out.belt_options = options
        .into_iter()
        .enumerate()
        .map(|(k, mut o)| {
            o.chosen = k == best;
            o
        })
        .collect();
    Ok(out)
}

/// The study at one belt ratio (steps 1–6).
fn run_one(
    study: &KneeStudy,
    gait_bytes: GaitBytes<'_>,
    progress: &dyn Progress,
) -> Result<KneeOutcome, Error> {
    let n = study.report.samples;
    // 1. Gait target and demand.
    let gait = GaitStep::new(study, gait_bytes)?;
    // 2. Cycloid and chain.
    let drive = DriveStep::new(study)?;
    // 3. Synthesis, with the stance demand from the moment curve.
    let load = CycleLoad {
        moment: &gait.moment,
        mass: gait.mass,
        n,
    };
    let (stance_demand, peak_demand) = demand_peaks(study, load);
    let motor_spec = study.motor.spec()?;
    let design_objective = (study.fourbar.objective == Objective::Energy)
        .then(|| {
            DriveObjective::new(&DriveObjectiveInputs {
                study,
                dt: &drive.dt,
                motor: &motor_spec,
                target: &gait.target,
                moment: &gait.moment,
                mass: gait.mass,
                cycle_time: gait.cycle_time,
                samples: n,
            })
            .map(|d| Arc::new(d) as Arc<dyn DesignObjective>)
        })
        .transpose()?;
    let (spec, so) = synthesis_step(
        study,
        &gait.target,
        Demand {
            stance: stance_demand,
            crank_torque: drive.crank_torque,
            mass: gait.mass,
        },
        design_objective,
        progress,
    )?;

    // 4–5. The designed knee over the cycle.
    let f = &study.fourbar;
    let crank_speed = f.crank_direction.sign() * TAU / gait.cycle_time;
    let motor_speed = drive.dt.fixed_ratio() * crank_speed;
    let ctx = DesignContext {
        study,
        spec: &spec,
        load,
        target: &gait.target,
        cycle_time: gait.cycle_time,
    };
    let (design, drive_report, _) = check_design(
        &ctx,
        drive.cycloid.validation.valid,
        &so.best,
        &drive.dt,
        &motor_spec,
        motor_speed,
    )?;

    // 6. The paper's design.
    let paper = paper_design(&ctx, &so.table5, crank_speed)?;

    let (kmin, kmax) = gait.target.range();
    let target_speed = gait
        .input
        .targets
        .knee_speed_curve()
        .map(|c| (0..n).map(|k| c.at_phase(k as f64 / n as f64)).collect());
    Ok(KneeOutcome {
        gait: GaitRecord {
            input: gait.input.label.clone(),
            target_source: gait.target.source.clone(),
            cycle_time_s: gait.cycle_time,
            cycle_time_assumed: gait.cycle_time_assumed,
            knee_min_deg: kmin.to_degrees(),
            knee_max_deg: kmax.to_degrees(),
            moment_source: gait.moment.source.clone(),
            peak_moment_n_m_per_kg: gait.moment.peak_abs(),
            body_mass_kg: gait.mass,
            peak_demand_n_m: peak_demand,
            stance_demand_n_m: stance_demand,
        },
        chain: ChainRecord {
            to_crank: drive.to_crank,
            crank_torque_n_m: drive.crank_torque,
            fixed_ratio: drive.dt.fixed_ratio(),
            driving_efficiency: drive.dt.driving_efficiency(),
            crank_speed_rad_s: crank_speed,
            motor_speed_rad_s: motor_speed,
            drivetrain: drive.dt,
        },
        cycloid: drive.cycloid,
        synthesis: SynthesisSummary {
            runs: so.runs.len(),
            feasible_runs: so.feasible_runs,
            evaluations_per_run: so.evaluations_per_run,
            objective_unit: so.objective_unit,
            best_objective: so.best_objective,
            median_objective: so.median_objective,
            worst_objective: so.worst_objective,
            required_torque_ratio: spec.required_torque_ratio,
            conventions: so.conventions.clone(),
        },
        design,
        drive: drive_report,
        belt_options: Vec::new(),
        paper,
        synthesis_outcome: so,
        target: gait.target,
        target_speed,
        poses: study.report.poses,
        spec,
    })
}

/// Step 1: the gait target (a built-in curve or the user's recording, [`super::gait`]) as the
/// fit's knee target, the knee moment curve and the body mass.
pub(super) struct GaitStep {
    /// The gait input as read.
    pub(super) input: GaitInput,
    /// Knee moment curve (N·m/kg).
    pub(super) moment: MomentCurve,
    /// Body mass (kg).
    pub(super) mass: f64,
    /// Cycle time (s).
    pub(super) cycle_time: f64,
    /// The input had no cycle time: the default was used.
    pub(super) cycle_time_assumed: bool,
    /// The knee curve to fit.
    pub(super) target: KneeTarget,
}

impl GaitStep {
    pub(super) fn new(study: &KneeStudy, gait_bytes: GaitBytes<'_>) -> Result<Self, Error> {
        let input = study.gait.load(gait_bytes)?;
        let moment = study.demand.moment_curve(&input)?;
        let mass = study.demand.body_mass.si();
        let (cycle_time, cycle_time_assumed) = match input.targets.cycle_time_s() {
            Some(t) => (t, false),
            None => (DEFAULT_CYCLE_TIME_S, true),
        };
        let target = knee_target(&input.targets)?;
        Ok(Self {
            input,
            moment,
            mass,
            cycle_time,
            cycle_time_assumed,
            target,
        })
    }
}

/// Step 2: the cycloid and the chain: the disc's efficiency first (for the chain's torque),
/// then its load case at the torque after the cycloid; the torque at the crank.
pub(super) struct DriveStep {
    /// The cycloid with its load case.
    pub(super) cycloid: CycloidOutcome,
    /// The chain.
    pub(super) dt: Drivetrain,
    /// Torque after each element at the motor's peak torque, up to the crank (N·m).
    pub(super) to_crank: Vec<StageTorque>,
    /// Torque at the crank (N·m, magnitude).
    pub(super) crank_torque: f64,
}

impl DriveStep {
    pub(super) fn new(study: &KneeStudy) -> Result<Self, Error> {
        let motor = study
            .motor
            .motor(study.driver.current_limit.map(crate::units::Current::si))?;
        let mut cs = CycloidStudy {
            disc: study.cycloid.disc.clone(),
            load: None,
            efficiency: study.cycloid.efficiency,
        };
        let first = cyc::run(&cs)?;
        let dt = drivetrain(study, &first)?;
        let to_crank = to_crank(&dt, motor.peak_torque())?;
        let cycloid_torque = to_crank
            .get(1)
            .and_then(|s| s.torque_out_n_m)
            .map_or(0.0, f64::abs);
        cs.load = Some(LoadSection {
            output_torque: Torque::from_si(cycloid_torque),
            discs: study.cycloid.discs,
            crank_angle: None,
            pin_material: study.cycloid.pin_material.clone(),
            disc_material: study.cycloid.disc_material.clone(),
        });
        let cycloid = cyc::run(&cs)?;
        let crank_torque = to_crank
            .last()
            .and_then(|s| s.torque_out_n_m)
            .map_or(0.0, f64::abs);
        Ok(Self {
            cycloid,
            dt,
            to_crank,
            crank_torque,
        })
    }
}

/// The largest |demand| (N·m) in the synthesis's stance window and over the whole cycle.
pub(super) fn demand_peaks(study: &KneeStudy, load: CycleLoad<'_>) -> (f64, f64) {
    let f = &study.fourbar;
    let stance = (f.stance[0].si(), f.stance[1].si());
    let CycleLoad { moment, mass, n } = load;
    let stance_demand = (0..n)
        .map(|k| k as f64 / n as f64)
        .filter(|p| *p >= stance.0 && *p < stance.1)
        .map(|p| moment.at_phase(p).abs() * mass)
        .fold(0.0, f64::max);
    let peak_demand = (0..n)
        .map(|k| moment.at_phase(k as f64 / n as f64).abs() * mass)
        .fold(0.0, f64::max);
    (stance_demand, peak_demand)
}

/// The synthesis's torque demand: the largest knee moment in the stance window (N·m), the
/// torque at the crank (N·m) and the body mass (kg).
pub(super) struct Demand {
    pub(super) stance: f64,
    pub(super) crank_torque: f64,
    pub(super) mass: f64,
}

/// The synthesis's settings from the study: the target, `[fourbar]`'s branch, knee map, crank
/// sense, transmission limit, stance window and Grashof requirement, the knee bearing's
/// efficiency, and the stance torque constraint `stance_demand`/`crank_torque` (N·m/N·m).
pub(super) fn synthesis_spec(
    study: &KneeStudy,
    target: &KneeTarget,
    stance_demand: f64,
    crank_torque: f64,
) -> SynthesisSpec {
    let f = &study.fourbar;
    SynthesisSpec {
        target: target.clone(),
        objective: f.objective,
        branch: f.branch,
        knee: KneeMap {
            link: f.knee_link,
            zero: f.knee_zero.si(),
            flexion: f.knee_flexion,
        },
        crank_direction: f.crank_direction,
        mu_min: f.mu_min.si(),
        stance: (f.stance[0].si(), f.stance[1].si()),
        required_torque_ratio: if crank_torque > 0.0 {
            stance_demand / crank_torque
        } else {
            0.0
        },
        efficiency: study.bearing.efficiency.si(),
        grashof: f.grashof,
    }
}

/// The geometry's evaluator for `spec`, its errors named by the study file's keys.
pub(super) fn evaluator(spec: &SynthesisSpec) -> Result<Evaluator, Error> {
    Evaluator::new(spec.clone()).map_err(|e| {
        at_key(
            e,
            &[
                ("stance", "fourbar.stance"),
                ("mu_min", "fourbar.mu_min"),
                ("efficiency", "bearing.efficiency"),
            ],
        )
    })
}

/// Step 3: the four-bar synthesis study on `target` with the stance torque constraint
/// `demand.stance`/`demand.crank_torque`, the knee bearing's efficiency and, for objective
/// `energy`, the drive as objective (`design_objective`).
pub(super) fn synthesis_step(
    study: &KneeStudy,
    target: &KneeTarget,
    demand: Demand,
    design_objective: Option<Arc<dyn DesignObjective>>,
    progress: &dyn Progress,
) -> Result<(SynthesisSpec, SynthesisOutcome), Error> {
    let Demand {
        stance: stance_demand,
        crank_torque,
        mass,
    } = demand;
    let f = &study.fourbar;
    let bounds = f.bounds.si();
    let pso = checked_optimizer(&bounds, &f.pso, "fourbar.")?;
    let spec = synthesis_spec(study, target, stance_demand, crank_torque);
    // Objective `energy` runs in two stages: the `rom` synthesis with `[fourbar.pso]`, then the
    // swarm over the drive (`[fourbar.drive_pso]`) started from its designs.
    let first = SynthesisSpec {
        objective: if spec.objective == Objective::Energy {
            Objective::Rom
        } else {
            spec.objective
        },
        ..spec.clone()
    };
    let mut setup = Setup {
        evaluator: evaluator(&first)?,
        design_objective: None,
        start: Vec::new(),
        bounds,
        knee_demand_nm: stance_demand,
        crank_torque_nm: crank_torque,
        body_mass_kg: mass,
        pso,
        repeats: f.pso.repeats,
        seed: f.pso.seed,
    };
    let so = synthesize::run(&setup, progress)?;
    let Some(drive) = design_objective else {
        return Ok((spec, so));
    };
    let second = f.drive_pso();
    setup.pso = checked_optimizer(&bounds, &second, "fourbar.drive_")?;
    setup.repeats = second.repeats;
    setup.seed = second.seed;
    setup.evaluator = evaluator(&spec)?;
    setup.design_objective = Some(drive);
    setup.start = so.runs.iter().map(|r| r.design()).collect();
    let mut so2 = synthesize::run(&setup, progress)?;
    so2.conventions = format!(
        "{}; the drive's swarm started from the best designs of the {} runs of the rom synthesis ({} feasible, {} evaluations each, best swing error {} deg)",
        so2.conventions,
        so.runs.len(),
        so.feasible_runs,
        so.evaluations_per_run,
        fmt_num(so.best_objective.unwrap_or(f64::NAN), 4)
    );
    Ok((spec, so2))
}

/// The torque after each element up to the linkage input, at motor torque `tau`.
fn to_crank(dt: &Drivetrain, tau: f64) -> Result<Vec<StageTorque>, Error> {
    let v = dt.has_linkage().then_some(1.0);
    let chain = dt.chain(tau, v)?;
    let n_before = dt
        .stages()
        .iter()
        .position(|s| s.ratio == StageRatio::PoseDependent)
        .unwrap_or(dt.stages().len());
    Ok(chain.into_iter().take(n_before + 1).collect())
}

/// What the drive must do over one gait cycle: the knee moment curve (N·m/kg) × body mass,
/// sampled at `n` equally spaced phases.
#[derive(Clone, Copy)]
pub(super) struct CycleLoad<'a> {
    pub(super) moment: &'a MomentCurve,
    pub(super) mass: f64,
    pub(super) n: usize,
}

/// The cycle samples of a knee linkage on the constant-speed crank schedule
/// θ1(p) = φ0 ± 2π·p, with the motor at `motor_speed` (rad/s), and the knee angle (deg) at each.
fn cycle_samples(
    kl: &KneeLinkage,
    phase0: f64,
    dir: CrankDirection,
    load: CycleLoad<'_>,
    motor_speed: f64,
) -> (Vec<CycleSample>, Vec<Option<f64>>) {
    let CycleLoad { moment, mass, n } = load;
    let mut knee = Vec::with_capacity(n);
    let samples = (0..n)
        .map(|k| {
            let p = k as f64 / n as f64;
            let theta1 = phase0 + dir.sign() * TAU * p;
            let st = kl.state(theta1);
            knee.push(st.map(|s| s.knee_angle.to_degrees()));
            let pose = match st {
                None => SamplePose::Unavailable {
                    reason: "the linkage does not assemble".into(),
                },
                Some(s) => match s.velocity_ratio {
                    None => SamplePose::Unavailable {
                        reason: "input dead point".into(),
                    },
                    Some(v) => SamplePose::Linkage { velocity_ratio: v },
                },
            };
            CycleSample {
                phase: p,
                joint_torque_n_m: moment.at_phase(p) * mass,
                motor_speed_rad_s: motor_speed,
                pose,
            }
        })
        .collect();
    (samples, knee)
}

/// The knee's capability over a crank turn: at 360 crank angles, the largest knee torque at
/// rest and the knee speed at the motor's no-load speed.
fn rom_points(kl: &KneeLinkage, dt: &Drivetrain) -> Result<Vec<RomPoint>, Error> {
    let mut out = Vec::new();
    for k in 0..360 {
        let theta1 = -PI + TAU * (k as f64 + 0.5) / 360.0;
        let Some(s) = kl.state(theta1) else { continue };
        let Some(v) = s.velocity_ratio else { continue };
        out.push(RomPoint {
            crank_deg: theta1.to_degrees(),
            knee_deg: s.knee_angle.to_degrees(),
            peak_knee_torque_n_m: dt.peak_joint_torque(Some(v))?,
            no_load_knee_speed_rad_s: dt.no_load_joint_speed(Some(v))?,
            mu_deg: s.mu.to_degrees(),
        });
    }
    Ok(out)
}

/// A design record's knee linkage under the study's conventions.
pub(super) fn knee_linkage(d: &DesignRecord, spec: &SynthesisSpec) -> Result<KneeLinkage, Error> {
    let l = &d.linkage;
    let fb = FourBar::new(
        l.r1_mm * 1e-3,
        l.r2_mm * 1e-3,
        l.r3_mm * 1e-3,
        l.rb_mm * 1e-3,
        l.theta0_rad,
    )?;
    Ok(KneeLinkage::new(fb, spec.branch, spec.knee)?.with_mu_min(spec.mu_min)?)
}

/// What every design is evaluated against: the study, the synthesis conventions, the demand
/// and the target.
struct DesignContext<'a> {
    study: &'a KneeStudy,
    spec: &'a SynthesisSpec,
    load: CycleLoad<'a>,
    target: &'a KneeTarget,
    cycle_time: f64,
}

/// The cycle samples of the demand check with the crank on its schedule: motor speed and
/// velocity ratio from the drive's grid at the gait samples.
fn scheduled_samples(
    grid: &crate::mechanism::drivetrain::DriveCycle,
    load: CycleLoad<'_>,
) -> Vec<CycleSample> {
    let CycleLoad { moment, mass, n } = load;
    (0..n)
        .map(|k| {
            let j = k * grid.substeps;
            let p = k as f64 / n as f64;
            CycleSample {
                phase: p,
                joint_torque_n_m: moment.at_phase(p) * mass,
                motor_speed_rad_s: grid.motor_speed_rad_s[j],
                pose: SamplePose::Linkage {
                    velocity_ratio: grid.velocity_ratio[j],
                },
            }
        })
        .collect()
}

/// Design `d` with drive `dt` and motor `motor`: its drive along the gait (schedule by
/// inversion, envelope, heat, energy), demand against capability at the gait samples, the
/// capability over a crank turn and the verdict on everything (with a disc that is
/// `disc_valid`). Without a schedule the demand check falls back on the constant-speed crank
/// at `motor_speed` (rad/s).
fn check_design(
    ctx: &DesignContext<'_>,
    disc_valid: bool,
    d: &DesignRecord,
    dt: &Drivetrain,
    motor: &MotorSpec,
    motor_speed: f64,
) -> Result<(DesignCheck, DriveReport, KneeLinkage), Error> {
    let kl = knee_linkage(d, ctx.spec)?;
    let load = ctx.load;
    let mut dr = drive::evaluate(&DriveInputs {
        dt,
        kl: &kl,
        target: ctx.target,
        cycle_time: ctx.cycle_time,
        moment: load.moment,
        mass: load.mass,
        motor,
        drive: &ctx.study.drive,
        driver: &ctx.study.driver,
        samples: load.n,
        phases: &PERRY_PHASES,
    })?;
    let (samples, knee_deg) = match &dr.grid {
        Some(g) => (
            scheduled_samples(g, load),
            dr.cycle.iter().map(|r| Some(r.knee_deg)).collect(),
        ),
        None => cycle_samples(
            &kl,
            d.phase0_rad,
            ctx.spec.crank_direction,
            load,
            motor_speed,
        ),
    };
    let check = check::check(dt, &samples, &PERRY_PHASES)?;
    let verdict = drive::design_verdict(disc_valid, d, &dr);
    dr.verdict = verdict.clone();
    Ok((
        DesignCheck {
            design: d.clone(),
            knee_deg,
            rom: rom_points(&kl, dt)?,
            verdict,
            check,
        },
        dr,
        kl,
    ))
}

/// The chain of the study: motor, cycloid (ratio and efficiency of the disc), belt, four-bar,
/// knee bearing.
fn drivetrain(study: &KneeStudy, cycloid: &CycloidOutcome) -> Result<Drivetrain, Error> {
    let belt_eff = study
        .belt
        .efficiency
        .map(|e| Efficiency::new(e.si(), "study file [belt] efficiency"));
    Ok(Drivetrain::new(
        study
            .motor
            .motor(study.driver.current_limit.map(crate::units::Current::si))?,
        vec![
            Stage::reducer(
                "cycloid",
                cycloid.disc.ratio,
                Efficiency::new(
                    cycloid.efficiency.efficiency,
                    format!(
                        "cycloid efficiency model: {}",
                        cycloid.efficiency.description
                    ),
                ),
            ),
            Stage::belt("timing belt", study.belt.ratio, belt_eff),
            Stage::linkage(
                "four-bar",
                Efficiency::assumed_lossless("linkage losses are counted in the knee bearing"),
            ),
            Stage::joint(
                "knee bearing",
                Efficiency::new(
                    study.bearing.efficiency.si(),
                    "study file [bearing] efficiency",
                ),
            ),
        ],
    )?)
}

/// Table 4 and Table 5 with the paper's chain, under the study's gait and demand.
fn paper_design(
    ctx: &DesignContext<'_>,
    table5: &DesignRecord,
    crank_speed: f64,
) -> Result<PaperDesign, Error> {
    let (spec, load) = (ctx.spec, ctx.load);
    let internal = |e: Error| Error::Internal(format!("the paper's design: {e}"));
    let src = StudySource::builtin("cycloid", cyc::DEFAULT_STUDY);
    let t4 = cyc::run(&cyc::load(&src).map_err(internal)?).map_err(internal)?;
    let dt = Drivetrain::al_kouzbary_2022();
    let motor_speed = dt.fixed_ratio() * crank_speed;
    let outrunner = by_name(PAPER_MOTOR).map_err(|e| internal(e.into()))?;
    let (check, drive, kl) = check_design(
        ctx,
        t4.validation.valid,
        table5,
        &dt,
        &outrunner,
        motor_speed,
    )?;
    let CycleLoad { mass, n, .. } = load;
    let torques = rows::paper_knee_torques()?;
    let fb = kl.fourbar;
    let reach = reachable_stance_pose(&fb);
    let stance_theta2 = reach.map(|p| p.theta2.to_degrees());
    let reachable = stance_theta2.is_some_and(|t| t.abs() < 1e-6);
    let (mu_lo, mu_hi) = kl.mu_range();
    // Along the crank's schedule when there is one, else the constant-speed crank.
    let crank: Vec<f64> = if drive.cycle.is_empty() {
        (0..n)
            .map(|k| table5.phase0_rad + spec.crank_direction.sign() * TAU * k as f64 / n as f64)
            .collect()
    } else {
        drive.cycle.iter().map(|r| r.crank_rad).collect()
    };
    let low = crank
        .iter()
        .filter(|&&t| kl.state(t).is_some_and(|s| s.low_transmission))
        .count() as f64
        / crank.len().max(1) as f64
        * 100.0;
    let v = &t4.validation;
    let mut failures = Vec::new();
    if !v.valid {
        failures.push(format!(
            "Table 4's cycloid is not a valid disc: {} (K1 = {}, ρ_min = {} mm against ε = {} mm)",
            v.findings
                .iter()
                .filter(|f| f.severity == Severity::Error)
                .map(|f| f.code)
                .collect::<Vec<_>>()
                .join(", "),
            fmt_num(v.k1, 4),
            fmt_num(v.rho_min_mm, 3),
            fmt_num(t4.disc.pin_radius_mm, 4),
        ));
    }
    if !reachable {
        failures.push(format!(
            "Eq 19's stance pose θ2 = 0, θ3 = −90° does not close Table 5's loop: at θ3 = −90° the coupler is at θ2 = {}° (ERRATA.md item 9)",
            stance_theta2.map_or("—".into(), |t| fmt_num(t, 4))
        ));
    }
    let mu_limit = spec.mu_min.to_degrees();
    let worst_mu = mu_lo.to_degrees().min(180.0 - mu_hi.to_degrees());
    if worst_mu < mu_limit {
        failures.push(format!(
            "transmission angle {}°–{}° falls below the {}° limit over {} % of the gait cycle",
            fmt_num(mu_lo.to_degrees(), 4),
            fmt_num(mu_hi.to_degrees(), 4),
            fmt_num(mu_limit, 3),
            fmt_num(low, 3),
        ));
    }
    failures.push(format!(
        "Eq 19 gives {} N·m at the knee; the virtual-work ratio at the reachable stance pose gives {} N·m (ERRATA.md item 8)",
        fmt_num(torques.eq19, 5),
        fmt_num(torques.virtual_work, 5)
    ));
    if check.check.verdict != Verdict::Walks {
        failures.push(format!(
            "over the gait cycle at {} kg the paper's chain and Table 5 (crank on its schedule): {}",
            fmt_num(mass, 4),
            check.check.verdict
        ));
    }
    failures.push(format!("with the paper's motor: {}", check.verdict.summary));
    Ok(PaperDesign {
        cycloid: t4.validation.clone(),
        check,
        stance_pose_reachable: reachable,
        stance_theta2_deg: stance_theta2,
        mu_range_deg: (mu_lo.to_degrees(), mu_hi.to_degrees()),
        low_transmission_pct: low,
        eq19_knee_torque_n_m: torques.eq19,
        virtual_work_knee_torque_n_m: torques.virtual_work,
        failures,
        drive,
    })
}
