//! The cycloidal disc against the peer reference vectors (`tests/refs/drivetrain_public.json`,
//! `cycloid` entries; made by an independent numpy script cross-checked with cycloidgen) and
//! against cycloidgen's own profile formula.

use limbkit::mechanism::cycloid::{
    Configuration, CycloidDisc, DiscSpec, Severity, validate, validate::sampled_checks,
};
use serde_json::Value;

fn refs() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/refs/drivetrain_public.json"
    ))
    .expect("reference file");
    serde_json::from_str(&text).expect("reference JSON")
}

fn f(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"))
}

fn disc_of(case: &Value) -> CycloidDisc {
    let i = &case["inputs"];
    assert_eq!(f(i, "N_pins"), f(i, "n_lobes") + 1.0);
    assert_eq!(
        f(i, "D_pin_circle_diameter_mm"),
        2.0 * f(i, "R_pin_circle_mm")
    );
    let spec = DiscSpec::new(
        i["n_lobes"].as_u64().unwrap() as u32,
        f(i, "D_pin_circle_diameter_mm") * 1e-3,
        f(i, "e_mm") * 1e-3,
        f(i, "eps_roller_radius_mm") * 1e-3,
    );
    CycloidDisc::new(&spec).unwrap()
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: limbkit {a} vs reference {b}");
}

#[test]
fn conventions_are_the_ones_implemented() {
    let c = &refs()["cycloid_conventions"];
    assert!(
        c["profile"]
            .as_str()
            .unwrap()
            .contains("atan2(sin(n phi), R/(e N) + cos(n phi))")
    );
    assert!(
        c["profile_points"]
            .as_str()
            .unwrap()
            .contains("phi = 2*pi*k/K")
    );
}

#[test]
fn closed_form_quantities_match() {
    let r = refs();
    for (name, case) in r["cycloid"].as_object().unwrap() {
        let d = disc_of(case);
        let mm = 1e3;
        close(d.k1(), f(case, "K1_shortening_coefficient"), 1e-12, name);
        close(
            d.eq3_denominator_min(),
            f(case, "eq3_denominator_min"),
            1e-12,
            name,
        );
        assert_eq!(
            d.eq3_denominator_min() <= 0.0,
            case["eq3_denominator_changes_sign"].as_bool().unwrap(),
            "{name}"
        );
        close(
            d.rolling_circle_radius() * mm,
            f(case, "rolling_circle_radius_b_mm"),
            1e-9,
            name,
        );
        close(
            d.base_circle_radius() * mm,
            f(case, "base_circle_radius_a_mm"),
            1e-9,
            name,
        );
        close(
            d.ratio(Configuration::RingFixed),
            f(case, "ratio_ring_fixed_output_disc"),
            1e-12,
            name,
        );
        close(
            d.ratio(Configuration::CarrierFixed),
            f(case, "ratio_carrier_fixed_output_ring"),
            1e-12,
            name,
        );
        close(
            d.output_hole_diameter() * mm,
            f(case, "output_hole_diameter_mm"),
            1e-9,
            name,
        );
        close(
            d.min_locus_speed() * mm,
            f(case, "min_speed_dP_dphi_mm"),
            1e-9,
            name,
        );
        let rho = d.rho_min();
        close(rho.rho_min * mm, f(case, "rho_min_convex_mm"), 1e-8, name);
        assert_eq!(
            rho.has_concave_parts,
            case["has_concave_parts"].as_bool().unwrap(),
            "{name}"
        );
        assert_eq!(
            rho.has_concave_parts,
            case["curvature_changes_sign"].as_bool().unwrap()
        );
        assert_eq!(
            d.pin_radius() < rho.rho_min,
            case["undercut_free"].as_bool().unwrap(),
            "{name}"
        );
        // The profile is the exact offset of the locus by ε.
        let err = (0..1000)
            .map(|k| {
                let phi = std::f64::consts::TAU * f64::from(k) / 1000.0;
                let p = d.locus(phi);
                let x = d.profile_point(phi);
                (((p[0] - x[0]).hypot(p[1] - x[1])) - d.pin_radius()).abs() * mm
            })
            .fold(0.0, f64::max);
        assert!(
            err < 1e-12 && f(case, "offset_distance_err_mm") < 1e-12,
            "{name}: {err}"
        );
    }
}

