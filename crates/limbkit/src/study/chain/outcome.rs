//! The typed results of the chain commands (`limbkit chain fk|jacobian|dynamics|compliance|ik|
//! show`), computed from a [`Chain`] and joint states. Each serialises to the command's JSON
//! document (field names as printed; the unit of each is in the document's `units` object and
//! in the field's doc here); [`super::report`] gives their tables.

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use crate::chain::nalgebra::DMatrix;
use crate::chain::prosthesis::{self, Geometry};
use crate::chain::{
    Chain, ChainError, DhDescription, DlsOptions, DlsStatus, JointKind, JointLimits, JointState,
    Rotor,
};

/// The unit of each kind of number in a chain outcome, as the JSON object `units` lists them.
pub const UNITS: [(&str, &str); 12] = [
    ("length", "m"),
    ("q", "rad (m for prismatic joints)"),
    ("qd", "rad/s"),
    ("qdd", "rad/s^2"),
    ("tau", "N m (N for prismatic joints)"),
    ("M", "kg m^2"),
    ("J0", "m/rad (linear rows), 1 (angular rows)"),
    ("Cx", "m/N"),
    ("deflection", "m"),
    ("force", "N"),
    ("stiffness", "N m/rad"),
    ("gravity", "m/s^2"),
];

/// The `units` object of a chain outcome: serialises [`UNITS`] as a map.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Units;

impl Serialize for Units {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(UNITS.len()))?;
        for (k, v) in UNITS {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// The model an outcome was computed with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelSummary {
    /// Model name.
    pub model: String,
    /// Number of joints.
    pub dof: usize,
    /// Gravitational acceleration, base axes (m/s²).
    #[serde(rename = "gravity")]
    pub gravity_m_s2: [f64; 3],
    /// The units of every number.
    pub units: Units,
}

impl ModelSummary {
    /// The summary of `chain`.
    pub fn of(chain: &Chain) -> Self {
        Self {
            model: chain.name().to_string(),
            dof: chain.dof(),
            gravity_m_s2: chain.gravity(),
            units: Units,
        }
    }
}

/// No inputs beyond the model and the states (the `extra` of most [`StatesOutcome`]s).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct NoExtra {}

/// Results at one or more joint states. Serialises as one document: the model summary, the
/// `extra` inputs, then the single state's fields, or `states: [...]` for several.
#[derive(Debug, Clone, PartialEq)]
pub struct StatesOutcome<S, E = NoExtra> {
    /// The model.
    pub model: ModelSummary,
    /// Inputs shared by every state (stiffness and force of a compliance).
    pub extra: E,
    /// One result per state, in input order.
    pub states: Vec<S>,
}

impl<S: Serialize, E: Serialize> Serialize for StatesOutcome<S, E> {
    fn serialize<Z: Serializer>(&self, serializer: Z) -> Result<Z::Ok, Z::Error> {
        #[derive(Serialize)]
        #[serde(untagged)]
        enum Results<'a, S> {
            One(&'a S),
            Many { states: &'a [S] },
        }
        #[derive(Serialize)]
        struct Doc<'a, S, E> {
            #[serde(flatten)]
            model: &'a ModelSummary,
            #[serde(flatten)]
            extra: &'a E,
            #[serde(flatten)]
            results: Results<'a, S>,
        }
        let results = match self.states.as_slice() {
            [one] => Results::One(one),
            many => Results::Many { states: many },
        };
        Doc {
            model: &self.model,
            extra: &self.extra,
            results,
        }
        .serialize(serializer)
    }
}

/// Forward kinematics at one state (seed001.eq1).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FkState {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// The end frame in the base frame, row-major 4 × 4 (translation in m).
    #[serde(rename = "T_end")]
    pub t_end: [[f64; 4]; 4],
    /// The end-frame origin in base axes (m).
    pub position_m: [f64; 3],
    /// Every link frame `T_0,i`, i = 1..n, row-major 4 × 4 (translation in m).
    pub frames: Vec<[[f64; 4]; 4]>,
}

