//! The knee study's tables, figures and output files: the headline figures, the chain stage by
//! stage, demand against capability over the gait cycle (margins per Perry phase), the paper's
//! design (Tables 4–5 and seed000.eq19), the linkage and disc drawings, and `report.html`.

use super::outcome::{DesignCheck, KneeOutcome};
use super::pipeline::knee_linkage;
use crate::mechanism::cycloid::export;
use crate::mechanism::drivetrain::{CycleCheck, PowerFlow, StageRatio};
use crate::mechanism::fourbar::draw::LinkageDrawing;
use crate::papers::al_kouzbary_2022::drive;
use crate::report::{
    Axis, Block, Figure, OutputSet, Report, Section, Series, Stack, Style, Table, fmt_num,
};
use crate::study::StudySource;
use crate::study::error::Error;

use super::drive::RPM;

pub(super) fn internal(e: &dyn std::fmt::Display) -> Error {
    Error::Internal(e.to_string())
}

/// What [`KneeOutcome::outputs`] draws once and embeds in the report.
struct Drawn {
    /// The stacked demand figure, as SVG.
    demand_svg: String,
    /// Knee torque against knee angle.
    torque_angle: Figure,
    /// The knee fit over the gait cycle.
    fit: Figure,
    /// The designed linkage's drawing, as SVG.
    linkage_svg: String,
    /// Table 5's drawing, as SVG.
    table5_svg: String,
}

pub(super) fn opt(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| fmt_num(x, sig))
}

impl KneeOutcome {
    /// The largest torque drawn in the plots (N·m): 3 × the peak demand (capability grows
    /// without bound at the linkage's toggles).
    fn plot_cap(&self) -> f64 {
        (3.0 * self.gait.peak_demand_n_m).max(10.0)
    }

    /// `quantity | value | unit`: the headline figures.
    pub fn summary_table(&self) -> Table {
        let mut t = Table::new(["quantity", "value", "unit"]);
        let mut row = |q: &str, v: String, u: &str| t.push([q.to_string(), v, u.to_string()]);
        let g = &self.gait;
        row("gait target", g.target_source.clone(), "");
        row(
            "target knee range",
            format!(
                "{} – {}",
                fmt_num(g.knee_min_deg, 4),
                fmt_num(g.knee_max_deg, 4)
            ),
            "deg",
        );
        row(
            "cycle time",
            format!(
                "{}{}",
                fmt_num(g.cycle_time_s, 4),
                if g.cycle_time_assumed {
                    " (assumed)"
                } else {
                    ""
                }
            ),
            "s",
        );
        row("knee moment curve", g.moment_source.clone(), "");
        row("body mass", fmt_num(g.body_mass_kg, 4), "kg");
        row(
            "peak knee demand (cycle / stance window)",
            format!(
                "{} / {}",
                fmt_num(g.peak_demand_n_m, 4),
                fmt_num(g.stance_demand_n_m, 4)
            ),
            "N m",
        );
        let c = &self.cycloid;
        row(
            "cycloid",
            format!(
                "n = {}, D = {} mm, e = {} mm, ε = {} mm: {} (K1 = {}, ρ_min = {} mm)",
                c.disc.lobes,
                fmt_num(c.disc.pin_circle_diameter_mm, 5),
                fmt_num(c.disc.eccentricity_mm, 4),
                fmt_num(c.disc.pin_radius_mm, 4),
                if c.validation.valid {
                    "valid"
                } else {
                    "INVALID"
                },
                fmt_num(c.validation.k1, 4),
                fmt_num(c.validation.rho_min_mm, 4)
            ),
            "",
        );
        let ch = &self.chain;
        row(
            "torque at the crank (motor peak through cycloid and belt)",
            fmt_num(ch.crank_torque_n_m, 5),
            "N m",
        );
        row(
            "chain ratio motor → crank / driving efficiency",
            format!(
                "{} / {}",
                fmt_num(ch.fixed_ratio, 5),
                fmt_num(ch.driving_efficiency, 4)
            ),
            "",
        );
        row(
            "motor speed (crank once per cycle)",
            fmt_num(ch.motor_speed_rad_s.abs() * RPM, 5),
            "rpm",
        );
        let d = &self.design.design;
        row(
            "designed linkage r1, r2, r3, rb",
            format!(
                "{}, {}, {}, {}",
                fmt_num(d.linkage.r1_mm, 5),
                fmt_num(d.linkage.r2_mm, 5),
                fmt_num(d.linkage.r3_mm, 5),
                fmt_num(d.linkage.rb_mm, 5)
            ),
            "mm",
        );
        row(
            "designed linkage θ0, φ0",
            format!(
                "{}, {}",
                fmt_num(d.linkage.theta0_rad.to_degrees(), 5),
                fmt_num(d.phase0_rad.to_degrees(), 5)
            ),
            "deg",
        );
        row(
            "knee fit RMS / max error",
            format!(
                "{} / {}",
                fmt_num(d.rms_error_deg, 3),
                fmt_num(d.max_error_deg, 3)
            ),
            "deg",
        );
        row("synthesis constraints met", d.feasible.to_string(), "");
        let k = &self.design.check;
        if let Some(w) = &k.worst {
            row(
                "worst point",
                format!(
                    "{} % ({}): demand {} N·m, capability {} N·m, margin {} N·m",
                    fmt_num(w.phase_pct, 3),
                    w.gait_phase,
                    fmt_num(w.demand_n_m.abs(), 4),
                    fmt_num(w.capability_n_m, 4),
                    fmt_num(w.margin_n_m, 4)
                ),
                "",
            );
        }
        row(
            "RMS / peak motor torque",
            format!(
                "{} / {}",
                fmt_num(k.rms_motor_torque_n_m, 4),
                fmt_num(k.peak_motor_torque_n_m, 4)
            ),
            "N m",
        );
        row(
            "verdict (designed knee)",
            self.design.verdict.summary.clone(),
            "",
        );
        row(
            "verdict (the paper's Tables 4 and 5)",
            self.paper.check.verdict.summary.clone(),
            "",
        );
        t
    }

