//! `limbkit reproduce` rows of the leg study: Table 6, the optimum, Table 7 at limbkit's
//! optimum, the tracking errors, torques and peak powers of Section 7, and the printed motor
//! (seed001.table5, seed001.table6, seed001.table7, seed001.sec7, seed001.fig8, seed001.fig10,
//! seed001.fig11). The paper's values are `crate::papers::ege_kucuk_2023`'s.
//!
//! Three kinds of row:
//! * **compared** where the paper's own data decide the value (Table 3's masses against
//!   Section 7's, the total mass, the printed inductance's tracking);
//! * **differs** where the paper's own numbers contradict the printed value: the 60 % optimum
//!   against Table 6's lighter 30.30 W row, and Fig. 11's 1,800 W and 2,900 W peaks against the
//!   most a ±24 V supply can drive through Ra at Table 2's speeds
//!   ([`supply_power_bound_w`], limbkit.peak_power.bound);
//! * **not reproducible** where the paper lacks the data, each naming what is missing (the
//!   link lengths, centres of mass and inertias, and the PID gains): every energy, power,
//!   torque and tracking error depends on the model limbkit has to assume
//!   (`builtin:prosthesis3`), so those rows show limbkit's value beside the paper's.
//!
//! Rows with no paper value (how often the PSO repeats found the optimum) are not here: they
//! are in the study's own report (`leg optimize`). The battery arithmetic of Table 7 is in the
//! battery study's rows.

use super::case::{Design, LegCase};
use super::optimization::LegOptimization;
use super::simulation::LegSimulation;
use super::spec::{DEFAULT_STUDY, load};
use crate::actuator::{DcMotor, LoadDisturbanceModel, Mode, SimStatus};
use crate::optimize::pso::Control;
use crate::papers::ege_kucuk_2023::{battery as paper, motor as paper_motor};
use crate::progress::NoProgress;
use crate::report::fmt_num;
use crate::study::StudySource;
use crate::study::error::Error;
use crate::study::row::{Row, Status, StudyRows, Tolerance};

const NO_GEOMETRY: &str = "missing from the paper: the link lengths, centres of mass and inertias; limbkit uses builtin:prosthesis3 (tests/refs/prosthesis3_params.json)";

/// The geometry the paper does not give, for notes that name more missing data.
const NO_GEOMETRY_SHORT: &str = "the link lengths, centres of mass and inertias";

fn internal(e: Error) -> Error {
    Error::Internal(format!("built-in leg study: {e}"))
}

/// The leg study's reproduction rows and outputs (the optimisation's files, and
/// `paper_optimum/`: the simulation of the paper's 60 %/60 % design).
///
/// # Errors
/// [`Error::Internal`] if the built-in study fails (tested not to).
pub fn rows() -> Result<StudyRows, Error> {
    let src = StudySource::builtin("leg", DEFAULT_STUDY);
    let case: LegCase = load(&src)
        .and_then(|s| s.prepare(&Default::default()))
        .map_err(internal)?;
    let opt = case
        .optimize(Control {
            cancel: None,
            progress: &NoProgress,
        })
        .map_err(internal)?;
    let paper_design = Design {
        infill_pct: [paper::OPTIMUM_INFILL_PCT; 2],
        pattern: paper::OPTIMUM_PATTERN.into(),
    };
    let p60 = case
        .simulate(&paper_design, Mode::LoadDisturbance, true)
        .map_err(internal)?;
    let m60 = case.masses_of(&paper_design).map_err(internal)?;
    let mut rows = mass_rows(&m60);
    rows.extend(table6_rows(&opt)?);
    rows.extend(optimum_rows(&opt, &p60));
    rows.extend(table7_rows(&opt));
    rows.extend(section7_rows(&case, &p60, &m60)?);
    rows.push(printed_motor_row(&case, &m60)?);
    let mut outputs = opt.outputs(&case, &src).map_err(internal)?;
    outputs.add_all("paper_optimum", p60.outputs(&case, &src).map_err(internal)?)?;
    Ok(StudyRows { rows, outputs })
}

