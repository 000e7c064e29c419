//! Closed-loop simulation of DC-motor joint drives under discrete PID control over one gait
//! cycle, in two modes, with the electrical energy of every actuator (seed 001, Sections 5–7,
//! Figs 5–7, Eqs 25–27: seed001.fig5, seed001.fig6, seed001.fig7, seed001.eq25, seed001.eq26,
//! seed001.eq27).
//!
//! ## Modes
//! **Load disturbance** ([`Mode::LoadDisturbance`], the paper's Simulink scheme, Fig. 5): the
//! joint torques of the rigid-body model along the *desired* trajectory,
//! `τ_load(t) = RNEA(θ_d, θ̇_d, θ̈_d)` (links only, masses as designed), act on each motor as a
//! known disturbance. Each joint `j` is then an independent linear motor
//!
//! ```text
//! La di/dt   = v − Ra i − Kb ω_m
//! Jm dω_m/dt = Km i − τ_load,j(t) / (gb η)
//! dθ_m/dt    = ω_m,          θ_j = θ_m / gb
//! ```
//!
//! started at rest on the trajectory: `θ_m(0) = gb θ_d(0)`, `ω_m(0) = 0`, `i(0) = 0`.
//!
//! **Coupled** ([`Mode::Coupled`], physically complete): the motors drive the links, which move
//! as the rigid-body model says, and the link inertia, Coriolis and gravity torques follow the
//! *actual* motion:
//!
//! ```text
//! La di_j/dt = v_j − Ra i_j − Kb gb q̇_j
//! (M(q) + diag(gb² Jm)) q̈ + C(q, q̇) q̇ + G(q) = gb η Km i
//! ```
//!
//! started at `q(0) = θ_d(0)`, `q̇(0) = 0`, `i(0) = 0`. Joint 1 of the prosthesis carries a link
//! inertia ~260× the reflected rotor inertia, so gains tuned for the load-disturbance loop
//! (where the plant is the rotor alone) do not control this one; give per-joint gains (the leg
//! study scales each joint's gains by a factor, 0.5 by default, times the ratio of
//! `M_jj + gb² Jm` to `gb² Jm`, which keeps each joint's closed loop close to the
//! load-disturbance one; the agreement of the two modes' cycle energies is tested).
//!
//! ## Discretisation
//! The controller ([`super::pid`]) runs every `Ts` and its voltage is held over the period
//! (zero-order hold). Between samples the ODEs are integrated by the classic fourth-order
//! Runge–Kutta method with `m` equal substeps `h = Ts/m` (default 10); the load (or the chain's
//! dynamics) is evaluated at the RK4 stage times `t`, `t + h/2`, `t + h`. In load-disturbance
//! mode one RK4 substep of the linear motor ODE is exactly a fixed linear map,
//! `x' = Φ x + γ_v v + γ_0 τ(t) + γ_½ τ(t + h/2) + γ_1 τ(t + h)` ([`Rk4Map`]), which the engine
//! applies instead of four derivative evaluations (same result up to round-off).
//! Energies are trapezoid sums on the substep grid ([`super::power`]); the energy audit
//! ([`EnergyAudit`], limbkit.energy.audit) integrates every term of the balance on its own by
//! the RK4 quadrature of the stage states.
//!
//! ## Outcomes
//! A run ends [`SimStatus::Ok`], [`SimStatus::PoorTracking`] (the largest tracking error
//! exceeds the tolerance, 5e-3 rad by default, the level of the paper's Fig. 8) or
//! [`SimStatus::Diverged`]: a state became non-finite, the tracking error passed the divergence
//! limit (1 rad by default) or the mass matrix became singular, and the run stopped there; or,
//! in the precomputed load-disturbance model ([`super::disturbance`]), a joint's unclamped
//! PID–motor loop is unstable ([`loop_spectral_radius`] > 1), which the voltage clamp may
//! turn into a bounded oscillation but never into tracking. The per-actuator figures then
//! cover the simulated part only and the cycle totals are `None`. No output is ever NaN.
//! The plain reference [`simulate_reference`] has no stability check: it is the literal
//! scheme, for tests.
//!
//! ## Files
//! * `settings.rs`: [`DriveSpec`], [`Mode`], [`Feedforward`], [`SimSettings`], [`Grid`];
//! * `rk4.rs`: the motor ODE's RK4 substep and [`Rk4Map`], [`loop_spectral_radius`];
//! * `outcome.rs`: [`SimOutcome`], [`SimStatus`], [`Divergence`], [`ActuatorResult`], [`Trace`];
//! * `audit.rs`: [`EnergyAudit`], each energy term on its own;
//! * `joint.rs`: the stepped single-joint load-disturbance engine the precomputed model runs;
//! * `reference.rs`: [`simulate_reference`];
//! * `coupled.rs`: [`simulate_coupled`].

mod audit;
mod coupled;
mod joint;
mod outcome;
mod reference;
mod rk4;
mod settings;

pub use audit::EnergyAudit;
pub use coupled::simulate_coupled;
pub(crate) use joint::{JointReference, JointRun, JointTrace, feedforward_ld, run_joint};
pub use outcome::{ActuatorResult, Divergence, SimOutcome, SimStatus, Trace};
pub use reference::simulate_reference;
pub use rk4::{Rk4Map, STABLE_RADIUS, loop_spectral_radius};
pub(crate) use settings::check_drives;
pub use settings::{DriveSpec, Feedforward, Grid, Mode, SimSettings};
