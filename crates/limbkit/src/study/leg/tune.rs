//! `leg tune`: PID gains per joint for the plant the study simulates (limbkit.tune.objective),
//! found by a seeded PSO over the base-10 logarithms of `Kp`, `Ki`, `Kd` of every joint.
//!
//! ```text
//! minimise   Σ_j ITAE_j / (ε T²/2)  +  w E / E₀
//! subject to ρ_j ≤ 0.98                (discrete loop of joint j, unclamped)
//!            saturated periods_j ≤ 1 % (no sustained voltage saturation)
//!            max_t |e_j| ≤ ε            (the tracking tolerance, 5e-3 rad by default)
//!            the cycle completes
//! ```
//!
//! `ITAE_j = Σ_k (t_k − t_0) |e_j,k| Ts` (rad·s²) over the cycle of duration `T`, normalised so
//! that an error held at the tolerance `ε` for the whole cycle scores 1; `E` is the cycle's
//! electrical energy (J) and `E₀` that of the study's starting gains, so the stated energy
//! weight `w` (default 0.1) trades 10 % of the starting energy against one such unit of
//! tracking error. `ρ_j` is the spectral radius of joint `j`'s discrete PID–motor loop
//! ([`crate::actuator::loop_spectral_radius`]); in the coupled mode the motor carries the link
//! inertia reflected to its shaft, `M_jj(q̄)/gb²` at the middle of the joint ranges (the loop
//! each joint sees when the others hold still). A point whose loop is not stable is not
//! simulated. The search box spans [`SEARCH_DECADES`] decades either side of the study's own
//! gains for the plant (the coupled mode's inertia-scaled gains by default), and the study's
//! gains are returned when the swarm finds nothing better. The PSO (Clerc–Kennedy constriction) evaluates the particles of a generation in
//! parallel (rayon); each evaluation is a pure function of the point, so the gains are the same
//! for a seed with one thread or many.

use serde::Serialize;

use super::case::{Design, LegCase};
use crate::actuator::{
    DriveSpec, LoadDisturbanceModel, Mode, PidGains, SimOutcome, SimStatus, loop_spectral_radius,
    simulate_coupled,
};
use crate::error::InvalidInput;
use crate::optimize::Problem;
use crate::optimize::pso::{Control, Pso};
use crate::optimize::space::{Point, Space, Variable};
use crate::study::error::Error;

/// The stability limit of every joint's discrete loop (spectral radius per sample).
pub const RADIUS_LIMIT: f64 = 0.98;

/// The share of control periods a joint's voltage may sit at the supply limit.
pub const SATURATION_LIMIT: f64 = 0.01;

/// Names of the tuning constraints, in order.
pub const TUNE_CONSTRAINTS: [&str; 4] = [
    "loop spectral radius ≤ 0.98",
    "saturated periods ≤ 1 %",
    "tracking within the tolerance",
    "simulation completes",
];

/// What `leg tune` is asked for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TuneSpec {
    /// The plant the gains are for.
    pub mode: Mode,
    /// The PSO's seed.
    pub seed: u64,
    /// Swarm size.
    pub particles: usize,
    /// Generations after the initial swarm.
    pub generations: usize,
    /// The energy weight `w` (1).
    pub energy_weight: f64,
}

impl TuneSpec {
    /// Defaults for `mode`: seed 1, 16 particles, 24 generations, energy weight 0.1.
    pub fn new(mode: Mode) -> Self {
        Self {
            mode,
            seed: 1,
            particles: 16,
            generations: 24,
            energy_weight: 0.1,
        }
    }

    /// Checks the numbers.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `particles`, `generations` or `energy_weight`.
    pub fn validate(&self) -> Result<(), Error> {
        if !(2..=1000).contains(&self.particles) {
            return Err(InvalidInput::new("particles", self.particles, "must be 2 to 1000").into());
        }
        if !(1..=10_000).contains(&self.generations) {
            return Err(
                InvalidInput::new("generations", self.generations, "must be 1 to 10000").into(),
            );
        }
        if !(self.energy_weight.is_finite() && self.energy_weight >= 0.0) {
            return Err(InvalidInput::new(
                "energy_weight",
                self.energy_weight,
                "must be zero or positive",
            )
            .into());
        }
        Ok(())
    }
}

