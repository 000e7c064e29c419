//! The battery study: runtime, gait cycles and steps per charge for a list of loads
//! (seed 001, Section 8, Table 7: seed001.sec8, seed001.table7; arithmetic in
//! [`crate::actuator::battery`], the paper's values in [`crate::papers::ege_kucuk_2023::battery`]).
//!
//! Data flow: study file → [`load`] (units to SI, validation) → [`run`] → [`BatteryOutcome`]
//! (table, figure, `summary.json`, CSV, `report.html`).

use serde::{Deserialize, Serialize};

use super::StudySource;
use super::row::{Row, StudyRows, Tolerance};
use crate::actuator::battery::{Battery, BatteryLife};
use crate::config::parse_toml;
use crate::error::InvalidInput;
use crate::papers::ege_kucuk_2023::battery as paper;
use crate::report::{Axis, Figure, OutputSet, Report, Section, Series, Style, Table, fmt_num};
use crate::study::error::Error;
use crate::units::{Charge, Power, Ratio, Time, Voltage};

/// The embedded default: seed 001's Table 7 case.
pub const DEFAULT_STUDY: &str = include_str!("../../studies/battery.toml");

/// `[battery]` of the study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatterySpec {
    /// Rated capacity (C in the library; write `"4 Ah"` or `"4000 mAh"`).
    pub capacity: Charge,
    /// Nominal pack voltage (V).
    pub nominal_voltage: Voltage,
    /// Usable share of the capacity (1; `"80 %"` = 0.8). Default 1.
    #[serde(default = "one")]
    pub usable_fraction: Ratio,
}

fn one() -> Ratio {
    Ratio::from_si(1.0)
}

/// `[gait]` of the study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitSpec {
    /// Duration of one gait cycle (s).
    pub cycle_time: Time,
    /// Steps per gait cycle (2 for a stride).
    pub steps_per_cycle: f64,
}

/// One `[[load]]`: an average electrical power to evaluate.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// Label for tables and plots.
    pub name: String,
    /// Average electrical power over the gait cycle (W).
    pub average_power: Power,
    /// Where the figure comes from.
    #[serde(default)]
    pub source: Option<String>,
}

/// A battery study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryStudy {
    /// The pack.
    pub battery: BatterySpec,
    /// The gait.
    pub gait: GaitSpec,
    /// Loads to evaluate (at least one).
    #[serde(rename = "load")]
    pub loads: Vec<LoadSpec>,
}

/// One load's result.
#[derive(Debug, Clone, Serialize)]
pub struct LoadResult {
    /// Label.
    pub name: String,
    /// Source of the power figure.
    pub source: Option<String>,
    /// Runtime, cycles and steps.
    #[serde(flatten)]
    pub life: BatteryLife,
}

/// The pack as evaluated, in named units.
#[derive(Debug, Clone, Serialize)]
pub struct PackSummary {
    /// Capacity (A·h).
    pub capacity_ah: f64,
    /// Nominal voltage (V).
    pub nominal_voltage_v: f64,
    /// Usable fraction (1).
    pub usable_fraction: f64,
    /// Usable energy (W·h).
    pub usable_energy_wh: f64,
}

/// The battery study's result.
#[derive(Debug, Clone, Serialize)]
pub struct BatteryOutcome {
    /// The pack.
    pub battery: PackSummary,
    /// Gait cycle duration (s).
    pub cycle_time_s: f64,
    /// Steps per gait cycle.
    pub steps_per_cycle: f64,
    /// One entry per `[[load]]`.
    pub loads: Vec<LoadResult>,
}

/// Parses and validates a battery study file.
///
/// # Errors
/// [`Error::StudyFile`] for syntax, unknown keys, missing fields and units;
/// [`Error::Invalid`] for values out of range (no load, non-positive power, …).
pub fn load(src: &StudySource) -> Result<BatteryStudy, Error> {
    let study: BatteryStudy = parse_toml(&src.text, &src.name)?;
    if study.loads.is_empty() {
        return Err(InvalidInput::new(
            "load",
            "[]",
            "give at least one [[load]] with an average_power",
        )
        .into());
    }
    crate::limits::at_most(
        "load",
        study.loads.len() as u64,
        crate::limits::MAX_LOADS as u64,
        "[[load]] entries",
    )?;
    Ok(study)
}

