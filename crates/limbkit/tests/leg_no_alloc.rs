//! The leg study's hot path allocates nothing: a design's energy by superposition and by the
//! stepped engine (its fallback), counted by a counting global allocator (`allocation-counter`,
//! this test binary only).

use limbkit::actuator::{DriveSpec, EvalPath, LoadDisturbanceModel, SimSettings};
use limbkit::chain::Chain;
use limbkit::trajectory::Trajectory;

#[test]
fn design_evaluation_does_not_allocate() {
    let probe = allocation_counter::measure(|| {
        std::hint::black_box(vec![1.0_f64; 4]);
    });
    assert!(probe.count_total >= 1, "{probe:?}");
    let c = Chain::builtin("prosthesis3").unwrap();
    let t = Trajectory::seed001_table2();
    let d = [DriveSpec::ege_kucuk_2023(); 3];
    let model = LoadDisturbanceModel::new(&c, &t, &d, &SimSettings::default()).unwrap();
    let mut tau = [0.0; 3];
    let info = allocation_counter::measure(|| {
        for k in 0..5 {
            let s = [1.0 + 0.01 * k as f64, 0.95, 1.1];
            let e = model.evaluate(&s).unwrap();
            assert_eq!(e.path[0], EvalPath::Superposition);
            std::hint::black_box(model.evaluate_with(&s, false).unwrap());
            model.max_load_torque(&s, &mut tau).unwrap();
        }
    });
    assert_eq!(info.count_total, 0, "superposition: {info:?}");
    // A 7 V supply saturates joint 1: its energy comes from the stepped engine.
    let mut low = DriveSpec::ege_kucuk_2023();
    low.motor.supply_voltage_v = 7.0;
    let model = LoadDisturbanceModel::new(&c, &t, &[low; 3], &SimSettings::default()).unwrap();
    let s = [3.179 / 2.91, 1.406 / 1.08, 1.406 / 1.08];
    let info = allocation_counter::measure(|| {
        let e = model.evaluate(&s).unwrap();
        assert_eq!(e.path[0], EvalPath::Stepped);
    });
    assert_eq!(info.count_total, 0, "stepped fallback: {info:?}");
}
