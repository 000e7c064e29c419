//! `limbkit reproduce`: every built-in paper study, compared with the numbers the papers print.
//!
//! Each row names a printed quantity, the paper's value, limbkit's value, the unit, a tolerance
//! and a status: [`Status::Match`] when the two agree within the stated tolerance,
//! [`Status::Differs`] otherwise (the note gives the reason, usually an erratum from
//! `ERRATA.md`), [`Status::NotReproducible`] when the paper lacks the data to compute it. The
//! status is always *computed* from the two values and the tolerance, never typed in; a row that
//! differs without a stated reason says so.
//!
//! Studies contribute rows through one function each; this module only collects them.

use serde::Serialize;

use super::StudySource;
use super::battery;
use crate::error::Error;
use crate::progress::Progress;
use crate::report::{OutputSet, Table, fmt_num};

/// How a row's limbkit value compares with the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Status {
    /// Within the stated tolerance.
    #[serde(rename = "match")]
    Match,
    /// Outside the tolerance; the note says why.
    #[serde(rename = "differs")]
    Differs,
    /// The paper does not give what is needed to compute the value.
    #[serde(rename = "not reproducible")]
    NotReproducible,
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Status::Match => "match",
            Status::Differs => "differs",
            Status::NotReproducible => "not reproducible",
        })
    }
}

/// The agreement a row asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// |limbkit − paper| ≤ value, in the row's unit.
    Abs(f64),
    /// |limbkit − paper| ≤ value·|paper|.
    Rel(f64),
}

impl Tolerance {
    fn allows(self, paper: f64, limbkit: f64) -> bool {
        let d = (limbkit - paper).abs();
        match self {
            Tolerance::Abs(t) => d <= t,
            Tolerance::Rel(t) => d <= t * paper.abs(),
        }
    }

    fn describe(self, unit: &str) -> String {
        match self {
            Tolerance::Abs(t) => format!("±{} {unit}", fmt_num(t, 3)).trim_end().to_string(),
            Tolerance::Rel(t) => format!("±{} %", fmt_num(t * 100.0, 3)),
        }
    }
}

/// One line of the reproduction table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// Stable identifier, `seed001.table7.optimized.battery_life`.
    pub id: String,
    /// What is compared.
    pub quantity: String,
    /// The printed value, if the paper prints one.
    pub paper: Option<f64>,
    /// limbkit's value, if it can be computed.
    pub limbkit: Option<f64>,
    /// Unit of both values.
    pub unit: String,
    /// The outcome of the comparison.
    pub status: Status,
    /// The tolerance used, as text (`±0.005 h`).
    pub tolerance: String,
    /// Why the row differs or cannot be reproduced, or how the paper's value arises.
    pub note: String,
}

impl Row {
    /// A row comparing `paper` with `limbkit` under `tol`; `note` explains any difference.
    pub fn compare(
        id: &str,
        quantity: &str,
        paper: f64,
        limbkit: f64,
        unit: &str,
        tol: Tolerance,
        note: &str,
    ) -> Self {
        let status = if tol.allows(paper, limbkit) {
            Status::Match
        } else {
            Status::Differs
        };
        let note = if status == Status::Differs && note.is_empty() {
            "differs with no known reason: please report".to_string()
        } else {
            note.to_string()
        };
        Self {
            id: id.to_string(),
            quantity: quantity.to_string(),
            paper: Some(paper),
            limbkit: Some(limbkit),
            unit: unit.to_string(),
            status,
            tolerance: tol.describe(unit),
            note,
        }
    }

    /// A row the paper's data cannot support; `limbkit` is what limbkit computes with its own
    /// stated assumptions, if anything.
    pub fn not_reproducible(
        id: &str,
        quantity: &str,
        paper: Option<f64>,
        limbkit: Option<f64>,
        unit: &str,
        note: &str,
    ) -> Self {
        Self {
            id: id.to_string(),
            quantity: quantity.to_string(),
            paper,
            limbkit,
            unit: unit.to_string(),
            status: Status::NotReproducible,
            tolerance: String::new(),
            note: note.to_string(),
        }
    }
}

/// The result of `limbkit reproduce`.
#[derive(Debug, Clone, Serialize)]
pub struct Reproduction {
    /// Every row, grouped by study.
    pub rows: Vec<Row>,
    /// Each study's full output, by sub-directory (`battery/summary.json`, …).
    #[serde(skip)]
    pub outputs: OutputSet,
}

impl Reproduction {
    /// The rows as a table `id | quantity | paper | limbkit | unit | status | note`.
    pub fn table(&self) -> Table {
        let mut t = Table::new([
            "id", "quantity", "paper", "limbkit", "unit", "status", "note",
        ]);
        let num = |v: Option<f64>| v.map_or_else(|| "—".to_string(), |x| fmt_num(x, 5));
        for r in &self.rows {
            t.push([
                r.id.clone(),
                r.quantity.clone(),
                num(r.paper),
                num(r.limbkit),
                r.unit.clone(),
                r.status.to_string(),
                r.note.clone(),
            ]);
        }
        t
    }
}

