//! The leg study end to end: the infill optimisation against independent checks (RNEA along
//! the trajectory, monotonicity of energy in mass, battery arithmetic), the gait-derived
//! trajectory, and study-file errors.

use limbkit::actuator::{Mode, SimStatus};
use limbkit::chain::Chain;
use limbkit::optimize::Control;
use limbkit::study::StudySource;
use limbkit::study::leg::{self, Design, LegCase};
use limbkit::trajectory::{LimitKind, Trajectory};

fn case_from(text: &str) -> Result<LegCase, limbkit::Error> {
    let src = StudySource::new("test.toml", text);
    leg::load(&src)?.prepare(&Default::default())
}

fn default_case() -> LegCase {
    case_from(leg::DEFAULT_STUDY).unwrap()
}

/// Largest |τ_j| along the seed-001 cycle (1 ms grid) for the given link masses, by the
/// chain's RNEA on a mass-scaled copy (independent of the study's torque basis).
fn max_torques(m1: f64, m3: f64) -> [f64; 3] {
    let c = Chain::builtin("prosthesis3")
        .unwrap()
        .with_mass_scale(&[m1 / 2.91, m3 / 1.08, m3 / 1.08])
        .unwrap();
    let mut s = Trajectory::seed001_table2().sample(1e-3).unwrap();
    c.torques_along(&mut s).unwrap();
    [0, 1, 2].map(|j| s.max_abs(j, LimitKind::Effort))
}

#[test]
fn the_optimum_is_the_lightest_feasible_design_and_pso_finds_it() {
    let case = default_case();
    let o = case.optimize(Control::default()).unwrap();
    // Table 3 grid: 50 %/50 % is 2871 g / 1041 g, the lightest design.
    assert_eq!(o.exhaustive.best.infill_pct, [50.0, 50.0]);
    assert!(o.exhaustive.best.feasible);
    // Independently: joint 1 needs at most 7.5 N·m at 50/50 but more at 52/52 (RNEA).
    let t50 = max_torques(2.871, 1.041);
    let t52 = max_torques(2.880, 1.050);
    assert!(t50[0] < 7.5 && t52[0] > 7.5, "{t50:?} {t52:?}");
    let d50 = &o.details.designs[0];
    assert_eq!(d50.design.infill_pct, [50.0, 50.0]);
    for (got, want) in d50.max_torque_nm.iter().zip(&t50) {
        assert!((got - want).abs() < 1e-9 * want.max(1.0));
    }
    // Energy rises with every link mass (grid masses increase with infill).
    let designs = &o.details.designs;
    for a in designs {
        for b in designs {
            if a.masses_kg[0] <= b.masses_kg[0]
                && a.masses_kg[1] <= b.masses_kg[1]
                && a.masses_kg != b.masses_kg
            {
                assert!(a.energy_j.unwrap() < b.energy_j.unwrap());
            }
        }
    }
    // PSO: most repeats find the oracle's optimum; none beats it.
    assert_eq!(o.pso.repeats.len(), 10);
    assert!(
        o.pso.found_true_optimum >= 6,
        "{}",
        o.pso.found_true_optimum
    );
    for r in &o.pso.repeats {
        if r.feasible {
            assert!(r.energy_j.unwrap() >= o.exhaustive.best.energy_j.unwrap());
        }
    }
    assert_eq!(
        o.pso.found_true_optimum,
        o.pso
            .repeats
            .iter()
            .filter(|r| r.found_true_optimum)
            .count()
    );
    // Table 6: lightest, heaviest, optimum; Table 7 = 118.4 Wh / P and 2 steps per 2.52 s.
    assert_eq!(o.table6[0].infill_pct, [50.0, 50.0]);
    assert_eq!(o.table6[1].infill_pct, [100.0, 100.0]);
    let p = o.table6[2].total_avg_power_w.unwrap();
    let s: f64 = o.table6[2].actuator_avg_power_w.iter().sum();
    assert!((p - s).abs() < 1e-9 * p);
    assert!((o.table7[2].battery_life_h - 118.4 / p).abs() < 1e-9);
    assert!((o.table7[2].steps - 118.4 / p * 3600.0 / 2.52 * 2.0).abs() < 1e-6);
    assert!(o.table6[1].total_avg_power_w.unwrap() > p);
    // The average power equals the optimum's energy over the cycle.
    assert!((p * 2.52 - o.exhaustive.best.energy_j.unwrap()).abs() < 1e-9 * p);
    let json = serde_json::to_value(&o).unwrap();
    for k in ["pso", "exhaustive", "table6", "table7"] {
        assert!(json.get(k).is_some(), "{k}");
    }
    assert!(json["exhaustive"]["n_feasible"].as_u64().unwrap() >= 1);
    let files = o
        .outputs(&case, &StudySource::builtin("leg", leg::DEFAULT_STUDY))
        .unwrap();
    for f in [
        "summary.json",
        "designs.csv",
        "convergence.png",
        "energy_landscape.png",
        "optimum/power.png",
        "report.html",
    ] {
        assert!(files.get(f).is_some(), "{f}");
    }
}

