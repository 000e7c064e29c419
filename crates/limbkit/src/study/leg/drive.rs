//! The drive design space of the leg study: the two infill levels (seed001.table3,
//! seed001.table4), and per joint a gear ratio and a motor, with the energy per cycle
//! (seed001.eq27) as the objective and constraints per joint (peak torque, voltage on the
//! torque–speed line, RMS current, tracking, completion) and per design (trajectory within the
//! joint limits, deflection seed001.eq21).
//!
//! ## Constraints of one joint `j` under ratio `N`, efficiency `η` and a motor
//! (`Jm, Ra, Kt, Ke, Va`, peak torque `τ_pk`, continuous torque `τ_c`), over the control
//! instants `t_k` with the rigid-body joint torque `τ_j(t_k)` of the design along the desired
//! trajectory `θ_d`:
//! * **peak torque**: `τ_m,k = τ_j(t_k)/(N η) + Jm N θ̈_d(t_k) + τ_f sign(θ̇_d(t_k))` (the
//!   motor torque the joint load, the rotor's own acceleration and the motor's friction
//!   `τ_f = Kt I0` need), `max_k |τ_m,k| ≤ τ_pk`; without the rotor and friction terms this is
//!   `|τ_j| ≤ τ_pk N η` (limbkit.leg.drive_torque);
//! * **voltage / speed**: the steady-state voltage that torque and speed need,
//!   `v_k = Ra τ_m,k / Kt + Ke N θ̇_d(t_k)`, `max_k |v_k| ≤ Va`: the torque–speed line at the
//!   sample's torque, `N |θ̇_d| ≤ (Va − Ra τ_m/Kt)/Ke` when motoring (inductance neglected;
//!   limbkit.leg.drive_voltage);
//! * **RMS current**: `I_rms = √(E_R / (Ra T))` from the simulated resistive energy `E_R` over
//!   the cycle `T`, `I_rms ≤ τ_c / Kt` (limbkit.leg.drive_rms_current);
//! * **tracking**: the simulated largest tracking error within `tracking_tolerance`;
//! * **completes**: the loop is stable and the simulation does not diverge.
//!
//! ## Gains across drives
//! The study's gains are per joint radian for its own motor and ratio `N0`. In the
//! load-disturbance mode the loop's plant is the motor alone (the link load is a disturbance),
//! so a candidate drive gets the gains `K · (N/N0) · (Jm Ra/Kt) / (Jm0 Ra0/Kt0)`: the same gains
//! per motor radian, scaled by the motor's `Jm Ra/Kt`, which keeps the closed-loop
//! polynomial `La Jm s⁴ + Ra Jm s³ + Kt (Ke + Kd') s² + Kt Kp' s + Kt Ki'` (divided by `Ra Jm`)
//! the same apart from the motor's own electrical pole `Ra/La` and back-EMF damping
//! `Kt Ke/(Ra Jm)` (limbkit.leg.drive_gains). Stability and tracking are then checked, not
//! assumed.
//!
//! ## Why the oracle is exact and cheap
//! In the load-disturbance mode each joint is simulated alone given the link masses, which
//! depend only on the infills; so a design's energy is the sum of its joints' energies and its
//! constraints are per joint or per infill pair. [`DriveProblem::new`] evaluates every
//! (joint, masses, ratio, motor) once (a joint only loaded by links 2–3 once per links 2–3
//! infill), and [`DriveProblem::oracle`] takes per infill pair each joint's best feasible
//! option: the minimum of the full Cartesian product, because floating-point addition is
//! monotone (limbkit.leg.drive_oracle). The PSO's objective reads the same table.

use rayon::prelude::*;
use serde::Serialize;

use super::case::{DriveMotor, LegCase};
use super::problem::{deflection_basis, max_deflection, shared_levels, trajectory_excess};
use crate::actuator::{DriveSpec, Gearbox, JointDrive, LoadDisturbanceModel};
use crate::error::InvalidInput;
use crate::optimize::Problem;
use crate::optimize::space::{Point, Space, Variable};
use crate::study::error::Error;

/// Names of the constraints of each joint, in order.
pub const JOINT_CONSTRAINTS: [&str; 5] = [
    "peak torque",
    "voltage (torque-speed line)",
    "RMS current",
    "tracking",
    "simulation completes",
];

