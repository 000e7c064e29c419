//! The chain module against the peer reference vectors of `tests/refs/serial_public.json`
//! (roboticstoolbox-python 1.5.0 and Pinocchio 4.1.0, which agree to ~1e-14; see
//! PROVENANCE.md). The models are built here from the file's own parameter blocks, so these
//! tests do not depend on limbkit's built-in model files; separate tests check that the
//! built-ins and the URDF equal them.
//!
//! Tolerance: 1e-9 absolute, or 1e-9 relative for |x| > 1 (the file's suggestion).

use limbkit::chain::prosthesis::{self, Geometry};
use limbkit::chain::{Chain, DhConvention, DhJoint, DhRow, Inertial, JointKind, JointLimits};
use limbkit::trajectory::Quintic;
use serde_json::Value;

const REFS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/refs/serial_public.json"
));
const URDF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/refs/prosthesis3.urdf"
));

fn refs() -> Value {
    serde_json::from_str(REFS).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn vec(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(f).collect()
}

fn mat(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(vec).collect()
}

fn close(got: f64, want: f64, what: &str) {
    let tol = 1e-9 * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol,
        "{what}: limbkit {got:e}, reference {want:e}, diff {:e}",
        (got - want).abs()
    );
}

fn close_vec(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        close(*g, *w, &format!("{what}[{k}]"));
    }
}

fn close_mat(got: &nalgebra::DMatrix<f64>, want: &[Vec<f64>], what: &str) {
    assert_eq!(got.nrows(), want.len(), "{what}: rows");
    for (i, row) in want.iter().enumerate() {
        assert_eq!(got.ncols(), row.len(), "{what}: cols");
        for (j, w) in row.iter().enumerate() {
            close(got[(i, j)], *w, &format!("{what}[{i}][{j}]"));
        }
    }
}

fn arr3(v: &Value) -> [f64; 3] {
    let x = vec(v);
    [x[0], x[1], x[2]]
}

fn mat3(v: &Value) -> [[f64; 3]; 3] {
    let m = mat(v);
    [
        [m[0][0], m[0][1], m[0][2]],
        [m[1][0], m[1][1], m[1][2]],
        [m[2][0], m[2][1], m[2][2]],
    ]
}

/// A prosthesis model from its `params` block (modified DH).
fn prosthesis_from(params: &Value) -> Chain {
    let joints = params["joints"]
        .as_array()
        .unwrap()
        .iter()
        .zip(params["links"].as_array().unwrap())
        .enumerate()
        .map(|(i, (j, l))| {
            let lim = vec(&j["qlim"]);
            DhJoint {
                name: format!("j{}", i + 1),
                kind: JointKind::Revolute,
                row: DhRow {
                    alpha: f(&j["alpha"]),
                    a: f(&j["a"]),
                    d: f(&j["d"]),
                    theta: f(&j["offset"]),
                },
                limits: JointLimits {
                    position: Some([lim[0], lim[1]]),
                    ..Default::default()
                },
                link: Inertial::new(f(&l["m"]), arr3(&l["r"]), mat3(&l["I"])),
                rotor: None,
            }
        })
        .collect();
    let e = &params["end_frame"];
    Chain::from_dh(
        params["name"].as_str().unwrap(),
        DhConvention::Modified,
        joints,
        DhRow {
            alpha: f(&e["alpha"]),
            a: f(&e["a"]),
            d: f(&e["d"]),
            theta: f(&e["theta"]),
        },
        arr3(&params["gravity"]),
    )
    .unwrap()
}

/// The Puma 560 from its `params` block (standard DH; base and tool are identity).
fn puma_from(params: &Value) -> Chain {
    for key in ["base", "tool"] {
        let m = mat(&params[key]);
        for (i, row) in m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_eq!(*v, if i == j { 1.0 } else { 0.0 }, "{key} is identity");
            }
        }
    }
    let joints = params["joints"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let lim = vec(&j["qlim"]);
            DhJoint {
                name: format!("j{}", i + 1),
                kind: JointKind::Revolute,
                row: DhRow {
                    alpha: f(&j["alpha"]),
                    a: f(&j["a"]),
                    d: f(&j["d"]),
                    theta: f(&j["offset"]),
                },
                limits: JointLimits {
                    position: Some([lim[0], lim[1]]),
                    ..Default::default()
                },
                link: Inertial::new(f(&j["m"]), arr3(&j["r"]), mat3(&j["I"])),
                rotor: None,
            }
        })
        .collect();
    Chain::from_dh(
        "puma560",
        DhConvention::Standard,
        joints,
        DhRow::default(),
        arr3(&params["gravity"]),
    )
    .unwrap()
}

