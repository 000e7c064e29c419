//! `leg pareto` (the leg study's Pareto front by NSGA-II) against an exhaustive oracle: every
//! design of the paper space evaluated and its feasible non-dominated set computed; the front
//! points' study files re-run to the same objectives; the mass objective against seed 001
//! Table 3 by hand; `[pareto]` errors; the same front with 1 and 4 threads.

use limbkit::actuator::LoadDisturbanceModel;
use limbkit::optimize::nsga2::non_dominated;
use limbkit::optimize::{Control, MultiProblem, Point};
use limbkit::study::StudySource;
use limbkit::study::leg::{self, LegCase, LegParetoProblem, LegProblem};
use limbkit::study::pareto::ParetoStudyOutcome;

fn case_of(text: &str) -> Result<(StudySource, LegCase), limbkit::Error> {
    let src = StudySource::new("test.toml", text);
    let case = leg::load(&src)?.prepare(&Default::default())?;
    Ok((src, case))
}

fn front_of(text: &str) -> Result<ParetoStudyOutcome, limbkit::Error> {
    let (src, case) = case_of(text)?;
    case.pareto(&src, Control::default())
}

/// The default study with `[pareto]` keys and other lines replaced (each `from` must occur).
fn study(edits: &[(&str, &str)]) -> String {
    let mut t = leg::DEFAULT_STUDY.to_string();
    for (from, to) in edits {
        assert!(t.contains(from), "{from}");
        t = t.replacen(from, to, 1);
    }
    t
}

const OBJ3: &str = r#"objectives = ["energy", "deflection", "mass"]"#;
const TORQUE: &str = r#"torque_limit = ["7.5 N m", "7.5 N m", "5.4 N m"]"#;
/// Joint torque limits that every design of the default study meets (the default's 7.5 N m on
/// joint 1 leaves only the 50/50 % design feasible).
const RELAXED: &str = r#"torque_limit = ["20 N m", "20 N m", "20 N m"]"#;

/// Every design's objectives by enumeration of the space; the feasible non-dominated set,
/// duplicates removed, sorted. Also the number of designs.
fn exhaustive_front(text: &str) -> (Vec<Vec<f64>>, usize) {
    let (_src, case) = case_of(text).unwrap();
    let model =
        LoadDisturbanceModel::new(&case.chain, &case.trajectory, &case.drives, &case.settings)
            .unwrap();
    let inner = LegProblem::new(&case, &model).unwrap();
    let checked = case.pareto.check(inner.infill_levels()).unwrap();
    let p = LegParetoProblem::new(inner, &checked).unwrap();
    let space = p.space();
    let n = space.cardinality().unwrap();
    let mut x = vec![0.0; space.dim()];
    let mut feasible = Vec::new();
    for i in 0..n {
        space.point_at(i, &mut x);
        let mut f = vec![0.0; p.objectives()];
        let mut g = vec![0.0; p.constraints()];
        p.evaluate(Point::new(&x), &mut f, &mut g);
        if g.iter().all(|v| *v <= 0.0) && f.iter().all(|v| v.is_finite()) {
            feasible.push(f);
        }
    }
    let mut front: Vec<Vec<f64>> = non_dominated(&feasible)
        .into_iter()
        .map(|i| feasible[i].clone())
        .collect();
    sort_dedup(&mut front);
    (front, n as usize)
}

