//! Tests of `limbkit knee pareto`: each front point's pinned study file re-runs to its
//! objectives bit for bit, the front is non-dominated among every feasible design evaluated,
//! the mass objective by hand from the datasheet, field-named errors, and the same front with
//! one thread and several.

use super::*;
use crate::progress::NoProgress;
use crate::study::StudySource;
use crate::study::pareto::ParetoStudyOutcome;

/// The default study with a small budget: 2 geometry runs, NSGA-II 12 × 8.
fn small(objectives: &str) -> String {
    let head = DEFAULT_STUDY
        .split("\n[pareto]")
        .next()
        .unwrap()
        .replace("generations = 100", "generations = 30")
        .replace("repeats = 10", "repeats = 2");
    format!(
        "{head}\n[pareto]\nobjectives = {objectives}\npopulation = 12\ngenerations = 8\nseed = 7\nbelt_ratios = [8, 12]\nmotors = [\"maxon_ec4pole30_305014\", \"maxon_ec4pole30_305013\"]\n"
    )
}

fn front_of(text: &str) -> Result<ParetoStudyOutcome, crate::Error> {
    let s = load(&StudySource::new("small.toml", text))?;
    run_pareto(
        &s,
        text,
        "small.toml",
        GaitBytes::default(),
        &NoProgress,
        None,
    )
}

#[test]
fn front_points_rerun_to_their_objectives_and_are_non_dominated() {
    let out = front_of(&small(r#"["energy", "torque_utilisation"]"#)).unwrap();
    assert!(!out.front.is_empty(), "{:?}", out.notes);
    assert!(out.feasible > 0 && out.evaluated == 12 * 9);
    assert_eq!(out.hypervolume_history.len(), 9);
    // Pinned study files: the same objectives, bit for bit.
    for p in out.front.iter().take(3) {
        let again = front_of(&p.study_text).unwrap();
        assert_eq!(again.front.len(), 1);
        assert_eq!(again.front[0].objectives, p.objectives, "{}", p.id);
        assert_eq!(again.evaluations, 1);
    }
    // No feasible design evaluated dominates a front point.
    for p in &out.front {
        for a in out.archive.iter().filter(|a| a.feasible) {
            let le = a.f.iter().zip(&p.objectives).all(|(x, y)| x <= y);
            let lt = a.f.iter().zip(&p.objectives).any(|(x, y)| x < y);
            assert!(
                !(le && lt),
                "{:?} dominates {} {:?}",
                a.f,
                p.id,
                p.objectives
            );
        }
    }
    // Torque utilisation is a share of the peak torque.
    assert!(
        out.front
            .iter()
            .all(|p| p.objectives[1] > 0.0 && p.objectives[1] <= 1.0)
    );
}

#[test]
fn mass_objective_by_hand_from_the_datasheet() {
    let out = front_of(&small(r#"["energy", "mass"]"#)).unwrap();
    // maxon EC-4pole 30, parts 305013 and 305014: 300 g each (data/motors/*.toml, from the
    // datasheet); the bars at the default 0.324 kg/m; nothing fixed.
    for p in &out.front {
        let mm = |name: &str| -> f64 {
            let v = &p.design.iter().find(|d| d.name == name).unwrap().value;
            v.trim_end_matches(" mm").parse::<f64>().unwrap() * 1e-3
        };
        let bars = mm("r1") + mm("r2") + mm("r3") + mm("rb");
        let hand = bars * 0.324 + 0.300;
        // The design values are printed to 5 significant digits.
        assert!(
            (p.objectives[1] - hand).abs() < 2e-5,
            "{} {}",
            p.objectives[1],
            hand
        );
    }
}

#[test]
fn same_front_with_one_thread_and_several() {
    let text = small(r#"["energy", "torque_utilisation"]"#);
    let run = |k: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .unwrap()
            .install(|| front_of(&text).unwrap())
    };
    let (a, b) = (run(1), run(3));
    let objectives = |o: &ParetoStudyOutcome| -> Vec<Vec<f64>> {
        o.front.iter().map(|p| p.objectives.clone()).collect()
    };
    assert_eq!(objectives(&a), objectives(&b));
    assert_eq!(a.hypervolume_history, b.hypervolume_history);
}

#[test]
fn bad_pareto_input_names_the_field() {
    let err = |objectives: &str, extra: &str| {
        let text = small(objectives) + extra;
        front_of(&text).unwrap_err().to_string()
    };
    assert!(err(r#"["energy"]"#, "").contains("pareto.objectives"));
    assert!(err(r#"["energy", "speed"]"#, "").contains("pareto.objectives[1]"));
    assert!(err(r#"["energy", "energy"]"#, "").contains("pareto.objectives[1]"));
    let four = r#"["energy", "mass", "tracking_error", "torque_utilisation"]"#;
    assert!(err(four, "").contains("pareto.objectives"));
    // A motor without a mass on its datasheet cannot take part in the mass objective.
    let no_mass = small(r#"["energy", "mass"]"#)
        .replace("\"maxon_ec4pole30_305013\"]", "\"maxon_ec45flat_70w_24v\"]");
    let e = front_of(&no_mass).unwrap_err().to_string();
    assert!(e.contains("pareto.motors[1]") && e.contains("mass"), "{e}");
    let bad_ratio =
        small(r#"["energy", "mass"]"#).replace("belt_ratios = [8, 12]", "belt_ratios = [8, -1]");
    assert!(
        front_of(&bad_ratio)
            .unwrap_err()
            .to_string()
            .contains("pareto.belt_ratios[1]")
    );
    let bad_pop = small(r#"["energy", "mass"]"#).replace("population = 12", "population = 3");
    assert!(
        front_of(&bad_pop)
            .unwrap_err()
            .to_string()
            .contains("pareto.population")
    );
    let unknown = small(r#"["energy", "mass"]"#) + "colour = \"red\"\n";
    assert!(
        front_of(&unknown)
            .unwrap_err()
            .to_string()
            .contains("colour")
    );
}