#[test]
fn sampled_checks_and_verdicts_match() {
    let r = refs();
    for (name, case) in r["cycloid"].as_object().unwrap() {
        let d = disc_of(case);
        let pc = &case["profile_checks"]["corrected_DHalf_atan2"];
        let k = pc["samples"].as_u64().unwrap() as usize;
        let s = sampled_checks(&d, k);
        let count = |key: &str| pc[key].as_u64().unwrap() as usize;
        assert_eq!(
            s.profile_self_intersections,
            count("self_intersections"),
            "{name}"
        );
        assert_eq!(s.tangent_reversals, count("tangent_reversals"), "{name}");
        assert_eq!(s.jumps, count("jumps_gt_20x_median_step"), "{name}");
        assert_eq!(
            s.locus_self_intersections,
            case["locus_self_intersections"].as_u64().unwrap() as usize,
            "{name}"
        );
        close(s.r_min * 1e3, f(pc, "r_min_mm"), 1e-9, name);
        close(s.r_max * 1e3, f(pc, "r_max_mm"), 1e-9, name);
        let v = validate(&d, k);
        assert_eq!(
            v.valid,
            pc["valid"].as_bool().unwrap(),
            "{name}: {:?}",
            v.findings
        );
        let verdict = case["verdict"].as_str().unwrap();
        assert_eq!(v.valid, verdict == "valid", "{name}");
        if !v.valid {
            // "invalid: K1>=1 (looped pin-centre locus), undercut (eps >= rho_min), profile
            // cusps/self-intersections"
            let has = |c: &str| {
                v.findings
                    .iter()
                    .any(|x| x.code == c && x.severity == Severity::Error)
            };
            assert!(verdict.contains("K1>=1") && has("k1_not_below_one"));
            assert!(verdict.contains("undercut") && has("undercut"));
            assert!(verdict.contains("cusps") && has("profile_cusp"));
            assert!(has("locus_loops"));
        }
    }
}

#[test]
fn profile_points_match_within_1e_9_mm() {
    let r = refs();
    let mut checked = 0;
    for (name, case) in r["cycloid"].as_object().unwrap() {
        let Some(pts) = case.get("profile_points").and_then(Value::as_array) else {
            continue;
        };
        let d = disc_of(case);
        let ours = d.profile(pts.len());
        for (p, q) in ours.iter().zip(pts) {
            let q: Vec<f64> = q
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            close(p.phi, q[0], 1e-15, name);
            close(p.x * 1e3, q[1], 1e-9, name);
            close(p.y * 1e3, q[2], 1e-9, name);
            checked += 1;
        }
    }
    assert!(checked >= 16);
}

#[test]
fn cycloidgen_formula_is_the_same_curve_mirrored_and_turned() {
    // cycloidgen (the widely used generator after O. Younis, with N pins):
    //   x = R cos t − ε cos(t + ψ) − e cos Nt,  y = −R sin t + ε sin(t + ψ) + e sin Nt,
    //   ψ = atan(sin((1 − N)t) / (R/(eN) − cos((1 − N)t))).
    // Mirrored in y and turned by π/n it is limbkit's profile: compare radius by angle.
    let (r, n, e, eps) = (30.0_f64, 10_u32, 1.5_f64, 3.0_f64);
    let big_n = f64::from(n + 1);
    let d = CycloidDisc::new(&DiscSpec::new(n, 2.0 * r * 1e-3, e * 1e-3, eps * 1e-3)).unwrap();
    let rot = std::f64::consts::PI / f64::from(n);
    let k = 20000;
    let mut theirs: Vec<(f64, f64)> = (0..k)
        .map(|i| {
            let t = std::f64::consts::TAU * f64::from(i) / f64::from(k);
            let psi = ((1.0 - big_n) * t).sin() / (r / (e * big_n) - ((1.0 - big_n) * t).cos());
            let psi = psi.atan();
            let x = r * t.cos() - eps * (t + psi).cos() - e * (big_n * t).cos();
            let y = -r * t.sin() + eps * (t + psi).sin() + e * (big_n * t).sin();
            let (xm, ym) = (x, -y);
            let (xr, yr) = (
                xm * rot.cos() - ym * rot.sin(),
                xm * rot.sin() + ym * rot.cos(),
            );
            (yr.atan2(xr).rem_euclid(std::f64::consts::TAU), xr.hypot(yr))
        })
        .collect();
    theirs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let interp = |a: f64| {
        let i = theirs.partition_point(|p| p.0 < a);
        let (p0, p1) = (
            theirs[(i + theirs.len() - 1) % theirs.len()],
            theirs[i % theirs.len()],
        );
        let span = (p1.0 - p0.0).rem_euclid(std::f64::consts::TAU);
        let t = if span > 0.0 {
            (a - p0.0).rem_euclid(std::f64::consts::TAU) / span
        } else {
            0.0
        };
        p0.1 + t * (p1.1 - p0.1)
    };
    let mut worst = 0.0_f64;
    for p in d.profile(3000) {
        let a = p.y.atan2(p.x).rem_euclid(std::f64::consts::TAU);
        let rr = p.x.hypot(p.y) * 1e3;
        worst = worst.max((interp(a) - rr).abs());
    }
    // Linear interpolation between 20000 samples: ~1e-6 mm.
    assert!(worst < 1e-5, "{worst} mm");
}
