//! `limbkit leg pareto`: the Pareto front of the leg study over the paper's design space (the
//! two infill levels, and the pattern when `[optimize] patterns` offers several), by NSGA-II
//! ([`crate::optimize::Nsga2`]), with 2 or 3 of the objectives
//!
//! * `energy`: the electrical energy per gait cycle (J, seed001.eq27), as [`LegProblem`]
//!   evaluates it;
//! * `deflection`: the largest end-point deflection along any base axis over the cycle,
//!   `δχ = J K⁻¹ Jᵀ F` (seed001.eq21), reported in mm;
//! * `mass`: the device mass m1 + m2 + m3 of the three printed links from the infill table
//!   (kg, seed001.table3; the motors and gearboxes are the same for every design of this space
//!   and are not counted).
//!
//! Every constraint of the paper space stays a constraint ([`super::CONSTRAINTS`]: joint
//! torques, trajectory limits, the deflection limit, the simulation completing). The problem
//! ([`LegParetoProblem`]) maps its points onto [`LegProblem`]'s and evaluates them with
//! [`LegProblem::figures`]: one energy evaluation per design, nothing copied. Each front point
//! gets a study file: the base study with `[pareto] link1_infill`, `links23_infill`,
//! `[optimize] patterns` and `[design]` pinned to that design, so `limbkit leg pareto` on it
//! evaluates the one design (no search) to the same objective values, bit for bit.

use super::case::LegCase;
use super::problem::{CONSTRAINTS, LegProblem};
use super::spec::ParetoSpec;
use crate::actuator::LoadDisturbanceModel;
use crate::error::InvalidInput;
use crate::optimize::nsga2::Nsga2;
use crate::optimize::pso::Control;
use crate::optimize::space::{Point, Space, Variable};
use crate::optimize::{MultiProblem, Status};
use crate::report::OutputSet;
use crate::study::StudySource;
use crate::study::error::Error;
use crate::study::pareto::front::{
    self, DesignValue, FrontMeta, FrontPoint, ObjectiveInfo, ParetoStudyOutcome,
};

/// One objective of the leg front.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegObjective {
    /// Energy per gait cycle (J, seed001.eq27).
    Energy,
    /// Largest end-point deflection over the cycle (mm, seed001.eq21).
    Deflection,
    /// Mass of the three printed links, m1 + m2 + m3 (kg, seed001.table3).
    Mass,
}

