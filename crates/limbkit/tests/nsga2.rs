//! NSGA-II acceptance tests (issue 17): ZDT1–3 and DTLZ2 against their analytic fronts (IGD
//! thresholds below) and against pymoo 0.6.1.5's NSGA-II (`tests/refs/pymoo_nsga2.json`, made by
//! `tools/refs/pymoo_reference.py`, see `tests/refs/PROVENANCE.md`): hypervolumes within 1 %; the
//! hypervolume code against pymoo's on identical points; a constrained and a mixed
//! integer/level problem against exact fronts; bit-identical fronts with 1 and 4 threads.

use limbkit::optimize::multi_testfns::{MultiFunction, MultiTestProblem};
use limbkit::optimize::nsga2::non_dominated;
use limbkit::optimize::{
    MultiProblem, Nsga2, Parallelism, Point, Space, Variable, hypervolume, igd,
};
use serde_json::Value;

fn refs() -> Value {
    serde_json::from_str(include_str!("refs/pymoo_nsga2.json")).unwrap()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// IGD thresholds against 1000 points of the analytic front (DTLZ2: the 861-point Das–Dennis
/// lattice). 100 points spread evenly along ZDT1's front (length ≈ 1.48) are ~0.015 apart, so
/// even a perfectly converged front has an IGD of about a quarter of that (~0.004; pymoo's
/// median is 0.0045, in the JSON); 0.01 allows about twice that. DTLZ2's 100 points on an octant
/// of the unit sphere (area π/2) are ~0.13 apart and pymoo's median is 0.070; 0.09 allows the
/// spread of the seeds.
const IGD_MAX: [(MultiFunction, f64); 4] = [
    (MultiFunction::Zdt1, 0.01),
    (MultiFunction::Zdt2, 0.01),
    (MultiFunction::Zdt3, 0.01),
    (MultiFunction::Dtlz2, 0.09),
];

#[test]
fn test_problems_reach_their_fronts_and_pymoo_hypervolumes() {
    let r = refs();
    let settings = Nsga2::default();
    assert_eq!(settings.evaluations(), 25_100, "pymoo's n_gen = 251 run");
    for (function, igd_max) in IGD_MAX {
        let p = MultiTestProblem::new(function);
        let reference = p.reference_point();
        let truth = p.pareto_front(1000);
        let (mut hvs, mut igds) = (Vec::new(), Vec::new());
        for seed in 1..=5 {
            let out = settings.minimize(&p, seed).unwrap();
            let front = out.front_objectives();
            hvs.push(hypervolume(&front, &reference).unwrap());
            igds.push(igd(&front, &truth).unwrap());
        }
        let (hv, ig) = (median(hvs), median(igds));
        let pr = &r["problems"][function.name()];
        let hv_pymoo = pr["hv_median"].as_f64().unwrap();
        let hv_true = pr["hv_true_front"].as_f64().unwrap();
        eprintln!(
            "{}: HV {hv:.6} (pymoo {hv_pymoo:.6}, true front {hv_true:.6}), IGD {ig:.5} (pymoo {:.5})",
            function.name(),
            pr["igd_median"].as_f64().unwrap()
        );
        assert!(
            (hv / hv_pymoo - 1.0).abs() < 0.01,
            "{}: HV {hv} vs pymoo {hv_pymoo}",
            function.name()
        );
        assert!(hv <= hv_true * 1.0001, "no front beats the true one");
        assert!(ig < igd_max, "{}: IGD {ig} >= {igd_max}", function.name());
    }
}

#[test]
fn hypervolume_matches_pymoo_on_the_same_points() {
    let r = refs();
    for f in MultiFunction::ALL {
        let pr = &r["problems"][f.name()];
        let pts: Vec<Vec<f64>> = serde_json::from_value(pr["check_front"].clone()).unwrap();
        let reference: Vec<f64> = serde_json::from_value(pr["reference_point"].clone()).unwrap();
        let ours = hypervolume(&pts, &reference).unwrap();
        let theirs = pr["check_hv"].as_f64().unwrap();
        assert!(
            (ours - theirs).abs() <= 1e-12 * theirs,
            "{}: {ours} vs {theirs}",
            f.name()
        );
    }
    // Our analytic fronts at pymoo's sizes (ZDT: 100 points, f1 = linspace(0, 1, 100), the
    // same points for ZDT1/2; ZDT3 sampled differently; DTLZ2: the same 861-point lattice)
    // have pymoo's hypervolumes: within 1e-9 for identical points, 1 % for ZDT3.
    for (f, n, tol) in [
        (MultiFunction::Zdt1, 100, 1e-9),
        (MultiFunction::Zdt2, 100, 1e-9),
        (MultiFunction::Zdt3, 100, 0.01),
        (MultiFunction::Dtlz2, 861, 1e-9),
    ] {
        let p = MultiTestProblem::new(f);
        let ours = hypervolume(&p.pareto_front(n), &p.reference_point()).unwrap();
        let theirs = r["problems"][f.name()]["hv_true_front"].as_f64().unwrap();
        assert!(
            (ours / theirs - 1.0).abs() < tol,
            "{}: {ours} vs {theirs}",
            f.name()
        );
    }
}

/// ZDT1 with the constraint f1 ≥ 0.5 (g = 0.5 − x1 ≤ 0): the front is f2 = 1 − √f1 on [0.5, 1].
struct HalfZdt1(MultiTestProblem);

impl MultiProblem for HalfZdt1 {
    fn space(&self) -> &Space {
        self.0.space()
    }
    fn objectives(&self) -> usize {
        2
    }
    fn constraints(&self) -> usize {
        1
    }
    fn evaluate(&self, x: Point<'_>, f: &mut [f64], g: &mut [f64]) {
        self.0.evaluate(x, f, &mut []);
        g[0] = 0.5 - x.value(0);
    }
}

#[test]
fn constrained_domination_keeps_the_feasible_part_of_the_front() {
    let p = HalfZdt1(MultiTestProblem::new(MultiFunction::Zdt1));
    let out = Nsga2::default().minimize(&p, 7).unwrap();
    assert!(out.front.iter().all(|i| i.feasible && i.f[0] >= 0.5));
    let truth: Vec<Vec<f64>> = (0..500)
        .map(|k| {
            let f1 = 0.5 + 0.5 * k as f64 / 499.0;
            vec![f1, 1.0 - f1.sqrt()]
        })
        .collect();
    let v = igd(&out.front_objectives(), &truth).unwrap();
    assert!(v < 0.01, "IGD {v}");
}

/// Integer x in 0..=20 and one of 5 materials (levels): f1 = x + a[l], f2 = (20 − x)² / 10 + b[l].
struct Mixed(Space);
const A: [f64; 5] = [0.0, 3.0, 1.0, 6.0, 2.5];
const B: [f64; 5] = [5.0, 0.0, 2.0, -1.0, 4.0];

impl MultiProblem for Mixed {
    fn space(&self) -> &Space {
        &self.0
    }
    fn objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: Point<'_>, f: &mut [f64], _g: &mut [f64]) {
        let (n, l) = (x.value(0), x.level(1));
        f[0] = n + A[l];
        f[1] = (20.0 - n).powi(2) / 10.0 + B[l];
    }
}

