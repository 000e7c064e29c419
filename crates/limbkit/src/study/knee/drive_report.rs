//! The drive's part of the knee report: the crank schedule, the motor's operating points over
//! its torque–speed envelope, the winding temperature over the walk, the energy per stride, the
//! envelope's margins per gait phase, and the CSV of the drive cycle (`drive.csv`,
//! `thermal.csv`). No equation of the papers is implemented here.

use super::drive::DriveReport;
use super::drive::RPM;
use super::outcome::KneeOutcome;
use super::report::{internal, opt};
use crate::mechanism::drivetrain::CheckStatus;
use crate::report::{Axis, Figure, OutputSet, Section, Series, Stack, Style, Table, fmt_num};
use crate::study::error::Error;

impl DriveReport {
    /// The gait samples as a table (the `cycle` of the JSON).
    pub fn cycle_table(&self) -> Table {
        let mut t = Table::new([
            "phase_pct",
            "knee_target_deg",
            "knee_deg",
            "crank_rad",
            "knee_moment_nm",
            "motor_rpm",
            "motor_torque_nm",
            "current_a",
            "voltage_v",
            "electrical_power_w",
        ]);
        for r in &self.cycle {
            t.push([
                fmt_num(r.phase_pct, 6),
                fmt_num(r.knee_target_deg, 8),
                fmt_num(r.knee_deg, 8),
                format!("{:.12}", r.crank_rad),
                fmt_num(r.knee_moment_nm, 6),
                fmt_num(r.motor_rpm, 6),
                fmt_num(r.motor_torque_nm, 6),
                opt(r.current_a, 6),
                opt(r.voltage_v, 6),
                opt(r.electrical_power_w, 6),
            ]);
        }
        t
    }

    /// The envelope's checks with their margins per gait phase.
    pub fn envelope_table(&self) -> Table {
        let mut phases: Vec<&str> = Vec::new();
        for c in &self.envelope {
            for m in &c.phase_margins {
                if !phases.contains(&m.phase) {
                    phases.push(m.phase);
                }
            }
        }
        let mut header = vec![
            "check".to_string(),
            "status".into(),
            "limit".into(),
            "worst".into(),
            "at (%)".into(),
        ];
        header.extend(phases.iter().map(|p| format!("margin {p} (%)")));
        let mut t = Table::new(header);
        for c in &self.envelope {
            let status = match c.status {
                CheckStatus::Passed => "passed".to_string(),
                CheckStatus::Failed => "FAILED".to_string(),
                CheckStatus::NotChecked => {
                    format!("not checked (missing {})", c.missing.join(", "))
                }
            };
            let mut row = vec![
                c.name.to_string(),
                status,
                c.limit
                    .map_or("—".into(), |l| format!("{} {}", fmt_num(l, 4), c.unit)),
                c.worst.as_ref().map_or("—".into(), |w| {
                    format!("{} {}", fmt_num(w.value.abs(), 4), c.unit)
                }),
                c.worst
                    .as_ref()
                    .map_or("—".into(), |w| fmt_num(w.phase_pct, 3)),
            ];
            for p in &phases {
                row.push(
                    c.phase_margins
                        .iter()
                        .find(|m| m.phase == *p)
                        .map_or("—".into(), |m| fmt_num(100.0 * m.margin, 3)),
                );
            }
            t.push(row);
        }
        t
    }

    /// Energy per stride and per charge.
    pub fn energy_table(&self) -> Table {
        let mut t = Table::new(["quantity", "value"]);
        let Some(e) = &self.energy else {
            t.push([
                "energy".to_string(),
                "not computed: the motor has no torque constant or resistance".into(),
            ]);
            return t;
        };
        for (k, v) in [
            ("electrical energy per stride (J)", e.electrical_j),
            ("drawn from the supply (J)", e.drawn_j),
            ("regenerated (J)", e.regenerated_j),
            ("copper loss (J)", e.copper_j),
            ("mechanical work at the motor shaft (J)", e.mechanical_j),
            ("friction at the motor shaft (J)", e.friction_j),
            ("work on the knee (J)", e.knee_j),
            (
                "battery per stride, regeneration returned (J)",
                e.battery_with_regen_j,
            ),
            (
                "battery per stride, regeneration dissipated (J)",
                e.battery_without_regen_j,
            ),
        ] {
            t.push([k.to_string(), fmt_num(v, 5)]);
        }
        t.push([
            "strides per charge (with / without regeneration)".to_string(),
            format!(
                "{} / {}",
                opt(e.strides_per_charge, 5),
                opt(e.strides_per_charge_without_regen, 5)
            ),
        ]);
        t
    }

