//! Tests of the knee study against hand calculations, ERRATA.md's figures, finite differences
//! and conservation checks.

use std::f64::consts::TAU;

use super::pipeline::knee_linkage;
use super::*;
use crate::mechanism::drivetrain::Verdict;
use crate::progress::NoProgress;
use crate::study::StudySource;

fn src(text: &str) -> StudySource {
    StudySource::new("test.toml", text)
}

/// The default study with a smaller PSO budget (the science is the same; the fit is coarser).
fn light() -> String {
    DEFAULT_STUDY
        .replace("generations = 100", "generations = 40")
        .replace("repeats = 10", "repeats = 2")
}

/// [`light`] with the paper's motor as the legacy `[motor]` values (0.94 N·m peak, η 0.98) in
/// place of the catalog motor: the chain of ERRATA.md's hand calculations. Without a datasheet
/// the drive cannot be followed to the terminals, so the synthesis takes objective `rom`.
fn paper_motor(text: &str) -> String {
    text.replace(
        "catalog = \"maxon_ec4pole30_305014\"",
        "peak_torque = \"0.94 N m\"\nefficiency = \"98 %\"",
    )
    .replace("objective = \"energy\"", "objective = \"rom\"")
}

fn run_text(text: &str) -> KneeOutcome {
    let s = load(&src(text)).unwrap();
    run(&s, GaitBytes::default(), &NoProgress).unwrap()
}