fn sort_dedup(v: &mut Vec<Vec<f64>>) {
    v.sort_by(|a, b| {
        a.iter()
            .zip(b)
            .map(|(x, y)| x.total_cmp(y))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    v.dedup();
}

fn nsga2_front(o: &ParetoStudyOutcome) -> Vec<Vec<f64>> {
    let mut f: Vec<Vec<f64>> = o.front.iter().map(|p| p.objectives.clone()).collect();
    sort_dedup(&mut f);
    f
}

fn assert_front_is_exhaustive(text: &str, tag: &str) -> ParetoStudyOutcome {
    let t0 = std::time::Instant::now();
    let (truth, designs) = exhaustive_front(text);
    let t_ex = t0.elapsed();
    let o = front_of(text).unwrap();
    eprintln!(
        "{tag}: exhaustive {} of {designs} designs on the front ({:.0} ms); NSGA-II {} points, {} evaluations ({:.0} ms)",
        truth.len(),
        t_ex.as_secs_f64() * 1e3,
        o.front.len(),
        o.evaluations,
        o.elapsed_ms
    );
    assert!(!truth.is_empty());
    assert_eq!(nsga2_front(&o), truth, "{tag}");
    o
}

#[test]
fn default_study_front_equals_exhaustive_with_2_and_3_objectives() {
    // The default torque limits leave one feasible design (50/50 %): the front is that point.
    let o = assert_front_is_exhaustive(leg::DEFAULT_STUDY, "default, 3 objectives");
    assert_eq!(o.front.len(), 1);
    assert_eq!(o.front[0].design[0].value, "50 %");
    assert_eq!(o.front[0].design[1].value, "50 %");
    assert!(o.notes.iter().any(|n| n.contains("Only one design")));
    let two = study(&[(OBJ3, r#"objectives = ["energy", "deflection"]"#)]);
    assert_front_is_exhaustive(&two, "default, 2 objectives");
}

#[test]
fn relaxed_torque_front_equals_exhaustive_with_2_and_3_objectives() {
    // Energy against deflection: a real trade-off (stiffer, denser links weigh more).
    let two = study(&[
        (TORQUE, RELAXED),
        (OBJ3, r#"objectives = ["energy", "deflection"]"#),
    ]);
    let o = assert_front_is_exhaustive(&two, "relaxed torque, energy-deflection");
    assert!(o.front.len() >= 5, "{}", o.front.len());
    let two_m = study(&[
        (TORQUE, RELAXED),
        (OBJ3, r#"objectives = ["deflection", "mass"]"#),
    ]);
    assert_front_is_exhaustive(&two_m, "relaxed torque, deflection-mass");
    // Three objectives, the default population (100) and generations (60).
    let three = study(&[(TORQUE, RELAXED)]);
    let o = assert_front_is_exhaustive(&three, "relaxed torque, 3 objectives");
    assert!(o.front.len() > 40, "{}", o.front.len());
}

/// Relaxed torque limits, energy against deflection, a population holding the whole front.
fn relaxed_two() -> String {
    study(&[
        (TORQUE, RELAXED),
        (OBJ3, r#"objectives = ["energy", "deflection"]"#),
    ])
}

#[test]
fn front_study_files_rerun_to_the_same_objectives_bit_for_bit() {
    let o = front_of(&relaxed_two()).unwrap();
    let n = o.front.len();
    assert!(n > 10);
    for p in [&o.front[0], &o.front[n / 2], &o.front[n - 1]] {
        assert_eq!(p.study_file, format!("studies/{}.toml", p.id));
        let again = front_of(&p.study_text).unwrap();
        assert_eq!(again.front.len(), 1, "{}", p.id);
        assert_eq!(again.evaluations, 1);
        assert_eq!(again.front[0].design, p.design);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&again.front[0].objectives),
            bits(&p.objectives),
            "{}",
            p.id
        );
        assert!(
            again.notes.iter().any(|s| s.contains("no search")),
            "{:?}",
            again.notes
        );
    }
}

/// `[pareto]` pinned to one design (A, B in %), the three objectives.
fn pinned(a: u32, b: u32) -> String {
    study(&[
        (TORQUE, RELAXED),
        (
            "# link1_infill = [50, 60, 70]",
            &format!("link1_infill = [{a}]"),
        ),
        (
            "# links23_infill = [50, 60, 70]",
            &format!("links23_infill = [{b}]"),
        ),
    ])
}

#[test]
fn mass_objective_is_m1_plus_m2_plus_m3_of_table_3() {
    // Seed 001 Table 3, grid pattern: m1(70 %) = 3028 g, m3(70 %) = 1287 g; m1(100 %) =
    // 3179 g, m3(50 %) = 1041 g; m2 = m3 (the paper's "m2 = m3").
    for (a, b, kg) in [
        (70, 70, 3.028 + 2.0 * 1.287),
        (100, 50, 3.179 + 2.0 * 1.041),
    ] {
        let o = front_of(&pinned(a, b)).unwrap();
        assert_eq!(o.front.len(), 1);
        let mass = o.front[0].objectives[2];
        assert!((mass - kg).abs() < 1e-9, "{a}/{b}: {mass} vs {kg}");
        assert_eq!(o.objectives[2].unit, "kg");
        assert_eq!(o.objectives[1].unit, "mm");
        assert_eq!(o.front[0].design[0].value, format!("{a} %"));
    }
}

#[test]
fn bad_pareto_sections_name_the_field() {
    let err = |edits: &[(&str, &str)]| front_of(&study(edits)).unwrap_err().to_string();
    for (to, field) in [
        (r#"objectives = ["energy"]"#, "pareto.objectives"),
        (
            r#"objectives = ["energy", "energy"]"#,
            "pareto.objectives[1]",
        ),
        (
            r#"objectives = ["energy", "speed"]"#,
            "pareto.objectives[1]",
        ),
        (
            r#"objectives = ["energy", "mass", "deflection", "energy"]"#,
            "pareto.objectives[3]",
        ),
    ] {
        let e = err(&[(OBJ3, to)]);
        assert!(e.contains(field), "{to}: {e}");
    }
    let e = err(&[("population = 100 ", "population = 41 ")]);
    assert!(e.contains("pareto.population"), "{e}");
    let e = err(&[("# link1_infill = [50, 60, 70]", "link1_infill = [51]")]);
    assert!(e.contains("pareto.link1_infill[0]"), "{e}");
    let e = err(&[(
        "seed = 1\n# The infill",
        "seed = 1\nspeed = 2\n# The infill",
    )]);
    assert!(e.contains("speed"), "{e}");
}

#[test]
fn same_seed_same_front_with_1_and_4_threads() {
    let text = study(&[(TORQUE, RELAXED)]);
    let on = |k: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .unwrap()
            .install(|| front_of(&text).unwrap())
    };
    let (a, b) = (on(1), on(4));
    assert!(a.front.len() > 10);
    assert_eq!(a.front, b.front);
    assert_eq!(a.hypervolume_history, b.hypervolume_history);
    assert_eq!(a.archive, b.archive);
}