/// One gain set's figures on the tuned plant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainFigures {
    /// Gains per joint.
    pub gains: Vec<PidGains>,
    /// Spectral radius of each joint's loop (1).
    pub spectral_radius: Vec<f64>,
    /// Largest tracking error per joint (rad); empty if not simulated (unstable loop).
    pub max_tracking_error_rad: Vec<f64>,
    /// ITAE per joint (rad·s²).
    pub itae_rad_s2: Vec<f64>,
    /// Share of saturated control periods per joint (1).
    pub saturated_share: Vec<f64>,
    /// Cycle energy (J); null if not simulated or diverged.
    pub energy_j: Option<f64>,
    /// `ok`, `poor_tracking`, `diverged`, or `unstable` (not simulated).
    pub status: String,
}

/// The result of `leg tune`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TuneOutcome {
    /// What was asked.
    pub spec: TuneSpec,
    /// The design the gains were tuned on.
    pub design: Design,
    /// The study's own gains on the same plant.
    pub start: GainFigures,
    /// The tuned gains.
    pub tuned: GainFigures,
    /// The tuned objective.
    pub objective: f64,
    /// Every constraint satisfied at the tuned gains.
    pub feasible: bool,
    /// PSO evaluations.
    pub evaluations: u64,
    /// The gains as a study-file fragment.
    pub fragment: String,
}

/// The tuning problem: 3 log-gains per joint.
struct TuneProblem<'a> {
    case: &'a LegCase,
    mode: Mode,
    scale: [f64; 3],
    /// The drives whose gains are replaced (coupled: the study's coupled drives).
    drives: Vec<DriveSpec>,
    /// The drives the loop radius is taken on (coupled: link inertia reflected to the rotor).
    radius_drives: Vec<DriveSpec>,
    model: Option<LoadDisturbanceModel>,
    space: Space,
    itae_scale: f64,
    energy_scale: f64,
    energy_weight: f64,
}

/// The search box: each log10 gain within this many decades of the study's own gain for that
/// plant (a random point of a box spanning many decades is almost never a stable loop).
pub const SEARCH_DECADES: f64 = 1.0;

fn gains_of(x: &[f64]) -> Vec<PidGains> {
    x.chunks(3)
        .map(|c| PidGains::new(10f64.powf(c[0]), 10f64.powf(c[1]), 10f64.powf(c[2])))
        .collect()
}

impl TuneProblem<'_> {
    fn radii(&self, gains: &[PidGains]) -> Vec<f64> {
        self.radius_drives
            .iter()
            .zip(gains)
            .map(|(d, g)| {
                let d = DriveSpec { gains: *g, ..*d };
                let r = loop_spectral_radius(&d, &self.case.settings);
                if r.is_finite() { r } else { f64::MAX }
            })
            .collect()
    }

    fn simulate(&self, gains: &[PidGains]) -> Result<SimOutcome, Error> {
        match (&self.model, self.mode) {
            (Some(m), Mode::LoadDisturbance) => Ok(m.simulate_with_gains(&self.scale, gains)?),
            _ => {
                let drives: Vec<DriveSpec> = self
                    .drives
                    .iter()
                    .zip(gains)
                    .map(|(d, g)| DriveSpec { gains: *g, ..*d })
                    .collect();
                Ok(simulate_coupled(
                    &self.case.chain,
                    &self.case.trajectory,
                    &drives,
                    &self.scale,
                    &self.case.settings,
                    false,
                )?)
            }
        }
    }

    /// The figures of `gains` and the constraint values into `g`; the objective.
    fn figures(&self, gains: &[PidGains], g: &mut [f64]) -> (f64, GainFigures) {
        let rho = self.radii(gains);
        let worst = rho.iter().copied().fold(0.0, f64::max);
        let mut fig = GainFigures {
            gains: gains.to_vec(),
            spectral_radius: rho,
            max_tracking_error_rad: Vec::new(),
            itae_rad_s2: Vec::new(),
            saturated_share: Vec::new(),
            energy_j: None,
            status: "unstable".into(),
        };
        g[0] = worst / RADIUS_LIMIT - 1.0;
        if g[0] > 0.0 {
            g[1..].fill(1.0);
            return (f64::INFINITY, fig);
        }
        let Ok(out) = self.simulate(gains) else {
            g[1..].fill(1.0);
            return (f64::INFINITY, fig);
        };
        let tol = self.case.settings.tracking_tolerance_rad;
        fig.status = out.status.as_str().into();
        fig.energy_j = out.total_energy_j;
        for a in &out.actuators {
            fig.max_tracking_error_rad.push(a.max_tracking_error_rad);
            fig.itae_rad_s2.push(a.itae_rad_s2);
            fig.saturated_share
                .push(a.saturated_steps as f64 / out.steps.max(1) as f64);
        }
        let sat = fig.saturated_share.iter().copied().fold(0.0, f64::max);
        let err = fig
            .max_tracking_error_rad
            .iter()
            .copied()
            .fold(0.0, f64::max);
        g[1] = sat / SATURATION_LIMIT - 1.0;
        g[2] = err / tol - 1.0;
        g[3] = if out.status == SimStatus::Diverged {
            1.0
        } else {
            0.0
        };
        let Some(e) = out.total_energy_j else {
            return (f64::INFINITY, fig);
        };
        let itae: f64 = fig.itae_rad_s2.iter().sum();
        (
            itae / self.itae_scale + self.energy_weight * e / self.energy_scale,
            fig,
        )
    }
}