impl LegObjective {
    /// The keys the study file names them by.
    pub const KEYS: [&'static str; 3] = ["energy", "deflection", "mass"];

    /// The objective's key, label and unit.
    pub fn info(&self) -> ObjectiveInfo {
        let (key, label, unit) = match self {
            LegObjective::Energy => ("energy", "energy per cycle", "J"),
            LegObjective::Deflection => ("deflection", "largest end-point deflection", "mm"),
            LegObjective::Mass => ("mass", "link mass m1 + m2 + m3", "kg"),
        };
        ObjectiveInfo {
            key: key.into(),
            label: label.into(),
            unit: unit.into(),
        }
    }
}

/// `[pareto]` after [`ParetoSpec::check`].
#[derive(Debug, Clone)]
pub struct CheckedPareto {
    /// The objectives, in the study file's order.
    pub objectives: Vec<LegObjective>,
    /// The NSGA-II settings (archiving on).
    pub nsga2: Nsga2,
    /// Indices into the shared infill levels of the link-1 levels searched.
    pub link1: Vec<usize>,
    /// Indices into the shared infill levels of the links-2-3 levels searched.
    pub links23: Vec<usize>,
}

fn infill_indices(
    field: &str,
    given: Option<&Vec<f64>>,
    levels: &[f64],
) -> Result<Vec<usize>, Error> {
    let Some(given) = given else {
        return Ok((0..levels.len()).collect());
    };
    if given.is_empty() {
        return Err(InvalidInput::new(field, "[]", "needs at least one infill level (%)").into());
    }
    let mut out: Vec<usize> = Vec::with_capacity(given.len());
    for (i, v) in given.iter().enumerate() {
        let f = format!("{field}[{i}]");
        let k = levels
            .iter()
            .position(|l| (l - v).abs() <= 1e-9)
            .ok_or_else(|| {
                InvalidInput::new(
                    &f,
                    v,
                    format!(
                        "is not an infill level of both tables (%): {}",
                        levels
                            .iter()
                            .map(|l| l.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })?;
        if out.contains(&k) {
            return Err(InvalidInput::new(&f, v, "is given twice").into());
        }
        out.push(k);
    }
    Ok(out)
}

impl ParetoSpec {
    /// Checks the section against the shared infill `levels` (%) of the study's tables.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the field: an unknown or repeated objective
    /// (`pareto.objectives[1]`), fewer than 2 or more than 3 objectives (`pareto.objectives`),
    /// an odd or too small population (`pareto.population`), generations out of range
    /// (`pareto.generations`), an infill not in both tables (`pareto.link1_infill[0]`).
    pub fn check(&self, levels: &[f64]) -> Result<CheckedPareto, Error> {
        let mut objectives = Vec::with_capacity(3);
        for (i, o) in self.objectives.iter().enumerate() {
            let f = format!("pareto.objectives[{i}]");
            let obj = match o.as_str() {
                "energy" => LegObjective::Energy,
                "deflection" => LegObjective::Deflection,
                "mass" => LegObjective::Mass,
                _ => {
                    return Err(InvalidInput::new(
                        &f,
                        o,
                        "expected \"energy\", \"deflection\" or \"mass\"",
                    )
                    .into());
                }
            };
            if objectives.contains(&obj) {
                return Err(InvalidInput::new(&f, o, "is named twice").into());
            }
            objectives.push(obj);
        }
        if !(2..=3).contains(&objectives.len()) {
            return Err(InvalidInput::new(
                "pareto.objectives",
                format!("{:?}", self.objectives),
                "expected 2 or 3 objectives of \"energy\", \"deflection\", \"mass\"",
            )
            .into());
        }
        let max_n = crate::limits::MAX_PARTICLES;
        if self.population < 4 || self.population % 2 != 0 || self.population > max_n {
            return Err(InvalidInput::new(
                "pareto.population",
                self.population,
                format!("must be even, from 4 to {max_n}"),
            )
            .into());
        }
        let max_g = crate::limits::MAX_GENERATIONS;
        if self.generations > max_g {
            return Err(InvalidInput::new(
                "pareto.generations",
                self.generations,
                format!("must be at most {max_g}"),
            )
            .into());
        }
        let nsga2 = Nsga2::builder()
            .population(self.population)
            .generations(self.generations)
            .archive(true)
            .build()?;
        Ok(CheckedPareto {
            objectives,
            nsga2,
            link1: infill_indices("pareto.link1_infill", self.link1_infill.as_ref(), levels)?,
            links23: infill_indices(
                "pareto.links23_infill",
                self.links23_infill.as_ref(),
                levels,
            )?,
        })
    }
}

/// The leg front's problem: the paper space restricted to `[pareto]`'s infill levels, the
/// chosen objectives, [`CONSTRAINTS`] as constraints; evaluated by [`LegProblem::figures`].
pub struct LegParetoProblem<'a> {
    inner: LegProblem<'a>,
    space: Space,
    /// Per infill variable: the inner level index of each of its levels.
    maps: [Vec<usize>; 2],
    objectives: Vec<LegObjective>,
}

impl std::fmt::Debug for LegParetoProblem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LegParetoProblem")
            .field("maps", &self.maps)
            .field("objectives", &self.objectives)
            .finish_non_exhaustive()
    }
}

impl<'a> LegParetoProblem<'a> {
    /// The problem of `inner` with the checked `[pareto]` section `p`.
    ///
    /// # Errors
    /// [`Error::Optimize`] for an invalid space (not expected).
    pub fn new(inner: LegProblem<'a>, p: &CheckedPareto) -> Result<Self, Error> {
        let levels = inner.infill_levels();
        let labels = |m: &[usize]| -> Vec<String> {
            m.iter().map(|&k| format!("{} %", levels[k])).collect()
        };
        let mut vars = vec![
            Variable::levels("link 1 infill", labels(&p.link1))?,
            Variable::levels("links 2-3 infill", labels(&p.links23))?,
        ];
        let patterns = inner.pattern_names();
        if patterns.len() > 1 {
            vars.push(Variable::levels("pattern", patterns)?);
        }
        Ok(Self {
            space: Space::new(vars)?,
            maps: [p.link1.clone(), p.links23.clone()],
            objectives: p.objectives.clone(),
            inner,
        })
    }

    /// The underlying paper-space problem.
    pub fn inner(&self) -> &LegProblem<'a> {
        &self.inner
    }

    /// The point of [`LegProblem`]'s space for decoded point `x` of this one.
    fn inner_point(&self, x: &[f64]) -> [f64; 3] {
        let mut y = [0.0; 3];
        for (k, m) in self.maps.iter().enumerate() {
            y[k] = m[x[k] as usize] as f64;
        }
        if x.len() > 2 {
            y[2] = x[2];
        }
        y
    }