/// Rows of seed 001 Section 8 and Table 7 (battery arithmetic), from the built-in battery study.
fn battery_rows(out: &battery::BatteryOutcome) -> Result<Vec<Row>, Error> {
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
            "battery life at 32.07 W (29.6 V, 4 Ah)",
            3.69,
            opt.life.runtime_h,
            "h",
            Tolerance::Abs(0.005),
            "118.4 Wh / 32.07 W",
        ),
        Row::compare(
            "seed001.table7.optimized.steps",
            "steps per charge at 32.07 W, 2 steps per 2.52 s cycle",
            10543.0,
            opt.life.steps,
            "steps",
            Tolerance::Rel(0.001),
            "the paper starts from the rounded 3.69 h (3.69 h × 3600 / 2.52 s × 2 = 10,543); unrounded gives 10,548",
        ),
        Row::compare(
            "seed001.table7.sup.battery_life",
            "battery life of Sup et al.'s prosthesis at 66 W",
            1.8,
            sup.life.runtime_h,
            "h",
            Tolerance::Abs(0.05),
            "118.4 Wh / 66 W = 1.79 h; the paper prints one decimal",
        ),
        Row::compare(
            "seed001.table7.sup.steps",
            "steps per charge of Sup et al.'s prosthesis",
            9000.0,
            sup.life.steps,
            "steps",
            Tolerance::Rel(0.001),
            "Sup et al.'s 9,000 steps were measured on an amputee, not computed from 66 W and a 2.52 s cycle (ERRATA.md, Battery)",
        ),
        Row::compare(
            "seed001.sec8.power_saving",
            "power saved against Sup et al. (1 − 32.07/66)",
            51.0,
            saving_pct,
            "%",
            Tolerance::Abs(0.5),
            "",
        ),
        Row::compare(
            "seed001.sec8.extra_battery_life",
            "additional battery life against Sup et al.",
            1.89,
            opt.life.runtime_h - sup.life.runtime_h,
            "h",
            Tolerance::Abs(0.01),
            "3.692 h − 1.794 h; the paper subtracts its rounded 3.69 h − 1.80 h",
        ),
    ])
}

/// Runs every built-in paper study and collects the comparison rows and the studies' outputs.
///
/// # Errors
/// [`Error::Internal`] if a built-in study fails (they are tested not to).
pub fn run(progress: &dyn Progress) -> Result<Reproduction, Error> {
    let studies = 6;
    progress.start("reproduce: built-in studies", studies);
    let mut rows = Vec::new();
    let mut outputs = OutputSet::new();

    let src = StudySource::builtin("battery", battery::DEFAULT_STUDY);
    let internal = |e: Error| Error::Internal(format!("built-in battery study: {e}"));
    let out = battery::run(&battery::load(&src).map_err(internal)?).map_err(internal)?;
    rows.extend(battery_rows(&out)?);
    outputs.add_all("battery", out.outputs(&src)?)?;
    progress.inc(1);

    rows.extend(super::cycloid::cycloid_rows()?);
    progress.inc(1);

    let (chain_rows, chain_outputs) = super::chain::chain_rows()?;
    rows.extend(chain_rows);
    outputs.add_all("chain", chain_outputs)?;
    progress.inc(1);

    rows.extend(super::fourbar::fourbar_rows()?);
    progress.inc(1);

    rows.extend(super::knee::knee_rows()?);
    progress.inc(1);

    let (leg_rows, leg_outputs) = super::leg::rows::leg_rows()?;
    rows.extend(leg_rows);
    outputs.add_all("leg", leg_outputs)?;
    progress.inc(1);

    progress.finish();
    let mut reproduction = Reproduction {
        rows,
        outputs: OutputSet::new(),
    };
    let json =
        serde_json::to_string_pretty(&reproduction).map_err(|e| Error::Internal(e.to_string()))?;
    outputs.add("reproduce.json", json + "\n")?;
    outputs.add("reproduce.csv", reproduction.table().to_csv())?;
    reproduction.outputs = outputs;
    Ok(reproduction)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::NoProgress;

    #[test]
    fn status_is_computed_from_tolerance() {
        let r = Row::compare("a", "q", 3.69, 3.6919, "h", Tolerance::Abs(0.005), "");
        assert_eq!(r.status, Status::Match);
        let r = Row::compare("a", "q", 9000.0, 5127.0, "steps", Tolerance::Rel(0.001), "");
        assert_eq!(r.status, Status::Differs);
        assert!(r.note.contains("no known reason"));
    }

    #[test]
    fn battery_rows_match_the_paper_except_sup_steps() {
        let rep = run(&NoProgress).unwrap();
        let get = |id: &str| rep.rows.iter().find(|r| r.id == id).unwrap();
        assert_eq!(
            get("seed001.table7.optimized.battery_life").status,
            Status::Match
        );
        assert_eq!(get("seed001.table7.optimized.steps").status, Status::Match);
        assert_eq!(
            get("seed001.table7.optimized.steps")
                .limbkit
                .unwrap()
                .round(),
            10548.0
        );
        assert_eq!(get("seed001.table7.sup.battery_life").status, Status::Match);
        assert_eq!(get("seed001.table7.sup.steps").status, Status::Differs);
        assert_eq!(get("seed001.sec8.power_saving").status, Status::Match);
        assert_eq!(get("seed001.sec8.extra_battery_life").status, Status::Match);
        assert!(rep.outputs.get("battery/report.html").is_some());
        assert!(rep.outputs.get("reproduce.json").is_some());
    }
}