/// Names of the constraints of a design's infill pair, in order (before the joints').
pub const PAIR_CONSTRAINTS: [&str; 2] = ["trajectory within joint limits", "deflection"];

/// Joints of the drive space.
const NJ: usize = 3;

/// One joint's figures under one option (ratio, motor) for one design's masses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointFigures {
    /// Energy per cycle (J); infinite if the run diverged.
    pub energy_j: f64,
    /// Largest motor torque the load and the rotor's acceleration need (N·m at the shaft).
    pub peak_motor_torque_nm: f64,
    /// Largest steady-state voltage that torque and speed need (V).
    pub peak_voltage_v: f64,
    /// RMS current over the cycle (A).
    pub rms_current_a: f64,
    /// Largest tracking error (rad; the superposition bound when below the tolerance).
    pub max_tracking_error_rad: f64,
    /// The stepped engine was needed (the voltage limit was reached).
    pub stepped: bool,
    /// The loop is unstable or the run diverged.
    pub diverged: bool,
    /// The joint was simulated (not when its torque or voltage bound fails and the voltage
    /// clamp would act; then its energy is infinite and its other constraints 0).
    pub simulated: bool,
    /// Constraint values `g ≤ 0` of [`JOINT_CONSTRAINTS`]: `value/limit − 1`, completion 0/1.
    pub g: [f64; 5],
}

impl JointFigures {
    /// Every constraint of the joint satisfied and the energy finite.
    pub fn feasible(&self) -> bool {
        self.energy_j.is_finite() && self.g.iter().all(|g| *g <= 0.0)
    }
}

/// The exhaustive optimum of the drive space ([`DriveProblem::oracle`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveOracle {
    /// The optimum, decoded (level indices: infill 1, infill 2, then ratio and motor per
    /// joint); `None` if no design is feasible.
    pub best_x: Option<Vec<f64>>,
    /// Its energy per cycle (J).
    pub best_energy_j: Option<f64>,
    /// Feasible designs of the full Cartesian product.
    pub feasible_designs: u64,
    /// Designs of the full Cartesian product.
    pub designs: u64,
}

/// The drive design problem (module documentation).
pub struct DriveProblem<'a> {
    case: &'a LegCase,
    model: &'a LoadDisturbanceModel,
    space: Space,
    infills: Vec<f64>,
    rows: Vec<usize>,
    pattern: usize,
    ratios: Vec<f64>,
    motors: &'a [DriveMotor],
    /// Per joint and option `o = ratio · motors + motor`.
    drives: Vec<JointDrive>,
    /// Whether joint j's load depends on link 1 / on links 2–3.
    uses: [[bool; 2]; NJ],
    /// Per infill pair `la · n + lb`: trajectory and deflection constraint values.
    pair_g: Vec<[f64; 2]>,
    /// Per infill pair: largest deflection (m).
    deflection_m: Vec<f64>,
    /// Per joint: figures indexed `((ia · nb) + ib) · options + o`.
    table: Vec<Vec<JointFigures>>,
    tracking_tol: f64,
}

impl std::fmt::Debug for DriveProblem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DriveProblem")
            .field("infills", &self.infills)
            .field("ratios", &self.ratios)
            .finish_non_exhaustive()
    }
}

/// The drive of joint `j` with `ratio` and `motor`: the study's gearbox efficiency and joint
/// gains scaled by `(N/N0) (Jm Ra/Kt)/(Jm0 Ra0/Kt0)` (module documentation).
pub fn candidate_drive(case: &LegCase, j: usize, ratio: f64, motor: &DriveMotor) -> DriveSpec {
    let base = &case.drives[j];
    let plant = |m: &crate::actuator::DcMotor| {
        m.rotor_inertia_kg_m2 * m.resistance_ohm / m.torque_constant_n_m_per_a
    };
    let factor = ratio / base.gearbox.ratio * plant(&motor.motor) / plant(&base.motor);
    DriveSpec {
        motor: motor.motor,
        gearbox: Gearbox {
            ratio,
            efficiency: base.gearbox.efficiency,
        },
        gains: base.gains.scaled(factor),
    }
}

