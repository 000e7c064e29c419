//! `leg optimize` on the drive space ([`LegCase::optimize_drive`]): the exhaustive oracle
//! ([`super::DriveProblem::oracle`]), the PSO repeats compared with it (how many found it, how
//! far off the others were), the optimum's figures per joint, whether each joint's optimal
//! ratio is strictly inside the ratio list, and the optimum re-simulated by the stepped engine.

use serde::Serialize;

use super::case::LegCase;
use super::drive::{DriveOracle, DriveProblem};
use crate::actuator::LoadDisturbanceModel;
use crate::optimize::pso::{Control, Pso};
use crate::optimize::repeat::{RepeatOutcome, Repeats};
use crate::report::{OutputSet, Table, fmt_num};
use crate::study::StudySource;
use crate::study::error::Error;

/// One joint of a drive design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveJointOut {
    /// Joint (1-based).
    pub joint: usize,
    /// Gear ratio (motor speed / joint speed).
    pub ratio: f64,
    /// The ratio is strictly inside the offered list's range.
    pub ratio_interior: bool,
    /// Motor name.
    pub motor: String,
    /// Energy per cycle (J); null if not simulated or diverged.
    pub energy_j: Option<f64>,
    /// Largest motor torque needed, load and rotor (N·m).
    pub peak_motor_torque_nm: f64,
    /// The motor's peak torque (N·m).
    pub peak_torque_limit_nm: f64,
    /// Largest steady-state voltage needed on the torque–speed line (V).
    pub peak_voltage_v: f64,
    /// Bus voltage (V).
    pub supply_voltage_v: f64,
    /// RMS current over the cycle (A); null if not simulated.
    pub rms_current_a: Option<f64>,
    /// Continuous current rating (A).
    pub continuous_current_a: f64,
    /// Largest tracking error (rad; the bound when below the tolerance); null if not
    /// simulated.
    pub max_tracking_error_rad: Option<f64>,
    /// Every constraint of the joint satisfied.
    pub feasible: bool,
    /// Its constraint values `g ≤ 0` ([`super::JOINT_CONSTRAINTS`]).
    pub g: [f64; 5],
}

/// A drive design: infills, masses, energy, deflection and its joints.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveDesignOut {
    /// `[A, B]` (%).
    pub infill_pct: [f64; 2],
    /// Link masses (kg).
    pub masses_kg: [f64; 3],
    /// Energy per cycle, `(E1 + E2) + E3` (J); null if a joint diverged.
    pub energy_j: Option<f64>,
    /// Every constraint satisfied.
    pub feasible: bool,
    /// Largest end-point deflection (m).
    pub deflection_m: f64,
    /// Trajectory and deflection constraint values ([`super::PAIR_CONSTRAINTS`]).
    pub pair_g: [f64; 2],
    /// Per joint.
    pub joints: Vec<DriveJointOut>,
}

/// One PSO repeat against the oracle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveRun {
    /// The run's seed.
    pub seed: u64,
    /// Its best design.
    pub design: DriveDesignOut,
    /// Its best design is the oracle's optimum.
    pub found_optimum: bool,
    /// Energy above the optimum (J), feasible runs that missed it.
    pub gap_j: Option<f64>,
    /// The same as a share of the optimum (%).
    pub gap_pct: Option<f64>,
    /// Particle evaluations.
    pub evaluations: u64,
}

/// The result of `leg optimize --space drive`.
#[derive(Debug, Clone, Serialize)]
pub struct DriveOptimization {
    /// `"drive"`.
    pub space: &'static str,
    /// The exhaustive oracle: optimum, feasible count.
    pub oracle: DriveOracle,
    /// The oracle's optimum in full (null if nothing is feasible).
    pub optimum: Option<DriveDesignOut>,
    /// The optimum re-simulated by the stepped closed loop with its drives (J), a check of
    /// the superposition figures.
    pub optimum_stepped_energy_j: Option<f64>,
    /// PSO repeats that found the optimum.
    pub pso_found: usize,
    /// Every PSO repeat.
    pub repeats: Vec<DriveRun>,
    /// The statement on the optimum's ratios (interior or at an end, per joint).
    pub interior: String,
    /// Modelling conventions of the space.
    pub conventions: Vec<String>,
    /// Particles, generations of the PSO.
    pub pso_particles: usize,
    /// Generations of the PSO.
    pub pso_generations: usize,
    /// The PSO outcome (convergence).
    #[serde(skip)]
    pub details: RepeatOutcome,
}