    /// `gait phase | from | to | peak demand | min capability | min margin | at | ok` of a design.
    pub fn phase_table(d: &DesignCheck) -> Table {
        let mut t = Table::new([
            "gait phase",
            "from_pct",
            "to_pct",
            "peak_demand_n_m",
            "min_capability_n_m",
            "min_margin_n_m",
            "worst_at_pct",
            "ok",
        ]);
        for p in &d.check.phases {
            t.push([
                p.name.to_string(),
                fmt_num(p.start_pct, 3),
                fmt_num(p.end_pct, 3),
                fmt_num(p.peak_demand_n_m, 4),
                opt(p.min_capability_n_m, 4),
                opt(p.min_margin_n_m, 4),
                opt(p.worst_pct, 3),
                if p.ok { "yes" } else { "NO" }.to_string(),
            ]);
        }
        t
    }

    /// The designed knee's phase table.
    pub fn design_phase_table(&self) -> Table {
        Self::phase_table(&self.design)
    }

    /// `check | result`: what the paper's design does.
    pub fn paper_table(&self) -> Table {
        let mut t = Table::new(["check", "result"]);
        let p = &self.paper;
        t.push([
            "Table 4 cycloid".to_string(),
            format!(
                "{} (K1 = {}, ρ_min = {} mm)",
                if p.cycloid.valid { "valid" } else { "INVALID" },
                fmt_num(p.cycloid.k1, 4),
                fmt_num(p.cycloid.rho_min_mm, 3)
            ),
        ]);
        t.push([
            "Eq 19 stance pose θ2 = 0, θ3 = −90°".to_string(),
            if p.stance_pose_reachable {
                "reachable".to_string()
            } else {
                format!(
                    "unreachable (θ2 = {}° at θ3 = −90°)",
                    opt(p.stance_theta2_deg, 4)
                )
            },
        ]);
        t.push([
            "transmission angle".to_string(),
            format!(
                "{}°–{}°; below the limit over {} % of the cycle",
                fmt_num(p.mu_range_deg.0, 4),
                fmt_num(p.mu_range_deg.1, 4),
                fmt_num(p.low_transmission_pct, 3)
            ),
        ]);
        t.push([
            "knee torque: Eq 19 / virtual work".to_string(),
            format!(
                "{} / {} N·m",
                fmt_num(p.eq19_knee_torque_n_m, 5),
                fmt_num(p.virtual_work_knee_torque_n_m, 5)
            ),
        ]);
        let d = &p.check.design;
        t.push([
            "Table 5 knee fit (best crank phase)".to_string(),
            format!(
                "RMS {}°, max {}°; synthesis constraints {}",
                fmt_num(d.rms_error_deg, 3),
                fmt_num(d.max_error_deg, 3),
                if d.feasible { "met" } else { "violated" }
            ),
        ]);
        t.push([
            format!(
                "drive over the gait cycle at {} kg",
                fmt_num(self.gait.body_mass_kg, 4)
            ),
            p.check.check.verdict.to_string(),
        ]);
        t.push(["verdict".to_string(), p.check.verdict.summary.clone()]);
        t
    }

