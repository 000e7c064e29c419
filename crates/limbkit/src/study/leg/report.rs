//! Tables, figures and output files of the leg study (the paper's Figs 2, 8, 10, 11 and the PSO
//! convergence: seed001.fig2, seed001.fig8, seed001.fig10, seed001.fig11; Tables 6 and 7:
//! seed001.table6, seed001.table7).

use super::case::LegCase;
use super::optimization::LegOptimization;
use super::problem::{CONSTRAINTS, DesignValues};
use super::simulation::LegSimulation;
use super::spec::Evaluation;
use crate::actuator::sim::EnergyAudit;
use crate::report::{
    Axis, Figure, OutputSet, Report, Section, Series, Stack, Style, Table, fmt_num,
};
use crate::study::StudySource;
use crate::study::error::Error;

fn internal(e: impl std::fmt::Display) -> Error {
    Error::Internal(e.to_string())
}

fn opt(v: Option<f64>, sig: usize) -> String {
    v.map_or_else(|| "—".to_string(), |x| fmt_num(x, sig))
}

/// Every k-th point of a series (plots need no more than ~1300 points per curve).
fn thin(v: &[f64], k: usize) -> Vec<f64> {
    v.iter().copied().step_by(k.max(1)).collect()
}

/// Picks one traced quantity (and optionally a second, dashed) from a trace.
type Pick<'a> = &'a dyn Fn(&crate::actuator::Trace) -> (&Vec<Vec<f64>>, Option<&Vec<Vec<f64>>>);

impl LegSimulation {
    /// One row per actuator.
    pub fn table(&self) -> Table {
        let mut t = Table::new([
            "joint",
            "energy_j",
            "resistive_j",
            "inductive_j",
            "emf_j",
            "avg_power_w",
            "peak_power_w",
            "max_current_a",
            "max_voltage_v",
            "max_torque_nm",
            "max_tracking_error_rad",
        ]);
        for a in &self.actuators {
            t.push([
                a.joint.to_string(),
                fmt_num(a.energy_j, 6),
                fmt_num(a.energy_resistive_j, 6),
                fmt_num(a.energy_inductive_j, 4),
                fmt_num(a.energy_emf_j, 4),
                fmt_num(a.avg_power_w, 5),
                fmt_num(a.peak_power_w, 5),
                fmt_num(a.max_current_a, 4),
                fmt_num(a.max_voltage_v, 4),
                fmt_num(a.max_torque_nm, 4),
                fmt_num(a.max_tracking_error_rad, 3),
            ]);
        }
        t
    }

    /// The energy audit, one row per actuator: every term integrated on its own
    /// (limbkit.energy.audit) and the three residuals.
    pub fn energy_table(&self) -> Table {
        let mut t = Table::new(std::iter::once("joint").chain(EnergyAudit::NAMES).chain([
            "electrical_residual_j",
            "conversion_residual_j",
            "mechanical_residual_j",
        ]));
        for a in &self.actuators {
            let e = &a.energy_audit;
            let mut row = vec![a.joint.to_string()];
            row.extend(e.terms().iter().map(|v| fmt_num(*v, 9)));
            row.extend(
                [
                    e.electrical_residual_j(),
                    e.conversion_residual_j(),
                    e.mechanical_residual_j(),
                ]
                .iter()
                .map(|v| fmt_num(*v, 3)),
            );
            t.push(row);
        }
        t
    }

    /// Whether the energy balances close, in one line (the worst residual, and why a motor with
    /// `Ke ≠ Kt` cannot close the conversion balance).
    pub fn balance_line(&self) -> String {
        let worst = self
            .actuators
            .iter()
            .map(|a| a.energy_balance_residual)
            .fold(0.0, f64::max);
        let link = self.link_energy_change_j.map_or(String::new(), |e| {
            let load: f64 = self
                .actuators
                .iter()
                .map(|a| a.energy_audit.load_work_j)
                .sum();
            format!(
                "; Σ load work {} J vs the links' energy change {} J",
                fmt_num(load, 9),
                fmt_num(e, 9)
            )
        });
        if self.energy_balance_closes {
            format!(
                "energy balance closes: largest residual {} of the largest term{link}",
                fmt_num(worst, 2)
            )
        } else {
            format!(
                "energy balance does NOT close: largest residual {} of the largest term (a motor with Ke ≠ Kt, such as Table 5 as printed, makes shaft work it does not pay for){link}",
                fmt_num(worst, 3)
            )
        }
    }