#[test]
fn default_study_chain_and_cycloid_by_hand() {
    let out = run_text(&paper_motor(&light()));
    // Crank torque 0.94 × 0.98 × 12 × 0.89 × 4 = 39.354 N·m (ERRATA.md, torque chain).
    let hand = 0.94 * 0.98 * 12.0 * 0.89 * 4.0;
    assert!((out.chain.crank_torque_n_m - hand).abs() < 1e-12);
    // The cycloid's load case is the chain's torque after the cycloid, 9.838 N·m.
    let l = out.cycloid.load.as_ref().unwrap();
    assert!((l.output_torque_nm - 0.94 * 0.98 * 12.0 * 0.89).abs() < 1e-12);
    // The corrected disc: K1 = 0.667 (ERRATA.md item 4), ratio −12.
    assert!(out.cycloid.validation.valid);
    assert!((out.cycloid.validation.k1 - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!(out.cycloid.disc.ratio, -12.0);
    // The crank turns once per gait cycle, the default data's mean stride (measured, not
    // assumed): the motor at 48 × 2π/T rad/s, reversed.
    assert!(!out.gait.cycle_time_assumed);
    assert!((out.chain.motor_speed_rad_s + 48.0 * TAU / out.gait.cycle_time_s).abs() < 1e-9);
    // The belt's efficiency is not in the paper: lossless, and said so.
    let belt = &out.chain.drivetrain.stages()[1];
    assert_eq!(belt.efficiency.driving, 1.0);
    assert!(belt.efficiency.source.contains("assumed"));
    // Demand = moment per kg × 120 kg.
    assert!((out.gait.peak_demand_n_m - 120.0 * out.gait.peak_moment_n_m_per_kg).abs() < 1e-9);
}

#[test]
fn capability_matches_finite_differences_of_the_linkage() {
    let out = run_text(&paper_motor(&light()));
    let spec = out.synthesis_outcome_spec().clone();
    let kl = knee_linkage(&out.design.design, &spec).unwrap();
    let eta = 0.98 * 0.89 * 0.95;
    let n = out.design.check.points.len();
    assert_eq!(out.drive.cycle.len(), n);
    let mut checked = 0;
    for (k, p) in out.design.check.points.iter().enumerate() {
        let Some(op) = &p.operating_point else {
            continue;
        };
        // The crank on its schedule.
        let theta1 = out.drive.cycle[k].crank_rad;
        // dq/dθ1 by central differences of the knee angle.
        let h = 1e-6;
        let q = |t: f64| kl.state(t).map(|s| s.knee_angle);
        let (Some(qa), Some(qb)) = (q(theta1 - h), q(theta1 + h)) else {
            continue;
        };
        let v = crate::mechanism::fourbar::wrap_angle(qb - qa) / (2.0 * h);
        if v.abs() < 1e-3 {
            continue; // near a toggle the capability is unbounded
        }
        // Capability at rest-speed motor model (constant 0.94 N·m): η·T/|g|, g = v/(−48);
        // driving and back-driving differ by η² — take the direction from the power flow.
        let g = v / -48.0;
        let want = match op.power_flow {
            PowerFlow::BackDriven => 0.94 / (g.abs() * eta),
            _ => eta * 0.94 / g.abs(),
        };
        let got = op.joint_capability_n_m.unwrap();
        assert!(
            (got - want).abs() < 1e-5 * want,
            "{got} vs {want} at sample {k}"
        );
        // Power balance through the chain.
        let pm = op.motor_torque_n_m * op.motor_speed_rad_s;
        let pj = op.joint_torque_n_m * op.joint_speed_rad_s;
        match op.power_flow {
            PowerFlow::Driving => assert!((pm * eta - pj).abs() < 1e-9 * pj.abs().max(1.0)),
            PowerFlow::BackDriven => assert!((pj * eta - pm).abs() < 1e-9 * pj.abs().max(1.0)),
            PowerFlow::Holding => {}
        }
        checked += 1;
    }
    assert!(checked > n / 2, "{checked} of {n}");
}

use crate::mechanism::drivetrain::PowerFlow;

#[test]
fn the_papers_design_fails_as_the_errata_say() {
    let out = run_text(&light());
    let p = &out.paper;
    // ERRATA.md item 4: K1 = 1.905, ρ_min = 0.94 mm < ε.
    assert!(!p.cycloid.valid);
    assert!((p.cycloid.k1 - 4.0 * 13.0 / 27.3).abs() < 1e-12);
    // Item 9: θ2 = 0 is not reachable (θ2 ≤ −7.89° on the plus branch).
    assert!(!p.stance_pose_reachable);
    assert!(p.stance_theta2_deg.unwrap() < -7.8);
    // Table 5: transmission angle 33.2°–103.1°, below 40° somewhere in the cycle.
    assert!((p.mu_range_deg.0 - 33.2).abs() < 0.05 && (p.mu_range_deg.1 - 103.1).abs() < 0.05);
    assert!(p.low_transmission_pct > 0.0);
    // Eq 19: 82.249 N·m; virtual work: 84.63 N·m.
    assert!((p.eq19_knee_torque_n_m - 82.249).abs() < 5e-4);
    assert!((p.virtual_work_knee_torque_n_m - 84.63).abs() < 5e-3);
    let all = p.failures.join("\n");
    assert!(
        all.contains("k1_not_below_one") && all.contains("does not close"),
        "{all}"
    );
    assert!(all.contains("transmission angle"), "{all}");
}

#[test]
fn the_default_gait_is_one_adults_and_schwartz_says_children() {
    let out = run_text(&light());
    assert!(
        out.gait.target_source.contains("Horst et al. 2019"),
        "{}",
        out.gait.target_source
    );
    assert!(
        out.gait.moment_source.contains("Horst et al. 2019"),
        "{}",
        out.gait.moment_source
    );
    // The measured moments per kg × 120 kg: about 1 N·m/kg at the loading-response peak.
    assert!(
        (0.85..1.1).contains(&out.gait.peak_moment_n_m_per_kg),
        "{}",
        out.gait.peak_moment_n_m_per_kg
    );
    // Schwartz 2008 chosen explicitly: the report says the curve is children's.
    let kids = light().replace(
        "builtin = \"horst2019-s01\"",
        "builtin = \"schwartz2008-free\"\ncycle_time = \"1.2 s\"",
    );
    let out = run_text(&kids);
    assert!(
        out.gait.target_source.contains("children"),
        "{}",
        out.gait.target_source
    );
    assert!(out.gait.moment_source.contains("treadmill"));
    let files = out.outputs(&src(&kids), false).unwrap();
    let html = String::from_utf8(files.get("report.html").unwrap().to_vec()).unwrap();
    assert!(html.contains("typically developing children"));
}

#[test]
fn a_users_gait_file_replaces_the_target() {
    let text = light().replace(
        "builtin = \"horst2019-s01\"",
        "file = \"walk.csv\"\ninput_format = \"normative\"\ncycle_time = \"1 s\"",
    );
    let s = load(&src(&text)).unwrap();
    assert_eq!(s.gait.file.as_deref(), Some("walk.csv"));
    let e = run(&s, GaitBytes::default(), &NoProgress).unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("not supplied"),
        "{e}"
    );
    let bytes = crate::gait::builtin::SCHWARTZ2008_CSV.as_bytes();
    let out = run(
        &s,
        GaitBytes {
            file: Some(bytes),
            ..GaitBytes::default()
        },
        &NoProgress,
    )
    .unwrap();
    assert_eq!(out.gait.input, "walk.csv");
    assert_eq!(out.gait.cycle_time_s, 1.0);
    // A 1 s cycle: the motor turns at 48 × 2π rad/s.
    assert!((out.chain.motor_speed_rad_s.abs() - 48.0 * TAU).abs() < 1e-9);
    // The normative table has no moments: the treadmill curve is used, and said so.
    assert!(out.gait.moment_source.contains("treadmill"));
}

#[test]
fn speed_and_thermal_limits_change_the_verdict() {
    // The crank schedule drives the motor well above 2000 rpm in swing; a 2000 rpm no-load
    // speed cannot walk.
    let slow = paper_motor(&light()).replace(
        "# no_load_speed = \"3000 rpm\"",
        "no_load_speed = \"2000 rpm\"",
    );
    let out = run_text(&slow);
    assert_eq!(out.design.check.verdict, Verdict::CannotWalk);
    assert!(
        out.design
            .check
            .reasons
            .iter()
            .any(|r| r.contains("no-load"))
    );
    // A continuous rating of 0.01 N·m is far below any walking RMS.
    let hot = paper_motor(&light()).replace(
        "# continuous_torque = \"0.35 N m\"",
        "continuous_torque = \"0.01 N m\"",
    );
    let out = run_text(&hot);
    assert_eq!(out.design.check.thermal_ok, Some(false));
    assert_ne!(out.design.check.verdict, Verdict::Walks);
}

#[test]
fn same_seed_same_design() {
    let a = run_text(&light());
    let b = run_text(&light());
    assert_eq!(a.design.design.linkage.r2_mm, b.design.design.linkage.r2_mm);
    assert_eq!(a.design.design.phase0_rad, b.design.design.phase0_rad);
    assert_eq!(
        a.design.check.rms_motor_torque_n_m,
        b.design.check.rms_motor_torque_n_m
    );
}

#[test]
fn outputs_and_cad_gating() {
    let out = run_text(&light());
    let s = src(&light());
    let files = out.outputs(&s, false).unwrap();
    for f in [
        "summary.json",
        "report.html",
        "cycle.csv",
        "phases.csv",
        "rom.csv",
        "chain.csv",
        "paper.csv",
        "knee_demand.svg",
        "knee_demand.png",
        "knee_torque_angle.png",
        "knee_fit.png",
        "linkage.svg",
        "linkage.png",
        "table5_linkage.png",
        "cycloid/disc.dxf",
        "cycloid/disc.stl",
        "fourbar/report.html",
    ] {
        assert!(files.get(f).is_some(), "{f} missing");
    }
    let html = String::from_utf8(files.get("report.html").unwrap().to_vec()).unwrap();
    assert!(html.contains("design (Tables 4 and 5)"));
    // Table 4's e: the disc is invalid, its CAD files are withheld unless forced.
    let bad = light().replace("eccentricity = \"1.4 mm\"", "eccentricity = \"4 mm\"");
    let out = run_text(&bad);
    assert!(!out.cycloid.validation.valid);
    let files = out.outputs(&src(&bad), false).unwrap();
    assert!(files.get("cycloid/disc.stl").is_none());
    assert!(files.get("report.html").is_some());
    let forced = out.outputs(&src(&bad), true).unwrap();
    assert!(forced.get("cycloid/INVALID_DESIGN.txt").is_some());
}

#[test]
fn bad_study_values_are_input_errors() {
    let bad = |from: &str, to: &str, needle: &str| {
        let text = light().replace(from, to);
        assert_ne!(text, light(), "pattern {from} not in the study");
        let e = load(&src(&text))
            .and_then(|s| run(&s, GaitBytes::default(), &NoProgress).map(|_| ()))
            .unwrap_err();
        assert!(e.is_input_error(), "{e}");
        assert!(e.to_string().contains(needle), "{e} lacks {needle}");
    };
    bad("poses = 6", "poses = 60", "report.poses");
    bad("ratio = 4 ", "ratio = 0 ", "belt.ratio");
    bad(
        "body_mass = \"120 kg\"",
        "body_mass = \"-1 kg\"",
        "body_mass",
    );
    bad(
        "catalog = \"maxon_ec4pole30_305014\"",
        "peak_torque = \"0.94 N m\"\nstall_torque = \"1.2 N m\"",
        "no_load_speed",
    );
    bad(
        "catalog = \"maxon_ec4pole30_305014\"",
        "catalog = \"no_such_motor\"",
        "no_such_motor",
    );
    bad("walk = \"10 min\"", "walk = \"0 min\"", "drive.walk");
    bad("walk = \"10 min\"", "walk = \"3 kg\"", "walk");
    bad("substeps = 20", "substeps = 0", "drive.substeps");
    bad(
        "regen_efficiency = \"70 %\"",
        "regen_efficiency = \"170 %\"",
        "driver.regen_efficiency",
    );
    bad(
        "bus_voltage = \"36 V\"",
        "bus_voltage = \"-36 V\"",
        "driver.bus_voltage",
    );
    bad(
        "efficiency = \"95 %\"",
        "efficiency = \"120 %\"",
        "knee bearing",
    );
    bad("lobes = 12", "lobes = 12\nteeth = 3", "teeth");
    bad("builtin = \"horst2019-s01\"", "builtin = \"moon\"", "moon");
}

/// The drive's schedule maps back through the linkage: the reported crank angles give the
/// reported knee angles (to 1e-6°), which are the target clipped to the linkage's swing.
#[test]
fn drive_cycle_maps_back_through_the_linkage() {
    let out = run_text(&light());
    let spec = out.synthesis_outcome_spec().clone();
    let kl = knee_linkage(&out.design.design, &spec).unwrap();
    let sw = kl.swings(crate::mechanism::fourbar::knee::Output::Knee)[0];
    let (lo, hi) = (sw.min.to_degrees(), sw.max.to_degrees());
    assert!(!out.drive.cycle.is_empty());
    for r in &out.drive.cycle {
        let q = kl.state(r.crank_rad).unwrap().knee_angle.to_degrees();
        assert!((q - r.knee_deg).abs() < 1e-6, "{q} vs {}", r.knee_deg);
        let clipped = r.knee_target_deg.clamp(lo, hi);
        assert!(
            (clipped - r.knee_deg).abs() < 1e-6,
            "{clipped} vs {}",
            r.knee_deg
        );
    }
    let s = out.drive.schedule.as_ref().unwrap();
    let worst = out
        .drive
        .cycle
        .iter()
        .map(|r| (r.knee_target_deg - r.knee_deg).abs())
        .fold(0.0, f64::max);
    assert!((worst - s.rom_error_deg).abs() < 1e-6);
}

/// Every check of the verdict, case by case: the default fails (current, voltage, heat), a
/// light user on a strong driver passes everything, the paper's motor leaves checks unrun, and
/// a study without a driver cannot check current or voltage.
#[test]
fn the_verdict_says_can_walk_only_when_every_check_ran_and_passed() {
    let out = run_text(&light());
    let v = &out.drive.verdict;
    assert!(!v.can_walk && v.summary.starts_with("cannot walk"), "{v:?}");
    assert!(v.failed.iter().any(|f| f.starts_with("current")), "{v:?}");
    assert_eq!(v, &out.design.verdict);
    // The paper's design with its own motor: unrun checks name what the datasheet lacks.
    let p = &out.paper.drive.verdict;
    assert!(!p.can_walk);
    assert!(
        p.not_checked
            .iter()
            .any(|n| n.check == "heat" && n.missing.iter().any(|m| m == "rotor_inertia"))
    );
    assert!(p.summary.contains("not verified"), "{}", p.summary);

    // A light user, a strong driver, a tolerant range check: everything runs and passes.
    let easy = light()
        .replace("body_mass = \"120 kg\"", "body_mass = \"15 kg\"")
        .replace("bus_voltage = \"36 V\"", "bus_voltage = \"200 V\"")
        .replace("current_limit = \"30 A\"", "current_limit = \"200 A\"")
        .replace("walk = \"10 min\"", "walk = \"1 min\"")
        .replace("rom_tolerance = \"1 deg\"", "rom_tolerance = \"40 deg\"");
    let out = run_text(&easy);
    let v = &out.drive.verdict;
    assert!(v.can_walk, "{v:?}");
    assert!(v.failed.is_empty() && v.not_checked.is_empty());
    assert!(v.summary.starts_with("can walk"));
    let t = &out.drive.thermal;
    assert!(t.winding_max_c.unwrap() < t.limit_c.unwrap());

    // No driver: current and voltage cannot be checked; never "can walk".
    let no_driver: String = easy
        .lines()
        .filter(|l| !(l.starts_with("bus_voltage") || l.starts_with("current_limit")))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(no_driver, easy);
    let out = run_text(&no_driver);
    let v = &out.drive.verdict;
    assert!(!v.can_walk);
    let names: Vec<&str> = v.not_checked.iter().map(|n| n.check.as_str()).collect();
    assert!(names.contains(&"voltage"), "{v:?}");
    assert!(
        v.not_checked
            .iter()
            .any(|n| n.missing.iter().any(|m| m == "driver.bus_voltage"))
    );
    assert!(!v.summary.contains("can walk"), "{}", v.summary);
}

#[test]
fn walk_verdict_cases_by_hand() {
    let pass = |n: &str| (n.to_string(), true, String::new());
    let fail = |n: &str| (n.to_string(), false, "why".to_string());
    let unrun = || NotChecked {
        check: "heat".into(),
        missing: vec!["rotor_inertia".into()],
    };
    let v = WalkVerdict::new(&[pass("torque"), pass("heat")], vec![]);
    assert!(v.can_walk && v.summary.starts_with("can walk"));
    let v = WalkVerdict::new(&[pass("torque")], vec![unrun()]);
    assert!(
        !v.can_walk
            && v.summary
                .starts_with("not verified: heat (missing rotor_inertia)")
    );
    let v = WalkVerdict::new(&[fail("torque")], vec![unrun()]);
    assert!(!v.can_walk && v.summary.starts_with("cannot walk: torque (why)"));
    assert!(v.summary.contains("not verified"));
    let v = WalkVerdict::new(&[], vec![]);
    assert!(!v.can_walk);
}

/// `[belt] ratios`: one synthesis and drive check per ratio; the outcome is the preferred one
/// (can walk, else fewest failed checks, then least battery energy), and its chain uses it.
#[test]
fn belt_ratios_are_tried_and_the_preferred_design_kept() {
    let text = light().replace("ratio = 4 ", "ratio = 4\nratios = [8, 4, 12] ");
    assert_ne!(text, light());
    let out = run_text(&text);
    let o = &out.belt_options;
    assert_eq!(
        o.iter().map(|b| b.ratio).collect::<Vec<_>>(),
        vec![4.0, 8.0, 12.0]
    );
    assert_eq!(o.iter().filter(|b| b.chosen).count(), 1);
    let chosen = o.iter().find(|b| b.chosen).unwrap();
    for b in o {
        assert_ne!(
            b.cmp_preference(chosen),
            std::cmp::Ordering::Less,
            "{b:?} beats {chosen:?}"
        );
        assert_eq!(b.motor_to_crank_ratio, -12.0 * b.ratio);
    }
    assert_eq!(out.drive.motor_to_crank_ratio, -12.0 * chosen.ratio);
    assert_eq!(out.chain.fixed_ratio, -12.0 * chosen.ratio);
    // Without `ratios` there is no sweep.
    assert!(run_text(&light()).belt_options.is_empty());
    // Bad lists are input errors naming the key.
    let bad = light().replace("ratio = 4 ", "ratio = 4\nratios = [0] ");
    let e = load(&src(&bad))
        .and_then(|s| run(&s, GaitBytes::default(), &NoProgress).map(|_| ()))
        .unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("belt.ratios"),
        "{e}"
    );
}