    /// The chain stage by stage at the motor's peak torque, to the crank.
    pub fn chain_table(&self) -> Table {
        let mut t = Table::new([
            "element",
            "ratio",
            "efficiency",
            "efficiency source",
            "torque_out_n_m",
        ]);
        let dt = &self.chain.drivetrain;
        let sources: Vec<String> = std::iter::once(dt.motor().efficiency.source.clone())
            .chain(dt.stages().iter().map(|s| s.efficiency.source.clone()))
            .collect();
        for (k, s) in self.chain.to_crank.iter().enumerate() {
            t.push([
                s.name.clone(),
                opt(s.ratio, 5),
                fmt_num(s.efficiency, 4),
                sources.get(k).cloned().unwrap_or_default(),
                opt(s.torque_out_n_m, 6),
            ]);
        }
        for s in dt.stages().iter().skip(self.chain.to_crank.len() - 1) {
            t.push([
                s.name.clone(),
                match s.ratio {
                    StageRatio::Fixed { ratio } => fmt_num(ratio, 5),
                    StageRatio::PoseDependent => "pose-dependent".into(),
                },
                fmt_num(s.efficiency.driving, 4),
                s.efficiency.source.clone(),
                "see the knee torque plots".into(),
            ]);
        }
        t
    }

    /// Per-sample series of the designed knee and the paper's design.
    pub fn cycle_table(&self) -> Table {
        let mut t = Table::new([
            "gait_cycle_pct",
            "target_knee_deg",
            "linkage_knee_deg",
            "demand_n_m",
            "capability_n_m",
            "margin_n_m",
            "motor_torque_n_m",
            "motor_speed_rpm",
            "power_flow",
            "target_knee_speed_deg_s",
            "linkage_knee_speed_deg_s",
            "table5_knee_deg",
            "table5_capability_n_m",
        ]);
        let d = &self.design;
        let p = &self.paper.check;
        for (k, pt) in d.check.points.iter().enumerate() {
            let op = pt.operating_point.as_ref();
            let pop = p
                .check
                .points
                .get(k)
                .and_then(|q| q.operating_point.as_ref());
            t.push([
                format!("{:.4}", pt.phase_pct),
                format!(
                    "{:.6}",
                    self.target.at_phase(pt.phase_pct / 100.0).to_degrees()
                ),
                d.knee_deg
                    .get(k)
                    .copied()
                    .flatten()
                    .map_or(String::new(), |q| format!("{q:.6}")),
                format!("{:.6}", pt.joint_torque_n_m),
                op.and_then(|o| o.joint_capability_n_m)
                    .map_or(String::new(), |c| format!("{c:.6}")),
                op.and_then(|o| o.margin_n_m)
                    .map_or(String::new(), |c| format!("{c:.6}")),
                op.map_or(String::new(), |o| format!("{:.6}", o.motor_torque_n_m)),
                op.map_or(String::new(), |o| {
                    format!("{:.4}", o.motor_speed_rad_s * RPM)
                }),
                op.map_or("unavailable".into(), |o| {
                    match o.power_flow {
                        PowerFlow::Driving => "driving",
                        PowerFlow::BackDriven => "back-driven",
                        PowerFlow::Holding => "holding",
                    }
                    .into()
                }),
                p.knee_deg
                    .get(k)
                    .copied()
                    .flatten()
                    .map_or(String::new(), |q| format!("{q:.6}")),
                pop.and_then(|o| o.joint_capability_n_m)
                    .map_or(String::new(), |c| format!("{c:.6}")),
            ]);
        }
        t
    }

