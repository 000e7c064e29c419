//! The hot paths allocate nothing: FK, Jacobian, RNEA, M(q), forward dynamics, the per-link
//! torque basis and the mass-scaled torque, counted by a counting global allocator
//! (`allocation-counter`, this test binary only).

use limbkit::chain::{Chain, MAX_DOF};
use limbkit::trajectory::Trajectory;

#[test]
fn hot_paths_do_not_allocate() {
    // The counter is live in this binary: a Vec is counted.
    let probe = allocation_counter::measure(|| {
        std::hint::black_box(vec![1.0_f64; 4]);
    });
    assert!(probe.count_total >= 1, "{probe:?}");
    for name in ["prosthesis3", "puma560"] {
        let c = Chain::builtin(name).unwrap();
        let n = c.dof();
        let q: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 + 0.05).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.3 - 0.1 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| 1.0 + 0.2 * i as f64).collect();
        let mut tau = [0.0; MAX_DOF];
        let mut m = [0.0; MAX_DOF * MAX_DOF];
        let mut cols = [[0.0; 6]; MAX_DOF];
        let mut acc = [0.0; MAX_DOF];
        let info = allocation_counter::measure(|| {
            for _ in 0..10 {
                c.end_pose(&q).unwrap();
                c.jacobian_into(&q, &mut cols[..n]).unwrap();
                c.rnea_into(&q, &qd, &qdd, &mut tau[..n]).unwrap();
                c.mass_matrix_into(&q, &mut m[..n * n]).unwrap();
                c.forward_dynamics_into(&q, &qd, &qdd, &mut acc[..n])
                    .unwrap();
                c.torque_by_link_into(&q, &qd, &qdd, &mut m[..n * n])
                    .unwrap();
                c.energy(&q, &qd).unwrap();
            }
        });
        assert_eq!(info.count_total, 0, "{name}: {info:?}");
    }
    // The trajectory evaluation and the torque basis evaluation used along a gait cycle.
    let c = Chain::builtin("prosthesis3").unwrap();
    let tr = Trajectory::seed001_table2();
    let basis = c.torque_basis_along(&tr.sample(0.01).unwrap()).unwrap();
    let (mut q, mut qd, mut qdd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    let info = allocation_counter::measure(|| {
        for k in 0..basis.len() {
            tr.eval_into(k as f64 * 0.01, &mut q, &mut qd, &mut qdd);
            basis.torque_into(k, &[1.0, 1.2, 0.9], &mut tau).unwrap();
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}