/// Objective `energy`: the swarm's coarse drive (at most 100 samples, 2 substeps, 192 crank
/// angles for the critical points) judges the chosen design as the check on the full grid
/// (100 samples, 20 substeps, 2048 crank angles) does: the battery energy per stride, the peak
/// current and the winding temperature agree within 5 % (measured: 4.1 % and 4.3 % for the
/// energy of the light and the default study). With 50 samples the swarm found schedules that
/// only the coarse grid could follow (default study: 40 J coarse, 580 J on the full grid), which
/// this test, on the default study, catches.
fn assert_coarse_drive_agrees(out: &KneeOutcome) {
    const TOL: f64 = 0.05;
    assert_eq!(out.synthesis.objective_unit, "J");
    let best = &out.synthesis_outcome.best;
    let coarse = best.objective.unwrap();
    let fine = out.drive.energy.as_ref().unwrap().battery_with_regen_j;
    eprintln!("energy coarse {coarse} fine {fine}");
    assert!((coarse - fine).abs() < TOL * fine, "{coarse} vs {fine} J");
    let g = |name: &str| {
        best.constraints
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("{name}"))
            .value
    };
    let current = out
        .drive
        .envelope
        .iter()
        .find(|c| c.name == "current")
        .unwrap();
    let worst = current.worst.as_ref().unwrap().value.abs();
    let coarse_current = (g("drive: current <= current limit") + 1.0) * current.limit.unwrap();
    eprintln!("current coarse {coarse_current} fine {worst}");
    assert!(
        (coarse_current - worst).abs() < TOL * worst,
        "{coarse_current} vs {worst} A"
    );
    let t = &out.drive.thermal;
    let (limit, ambient) = (t.limit_c.unwrap(), t.ambient_c);
    let coarse_hot =
        g("drive: winding temperature over the walk <= limit") * (limit - ambient) + limit;
    let fine_hot = t.winding_max_c.unwrap();
    eprintln!("winding coarse {coarse_hot} fine {fine_hot}");
    assert!(
        (coarse_hot - fine_hot).abs() < TOL * (fine_hot - ambient),
        "{coarse_hot} vs {fine_hot} degC"
    );
    assert_eq!(
        best.constraints.len(),
        crate::mechanism::fourbar::fit::N_CONSTRAINTS + super::design::CONSTRAINT_NAMES.len()
    );
}