/// Refuses a result that overflowed (a subnormal power or cycle time), naming the input.
fn finite_life(life: &crate::actuator::battery::BatteryLife, k: usize) -> Result<(), Error> {
    let field = if !life.usable_energy_j.is_finite() {
        "battery.capacity".to_string()
    } else if !(life.runtime_s.is_finite() && life.runtime_h.is_finite()) {
        format!("load[{k}].average_power")
    } else if !(life.gait_cycles.is_finite()
        && life.steps.is_finite()
        && life.energy_per_cycle_j.is_finite())
    {
        "gait.cycle_time".to_string()
    } else {
        return Ok(());
    };
    Err(InvalidInput::new(
        field,
        "",
        "the battery life computed from it is not finite (a value too small or too large)",
    )
    .into())
}

/// Evaluates every load of `study`.
///
/// # Errors
/// [`Error::Invalid`] for a non-physical battery, gait or load.
pub fn run(study: &BatteryStudy) -> Result<BatteryOutcome, Error> {
    let b = Battery::new(
        study.battery.capacity.si(),
        study.battery.nominal_voltage.si(),
        study.battery.usable_fraction.si(),
    )?;
    let mut loads = Vec::with_capacity(study.loads.len());
    for (k, l) in study.loads.iter().enumerate() {
        let life = b
            .life(
                l.average_power.si(),
                study.gait.cycle_time.si(),
                study.gait.steps_per_cycle,
            )
            .map_err(|mut e| {
                if e.field == "average_power" {
                    e.field = format!("load[{k}].average_power");
                }
                e
            })?;
        finite_life(&life, k)?;
        loads.push(LoadResult {
            name: l.name.clone(),
            source: l.source.clone(),
            life,
        });
    }
    Ok(BatteryOutcome {
        battery: PackSummary {
            capacity_ah: b.capacity_c() / 3600.0,
            nominal_voltage_v: b.nominal_voltage_v(),
            usable_fraction: b.usable_fraction(),
            usable_energy_wh: b.usable_energy_j() / 3600.0,
        },
        cycle_time_s: study.gait.cycle_time.si(),
        steps_per_cycle: study.gait.steps_per_cycle,
        loads,
    })
}

impl BatteryOutcome {
    /// One row per load: power, energy per cycle, runtime, cycles, steps.
    pub fn table(&self) -> Table {
        let mut t = Table::new([
            "load",
            "average_power_w",
            "energy_per_cycle_j",
            "runtime_h",
            "gait_cycles",
            "steps",
        ]);
        for l in &self.loads {
            t.push([
                l.name.clone(),
                fmt_num(l.life.average_power_w, 5),
                fmt_num(l.life.energy_per_cycle_j, 5),
                fmt_num(l.life.runtime_h, 4),
                format!("{:.0}", l.life.gait_cycles),
                format!("{:.0}", l.life.steps),
            ]);
        }
        t
    }

    /// Runtime on one charge against average power, with each load marked.
    pub fn figure(&self) -> Figure {
        let pmax = self
            .loads
            .iter()
            .map(|l| l.life.average_power_w)
            .fold(0.0_f64, f64::max)
            * 1.3;
        let pmin = self
            .loads
            .iter()
            .map(|l| l.life.average_power_w)
            .fold(f64::INFINITY, f64::min)
            * 0.5;
        let e_wh = self.battery.usable_energy_wh;
        let xs: Vec<f64> = (0..=200)
            .map(|k| pmin + (pmax - pmin) * f64::from(k) / 200.0)
            .collect();
        let ys: Vec<f64> = xs.iter().map(|p| e_wh / p).collect();
        let mut fig = Figure::new(
            "battery_life",
            format!("Runtime of a {:.1} Wh pack", e_wh),
            Axis::new("average electrical power", "W"),
            Axis::new("runtime per charge", "h"),
        )
        .with_series(Series::line(format!("E / P, E = {:.1} Wh", e_wh), xs, ys));
        for l in &self.loads {
            fig = fig.with_series(
                Series::line(
                    format!("{} ({:.2} h)", l.name, l.life.runtime_h),
                    vec![l.life.average_power_w],
                    vec![l.life.runtime_h],
                )
                .with_style(Style::Points),
            );
        }
        fig
    }