    /// Knee torque capability against knee angle over a crank turn.
    pub fn rom_table(&self) -> Table {
        let mut t = Table::new([
            "design",
            "crank_deg",
            "knee_deg",
            "peak_knee_torque_n_m",
            "no_load_knee_speed_rad_s",
            "mu_deg",
        ]);
        for (name, d) in [("designed", &self.design), ("table5", &self.paper.check)] {
            for r in &d.rom {
                t.push([
                    name.to_string(),
                    format!("{:.3}", r.crank_deg),
                    format!("{:.6}", r.knee_deg),
                    r.peak_knee_torque_n_m
                        .map_or(String::new(), |v| format!("{v:.6}")),
                    r.no_load_knee_speed_rad_s
                        .map_or(String::new(), |v| format!("{v:.6}")),
                    format!("{:.4}", r.mu_deg),
                ]);
            }
        }
        t
    }

    /// Capability for plotting: values above the cap (and unbounded ones) drawn at the cap.
    fn clip(&self, v: Option<f64>) -> f64 {
        v.map_or(self.plot_cap(), |x| x.min(self.plot_cap()))
    }

    /// Demand against capability over the gait cycle: (a) knee torque, (b) utilisation
    /// |demand|/capability, (c) motor torque, (d) knee speed.
    pub fn demand_figure(&self) -> Stack {
        let d = &self.design.check;
        let p = &self.paper.check.check;
        let pct: Vec<f64> = d.points.iter().map(|q| q.phase_pct).collect();
        let cap = |c: &CycleCheck| -> Vec<f64> {
            c.points
                .iter()
                .map(|q| {
                    q.operating_point
                        .as_ref()
                        .map_or(f64::NAN, |o| self.clip(o.joint_capability_n_m))
                })
                .collect()
        };
        let util = |c: &CycleCheck| -> Vec<f64> {
            c.points
                .iter()
                .map(|q| {
                    q.operating_point.as_ref().map_or(f64::NAN, |o| {
                        o.joint_capability_n_m
                            .map_or(0.0, |cap| 100.0 * q.joint_torque_n_m.abs() / cap)
                    })
                })
                .collect()
        };
        let demand: Vec<f64> = d.points.iter().map(|q| q.joint_torque_n_m.abs()).collect();
        let a = Figure::new(
            "knee_demand_a",
            format!(
                "(a) knee torque at {} kg: demand and what the drive can give there",
                fmt_num(self.gait.body_mass_kg, 4)
            ),
            Axis::new("gait cycle", "%"),
            Axis::new("knee torque magnitude", "N m"),
        )
        .with_series_in(Series::line("|demand|", pct.clone(), demand), (0, 0, 0))
        .with_series_in(
            Series::line("capability, designed knee", pct.clone(), cap(d)),
            (0, 114, 178),
        )
        .with_series_in(
            Series::line(
                "capability, Tables 4–5 (paper's chain)",
                pct.clone(),
                cap(p),
            )
            .with_style(Style::Dashed),
            (213, 94, 0),
        )
        .with_hline(
            format!(
                "plot limit {} N·m (capability drawn here when above)",
                fmt_num(self.plot_cap(), 3)
            ),
            self.plot_cap(),
        );
        let b = Figure::new(
            "knee_demand_b",
            "(b) torque utilisation |demand| / capability (above 100 %: cannot walk)",
            Axis::new("gait cycle", "%"),
            Axis::new("utilisation", "%"),
        )
        .with_series_in(
            Series::line("designed knee", pct.clone(), util(d)),
            (0, 114, 178),
        )
        .with_series_in(
            Series::line("Tables 4–5 (paper's chain)", pct.clone(), util(p))
                .with_style(Style::Dashed),
            (213, 94, 0),
        )
        .with_hline("100 %", 100.0);
        let motor: Vec<f64> = d
            .points
            .iter()
            .map(|q| {
                q.operating_point
                    .as_ref()
                    .map_or(f64::NAN, |o| o.motor_torque_n_m.abs())
            })
            .collect();
        let m = self.chain.drivetrain.motor();
        let mut c = Figure::new(
            "knee_demand_c",
            "(c) motor torque the designed knee needs",
            Axis::new("gait cycle", "%"),
            Axis::new("motor torque magnitude", "N m"),
        )
        .with_series_in(Series::line("|motor torque|", pct, motor), (0, 114, 178))
        .with_hline(
            format!("peak {} N·m", fmt_num(m.peak_torque(), 3)),
            m.peak_torque(),
        )
        .with_hline(
            format!(
                "RMS over the cycle {} N·m",
                fmt_num(d.rms_motor_torque_n_m, 3)
            ),
            d.rms_motor_torque_n_m,
        );
        if let Some(cont) = m.continuous_torque_n_m {
            c = c.with_hline(format!("continuous rating {} N·m", fmt_num(cont, 3)), cont);
        }
        let speed = |c: &CycleCheck| -> Vec<f64> {
            c.points
                .iter()
                .map(|q| {
                    q.operating_point
                        .as_ref()
                        .map_or(f64::NAN, |o| o.joint_speed_rad_s.to_degrees())
                })
                .collect()
        };
        let pct: Vec<f64> = d.points.iter().map(|q| q.phase_pct).collect();
        let mut e = Figure::new(
            "knee_demand_d",
            "(d) knee speed: the gait's and what each linkage makes of the constant-speed crank",
            Axis::new("gait cycle", "%"),
            Axis::new("knee speed (flexion +)", "deg/s"),
        );
        if let Some(w) = &self.target_speed {
            e = e.with_series_in(
                Series::line(
                    "target",
                    pct.clone(),
                    w.iter().map(|x| x.to_degrees()).collect(),
                ),
                (0, 0, 0),
            );
        }
        let e = e
            .with_series_in(
                Series::line("designed knee", pct.clone(), speed(d)),
                (0, 114, 178),
            )
            .with_series_in(
                Series::line("Table 5", pct, speed(p)).with_style(Style::Dashed),
                (213, 94, 0),
            );
        Stack::new("knee_demand", vec![a, b, c, e])
    }

