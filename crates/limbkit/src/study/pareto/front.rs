//! The Pareto front of a study (`limbkit knee pareto`, `limbkit leg pareto`) as a designer reads
//! it: each front point with its design, its objective values and a study file that re-runs it;
//! the hypervolume over generations; scatter plots of every pair of objectives with the front
//! highlighted; `report.html`.
//!
//! The studies build a [`ParetoStudyOutcome`] from their NSGA-II run
//! ([`ParetoStudyOutcome::from_run`]) and hand it to [`outputs`]. The hypervolume
//! (`limbkit.nsga2.hypervolume`, normalised: `limbkit.pareto.normalised`) of a study's front
//! is measured in normalised objectives:
//! f'_j = (f_j − z*_j)/(z^nad_j − z*_j), with the ideal z* and the nadir z^nad of the final
//! front (a span of 0 is taken as max(|z*_j|, 1) so a single point still normalises), against
//! the reference point 1.1 in every objective (the ZDT convention). The same normalisation is
//! applied to every generation's first front, so the history shows how the run approached the
//! front it ended with; points beyond the reference add nothing. Hypervolumes are defined for 2
//! or 3 objectives only; the studies accept no more.

use serde::Serialize;

use crate::optimize::Status;
use crate::optimize::hypervolume;
use crate::optimize::nsga2::{Archived, Nsga2Outcome};
use crate::report::OutputSet;
use crate::report::html::{Report, Section, Table, escape, fmt_num};
use crate::report::plot::{Axis, Figure, Series, Style};
use crate::study::error::Error;

/// The reference point of the normalised hypervolume, in every objective.
pub const REFERENCE: f64 = 1.1;

/// One objective of a study's front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObjectiveInfo {
    /// The key the study file names it by (`energy`, `mass`, …).
    pub key: String,
    /// What it is, for tables and axes (`battery energy per stride`).
    pub label: String,
    /// Its unit (`J`, `kg`, `deg`, `1`).
    pub unit: String,
}

impl ObjectiveInfo {
    /// The CSV column name: `key_unit` (`energy_j`, `mass_kg`; a dimensionless one: `key`).
    pub fn column(&self) -> String {
        let u: String = self
            .unit
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect::<String>()
            .to_lowercase();
        if self.unit == "1" || u.is_empty() {
            self.key.clone()
        } else {
            format!("{}_{u}", self.key)
        }
    }
}

/// One design variable of a front point, as text with its unit (`"41.3 mm"`, `"maxon_…"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignValue {
    /// The variable's name (the study file's key: `r2`, `belt.ratio`, `motor.catalog`).
    pub name: String,
    /// Its value, with a unit where it has one.
    pub value: String,
}

/// One design of the front.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontPoint {
    /// Its id (`p01`, … in front order: sorted by the first objective).
    pub id: String,
    /// The design.
    pub design: Vec<DesignValue>,
    /// Objective values, in the outcome's `objectives` order and units.
    pub objectives: Vec<f64>,
    /// The output file holding the study file that re-runs this design (`studies/p01.toml`).
    pub study_file: String,
    /// That study file's text.
    #[serde(skip)]
    pub study_text: String,
}

/// The hypervolume after one generation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HypervolumePoint {
    /// Generation (0 = the initial population).
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: u64,
    /// Normalised hypervolume of that generation's feasible first front (0 when none).
    pub hypervolume: f64,
}

/// A study's Pareto front, as `--format json` prints it and [`outputs`] writes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoStudyOutcome {
    /// The study (`knee`, `leg`).
    pub study: String,
    /// The objectives, all minimised.
    pub objectives: Vec<ObjectiveInfo>,
    /// The design variables searched (names with their ranges or levels).
    pub variables: Vec<String>,
    /// Population size.
    pub population: usize,
    /// Generations run.
    pub generations: usize,
    /// The run's seed.
    pub seed: u64,
    /// Evaluations.
    pub evaluations: u64,
    /// Why the run ended.
    pub status: Status,
    /// Designs evaluated, and how many of them met every constraint.
    pub evaluated: usize,
    /// Feasible designs among them.
    pub feasible: usize,
    /// The front, sorted by the first objective.
    pub front: Vec<FrontPoint>,
    /// Ideal point of the front (each objective's smallest value, its unit).
    pub ideal: Vec<f64>,
    /// Nadir point of the front (each objective's largest value on the front).
    pub nadir: Vec<f64>,
    /// The normalised hypervolume's reference point ([`REFERENCE`] in every objective).
    pub reference_point: Vec<f64>,
    /// Normalised hypervolume of the final front.
    pub hypervolume: f64,
    /// Normalised hypervolume of each generation's first front.
    pub hypervolume_history: Vec<HypervolumePoint>,
    /// What the reader should know (constraints applied, models behind an objective, …).
    pub notes: Vec<String>,
    /// Wall time of the run (ms).
    pub elapsed_ms: f64,
    /// Every evaluated design's objectives (for the scatter plots and `evaluated.csv`).
    #[serde(skip)]
    pub archive: Vec<Archived>,
}