/// Geometric Jacobian at one state (seed001.eq7 … seed001.eq14 for the prosthesis).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JacobianState {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// `J0` (6 × n, rows vx vy vz wx wy wz, base axes): m/rad in the linear rows, 1 in the
    /// angular rows.
    #[serde(rename = "J0")]
    pub j0: Vec<Vec<f64>>,
    /// `Jp`, the linear rows of `J0` (3 × n, m/rad).
    #[serde(rename = "Jp")]
    pub jp: Vec<Vec<f64>>,
}

/// Inverse dynamics and its terms at one state (seed001.eq15).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DynamicsState {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Joint velocities (rad/s or m/s).
    pub qd: Vec<f64>,
    /// Joint accelerations (rad/s² or m/s²).
    pub qdd: Vec<f64>,
    /// Joint efforts `τ = M q̈ + C q̇ + G` (N·m or N).
    pub tau: Vec<f64>,
    /// Mass matrix M(q) (n × n, kg·m²).
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
    /// Gravity torque G(q) (N·m or N).
    #[serde(rename = "G")]
    pub g: Vec<f64>,
    /// Coriolis and centrifugal torque C(q, q̇) q̇ (N·m or N).
    #[serde(rename = "Cqd")]
    pub cqd: Vec<f64>,
}

/// Compliance and deflection at one state (seed001.eq20, seed001.eq21).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComplianceState {
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// `Cx = Jp K⁻¹ Jpᵀ` (3 × 3, m/N, base axes).
    #[serde(rename = "Cx")]
    pub cx_m_per_n: [[f64; 3]; 3],
    /// `Cx F` for the given force (m, base axes), if a force was given.
    #[serde(rename = "deflection", skip_serializing_if = "Option::is_none")]
    pub deflection_m: Option<[f64; 3]>,
}

/// The inputs shared by every state of a compliance outcome.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComplianceInput {
    /// Joint stiffnesses (N·m/rad; N/m for prismatic joints).
    pub stiffness: Vec<f64>,
    /// The end-point force, base axes (N), if given.
    #[serde(rename = "force")]
    pub force_n: Option<[f64; 3]>,
}

/// `limbkit chain fk`.
pub type FkOutcome = StatesOutcome<FkState>;
/// `limbkit chain jacobian`.
pub type JacobianOutcome = StatesOutcome<JacobianState>;
/// `limbkit chain dynamics`.
pub type DynamicsOutcome = StatesOutcome<DynamicsState>;
/// `limbkit chain compliance`.
pub type ComplianceOutcome = StatesOutcome<ComplianceState, ComplianceInput>;

fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

/// [`ChainError::NotFinite`] naming `result` and the `inputs` it comes from, unless every
/// value is finite.
fn finite<'a>(
    result: &str,
    inputs: &str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), ChainError> {
    if values.into_iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ChainError::NotFinite {
            result: result.to_string(),
            inputs: inputs.to_string(),
        })
    }
}

fn each<S>(
    chain: &Chain,
    states: &[JointState],
    at: impl Fn(&JointState) -> Result<S, ChainError>,
) -> Result<StatesOutcome<S>, ChainError> {
    Ok(StatesOutcome {
        model: ModelSummary::of(chain),
        extra: NoExtra {},
        states: states.iter().map(at).collect::<Result<_, _>>()?,
    })
}

/// Forward kinematics of `chain` at each state's `q`.
///
/// # Errors
/// [`ChainError::DofMismatch`] for a state of the wrong length.
pub fn fk(chain: &Chain, states: &[JointState]) -> Result<FkOutcome, ChainError> {
    each(chain, states, |s| {
        let frames = chain.frames(&s.q)?;
        for f in &frames {
            finite(
                "T_end",
                "--q or the model's lengths are",
                f.to_rows().iter().flatten(),
            )?;
        }
        let end = frames[frames.len() - 1];
        Ok(FkState {
            q: s.q.clone(),
            t_end: end.to_rows(),
            position_m: [end.translation.x, end.translation.y, end.translation.z],
            frames: frames[..frames.len() - 1]
                .iter()
                .map(|f| f.to_rows())
                .collect(),
        })
    })
}