fn model(name: &str) -> (Chain, Value) {
    let r = refs();
    let m = r["models"][name].clone();
    let chain = if name == "puma560" {
        puma_from(&m["params"])
    } else {
        prosthesis_from(&m["params"])
    };
    (chain, m)
}

/// FK, J0, Jp, τ, M, G, Cq̇ of every config of `name`.
fn check_core(chain: &Chain, m: &Value, name: &str) {
    for c in m["configs"].as_array().unwrap() {
        let tag = format!("{name}/{}", c["name"].as_str().unwrap());
        let (q, qd, qdd) = (vec(&c["q"]), vec(&c["qd"]), vec(&c["qdd"]));
        let t = chain.end_pose(&q).unwrap().to_rows();
        for (i, row) in mat(&c["T_end"]).iter().enumerate() {
            close_vec(&t[i], row, &format!("{tag} T_end row {i}"));
        }
        close_mat(
            &chain.jacobian(&q).unwrap(),
            &mat(&c["J0"]),
            &format!("{tag} J0"),
        );
        if c.get("Jp").is_some() {
            close_mat(
                &chain.position_jacobian(&q).unwrap(),
                &mat(&c["Jp"]),
                &format!("{tag} Jp"),
            );
        }
        let tau = chain.inverse_dynamics(&q, &qd, &qdd).unwrap();
        close_vec(tau.as_slice(), &vec(&c["tau"]), &format!("{tag} tau"));
        close_mat(
            &chain.mass_matrix(&q).unwrap(),
            &mat(&c["M"]),
            &format!("{tag} M"),
        );
        close_vec(
            chain.gravity_torque(&q).unwrap().as_slice(),
            &vec(&c["G"]),
            &format!("{tag} G"),
        );
        close_vec(
            chain.coriolis_torque(&q, &qd).unwrap().as_slice(),
            &vec(&c["Cqd"]),
            &format!("{tag} Cqd"),
        );
    }
}

#[test]
fn prosthesis3_matches_peers() {
    let (c, m) = model("prosthesis3");
    check_core(&c, &m, "prosthesis3");
}

#[test]
fn prosthesis3_generic_matches_peers() {
    let (c, m) = model("prosthesis3_generic");
    check_core(&c, &m, "prosthesis3_generic");
}

#[test]
fn puma560_matches_peers() {
    let (c, m) = model("puma560");
    check_core(&c, &m, "puma560");
}

#[test]
fn puma560_with_rotors_matches_toolbox_inertia() {
    // roboticstoolbox's unmodified model adds G² Jm to M's diagonal (M_rtb_default); limbkit's
    // rotor option must reproduce exactly that.
    let r = refs();
    let p = &r["models"]["puma560"]["params"];
    let base = puma_from(p);
    let text = limbkit::chain::PUMA560_TOML.to_string();
    let mut with_rotors = text.clone();
    for (i, j) in p["joints"].as_array().unwrap().iter().enumerate() {
        let needle = format!("name = \"joint{}\"\n", i + 1);
        with_rotors = with_rotors.replace(
            &needle,
            &format!(
                "{needle}rotor = {{ inertia = {:e}, gear_ratio = {:e} }}\n",
                f(&j["Jm"]),
                f(&j["G"])
            ),
        );
    }
    let rot = Chain::from_toml_str(&with_rotors, "puma_rotors.toml").unwrap();
    for c in r["models"]["puma560"]["configs"].as_array().unwrap() {
        let q = vec(&c["q"]);
        close_mat(
            &rot.mass_matrix(&q).unwrap(),
            &mat(&c["M_rtb_default"]),
            "M_rtb_default",
        );
        assert!(base.mass_matrix(&q).unwrap() != rot.mass_matrix(&q).unwrap());
    }
}

