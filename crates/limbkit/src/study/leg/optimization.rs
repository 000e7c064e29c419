//! The leg study's optimisation (seed 001 Sections 6–8): every design's figures, the
//! exhaustive oracle, the PSO repeats (seed001.eq24, run by [`crate::optimize`]), which
//! constraints bind, and the Table 6/7-like rows of the lightest, heaviest and optimal designs
//! (seed001.table6, seed001.table7). [`LegCase::optimize`] reads as those steps.

use serde::Serialize;

use super::case::{Design, LegCase};
use super::problem::{CONSTRAINTS, DesignValues, LegProblem};
use super::simulation::LegSimulation;
use crate::actuator::LoadDisturbanceModel;
use crate::optimize::Problem;
use crate::optimize::exhaustive::{Exhaustive, ExhaustiveOutcome};
use crate::optimize::pso::{Control, Pso};
use crate::optimize::repeat::{RepeatOutcome, Repeats};
use crate::study::error::Error;

/// A design in the optimisation's JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignPoint {
    /// `[A, B]` (%).
    pub infill_pct: [f64; 2],
    /// Energy per cycle (J); null if the simulation diverged.
    pub energy_j: Option<f64>,
    /// Every constraint satisfied.
    pub feasible: bool,
}

/// One PSO repeat.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsoRun {
    /// The run's seed.
    pub seed: u64,
    /// Its best design (%).
    pub infill_pct: [f64; 2],
    /// Its best energy (J).
    pub energy_j: Option<f64>,
    /// Feasible.
    pub feasible: bool,
    /// Equal to the exhaustive optimum.
    pub found_true_optimum: bool,
    /// Why it stopped.
    pub status: String,
    /// Particle evaluations.
    pub evaluations: u64,
    /// Objective calls (fewer with the memo).
    pub objective_calls: u64,
}

/// PSO results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PsoSummary {
    /// The best design over the repeats.
    pub best: DesignPoint,
    /// Repeats whose best equals the exhaustive optimum.
    pub found_true_optimum: usize,
    /// Every repeat.
    pub repeats: Vec<PsoRun>,
}

/// Exhaustive results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExhaustiveSummary {
    /// The true optimum.
    pub best: DesignPoint,
    /// Feasible designs.
    pub n_feasible: u64,
}

/// A Table 6-like row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table6Row {
    /// `minimum mass`, `maximum mass`, `optimum`.
    pub case: String,
    /// The design (%).
    pub infill_pct: [f64; 2],
    /// Link masses (kg).
    pub masses_kg: [f64; 3],
    /// Average power per actuator (W).
    pub actuator_avg_power_w: Vec<f64>,
    /// Total average power (W); null if diverged.
    pub total_avg_power_w: Option<f64>,
}

/// A Table 7-like row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table7Row {
    /// Which design.
    pub case: String,
    /// Average power (W).
    pub average_power_w: f64,
    /// Runtime per charge (h).
    pub battery_life_h: f64,
    /// Gait cycles per charge.
    pub gait_cycles: f64,
    /// Steps per charge.
    pub steps: f64,
}

/// The result of `leg optimize`.
#[derive(Debug, Clone, Serialize)]
pub struct LegOptimization {
    /// PSO repeats.
    pub pso: PsoSummary,
    /// The exhaustive oracle.
    pub exhaustive: ExhaustiveSummary,
    /// Minimum mass, maximum mass and optimum: average power per actuator and total.
    pub table6: Vec<Table6Row>,
    /// Battery life of the Table 6 designs.
    pub table7: Vec<Table7Row>,
    /// Details for tables and reports.
    #[serde(skip)]
    pub details: OptimizationDetails,
}