/// What the study says about its run, for [`ParetoStudyOutcome::from_run`].
#[derive(Debug, Clone)]
pub struct FrontMeta {
    /// The study (`knee`, `leg`).
    pub study: String,
    /// The objectives.
    pub objectives: Vec<ObjectiveInfo>,
    /// The design variables searched.
    pub variables: Vec<String>,
    /// Population size.
    pub population: usize,
    /// Notes for the report.
    pub notes: Vec<String>,
}

/// (z*, z^nad − z*) of `points`, a span of 0 taken as max(|z*|, 1).
fn normalisation(points: &[Vec<f64>], m: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut lo = vec![f64::INFINITY; m];
    let mut hi = vec![f64::NEG_INFINITY; m];
    for p in points {
        for j in 0..m {
            lo[j] = lo[j].min(p[j]);
            hi[j] = hi[j].max(p[j]);
        }
    }
    if points.is_empty() {
        return (vec![0.0; m], vec![0.0; m], vec![1.0; m]);
    }
    let span = lo
        .iter()
        .zip(&hi)
        .map(|(l, h)| if h > l { h - l } else { l.abs().max(1.0) })
        .collect();
    (lo, hi, span)
}

/// The normalised hypervolume of `points` (2 or 3 objectives) for ideal `lo` and spans `span`.
///
/// # Errors
/// [`Error::Optimize`] for a non-finite point or more than 3 objectives.
pub fn normalised_hypervolume(points: &[Vec<f64>], lo: &[f64], span: &[f64]) -> Result<f64, Error> {
    let norm: Vec<Vec<f64>> = points
        .iter()
        .map(|p| {
            p.iter()
                .zip(lo.iter().zip(span))
                .map(|(v, (l, s))| (v - l) / s)
                .collect()
        })
        .collect();
    Ok(hypervolume(&norm, &vec![REFERENCE; lo.len()])?)
}