    /// The objective values and constraint values of decoded point `x` (objectives in their
    /// report units: J, mm, kg; energy +∞ when the simulation diverged).
    ///
    /// # Errors
    /// As [`LegProblem::figures`].
    pub fn objectives_at(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) -> Result<(), Error> {
        let y = self.inner_point(x);
        let v = self.inner.figures(&y[..x.len()])?;
        for (fj, o) in f.iter_mut().zip(&self.objectives) {
            *fj = match o {
                LegObjective::Energy => v.energy_j.unwrap_or(f64::INFINITY),
                LegObjective::Deflection => v.max_deflection_m * 1e3,
                LegObjective::Mass => v.masses_kg.iter().sum(),
            };
        }
        g.copy_from_slice(&v.g);
        Ok(())
    }

    /// The design of decoded point `x` as the front table shows it.
    pub fn design_values(&self, x: &[f64]) -> Vec<DesignValue> {
        let d = self.inner.design_at(&self.inner_point(x)[..x.len()]);
        vec![
            DesignValue {
                name: "link 1 infill".into(),
                value: format!("{} %", d.infill_pct[0]),
            },
            DesignValue {
                name: "links 2-3 infill".into(),
                value: format!("{} %", d.infill_pct[1]),
            },
            DesignValue {
                name: "pattern".into(),
                value: d.pattern,
            },
        ]
    }
}

impl MultiProblem for LegParetoProblem<'_> {
    fn space(&self) -> &Space {
        &self.space
    }

    fn objectives(&self) -> usize {
        self.objectives.len()
    }

    fn constraints(&self) -> usize {
        CONSTRAINTS.len()
    }

    fn objective_name(&self, k: usize) -> String {
        self.objectives[k].info().key
    }

    fn constraint_name(&self, k: usize) -> String {
        CONSTRAINTS[k].to_string()
    }

    fn evaluate(&self, x: Point<'_>, f: &mut [f64], g: &mut [f64]) {
        if self.objectives_at(x.as_slice(), f, g).is_err() {
            f.fill(f64::INFINITY);
            g.fill(f64::INFINITY);
        }
    }
}