/// The conventions the drive space states in its report.
fn conventions() -> Vec<String> {
    [
        "load-disturbance mode: each joint's motor is simulated alone with the rigid-body joint torque of the design along the desired trajectory as its load; the design's energy is the sum of the joints' signed energies (regeneration as [simulation] says)",
        "friction: each motor's Coulomb friction τ_f = Kt I0 (no-load current) at its shaft, along the desired speed's sign, like the loads of this mode; it costs τ_f N ∫|θ̇_d| dt per cycle, growing with the ratio, while the resistive loss of the load falls as 1/N²",
        "peak torque: max |τ_j/(N η) + Jm N θ̈_d + τ_f sign θ̇_d| ≤ the motor's peak torque (the rating, else the stall torque Kt Va/Ra)",
        "voltage: max |Ra τ_m/Kt + Ke N θ̇_d| ≤ Va, the torque-speed line at each sample's torque (inductance neglected; the simulation's clamp covers the rest through tracking)",
        "RMS current: √(E_R/(Ra T)) from the simulated resistive energy ≤ continuous torque / Kt",
        "gains: the study's joint gains × (N/N0) × (Jm Ra/Kt)/(Jm0 Ra0/Kt0), the same closed loop per motor radian across ratios and motors apart from each motor's electrical pole and back-EMF damping",
        "motor and gearbox masses are ignored (the catalog gives none for most motors); one gearbox efficiency for every ratio ([gearbox] efficiency)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

impl LegCase {
    /// `leg optimize` on the drive space: the oracle, the PSO repeats (the drive PSO of
    /// `[optimize]`, [`super::OptimizeSpec::drive_pso`]) and the optimum re-simulated.
    ///
    /// # Errors
    /// As [`DriveProblem::new`]; [`Error::Optimize`] for invalid PSO settings.
    pub fn optimize_drive(&self, control: Control<'_>) -> Result<DriveOptimization, Error> {
        let model =
            LoadDisturbanceModel::new(&self.chain, &self.trajectory, &self.drives, &self.settings)?;
        let problem = DriveProblem::new(self, &model)?;
        let oracle = problem.oracle();
        let pso = self.optimize.drive_pso()?;
        let repeats = Repeats::from_master(self.optimize.seed, self.optimize.repeats)
            .target(oracle.best_energy_j)
            .run(&pso, &problem, control);
        self.drive_result(&problem, oracle, &pso, repeats)
    }

    fn drive_result(
        &self,
        problem: &DriveProblem<'_>,
        oracle: DriveOracle,
        pso: &Pso,
        repeats: RepeatOutcome,
    ) -> Result<DriveOptimization, Error> {
        let optimum = oracle.best_x.as_ref().map(|x| design_out(problem, x));
        let optimum_stepped_energy_j = match &oracle.best_x {
            Some(x) => problem.stepped_energy(x)?,
            None => None,
        };
        let runs = repeats
            .runs
            .iter()
            .map(|r| {
                let found = oracle.best_x.as_ref() == Some(&r.best_x);
                let gap = oracle
                    .best_energy_j
                    .filter(|_| r.feasible && !found)
                    .map(|e| r.best_value - e);
                DriveRun {
                    seed: r.seed,
                    design: design_out(problem, &r.best_x),
                    found_optimum: found,
                    gap_j: gap,
                    gap_pct: gap.zip(oracle.best_energy_j).map(|(g, e)| 100.0 * g / e),
                    evaluations: r.evaluations,
                }
            })
            .collect::<Vec<_>>();
        let pso_found = runs.iter().filter(|r| r.found_optimum).count();
        let interior = interior_sentence(optimum.as_ref(), problem.ratios());
        Ok(DriveOptimization {
            space: "drive",
            oracle,
            optimum,
            optimum_stepped_energy_j,
            pso_found,
            repeats: runs,
            interior,
            conventions: conventions(),
            pso_particles: pso.particles(),
            pso_generations: pso.generations(),
            details: repeats,
        })
    }
}

/// The full figures of decoded design `x`.
fn design_out(p: &DriveProblem<'_>, x: &[f64]) -> DriveDesignOut {
    let (la, lb, o) = p.decode(x);
    let nm = p.motors().len();
    let ratios = p.ratios();
    let (lo, hi) = (ratios[0], ratios[ratios.len() - 1]);
    let mut feasible = p.pair_constraints(la, lb).iter().all(|g| *g <= 0.0);
    let mut energy = 0.0;
    let joints = (0..3)
        .map(|j| {
            let f = p.figures(j, la, lb, o[j]);
            let m = &p.motors()[o[j] % nm];
            let ratio = ratios[o[j] / nm];
            feasible &= f.feasible();
            energy += f.energy_j;
            DriveJointOut {
                joint: j + 1,
                ratio,
                ratio_interior: ratio > lo && ratio < hi,
                motor: m.name.clone(),
                energy_j: f.energy_j.is_finite().then_some(f.energy_j),
                peak_motor_torque_nm: f.peak_motor_torque_nm,
                peak_torque_limit_nm: m.peak_torque_n_m,
                peak_voltage_v: f.peak_voltage_v,
                supply_voltage_v: m.motor.supply_voltage_v,
                rms_current_a: f.rms_current_a.is_finite().then_some(f.rms_current_a),
                continuous_current_a: m.continuous_current_a(),
                max_tracking_error_rad: f
                    .max_tracking_error_rad
                    .is_finite()
                    .then_some(f.max_tracking_error_rad),
                feasible: f.feasible(),
                g: f.g,
            }
        })
        .collect();
    DriveDesignOut {
        infill_pct: [p.infills()[la], p.infills()[lb]],
        masses_kg: p.masses(la, lb),
        energy_j: energy.is_finite().then_some(energy),
        feasible,
        deflection_m: p.deflection_m(la, lb),
        pair_g: p.pair_constraints(la, lb),
        joints,
    }
}

/// Whether each joint's optimal ratio is strictly inside `[ratios[0], ratios[last]]`.
fn interior_sentence(optimum: Option<&DriveDesignOut>, ratios: &[f64]) -> String {
    let Some(d) = optimum else {
        return "no design is feasible, so there is no optimal ratio".into();
    };
    let (lo, hi) = (ratios[0], ratios[ratios.len() - 1]);
    let parts: Vec<String> = d
        .joints
        .iter()
        .map(|j| {
            format!(
                "joint {} {}:1 {}",
                j.joint,
                j.ratio,
                if j.ratio_interior {
                    "(interior)".to_string()
                } else {
                    format!(
                        "(at the {} end)",
                        if j.ratio == lo { "low" } else { "high" }
                    )
                }
            )
        })
        .collect();
    let n = d.joints.iter().filter(|j| j.ratio_interior).count();
    format!(
        "optimal ratios in the list {lo}–{hi}: {}; {n} of {} strictly inside the range",
        parts.join(", "),
        d.joints.len()
    )
}

fn opt(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| fmt_num(x, sig))
}

impl DriveOptimization {
    /// One line: the optimum, its energy, feasible count, PSO success.
    pub fn headline(&self) -> String {
        let o = &self.oracle;
        match &self.optimum {
            Some(d) => format!(
                "drive space: exhaustive optimum {}/{} % with {} ({} J per cycle; {} of {} designs feasible); PSO found it in {} of {} repeats",
                d.infill_pct[0],
                d.infill_pct[1],
                d.joints
                    .iter()
                    .map(|j| format!("joint {} {}:1 {}", j.joint, j.ratio, j.motor))
                    .collect::<Vec<_>>()
                    .join(", "),
                opt(d.energy_j, 8),
                o.feasible_designs,
                o.designs,
                self.pso_found,
                self.repeats.len()
            ),
            None => format!(
                "drive space: none of the {} designs is feasible; PSO repeats {}",
                o.designs,
                self.repeats.len()
            ),
        }
    }

    /// The PSO against the oracle: success rate and the gaps of the misses.
    pub fn pso_sentence(&self) -> String {
        let misses: Vec<&DriveRun> = self.repeats.iter().filter(|r| !r.found_optimum).collect();
        let mut s = format!(
            "PSO ({} particles × {} generations, {} repeats): found the oracle's optimum {} of {} times",
            self.pso_particles,
            self.pso_generations,
            self.repeats.len(),
            self.pso_found,
            self.repeats.len()
        );
        if !misses.is_empty() {
            let gaps: Vec<f64> = misses.iter().filter_map(|r| r.gap_j).collect();
            let infeasible = misses.iter().filter(|r| !r.design.feasible).count();
            if !gaps.is_empty() {
                let pct: Vec<f64> = misses.iter().filter_map(|r| r.gap_pct).collect();
                let max = gaps.iter().cloned().fold(0.0, f64::max);
                let maxp = pct.iter().cloned().fold(0.0, f64::max);
                let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
                s += &format!(
                    "; the {} feasible misses were {} J ({} %) above it at most, {} J on average",
                    gaps.len(),
                    fmt_num(max, 4),
                    fmt_num(maxp, 3),
                    fmt_num(mean, 4)
                );
            }
            if infeasible > 0 {
                s += &format!("; {infeasible} ended on an infeasible design");
            }
        }
        s
    }

    /// The optimum per joint: ratio, motor, energy and every constraint's value and limit.
    pub fn optimum_table(&self) -> Table {
        let mut t = Table::new([
            "joint",
            "ratio",
            "motor",
            "energy_j",
            "peak_torque_nm",
            "peak_limit_nm",
            "voltage_v",
            "bus_v",
            "rms_current_a",
            "continuous_a",
            "tracking_rad",
        ]);
        if let Some(d) = &self.optimum {
            for j in &d.joints {
                t.push([
                    j.joint.to_string(),
                    j.ratio.to_string(),
                    j.motor.clone(),
                    opt(j.energy_j, 6),
                    fmt_num(j.peak_motor_torque_nm, 4),
                    fmt_num(j.peak_torque_limit_nm, 4),
                    fmt_num(j.peak_voltage_v, 4),
                    fmt_num(j.supply_voltage_v, 3),
                    opt(j.rms_current_a, 4),
                    fmt_num(j.continuous_current_a, 4),
                    opt(j.max_tracking_error_rad, 3),
                ]);
            }
        }
        t
    }

    /// The design line of the optimum: infills, masses, deflection, the stepped check.
    pub fn design_line(&self) -> String {
        match &self.optimum {
            Some(d) => format!(
                "optimum: infill {}/{} %, masses {:.4}/{:.4}/{:.4} kg, deflection {} mm (limit applies), energy {} J by superposition, {} J re-simulated by the stepped closed loop",
                d.infill_pct[0],
                d.infill_pct[1],
                d.masses_kg[0],
                d.masses_kg[1],
                d.masses_kg[2],
                fmt_num(d.deflection_m * 1e3, 4),
                opt(d.energy_j, 10),
                opt(self.optimum_stepped_energy_j, 10)
            ),
            None => "no feasible design".into(),
        }
    }

    /// One row per PSO repeat.
    pub fn repeats_table(&self) -> Table {
        let mut t = Table::new([
            "seed",
            "infill_pct",
            "ratios",
            "motors",
            "energy_j",
            "feasible",
            "found_optimum",
            "gap_j",
            "gap_pct",
        ]);
        for r in &self.repeats {
            let d = &r.design;
            t.push([
                r.seed.to_string(),
                format!("{}/{}", d.infill_pct[0], d.infill_pct[1]),
                d.joints
                    .iter()
                    .map(|j| j.ratio.to_string())
                    .collect::<Vec<_>>()
                    .join("/"),
                d.joints
                    .iter()
                    .map(|j| j.motor.clone())
                    .collect::<Vec<_>>()
                    .join(" "),
                opt(d.energy_j, 8),
                d.feasible.to_string(),
                r.found_optimum.to_string(),
                opt(r.gap_j, 4),
                opt(r.gap_pct, 3),
            ]);
        }
        t
    }

    /// `summary.json`, `optimum.csv`, `repeats.csv`, `convergence.csv`.
    ///
    /// # Errors
    /// [`Error::Internal`] if the JSON cannot be written.
    pub fn outputs(&self, _case: &LegCase, src: &StudySource) -> Result<OutputSet, Error> {
        let mut set = OutputSet::new();
        let json =
            serde_json::to_string_pretty(self).map_err(|e| Error::Internal(e.to_string()))?;
        set.add("summary.json", json + "\n")?;
        set.add("optimum.csv", self.optimum_table().to_csv())?;
        set.add("repeats.csv", self.repeats_table().to_csv())?;
        set.add(
            "convergence.csv",
            self.details.convergence_table("energy_j").to_csv(),
        )?;
        set.add("study.toml", src.text.clone())?;
        Ok(set)
    }
}