impl ParetoStudyOutcome {
    /// The outcome of an NSGA-II run `run` (run with archiving on, so its history of fronts is
    /// there) whose front designs are `front` (one per `run.front` individual, in its order).
    ///
    /// # Errors
    /// [`Error::Internal`] when `front` does not match the run's front; [`Error::Optimize`]
    /// for more than 3 objectives.
    pub fn from_run(
        meta: FrontMeta,
        run: &Nsga2Outcome,
        front: Vec<FrontPoint>,
    ) -> Result<Self, Error> {
        if front.len() != run.front.len() {
            return Err(Error::Internal(format!(
                "{} front designs for a front of {}",
                front.len(),
                run.front.len()
            )));
        }
        let m = meta.objectives.len();
        let pts = run.front_objectives();
        let (ideal, nadir, span) = normalisation(&pts, m);
        let hypervolume_history = run
            .fronts
            .iter()
            .zip(&run.history)
            .map(|(f, h)| {
                Ok(HypervolumePoint {
                    generation: h.generation,
                    evaluations: h.evaluations,
                    hypervolume: normalised_hypervolume(f, &ideal, &span)?,
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(Self {
            study: meta.study,
            objectives: meta.objectives,
            variables: meta.variables,
            population: meta.population,
            generations: run.generations,
            seed: run.seed,
            evaluations: run.evaluations,
            status: run.status,
            evaluated: run.archive.len(),
            feasible: run.archive.iter().filter(|a| a.feasible).count(),
            hypervolume: normalised_hypervolume(&pts, &ideal, &span)?,
            front,
            ideal,
            nadir,
            reference_point: vec![REFERENCE; m],
            hypervolume_history,
            notes: meta.notes,
            elapsed_ms: run.elapsed.as_secs_f64() * 1e3,
            archive: run.archive.clone(),
        })
    }

    /// The outcome of a study whose every design variable is pinned: the one design `point`,
    /// evaluated without a search, and the constraints it violates (`violated`, by name; the
    /// point is then reported with a note, not hidden).
    ///
    /// # Errors
    /// [`Error::Optimize`] for more than 3 objectives.
    pub fn single(meta: FrontMeta, point: FrontPoint, violated: &[String]) -> Result<Self, Error> {
        let m = meta.objectives.len();
        let finite = point.objectives.iter().all(|v| v.is_finite());
        let feasible = finite && violated.is_empty();
        let pts = vec![point.objectives.clone()];
        let (ideal, nadir, span) = normalisation(&pts, m);
        let mut notes = meta.notes;
        notes.insert(
            0,
            "The study pins every design variable: its one design was evaluated, with no search."
                .into(),
        );
        if !feasible {
            notes.insert(
                1,
                format!(
                    "This design is not feasible: {}.",
                    if finite {
                        format!("it violates {}", violated.join(", "))
                    } else {
                        "the drive cannot follow the gait with it".into()
                    }
                ),
            );
        }
        Ok(Self {
            study: meta.study,
            objectives: meta.objectives,
            variables: meta.variables,
            population: 1,
            generations: 0,
            seed: 0,
            evaluations: 1,
            status: Status::MaxGenerations,
            evaluated: 1,
            feasible: usize::from(feasible),
            hypervolume: if finite {
                normalised_hypervolume(&pts, &ideal, &span)?
            } else {
                0.0
            },
            archive: vec![Archived {
                generation: 0,
                f: point.objectives.clone(),
                feasible,
            }],
            front: vec![point],
            ideal,
            nadir,
            reference_point: vec![REFERENCE; m],
            hypervolume_history: Vec::new(),
            notes,
            elapsed_ms: 0.0,
        })
    }

    /// The front as a table: id, design values, objective values (to `sig` significant
    /// digits, all of them with `None`), study file.
    pub fn front_table(&self, sig: Option<usize>) -> Table {
        let mut header = vec!["point".to_string()];
        if let Some(p) = self.front.first() {
            header.extend(p.design.iter().map(|d| d.name.clone()));
        }
        header.extend(self.objectives.iter().map(|o| o.column()));
        header.push("study_file".into());
        let mut t = Table::new(header);
        for p in &self.front {
            let mut row = vec![p.id.clone()];
            row.extend(p.design.iter().map(|d| d.value.clone()));
            row.extend(p.objectives.iter().map(|&v| match sig {
                Some(n) => fmt_num(v, n),
                None => format!("{v}"),
            }));
            row.push(p.study_file.clone());
            t.push(row);
        }
        t
    }

    /// The scatter plot of objectives `a` and `b`: every evaluated feasible design, the
    /// infeasible ones near them (within half the feasible designs' span around them, so a few
    /// far-off failures do not squeeze the front into a corner; all of them when the feasible
    /// designs span nothing), and the front highlighted; the legend where it hides fewest points.
    pub fn scatter(&self, a: usize, b: usize) -> Figure {
        let (oa, ob) = (&self.objectives[a], &self.objectives[b]);
        let finite = |r: &&Archived| r.f[a].is_finite() && r.f[b].is_finite();
        let window = |k: usize| {
            let (lo, hi) = self
                .archive
                .iter()
                .filter(finite)
                .filter(|r| r.feasible)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| {
                    (l.min(r.f[k]), h.max(r.f[k]))
                });
            // No feasible design, or all at one value (a single feasible design): every
            // infeasible one is shown, so the plot says where the constraints cut.
            if lo >= hi {
                return (f64::NEG_INFINITY, f64::INFINITY);
            }
            let span = (hi - lo).max(1e-9 * hi.abs().max(1e-300));
            (lo - 0.5 * span, hi + 0.5 * span)
        };
        let (wa, wb) = (window(a), window(b));
        let inside =
            |r: &&Archived| (wa.0..=wa.1).contains(&r.f[a]) && (wb.0..=wb.1).contains(&r.f[b]);
        let pick = |feasible: bool| -> (Vec<f64>, Vec<f64>) {
            self.archive
                .iter()
                .filter(finite)
                .filter(|r| r.feasible == feasible)
                .filter(inside)
                .map(|r| (r.f[a], r.f[b]))
                .unzip()
        };
        let (fx, fy) = pick(true);
        let (ix, iy) = pick(false);
        let mut front: Vec<(f64, f64)> = self
            .front
            .iter()
            .map(|p| (p.objectives[a], p.objectives[b]))
            .collect();
        front.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
        let (px, py): (Vec<f64>, Vec<f64>) = front.into_iter().unzip();
        let mut fig = Figure::new(
            format!("scatter_{}_{}", oa.key, ob.key),
            format!("{} against {}", ob.label, oa.label),
            Axis::new(&oa.label, unit_text(&oa.unit)),
            Axis::new(&ob.label, unit_text(&ob.unit)),
        );
        if !ix.is_empty() {
            fig = fig.with_series_in(
                Series::line(
                    if wa.0.is_finite() && wb.0.is_finite() {
                        "evaluated, infeasible (near the feasible)"
                    } else {
                        "evaluated, infeasible"
                    },
                    ix,
                    iy,
                )
                .with_style(Style::Points),
                // Pale, so the front (vermilion) stands out also on top of many of them.
                (240, 210, 160),
            );
        }
        if !fx.is_empty() {
            fig = fig.with_series_in(
                Series::line("evaluated, feasible", fx, fy).with_style(Style::Points),
                (170, 170, 170),
            );
        }
        fig.with_legend_where_empty().with_series_in(
            Series::line(
                if self.objectives.len() > 2 {
                    "Pareto front (all objectives), projected"
                } else {
                    "Pareto front"
                },
                px,
                py,
            )
            .with_style(if self.objectives.len() > 2 {
                Style::Points
            } else {
                Style::LinePoints
            }),
            (213, 94, 0),
        )
    }

    /// The normalised hypervolume over generations.
    pub fn hypervolume_figure(&self) -> Figure {
        let x = self
            .hypervolume_history
            .iter()
            .map(|h| h.generation as f64)
            .collect();
        let y = self
            .hypervolume_history
            .iter()
            .map(|h| h.hypervolume)
            .collect();
        Figure::new(
            "hypervolume",
            "Hypervolume of the first front over generations (normalised to the final front)",
            Axis::new("generation", ""),
            Axis::new("hypervolume", "1"),
        )
        .with_series(Series::line("first front", x, y).with_style(Style::LinePoints))
    }

    /// Every evaluated design: generation, feasible (0/1), objective values.
    pub fn evaluated_csv(&self) -> String {
        let mut t = Table::new(
            ["generation".to_string(), "feasible".to_string()]
                .into_iter()
                .chain(self.objectives.iter().map(|o| o.column())),
        );
        for a in &self.archive {
            t.push(
                [a.generation.to_string(), u8::from(a.feasible).to_string()]
                    .into_iter()
                    .chain(a.f.iter().map(|v| format!("{v}"))),
            );
        }
        t.to_csv()
    }
}

fn unit_text(u: &str) -> &str {
    if u == "1" { "" } else { u }
}

fn plot(e: crate::report::plot::PlotError) -> Error {
    Error::Internal(format!("plot: {e}"))
}

/// The output files: `summary.json`, `front.csv`, `studies/<id>.toml` (one per front point),
/// `evaluated.csv`, `hypervolume.csv`, `hypervolume.svg/png`, `scatter_<a>_<b>.svg/png` for
/// each pair of objectives, and `report.html` (with `extra` sections after the front, and the
/// study file `study_name`/`study_text` at its end).
///
/// # Errors
/// [`Error::Internal`] if a figure cannot be drawn or the summary cannot be serialised.
pub fn outputs(
    o: &ParetoStudyOutcome,
    extra: Vec<Section>,
    study_name: &str,
    study_text: &str,
) -> Result<OutputSet, Error> {
    let mut set = OutputSet::new();
    let summary = serde_json::to_string_pretty(o).map_err(|e| Error::Internal(e.to_string()))?;
    set.add("summary.json", summary + "\n")?;
    set.add("front.csv", o.front_table(None).to_csv())?;
    for p in &o.front {
        set.add(&p.study_file, p.study_text.clone())?;
    }
    set.add("evaluated.csv", o.evaluated_csv())?;
    let mut hv = Table::new(["generation", "evaluations", "hypervolume"]);
    for h in &o.hypervolume_history {
        hv.push([
            h.generation.to_string(),
            h.evaluations.to_string(),
            format!("{}", h.hypervolume),
        ]);
    }
    set.add("hypervolume.csv", hv.to_csv())?;
    let mut figures = Vec::new();
    let m = o.objectives.len();
    for a in 0..m {
        for b in a + 1..m {
            figures.push(o.scatter(a, b));
        }
    }
    if o.hypervolume_history.len() > 1 {
        figures.push(o.hypervolume_figure());
    }
    for f in &figures {
        set.add(format!("{}.svg", f.id), f.svg().map_err(plot)?)?;
        set.add(format!("{}.png", f.id), f.png().map_err(plot)?)?;
    }
    set.add(
        "report.html",
        report(o, &figures, extra, study_name, study_text)?,
    )?;
    Ok(set)
}

fn report(
    o: &ParetoStudyOutcome,
    figures: &[Figure],
    extra: Vec<Section>,
    study_name: &str,
    study_text: &str,
) -> Result<String, Error> {
    let names: Vec<String> = o
        .objectives
        .iter()
        .map(|x| format!("{} ({})", x.label, x.unit))
        .collect();
    let mut s = Section::new("Run").paragraph(format!(
        "NSGA-II over {} (population {}, {} generations, seed {}; status {}): {} designs evaluated, {} met every constraint; {} on the front of {}, all minimised.",
        o.variables.join(", "),
        o.population,
        o.generations,
        o.seed,
        o.status.as_str(),
        o.evaluated,
        o.feasible,
        o.front.len(),
        names.join(", ")
    ));
    s = s.paragraph(format!(
        "Hypervolume {} of the final front, normalised by its ideal and nadir points (reference {} in every objective); each generation's front is measured the same way below.",
        fmt_num(o.hypervolume, 4),
        REFERENCE
    ));
    for n in &o.notes {
        s = s.paragraph(n.clone());
    }
    let f = Section::new("The front").table(
        format!(
            "Each design of the front; studies/<point>.toml re-runs it (`limbkit {} pareto studies/<point>.toml` gives the same objectives)",
            escape(&o.study)
        ),
        o.front_table(Some(5)),
    );
    let mut p = Section::new("Plots");
    for fig in figures {
        p = p.figure(fig).map_err(plot)?;
    }
    let mut r = Report::new(
        format!("limbkit {} pareto", o.study),
        format!(
            "limbkit {}: Pareto front by NSGA-II",
            env!("CARGO_PKG_VERSION")
        ),
    )
    .section(s)
    .section(p)
    .section(f);
    for e in extra {
        r = r.section(e);
    }
    Ok(r.with_study_file(study_name, study_text).to_html())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalised_hypervolume_by_hand() {
        // Front (1, 3), (2, 2), (3, 1): ideal (1, 1), span (2, 2); normalised (0, 1),
        // (0.5, 0.5), (1, 0) against (1.1, 1.1). The staircase by hand: x in [0, 0.5) covers
        // y in [1, 1.1): 0.5 × 0.1; [0.5, 1): [0.5, 1.1): 0.5 × 0.6; [1, 1.1): [0, 1.1):
        // 0.1 × 1.1. Sum 0.05 + 0.3 + 0.11 = 0.46.
        let pts = vec![vec![1.0, 3.0], vec![2.0, 2.0], vec![3.0, 1.0]];
        let (lo, hi, span) = normalisation(&pts, 2);
        assert_eq!(lo, vec![1.0, 1.0]);
        assert_eq!(hi, vec![3.0, 3.0]);
        let hv = normalised_hypervolume(&pts, &lo, &span).unwrap();
        assert!((hv - 0.46).abs() < 1e-12, "{hv}");
        // One point: span max(|z*|, 1), the point at the origin: 1.1².
        let one = vec![vec![5.0, 0.2]];
        let (lo, _, span) = normalisation(&one, 2);
        assert_eq!(span, vec![5.0, 1.0]);
        let hv = normalised_hypervolume(&one, &lo, &span).unwrap();
        assert!((hv - 1.21).abs() < 1e-12);
    }

    #[test]
    fn column_names_carry_units() {
        let o = |k: &str, u: &str| ObjectiveInfo {
            key: k.into(),
            label: k.into(),
            unit: u.into(),
        };
        assert_eq!(o("energy", "J").column(), "energy_j");
        assert_eq!(o("deflection", "mm").column(), "deflection_mm");
        assert_eq!(o("torque_utilisation", "1").column(), "torque_utilisation");
    }
}