/// Section 7's masses against Table 3 (the 60 % grid design's `m60`, kg), and the total mass
/// (seed001.sec7, seed001.table3).
fn mass_rows(m60: &[f64; 3]) -> Vec<Row> {
    vec![
        Row::compare(
            "seed001.sec7.optimum.m1",
            "link-1 mass of the 60 % grid design: Section 7 vs Table 3",
            paper::OPTIMUM_M1_G,
            m60[0] * 1e3,
            "g",
            Tolerance::Abs(0.5),
            "",
        ),
        Row::compare(
            "seed001.sec7.optimum.m3",
            "links-2-3 mass of the 60 % grid design: Section 7 vs Table 3",
            paper::OPTIMUM_M3_G,
            m60[2] * 1e3,
            "g",
            Tolerance::Abs(0.5),
            "",
        ),
        Row::compare(
            "seed001.sec7.total_mass",
            "total link mass of the 60 % design, m1 + m2 + m3 with m2 = m3",
            paper::OPTIMUM_TOTAL_MASS,
            m60.iter().sum(),
            "kg",
            Tolerance::Abs(0.005),
            "the paper adds the ankle mass once (m1 + m3 = 3.99 kg); the dynamics carry m2 + m3 (ERRATA.md)",
        ),
    ]
}

/// Table 6: average power per actuator and total of the lightest, heaviest and optimal designs
/// (seed001.table6).
fn table6_rows(opt: &LegOptimization) -> Result<Vec<Row>, Error> {
    let paper6 = [
        ("minimum", "minimum mass", paper::TABLE6_MINIMUM_POWER),
        ("maximum", "maximum mass", paper::TABLE6_MAXIMUM_POWER),
        ("optimized", "optimum", paper::TABLE6_OPTIMIZED_POWER),
    ];
    let mut rows = Vec::new();
    for (key, case_name, paper) in paper6 {
        let r = opt
            .table6
            .iter()
            .find(|r| r.case == case_name)
            .ok_or_else(|| Error::Internal(format!("no Table 6 row '{case_name}'")))?;
        let design = format!("{}/{} %", r.infill_pct[0], r.infill_pct[1]);
        for (j, p) in paper.iter().enumerate() {
            let (id, what, lk) = if j < 3 {
                (
                    format!("seed001.table6.{key}.actuator{}", j + 1),
                    format!("Table 6 {case_name} power, actuator {}", j + 1),
                    r.actuator_avg_power_w.get(j).copied(),
                )
            } else {
                (
                    format!("seed001.table6.{key}.total"),
                    format!("Table 6 {case_name} power, total"),
                    r.total_avg_power_w,
                )
            };
            rows.push(Row::not_reproducible(
                &id,
                &format!("{what} (limbkit: {design} grid)"),
                Some(*p),
                lk,
                "W",
                NO_GEOMETRY,
            ));
        }
    }
    Ok(rows)
}

/// A row whose printed value the paper's own data contradict: `paper` is the printed value,
/// `limbkit` the value the paper's data (or limbkit from them) give, `criterion` what the two
/// should satisfy.
fn differs(
    id: &str,
    quantity: &str,
    paper: f64,
    limbkit: f64,
    unit: &str,
    criterion: &str,
    note: &str,
) -> Row {
    Row {
        id: id.to_string(),
        quantity: quantity.to_string(),
        paper: Some(paper),
        limbkit: Some(limbkit),
        unit: unit.to_string(),
        status: Status::Differs,
        tolerance: criterion.to_string(),
        note: note.to_string(),
    }
}