impl<'a> DriveProblem<'a> {
    /// The problem of `case` on its load-disturbance `model` (built with the study's drives;
    /// only its trajectory and link-torque basis are used): every joint drive, and every
    /// joint's figures for every masses and option, in parallel (each a pure function, kept
    /// in order, so the table does not depend on the thread count).
    ///
    /// # Errors
    /// [`Error::Invalid`] for more than one pattern or a chain without three joints;
    /// [`Error::Actuator`] for an invalid candidate drive; as [`super::LegProblem::new`].
    pub fn new(case: &'a LegCase, model: &'a LoadDisturbanceModel) -> Result<Self, Error> {
        let o = &case.optimize;
        if case.chain.dof() != NJ {
            return Err(InvalidInput::new(
                "model",
                case.chain.dof(),
                "the drive space needs a three-joint chain (use --space paper)",
            )
            .into());
        }
        if o.patterns.len() != 1 {
            return Err(InvalidInput::new(
                "optimize.patterns",
                o.patterns.join(", "),
                "the drive space takes one pattern (use --space paper to choose patterns)",
            )
            .into());
        }
        let pattern = case.masses.pattern_index(&o.patterns[0])?;
        let motors: &'a [DriveMotor] = case.drive_motors.as_ref().map_err(|e| e.clone())?;
        let (infills, rows, k) = shared_levels(case)?;
        let labels: Vec<String> = infills.iter().map(|i| format!("{i} %")).collect();
        let ratio_labels: Vec<String> = o.ratios.iter().map(|r| format!("{r}:1")).collect();
        let motor_labels: Vec<String> = motors.iter().map(|m| m.name.clone()).collect();
        let mut vars = vec![
            Variable::levels("link 1 infill", labels.clone())?,
            Variable::levels("links 2-3 infill", labels)?,
        ];
        for j in 1..=NJ {
            vars.push(Variable::levels(
                format!("joint {j} ratio"),
                ratio_labels.clone(),
            )?);
            vars.push(Variable::levels(
                format!("joint {j} motor"),
                motor_labels.clone(),
            )?);
        }
        let space = Space::new(vars)?;
        let nm = motors.len();
        let nopt = o.ratios.len() * nm;
        let drives = (0..NJ * nopt)
            .into_par_iter()
            .map(|idx| {
                let (j, opt) = (idx / nopt, idx % nopt);
                let d = candidate_drive(case, j, o.ratios[opt / nm], &motors[opt % nm]);
                model.joint_drive(j, &d, motors[opt % nm].friction_torque_n_m)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let grid = model.grid();
        let u = deflection_basis(case, grid)?;
        let excess = trajectory_excess(case, grid)?;
        let nl = infills.len();
        let mut pair_g = Vec::with_capacity(nl * nl);
        let mut deflection_m = Vec::with_capacity(nl * nl);
        let dlim = o.deflection_limit.si();
        for la in 0..nl {
            for lb in 0..nl {
                let d = max_deflection(&u, &[k[la][0], k[lb][1], k[lb][2]]);
                deflection_m.push(d);
                pair_g.push([excess, d / dlim - 1.0]);
            }
        }
        let mut uses = [[false; 2]; NJ];
        for (j, u) in uses.iter_mut().enumerate() {
            u[0] = model.link_loads_joint(0, j);
            u[1] = model.link_loads_joint(1, j) || model.link_loads_joint(2, j);
        }
        let mut p = Self {
            case,
            model,
            space,
            infills,
            rows,
            pattern,
            ratios: o.ratios.clone(),
            motors,
            drives,
            uses,
            pair_g,
            deflection_m,
            table: Vec::new(),
            tracking_tol: case.settings.tracking_tolerance_rad,
        };
        p.table = (0..NJ)
            .map(|j| p.joint_table(j))
            .collect::<Result<_, _>>()?;
        Ok(p)
    }

    /// Level counts of the masses that load joint `j` (link 1 infill, links 2–3 infill).
    fn mass_levels(&self, j: usize) -> (usize, usize) {
        let nl = self.infills.len();
        (
            if self.uses[j][0] { nl } else { 1 },
            if self.uses[j][1] { nl } else { 1 },
        )
    }

    /// Joint `j`'s figures for every masses and option, in table order (the load series of
    /// each masses computed once for all options).
    fn joint_table(&self, j: usize) -> Result<Vec<JointFigures>, Error> {
        let (na, nb) = self.mass_levels(j);
        let nopt = self.options();
        let per_mass: Vec<Vec<JointFigures>> = (0..na * nb)
            .into_par_iter()
            .map(|m| {
                let (la, lb) = (m / nb, m % nb);
                let tau = self.load_series(j, la, lb);
                (0..nopt)
                    .map(|o| self.figures_with(j, la, lb, o, &tau))
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<_, _>>()?;
        Ok(per_mass.concat())
    }

    /// Joint `j`'s rigid-body load at every control instant for infill levels `la`, `lb`
    /// (N·m).
    fn load_series(&self, j: usize, la: usize, lb: usize) -> Vec<f64> {
        let scale = self.case.scale_of(&self.masses(la, lb));
        (0..=self.model.grid().steps)
            .map(|k| self.model.load_at_control(j, &scale, k))
            .collect()
    }

    /// Options per joint (ratios × motors).
    pub fn options(&self) -> usize {
        self.ratios.len() * self.motors.len()
    }

    /// The gear ratios offered.
    pub fn ratios(&self) -> &[f64] {
        &self.ratios
    }

    /// The motors offered.
    pub fn motors(&self) -> &[DriveMotor] {
        self.motors
    }

    /// The infill levels (%).
    pub fn infills(&self) -> &[f64] {
        &self.infills
    }

    /// Link masses `m1, m2 = m3` of infill levels `la`, `lb` (kg).
    pub fn masses(&self, la: usize, lb: usize) -> [f64; 3] {
        let rows = self.case.masses.rows();
        let (ra, rb) = (&rows[self.rows[la]], &rows[self.rows[lb]]);
        [
            ra.m1_kg[self.pattern],
            rb.m3_kg[self.pattern],
            rb.m3_kg[self.pattern],
        ]
    }

    /// The drive of joint `j` under option `o`.
    pub fn drive(&self, j: usize, o: usize) -> &DriveSpec {
        self.drives[j * self.options() + o].drive()
    }

    /// Joint `j`'s figures under option `o` (ratio `o / motors`, motor `o % motors`) for the
    /// design with infill levels `la`, `lb`, computed from the model (no table): the energy
    /// and resistive loss of [`LoadDisturbanceModel::evaluate_joint`], the per-sample torque
    /// and voltage bounds, the RMS current (module documentation).
    ///
    /// # Errors
    /// [`Error::Actuator`] only for an internal mismatch.
    pub fn joint_figures(
        &self,
        j: usize,
        la: usize,
        lb: usize,
        o: usize,
    ) -> Result<JointFigures, Error> {
        self.figures_with(j, la, lb, o, &self.load_series(j, la, lb))
    }

    /// [`DriveProblem::joint_figures`] with the load series `tau` of the masses given.
    fn figures_with(
        &self,
        j: usize,
        la: usize,
        lb: usize,
        o: usize,
        tau: &[f64],
    ) -> Result<JointFigures, Error> {
        let scale = self.case.scale_of(&self.masses(la, lb));
        let jd = &self.drives[j * self.options() + o];
        let motor = &self.motors[o % self.motors.len()];
        let d = jd.drive();
        let m = &d.motor;
        let n = d.gearbox.ratio;
        let (qd, qdd) = self.model.desired_rates(j);
        let (mut tpk, mut vpk) = (0.0_f64, 0.0_f64);
        let (ra_kt, ke_n, jm_n, geff, tf) = (
            m.resistance_ohm / m.torque_constant_n_m_per_a,
            m.back_emf_constant_v_s_per_rad * n,
            m.rotor_inertia_kg_m2 * n,
            n * d.gearbox.efficiency,
            jd.friction_torque_n_m(),
        );
        for ((t, w), a) in tau.iter().zip(qd).zip(qdd) {
            let fr = if *w == 0.0 { 0.0 } else { tf * w.signum() };
            let tm = t / geff + jm_n * a + fr;
            let v = ra_kt * tm + ke_n * w;
            tpk = tpk.max(tm.abs());
            vpk = vpk.max(v.abs());
        }
        let g_torque = tpk / motor.peak_torque_n_m - 1.0;
        let g_voltage = vpk / m.supply_voltage_v - 1.0;
        // A drive whose torque or voltage bound already fails is simulated only where the
        // superposition is certified (the stepped engine would be spent on a design that is
        // infeasible anyway); otherwise its remaining constraints are not evaluated (0).
        let e = if g_torque > 0.0 || g_voltage > 0.0 {
            self.model.evaluate_joint_linear(jd, &scale, false)?
        } else {
            Some(self.model.evaluate_joint(jd, &scale, false)?)
        };
        let Some(e) = e else {
            return Ok(JointFigures {
                energy_j: f64::INFINITY,
                peak_motor_torque_nm: tpk,
                peak_voltage_v: vpk,
                rms_current_a: f64::NAN,
                max_tracking_error_rad: f64::NAN,
                stepped: false,
                diverged: false,
                simulated: false,
                g: [g_torque, g_voltage, 0.0, 0.0, 0.0],
            });
        };
        let duration = self.model.grid().duration();
        let irms = (e.resistive_j.max(0.0) / (m.resistance_ohm * duration)).sqrt();
        Ok(JointFigures {
            energy_j: if e.diverged {
                f64::INFINITY
            } else {
                e.energy_j
            },
            peak_motor_torque_nm: tpk,
            peak_voltage_v: vpk,
            rms_current_a: irms,
            max_tracking_error_rad: e.max_tracking_error_rad,
            stepped: e.stepped,
            diverged: e.diverged,
            simulated: true,
            g: [
                g_torque,
                g_voltage,
                irms / motor.continuous_current_a() - 1.0,
                e.max_tracking_error_rad / self.tracking_tol - 1.0,
                if e.diverged { 1.0 } else { 0.0 },
            ],
        })
    }

    /// The energy of decoded design `x` with every joint run by the stepped closed loop (J;
    /// `None` if a joint diverged): a check of the tabulated superposition figures.
    ///
    /// # Errors
    /// [`Error::Actuator`] only for an internal mismatch.
    pub fn stepped_energy(&self, x: &[f64]) -> Result<Option<f64>, Error> {
        let (la, lb, o) = self.decode(x);
        let scale = self.case.scale_of(&self.masses(la, lb));
        let mut e = [0.0; NJ];
        for (j, ej) in e.iter_mut().enumerate() {
            let jd = &self.drives[j * self.options() + o[j]];
            let r = self.model.evaluate_joint_stepped(jd, &scale)?;
            if r.diverged {
                return Ok(None);
            }
            *ej = r.energy_j;
        }
        Ok(Some(e[0] + e[1] + e[2]))
    }

    /// Joint `j`'s tabulated figures under option `o` for infill levels `la`, `lb`.
    pub fn figures(&self, j: usize, la: usize, lb: usize, o: usize) -> &JointFigures {
        let (_, nb) = self.mass_levels(j);
        let ia = if self.uses[j][0] { la } else { 0 };
        let ib = if self.uses[j][1] { lb } else { 0 };
        &self.table[j][(ia * nb + ib) * self.options() + o]
    }

    /// Trajectory and deflection constraint values of infill levels `la`, `lb`.
    pub fn pair_constraints(&self, la: usize, lb: usize) -> [f64; 2] {
        self.pair_g[la * self.infills.len() + lb]
    }

    /// Largest deflection of infill levels `la`, `lb` (m).
    pub fn deflection_m(&self, la: usize, lb: usize) -> f64 {
        self.deflection_m[la * self.infills.len() + lb]
    }

    /// Infill levels and per-joint options of a decoded point.
    pub fn decode(&self, x: &[f64]) -> (usize, usize, [usize; NJ]) {
        let nm = self.motors.len();
        let mut o = [0; NJ];
        for (j, oj) in o.iter_mut().enumerate() {
            *oj = x[2 + 2 * j] as usize * nm + x[3 + 2 * j] as usize;
        }
        (x[0] as usize, x[1] as usize, o)
    }

    /// The decoded point of infill levels and options.
    pub fn encode(&self, la: usize, lb: usize, o: [usize; NJ]) -> Vec<f64> {
        let nm = self.motors.len();
        let mut x = vec![la as f64, lb as f64];
        for oj in o {
            x.push((oj / nm) as f64);
            x.push((oj % nm) as f64);
        }
        x
    }

    /// The exhaustive optimum (module documentation): per infill pair whose trajectory and
    /// deflection constraints hold, each joint's feasible option of least energy (the lowest
    /// option on ties), the pair of least total `(E1 + E2) + E3` (the lowest pair on ties),
    /// and the exact count of feasible designs of the full product.
    pub fn oracle(&self) -> DriveOracle {
        let nl = self.infills.len();
        let nopt = self.options();
        let mut best: Option<(f64, Vec<f64>)> = None;
        let mut feasible = 0u64;
        for la in 0..nl {
            for lb in 0..nl {
                if self.pair_constraints(la, lb).iter().any(|g| *g > 0.0) {
                    continue;
                }
                let mut count = 1u64;
                let mut pick = [0usize; NJ];
                let mut energy = [0.0; NJ];
                for j in 0..NJ {
                    let mut c = 0u64;
                    let mut b: Option<(usize, f64)> = None;
                    for o in 0..nopt {
                        let f = self.figures(j, la, lb, o);
                        if f.feasible() {
                            c += 1;
                            if b.is_none_or(|(_, e)| f.energy_j < e) {
                                b = Some((o, f.energy_j));
                            }
                        }
                    }
                    count *= c;
                    if let Some((o, e)) = b {
                        pick[j] = o;
                        energy[j] = e;
                    }
                }
                feasible += count;
                if count == 0 {
                    continue;
                }
                let total = energy[0] + energy[1] + energy[2];
                if best.as_ref().is_none_or(|(e, _)| total < *e) {
                    best = Some((total, self.encode(la, lb, pick)));
                }
            }
        }
        DriveOracle {
            best_energy_j: best.as_ref().map(|b| b.0),
            best_x: best.map(|b| b.1),
            feasible_designs: feasible,
            designs: (nl * nl) as u64 * (nopt as u64).pow(NJ as u32),
        }
    }

    /// A design's energy `(E1 + E2) + E3` (J; infinite if a joint diverged) and constraints
    /// ([`PAIR_CONSTRAINTS`], then [`JOINT_CONSTRAINTS`] of each joint) into `g`, from the
    /// per-joint figures `fig`.
    fn combine(&self, la: usize, lb: usize, fig: [&JointFigures; NJ], g: &mut [f64]) -> f64 {
        g[..2].copy_from_slice(&self.pair_constraints(la, lb));
        for (j, f) in fig.iter().enumerate() {
            g[2 + 5 * j..7 + 5 * j].copy_from_slice(&f.g);
        }
        fig[0].energy_j + fig[1].energy_j + fig[2].energy_j
    }

    /// The same problem evaluated design by design from the model, without the table (a
    /// brute-force check of [`DriveProblem::oracle`] on small spaces).
    pub fn direct(&self) -> DirectDrive<'_, 'a> {
        DirectDrive(self)
    }

    /// The names of every constraint of a design, in order.
    pub fn constraint_names() -> Vec<String> {
        let mut v: Vec<String> = PAIR_CONSTRAINTS.iter().map(|s| s.to_string()).collect();
        for j in 1..=NJ {
            v.extend(JOINT_CONSTRAINTS.iter().map(|c| format!("joint {j} {c}")));
        }
        v
    }
}

impl Problem for DriveProblem<'_> {
    fn space(&self) -> &Space {
        &self.space
    }

    fn constraints(&self) -> usize {
        PAIR_CONSTRAINTS.len() + NJ * JOINT_CONSTRAINTS.len()
    }

    fn constraint_name(&self, k: usize) -> String {
        Self::constraint_names()
            .get(k)
            .cloned()
            .unwrap_or_else(|| format!("g{}", k + 1))
    }

    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        let (la, lb, o) = self.decode(x.as_slice());
        let fig = [
            self.figures(0, la, lb, o[0]),
            self.figures(1, la, lb, o[1]),
            self.figures(2, la, lb, o[2]),
        ];
        self.combine(la, lb, fig, g)
    }
}

/// [`DriveProblem`] evaluated design by design from the model ([`DriveProblem::direct`]).
#[derive(Debug)]
pub struct DirectDrive<'p, 'a>(&'p DriveProblem<'a>);

impl Problem for DirectDrive<'_, '_> {
    fn space(&self) -> &Space {
        &self.0.space
    }

    fn constraints(&self) -> usize {
        self.0.constraints()
    }

    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        let p = self.0;
        let (la, lb, o) = p.decode(x.as_slice());
        let fig: Result<Vec<JointFigures>, Error> =
            (0..NJ).map(|j| p.joint_figures(j, la, lb, o[j])).collect();
        match fig {
            Ok(f) => p.combine(la, lb, [&f[0], &f[1], &f[2]], g),
            Err(_) => {
                g.fill(f64::INFINITY);
                f64::INFINITY
            }
        }
    }
}