/// The geometric Jacobian of `chain` at each state's `q`.
///
/// # Errors
/// [`ChainError::DofMismatch`] for a state of the wrong length.
pub fn jacobian(chain: &Chain, states: &[JointState]) -> Result<JacobianOutcome, ChainError> {
    each(chain, states, |s| {
        let j = chain.jacobian(&s.q)?;
        finite("J0", "--q or the model's lengths are", j.iter())?;
        let jp = j.rows(0, 3).into_owned();
        Ok(JacobianState {
            q: s.q.clone(),
            j0: rows_of(&j),
            jp: rows_of(&jp),
        })
    })
}

/// Inverse dynamics, M, G and C q̇ of `chain` at each state.
///
/// # Errors
/// [`ChainError::DofMismatch`] for a state of the wrong length.
pub fn dynamics(chain: &Chain, states: &[JointState]) -> Result<DynamicsOutcome, ChainError> {
    each(chain, states, |s| {
        let inputs = "--q, --qd, --qdd, --gravity or the model's lengths and masses are";
        let tau = chain.inverse_dynamics(&s.q, &s.qd, &s.qdd)?;
        finite("tau", inputs, tau.iter())?;
        let m = chain.mass_matrix(&s.q)?;
        finite("M", inputs, m.iter())?;
        let g = chain.gravity_torque(&s.q)?;
        finite("G", inputs, g.iter())?;
        let cqd = chain.coriolis_torque(&s.q, &s.qd)?;
        finite("C qd", inputs, cqd.iter())?;
        Ok(DynamicsState {
            q: s.q.clone(),
            qd: s.qd.clone(),
            qdd: s.qdd.clone(),
            tau: tau.as_slice().to_vec(),
            m: rows_of(&m),
            g: g.as_slice().to_vec(),
            cqd: cqd.as_slice().to_vec(),
        })
    })
}

/// Compliance of `chain` at each state for joint stiffnesses `stiffness` (N·m/rad or N/m), and
/// the deflection under `force` (N, base axes) when given.
///
/// # Errors
/// [`ChainError::DofMismatch`] for wrong lengths; [`ChainError::InvalidModel`] for a
/// non-positive stiffness or a non-finite force.
pub fn compliance(
    chain: &Chain,
    states: &[JointState],
    stiffness: &[f64],
    force: Option<[f64; 3]>,
) -> Result<ComplianceOutcome, ChainError> {
    let mut out = Vec::with_capacity(states.len());
    for s in states {
        let cx = chain.compliance(&s.q, stiffness)?;
        finite(
            "Cx",
            "--stiffness, --q or the model's lengths are",
            cx.iter(),
        )?;
        let deflection_m = match force {
            Some(f) => {
                let d = chain.deflection(&s.q, stiffness, f)?;
                finite(
                    "deflection",
                    "--force, --stiffness, --q or the model's lengths are",
                    d.iter(),
                )?;
                Some([d.x, d.y, d.z])
            }
            None => None,
        };
        out.push(ComplianceState {
            q: s.q.clone(),
            cx_m_per_n: [0, 1, 2].map(|i| [0, 1, 2].map(|j| cx[(i, j)])),
            deflection_m,
        });
    }
    Ok(StatesOutcome {
        model: ModelSummary::of(chain),
        extra: ComplianceInput {
            stiffness: stiffness.to_vec(),
            force_n: force,
        },
        states: out,
    })
}