    /// The design's battery life with the battery's efficiency, with and without
    /// regeneration, in one line (empty if the run diverged).
    pub fn battery_line(&self) -> String {
        let Some(b) = &self.battery_design else {
            return String::new();
        };
        let life = |l: &Option<crate::actuator::BatteryLife>| {
            l.map_or(
                "— (the actuators return more than they draw)".to_string(),
                |l| {
                    format!(
                        "{} h, {} strides, {} steps ({} J per cycle)",
                        fmt_num(l.runtime_h, 4),
                        l.gait_cycles.floor(),
                        l.steps.floor(),
                        fmt_num(l.energy_per_cycle_j, 5)
                    )
                },
            )
        };
        format!(
            "battery per charge at {} % battery efficiency (drawn {} J, returned {} J per cycle): with regeneration {}; without {}",
            fmt_num(100.0 * b.efficiency, 3),
            fmt_num(b.drawn_per_cycle_j, 5),
            fmt_num(b.regenerated_per_cycle_j, 4),
            life(&b.with_regeneration),
            life(&b.without_regeneration)
        )
    }

    /// A one-line summary: design, mode, status, totals, battery.
    pub fn headline(&self) -> String {
        let d = &self.design;
        format!(
            "design {}/{} % {} (m = {}, {}, {} kg), {} mode: {}; cycle energy {} J, average power {} W{}",
            d.infill_pct[0],
            d.infill_pct[1],
            self.pattern,
            fmt_num(d.masses_kg[0], 4),
            fmt_num(d.masses_kg[1], 4),
            fmt_num(d.masses_kg[2], 4),
            self.mode,
            self.status.as_str(),
            opt(self.total_energy_j, 6),
            opt(self.total_avg_power_w, 5),
            self.battery.map_or(String::new(), |b| format!(
                "; battery {} h, {} steps",
                fmt_num(b.hours, 4),
                b.steps.round()
            ))
        )
    }

    /// The time series as CSV (empty if the run was not traced).
    pub fn trace_table(&self) -> Option<Table> {
        let tr = self.outcome.trace.as_ref()?;
        let n = tr.actual_rad.len();
        let mut header = vec!["t_s".to_string()];
        for j in 1..=n {
            for c in [
                "theta_d_rad",
                "theta_rad",
                "error_rad",
                "voltage_v",
                "current_a",
                "power_w",
                "torque_nm",
                "load_nm",
            ] {
                header.push(format!("joint{j}_{c}"));
            }
        }
        let mut t = Table::new(header);
        for k in 0..tr.t_s.len() {
            let mut row = vec![format!("{}", tr.t_s[k])];
            for j in 0..n {
                for col in [
                    &tr.desired_rad,
                    &tr.actual_rad,
                    &tr.error_rad,
                    &tr.voltage_v,
                    &tr.current_a,
                    &tr.power_w,
                    &tr.torque_nm,
                    &tr.load_nm,
                ] {
                    row.push(format!("{}", col[j][k]));
                }
            }
            t.push(row);
        }
        Some(t)
    }

    /// Per-joint panels of one traced quantity: `f(trace)[j][k]`, scaled by `scale`.
    fn panels(
        &self,
        id: &str,
        what: &str,
        unit: &str,
        scale: f64,
        pick: Pick<'_>,
        second: &str,
    ) -> Option<Stack> {
        let tr = self.outcome.trace.as_ref()?;
        let (main, extra) = pick(tr);
        let k = (tr.t_s.len() / 1300).max(1);
        let t = thin(&tr.t_s, k);
        let panels = main
            .iter()
            .enumerate()
            .map(|(j, col)| {
                let y: Vec<f64> = thin(col, k).iter().map(|v| v * scale).collect();
                let mut f = Figure::new(
                    format!("{id}_{}", j + 1),
                    format!("({}) {what}, actuator {}", (b'a' + j as u8) as char, j + 1),
                    Axis::new("time", "s"),
                    Axis::new(what, unit),
                )
                .with_series(Series::line(
                    format!("actuator {}", j + 1),
                    t.clone(),
                    y,
                ));
                if let Some(e) = extra {
                    let y2: Vec<f64> = thin(&e[j], k).iter().map(|v| v * scale).collect();
                    f = f
                        .with_series(Series::line(second, t.clone(), y2).with_style(Style::Dashed));
                }
                f
            })
            .collect();
        Some(Stack::new(id, panels))
    }