    /// `summary.json`, `battery.csv`, the figure (SVG, PNG) and `report.html`.
    ///
    /// # Errors
    /// [`Error::Internal`] if a figure cannot be drawn.
    pub fn outputs(&self, src: &StudySource) -> Result<OutputSet, Error> {
        let internal = |e: &dyn std::fmt::Display| Error::Internal(e.to_string());
        let fig = self.figure();
        let mut set = OutputSet::new();
        let json = serde_json::to_string_pretty(self).map_err(|e| internal(&e))?;
        set.add("summary.json", json + "\n")?;
        set.add("battery.csv", self.table().to_csv())?;
        set.add("battery_life.svg", fig.svg().map_err(|e| internal(&e))?)?;
        set.add("battery_life.png", fig.png().map_err(|e| internal(&e))?)?;
        let pack = &self.battery;
        let report = Report::new(
            "limbkit battery study",
            format!("limbkit {} · battery life per charge (seed 001 Section 8, Table 7)", crate::VERSION),
        )
        .section(
            Section::new("Battery and gait")
                .paragraph(format!(
                    "Pack: {} Ah at {} V, {} % usable: {} Wh. Gait cycle {} s with {} steps per cycle.",
                    fmt_num(pack.capacity_ah, 5),
                    fmt_num(pack.nominal_voltage_v, 5),
                    fmt_num(pack.usable_fraction * 100.0, 4),
                    fmt_num(pack.usable_energy_wh, 5),
                    fmt_num(self.cycle_time_s, 5),
                    fmt_num(self.steps_per_cycle, 3),
                ))
                .paragraph("Runtime t = u·Q·V / P; gait cycles = t / T; steps = cycles × steps per cycle. No intermediate value is rounded."),
        )
        .section(
            Section::new("Runtime per load")
                .table("Battery life per load (power in W, energy in J, runtime in h)", self.table())
                .figure(&fig)
                .map_err(|e| internal(&e))?,
        )
        .with_study_file(&src.name, &src.text);
        set.add("report.html", report.to_html())?;
        Ok(set)
    }
}

/// The battery study's rows for `limbkit reproduce` (seed 001 Section 8 and Table 7), with the
/// built-in study's full outputs.
///
/// # Errors
/// [`Error::Internal`] if the built-in study fails (it is tested not to).
pub fn rows() -> Result<StudyRows, Error> {
    let src = StudySource::builtin("battery", DEFAULT_STUDY);
    let internal = |e: Error| Error::Internal(format!("built-in battery study: {e}"));
    let out = run(&load(&src).map_err(internal)?).map_err(internal)?;
    Ok(StudyRows {
        rows: table7_rows(&out)?,
        outputs: out.outputs(&src)?,
    })
}