impl Problem for TuneProblem<'_> {
    fn space(&self) -> &Space {
        &self.space
    }

    fn constraints(&self) -> usize {
        TUNE_CONSTRAINTS.len()
    }

    fn constraint_name(&self, k: usize) -> String {
        TUNE_CONSTRAINTS
            .get(k)
            .map_or(format!("g{}", k + 1), |s| s.to_string())
    }

    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        self.figures(&gains_of(x.as_slice()), g).0
    }
}

/// The study-file fragment of `gains` for `mode`: `[[controller.joint]]` (load-disturbance)
/// or `[[controller.coupled_joint]]` (coupled) entries, one per joint.
pub fn gains_fragment(mode: Mode, gains: &[PidGains], note: &str) -> String {
    let table = match mode {
        Mode::LoadDisturbance => "controller.joint",
        Mode::Coupled => "controller.coupled_joint",
    };
    let mut s = format!("# {note}\n");
    for (j, g) in gains.iter().enumerate() {
        s.push_str(&format!(
            "[[{table}]]  # joint {}\nkp = {:e}  # V/rad\nki = {:e}  # V/(rad s)\nkd = {:e}  # V s/rad\n",
            j + 1,
            g.kp_v_per_rad,
            g.ki_v_per_rad_s,
            g.kd_v_s_per_rad
        ));
    }
    s
}

