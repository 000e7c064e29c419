//! The four-bar synthesis study's tables, figures and output files: the runs, the best design
//! next to Table 5 (seed000.table5) under the same objective, the fit over the gait cycle, the
//! convergence over the repeats, and the best linkage's analysis files.

use super::analyze;
use super::synthesize::{DesignRecord, SynthesisOutcome};
use crate::mechanism::fourbar::draw;
use crate::mechanism::fourbar::fit::Objective;
use crate::report::{
    Axis, Band, Block, Figure, OutputSet, Report, Section, Series, Style, Table, fmt_num,
};
use crate::study::StudySource;
use crate::study::error::Error;

impl SynthesisOutcome {
    /// Per-run results: seed, objective (in `objective_unit`), feasibility, dimensions.
    pub fn runs_table(&self) -> Table {
        let objective = format!("objective_{}", self.objective_unit.to_lowercase());
        let mut t = Table::new([
            "seed",
            objective.as_str(),
            "feasible",
            "status",
            "r1_mm",
            "r2_mm",
            "r3_mm",
            "rb_mm",
            "theta0_deg",
            "phase0_deg",
        ]);
        for r in &self.runs {
            t.push([
                r.seed.to_string(),
                fmt_num(r.best_objective.unwrap_or(f64::NAN), 5),
                r.feasible.to_string(),
                r.status.clone(),
                fmt_num(r.linkage.r1_mm, 5),
                fmt_num(r.linkage.r2_mm, 5),
                fmt_num(r.linkage.r3_mm, 5),
                fmt_num(r.linkage.rb_mm, 5),
                fmt_num(r.linkage.theta0_rad.to_degrees(), 5),
                fmt_num(r.phase0_rad.to_degrees(), 5),
            ]);
        }
        t
    }

    /// The best design next to Table 5: dimensions, errors, constraints.
    pub fn comparison_table(&self) -> Table {
        let mut t = Table::new(["quantity", "unit", "best linkage", "Table 5 (best phase)"]);
        let (b, p) = (&self.best, &self.table5);
        let row = |t: &mut Table, q: &str, u: &str, f: &dyn Fn(&DesignRecord) -> String| {
            t.push([q.to_string(), u.to_string(), f(b), f(p)]);
        };
        row(&mut t, "r1", "mm", &|d| fmt_num(d.linkage.r1_mm, 5));
        row(&mut t, "r2", "mm", &|d| fmt_num(d.linkage.r2_mm, 5));
        row(&mut t, "r3", "mm", &|d| fmt_num(d.linkage.r3_mm, 5));
        row(&mut t, "rb", "mm", &|d| fmt_num(d.linkage.rb_mm, 5));
        row(&mut t, "θ0", "deg", &|d| {
            fmt_num(d.linkage.theta0_rad.to_degrees(), 5)
        });
        row(&mut t, "φ0 (crank at heel strike)", "deg", &|d| {
            fmt_num(d.phase0_rad.to_degrees(), 5)
        });
        row(&mut t, "Grashof class", "", &|d| d.grashof_class.clone());
        row(&mut t, "objective", self.objective_unit, &|d| {
            fmt_num(d.objective.unwrap_or(f64::NAN), 5)
        });
        row(&mut t, "RMS knee error", "deg", &|d| {
            fmt_num(d.rms_error_deg, 4)
        });
        row(&mut t, "largest knee error", "deg", &|d| {
            fmt_num(d.max_error_deg, 4)
        });
        row(&mut t, "transmission angle range", "deg", &|d| {
            d.mu_range_deg.map_or_else(
                || "—".into(),
                |(a, b)| format!("{} – {}", fmt_num(a, 4), fmt_num(b, 4)),
            )
        });
        row(&mut t, "min |τ_knee/τ1| in stance", "1", &|d| {
            d.stance_torque_ratio_min
                .map_or_else(|| "∞".into(), |v| fmt_num(v, 4))
        });
        for (k, c) in b.constraints.iter().enumerate() {
            let name = c.name;
            row(&mut t, &format!("g{}: {name}", k + 1), "≤ 0", &|d| {
                let c = &d.constraints[k];
                format!(
                    "{} ({})",
                    fmt_num(c.value, 4),
                    if c.met { "met" } else { "violated" }
                )
            });
        }
        row(&mut t, "feasible", "", &|d| d.feasible.to_string());
        t
    }