#[test]
fn compliance_and_deflection_match_peers() {
    let r = refs();
    let k = vec(&r["compliance"]["K_diag"]);
    let fe = arr3(&r["compliance"]["F_ext"]);
    for name in ["prosthesis3", "prosthesis3_generic"] {
        let (c, m) = model(name);
        for cfg in m["configs"].as_array().unwrap() {
            let q = vec(&cfg["q"]);
            let cx = c.compliance(&q, &k).unwrap();
            for (i, row) in mat(&cfg["Cx"]).iter().enumerate() {
                for (j, w) in row.iter().enumerate() {
                    // Cx is ~1e-7 m/N: compare relative to its largest entry.
                    let scale = 2.1e-6;
                    assert!(
                        (cx[(i, j)] - w).abs() <= 1e-9 * scale,
                        "{name} Cx[{i}][{j}]"
                    );
                }
            }
            let d = c.deflection(&q, &k, fe).unwrap();
            close_vec(
                d.as_slice(),
                &vec(&cfg["deflection"]),
                &format!("{name} deflection"),
            );
        }
    }
}

#[test]
fn closed_form_ik_finds_every_reference_solution() {
    let two_pi = 2.0 * std::f64::consts::PI;
    for name in ["prosthesis3", "prosthesis3_generic"] {
        let (c, m) = model(name);
        let g = Geometry::from_chain(&c).unwrap();
        for cfg in m["configs"].as_array().unwrap() {
            let tag = format!("{name}/{}", cfg["name"].as_str().unwrap());
            let p = {
                let t = mat(&cfg["T_end"]);
                [t[0][3], t[1][3], t[2][3]]
            };
            let sols = prosthesis::ik(&g, p, Some(&c)).unwrap();
            let want = mat(&cfg["ik_solutions"]);
            assert_eq!(sols.len(), want.len(), "{tag}: number of solutions");
            for w in &want {
                let found = sols.iter().any(|s| {
                    s.q.iter().zip(w).all(|(a, b)| {
                        let d = (a - b).rem_euclid(two_pi);
                        d.min(two_pi - d) < 1e-9
                    })
                });
                assert!(found, "{tag}: reference solution {w:?} not among {sols:?}");
            }
            // The generating q is among them (mod 2π), as the reference file states.
            let q = vec(&cfg["q"]);
            assert!(sols.iter().any(|s| s.q.iter().zip(&q).all(|(a, b)| {
                ((a - b).rem_euclid(two_pi)).min(two_pi - (a - b).rem_euclid(two_pi)) < 1e-9
            })));
        }
    }
}

#[test]
fn quintic_matches_reference_coefficients_and_samples() {
    let r = refs();
    for qv in r["quintic"].as_array().unwrap() {
        let tag = qv["name"].as_str().unwrap();
        let start = limbkit::trajectory::State {
            position: f(&qv["th0"]),
            velocity: f(&qv["v0"]),
            acceleration: f(&qv["a0"]),
        };
        let end = limbkit::trajectory::State {
            position: f(&qv["thf"]),
            velocity: f(&qv["vf"]),
            acceleration: f(&qv["af"]),
        };
        let q = Quintic::new(f(&qv["t0"]), f(&qv["tf"]), start, end).unwrap();
        let want = vec(&qv["coeffs_s0_to_s5"]);
        let got = q.coefficients();
        for k in 0..6 {
            // The reference solved Eq 23 numerically in absolute time: ~1e-13 of the largest
            // coefficient is its own round-off.
            let scale = want.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            assert!(
                (got[k] - want[k]).abs() <= 1e-9 * scale,
                "{tag} s{k}: {} vs {}",
                got[k],
                want[k]
            );
        }
        for s in qv["samples"].as_array().unwrap() {
            let st = q.eval(f(&s["t"]));
            close(st.position, f(&s["theta"]), &format!("{tag} theta"));
            close(st.velocity, f(&s["theta_dot"]), &format!("{tag} theta_dot"));
            close(
                st.acceleration,
                f(&s["theta_ddot"]),
                &format!("{tag} theta_ddot"),
            );
        }
    }
}