#[test]
fn simulate_json_has_the_documented_fields() {
    let case = default_case();
    let s = case
        .simulate(&case.design, Mode::LoadDisturbance, false)
        .unwrap();
    let v = serde_json::to_value(&s).unwrap();
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    let sorted = |a: &[&str]| {
        let mut k: Vec<String> = a.iter().map(|s| s.to_string()).collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&v),
        sorted(&[
            "design",
            "mode",
            "status",
            "actuators",
            "total_energy_j",
            "total_avg_power_w",
            "battery",
            "battery_design",
            "energy_balance_closes",
            "link_energy_change_j"
        ])
    );
    assert_eq!(keys(&v["design"]), sorted(&["infill_pct", "masses_kg"]));
    assert_eq!(keys(&v["battery"]), sorted(&["hours", "steps"]));
    assert_eq!(v["mode"], "load-disturbance");
    assert_eq!(v["status"], "ok");
    assert_eq!(v["design"]["masses_kg"][0], 2.91);
    assert_eq!(
        keys(&v["actuators"][0]),
        sorted(&[
            "joint",
            "energy_j",
            "energy_resistive_j",
            "energy_inductive_j",
            "energy_emf_j",
            "avg_power_w",
            "peak_power_w",
            "max_current_a",
            "max_voltage_v",
            "max_torque_nm",
            "max_tracking_error_rad",
            "energy_audit",
            "energy_balance_residual"
        ])
    );
    assert_eq!(v["energy_balance_closes"], true);
    // Battery with its efficiency: E⁺/η − η E⁻ and E⁺/η per cycle, by hand from the parts.
    let b = s.battery_design.as_ref().unwrap();
    let drawn: f64 = s
        .outcome
        .actuators
        .iter()
        .map(|a| a.energy.signed_energy_j + a.energy.regenerated_j)
        .sum();
    assert!((b.efficiency - 0.95).abs() < 1e-12);
    assert!((b.drawn_per_cycle_j - drawn).abs() < 1e-12 * drawn);
    let with = b.with_regeneration.unwrap();
    let without = b.without_regeneration.unwrap();
    let e_with = drawn / 0.95 - 0.95 * b.regenerated_per_cycle_j;
    assert!((with.energy_per_cycle_j - e_with).abs() < 1e-9 * e_with);
    assert!((without.energy_per_cycle_j - drawn / 0.95).abs() < 1e-9 * drawn);
    assert!((with.runtime_h - 118.4 * 3600.0 / e_with * 2.52 / 3600.0).abs() < 1e-9);
    assert!(b.regenerated_per_cycle_j > 0.0 && with.steps > without.steps);
    // Battery: 118.4 Wh at the average power.
    let p = s.total_avg_power_w.unwrap();
    assert!((v["battery"]["hours"].as_f64().unwrap() - 118.4 / p).abs() < 1e-9);
}