    /// Knee angle over the gait cycle: target mean ± SD, best linkage, Table 5.
    pub fn fit_table(&self) -> Table {
        let mut t = Table::new([
            "gait_cycle_pct",
            "target_knee_deg",
            "target_sd_deg",
            "best_knee_deg",
            "table5_knee_deg",
        ]);
        let f = |v: Option<f64>| v.map_or_else(String::new, |x| format!("{:.6}", x.to_degrees()));
        for (k, p) in self.target.phase.iter().enumerate() {
            t.push([
                format!("{:.4}", p * 100.0),
                format!("{:.6}", self.target.knee[k].to_degrees()),
                f(self.target.sd.as_ref().map(|s| s[k])),
                f(self.best.knee[k]),
                f(self.table5.knee[k]),
            ]);
        }
        t
    }

    /// The fit over the gait cycle.
    pub fn fit_figure(&self) -> Figure {
        let pct: Vec<f64> = self.target.phase.iter().map(|p| p * 100.0).collect();
        let mean: Vec<f64> = self.target.knee.iter().map(|q| q.to_degrees()).collect();
        let mut fig = Figure::new(
            "knee_fit",
            format!(
                "Knee angle over the gait cycle: best linkage (RMS {}°) vs target",
                fmt_num(self.best.rms_error_deg, 3)
            ),
            Axis::new("gait cycle", "%"),
            Axis::new("knee angle (flexion +)", "deg"),
        );
        if let Some(sd) = &self.target.sd {
            fig = fig.with_band(Band {
                name: "target ± 1 SD".into(),
                x: pct.clone(),
                lo: mean
                    .iter()
                    .zip(sd)
                    .map(|(m, s)| m - s.to_degrees())
                    .collect(),
                hi: mean
                    .iter()
                    .zip(sd)
                    .map(|(m, s)| m + s.to_degrees())
                    .collect(),
            });
        }
        let curve = |v: &[Option<f64>]| {
            v.iter()
                .map(|q| q.map_or(f64::NAN, f64::to_degrees))
                .collect::<Vec<f64>>()
        };
        fig.with_series(Series::line("target mean", pct.clone(), mean))
            .with_series(Series::line(
                format!(
                    "best linkage (RMS {}°)",
                    fmt_num(self.best.rms_error_deg, 3)
                ),
                pct.clone(),
                curve(&self.best.knee),
            ))
            .with_series(
                Series::line(
                    format!(
                        "Table 5, best phase (RMS {}°)",
                        fmt_num(self.table5.rms_error_deg, 3)
                    ),
                    pct,
                    curve(&self.table5.knee),
                )
                .with_style(Style::Dashed),
            )
    }

    /// Convergence over the repeats: median and spread of the best objective per generation.
    pub fn convergence_figure(&self) -> Figure {
        self.repeats.convergence_figure(
            "convergence",
            &format!(
                "PSO convergence over {} runs ({} evaluations each)",
                self.runs.len(),
                self.evaluations_per_run
            ),
            Axis::new("best objective", self.objective_unit),
            &|v| v * self.objective.to_report(),
        )
    }