    /// The crank schedule: (a) knee target and the linkage's knee, (b) crank angle, (c) motor
    /// speed over the gait cycle.
    pub fn schedule_figure(&self, id: &str, who: &str) -> Stack {
        let pct: Vec<f64> = self.cycle.iter().map(|r| r.phase_pct).collect();
        let col = |f: &dyn Fn(&super::drive::CycleRow) -> f64| -> Vec<f64> {
            self.cycle.iter().map(f).collect()
        };
        let phase = || Axis::new("gait cycle", "%");
        let a = Figure::new(
            format!("{id}_a"),
            format!("(a) {who}: the knee follows the target clipped to the linkage's swing"),
            phase(),
            Axis::new("knee angle (flexion +)", "deg"),
        )
        .with_series_in(
            Series::line("target", pct.clone(), col(&|r| r.knee_target_deg)),
            (0, 0, 0),
        )
        .with_series_in(
            Series::line(
                "linkage knee on the schedule",
                pct.clone(),
                col(&|r| r.knee_deg),
            )
            .with_style(Style::Points),
            (0, 114, 178),
        );
        let b = Figure::new(
            format!("{id}_b"),
            format!(
                "(b) crank angle by inversion: {} reversals, {} net turns per stride",
                self.schedule.as_ref().map_or(0, |s| s.reversals),
                self.schedule.as_ref().map_or(0, |s| s.turns_per_stride)
            ),
            phase(),
            Axis::new("crank angle (unwrapped)", "deg"),
        )
        .with_series_in(
            Series::line("θ1", pct.clone(), col(&|r| r.crank_rad.to_degrees())),
            (0, 114, 178),
        );
        let c = Figure::new(
            format!("{id}_c"),
            "(c) motor speed",
            phase(),
            Axis::new("motor speed", "rpm"),
        )
        .with_series_in(
            Series::line("motor", pct, col(&|r| r.motor_rpm)),
            (213, 94, 0),
        );
        Stack::new(id, vec![a, b, c])
    }

    /// Operating points over the motor's torque–speed envelope: |torque| against |speed| on
    /// the drive's grid, motoring and generating apart, with the peak torque, current limit,
    /// continuous rating, voltage-limited line at the bus voltage and the maximum speed.
    pub fn envelope_figure(&self, id: &str, who: &str) -> Option<Figure> {
        let g = self.grid.as_ref()?;
        let (mut mx, mut my, mut gx, mut gy) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for j in 0..g.len() {
            let (w, t) = (g.motor_speed_rad_s[j], g.motor_torque_n_m[j]);
            let (x, y) = (w.abs() * RPM, t.abs());
            if w * t >= 0.0 {
                mx.push(x);
                my.push(y);
            } else {
                gx.push(x);
                gy.push(y);
            }
        }
        let w_top = g
            .motor_speed_rad_s
            .iter()
            .fold(0.0f64, |m, w| m.max(w.abs()))
            .max(self.limits.speed_rad_s.as_ref().map_or(0.0, |l| l.0))
            * 1.05;
        let mut f = Figure::new(
            id,
            format!(
                "{who}: operating points over the motor's torque–speed envelope ({})",
                self.motor.name
            ),
            Axis::new("|motor speed|", "rpm"),
            Axis::new("|motor torque|", "N m"),
        )
        .with_series_in(
            Series::line("motoring (power out of the motor)", mx, my).with_style(Style::Points),
            (0, 114, 178),
        )
        .with_series_in(
            Series::line("generating", gx, gy).with_style(Style::Points),
            (0, 158, 115),
        );
        if let Some((t, _)) = &self.limits.torque_n_m {
            f = f.with_hline(format!("torque limit {} N·m", fmt_num(*t, 3)), *t);
        }
        let kt = self.drive_motor.torque_constant;
        if let (Some(kt), Some((i, _))) = (kt, &self.limits.current_a) {
            f = f.with_hline(format!("current limit {} A × Kt", fmt_num(*i, 3)), kt * i);
        }
        if let Some(c) = self.thermal.continuous_torque_nm {
            f = f.with_hline(format!("continuous rating {} N·m", fmt_num(c, 3)), c);
        }
        if let (Some(kt), Some(e), Some((v, _))) =
            (kt, g.electrical.as_ref(), &self.limits.bus_voltage_v)
        {
            let r = e.resistance_ohm;
            let w0 = v / kt;
            let xs: Vec<f64> = (0..=50).map(|k| w0.min(w_top) * k as f64 / 50.0).collect();
            let ys: Vec<f64> = xs.iter().map(|w| kt * (v - kt * w) / r).collect();
            f = f.with_series_in(
                Series::line(
                    format!(
                        "voltage limit at {} V, R at {} °C",
                        fmt_num(*v, 3),
                        fmt_num(self.resistance_temperature_c, 3)
                    ),
                    xs.iter().map(|w| w * RPM).collect(),
                    ys,
                ),
                (213, 94, 0),
            );
        }
        if let Some((w, _)) = &self.limits.speed_rad_s {
            let top = g
                .motor_torque_n_m
                .iter()
                .fold(0.0f64, |m, t| m.max(t.abs()))
                * 1.1;
            f = f.with_series_in(
                Series::line(
                    format!("maximum speed {} rpm", fmt_num(w * RPM, 4)),
                    vec![w * RPM; 2],
                    vec![0.0, top],
                ),
                (204, 121, 167),
            );
        }
        Some(f)
    }