    /// Figures: desired trajectories (Fig. 2), tracking errors (Fig. 8), torques (Fig. 10),
    /// currents and power (Fig. 11). Empty without a trace.
    pub fn figures(&self, case: &LegCase) -> Result<Vec<Stack>, Error> {
        let mut out = Vec::new();
        if self.outcome.trace.is_none() {
            return Ok(out);
        }
        // Fig. 2: θ, θ̇, θ̈ of the desired trajectory.
        let s = case.trajectory.sample(5e-3)?;
        let mut pos = Figure::new(
            "trajectories_position",
            "(a) joint positions θ_d",
            Axis::new("time", "s"),
            Axis::new("joint angle", "rad"),
        );
        let mut vel = Figure::new(
            "trajectories_velocity",
            "(b) joint velocities θ̇_d",
            Axis::new("time", "s"),
            Axis::new("joint velocity", "rad/s"),
        );
        let mut acc = Figure::new(
            "trajectories_acceleration",
            "(c) joint accelerations θ̈_d",
            Axis::new("time", "s"),
            Axis::new("joint acceleration", "rad/s^2"),
        );
        for j in 0..case.chain.dof() {
            let name = format!("θ{}", j + 1);
            pos = pos.with_series(Series::line(
                name.clone(),
                s.t.clone(),
                s.q.iter().map(|r| r[j]).collect(),
            ));
            vel = vel.with_series(Series::line(
                name.clone(),
                s.t.clone(),
                s.qd.iter().map(|r| r[j]).collect(),
            ));
            acc = acc.with_series(Series::line(
                name,
                s.t.clone(),
                s.qdd.iter().map(|r| r[j]).collect(),
            ));
        }
        out.push(Stack::new("trajectories", vec![pos, vel, acc]));
        let stacks = [
            self.panels(
                "tracking_errors",
                "tracking error θ_d − θ",
                "mrad",
                1e3,
                &|t| (&t.error_rad, None),
                "",
            ),
            self.panels(
                "torques",
                "joint torque",
                "N m",
                1.0,
                &|t| (&t.torque_nm, Some(&t.load_nm)),
                "rigid-body load (RNEA)",
            ),
            self.panels(
                "currents",
                "armature current",
                "A",
                1.0,
                &|t| (&t.current_a, None),
                "",
            ),
            self.panels(
                "power",
                "electrical power v·i",
                "W",
                1.0,
                &|t| (&t.power_w, None),
                "",
            ),
        ];
        out.extend(stacks.into_iter().flatten());
        Ok(out)
    }

    /// `summary.json`, `actuators.csv`, `energy_audit.csv`, `trace.csv`, the figures and
    /// `report.html`.
    ///
    /// # Errors
    /// [`Error::Internal`] if a figure cannot be drawn.
    pub fn outputs(&self, case: &LegCase, src: &StudySource) -> Result<OutputSet, Error> {
        let mut set = OutputSet::new();
        let json = serde_json::to_string_pretty(self).map_err(internal)?;
        set.add("summary.json", json + "\n")?;
        set.add("actuators.csv", self.table().to_csv())?;
        set.add("energy_audit.csv", self.energy_table().to_csv())?;
        if let Some(t) = self.trace_table() {
            set.add("trace.csv", t.to_csv())?;
        }
        let figs = self.figures(case)?;
        for f in &figs {
            set.add(format!("{}.svg", f.id), f.svg().map_err(internal)?)?;
            set.add(format!("{}.png", f.id), f.png().map_err(internal)?)?;
        }
        let mut sec = Section::new("Figures");
        for f in &figs {
            for p in &f.panels {
                sec = sec.figure(p).map_err(internal)?;
            }
        }
        let report = Report::new(
            "limbkit leg simulation",
            format!(
                "limbkit {} · DC motors under discrete PID along a gait cycle (seed 001 Sections 5–7)",
                crate::VERSION
            ),
        )
        .section(self.case_section(case))
        .section(
            Section::new("Energy per actuator")
                .paragraph(self.headline())
                .table(
                    "Energy (J), power (W), current (A), voltage (V), torque (N m), tracking error (rad)",
                    self.table(),
                )
                .paragraph(self.battery_line())
                .paragraph(self.balance_line())
                .table(
                    "Energy audit (J): every term integrated on its own; electrical ∫vi = ∫Ri² + ½LΔi² + ∫Keωi, conversion ∫Keωi = ∫Ktiω, mechanical ∫Ktiω = ∫τq̇ + gearbox loss + ½JmΔω²",
                    self.energy_table(),
                ),
        )
        .section(sec)
        .with_study_file(&src.name, &src.text);
        set.add("report.html", report.to_html())?;
        Ok(set)
    }

