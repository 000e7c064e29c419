//! The leg energy simulation against the independent reference (`tests/refs/seed001_public.json`,
//! a Python/NumPy/Pinocchio implementation of the same pipeline; PROVENANCE.md), conservation
//! checks, convergence, and the equality of the fast paths with the plain RNEA-calling
//! reference.
//!
//! Tolerance against the reference energies: 1e-9 relative. Both implementations use the same
//! discretisation (ZOH PID every 1 ms, classic RK4 with 10 substeps, loads at the stage times,
//! trapezoid on the substep grid), so they agree to round-off (observed ~1e-14 relative); the
//! reference prints 9 decimals (~5e-12 relative of 100 J), so 1e-9 leaves room for the
//! different summation orders and nothing else.

use limbkit::actuator::sim::Grid;
use limbkit::actuator::{
    DcMotor, DriveSpec, EvalPath, Feedforward, LoadDisturbanceModel, PidGains, Regeneration,
    SimSettings, SimStatus, simulate_coupled, simulate_reference,
};
use limbkit::chain::Chain;
use limbkit::study::StudySource;
use limbkit::study::leg;
use limbkit::trajectory::{Profile, QuinticSpline, State, Trajectory};
use serde_json::Value;

const REFS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/refs/seed001_public.json"
));

fn refs() -> Value {
    serde_json::from_str(REFS).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn vecf(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

fn prosthesis() -> Chain {
    Chain::builtin("prosthesis3").unwrap()
}

/// Mass factors of prosthesis3 (2.91, 1.08, 1.08 kg) for masses m1, m2 = m3.
fn scale(m1: f64, m3: f64) -> [f64; 3] {
    [m1 / 2.91, m3 / 1.08, m3 / 1.08]
}

/// The drive the reference was computed with: Table 5 with La read as 0.121 mH and the printed
/// Kb = 11.8e-3 V·s/rad (`DcMotor::ege_kucuk_2023_printed_kb`); limbkit's default preset now
/// uses Ke = Kt (ERRATA.md). The comparison is of the discretisation, for any constants.
fn reference_drive() -> DriveSpec {
    DriveSpec {
        motor: DcMotor::ege_kucuk_2023_printed_kb(),
        ..DriveSpec::ege_kucuk_2023()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn reference_constants_match_the_presets() {
    let r = refs();
    let c = &r["constants"];
    assert_eq!(f(&c["T"]), limbkit::trajectory::SEED001_CYCLE_S);
    assert_eq!(
        vecf(&c["theta_min"]),
        limbkit::trajectory::SEED001_THETA_MIN
    );
    assert_eq!(
        vecf(&c["theta_max"]),
        limbkit::trajectory::SEED001_THETA_MAX
    );
    let s = SimSettings::default();
    assert_eq!(f(&c["Ts"]), s.sample_time_s);
    let g = Grid::new(&Trajectory::seed001_table2(), &s).unwrap();
    assert_eq!(f(&c["N_ctrl"]) as usize, g.steps);
    // Table 5 as printed, and the La actually used.
    let m = &r["motor_table5_printed"];
    let p = DcMotor::ege_kucuk_2023_printed();
    assert_eq!(f(&m["Jm"]), p.rotor_inertia_kg_m2);
    assert_eq!(f(&m["Ra"]), p.resistance_ohm);
    assert_eq!(f(&m["La"]), p.inductance_h);
    assert_eq!(f(&m["Km"]), p.torque_constant_n_m_per_a);
    assert_eq!(f(&m["Kb"]), p.back_emf_constant_v_s_per_rad);
    assert_eq!(f(&m["Va"]), p.supply_voltage_v);
    let d = DriveSpec::ege_kucuk_2023();
    assert_eq!(f(&m["gb"]), d.gearbox.ratio);
    assert_eq!(f(&m["eta"]), d.gearbox.efficiency);
    assert_eq!(f(&r["La_used_H"]), d.motor.inductance_h);
    for g in r["gains_load_disturbance"].as_array().unwrap() {
        let g = vecf(g);
        let ours = PidGains::ege_kucuk_2023_default();
        assert_eq!(
            g,
            [ours.kp_v_per_rad, ours.ki_v_per_rad_s, ours.kd_v_s_per_rad]
        );
    }
    // The default study carries the reference's limits and force.
    let src = StudySource::builtin("leg", leg::DEFAULT_STUDY);
    let study = leg::load(&src).unwrap();
    let tl: Vec<f64> = study.optimize.torque_limit.iter().map(|t| t.si()).collect();
    assert_eq!(tl, vecf(&c["tau_limit"]));
    assert_eq!(
        study.optimize.deflection_limit.si(),
        f(&c["deflection_limit_m"])
    );
    let fo: Vec<f64> = study.optimize.force.iter().map(|t| t.si()).collect();
    assert_eq!(fo, vecf(&c["F_ext_N"]));
}

#[test]
fn trajectory_samples_match_the_reference() {
    let r = refs();
    let s = &r["trajectory_samples"];
    let t = Trajectory::seed001_table2();
    let (mut q, mut qd, mut qdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for (k, tk) in vecf(&s["t"]).into_iter().enumerate() {
        t.eval_into(tk, &mut q, &mut qd, &mut qdd);
        for (got, key) in [(q, "q"), (qd, "qd"), (qdd, "qdd")] {
            let want = vecf(&s[key][k]);
            for j in 0..3 {
                assert!(
                    (got[j] - want[j]).abs() < 1e-12,
                    "{key}[{k}][{j}] at t = {tk}: {} vs {}",
                    got[j],
                    want[j]
                );
            }
        }
    }
}

#[test]
fn cycle_energies_match_the_reference_in_every_path() {
    let r = refs();
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let d = [reference_drive(); 3];
    let s = SimSettings::default();
    let model = LoadDisturbanceModel::new(&c, &t, &d, &s).unwrap();
    for case in r["total_energy_load_disturbance"].as_array().unwrap() {
        let m = vecf(&case["masses_kg"]);
        assert_eq!(m[1], m[2]);
        let want = f(&case["total_energy_j"]);
        let sc = scale(m[0], m[1]);
        let stepped = model.simulate(&sc, false).unwrap();
        let fast = model.evaluate(&sc).unwrap();
        assert_eq!(stepped.status, SimStatus::Ok);
        assert_eq!(&fast.path[..3], &[EvalPath::Superposition; 3]);
        for (what, got) in [
            ("stepped", stepped.total_energy_j.unwrap()),
            ("superposition", fast.total_energy_j.unwrap()),
        ] {
            assert!(
                rel(got, want) < 1e-9,
                "{what} {:?}: {got} J vs reference {want} J",
                case["infill_pct"]
            );
        }
    }
    // The first design with the plain reference (direct RK4, RNEA at every stage time).
    let m = vecf(&r["total_energy_load_disturbance"][0]["masses_kg"]);
    let plain = simulate_reference(&c, &t, &d, &scale(m[0], m[1]), &s).unwrap();
    let want = f(&r["total_energy_load_disturbance"][0]["total_energy_j"]);
    assert!(rel(plain.total_energy_j.unwrap(), want) < 1e-9);
}

#[test]
fn fast_paths_equal_the_plain_reference_figure_by_figure() {
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let mut d = [DriveSpec::ege_kucuk_2023(); 3];
    d[2].gains = PidGains::new(250.0, 5e4, 1.0);
    let s = SimSettings {
        feedforward: Feedforward::Model,
        derivative_filter_s: Some(2e-4),
        ..SimSettings::default()
    };
    let sc = [0.97, 1.2, 0.9];
    let plain = simulate_reference(&c, &t, &d, &sc, &s).unwrap();
    let model = LoadDisturbanceModel::new(&c, &t, &d, &s).unwrap();
    let stepped = model.simulate(&sc, false).unwrap();
    let fast = model.evaluate(&sc).unwrap();
    for j in 0..3 {
        let (p, q) = (&plain.actuators[j], &stepped.actuators[j]);
        for (what, a, b) in [
            ("energy", p.energy.energy_j, q.energy.energy_j),
            ("resistive", p.energy.resistive_j, q.energy.resistive_j),
            ("max current", p.max_current_a, q.max_current_a),
            ("peak power", p.peak_power_w, q.peak_power_w),
            (
                "tracking",
                p.max_tracking_error_rad,
                q.max_tracking_error_rad,
            ),
            ("fast energy", p.energy.energy_j, fast.energy_j[j]),
            ("fast resistive", p.energy.resistive_j, fast.resistive_j[j]),
            (
                "fast tracking",
                p.max_tracking_error_rad,
                fast.max_tracking_error_rad[j],
            ),
        ] {
            assert!(rel(b, a) < 1e-9, "joint {j} {what}: {b} vs plain {a}");
        }
        // The inductive and EMF parts are small differences: compare on the energy's scale.
        for (what, a, b) in [
            ("inductive", p.energy.inductive_j, q.energy.inductive_j),
            ("fast inductive", p.energy.inductive_j, fast.inductive_j[j]),
            ("emf", p.energy.emf_j, q.energy.emf_j),
            ("fast emf", p.energy.emf_j, fast.emf_j[j]),
        ] {
            assert!(
                (a - b).abs() < 1e-10 * p.energy.energy_j.abs(),
                "joint {j} {what}: {b} vs plain {a}"
            );
        }
        assert_eq!(fast.path[j], EvalPath::Superposition);
    }
}

#[test]
fn saturating_designs_fall_back_to_the_stepped_engine() {
    // A 7 V supply: joint 1 needs ~6 V in steady state and more in the start transient, so
    // its PID output reaches the limit; joints 2 and 3 stay linear.
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let mut d = DriveSpec::ege_kucuk_2023();
    d.motor.supply_voltage_v = 7.0;
    let s = SimSettings::default();
    let model = LoadDisturbanceModel::new(&c, &t, &[d; 3], &s).unwrap();
    let sc = scale(3.179, 1.406);
    let stepped = model.simulate(&sc, false).unwrap();
    assert!(stepped.actuators[0].saturated_steps > 0);
    assert_eq!(stepped.actuators[1].saturated_steps, 0);
    let fast = model.evaluate(&sc).unwrap();
    assert_eq!(fast.path[0], EvalPath::Stepped);
    assert_eq!(fast.path[1], EvalPath::Superposition);
    for j in 0..3 {
        assert!(rel(fast.energy_j[j], stepped.actuators[j].energy.energy_j) < 1e-9);
    }
}

/// Joint 1 from rest at θ_min to θ_max reached at 0.8 s still moving at 1.2 rad/s (and
/// accelerating), the others likewise: every term of the audit is far from zero at the end.
fn moving_end_trajectory() -> Trajectory {
    let (lo, hi) = (
        limbkit::trajectory::SEED001_THETA_MIN,
        limbkit::trajectory::SEED001_THETA_MAX,
    );
    Trajectory::new(
        (0..3)
            .map(|j| {
                let end = State {
                    position: hi[j],
                    velocity: 1.2,
                    acceleration: 3.0,
                };
                Profile::Spline(
                    QuinticSpline::from_states(&[0.0, 0.8], &[State::rest(lo[j]), end]).unwrap(),
                )
            })
            .collect(),
    )
    .unwrap()
}

/// The audits of both modes on `t`, with and without the voltage clamp acting, for a drive
/// with gearbox efficiency 0.9 (so the gearbox-loss term is not zero), on the default grid
/// (1 ms, 10 RK4 substeps).
fn audits(t: &Trajectory) -> Vec<(String, limbkit::actuator::EnergyAudit)> {
    let c = prosthesis();
    let s = SimSettings::default();
    let mut out = Vec::new();
    for supply in [24.0, 7.0] {
        let mut d = DriveSpec::ege_kucuk_2023();
        d.gearbox.efficiency = 0.9;
        d.motor.supply_voltage_v = supply;
        let ld = LoadDisturbanceModel::new(&c, t, &[d; 3], &s)
            .unwrap()
            .simulate(&[1.0; 3], false)
            .unwrap();
        let plain = simulate_reference(&c, t, &[d; 3], &[1.0; 3], &s).unwrap();
        // Coupled: the default study's gains for the link inertia (joint 1 carries ~260× the
        // reflected rotor inertia), with this drive's motor and gearbox.
        let src = StudySource::builtin("leg", leg::DEFAULT_STUDY);
        let case = leg::load(&src)
            .unwrap()
            .prepare(&Default::default())
            .unwrap();
        let mut dc = [d; 3];
        for (j, cd) in case
            .coupled_drives(&[2.91, 1.08, 1.08])
            .unwrap()
            .iter()
            .enumerate()
        {
            dc[j].gains = cd.gains;
        }
        let co = simulate_coupled(&c, t, &dc, &[1.0; 3], &s, false).unwrap();
        assert!(co.status != SimStatus::Diverged, "{:?}", co.divergence);
        let sat = |o: &limbkit::actuator::SimOutcome| {
            o.actuators.iter().map(|a| a.saturated_steps).sum::<usize>()
        };
        if supply < 10.0 {
            assert!(sat(&ld) > 0 && sat(&co) > 0, "the 7 V supply must saturate");
        } else {
            assert_eq!(sat(&ld), 0);
        }
        for (mode, o) in [
            ("load-disturbance", &ld),
            ("reference", &plain),
            ("coupled", &co),
        ] {
            for a in &o.actuators {
                out.push((format!("{mode} {supply} V joint {}", a.joint + 1), a.audit));
            }
        }
        // Coupled: the load work of all joints is the links' energy change (chain.energy at
        // both ends), a balance of its own.
        let load: f64 = co.actuators.iter().map(|a| a.audit.load_work_j).sum();
        let link = co.link_energy_change_j.unwrap();
        assert!(
            rel(load, link) < 1e-6,
            "Σ load work {load} J vs links {link} J"
        );
    }
    out
}

#[test]
fn energy_balance_closes_term_by_term_in_both_modes() {
    let t = moving_end_trajectory();
    for (what, a) in audits(&t) {
        assert!(
            a.closes(1e-6),
            "{what}: residual {:e} of {a:?}",
            a.relative_residual()
        );
        // Each term is integrated on its own: none is negligible at the 1e-6 level here, so
        // the balance tests every one (see the perturbation test).
        for (name, v) in limbkit::actuator::EnergyAudit::NAMES.iter().zip(a.terms()) {
            assert!(v.abs() > 1e-5 * a.scale_j(), "{what}: {name} = {v} J");
        }
    }
    // The seed-001 cycle with the default drive and settings closes too.
    let c = prosthesis();
    let s = SimSettings::default();
    let model = LoadDisturbanceModel::new(
        &c,
        &Trajectory::seed001_table2(),
        &[DriveSpec::ege_kucuk_2023(); 3],
        &s,
    )
    .unwrap();
    for a in &model.simulate(&[1.0; 3], false).unwrap().actuators {
        assert!(a.audit.closes(1e-6), "{:e}", a.audit.relative_residual());
        // With Ke = Kt the back-EMF energy is the shaft work.
        assert!((a.audit.back_emf_j - a.audit.shaft_work_j).abs() <= 1e-6 * a.audit.scale_j());
    }
}

#[test]
fn the_energy_balance_fails_when_any_one_term_is_dropped_or_doubled() {
    let t = moving_end_trajectory();
    for (what, a) in audits(&t) {
        assert!(a.closes(1e-6), "{what}");
        for k in 0..8 {
            for factor in [0.0, 2.0] {
                let mut terms = a.terms();
                terms[k] *= factor;
                let p = limbkit::actuator::EnergyAudit::from_terms(terms);
                assert!(
                    !p.closes(1e-6),
                    "{what}: {} × {factor} still closes ({:e})",
                    limbkit::actuator::EnergyAudit::NAMES[k],
                    p.relative_residual()
                );
            }
        }
    }
}

#[test]
fn the_printed_back_emf_constant_breaks_conservation() {
    // Table 5's Kb = 11.8e-3 V·s/rad ≠ Km = 29.3e-3 N·m/A (La in mH so that it tracks): the
    // electrical and mechanical balances each close, but the energy paid against the
    // back-EMF is Kb/Km = 0.403 of the shaft work, so the conversion balance cannot.
    // On the moving-end trajectory the links gain energy, so the shaft work is not ~0.
    let c = prosthesis();
    let s = SimSettings::default();
    let model =
        LoadDisturbanceModel::new(&c, &moving_end_trajectory(), &[reference_drive(); 3], &s)
            .unwrap();
    let out = model.simulate(&[1.0; 3], false).unwrap();
    for a in &out.actuators[..2] {
        let e = &a.audit;
        assert!(e.electrical_residual_j().abs() < 1e-6 * e.scale_j());
        assert!(e.mechanical_residual_j().abs() < 1e-6 * e.scale_j());
        assert!(rel(e.back_emf_j / e.shaft_work_j, 11.8 / 29.3) < 1e-12);
        assert!(
            e.conversion_residual_j().abs() > 0.5 * e.shaft_work_j.abs(),
            "{e:?}"
        );
        assert!(!e.closes(1e-6), "{e:?}");
    }
}

#[test]
fn substeps_converge() {
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let d = [DriveSpec::ege_kucuk_2023(); 3];
    let e = |m: usize| {
        let s = SimSettings {
            substeps: m,
            ..SimSettings::default()
        };
        LoadDisturbanceModel::new(&c, &t, &d, &s)
            .unwrap()
            .simulate(&[1.0; 3], false)
            .unwrap()
    };
    let (e10, e20, e40) = (e(10), e(20), e(40));
    let tot = |o: &limbkit::actuator::SimOutcome| o.total_energy_j.unwrap();
    assert!(rel(tot(&e20), tot(&e10)) < 1e-3);
    assert!(rel(tot(&e40), tot(&e10)) < 1e-3);
    assert!(rel(tot(&e40), tot(&e20)) < rel(tot(&e20), tot(&e10)));
}

#[test]
fn the_printed_inductance_cannot_track() {
    // Table 5 as printed (La = 0.121 H): the closed-loop poles of any PID sum to −Ra/La =
    // −2.86 s⁻¹. Over a grid of gains, every loop is either unstable (spectral radius > 1:
    // the run is reported diverged) or so slow that joints 1–2 leave the trajectory by more
    // than 0.5 rad, two orders of magnitude above the paper's ~5e-3 rad.
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let s = SimSettings::default();
    let mut d = DriveSpec::ege_kucuk_2023();
    d.motor = DcMotor::ege_kucuk_2023_printed();
    let out = LoadDisturbanceModel::new(&c, &t, &[d; 3], &s)
        .unwrap()
        .simulate(&[1.0; 3], false)
        .unwrap();
    assert_eq!(out.status, SimStatus::Diverged);
    assert!(out.total_energy_j.is_none());
    let (mut stable, mut unstable) = (0, 0);
    for kp in [0.3, 1.0, 10.0, 100.0, 400.0] {
        for ki in [0.0, 100.0, 1e5] {
            for kd in [0.3, 1.0, 1.5, 10.0] {
                d.gains = PidGains::new(kp, ki, kd);
                if limbkit::actuator::loop_spectral_radius(&d, &s)
                    > limbkit::actuator::sim::STABLE_RADIUS
                {
                    unstable += 1;
                    continue;
                }
                stable += 1;
                let o = LoadDisturbanceModel::new(&c, &t, &[d; 3], &s)
                    .unwrap()
                    .simulate(&[1.0; 3], false)
                    .unwrap();
                let e = o.actuators[0]
                    .max_tracking_error_rad
                    .max(o.actuators[1].max_tracking_error_rad);
                assert!(
                    o.status == SimStatus::Diverged || e > 0.5,
                    "gains {kp} {ki} {kd}: {:?}, {e} rad",
                    o.status
                );
            }
        }
    }
    assert!(
        stable >= 3 && unstable >= 30,
        "{stable} stable, {unstable} unstable"
    );
    // With La read as 0.121 mH the default gains track well below 5e-3 rad.
    let ok = LoadDisturbanceModel::new(&c, &t, &[DriveSpec::ege_kucuk_2023(); 3], &s)
        .unwrap()
        .simulate(&[1.0; 3], false)
        .unwrap();
    assert_eq!(ok.status, SimStatus::Ok);
    assert!(ok.actuators.iter().all(|a| a.max_tracking_error_rad < 5e-3));
}

#[test]
fn loop_stability_against_an_exact_discretisation() {
    // Spectral radius of the one-sample map of the unclamped PID + motor loop, computed
    // independently with SciPy (expm of the continuous motor over the held 1 ms, no RK4):
    // 0.9309943836 for La = 0.121 mH with the default gains, 1.0799331581 for La = 0.121 H.
    // RK4 with 10 substeps (hλ ≈ 0.29) matches the exact map to ~1e-4.
    // (Both with Table 5's printed Kb, the constants the SciPy script used.)
    let s = SimSettings::default();
    let d = reference_drive();
    let rho = limbkit::actuator::loop_spectral_radius(&d, &s);
    assert!((rho - 0.9309943836).abs() < 1e-3, "{rho}");
    let mut p = d;
    p.motor = DcMotor::ege_kucuk_2023_printed();
    let rho = limbkit::actuator::loop_spectral_radius(&p, &s);
    assert!((rho - 1.0799331581).abs() < 1e-3, "{rho}");
    // No integral gain: the integrator is decoupled (radius 1, marginal, not unstable).
    let mut m = d;
    m.gains = PidGains::new(400.0, 0.0, 1.5);
    let rho = limbkit::actuator::loop_spectral_radius(&m, &s);
    assert!(rho <= limbkit::actuator::sim::STABLE_RADIUS, "{rho}");
}

#[test]
fn unstable_gains_diverge_without_nan() {
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let mut d = DriveSpec::ege_kucuk_2023();
    d.gains = PidGains::new(5e4, 1e7, 0.0);
    let model = LoadDisturbanceModel::new(&c, &t, &[d; 3], &SimSettings::default()).unwrap();
    assert!(!model.superposition_available(0));
    assert!(model.spectral_radius(0) > 1.0);
    let out = model.simulate(&[1.0; 3], true).unwrap();
    assert_eq!(out.status, SimStatus::Diverged);
    let div = out.divergence.as_ref().unwrap();
    assert!(div.reason.contains("unstable"), "{div:?}");
    // The clamp bounds the states: the run completes as an oscillation, far off the path.
    assert!(out.actuators[0].max_tracking_error_rad > 5e-3);
    let json = serde_json::to_string(&out).unwrap();
    assert!(json.contains("\"total_energy_j\":null") && !json.contains("NaN"));
    let e = model.evaluate(&[1.0; 3]).unwrap();
    assert_eq!(e.status, SimStatus::Diverged);
    assert!(e.total_energy_j.is_none());
    assert!(e.energy_j.iter().all(|v| v.is_finite()));
}

#[test]
fn clipped_regeneration_never_exceeds_the_credited_energy() {
    let c = prosthesis();
    let t = Trajectory::seed001_table2();
    let d = [DriveSpec::ege_kucuk_2023(); 3];
    let run = |r| {
        let s = SimSettings {
            regeneration: r,
            ..SimSettings::default()
        };
        LoadDisturbanceModel::new(&c, &t, &d, &s)
            .unwrap()
            .simulate(&[1.0; 3], false)
            .unwrap()
    };
    let (cr, cl) = (run(Regeneration::Credited), run(Regeneration::Clipped));
    for (a, b) in cr.actuators.iter().zip(&cl.actuators) {
        // Clipped = credited + regenerated energy (what braking fed back).
        assert!(
            (b.energy.energy_j - (a.energy.energy_j + a.energy.regenerated_j)).abs()
                < 1e-9 * b.energy.energy_j.abs().max(1e-9)
        );
        assert!(b.energy.energy_j >= a.energy.energy_j);
    }
}

#[test]
fn coupled_mode_agrees_with_load_disturbance_at_the_paper_optimum() {
    // 60 % / 60 % grid (the paper's optimum masses, Table 3), the study's coupled gains
    // (inertia-scaled, factor 0.5).
    let src = StudySource::builtin("leg", leg::DEFAULT_STUDY);
    let case = leg::load(&src)
        .unwrap()
        .prepare(&Default::default())
        .unwrap();
    let design = case.design.clone();
    assert_eq!(design.infill_pct, [60.0, 60.0]);
    let ld = case
        .simulate(&design, limbkit::actuator::Mode::LoadDisturbance, false)
        .unwrap();
    let co = case
        .simulate(&design, limbkit::actuator::Mode::Coupled, false)
        .unwrap();
    assert_eq!(co.status, SimStatus::Ok);
    let (a, b) = (ld.total_energy_j.unwrap(), co.total_energy_j.unwrap());
    assert!(rel(b, a) < 1e-3, "coupled {b} J vs load-disturbance {a} J");
    assert!(co.actuators.iter().all(|x| x.max_tracking_error_rad < 5e-3));
    // The same gains as the load-disturbance loop do not control the coupled plant.
    let masses = case.masses_of(&design).unwrap();
    let plain = simulate_coupled(
        &case.chain,
        &case.trajectory,
        &case.drives,
        &case.scale_of(&masses),
        &case.settings,
        false,
    )
    .unwrap();
    assert_ne!(plain.status, SimStatus::Ok);
}

#[test]
fn stepped_simulation_is_bit_identical_on_one_or_many_threads() {
    // `simulate` runs the joints in parallel; each joint's figures must not depend on it,
    // including the printed-La drive (saturating, its loop unstable: reported as diverged)
    // and the traced run.
    let chain = prosthesis();
    let traj = Trajectory::seed001_table2();
    let settings = SimSettings::default();
    for (drive, converges) in [
        (DriveSpec::ege_kucuk_2023(), true),
        (
            DriveSpec {
                motor: DcMotor::ege_kucuk_2023_printed(),
                ..DriveSpec::ege_kucuk_2023()
            },
            false,
        ),
    ] {
        let model = LoadDisturbanceModel::new(&chain, &traj, &[drive; 3], &settings).unwrap();
        let s = scale(3.028, 1.287);
        let run = |threads: usize, trace: bool| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| model.simulate(&s, trace).unwrap())
        };
        for trace in [false, true] {
            let one = run(1, trace);
            assert_eq!(one, run(3, trace), "trace = {trace}");
            assert_eq!(
                one.total_energy_j.is_some_and(f64::is_finite),
                converges,
                "{:?}",
                one.status
            );
        }
    }
}