#[test]
fn gait_derived_trajectory() {
    let text = leg::DEFAULT_STUDY.replace(
        "kind = \"seed001\"\ncycle_time = \"2.52 s\"",
        "kind = \"gait\"\ngroup = \"Free\"\ncycle_time = \"1.1 s\"",
    );
    let text = text
        .replace("theta_min = [\"0 rad\", \"-0.32 rad\", \"0 rad\"]\n", "")
        .replace(
            "theta_max = [\"0.58 rad\", \"0.15 rad\", \"0.18 rad\"]\n",
            "",
        );
    let case = case_from(&text).unwrap();
    assert!((case.trajectory.end() - case.trajectory.start() - 1.1).abs() < 1e-12);
    let s = case.trajectory.sample(1e-3).unwrap();
    // Schwartz 2008 free walking: the knee swings to ~60° (ERRATA: real walking).
    let kmax = s.max_abs(0, LimitKind::Position).to_degrees();
    assert!((55.0..70.0).contains(&kmax), "{kmax}");
    // Real walking asks far more of joint 1 than the seed-001 cycle: its rigid-body torque
    // peak (RNEA along the gait trajectory) exceeds the stall torque of the drive at the
    // joint, gb·Km·Va/Ra = 15 × 0.0293 × 24/0.346 = 30.5 N·m, so the 24 V drive cannot track.
    let mut s = case.trajectory.sample(1e-3).unwrap();
    case.chain.torques_along(&mut s).unwrap();
    let peak = s.max_abs(0, LimitKind::Effort);
    let d = &case.drives[0];
    let stall = d.gearbox.ratio * d.motor.torque_constant_n_m_per_a * d.motor.stall_current_a();
    assert!(peak > stall, "{peak} N m vs stall {stall} N m");
    let sim = case
        .simulate(&case.design, Mode::LoadDisturbance, false)
        .unwrap();
    assert_ne!(sim.status, SimStatus::Ok);
    assert!(sim.actuators[0].max_voltage_v == 24.0);
    // The gait trajectory leaves Table 2's joint limits: no design is feasible.
    let o = case.optimize(Control::default()).unwrap();
    assert_eq!(o.exhaustive.n_feasible, 0);
}

#[test]
fn bad_study_files_are_input_errors_naming_the_field() {
    let err = |from: &str, to: &str| {
        assert!(leg::DEFAULT_STUDY.contains(from), "{from}");
        case_from(&leg::DEFAULT_STUDY.replace(from, to)).unwrap_err()
    };
    let e = err(
        "preset = \"ege_kucuk_2023\"",
        "preset = \"ege_kucuk_2023\"\nbrush_drop = \"1 V\"",
    );
    assert!(
        e.is_input_error() && e.to_string().contains("brush_drop"),
        "{e}"
    );
    assert!(e.to_string().starts_with("test.toml:"), "{e}");
    let e = err(
        "preset = \"ege_kucuk_2023\"",
        "preset = \"ege_kucuk_2023\"\nresistance = \"-0.3 ohm\"",
    );
    assert!(
        e.is_input_error() && e.to_string().contains("motor.resistance"),
        "{e}"
    );
    let e = err("preset = \"ege_kucuk_2023\"", "preset = \"maxon_ec45\"");
    assert!(
        e.is_input_error() && e.to_string().contains("maxon_ec45"),
        "{e}"
    );
    let e = err("kind = \"seed001\"", "kind = \"sine\"");
    assert!(e.to_string().contains("trajectory.kind"), "{e}");
    let e = err("infill = [60, 60]", "infill = [61, 60]");
    assert!(e.is_input_error() && e.to_string().contains("61"), "{e}");
    let e = err("pattern = \"grid\"", "pattern = \"gyroid\"");
    assert!(e.to_string().contains("gyroid"), "{e}");
    let e = err("kd = 1.5", "kd = -1.5");
    assert!(e.is_input_error() && e.to_string().contains("kd"), "{e}");
    let e = err("substeps = 10", "substeps = 0");
    assert!(e.to_string().contains("substeps"), "{e}");
    let e = err("repeats = 10", "repeats = 0");
    assert!(e.to_string().contains("repeats"), "{e}");
    let e = err(
        "torque_limit = [\"7.5 N m\", \"7.5 N m\", \"5.4 N m\"]",
        "torque_limit = [\"7.5 N m\"]",
    );
    assert!(e.to_string().contains("torque_limit"), "{e}");
    let e = err("sample_time = \"1 ms\"", "sample_time = \"0.77 ms\"");
    assert!(e.to_string().contains("sample_time"), "{e}");
}

