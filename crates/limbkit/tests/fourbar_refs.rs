//! The four-bar against the public drivetrain reference vectors (`tests/refs/drivetrain_public.json`,
//! an independent numpy implementation cross-checked with fourbarhinge and pyslvs; see
//! `tests/refs/PROVENANCE.md`).
//!
//! Tolerances (from the file's `tolerances_suggested`): angles 1e-9 rad, ratios 1e-7. The
//! `summary_full_sweep` swings and transmission-angle extremes were found by the reference
//! script on a sampled sweep, so they are compared to 1e-6 rad (the reference's own plus/minus
//! swings differ by 4e-8 rad, and its sampled μ minimum lies 1e-8 rad above the exact one);
//! limbkit's extremes are exact.

use limbkit::mechanism::fourbar::knee::Output;
use limbkit::mechanism::fourbar::{
    Branch, FourBar, KneeLink, KneeLinkage, KneeMap, Pose, wrap_angle,
};
use serde_json::Value;

const ANGLE_TOL: f64 = 1e-9;
const RATIO_TOL: f64 = 1e-7;
const SAMPLED_TOL: f64 = 1e-6;

fn refs() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/refs/drivetrain_public.json"
    ))
    .expect("reference file");
    serde_json::from_str(&text).expect("valid JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn linkage(params: &Value) -> FourBar {
    FourBar::new(
        f(&params["r1"]) * 1e-3,
        f(&params["r2"]) * 1e-3,
        f(&params["r3"]) * 1e-3,
        f(&params["rb"]) * 1e-3,
        f(&params["th0"]),
    )
    .unwrap()
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: limbkit {got}, reference {want} (|diff| {} > {tol})",
        (got - want).abs()
    );
}

fn close_angle(what: &str, got: f64, want: f64, tol: f64) {
    let d = wrap_angle(got - want);
    assert!(
        d.abs() <= tol,
        "{what}: limbkit {got}, reference {want} (diff {d})"
    );
}