/// How an IK outcome was solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IkMethod {
    /// The corrected closed form of seed 001 Eqs 4–6 (seed001.eq4, seed001.eq5, seed001.eq6),
    /// every branch.
    ClosedForm,
    /// Damped least squares with joint limits from a start `q0`.
    DampedLeastSquares,
}

impl std::fmt::Display for IkMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            IkMethod::ClosedForm => "closed_form",
            IkMethod::DampedLeastSquares => "damped_least_squares",
        })
    }
}

impl IkMethod {
    /// The closed form when `chain` has seed 001 Table 1's geometry (seed001.table1) and
    /// `numeric` is false; damped least squares otherwise. Only damped least squares uses a
    /// start `q0`.
    pub fn for_chain(chain: &Chain, numeric: bool) -> Self {
        if !numeric && Geometry::from_chain(chain).is_ok() {
            IkMethod::ClosedForm
        } else {
            IkMethod::DampedLeastSquares
        }
    }
}

/// One IK solution.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkSolutionRow {
    /// The closed-form branch (`cos θ3 ≥ 0, θ2 +`, …) or `numeric`.
    pub branch: String,
    /// Joint positions (rad or m).
    pub q: Vec<f64>,
    /// Whether every joint is inside its position limits.
    pub within_limits: bool,
}

/// `limbkit chain ik`: the joint positions placing the end-frame origin at a target.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkOutcome {
    /// Model name.
    pub model: String,
    /// Number of joints.
    pub dof: usize,
    /// The units of every number.
    pub units: Units,
    /// Target of the end-frame origin, base axes (m).
    #[serde(rename = "target")]
    pub target_m: [f64; 3],
    /// How it was solved.
    pub method: IkMethod,
    /// Every closed-form branch, or the one numeric solution.
    pub ik_solutions: Vec<IkSolutionRow>,
    /// Distance left to the target (m), numeric solutions only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_m: Option<f64>,
    /// Iterations used, numeric solutions only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
}

/// The IK of `chain`'s end-frame origin at `target` (m, base axes) by `method`
/// ([`IkMethod::for_chain`]); damped least squares starts from `q0`, or by default from the
/// middle of each joint's position range (0 without one).
///
/// # Errors
/// [`ChainError::Unreachable`] if no closed-form branch reaches the target;
/// [`ChainError::NotApplicable`] for the closed form on another geometry;
/// [`ChainError::NotReached`] if damped least squares does not converge;
/// [`ChainError::DofMismatch`] for a `q0` of the wrong length.
pub fn ik(
    chain: &Chain,
    target: [f64; 3],
    method: IkMethod,
    q0: Option<&[f64]>,
) -> Result<IkOutcome, ChainError> {
    if target.iter().any(|v| !v.is_finite()) {
        return Err(ChainError::NotFinite {
            result: "the target".into(),
            inputs: "--target is".into(),
        });
    }
    let (ik_solutions, residual_m, iterations) = match method {
        IkMethod::ClosedForm => {
            let g = Geometry::from_chain(chain)?;
            let sols = prosthesis::ik(&g, target, Some(chain))?;
            // Each branch is checked by forward kinematics: a solution that does not place
            // the end-frame origin at the target (round-off at huge targets) is no solution.
            let mut rows = Vec::with_capacity(sols.len());
            for s in &sols {
                if fk_reaches(chain, &s.q, target)? {
                    rows.push(IkSolutionRow {
                        branch: s.branch.to_string(),
                        q: s.q.to_vec(),
                        within_limits: s.within_limits,
                    });
                }
            }
            if rows.is_empty() {
                return Err(ChainError::Unreachable {
                    x: target[0],
                    y: target[1],
                    z: target[2],
                    reason: "no closed-form branch places the end-frame origin at the target (checked by forward kinematics)".into(),
                });
            }
            (rows, None, None)
        }
        IkMethod::DampedLeastSquares => {
            let q0 = match q0 {
                Some(q) => q.to_vec(),
                None => chain
                    .joints()
                    .iter()
                    .map(|j| j.limits.position.map_or(0.0, |[lo, hi]| 0.5 * (lo + hi)))
                    .collect(),
            };
            let out = chain.ik_dls(target, &q0, &DlsOptions::default())?;
            if out.status != DlsStatus::Converged {
                return Err(ChainError::NotReached {
                    target,
                    status: out.status.to_string(),
                    iterations: out.iterations,
                    residual_m: out.residual_m,
                    q: out.q,
                });
            }
            let row = IkSolutionRow {
                branch: "numeric".into(),
                q: out.q,
                within_limits: true,
            };
            (vec![row], Some(out.residual_m), Some(out.iterations))
        }
    };
    Ok(IkOutcome {
        model: chain.name().to_string(),
        dof: chain.dof(),
        units: Units,
        target_m: target,
        method,
        ik_solutions,
        residual_m,
        iterations,
    })
}