    /// Winding and housing temperature over the walk, with the winding limit.
    pub fn thermal_figure(&self, id: &str, who: &str) -> Option<Figure> {
        let t = &self.thermal;
        if t.series.is_empty() {
            return None;
        }
        let min: Vec<f64> = t.series.iter().map(|p| p.time_s / 60.0).collect();
        let mut f = Figure::new(
            id,
            format!(
                "{who}: winding temperature over a {} min walk",
                fmt_num(t.walk_min, 3)
            ),
            Axis::new("time walking", "min"),
            Axis::new("temperature", "°C"),
        )
        .with_series_in(
            Series::line(
                "winding (hottest in each plotted stride group)",
                min.clone(),
                t.series.iter().map(|p| p.winding_max_c).collect(),
            ),
            (213, 94, 0),
        )
        .with_series_in(
            Series::line(
                "housing",
                min,
                t.series.iter().map(|p| p.housing_c).collect(),
            ),
            (0, 114, 178),
        );
        if let Some(l) = t.limit_c {
            f = f.with_hline(format!("winding limit {} °C", fmt_num(l, 4)), l);
        }
        Some(f)
    }

    /// The thermal series as CSV text.
    pub fn thermal_table(&self) -> Table {
        let mut t = Table::new(["time_min", "winding_c", "winding_max_c", "housing_c"]);
        for p in &self.thermal.series {
            t.push([
                fmt_num(p.time_s / 60.0, 6),
                fmt_num(p.winding_c, 6),
                fmt_num(p.winding_max_c, 6),
                fmt_num(p.housing_c, 6),
            ]);
        }
        t
    }

