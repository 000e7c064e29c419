//! The leg energy study (seed 001 end to end): DC motors under discrete PID along a gait cycle,
//! electrical energy per cycle, the infill choice that minimises it, and battery life
//! (Sections 5–8, Eqs 25–27, Tables 3–7: seed001.eq25, seed001.eq26, seed001.eq27,
//! seed001.table3, seed001.table4, seed001.table5, seed001.table6, seed001.table7).
//!
//! Data flow: study file → [`load`] (units to SI, unknown keys rejected) → [`LegStudy::prepare`]
//! (chain model, trajectory, drives, infill tables; files the study names are passed in as text)
//! → [`LegCase`] → [`LegCase::simulate`] (one design, either mode, [`LegSimulation`]) or
//! [`LegCase::optimize`] (exhaustive oracle, PSO repeats, Tables 6–7, [`LegOptimization`]) or
//! [`LegCase::pareto`] (NSGA-II front of energy, deflection, mass;
//! [`crate::study::pareto::front::ParetoStudyOutcome`]) →
//! tables, JSON, and an [`crate::report::OutputSet`] with plots and `report.html`.
//!
//! ## How a design becomes a model
//! A design is an infill density `A` for link 1, an infill density `B` for links 2–3 and a
//! print pattern `p`. The mass table (Table 3) gives `m1 = m1(A, p)` and `m2 = m3 = m3(B, p)`
//! (the paper's "m2 = m3", which the reference implementation follows); each link of the chain
//! model has its mass **and inertia tensor scaled** by `m_i / m_i,model`, its centre of mass
//! unchanged (a denser print of the same shape). The stiffness table (Table 4) gives the joint
//! stiffness `k1 = k_θ1(A)`, `k2 = k_θ2(B)`, `k3 = k_θ3(B)`.
//!
//! ## Constraints of the optimisation (Section 6)
//! * `|τ_j(t)| ≤ τ_max,j` along the cycle for the rigid-body joint torque of the design along the
//!   desired trajectory (what the load-disturbance mode applies; Table 2 / Section 6:
//!   7.5, 7.5, 5.4 N·m);
//! * the desired trajectory within the chain's joint limits (position, velocity, acceleration;
//!   design-independent);
//! * `‖δχ(t)‖∞ ≤ 1 mm` along the cycle for `δχ = J K⁻¹ Jᵀ F` (Eqs 17–21) with `F` in the chain's
//!   base frame as given (Section 7's `F = [117.68, 117.68, 1176.8] N`: the body weight of a
//!   120 kg user along `z0`, 10 % of it along `x0` and `y0`; for `prosthesis3`, whose gravity acts
//!   along `+x0`, the printed "z" is the knee axis, a contradiction ERRATA.md records);
//! * the simulation does not diverge.
//!
//! These are the constraints of `--space paper`; the default drive space adds a gear ratio and
//! a motor per joint with per-joint motor constraints (see [`DriveProblem`]).
//!
//! Energy rises with every link mass, so the optimum is the lightest feasible design; the study
//! reports which constraint, if any, excludes the lighter ones (ERRATA.md: the paper's 60 %
//! optimum needs a constraint it does not show).
//!
//! ## Files
//! * `spec.rs`: the study file ([`LegStudy`] and its tables), [`load`], [`DEFAULT_STUDY`];
//! * `prepare.rs`: [`LegStudy::prepare`], the study file → [`LegCase`] as named steps;
//! * `case.rs`: [`LegCase`], [`Design`], [`InfillPair`], [`LegCase::simulate`];
//! * `simulation.rs`: [`LegSimulation`], what `leg simulate` returns;
//! * `problem.rs`: the paper's design problem [`LegProblem`] and its [`CONSTRAINTS`];
//! * `drive.rs`: the drive design space [`DriveProblem`] (infills, a gear ratio and a motor per
//!   joint), its constraints, and the exact per-joint oracle [`DriveProblem::oracle`];
//! * `drive_optimization.rs`: [`LegCase::optimize_drive`] and [`DriveOptimization`];
//! * `optimization.rs`: [`LegCase::optimize`] and [`LegOptimization`];
//! * `pareto.rs`: [`LegCase::pareto`], the front of energy, deflection and mass over the paper
//!   space by NSGA-II ([`LegParetoProblem`], `[pareto]` checked by [`ParetoSpec::check`]);
//! * `report.rs`: tables, figures, `report.html`;
//! * `sto.rs`: [`LegSimulation::add_sto`], the trace as OpenSim storage files;
//! * `tune.rs`: [`LegCase::tune`], PID gains for the simulated plant ([`TuneSpec`],
//!   [`TuneOutcome`]);
//! * `rows.rs`: the `limbkit reproduce` rows ([`rows()`]).

mod case;
mod drive;
mod drive_optimization;
mod optimization;
mod pareto;
mod prepare;
mod problem;
mod report;
pub mod rows;
mod simulation;
mod spec;
mod sto;
mod tune;

pub use case::{Design, DriveMotor, InfillPair, LegCase};
pub use drive::{
    DirectDrive, DriveOracle, DriveProblem, JOINT_CONSTRAINTS, JointFigures, PAIR_CONSTRAINTS,
    candidate_drive,
};
pub use drive_optimization::{DriveDesignOut, DriveJointOut, DriveOptimization, DriveRun};
pub use optimization::{
    DesignPoint, ExhaustiveSummary, LegOptimization, OptimizationDetails, PsoRun, PsoSummary,
    Table6Row, Table7Row,
};
pub use pareto::{CheckedPareto, LegObjective, LegParetoProblem, pareto_outputs};
pub use problem::{CONSTRAINTS, DesignValues, Figures, LegProblem};
pub use rows::rows;
pub use simulation::{ActuatorOut, BatteryOut, DesignOut, LegSimulation};
pub use simulation::{BALANCE_TOLERANCE, BatteryDesign};
pub use spec::{
    ControllerSpec, DEFAULT_MOTORS, DEFAULT_RATIOS, DEFAULT_STUDY, DesignSpace, DesignSpec,
    Evaluation, GainSpec, GearboxSpec, LegBatterySpec, LegStudy, MaterialsSpec, MotorSpec,
    OptimizeSpec, ParetoSpec, SimulationSpec, TrajectorySpec, load,
};
pub use tune::{
    GainFigures, RADIUS_LIMIT, SATURATION_LIMIT, SEARCH_DECADES, TUNE_CONSTRAINTS, TuneOutcome,
    TuneSpec, gains_fragment,
};