#[test]
fn unstable_gains_report_diverged_not_an_error() {
    let text = leg::DEFAULT_STUDY
        .replace("kp = 400 ", "kp = 50000 ")
        .replace("ki = 1e5 ", "ki = 1e7 ")
        .replace("kd = 1.5 ", "kd = 0 ");
    let case = case_from(&text).unwrap();
    let sim = case
        .simulate(
            &Design {
                infill_pct: [60.0, 60.0],
                pattern: "grid".into(),
            },
            Mode::LoadDisturbance,
            false,
        )
        .unwrap();
    assert_eq!(sim.status, SimStatus::Diverged);
    assert!(sim.total_energy_j.is_none() && sim.battery.is_none());
    let json = serde_json::to_string(&sim).unwrap();
    assert!(json.contains("\"status\":\"diverged\"") && !json.contains("NaN"));
}

#[test]
fn command_line_infill_and_mode_parse_into_library_types() {
    use limbkit::study::leg::InfillPair;
    // The forms `limbkit leg simulate --infill` accepts: A,B in %, each may end in `%`.
    for s in ["70,70", "70 %, 70%", " 70 ,70 "] {
        assert_eq!(
            s.parse::<InfillPair>().unwrap(),
            InfillPair([70.0, 70.0]),
            "{s}"
        );
    }
    // A bare number is a percentage, not a fraction.
    assert_eq!(
        "0.7,60".parse::<InfillPair>().unwrap(),
        InfillPair([0.7, 60.0])
    );
    for bad in ["60", "60,60,60", "a,60", "inf,60", ""] {
        let e = bad.parse::<InfillPair>().unwrap_err();
        assert_eq!(e.field, "infill", "{bad}");
    }
    let case = default_case();
    // Without an infill the study's design; with one, the same pattern at the new infill.
    let d = case.design_with(None).unwrap();
    assert_eq!(d, case.design);
    let d = case.design_with(Some(InfillPair([70.0, 70.0]))).unwrap();
    assert_eq!((d.infill_pct, d.pattern.as_str()), ([70.0, 70.0], "grid"));
    let masses = case.masses_of(&d).unwrap();
    assert_eq!(masses, [3.028, 1.287, 1.287]);
    // An infill that is not a row of Table 3 is an input error.
    let e = case
        .design_with(Some(InfillPair([61.0, 60.0])))
        .unwrap_err();
    assert!(e.is_input_error(), "{e}");
    assert_eq!("coupled".parse::<Mode>().unwrap(), Mode::Coupled);
    assert!("hybrid".parse::<Mode>().is_err());
}

#[test]
fn coupled_default_gains_track_and_are_stable() {
    // The default study's [[controller.coupled_joint]] gains come from
    // `limbkit leg tune --mode coupled --seed 1`; on the coupled plant they keep every joint
    // within 5e-3 rad and every joint's loop (link inertia reflected to the rotor) has a
    // spectral radius ≤ 0.98.
    let case = default_case();
    let sim = case.simulate(&case.design, Mode::Coupled, false).unwrap();
    assert_eq!(sim.status, SimStatus::Ok, "{:?}", sim.outcome.divergence);
    for a in &sim.actuators {
        assert!(
            a.max_tracking_error_rad < 5e-3,
            "joint {}: {}",
            a.joint,
            a.max_tracking_error_rad
        );
    }
    assert!(sim.energy_balance_closes);
    let masses = case.masses_of(&case.design).unwrap();
    let m = case.middle_mass_matrix(&masses).unwrap();
    for (j, d) in case.coupled_drives(&masses).unwrap().iter().enumerate() {
        let mut r = *d;
        r.motor.rotor_inertia_kg_m2 += m[j] / (d.gearbox.ratio * d.gearbox.ratio);
        let rho = limbkit::actuator::loop_spectral_radius(&r, &case.settings);
        assert!(rho <= leg::RADIUS_LIMIT, "joint {}: ρ = {rho}", j + 1);
    }
}

#[test]
fn tune_is_deterministic_on_one_or_two_threads() {
    let case = default_case();
    let spec = leg::TuneSpec {
        particles: 6,
        generations: 3,
        ..leg::TuneSpec::new(Mode::LoadDisturbance)
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| case.tune(&spec, Control::default()).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.tuned.gains, b.tuned.gains);
    assert_eq!(a.objective.to_bits(), b.objective.to_bits());
    assert_eq!(a.fragment, b.fragment);
    // The tuned gains are never worse than the start by the objective's own measure when both
    // are feasible, and the fragment parses back as per-joint gains.
    assert!(a.fragment.contains("[[controller.joint]]"));
    let text = leg::DEFAULT_STUDY.to_string() + "\n" + &a.fragment;
    let back = case_from(&text).unwrap();
    for j in 0..3 {
        let (g, t) = (back.drives[j].gains, a.tuned.gains[j]);
        assert!((g.kp_v_per_rad - t.kp_v_per_rad).abs() <= 1e-12 * t.kp_v_per_rad);
        assert!((g.kd_v_s_per_rad - t.kd_v_s_per_rad).abs() <= 1e-12 * t.kd_v_s_per_rad);
    }
}