/// What the report shows beyond the JSON.
#[derive(Debug, Clone)]
pub struct OptimizationDetails {
    /// Every design's figures, in the space's row-major order.
    pub designs: Vec<DesignValues>,
    /// The exhaustive outcome.
    pub exhaustive: ExhaustiveOutcome,
    /// The PSO repeats.
    pub repeats: RepeatOutcome,
    /// The PSO settings used.
    pub pso: Pso,
    /// Simulations of the Table 6 designs (with traces), in table order.
    pub simulations: Vec<LegSimulation>,
    /// Constraints that exclude designs lighter than the optimum, with counts.
    pub excluded_lighter: Vec<(String, usize)>,
    /// Every constraint that some design violates, with the number of designs violating it.
    pub violated_by: Vec<(String, usize)>,
    /// Constraints within 1 % of their limit at the optimum.
    pub active_at_optimum: Vec<String>,
    /// Number of designs.
    pub n_designs: usize,
    /// Designs evaluated by the stepped engine instead of superposition (any joint).
    pub stepped_designs: usize,
}

fn point(p: &LegProblem<'_>, x: &[f64], energy: f64, feasible: bool) -> DesignPoint {
    DesignPoint {
        infill_pct: p.design_at(x).infill_pct,
        energy_j: energy.is_finite().then_some(energy),
        feasible,
    }
}

impl LegCase {
    /// The optimisation: the exhaustive oracle over every design, the PSO repeats, and the
    /// Table 6/7-like rows (see [`LegOptimization`]; seed001.table6, seed001.table7).
    ///
    /// # Errors
    /// [`Error::Optimize`] for invalid PSO settings, [`Error::Actuator`] / [`Error::Materials`]
    /// as [`LegCase::simulate`].
    pub fn optimize(&self, control: Control<'_>) -> Result<LegOptimization, Error> {
        let model =
            LoadDisturbanceModel::new(&self.chain, &self.trajectory, &self.drives, &self.settings)?;
        let problem = LegProblem::new(self, &model)?;
        let (designs, stepped_designs) = every_design(&problem)?;
        let exhaustive = Exhaustive::default()
            .run(
                &problem,
                Control {
                    cancel: control.cancel,
                    progress: &crate::progress::NoProgress,
                },
            )
            .map_err(Error::from)?;
        let pso = self.optimize.pso()?;
        let repeats = Repeats::from_master(self.optimize.seed, self.optimize.repeats)
            .target(Some(exhaustive.best_value))
            .run(&pso, &problem, control);
        let pso_summary = pso_summary(&problem, &repeats, &exhaustive)?;
        let opt_design = problem.design_at(&exhaustive.best_x);
        let binding = self.binding(&designs, &opt_design, &exhaustive)?;
        let (table6, table7, simulations) = self.table6_and_7(&model, &designs, opt_design)?;
        let n_designs = designs.len();
        Ok(LegOptimization {
            pso: pso_summary,
            exhaustive: ExhaustiveSummary {
                best: point(
                    &problem,
                    &exhaustive.best_x,
                    exhaustive.best_value,
                    exhaustive.feasible,
                ),
                n_feasible: exhaustive.feasible_points,
            },
            table6,
            table7,
            details: OptimizationDetails {
                designs,
                exhaustive,
                repeats,
                pso,
                simulations,
                excluded_lighter: binding.excluded_lighter,
                violated_by: binding.violated_by,
                active_at_optimum: binding.active_at_optimum,
                n_designs,
                stepped_designs,
            },
        })
    }

    /// Which constraints exclude designs lighter than the optimum `opt_design`, which ones some
    /// design violates, and which are within 1 % of their limit at the optimum.
    fn binding(
        &self,
        designs: &[DesignValues],
        opt_design: &Design,
        exhaustive: &ExhaustiveOutcome,
    ) -> Result<Binding, Error> {
        let opt_mass: f64 = self.masses_of(opt_design)?.iter().sum();
        let mut excluded = vec![0usize; CONSTRAINTS.len()];
        for d in designs {
            if d.masses_kg.iter().sum::<f64>() < opt_mass - 1e-12 {
                for (k, g) in d.g.iter().enumerate() {
                    if *g > 0.0 {
                        excluded[k] += 1;
                    }
                }
            }
        }
        let mut violated = vec![0usize; CONSTRAINTS.len()];
        for d in designs {
            for (k, g) in d.g.iter().enumerate() {
                violated[k] += usize::from(*g > 0.0);
            }
        }
        let counted = |counts: &[usize]| {
            CONSTRAINTS
                .iter()
                .zip(counts)
                .filter(|(_, c)| **c > 0)
                .map(|(n, c)| (n.to_string(), *c))
                .collect()
        };
        // Torques and deflection (the trajectory and completion constraints are 0 or violated).
        let active_at_optimum = CONSTRAINTS
            .iter()
            .zip(&exhaustive.constraints)
            .enumerate()
            .filter(|(k, (_, g))| [0, 1, 2, 4].contains(k) && **g > -0.01)
            .map(|(_, (n, _))| n.to_string())
            .collect();
        Ok(Binding {
            violated_by: counted(&violated),
            excluded_lighter: counted(&excluded),
            active_at_optimum,
        })
    }