/// `table.key = value` for a dotted `path` of tables (created where missing).
fn set_path(doc: &mut toml::Table, path: &[&str], value: toml::Value) -> Result<(), Error> {
    let (last, tables) = path
        .split_last()
        .ok_or_else(|| Error::Internal("empty path".into()))?;
    let mut t = doc;
    for k in tables {
        t = t
            .entry(k.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| Error::Internal(format!("study key {k} is not a table")))?;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// The base study `src` with its design pinned to `infill` (%) and `pattern`: `[pareto]
/// link1_infill`/`links23_infill`, `[optimize] patterns` and `[design]`.
fn pinned_study(
    src: &StudySource,
    id: &str,
    infill: [f64; 2],
    pattern: &str,
) -> Result<String, Error> {
    let mut doc: toml::Table = toml::from_str(&src.text)
        .map_err(|e| Error::Internal(format!("re-reading the study: {e}")))?;
    let list = |v: f64| toml::Value::Array(vec![toml::Value::Float(v)]);
    let text = |s: &str| toml::Value::String(s.to_string());
    set_path(&mut doc, &["pareto", "link1_infill"], list(infill[0]))?;
    set_path(&mut doc, &["pareto", "links23_infill"], list(infill[1]))?;
    set_path(
        &mut doc,
        &["optimize", "patterns"],
        toml::Value::Array(vec![text(pattern)]),
    )?;
    let pair = toml::Value::Array(vec![
        toml::Value::Float(infill[0]),
        toml::Value::Float(infill[1]),
    ]);
    set_path(&mut doc, &["design", "infill"], pair)?;
    set_path(&mut doc, &["design", "pattern"], text(pattern))?;
    let body = toml::to_string(&doc).map_err(|e| Error::Internal(e.to_string()))?;
    Ok(format!(
        "# limbkit leg pareto: front point {id} of {}, pinned to {}/{} % {pattern} by [pareto]\n\
         # link1_infill/links23_infill and [optimize] patterns. `limbkit leg pareto` on this file\n\
         # evaluates that one design (same objectives); `limbkit leg simulate` simulates it.\n{body}",
        src.name, infill[0], infill[1]
    ))
}

impl LegCase {
    /// The Pareto front of `[pareto]`'s objectives over the paper space (see the module
    /// docs): NSGA-II with archiving, or the one design when every variable is pinned. `src`
    /// is the study file (for the front points' study files).
    ///
    /// # Errors
    /// [`Error::Invalid`] for a bad `[pareto]` section (naming the field), and as
    /// [`LegCase::optimize`] for the model.
    pub fn pareto(
        &self,
        src: &StudySource,
        control: Control<'_>,
    ) -> Result<ParetoStudyOutcome, Error> {
        let model =
            LoadDisturbanceModel::new(&self.chain, &self.trajectory, &self.drives, &self.settings)?;
        let inner = LegProblem::new(self, &model)?;
        let checked = self.pareto.check(inner.infill_levels())?;
        let problem = LegParetoProblem::new(inner, &checked)?;
        let single = problem.space.cardinality() == Some(1);
        let meta = |notes: Vec<String>| FrontMeta {
            study: "leg".into(),
            objectives: checked.objectives.iter().map(LegObjective::info).collect(),
            variables: problem
                .space
                .variables()
                .iter()
                .map(|v| format!("{} ({} levels)", v.name(), v.count().unwrap_or(0)))
                .collect(),
            population: checked.nsga2.population(),
            notes,
        };
        let notes = self.pareto_notes(src, &checked)?;
        if single {
            // Every variable pinned: the one design, evaluated without a search.
            let x = vec![0.0; problem.space.dim()];
            let (mut f, mut g) = (vec![0.0; problem.objectives()], [0.0; CONSTRAINTS.len()]);
            problem.objectives_at(&x, &mut f, &mut g)?;
            let violated: Vec<String> = CONSTRAINTS
                .iter()
                .zip(&g)
                .filter(|(_, v)| **v > 0.0)
                .map(|(n, _)| n.to_string())
                .collect();
            let point = self.front_point(src, &problem, "p01".into(), &x, f)?;
            return ParetoStudyOutcome::single(meta(notes), point, &violated);
        }
        let run = checked
            .nsga2
            .minimize_with(&problem, self.pareto.seed, control)?;
        if run.status == Status::NoFeasiblePoint {
            return Err(InvalidInput::new(
                "pareto",
                "",
                format!(
                    "no design of the {} evaluated meets every constraint ({}); relax [optimize] torque_limit or deflection_limit, or widen the infill levels",
                    run.evaluations,
                    CONSTRAINTS.join(", ")
                ),
            )
            .into());
        }
        let mut points = Vec::with_capacity(run.front.len());
        for (i, ind) in run.front.iter().enumerate() {
            let id = format!("p{:02}", i + 1);
            points.push(self.front_point(src, &problem, id, &ind.x, ind.f.clone())?);
        }
        let mut notes = notes;
        if run.front.len() == 1 {
            notes.push(format!(
                "Only one design of the front: of the {} designs evaluated, {} met every constraint (repeats counted).",
                run.archive.len(),
                run.archive.iter().filter(|a| a.feasible).count()
            ));
        }
        ParetoStudyOutcome::from_run(meta(notes), &run, points)
    }

    /// The front point `id` of decoded point `x` with objectives `f`, and its study file.
    fn front_point(
        &self,
        src: &StudySource,
        problem: &LegParetoProblem<'_>,
        id: String,
        x: &[f64],
        f: Vec<f64>,
    ) -> Result<FrontPoint, Error> {
        let d = problem.inner.design_at(&problem.inner_point(x)[..x.len()]);
        Ok(FrontPoint {
            study_text: pinned_study(src, &id, d.infill_pct, &d.pattern)?,
            study_file: format!("studies/{id}.toml"),
            design: problem.design_values(x),
            objectives: f,
            id,
        })
    }

    /// What the reader of the front should know.
    fn pareto_notes(&self, src: &StudySource, p: &CheckedPareto) -> Result<Vec<String>, Error> {
        let o = &self.optimize;
        let mut notes = vec![format!(
            "Design space: seed 001's paper space (the two infill levels{}) with the study's one motor ({}) and gear ratio; `leg pareto` does not search the drive space (gear ratio and motor per joint) of `[optimize] space`.",
            if o.patterns.len() > 1 {
                " and the pattern"
            } else {
                ""
            },
            self.motor_label
        )];
        notes.push(format!(
            "Every constraint of that space stays a constraint: joint torques within {} N m, the trajectory within the joint limits, the end-point deflection within {} mm (also when it is an objective), the simulation completing.",
            o.torque_limit
                .iter()
                .map(|t| crate::report::fmt_num(t.si(), 4))
                .collect::<Vec<_>>()
                .join(", "),
            crate::report::fmt_num(o.deflection_limit.si() * 1e3, 4)
        ));
        if p.objectives.contains(&LegObjective::Mass) {
            notes.push("Mass: the three printed links' masses from the infill table (m1 of link 1's infill, m2 = m3 of links 2-3's; seed 001 Table 3); the motors and gearboxes, the same for every design here, are not counted.".into());
        }
        let study = super::spec::load(src)?;
        if !study.files().is_empty() {
            notes.push("The study names files relative to it; the front points' study files (in studies/) name them as written.".into());
        }
        Ok(notes)
    }
}

/// The output files of a leg front ([`front::outputs`]: summary, front table, study files,
/// plots, `report.html` with the study file `src` at its end).
///
/// # Errors
/// As [`front::outputs`].
pub fn pareto_outputs(o: &ParetoStudyOutcome, src: &StudySource) -> Result<OutputSet, Error> {
    front::outputs(o, Vec::new(), &src.name, &src.text)
}