    /// Knee torque capability against knee angle over a crank turn, with the demand at the
    /// designed linkage's knee angle at each gait phase.
    pub fn torque_angle_figure(&self) -> Figure {
        let series = |d: &DesignCheck| -> (Vec<f64>, Vec<f64>) {
            (
                d.rom.iter().map(|r| r.knee_deg).collect(),
                d.rom
                    .iter()
                    .map(|r| {
                        r.peak_knee_torque_n_m
                            .filter(|t| *t <= self.plot_cap())
                            .unwrap_or(f64::NAN)
                    })
                    .collect(),
            )
        };
        let (x1, y1) = series(&self.design);
        let (x2, y2) = series(&self.paper.check);
        let dx: Vec<f64> = self
            .design
            .knee_deg
            .iter()
            .map(|q| q.unwrap_or(f64::NAN))
            .collect();
        let dy: Vec<f64> = self
            .design
            .check
            .points
            .iter()
            .map(|q| q.joint_torque_n_m.abs())
            .collect();
        Figure::new(
            "knee_torque_angle",
            format!(
                "Largest knee torque at rest over a crank turn (drawn up to {} N·m)",
                fmt_num(self.plot_cap(), 3)
            ),
            Axis::new("knee angle (flexion +)", "deg"),
            Axis::new("knee torque", "N m"),
        )
        .with_series_in(
            Series::line("designed knee", x1, y1).with_style(Style::Points),
            (0, 114, 178),
        )
        .with_series_in(
            Series::line("Tables 4–5, paper's chain", x2, y2).with_style(Style::Points),
            (213, 94, 0),
        )
        .with_series_in(
            Series::line(
                "|demand| over the cycle, at the designed knee's angle",
                dx,
                dy,
            )
            .with_style(Style::LinePoints),
            (0, 0, 0),
        )
    }