/// The optimum: the infills against the paper's own Table 6 (its minimum-mass row draws less
/// than its optimum), and the power of the paper's design `p60` (seed001.sec7, seed001.table6).
fn optimum_rows(opt: &LegOptimization, p60: &LegSimulation) -> Vec<Row> {
    let best = &opt.exhaustive.best;
    let table6_min = paper::TABLE6_MINIMUM_POWER[3];
    let opt_note = format!(
        "the paper's own Table 6 contradicts its optimum: the minimum-mass design draws {table6_min} W, {} W less than the 60 % design's {} W, and energy rises with every link mass, so an optimum at 60 % needs a constraint that excludes the lighter designs, which the paper does not show (ERRATA.md); in the paper's own two-variable space limbkit's optimum is the lightest feasible design, {}/{} % ({})",
        fmt_num(paper::OPTIMIZED_POWER - table6_min, 3),
        paper::OPTIMIZED_POWER,
        best.infill_pct[0],
        best.infill_pct[1],
        opt.binding_note()
    );
    let mut rows = Vec::new();
    for (k, name) in [(0, "link 1"), (1, "links 2-3")] {
        rows.push(differs(
            &format!("seed001.sec7.optimum.infill_{}", ["link1", "links23"][k]),
            &format!("optimal {name} infill (grid)"),
            paper::OPTIMUM_INFILL_PCT,
            best.infill_pct[k],
            "%",
            "the optimum draws the least power of the feasible designs",
            &opt_note,
        ));
    }
    rows.push(differs(
        "seed001.table6.optimized_vs_minimum.total",
        "Table 6: total power of the optimum against the paper's own minimum-mass row",
        paper::OPTIMIZED_POWER,
        table6_min,
        "W",
        "optimum ≤ every feasible row",
        "both values are the paper's (Table 6): its optimum draws more than its minimum-mass design, so it is not the energy optimum unless a constraint the paper does not show excludes that design (ERRATA.md)",
    ));
    rows.push(Row::not_reproducible(
        "seed001.sec7.optimum.power_at_60",
        "average power of the paper's optimum design (60 %/60 % grid)",
        Some(paper::OPTIMIZED_POWER),
        p60.total_avg_power_w,
        "W",
        &format!(
            "missing from the paper: {NO_GEOMETRY_SHORT} and the PID gains; limbkit's value is its model's (Ke = Kt, La = 0.121 mH)"
        ),
    ));
    rows
}

/// Table 7 at limbkit's optimum power (seed001.table7).
fn table7_rows(opt: &LegOptimization) -> Vec<Row> {
    let Some(t7) = opt.table7.iter().find(|r| r.case == "optimum") else {
        return Vec::new();
    };
    vec![
        Row::not_reproducible(
            "seed001.table7.limbkit_optimum.battery_life",
            &format!(
                "battery life at limbkit's optimum power ({} W, {} V, {} Ah)",
                fmt_num(t7.average_power_w, 4),
                paper::PACK_NOMINAL_VOLTAGE,
                paper::PACK_CAPACITY_MAH / 1000.0
            ),
            Some(paper::TABLE7_OPTIMIZED_BATTERY_LIFE_H),
            Some(t7.battery_life_h),
            "h",
            "missing from the paper: the link lengths, centres of mass and inertias, and the PID gains, which set the power; limbkit's power is its model's (see the Table 6 rows), and the arithmetic is checked in the seed001.table7 battery rows",
        ),
        Row::not_reproducible(
            "seed001.table7.limbkit_optimum.steps",
            "steps per charge at limbkit's optimum power, 2 steps per 2.52 s cycle",
            Some(paper::TABLE7_OPTIMIZED_STEPS),
            Some(t7.steps),
            "steps",
            "missing from the paper: as the battery-life row (geometry and gains set the power)",
        ),
    ]
}