#[test]
fn builtin_models_equal_the_reference_parameters() {
    for name in ["prosthesis3", "puma560"] {
        let (refc, m) = model(name);
        let b = Chain::builtin(name).unwrap();
        assert_eq!(b.dof(), refc.dof());
        assert_eq!(b.gravity(), refc.gravity());
        for cfg in m["configs"].as_array().unwrap() {
            let (q, qd, qdd) = (vec(&cfg["q"]), vec(&cfg["qd"]), vec(&cfg["qdd"]));
            let a = b.end_pose(&q).unwrap().to_rows();
            let r = refc.end_pose(&q).unwrap().to_rows();
            for i in 0..4 {
                close_vec(&a[i], &r[i], &format!("builtin {name} T"));
            }
            close_vec(
                b.inverse_dynamics(&q, &qd, &qdd).unwrap().as_slice(),
                &vec(&cfg["tau"]),
                &format!("builtin {name} tau"),
            );
        }
        for (bj, rj) in b.joints().iter().zip(refc.joints()) {
            assert_eq!(bj.limits.position, rj.limits.position, "{name} limits");
        }
    }
}

#[test]
fn reference_urdf_gives_the_dh_dynamics() {
    let (dh, m) = model("prosthesis3");
    let u = Chain::from_urdf_str(URDF, dh.gravity()).unwrap();
    assert_eq!(u.dof(), 3);
    for cfg in m["configs"].as_array().unwrap() {
        let (q, qd, qdd) = (vec(&cfg["q"]), vec(&cfg["qd"]), vec(&cfg["qdd"]));
        let t = u.end_pose(&q).unwrap().to_rows();
        for (i, row) in mat(&cfg["T_end"]).iter().enumerate() {
            close_vec(&t[i], row, "urdf T_end");
        }
        close_mat(&u.jacobian(&q).unwrap(), &mat(&cfg["J0"]), "urdf J0");
        close_vec(
            u.inverse_dynamics(&q, &qd, &qdd).unwrap().as_slice(),
            &vec(&cfg["tau"]),
            "urdf tau",
        );
        close_mat(&u.mass_matrix(&q).unwrap(), &mat(&cfg["M"]), "urdf M");
        close_vec(
            u.gravity_torque(&q).unwrap().as_slice(),
            &vec(&cfg["G"]),
            "urdf G",
        );
        close_vec(
            u.coriolis_torque(&q, &qd).unwrap().as_slice(),
            &vec(&cfg["Cqd"]),
            "urdf Cqd",
        );
    }
    // URDF limits are read: joint 1 is [0, 0.58] rad, 7.5 N m, 3 rad/s.
    let l = u.joints()[0].limits;
    assert_eq!(l.position, Some([0.0, 0.58]));
    assert_eq!(l.effort, Some(7.5));
    assert_eq!(l.velocity, Some(3.0));
}

#[test]
fn urdf_export_round_trips_every_model() {
    for name in ["prosthesis3", "prosthesis3_generic", "puma560"] {
        let (c, m) = model(name);
        let text = c.to_urdf().unwrap();
        let back = Chain::from_urdf_str(&text, c.gravity()).unwrap();
        for cfg in m["configs"].as_array().unwrap() {
            let (q, qd, qdd) = (vec(&cfg["q"]), vec(&cfg["qd"]), vec(&cfg["qdd"]));
            let t = back.end_pose(&q).unwrap().to_rows();
            for (i, row) in mat(&cfg["T_end"]).iter().enumerate() {
                close_vec(&t[i], row, &format!("{name} exported T_end"));
            }
            close_vec(
                back.inverse_dynamics(&q, &qd, &qdd).unwrap().as_slice(),
                &vec(&cfg["tau"]),
                &format!("{name} exported tau"),
            );
            close_mat(
                &back.mass_matrix(&q).unwrap(),
                &mat(&cfg["M"]),
                &format!("{name} exported M"),
            );
        }
        for (a, b) in c.joints().iter().zip(back.joints()) {
            assert_eq!(a.limits.position, b.limits.position);
        }
    }
}