impl LegCase {
    /// Tunes the PID gains of every joint on the study's design in `spec.mode` (module
    /// documentation).
    ///
    /// # Errors
    /// [`Error::Invalid`] for bad numbers; [`Error::Chain`] / [`Error::Actuator`] if the
    /// model cannot be evaluated; [`Error::Optimize`] for an invalid PSO.
    pub fn tune(&self, spec: &TuneSpec, control: Control<'_>) -> Result<TuneOutcome, Error> {
        spec.validate()?;
        let masses = self.masses_of(&self.design)?;
        let scale = self.scale_of(&masses);
        let (drives, radius_drives, model) = match spec.mode {
            Mode::LoadDisturbance => (
                self.drives.clone(),
                self.drives.clone(),
                Some(LoadDisturbanceModel::new(
                    &self.chain,
                    &self.trajectory,
                    &self.drives,
                    &self.settings,
                )?),
            ),
            Mode::Coupled => {
                let drives = self.coupled_drives(&masses)?;
                let m = self.middle_mass_matrix(&masses)?;
                let radius = drives
                    .iter()
                    .enumerate()
                    .map(|(j, d)| {
                        let mut r = *d;
                        r.motor.rotor_inertia_kg_m2 += m[j] / (d.gearbox.ratio * d.gearbox.ratio);
                        r
                    })
                    .collect();
                (drives, radius, None)
            }
        };
        let n = self.chain.dof();
        let mut vars = Vec::with_capacity(3 * n);
        for (j, d) in drives.iter().enumerate() {
            let g = &d.gains;
            let start = [g.kp_v_per_rad, g.ki_v_per_rad_s, g.kd_v_s_per_rad];
            for (k, name) in ["log10 kp", "log10 ki", "log10 kd"].iter().enumerate() {
                let c = start[k].max(1e-6).log10();
                vars.push(Variable::continuous(
                    format!("joint {} {name}", j + 1),
                    c - SEARCH_DECADES,
                    c + SEARCH_DECADES,
                )?);
            }
        }
        let duration = self.trajectory.end() - self.trajectory.start();
        let mut problem = TuneProblem {
            case: self,
            mode: spec.mode,
            scale,
            drives,
            radius_drives,
            model,
            space: Space::new(vars)?,
            itae_scale: self.settings.tracking_tolerance_rad * duration * duration / 2.0,
            energy_scale: 1.0,
            energy_weight: spec.energy_weight,
        };
        let start_gains: Vec<PidGains> = problem.drives.iter().map(|d| d.gains).collect();
        let mut g = [0.0; 4];
        let (_, start) = problem.figures(&start_gains, &mut g);
        problem.energy_scale = start
            .energy_j
            .filter(|e| e.abs() > 1e-9)
            .map_or(1.0, f64::abs);
        let pso = Pso::clerc_kennedy()
            .to_builder()
            .particles(spec.particles)
            .generations(spec.generations)
            .build()?;
        let out = pso.minimize_with(&problem, spec.seed, control);
        let mut gains = gains_of(&out.best_x);
        let (mut objective, mut tuned) = problem.figures(&gains, &mut g);
        let mut feasible = out.feasible;
        // Never hand back worse gains than the study's own: keep the start if it is feasible
        // and the swarm found nothing better.
        let mut gs = [0.0; 4];
        let (start_objective, _) = problem.figures(&start_gains, &mut gs);
        let start_feasible = gs.iter().all(|v| *v <= 0.0);
        if start_feasible && (!feasible || start_objective <= objective) {
            gains = start_gains.clone();
            objective = start_objective;
            tuned = start.clone();
            feasible = true;
        }
        let note = format!(
            "limbkit leg tune --mode {} --seed {}: {} particles, {} generations, energy weight {}; max tracking error {} rad, spectral radius {}",
            spec.mode,
            spec.seed,
            spec.particles,
            spec.generations,
            spec.energy_weight,
            crate::report::fmt_num(
                tuned
                    .max_tracking_error_rad
                    .iter()
                    .copied()
                    .fold(0.0, f64::max),
                3
            ),
            crate::report::fmt_num(tuned.spectral_radius.iter().copied().fold(0.0, f64::max), 4)
        );
        Ok(TuneOutcome {
            spec: *spec,
            design: self.design.clone(),
            start,
            fragment: gains_fragment(spec.mode, &gains, &note),
            tuned,
            objective,
            feasible,
            evaluations: out.evaluations,
        })
    }
}

impl TuneOutcome {
    /// One row per joint: start and tuned gains, loop radius, tracking error, ITAE.
    pub fn table(&self) -> crate::report::Table {
        use crate::report::fmt_num;
        let mut t = crate::report::Table::new([
            "joint",
            "gains",
            "kp_v_per_rad",
            "ki_v_per_rad_s",
            "kd_v_s_per_rad",
            "spectral_radius",
            "max_tracking_error_rad",
            "itae_rad_s2",
            "saturated_share",
        ]);
        for (name, f) in [("start", &self.start), ("tuned", &self.tuned)] {
            for (j, g) in f.gains.iter().enumerate() {
                let at = |v: &Vec<f64>, sig| v.get(j).map_or("—".into(), |x| fmt_num(*x, sig));
                t.push([
                    (j + 1).to_string(),
                    name.to_string(),
                    fmt_num(g.kp_v_per_rad, 5),
                    fmt_num(g.ki_v_per_rad_s, 5),
                    fmt_num(g.kd_v_s_per_rad, 5),
                    at(&f.spectral_radius, 5),
                    at(&f.max_tracking_error_rad, 3),
                    at(&f.itae_rad_s2, 3),
                    at(&f.saturated_share, 3),
                ]);
            }
        }
        t
    }

    /// `summary.json` and `gains.toml` (the study-file fragment).
    ///
    /// # Errors
    /// [`Error::Internal`] if the JSON cannot be written.
    pub fn outputs(&self) -> Result<crate::report::OutputSet, Error> {
        let mut set = crate::report::OutputSet::new();
        let json =
            serde_json::to_string_pretty(self).map_err(|e| Error::Internal(e.to_string()))?;
        set.add("summary.json", json + "\n")?;
        set.add("gains.toml", self.fragment.clone())?;
        Ok(set)
    }
}