/// Section 7: tracking errors (Fig. 8), torques (Fig. 10) and peak powers (Fig. 11) at the
/// paper's optimum design (`p60`, masses `m60`; seed001.fig8, seed001.fig10, seed001.fig11).
fn section7_rows(case: &LegCase, p60: &LegSimulation, m60: &[f64; 3]) -> Result<Vec<Row>, Error> {
    let mut rows = Vec::new();
    let mut load_max = [0.0; 3];
    let model =
        LoadDisturbanceModel::new(&case.chain, &case.trajectory, &case.drives, &case.settings)
            .map_err(|e| internal(e.into()))?;
    model
        .max_load_torque(&case.scale_of(m60), &mut load_max)
        .map_err(|e| internal(e.into()))?;
    for (j, paper) in paper_motor::MAX_TRACKING_ERROR.iter().enumerate() {
        rows.push(Row::not_reproducible(
            &format!("seed001.sec7.tracking_error.joint{}", j + 1),
            &format!(
                "largest tracking error of actuator {} at 60 %/60 % (Fig. 8), La = 0.121 mH",
                j + 1
            ),
            Some(*paper),
            Some(p60.actuators[j].max_tracking_error_rad),
            "rad",
            &format!(
                "missing from the paper: {NO_GEOMETRY_SHORT} and the PID gains; limbkit's default preset (Ke = Kt, La = 0.121 mH) tracks every joint within the paper's ~5e-3 rad level"
            ),
        ));
    }
    for (j, paper) in paper_motor::MAX_TORQUE.iter().enumerate() {
        rows.push(Row::not_reproducible(
            &format!("seed001.sec7.max_torque.joint{}", j + 1),
            &format!(
                "largest joint torque of actuator {} at 60 %/60 % (Fig. 10; limbkit: rigid-body load along the trajectory)",
                j + 1
            ),
            Some(*paper),
            Some(load_max[j]),
            "N m",
            NO_GEOMETRY,
        ));
    }
    rows.extend(peak_power_rows(p60));
    Ok(rows)
}

/// The largest power a ±Va supply can drive into a Table 5 motor at joint speed `qd` (W):
/// `Va (Va + K gb |q̇|)/Ra`, the current `(Va + K gb |q̇|)/Ra` when the back-EMF aids the supply
/// (the motor back-driven at that speed), with `K` the larger of Table 5's `Km` and `Kb` (the
/// most generous bound; limbkit.peak_power.bound).
pub fn supply_power_bound_w(qd: f64) -> f64 {
    let k = paper_motor::TORQUE_CONSTANT.max(paper_motor::BACK_EMF_CONSTANT);
    let va = paper_motor::SUPPLY_VOLTAGE;
    va * (va + k * paper_motor::GEAR_RATIO * qd.abs()) / paper_motor::RESISTANCE
}

/// Fig. 11's peak powers against what ±24 V and Ra allow at Table 2's joint speeds
/// (seed001.fig11): both printed values are above the bound, from the paper's own data.
fn peak_power_rows(p60: &LegSimulation) -> Vec<Row> {
    let mut rows = Vec::new();
    for (j, printed) in paper_motor::PEAK_POWER.iter().enumerate() {
        let qd = crate::papers::ege_kucuk_2023::chain::TABLE2_VELOCITY_MAX[j];
        let bound = supply_power_bound_w(qd);
        rows.push(differs(
            &format!("seed001.sec7.peak_power.actuator{}", j + 1),
            &format!(
                "peak electrical power of actuator {} (Fig. 11) against the most a ±24 V supply can drive through Ra = 0.346 Ω at Table 2's {qd} rad/s",
                j + 1
            ),
            *printed,
            bound,
            "W",
            "peak ≤ Va (Va + K gb q̇max)/Ra",
            &format!(
                "from the paper's own data (Table 5: Va = 24 V, Ra = 0.346 Ω, gb = 15, K = max(Km, Kb) = 29.3e-3; Table 2: q̇max = {qd} rad/s): V²/Ra = {} W at stall, {} W with the back-EMF aiding at full speed; {printed} W is beyond both. limbkit's simulated peak at 60 %/60 % is {} W",
                fmt_num(paper_motor::SUPPLY_VOLTAGE.powi(2) / paper_motor::RESISTANCE, 4),
                fmt_num(bound, 4),
                fmt_num(p60.actuators[j].peak_power_w, 3)
            ),
        ));
    }
    rows
}