    /// `summary.json`, `fit.csv`, `runs.csv`, `convergence.csv`, the fit and convergence plots,
    /// the best linkage's curves, plots, drawing and dimensions, and `report.html`.
    ///
    /// # Errors
    /// [`Error::Internal`] if a figure cannot be drawn.
    pub fn outputs(&self, src: &StudySource) -> Result<OutputSet, Error> {
        let internal = |e: &dyn std::fmt::Display| Error::Internal(e.to_string());
        let mut set = OutputSet::new();
        let json = serde_json::to_string_pretty(self).map_err(|e| internal(&e))?;
        set.add("summary.json", json + "\n")?;
        set.add("fit.csv", self.fit_table().to_csv())?;
        set.add("runs.csv", self.runs_table().to_csv())?;
        set.add(
            "convergence.csv",
            self.repeats
                .convergence_table(if self.objective == Objective::Energy {
                    "best_objective_j"
                } else {
                    "best_objective_rad"
                })
                .to_csv(),
        )?;
        set.add("comparison.csv", self.comparison_table().to_csv())?;
        let fit = self.fit_figure();
        let conv = self.convergence_figure();
        for f in [&fit, &conv] {
            set.add(format!("{}.svg", f.id), f.svg().map_err(|e| internal(&e))?)?;
            set.add(format!("{}.png", f.id), f.png().map_err(|e| internal(&e))?)?;
        }
        let linkage = analyze::outputs(&self.analysis)?;
        for name in linkage.names() {
            if name == "summary.json" || name == "report.html" {
                continue;
            }
            if let Some(bytes) = linkage.get(name) {
                set.add(format!("best_{name}"), bytes.to_vec())?;
            }
        }
        let drawing = draw::LinkageDrawing::over_knee_range(&self.analysis.knee_linkage, 5);
        let mut linkage_section = Section::new("Best linkage")
            .paragraph(self.analysis.summary_text())
            .table("Dimensions and ranges", self.analysis.dimension_table());
        linkage_section.blocks.push(Block::Svg {
            caption: "The best linkage at five poses over its knee range (ground frame, mm)".into(),
            svg: drawing.svg().map_err(|e| internal(&e))?,
        });
        let mut curves = Section::new("The best linkage over a crank turn");
        for f in self.analysis.figures() {
            curves = curves.figure(&f).map_err(|e| internal(&e))?;
        }
        let report = Report::new(
            "limbkit four-bar synthesis",
            format!(
                "limbkit {} · four-bar knee fitted to a gait knee curve by PSO (seed 000 Section 3.2, Eq 20 made well-posed)",
                crate::VERSION
            ),
        )
        .section(
            Section::new("Problem")
                .paragraph(format!(
                    "Target: {}. Objective: {}. {}. Knee moment demand {} N·m ({} kg), crank torque {} N·m: required |τ_knee/τ1| ≥ {} in stance. {} PSO runs of {} evaluations (Clerc–Kennedy constriction), {} ms per run on this machine.",
                    self.target_source,
                    match self.objective {
                        Objective::KneeCurveRms => "RMS knee-angle error over the gait cycle",
                        Objective::RomCover => "RMS error of the knee's min and max (the paper's RoM reading)",
                        Objective::Rom => "RMS error of the ends of the linkage's exact swing against the knee's range (Eq 20's intent; the crank follows its schedule by inversion)",
                        Objective::Energy => "battery energy per stride of the drive along the crank's schedule by inversion, with the drive's envelope and winding temperature as constraints",
                    },
                    self.conventions,
                    fmt_num(self.knee_demand_nm, 4),
                    fmt_num(self.body_mass_kg, 4),
                    fmt_num(self.crank_torque_nm, 5),
                    fmt_num(self.required_torque_ratio, 4),
                    self.runs.len(),
                    self.evaluations_per_run,
                    fmt_num(self.time_per_run_ms, 3),
                )),
        )
        .section(
            Section::new("Result")
                .table("Best linkage and Table 5 under the same objective and constraints", self.comparison_table())
                .figure(&fit)
                .map_err(|e| internal(&e))?
                .figure(&conv)
                .map_err(|e| internal(&e))?
                .table("Runs", self.runs_table()),
        )
        .section(linkage_section)
        .section(curves)
        .with_study_file(&src.name, &src.text);
        set.add("report.html", report.to_html())?;
        Ok(set)
    }
}