/// Whether the end-frame origin at `q` lies within 1 µm (relative to the target's size, at
/// least 1 µm) of `target`.
fn fk_reaches(chain: &Chain, q: &[f64], target: [f64; 3]) -> Result<bool, ChainError> {
    let frames = chain.frames(q)?;
    let p = frames[frames.len() - 1].translation;
    let d =
        ((p.x - target[0]).powi(2) + (p.y - target[1]).powi(2) + (p.z - target[2]).powi(2)).sqrt();
    let scale = target.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    Ok(d.is_finite() && d <= 1e-6 * scale)
}

/// One joint of a [`ShowOutcome`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShowJoint {
    /// Joint name.
    pub name: String,
    /// Revolute or prismatic.
    #[serde(rename = "type")]
    pub kind: JointKind,
    /// Limits, in the joint's SI units.
    pub limits: JointLimits,
    /// The motor rotor, if any.
    pub rotor: Option<Rotor>,
    /// Mass of the link the joint moves (kg).
    pub link_mass_kg: f64,
    /// Its centre of mass in the link's frame (m).
    pub link_com_m: [f64; 3],
}

/// `limbkit chain show`: the model's joints, limits and links.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShowOutcome {
    /// Model name.
    pub model: String,
    /// Number of joints.
    pub dof: usize,
    /// Gravitational acceleration, base axes (m/s²).
    #[serde(rename = "gravity")]
    pub gravity_m_s2: [f64; 3],
    /// The DH description, for a DH model (seed001.table1 for `prosthesis3`).
    pub dh: Option<DhDescription>,
    /// Total link mass (kg).
    pub total_mass_kg: f64,
    /// The joints, base to tip.
    pub joints: Vec<ShowJoint>,
}