/// Rows of seed 001 Section 8 and Table 7 (battery arithmetic; seed001.sec8, seed001.table7),
/// from the built-in battery study.
fn table7_rows(out: &BatteryOutcome) -> Result<Vec<Row>, Error> {
    let find = |prefix: &str| {
        out.loads
            .iter()
            .find(|l| l.name.starts_with(prefix))
            .ok_or_else(|| Error::Internal(format!("built-in battery study lacks load '{prefix}'")))
    };
    let opt = find("Ege & Kucuk 2023, optimized")?;
    let sup = find("Sup et al.")?;
    let saving_pct = (1.0 - opt.life.average_power_w / sup.life.average_power_w) * 100.0;
    Ok(vec![
        Row::compare(
            "seed001.table7.optimized.battery_life",
            &format!(
                "battery life at {} W ({} V, {} Ah)",
                paper::OPTIMIZED_POWER,
                paper::PACK_NOMINAL_VOLTAGE,
                paper::PACK_CAPACITY_MAH / 1000.0
            ),
            paper::TABLE7_OPTIMIZED_BATTERY_LIFE_H,
            opt.life.runtime_h,
            "h",
            Tolerance::Abs(0.005),
            "118.4 Wh / 32.07 W",
        ),
        Row::compare(
            "seed001.table7.optimized.steps",
            &format!(
                "steps per charge at {} W, 2 steps per 2.52 s cycle",
                paper::OPTIMIZED_POWER
            ),
            paper::TABLE7_OPTIMIZED_STEPS,
            opt.life.steps,
            "steps",
            Tolerance::Rel(0.001),
            "the paper starts from the rounded 3.69 h (3.69 h × 3600 / 2.52 s × 2 = 10,543); unrounded gives 10,548",
        ),
        Row::compare(
            "seed001.table7.sup.battery_life",
            &format!(
                "battery life of Sup et al.'s prosthesis at {} W",
                paper::TABLE7_SUP_POWER
            ),
            paper::TABLE7_SUP_BATTERY_LIFE_H,
            sup.life.runtime_h,
            "h",
            Tolerance::Abs(0.05),
            "118.4 Wh / 66 W = 1.79 h; the paper prints one decimal",
        ),
        Row::compare(
            "seed001.table7.sup.steps",
            "steps per charge of Sup et al.'s prosthesis",
            paper::TABLE7_SUP_STEPS,
            sup.life.steps,
            "steps",
            Tolerance::Rel(0.001),
            "Sup et al.'s 9,000 steps were measured on an amputee, not computed from 66 W and a 2.52 s cycle (ERRATA.md, Battery)",
        ),
        Row::compare(
            "seed001.sec8.power_saving",
            &format!(
                "power saved against Sup et al. (1 − {}/{})",
                paper::OPTIMIZED_POWER,
                paper::TABLE7_SUP_POWER
            ),
            paper::SEC8_POWER_SAVING_PCT,
            saving_pct,
            "%",
            Tolerance::Abs(0.5),
            "",
        ),
        Row::compare(
            "seed001.sec8.extra_battery_life",
            "additional battery life against Sup et al.",
            paper::SEC8_EXTRA_BATTERY_LIFE_H,
            opt.life.runtime_h - sup.life.runtime_h,
            "h",
            Tolerance::Abs(0.01),
            "3.692 h − 1.794 h; the paper subtracts its rounded 3.69 h − 1.80 h",
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_study_is_seed001_table7() {
        let src = StudySource::builtin("battery", DEFAULT_STUDY);
        let out = run(&load(&src).unwrap()).unwrap();
        assert!((out.battery.usable_energy_wh - 118.4).abs() < 1e-9);
        let opt = &out.loads[0];
        assert!((opt.life.runtime_h - 3.6919).abs() < 1e-4);
        assert_eq!(opt.life.steps.round(), 10548.0);
        let sup = &out.loads[3];
        assert!((sup.life.runtime_h - 1.7939).abs() < 1e-4);
        let files = out.outputs(&src).unwrap();
        for f in [
            "summary.json",
            "battery.csv",
            "battery_life.svg",
            "battery_life.png",
            "report.html",
        ] {
            assert!(files.get(f).is_some(), "{f}");
        }
        let summary = String::from_utf8(files.get("summary.json").unwrap().to_vec()).unwrap();
        assert!(summary.contains("\"runtime_h\"") && summary.contains("\"usable_energy_wh\""));
    }

    #[test]
    fn bad_files_are_input_errors_naming_the_field() {
        let src = |t: &str| StudySource::new("s.toml", t);
        let base = DEFAULT_STUDY;
        let e = load(&src(
            &base.replace("capacity = \"4000 mAh\"", "capacity = \"4 kg\"")
        ))
        .unwrap_err();
        assert!(e.is_input_error());
        assert!(
            e.to_string().contains("battery.capacity") && e.to_string().contains("mass"),
            "{e}"
        );
        let e = load(&src(&base.replace("[gait]", "[gait]\nspeed = 1"))).unwrap_err();
        assert!(e.to_string().contains("speed"), "{e}");
        let e = load(&src(&base.replace("cycle_time = \"2.52 s\"", ""))).unwrap_err();
        assert!(e.to_string().contains("cycle_time"), "{e}");
        let s = load(&src(&base.replace("\"32.07 W\"", "\"-3 W\""))).unwrap();
        let e = run(&s).unwrap_err();
        assert!(
            e.is_input_error() && e.to_string().contains("load[0].average_power"),
            "{e}"
        );
    }
}