    fn case_section(&self, case: &LegCase) -> Section {
        let d = &case.drives[0];
        let gains: Vec<String> = self
            .gains
            .iter()
            .enumerate()
            .map(|(j, g)| {
                format!(
                    "joint {}: Kp {} V/rad, Ki {} V/(rad s), Kd {} V s/rad",
                    j + 1,
                    fmt_num(g.kp_v_per_rad, 5),
                    fmt_num(g.ki_v_per_rad_s, 5),
                    fmt_num(g.kd_v_s_per_rad, 5)
                )
            })
            .collect();
        let mut s = Section::new("Case")
            .paragraph(format!(
                "Model {} ({} joints); trajectory: {}.",
                case.chain.name(),
                case.chain.dof(),
                case.trajectory_label
            ))
            .paragraph(format!(
                "Motor {}: Jm {} kg m², Ra {} Ω, La {} H (electrical time constant {} ms), Km {} N m/A, Kb {} V s/rad, Va {} V; gearbox {}:1, η = {}.",
                case.motor_label,
                d.motor.rotor_inertia_kg_m2,
                d.motor.resistance_ohm,
                d.motor.inductance_h,
                fmt_num(d.motor.electrical_time_constant_s() * 1e3, 4),
                d.motor.torque_constant_n_m_per_a,
                d.motor.back_emf_constant_v_s_per_rad,
                d.motor.supply_voltage_v,
                d.gearbox.ratio,
                d.gearbox.efficiency
            ))
            .paragraph(format!(
                "Controller: discrete PID every {} ms, zero-order hold, output clamped to ±{} V, conditional-integration anti-windup; {}. RK4 with {} substeps per sample; regeneration {:?}.",
                case.settings.sample_time_s * 1e3,
                d.motor.supply_voltage_v,
                gains.join("; "),
                case.settings.substeps,
                case.settings.regeneration
            ));
        if d.motor.electrical_time_constant_s() > 0.01 {
            s = s.paragraph(format!(
                "Warning: La/Ra = {} s. With this inductance the closed-loop poles of any PID sum to −Ra/La = {} s⁻¹ and the current can rise from rest at most at Va/La = {} A/s: the motor cannot follow a gait cycle (seed 001 Table 5 prints La = 0.121 H; limbkit's default preset reads it as 0.121 mH, ERRATA.md).",
                fmt_num(d.motor.electrical_time_constant_s(), 3),
                fmt_num(d.motor.closed_loop_pole_sum_per_s(), 3),
                fmt_num(d.motor.max_current_slew_a_per_s(), 3)
            ));
        }
        if let Some(div) = &self.outcome.divergence {
            s = s.paragraph(format!(
                "DIVERGED at t = {} s (joint {}): {}. The per-actuator figures cover the simulated {} s only; the cycle totals are not defined.",
                fmt_num(div.t_s, 4),
                div.joint + 1,
                div.reason,
                fmt_num(self.outcome.simulated_s, 4)
            ));
        }
        s
    }
}