    /// The output files: `summary.json`, `report.html`, `cycle.csv`, `phases.csv`, `rom.csv`,
    /// `chain.csv`, `paper.csv`, the plots (SVG + PNG), the linkage and disc drawings, the
    /// four-bar synthesis outputs under `fourbar/` and the cycloid's CAD files under `cycloid/`
    /// (refused for an invalid disc unless `force`; then marked INVALID).
    ///
    /// # Errors
    /// [`Error::Internal`] if a figure cannot be drawn; the cycloid's export errors.
    pub fn outputs(&self, src: &StudySource, force: bool) -> Result<OutputSet, Error> {
        let mut set = OutputSet::new();
        let json = serde_json::to_string_pretty(self).map_err(|e| internal(&e))?;
        set.add("summary.json", json + "\n")?;
        set.add("cycle.csv", self.cycle_table().to_csv())?;
        set.add("phases.csv", self.design_phase_table().to_csv())?;
        set.add("rom.csv", self.rom_table().to_csv())?;
        set.add("chain.csv", self.chain_table().to_csv())?;
        set.add("paper.csv", self.paper_table().to_csv())?;
        let drawn = self.add_figures(&mut set)?;
        let drive_section = self.drive_outputs(&mut set)?;

        let disc = self.cycloid.geometry();
        let checks = self.cycloid.checks();
        let disc_svg = export::drawing_svg(disc, checks)?;
        let cad_note = if checks.valid || force {
            set.add_all("cycloid", self.cycloid.outputs(src, force)?)?;
            "CAD files of the disc: cycloid/disc.dxf, cycloid/disc.stl, cycloid/profile.csv, cycloid/disc.svg/png (see cycloid/report.html).".to_string()
        } else {
            format!(
                "The disc is invalid ({}); its CAD files are not written (use --force to write them marked INVALID).",
                checks.error_summary()
            )
        };
        set.add_all("fourbar", self.synthesis_outcome.outputs(src)?)?;

        let report = Report::new(
            "limbkit knee study",
            format!(
                "limbkit {} · robotic knee: cycloid, belt and four-bar (seed 000, Al Kouzbary et al. 2022)",
                crate::VERSION
            ),
        )
        .section(self.verdict_section())
        .section(self.gait_section(&drawn)?)
        .section(self.chain_section())
        .section(self.linkage_section(drawn.linkage_svg, drawn.table5_svg))
        .section(drive_section)
        .section(self.capability_section(drawn.demand_svg, &drawn.torque_angle)?)
        .section(self.cycloid_section(cad_note, disc_svg))
        .section(self.paper_section())
        .with_study_file(&src.name, &src.text);
        set.add("report.html", report.to_html())?;
        Ok(set)
    }