/// The description of `chain`.
pub fn show(chain: &Chain) -> ShowOutcome {
    let joints = chain
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let l = chain.link_inertial(i).unwrap_or_default();
            ShowJoint {
                name: j.name.clone(),
                kind: j.kind,
                limits: j.limits,
                rotor: j.rotor,
                link_mass_kg: l.mass,
                link_com_m: [l.com.x, l.com.y, l.com.z],
            }
        })
        .collect();
    ShowOutcome {
        model: chain.name().to_string(),
        dof: chain.dof(),
        gravity_m_s2: chain.gravity(),
        dh: chain.dh().cloned(),
        total_mass_kg: chain.total_mass(),
        joints,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p3() -> Chain {
        Chain::builtin("prosthesis3").unwrap()
    }

    fn state(q: [f64; 3]) -> JointState {
        JointState {
            q: q.to_vec(),
            qd: vec![0.3, -0.2, 0.1],
            qdd: vec![1.0, 0.5, -0.5],
        }
    }

    #[test]
    fn one_state_is_flattened_and_many_are_listed() {
        let c = p3();
        let one = serde_json::to_value(fk(&c, &[state([0.1, 0.2, 0.3])]).unwrap()).unwrap();
        assert_eq!(one["model"], "prosthesis3");
        assert_eq!(one["dof"], 3);
        assert_eq!(one["units"]["Cx"], "m/N");
        assert_eq!(one["frames"].as_array().unwrap().len(), 3);
        assert!(one.get("states").is_none());
        let end = c.end_pose(&[0.1, 0.2, 0.3]).unwrap();
        assert_eq!(one["position_m"][2], end.translation.z);
        let two = [state([0.0; 3]), state([0.1, 0.2, 0.3])];
        let many = serde_json::to_value(dynamics(&c, &two).unwrap()).unwrap();
        let s = many["states"].as_array().unwrap();
        assert_eq!(s.len(), 2);
        let tau = c
            .inverse_dynamics(&two[1].q, &two[1].qd, &two[1].qdd)
            .unwrap();
        assert_eq!(s[1]["tau"][0], tau[0]);
        assert!(many.get("tau").is_none());
    }

    #[test]
    fn compliance_lists_its_inputs_and_deflects_only_under_a_force() {
        let c = p3();
        let k = [107_875.0; 3];
        let s = [state([0.2, 0.1, 0.05])];
        let free = serde_json::to_value(compliance(&c, &s, &k, None).unwrap()).unwrap();
        assert!(free["force"].is_null() && free.get("deflection").is_none());
        assert_eq!(free["stiffness"][1], 107_875.0);
        let f = [1.0, 2.0, 3.0];
        let out = compliance(&c, &s, &k, Some(f)).unwrap();
        let d = c.deflection(&s[0].q, &k, f).unwrap();
        assert_eq!(out.states[0].deflection_m, Some([d.x, d.y, d.z]));
        let cx = c.compliance(&s[0].q, &k).unwrap();
        assert_eq!(out.states[0].cx_m_per_n[1][2], cx[(1, 2)]);
    }

    #[test]
    fn ik_by_closed_form_or_numerically() {
        let c = p3();
        let t = c.end_pose(&[0.2, -0.1, 0.05]).unwrap().translation;
        let target = [t.x, t.y, t.z];
        assert_eq!(IkMethod::for_chain(&c, false), IkMethod::ClosedForm);
        assert_eq!(IkMethod::for_chain(&c, true), IkMethod::DampedLeastSquares);
        let closed = ik(&c, target, IkMethod::ClosedForm, None).unwrap();
        assert_eq!(closed.ik_solutions.len(), 4);
        assert!(closed.residual_m.is_none());
        let v = serde_json::to_value(&closed).unwrap();
        assert_eq!(v["method"], "closed_form");
        assert!(v.get("gravity").is_none() && v.get("iterations").is_none());
        let numeric = ik(&c, target, IkMethod::DampedLeastSquares, None).unwrap();
        assert_eq!(numeric.ik_solutions[0].branch, "numeric");
        let p = c.end_pose(&numeric.ik_solutions[0].q).unwrap().translation;
        assert!((p.x - target[0]).abs() < 1e-9, "{p:?}");
        let puma = Chain::builtin("puma560").unwrap();
        assert_eq!(
            IkMethod::for_chain(&puma, false),
            IkMethod::DampedLeastSquares
        );
        let e = ik(&puma, [5.0, 0.0, 0.0], IkMethod::DampedLeastSquares, None).unwrap_err();
        assert!(matches!(e, ChainError::NotReached { .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("target (5, 0, 0) m not reached: "),
            "{e}"
        );
    }

    #[test]
    fn show_describes_joints_and_links() {
        let c = p3();
        let s = show(&c);
        assert_eq!(s.joints.len(), 3);
        assert_eq!(s.joints[0].name, "knee");
        assert_eq!(s.total_mass_kg, c.total_mass());
        let v = serde_json::to_value(&s).unwrap();
        assert_eq!(v["joints"][0]["type"], "revolute");
        assert_eq!(v["dh"]["convention"], "modified");
    }
}