#[test]
fn poses_ratios_and_branches_match_the_reference() {
    let r = refs();
    let mut checked = 0;
    for case in r["fourbar"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let fb = linkage(&case["params"]);
        let thetas: Vec<f64> = case["theta1"].as_array().unwrap().iter().map(f).collect();
        for (br_name, br) in [("plus", Branch::Plus), ("minus", Branch::Minus)] {
            let rows = case["branches"][br_name]["rows"].as_array().unwrap();
            assert_eq!(rows.len(), thetas.len());
            for (&t1, row) in thetas.iter().zip(rows) {
                let what = |q: &str| format!("{name} {br_name} θ1 = {t1}: {q}");
                let pose = fb.pose(t1, br);
                if row.is_null() {
                    assert!(
                        matches!(pose, Pose::NotAssembled { .. }),
                        "{}",
                        what("assembles")
                    );
                    continue;
                }
                let p = pose
                    .assembly()
                    .unwrap_or_else(|| panic!("{}", what("not assembled")));
                close_angle(&what("theta2"), p.theta2, f(&row["theta2"]), ANGLE_TOL);
                close_angle(&what("theta3"), p.theta3, f(&row["theta3"]), ANGLE_TOL);
                close(
                    &what("mu"),
                    fb.transmission_angle(p),
                    f(&row["mu"]),
                    ANGLE_TOL,
                );
                close(
                    &what("dtheta3_dtheta1"),
                    fb.dtheta3_dtheta1(p).unwrap(),
                    f(&row["dtheta3_dtheta1"]),
                    RATIO_TOL,
                );
                close(
                    &what("dtheta2_dtheta1"),
                    fb.dtheta2_dtheta1(p).unwrap(),
                    f(&row["dtheta2_dtheta1"]),
                    RATIO_TOL,
                );
                close(
                    &what("torque_ratio_vw_rocker"),
                    fb.torque_ratio(p, KneeLink::Rocker).unwrap(),
                    f(&row["torque_ratio_vw_rocker"]),
                    RATIO_TOL,
                );
                close(
                    &what("torque_ratio_eq19"),
                    fb.torque_ratio_eq19(p),
                    f(&row["torque_ratio_eq19"]),
                    RATIO_TOL,
                );
                assert_eq!(
                    p.side_sign(&fb),
                    f(&row["side_sign"]),
                    "{}",
                    what("side_sign")
                );
                // The printed Eq 18 (corrected A2*) gives the same θ2 on the same branch.
                close_angle(
                    &what("eq18"),
                    fb.eq18_theta2(t1, br).unwrap(),
                    f(&row["theta2"]),
                    ANGLE_TOL,
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 30, "{checked}");
}

#[test]
fn grashof_class_and_exact_input_limits_match_the_reference() {
    let r = refs();
    for case in r["fourbar"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let fb = linkage(&case["params"]);
        let g = fb.grashof();
        let want = &case["grashof"];
        assert_eq!(
            g.class.to_string(),
            want["class"].as_str().unwrap(),
            "{name}"
        );
        assert_eq!(g.grashof, want["grashof"].as_bool().unwrap(), "{name}");
        close(name, g.s_plus_l_mm, f(&want["s_plus_l"]), 1e-9);
        close(name, g.p_plus_q_mm, f(&want["p_plus_q"]), 1e-9);
        let range = fb.input_range();
        let ir = &case["input_range"];
        assert_eq!(
            range.is_full(),
            ir["full_rotation"].as_bool().unwrap(),
            "{name}"
        );
        let limits: Vec<f64> = case["input_limit_angles_rad"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .collect();
        let ours = range.limit_angles();
        assert_eq!(ours.len(), limits.len(), "{name}");
        for (a, b) in ours.iter().zip(&limits) {
            close_angle(&format!("{name} limit"), *a, *b, ANGLE_TOL);
        }
        if let Some(frac) = ir.get("fraction_assembling") {
            // The reference found the fraction on a sampled sweep.
            close(&format!("{name} fraction"), range.fraction(), f(frac), 1e-4);
        }
    }
}

#[test]
fn full_sweep_swings_and_transmission_range_match_the_reference() {
    let r = refs();
    for case in r["fourbar"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let fb = linkage(&case["params"]);
        for (br_name, br) in [("plus", Branch::Plus), ("minus", Branch::Minus)] {
            let summary = &case["branches"][br_name]["summary_full_sweep"];
            let kl = KneeLinkage::new(fb, br, KneeMap::raw(KneeLink::Coupler)).unwrap();
            let (mu_lo, mu_hi) = kl.mu_range();
            let mu = summary["mu_min_max_rad"].as_array().unwrap();
            close(
                &format!("{name} {br_name} mu min"),
                mu_lo,
                f(&mu[0]),
                SAMPLED_TOL,
            );
            // A sampled minimum can only lie above the true one, a sampled maximum below.
            assert!(
                mu_lo <= f(&mu[0]) + 1e-12 && mu_hi >= f(&mu[1]) - 1e-12,
                "{name}"
            );
            if fb.input_range().is_full() {
                close(
                    &format!("{name} {br_name} mu max"),
                    mu_hi,
                    f(&mu[1]),
                    SAMPLED_TOL,
                );
            } else {
                // Here the maximum is at the input limit |A − C| = r2 + r3, where coupler and
                // rocker are aligned: μ = π by hand. Near a limit μ changes like the square
                // root of the crank angle, so the reference's sampled maximum is ~1e-2 low.
                close(
                    &format!("{name} {br_name} mu max"),
                    mu_hi,
                    std::f64::consts::PI,
                    1e-12,
                );
            }
            for (key, out) in [
                ("theta2_min_max_range_rad", Output::Coupler),
                ("theta3_min_max_range_rad", Output::Rocker),
            ] {
                let Some(want) = summary.get(key) else {
                    continue;
                };
                let want: Vec<f64> = want.as_array().unwrap().iter().map(f).collect();
                let sw = kl.swings(out);
                assert_eq!(sw.len(), 1, "{name}");
                let what = format!("{name} {br_name} {key}");
                close(&what, sw[0].range, want[2], SAMPLED_TOL);
                // The reference reports min/max on its own unwrapping; compare modulo 2π.
                close_angle(&what, sw[0].min, want[0], SAMPLED_TOL);
                close_angle(&what, sw[0].max, want[1], SAMPLED_TOL);
            }
        }
    }
}

#[test]
fn conventions_block_is_the_one_implemented() {
    // The reference states its conventions in words; these are the ones the linkage type
    // documents (the numeric tests above check them in practice).
    let r = refs();
    let c = &r["fourbar_conventions"];
    let text = |k: &str| c[k].as_str().unwrap().to_string();
    assert!(text("points").contains("O=(0,0)") && text("points").contains("C=rb*e^{j th0}"));
    assert!(
        text("branch").contains("'plus' = paper Eq 18 root th2 = 2*atan2(-B - sqrt(B^2-4AC), 2A)")
    );
    assert!(text("eq7_corrected").contains("A2=-2 r1 rb cos(th1-th0)"));
    assert!(text("angles").contains("counter-clockwise from +x"));
    assert!(text("torque_ratio_vw_rocker").contains("r3 sin(th3-th2) / (r1 sin(th1-th2))"));
}

#[test]
fn loop_closes_below_1e_9_mm_along_every_reference_sweep() {
    let r = refs();
    let n = 20_000;
    let ts: Vec<f64> = (0..n)
        .map(|k| -std::f64::consts::PI + 2.0 * std::f64::consts::PI * f64::from(k) / f64::from(n))
        .collect();
    for case in r["fourbar"].as_array().unwrap() {
        let fb = linkage(&case["params"]);
        for br in [Branch::Plus, Branch::Minus] {
            let kl = KneeLinkage::new(fb, br, KneeMap::raw(KneeLink::Coupler)).unwrap();
            let sw = kl.sweep(&ts);
            let res_mm = sw.max_loop_residual(&fb) * 1e3;
            assert!(res_mm < 1e-9, "{}: {res_mm} mm", case["name"]);
            assert!(
                sw.states
                    .iter()
                    .flatten()
                    .all(|s| s.assembly.side_sign(&fb) == br.side_sign())
            );
        }
    }
}