#[test]
fn mixed_integer_level_front_equals_the_enumerated_one() {
    let p = Mixed(
        Space::new(vec![
            Variable::integer("n", 0, 20).unwrap(),
            Variable::levels("material", ["a", "b", "c", "d", "e"]).unwrap(),
        ])
        .unwrap(),
    );
    let mut all = Vec::new();
    for n in 0..=20 {
        for l in 0..5 {
            let mut f = vec![0.0; 2];
            p.evaluate(Point::new(&[n as f64, l as f64]), &mut f, &mut []);
            all.push(f);
        }
    }
    let mut truth: Vec<Vec<f64>> = non_dominated(&all)
        .into_iter()
        .map(|i| all[i].clone())
        .collect();
    truth.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    truth.dedup();
    let s = Nsga2::builder()
        .population(40)
        .generations(60)
        .build()
        .unwrap();
    let out = s.minimize(&p, 3).unwrap();
    assert!(
        out.population
            .iter()
            .all(|i| i.x[0].fract() == 0.0 && i.x[1].fract() == 0.0)
    );
    assert_eq!(
        out.front_objectives(),
        truth,
        "{} of {} points",
        out.front.len(),
        truth.len()
    );
}

fn bits(out: &limbkit::optimize::Nsga2Outcome) -> Vec<u64> {
    out.population
        .iter()
        .flat_map(|i| i.x.iter().chain(&i.f))
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn fronts_are_bit_identical_with_one_and_four_threads() {
    let p = MultiTestProblem::new(MultiFunction::Dtlz2);
    let run = |threads: usize, mode: Parallelism| {
        let s = Nsga2::builder()
            .population(60)
            .generations(40)
            .parallelism(mode)
            .hypervolume_reference(Some(p.reference_point()))
            .build()
            .unwrap();
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| s.minimize(&p, 11).unwrap())
    };
    let one = run(1, Parallelism::Parallel);
    let four = run(4, Parallelism::Parallel);
    let serial = run(4, Parallelism::Serial);
    assert_eq!(bits(&one), bits(&four));
    assert_eq!(bits(&one), bits(&serial));
    assert_eq!(one.history, four.history);
    // The hypervolume over generations never decreases much (elitism keeps the first front;
    // crowding may trade a little volume for spread) and grows overall.
    let hv: Vec<f64> = one.history.iter().map(|h| h.hypervolume.unwrap()).collect();
    assert!(hv[hv.len() - 1] > hv[0]);
}