    /// Table 6 (average power per actuator) and Table 7 (battery life) of the lightest and
    /// heaviest designs and of the optimum, with their simulations (traced), in table order
    /// (seed001.table6, seed001.table7).
    #[allow(clippy::type_complexity)]
    fn table6_and_7(
        &self,
        model: &LoadDisturbanceModel,
        designs: &[DesignValues],
        opt_design: Design,
    ) -> Result<(Vec<Table6Row>, Vec<Table7Row>, Vec<LegSimulation>), Error> {
        let by_mass = |better: fn(f64, f64) -> bool| {
            designs
                .iter()
                .fold(None::<&DesignValues>, |acc, d| match acc {
                    Some(a) if !better(d.masses_kg.iter().sum(), a.masses_kg.iter().sum()) => {
                        Some(a)
                    }
                    _ => Some(d),
                })
                .map(|d| d.design.clone())
        };
        let lightest = by_mass(|a, b| a < b).ok_or_else(|| Error::Internal("no design".into()))?;
        let heaviest = by_mass(|a, b| a > b).ok_or_else(|| Error::Internal("no design".into()))?;
        let cases = [
            ("minimum mass", lightest),
            ("maximum mass", heaviest),
            ("optimum", opt_design),
        ];
        let mut table6 = Vec::new();
        let mut table7 = Vec::new();
        let mut simulations = Vec::new();
        for (name, d) in cases {
            let masses = self.masses_of(&d)?;
            let outcome = model.simulate(&self.scale_of(&masses), true)?;
            let sim = self.simulation_out(
                &d,
                masses,
                outcome,
                self.drives.iter().map(|x| x.gains).collect(),
            );
            table6.push(Table6Row {
                case: name.to_string(),
                infill_pct: d.infill_pct,
                masses_kg: sim.design.masses_kg,
                actuator_avg_power_w: sim.actuators.iter().map(|a| a.avg_power_w).collect(),
                total_avg_power_w: sim.total_avg_power_w,
            });
            if let Some(p) = sim.total_avg_power_w.filter(|p| *p > 0.0) {
                let l = self
                    .battery
                    .life(p, sim.outcome.duration_s, self.steps_per_cycle)?;
                table7.push(Table7Row {
                    case: name.to_string(),
                    average_power_w: p,
                    battery_life_h: l.runtime_h,
                    gait_cycles: l.gait_cycles,
                    steps: l.steps,
                });
            }
            simulations.push(sim);
        }
        Ok((table6, table7, simulations))
    }
}

/// The constraint counts of [`LegCase::optimize`] (see [`OptimizationDetails`]).
struct Binding {
    excluded_lighter: Vec<(String, usize)>,
    violated_by: Vec<(String, usize)>,
    active_at_optimum: Vec<String>,
}

/// Every design's figures, in the space's row-major order (the exhaustive oracle evaluates the
/// same pure function), and how many of them needed the stepped engine.
fn every_design(problem: &LegProblem<'_>) -> Result<(Vec<DesignValues>, usize), Error> {
    let space = problem.space();
    let total = space
        .cardinality()
        .ok_or_else(|| Error::Internal("the infill space is not discrete".into()))?;
    let mut designs = Vec::with_capacity(total as usize);
    let mut x = vec![0.0; space.dim()];
    let mut stepped_designs = 0;
    for i in 0..total {
        space.point_at(i, &mut x);
        let v = problem.values(&x)?;
        stepped_designs += usize::from(v.stepped);
        designs.push(v);
    }
    Ok((designs, stepped_designs))
}