    /// The drive in words: motor, schedule, heat.
    fn paragraph(&self, who: &str) -> String {
        let s = self.schedule.as_ref();
        let t = &self.thermal;
        let heat = match t.status {
            CheckStatus::NotChecked => format!(
                "the winding temperature could not be followed (missing {})",
                t.missing.join(", ")
            ),
            _ => format!(
                "over a {} min walk at {} °C the winding reaches {} °C (limit {} °C; {}); the RMS motor torque is {} N·m against a continuous rating of {} N·m",
                fmt_num(t.walk_min, 3),
                fmt_num(t.ambient_c, 3),
                opt(t.winding_max_c, 4),
                opt(t.limit_c, 4),
                match (t.minutes_to_limit, t.never) {
                    (Some(m), _) => format!("reached after {} min of walking", fmt_num(m, 4)),
                    (None, true) =>
                        "never reached: the periodic steady state stays below it".into(),
                    (None, false) => "no steady state".into(),
                },
                fmt_num(t.rms_torque_nm, 4),
                opt(t.continuous_torque_nm, 4),
            ),
        };
        match (&self.schedule_error, s) {
            (Some(e), _) => format!("{who}: no crank schedule follows the gait ({e})."),
            (None, Some(s)) => format!(
                "{who}: {} through the chain's fixed ratio {} (motor turns per crank turn; friction: {}). The crank path is found by inverting the linkage (knee(θ1(t)) = target(t)): {} reversals and {} net turns per stride, range-of-motion coverage error up to {}° (RMS {}°). The knee moment acts as a couple on the knee link (virtual work through dK/dθ1); the coupler's translation under the joint force is not counted. Resistance at {} °C; {}. Verdict: {}.",
                self.motor.name,
                fmt_num(self.motor_to_crank_ratio, 4),
                self.motor.friction,
                s.reversals,
                s.turns_per_stride,
                fmt_num(s.rom_error_deg, 4),
                fmt_num(s.rom_error_rms_deg, 4),
                fmt_num(self.resistance_temperature_c, 4),
                heat,
                self.verdict.summary
            ),
            (None, None) => format!("{who}: no schedule."),
        }
    }
}

impl KneeOutcome {
    /// The `[belt] ratios` sweep as a table (empty without one).
    pub fn belt_table(&self) -> Table {
        let mut t = Table::new([
            "belt ratio",
            "motor turns per crank turn",
            "can walk",
            "failed checks",
            "unrun checks",
            "battery per stride (J)",
            "RoM error (deg)",
            "chosen",
        ]);
        for o in &self.belt_options {
            t.push([
                fmt_num(o.ratio, 4),
                fmt_num(o.motor_to_crank_ratio, 4),
                if o.can_walk { "yes" } else { "no" }.to_string(),
                o.failed.to_string(),
                o.not_checked.to_string(),
                opt(o.battery_j_per_stride, 5),
                opt(o.rom_error_deg, 4),
                if o.chosen { "◀" } else { "" }.to_string(),
            ]);
        }
        t
    }

    /// Adds `drive.csv`, `thermal.csv` and the drive figures (SVG + PNG) to `set`; returns the
    /// report section.
    ///
    /// # Errors
    /// [`Error::Internal`] if a figure cannot be drawn.
    pub(super) fn drive_outputs(&self, set: &mut OutputSet) -> Result<Section, Error> {
        set.add("drive.csv", self.drive.cycle_table().to_csv())?;
        set.add("paper_drive.csv", self.paper.drive.cycle_table().to_csv())?;
        set.add("thermal.csv", self.drive.thermal_table().to_csv())?;
        let mut sec = Section::new("The drive along the gait")
            .paragraph(self.drive.paragraph("Designed knee"))
            .paragraph(
                self.paper
                    .drive
                    .paragraph("The paper's design with its own motor"),
            );
        // Without a schedule (the design cannot follow the gait) there is nothing to draw; the
        // paragraph above says why.
        if !self.drive.cycle.is_empty() {
            let sched = self
                .drive
                .schedule_figure("crank_schedule", "designed knee");
            set.add("crank_schedule.svg", sched.svg().map_err(|e| internal(&e))?)?;
            set.add("crank_schedule.png", sched.png().map_err(|e| internal(&e))?)?;
            sec.blocks.push(crate::report::Block::Svg {
                caption: "Crank schedule of the designed knee (crank_schedule.svg)".into(),
                svg: sched.svg().map_err(|e| internal(&e))?,
            });
        }
        for f in [
            self.drive
                .envelope_figure("motor_envelope", "designed knee"),
            self.drive
                .thermal_figure("winding_temperature", "designed knee"),
        ]
        .into_iter()
        .flatten()
        {
            set.add(format!("{}.svg", f.id), f.svg().map_err(|e| internal(&e))?)?;
            set.add(format!("{}.png", f.id), f.png().map_err(|e| internal(&e))?)?;
            sec = sec.figure(&f).map_err(|e| internal(&e))?;
        }
        Ok(sec
            .table(
                "Designed knee: motor envelope, margins per gait phase",
                self.drive.envelope_table(),
            )
            .table("Designed knee: energy", self.drive.energy_table())
            .table(
                "The paper's design: motor envelope",
                self.paper.drive.envelope_table(),
            ))
    }
}