    /// Adds the plots (SVG + PNG) and the linkage drawings to `set`; returns what the report
    /// embeds.
    fn add_figures(&self, set: &mut OutputSet) -> Result<Drawn, Error> {
        let demand = self.demand_figure();
        let demand_svg = demand.svg().map_err(|e| internal(&e))?;
        set.add("knee_demand.svg", demand_svg.clone())?;
        set.add("knee_demand.png", demand.png().map_err(|e| internal(&e))?)?;
        let ta = self.torque_angle_figure();
        set.add("knee_torque_angle.svg", ta.svg().map_err(|e| internal(&e))?)?;
        set.add("knee_torque_angle.png", ta.png().map_err(|e| internal(&e))?)?;
        let fit = self.synthesis_outcome.fit_figure();
        set.add("knee_fit.svg", fit.svg().map_err(|e| internal(&e))?)?;
        set.add("knee_fit.png", fit.png().map_err(|e| internal(&e))?)?;

        let designed = knee_linkage(&self.design.design, self.synthesis_outcome_spec())?;
        let table5 = knee_linkage(&self.paper.check.design, self.synthesis_outcome_spec())?;
        let draw_d = LinkageDrawing::over_knee_range(&designed, self.poses);
        let draw_p = LinkageDrawing::over_knee_range(&table5, self.poses);
        let linkage_svg = draw_d.svg().map_err(|e| internal(&e))?;
        let table5_svg = draw_p.svg().map_err(|e| internal(&e))?;
        set.add("linkage.svg", linkage_svg.clone())?;
        set.add("linkage.png", draw_d.png().map_err(|e| internal(&e))?)?;
        set.add("table5_linkage.svg", table5_svg.clone())?;
        set.add(
            "table5_linkage.png",
            draw_p.png().map_err(|e| internal(&e))?,
        )?;
        Ok(Drawn {
            demand_svg,
            torque_angle: ta,
            fit,
            linkage_svg,
            table5_svg,
        })
    }

    /// The verdict, the designed knee's reasons and the headline figures.
    fn verdict_section(&self) -> Section {
        let verdict = format!(
            "Designed knee: {}. The paper's design (Tables 4 and 5 with its chain): {}.",
            self.design.verdict.summary, self.paper.check.verdict.summary
        );
        let mut reasons = Section::new(if self.design.verdict.can_walk {
            "Verdict: the designed knee can walk"
        } else {
            "Verdict: the designed knee cannot walk as specified"
        })
        .paragraph(verdict);
        for r in &self.design.check.reasons {
            reasons = reasons.paragraph(format!("Designed knee: {r}."));
        }
        reasons.table("Headline figures", self.summary_table())
    }

    /// The gait target and demand, with the fit figure.
    fn gait_section(&self, drawn: &Drawn) -> Result<Section, Error> {
        let g = &self.gait;
        Section::new("Gait target and demand").paragraph(format!(
            "Target knee curve: {} ({}–{}° over the cycle, cycle time {} s{}). Knee moment curve: {} (peak {} N·m/kg), × {} kg = a demand of up to {} N·m over the cycle and {} N·m in the synthesis's stance window. Knee flexion and flexion moments are positive; phase 0 is heel strike.",
            g.target_source,
            fmt_num(g.knee_min_deg, 4),
            fmt_num(g.knee_max_deg, 4),
            fmt_num(g.cycle_time_s, 4),
            if g.cycle_time_assumed { ", assumed: the input has none" } else { "" },
            g.moment_source,
            fmt_num(g.peak_moment_n_m_per_kg, 3),
            fmt_num(g.body_mass_kg, 4),
            fmt_num(g.peak_demand_n_m, 4),
            fmt_num(g.stance_demand_n_m, 4),
        ))
        .figure(&drawn.fit)
        .map_err(|e| internal(&e))
    }

    /// The torque chain stage by stage.
    fn chain_section(&self) -> Section {
        let ch = &self.chain;
        Section::new("Torque chain")
            .paragraph(format!(
                "Motor → cycloid → belt → four-bar → knee bearing. Each efficiency multiplies torque when the motor drives the knee and divides it when the knee back-drives the motor. At the motor's peak torque the crank gets {} N·m. The crank turns once per gait cycle at constant speed (the synthesis's schedule): {} rad/s at the crank, {} rpm at the motor.",
                fmt_num(ch.crank_torque_n_m, 5),
                fmt_num(ch.crank_speed_rad_s, 4),
                fmt_num(ch.motor_speed_rad_s.abs() * RPM, 5),
            ))
            .table("Stages (motor at its peak torque)", self.chain_table())
    }