/// The PSO repeats against the exhaustive optimum: the best repeat (feasible first, then
/// lowest energy), how many found the optimum, and every repeat.
fn pso_summary(
    problem: &LegProblem<'_>,
    repeats: &RepeatOutcome,
    exhaustive: &ExhaustiveOutcome,
) -> Result<PsoSummary, Error> {
    let found = repeats.found(&exhaustive.best_x);
    let best_run = repeats
        .runs
        .iter()
        .min_by(|a, b| {
            let ka = (!a.feasible, a.best_value);
            let kb = (!b.feasible, b.best_value);
            ka.partial_cmp(&kb).unwrap_or(std::cmp::Ordering::Equal)
        })
        .ok_or_else(|| Error::Internal("no PSO repeat ran".into()))?;
    let runs = repeats
        .runs
        .iter()
        .map(|o| {
            let d = point(problem, &o.best_x, o.best_value, o.feasible);
            PsoRun {
                seed: o.seed,
                infill_pct: d.infill_pct,
                energy_j: d.energy_j,
                feasible: o.feasible,
                found_true_optimum: o.best_x == exhaustive.best_x,
                status: o.status.as_str().to_string(),
                evaluations: o.evaluations,
                objective_calls: o.objective_calls,
            }
        })
        .collect();
    Ok(PsoSummary {
        best: point(
            problem,
            &best_run.best_x,
            best_run.best_value,
            best_run.feasible,
        ),
        found_true_optimum: found,
        repeats: runs,
    })
}

impl LegOptimization {
    /// A plain sentence: how many designs are feasible (naming them when few) and which
    /// constraints exclude the others, with counts (computed from every design's figures).
    pub fn feasibility_sentence(&self) -> String {
        let d = &self.details;
        let feasible: Vec<String> = d
            .designs
            .iter()
            .filter(|v| v.feasible())
            .map(|v| v.design.label())
            .collect();
        let k = feasible.len();
        let named = if k == 0 {
            String::new()
        } else if k <= 3 {
            format!(" ({})", feasible.join(", "))
        } else {
            String::new()
        };
        let mut only = vec![0usize; CONSTRAINTS.len()];
        for v in d.designs.iter().filter(|v| !v.feasible()) {
            let bad: Vec<usize> = (0..CONSTRAINTS.len()).filter(|&c| v.g[c] > 0.0).collect();
            if let [c] = bad[..] {
                only[c] += 1;
            }
        }
        let others = if k == d.n_designs {
            "none is excluded".to_string()
        } else {
            let by: Vec<String> = d
                .violated_by
                .iter()
                .map(|(n, c)| {
                    let i = CONSTRAINTS.iter().position(|x| x == n).unwrap_or(0);
                    format!("{n} ({c} designs, {} by it alone)", only[i])
                })
                .collect();
            format!(
                "the other {} are excluded by: {}",
                d.n_designs - k,
                by.join(", ")
            )
        };
        // With one feasible design: how close it is to its tightest limit, and whether it is
        // the lightest (energy rises with mass, so every other design is heavier and worse).
        let why = match d.designs.iter().find(|v| v.feasible()) {
            Some(f) if k == 1 => {
                let (c, g) = [0usize, 1, 2, 4]
                    .iter()
                    .map(|&c| (c, f.g[c]))
                    .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
                let m: f64 = f.masses_kg.iter().sum();
                let lightest = d
                    .designs
                    .iter()
                    .all(|v| v.masses_kg.iter().sum::<f64>() >= m);
                format!(
                    " The feasible design{} uses {} % of its {} limit.",
                    if lightest { ", the lightest," } else { "" },
                    crate::report::fmt_num(100.0 * (1.0 + g), 4),
                    CONSTRAINTS[c]
                )
            }
            _ => String::new(),
        };
        format!(
            "{} of the {} designs {} feasible{named}; {others}.{why}",
            k,
            d.n_designs,
            if k == 1 { "is" } else { "are" }
        )
    }
}