impl LegOptimization {
    /// Table 6-like rows.
    pub fn table6(&self) -> Table {
        let mut t = Table::new([
            "case",
            "infill_pct",
            "masses_kg",
            "actuator1_w",
            "actuator2_w",
            "actuator3_w",
            "total_w",
        ]);
        for r in &self.table6 {
            let p = |j: usize| {
                r.actuator_avg_power_w
                    .get(j)
                    .map_or("—".into(), |v| fmt_num(*v, 4))
            };
            t.push([
                r.case.clone(),
                format!("{}/{}", r.infill_pct[0], r.infill_pct[1]),
                format!(
                    "{}/{}/{}",
                    fmt_num(r.masses_kg[0], 4),
                    fmt_num(r.masses_kg[1], 4),
                    fmt_num(r.masses_kg[2], 4)
                ),
                p(0),
                p(1),
                p(2),
                opt(r.total_avg_power_w, 5),
            ]);
        }
        t
    }

    /// Table 7-like rows.
    pub fn table7(&self) -> Table {
        let mut t = Table::new([
            "case",
            "average_power_w",
            "battery_life_h",
            "gait_cycles",
            "steps",
        ]);
        for r in &self.table7 {
            t.push([
                r.case.clone(),
                fmt_num(r.average_power_w, 5),
                fmt_num(r.battery_life_h, 4),
                format!("{:.0}", r.gait_cycles),
                format!("{:.0}", r.steps),
            ]);
        }
        t
    }

    /// One row per PSO repeat.
    pub fn repeats_table(&self) -> Table {
        let mut t = Table::new([
            "seed",
            "infill_pct",
            "energy_j",
            "feasible",
            "found_true_optimum",
            "status",
            "evaluations",
            "objective_calls",
        ]);
        for r in &self.pso.repeats {
            t.push([
                r.seed.to_string(),
                format!("{}/{}", r.infill_pct[0], r.infill_pct[1]),
                opt(r.energy_j, 8),
                r.feasible.to_string(),
                r.found_true_optimum.to_string(),
                r.status.clone(),
                r.evaluations.to_string(),
                r.objective_calls.to_string(),
            ]);
        }
        t
    }

    /// Every design: infills, pattern, masses, energy, largest torques and deflection,
    /// constraint values, feasibility.
    pub fn designs_table(&self) -> Table {
        let mut h = vec![
            "infill1_pct".to_string(),
            "infill23_pct".into(),
            "pattern".into(),
            "m1_kg".into(),
            "m2_kg".into(),
            "m3_kg".into(),
            "energy_j".into(),
            "max_torque1_nm".into(),
            "max_torque2_nm".into(),
            "max_torque3_nm".into(),
            "max_deflection_mm".into(),
        ];
        h.extend(
            CONSTRAINTS
                .iter()
                .map(|c| format!("g_{}", c.replace([' ', '-'], "_"))),
        );
        h.push("feasible".into());
        let mut t = Table::new(h);
        for d in &self.details.designs {
            let mut row = vec![
                format!("{}", d.design.infill_pct[0]),
                format!("{}", d.design.infill_pct[1]),
                d.design.pattern.clone(),
                format!("{}", d.masses_kg[0]),
                format!("{}", d.masses_kg[1]),
                format!("{}", d.masses_kg[2]),
                d.energy_j.map_or(String::new(), |e| format!("{e}")),
                format!("{}", d.max_torque_nm[0]),
                format!("{}", d.max_torque_nm[1]),
                format!("{}", d.max_torque_nm[2]),
                format!("{}", d.max_deflection_m * 1e3),
            ];
            row.extend(d.g.iter().map(|g| format!("{g}")));
            row.push(d.feasible().to_string());
            t.push(row);
        }
        t
    }

    /// The constraints at the exhaustive optimum: value, limit, g.
    pub fn constraints_table(&self, case: &LegCase) -> Table {
        let mut t = Table::new(["constraint", "value", "limit", "unit", "g"]);
        let best = self
            .details
            .designs
            .iter()
            .find(|d| d.design.infill_pct == self.exhaustive.best.infill_pct);
        if let Some(d) = best {
            let o = &case.optimize;
            for (j, name) in CONSTRAINTS.iter().enumerate().take(3) {
                t.push([
                    name.to_string(),
                    fmt_num(d.max_torque_nm[j], 5),
                    fmt_num(o.torque_limit[j].si(), 4),
                    "N m".into(),
                    fmt_num(d.g[j], 3),
                ]);
            }
            t.push([
                CONSTRAINTS[3].to_string(),
                "largest relative excess".into(),
                "0".into(),
                "1".into(),
                fmt_num(d.g[3], 3),
            ]);
            t.push([
                CONSTRAINTS[4].to_string(),
                fmt_num(d.max_deflection_m * 1e3, 4),
                fmt_num(o.deflection_limit.si() * 1e3, 4),
                "mm".into(),
                fmt_num(d.g[4], 3),
            ]);
            t.push([
                CONSTRAINTS[5].to_string(),
                if d.g[5] > 0.0 {
                    "diverged"
                } else {
                    "completed"
                }
                .into(),
                "completed".into(),
                String::new(),
                fmt_num(d.g[5], 3),
            ]);
        }
        t
    }