    /// The synthesis in brief, the designed linkage next to Table 5, and both drawings.
    fn linkage_section(&self, linkage_svg: String, table5_svg: String) -> Section {
        let mut linkage = Section::new("Four-bar linkage").paragraph(format!(
            "{} PSO runs of {} evaluations ({} feasible); best objective {} {unit}, median {} {unit}. {}.",
            self.synthesis.runs,
            self.synthesis.evaluations_per_run,
            self.synthesis.feasible_runs,
            fmt_num(self.synthesis.best_objective.unwrap_or(f64::NAN), 4),
            fmt_num(self.synthesis.median_objective.unwrap_or(f64::NAN), 4),
            self.synthesis.conventions,
            unit = self.synthesis.objective_unit,
        ));
        linkage = linkage.table(
            "Designed linkage and Table 5 under the same objective",
            self.synthesis_outcome.comparison_table(),
        );
        linkage.blocks.push(Block::Svg {
            caption: format!(
                "The designed linkage at {} poses over its knee range (ground frame, mm)",
                self.poses
            ),
            svg: linkage_svg,
        });
        linkage.blocks.push(Block::Svg {
            caption: format!(
                "Table 5's linkage at {} poses (ground frame, mm)",
                self.poses
            ),
            svg: table5_svg,
        });
        linkage
    }

    /// Demand against capability: the stacked demand figure, torque against angle, and the
    /// margins per gait phase of both designs.
    fn capability_section(
        &self,
        demand_svg: String,
        torque_angle: &Figure,
    ) -> Result<Section, Error> {
        let mut capability = Section::new("Demand against capability")
            .paragraph("Capability is the largest knee torque the chain can give at each gait phase: at the linkage's pose there, at the motor's speed, in the direction the demand needs power to flow. Where the knee back-drives the motor the losses help, so capability jumps by 1/η² when the power flow reverses. Capability grows without bound where the linkage toggles (the ends of the knee's swing); the plots draw it at 3 × the peak demand there.");
        capability.blocks.push(Block::Svg {
            caption: "Demand against capability over the gait cycle (knee_demand.svg)".into(),
            svg: demand_svg,
        });
        Ok(capability
            .figure(torque_angle)
            .map_err(|e| internal(&e))?
            .table(
                "Designed knee: margins per gait phase (Perry 1992)",
                self.design_phase_table(),
            )
            .table(
                "Tables 4–5: margins per gait phase",
                Self::phase_table(&self.paper.check),
            ))
    }

    /// The cycloid: the CAD note, the disc table, its findings and drawing.
    fn cycloid_section(&self, cad_note: String, disc_svg: String) -> Section {
        let mut cycloid = Section::new("Cycloidal reducer").paragraph(cad_note);
        cycloid = cycloid.table("Disc", self.cycloid.summary_table());
        if !self.cycloid.validation.findings.is_empty() {
            cycloid = cycloid.table("Findings", self.cycloid.findings_table());
        }
        cycloid.blocks.push(Block::Svg {
            caption: "Cycloidal disc drawing".into(),
            svg: disc_svg,
        });
        cycloid
    }

    /// The paper's design (Tables 4 and 5 with its chain) and what fails.
    fn paper_section(&self) -> Section {
        let mut paper = Section::new("The paper's design (Tables 4 and 5)")
            .paragraph(format!(
                "Table 4's disc, Table 5's linkage at its best crank phase for this target, and the paper's chain ({} N·m, {}, {} × {}, {}, {}), under the same gait and body mass.",
                drive::MOTOR_PEAK_TORQUE,
                drive::MOTOR_EFFICIENCY,
                drive::CYCLOID_RATIO,
                drive::CYCLOID_EFFICIENCY,
                drive::BELT_RATIO,
                drive::BEARING_EFFICIENCY,
            ))
            .table("What the paper's design does", self.paper_table());
        for f in &self.paper.failures {
            paper = paper.paragraph(f.clone());
        }
        paper
    }
}