/// Table 5 as printed: the tracking claim with La = 0.121 H at the paper's design (masses
/// `m60`; seed001.table5).
fn printed_motor_row(case: &LegCase, m60: &[f64; 3]) -> Result<Row, Error> {
    let mut printed = case.drives.clone();
    for dr in &mut printed {
        dr.motor = DcMotor::ege_kucuk_2023_printed();
    }
    let pm = LoadDisturbanceModel::new(&case.chain, &case.trajectory, &printed, &case.settings)
        .map_err(|e| internal(e.into()))?;
    let ps = pm
        .simulate(&case.scale_of(m60), false)
        .map_err(|e| internal(e.into()))?;
    let e1 = ps.actuators[0].max_tracking_error_rad;
    Ok(Row::compare(
        "seed001.table5.la_printed.tracking_error.joint1",
        "largest joint-1 tracking error with Table 5 as printed (La = 0.121 H), default gains",
        paper_motor::MAX_TRACKING_ERROR[0],
        e1,
        "rad",
        Tolerance::Abs(5e-3),
        &format!(
            "{}; the closed-loop poles of any PID sum to −Ra/La = {} s⁻¹ and the current rises at most {} A/s from rest, so no ±24 V PID tracks; the default preset reads La as 0.121 mH (ERRATA.md)",
            if ps.status == SimStatus::Diverged {
                format!(
                    "the loop is unstable (spectral radius {} per sample) and the run diverges",
                    fmt_num(pm.spectral_radius(0), 5)
                )
            } else {
                "the loop does not track".to_string()
            },
            fmt_num(printed[0].motor.closed_loop_pole_sum_per_s(), 3),
            fmt_num(printed[0].motor.max_current_slew_a_per_s(), 3)
        ),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leg_rows_have_the_expected_statuses() {
        let StudyRows { rows, outputs: out } = rows().unwrap();
        let get = |id: &str| rows.iter().find(|r| r.id == id).unwrap();
        assert_eq!(get("seed001.sec7.optimum.m1").status, Status::Match);
        assert_eq!(get("seed001.sec7.optimum.m3").status, Status::Match);
        // 2.91 + 2 × 1.08 = 5.07 kg by hand.
        let tm = get("seed001.sec7.total_mass");
        assert_eq!(tm.status, Status::Differs);
        assert!((tm.limbkit.unwrap() - 5.07).abs() < 1e-12);
        assert_eq!(
            get("seed001.table6.optimized.total").status,
            Status::NotReproducible
        );
        assert_eq!(
            get("seed001.table5.la_printed.tracking_error.joint1").status,
            Status::Differs
        );
        assert_eq!(
            rows.iter()
                .filter(|r| r.id.starts_with("seed001.table6.") && r.id.matches('.').count() == 3)
                .count(),
            13
        );
        // The paper's own numbers contradict these (item 5 of issue 14).
        for id in [
            "seed001.sec7.optimum.infill_link1",
            "seed001.sec7.optimum.infill_links23",
            "seed001.table6.optimized_vs_minimum.total",
            "seed001.sec7.peak_power.actuator1",
            "seed001.sec7.peak_power.actuator2",
        ] {
            assert_eq!(get(id).status, Status::Differs, "{id}");
        }
        // 24 V × (24 V + 29.3e-3 × 15 × 2.85 V) / 0.346 Ω = 1751.6 W by hand, below 2900 W;
        // joint 1 at 1.65 rad/s: 1715.0 W, below 1800 W.
        let p2 = get("seed001.sec7.peak_power.actuator2").limbkit.unwrap();
        assert!((p2 - 24.0 * (24.0 + 0.0293 * 15.0 * 2.85) / 0.346).abs() < 1e-9);
        assert!((get("seed001.sec7.peak_power.actuator1").limbkit.unwrap() - 1715.0).abs() < 0.1);
        assert_eq!(
            get("seed001.table6.optimized_vs_minimum.total").limbkit,
            Some(30.30)
        );
        // Every row has a paper value; every not-reproducible row names what is missing.
        for r in &rows {
            assert!(r.paper.is_some(), "{}", r.id);
            if r.status == Status::NotReproducible {
                assert!(
                    r.note.contains("missing from the paper"),
                    "{}: {}",
                    r.id,
                    r.note
                );
            }
        }
        assert!(
            !rows
                .iter()
                .any(|r| r.id == "seed001.sec7.pso.found_true_optimum")
        );
        assert!(out.get("report.html").is_some());
        assert!(out.get("paper_optimum/power.png").is_some());
        assert!(rows.iter().all(|r| r.limbkit.is_none_or(f64::is_finite)));
    }
}