    /// Text on which constraint decides the optimum.
    pub fn binding_note(&self) -> String {
        let d = &self.details;
        let lighter = if d.excluded_lighter.is_empty() {
            "no design lighter than the optimum is infeasible, so no constraint decides it (without constraints the optimum would be the same)".to_string()
        } else {
            format!(
                "lighter designs are excluded by: {}",
                d.excluded_lighter
                    .iter()
                    .map(|(n, c)| format!("{n} ({c} designs)"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let active = if d.active_at_optimum.is_empty() {
            "no constraint is within 1 % of its limit at the optimum".to_string()
        } else {
            format!(
                "within 1 % of their limit at the optimum: {}",
                d.active_at_optimum.join(", ")
            )
        };
        let violated = if d.violated_by.is_empty() {
            "every design is feasible".to_string()
        } else {
            format!(
                "infeasible designs by constraint: {}",
                d.violated_by
                    .iter()
                    .map(|(n, c)| format!("{n} {c}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        format!("{lighter}; {active}; {violated}.")
    }

    /// Energy over the design grid: one line per links-2–3 infill, against the link-1 infill,
    /// feasible designs marked.
    pub fn landscape_figure(&self) -> Figure {
        let designs = &self.details.designs;
        let mut bs: Vec<f64> = designs.iter().map(|d| d.design.infill_pct[1]).collect();
        bs.sort_by(f64::total_cmp);
        bs.dedup();
        let pattern = designs
            .first()
            .map_or(String::new(), |d| d.design.pattern.clone());
        let pick: Vec<f64> = if bs.len() <= 6 {
            bs.clone()
        } else {
            let k = bs.len() - 1;
            [0, k / 5, 2 * k / 5, 3 * k / 5, 4 * k / 5, k]
                .iter()
                .map(|&i| bs[i])
                .collect()
        };
        let mut fig = Figure::new(
            "energy_landscape",
            format!("Cycle energy over the infill designs ({pattern}); markers: feasible"),
            Axis::new("link 1 infill", "%"),
            Axis::new("energy per cycle", "J"),
        );
        for b in pick {
            let pts: Vec<&DesignValues> = designs
                .iter()
                .filter(|d| d.design.infill_pct[1] == b && d.design.pattern == pattern)
                .collect();
            let x: Vec<f64> = pts.iter().map(|d| d.design.infill_pct[0]).collect();
            let y: Vec<f64> = pts.iter().map(|d| d.energy_j.unwrap_or(f64::NAN)).collect();
            fig = fig.with_series(Series::line(format!("links 2-3 at {b} %"), x, y));
        }
        let feas: Vec<&DesignValues> = designs
            .iter()
            .filter(|d| d.feasible() && d.design.pattern == pattern)
            .collect();
        if !feas.is_empty() {
            fig = fig.with_series(
                Series::line(
                    format!("feasible ({} designs)", feas.len()),
                    feas.iter().map(|d| d.design.infill_pct[0]).collect(),
                    feas.iter()
                        .map(|d| d.energy_j.unwrap_or(f64::NAN))
                        .collect(),
                )
                .with_style(Style::Points),
            );
        }
        fig
    }

    /// PSO convergence across the repeats (median best so far, IQR band).
    pub fn convergence_figure(&self) -> Figure {
        self.details.repeats.convergence_figure(
            "convergence",
            &format!(
                "PSO convergence, {} repeats ({} particles × {} generations)",
                self.details.repeats.runs.len(),
                self.details.pso.particles(),
                self.details.pso.generations()
            ),
            Axis::new("best energy per cycle so far", "J"),
            &|v| v,
        )
    }

    /// A one-line summary.
    pub fn headline(&self) -> String {
        let e = &self.exhaustive.best;
        let p = &self.pso.best;
        format!(
            "exhaustive optimum {}/{} % ({} J, {} of {} designs feasible); PSO best {}/{} % ({} J); {} of {} repeats found the true optimum",
            e.infill_pct[0],
            e.infill_pct[1],
            opt(e.energy_j, 8),
            self.exhaustive.n_feasible,
            self.details.n_designs,
            p.infill_pct[0],
            p.infill_pct[1],
            opt(p.energy_j, 8),
            self.pso.found_true_optimum,
            self.pso.repeats.len()
        )
    }

    /// `summary.json`, CSV tables, figures, the optimum's simulation and `report.html`.
    ///
    /// # Errors
    /// [`Error::Internal`] if a figure cannot be drawn.
    pub fn outputs(&self, case: &LegCase, src: &StudySource) -> Result<OutputSet, Error> {
        let mut set = OutputSet::new();
        let json = serde_json::to_string_pretty(self).map_err(internal)?;
        set.add("summary.json", json + "\n")?;
        set.add("designs.csv", self.designs_table().to_csv())?;
        set.add("repeats.csv", self.repeats_table().to_csv())?;
        set.add("table6.csv", self.table6().to_csv())?;
        set.add("table7.csv", self.table7().to_csv())?;
        set.add(
            "convergence.csv",
            self.details.repeats.convergence_table("energy_j").to_csv(),
        )?;
        let conv = self.convergence_figure();
        let land = self.landscape_figure();
        for f in [&conv, &land] {
            set.add(format!("{}.svg", f.id), f.svg().map_err(internal)?)?;
            set.add(format!("{}.png", f.id), f.png().map_err(internal)?)?;
        }
        if let Some(sim) = self.details.simulations.last() {
            set.add_all("optimum", sim.outputs(case, src)?)?;
        }
        let pso = &self.details.pso;
        let report = Report::new(
            "limbkit leg optimisation",
            format!(
                "limbkit {} · infill choice for minimum energy per gait cycle (seed 001 Sections 6–8)",
                crate::VERSION
            ),
        )
        .section(
            Section::new("Result")
                .paragraph(self.headline())
                .paragraph(self.feasibility_sentence())
                .paragraph(format!(
                    "Energy rises with every link mass (designs.csv), so the optimum is the lightest feasible design; {}",
                    self.binding_note()
                ))
                .paragraph(format!(
                    "Trajectory: {}. Deflection δχ = J K⁻¹ Jᵀ F along the cycle with F = ({}, {}, {}) N in the chain's base frame and the joint stiffness of Table 4 by infill (k1 from link 1's, k2 = k3 from links 2–3's).",
                    case.trajectory_label,
                    case.optimize.force[0].si(),
                    case.optimize.force[1].si(),
                    case.optimize.force[2].si()
                ))
                .table("Constraints at the optimum (g ≤ 0 is satisfied)", self.constraints_table(case))
                .paragraph(format!(
                    "PSO: {} particles, {} generations, {} repeats from master seed {}; memo {}; every design evaluated by {} ({} of {} designs needed the stepped engine).",
                    pso.particles(),
                    pso.generations(),
                    self.pso.repeats.len(),
                    case.optimize.seed,
                    if case.optimize.memo { "on" } else { "off" },
                    match case.optimize.evaluation {
                        Evaluation::Superposition => "superposition (exact while no PID output reaches the voltage limit)",
                        Evaluation::Stepped => "the stepped closed-loop engine",
                    },
                    self.details.stepped_designs,
                    self.details.n_designs
                ))
                .table("PSO repeats", self.repeats_table())
                .figure(&conv)
                .map_err(internal)?
                .figure(&land)
                .map_err(internal)?,
        )
        .section(
            Section::new("Tables 6 and 7 (limbkit's model)")
                .table("Average power per actuator (W)", self.table6())
                .table("Battery life", self.table7()),
        )
        .with_study_file(&src.name, &src.text);
        set.add("report.html", report.to_html())?;
        Ok(set)
    }
}