// ---------------------------------------------------------------------------------------------
// The drive design space (issue 14 item 4).

use limbkit::actuator::LoadDisturbanceModel;
use limbkit::optimize::Exhaustive;
use limbkit::study::leg::DriveProblem;

/// Four infill rows (the 40 % row too weak for the deflection limit), ratios 5 and 60, two
/// motors: 16 infill pairs × 4³ drive options = 1024 designs.
fn small_drive_case() -> LegCase {
    let text = leg::DEFAULT_STUDY
        .replace(
            "masses = \"builtin:ege_kucuk_2023_table3\"",
            "masses = \"masses.csv\"",
        )
        .replace(
            "stiffness = \"builtin:ege_kucuk_2023_table4\"",
            "stiffness = \"k.csv\"",
        )
        .replace("pattern = \"grid\"", "pattern = \"pla\"")
        .replace("patterns = [\"grid\"]", "patterns = [\"pla\"]")
        .replace("ratios = [5, 7.5, 10, 15, 20, 30, 40, 60]", "ratios = [5, 60]")
        .replace(
            "motors = [\"ege_kucuk_2023\", \"maxon_ec45flat_50w_24v\", \"maxon_ec45flat_70w_24v\", \"maxon_ec4pole30_305013\"]",
            "motors = [\"ege_kucuk_2023\", \"maxon_ec4pole30_305013\"]",
        );
    assert!(text.contains("ratios = [5, 60]") && text.contains("maxon_ec4pole30_305013\"]"));
    let mut files = std::collections::BTreeMap::new();
    files.insert(
        "masses.csv".to_string(),
        "infill_pct,m1_pla_g,m3_pla_g\n40,2800,1000\n50,2871,1041\n60,2910,1080\n70,3000,1150\n"
            .to_string(),
    );
    files.insert(
        "k.csv".to_string(),
        "infill_pct,k_theta1_n_m_per_rad,k_theta2_n_m_per_rad,k_theta3_n_m_per_rad\n40,15000,15000,15000\n50,100000,100000,100000\n60,107875,107875,107875\n70,120000,120000,120000\n"
            .to_string(),
    );
    let src = StudySource::new("small.toml", &text);
    leg::load(&src).unwrap().prepare(&files).unwrap()
}

fn model_of(case: &LegCase) -> LoadDisturbanceModel {
    LoadDisturbanceModel::new(&case.chain, &case.trajectory, &case.drives, &case.settings).unwrap()
}