#[test]
fn energy_objective_agrees_with_the_full_drive_check() {
    let out = run_text(&light());
    assert_coarse_drive_agrees(&out);
    // Table 5 under the same objective is driven by the study's motor too.
    assert!(out.synthesis_outcome.table5.objective.is_some());
}

#[test]
fn energy_objective_agrees_with_the_full_drive_check_on_the_default_study() {
    let out = run_text(crate::study::knee::DEFAULT_STUDY);
    assert_coarse_drive_agrees(&out);
}

/// Objective `energy` needs the motor's datasheet to the terminals and the winding, and a
/// second-stage swarm that is a swarm; both are input errors naming the key.
#[test]
fn energy_objective_refuses_what_it_cannot_drive() {
    let legacy = light().replace(
        "catalog = \"maxon_ec4pole30_305014\"",
        "peak_torque = \"0.94 N m\"",
    );
    let e = load(&src(&legacy))
        .and_then(|s| run(&s, GaitBytes::default(), &NoProgress).map(|_| ()))
        .unwrap_err();
    let msg = e.to_string();
    assert!(
        e.is_input_error() && msg.contains("fourbar.objective"),
        "{msg}"
    );
    for field in ["torque_constant", "terminal_resistance", "rotor_inertia"] {
        assert_eq!(msg.matches(field).count(), 1, "{field} in {msg}");
    }
    let bad = light().replace("repeats = 2\nseed", "repeats = 0\nseed");
    assert_ne!(bad, light());
    let e = load(&src(&bad))
        .and_then(|s| run(&s, GaitBytes::default(), &NoProgress).map(|_| ()))
        .unwrap_err();
    assert!(
        e.is_input_error() && e.to_string().contains("fourbar.drive_pso"),
        "{e}"
    );
}

/// Objective `energy` is deterministic: the same seed gives the same design and the same
/// energy, bit for bit, on one thread and on several.
#[test]
fn energy_objective_same_seed_same_design_on_one_or_many_threads() {
    let text = light();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| run_text(&text));
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| run_text(&text));
    let key = |o: &KneeOutcome| {
        let d = &o.synthesis_outcome.best;
        (
            d.linkage.r2_mm.to_bits(),
            d.linkage.r3_mm.to_bits(),
            d.linkage.rb_mm.to_bits(),
            d.linkage.theta0_rad.to_bits(),
            d.objective.map(f64::to_bits),
            o.drive
                .energy
                .as_ref()
                .map(|e| e.battery_with_regen_j.to_bits()),
        )
    };
    assert_eq!(key(&one), key(&many));
}