#[test]
fn drive_oracle_equals_brute_force_over_the_full_product() {
    let case = small_drive_case();
    let model = model_of(&case);
    let p = DriveProblem::new(&case, &model).unwrap();
    let oracle = p.oracle();
    // Brute force: every design of the Cartesian product evaluated from the model, no table,
    // no per-joint decomposition.
    let direct = p.direct();
    let brute = Exhaustive::default()
        .run(&direct, Control::default())
        .unwrap();
    assert_eq!(brute.points, 1024);
    assert_eq!(oracle.designs, brute.points);
    // The space is neither trivial nor empty.
    assert!(brute.feasible_points > 0 && brute.feasible_points < brute.points / 2);
    assert_eq!(oracle.feasible_designs, brute.feasible_points);
    assert!(brute.feasible);
    assert_eq!(oracle.best_x.as_deref(), Some(&brute.best_x[..]));
    assert_eq!(
        oracle.best_energy_j.unwrap().to_bits(),
        brute.best_value.to_bits()
    );
    // The tabulated problem (what the PSO reads) gives every design's value bit for bit.
    let table = Exhaustive::default().run(&p, Control::default()).unwrap();
    for (a, b) in table.values.iter().zip(&brute.values) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    for (a, b) in table.violations.iter().zip(&brute.violations) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

#[test]
fn drive_peak_torque_by_hand() {
    // Design 50/50 % (2871 g, 1041 g), joint 1, 60:1, maxon EC-4pole 30 305013: datasheet
    // Jm = 33.3 g cm², Kt = 13.6 mN m/A, I0 = 728 mA, stall torque 3220 mN m; η = 1.
    let case = small_drive_case();
    let model = model_of(&case);
    let p = DriveProblem::new(&case, &model).unwrap();
    let (la, lb, o) = (1, 1, 3); // o = ratio index 1 × 2 motors + motor index 1
    assert_eq!(p.drive(0, o).gearbox.ratio, 60.0);
    let f = p.figures(0, la, lb, o);
    let (jm, kt, i0, n) = (33.3e-7, 13.6e-3, 0.728, 60.0);
    // Independently: the chain's RNEA on a mass-scaled copy along the 1 ms samples.
    let c = Chain::builtin("prosthesis3")
        .unwrap()
        .with_mass_scale(&[2.871 / 2.91, 1.041 / 1.08, 1.041 / 1.08])
        .unwrap();
    let mut s = Trajectory::seed001_table2().sample(1e-3).unwrap();
    c.torques_along(&mut s).unwrap();
    let tau = s.tau.as_ref().unwrap();
    let mut peak = 0.0_f64;
    for ((t, qd), qdd) in tau.iter().zip(&s.qd).zip(&s.qdd) {
        let w = qd[0];
        let fr = if w == 0.0 { 0.0 } else { kt * i0 * w.signum() };
        peak = peak.max((t[0] / n + jm * n * qdd[0] + fr).abs());
    }
    assert!(
        (f.peak_motor_torque_nm - peak).abs() < 1e-9 * peak,
        "{} vs {peak}",
        f.peak_motor_torque_nm
    );
    assert!((f.g[0] - (peak / 3.22 - 1.0)).abs() < 1e-9);
    // The same bound at 5:1 exceeds the EC-4pole's RMS rating (7.58 A × 13.6/13.6): joint 1
    // needs ~7 N m, 1.4 N m at the motor, ~100 A peak.
    assert!(!p.figures(0, la, lb, 1).feasible());
}

#[test]
fn default_drive_space_has_an_interior_optimum_and_pso_finds_it() {
    let case = default_case();
    let o = case.optimize_drive(Control::default()).unwrap();
    let d = o.optimum.as_ref().unwrap();
    assert!(d.feasible);
    assert!(d.joints.iter().any(|j| j.ratio_interior), "{}", o.interior);
    assert!(o.interior.contains("(interior)"), "{}", o.interior);
    // PSO repeats that found it carry exactly the oracle's energy; the others are worse.
    let e = o.oracle.best_energy_j.unwrap();
    assert!(o.pso_found >= 1, "{}", o.pso_sentence());
    for r in &o.repeats {
        let re = r.design.energy_j.unwrap();
        if r.found_optimum {
            assert_eq!(re.to_bits(), e.to_bits());
        } else if r.design.feasible {
            assert!(re > e && r.gap_j.unwrap() > 0.0);
        }
    }
    // The superposition table against the stepped closed loop at the optimum.
    let stepped = o.optimum_stepped_energy_j.unwrap();
    assert!((stepped - e).abs() < 1e-9 * e, "{stepped} vs {e}");
    assert!(o.pso_sentence().contains(&format!("{} of 10", o.pso_found)));
}

#[test]
fn drive_optimization_same_on_one_and_two_threads() {
    let case = default_case();
    let run = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| case.optimize_drive(Control::default()).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.oracle, b.oracle);
    assert_eq!(a.repeats, b.repeats);
    for (x, y) in a.details.runs.iter().zip(&b.details.runs) {
        assert_eq!(x.best_x, y.best_x);
        assert_eq!(x.best_value.to_bits(), y.best_value.to_bits());
    }
    assert_eq!(a.optimum, b.optimum);
}

#[test]
fn paper_space_says_how_many_designs_are_feasible_and_why() {
    let o = default_case().optimize(Control::default()).unwrap();
    let s = o.feasibility_sentence();
    assert!(
        s.starts_with("1 of the 676 designs is feasible (50/50 % grid); the other 675 are excluded by: torque joint 1 (675 designs, 675 by it alone). The feasible design, the lightest, uses 99."),
        "{s}"
    );
    assert!(s.ends_with("% of its torque joint 1 limit."), "{s}");
}
