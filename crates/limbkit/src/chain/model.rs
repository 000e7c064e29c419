//! The serial-chain model: joints, links, limits, tool and gravity, built from DH rows (standard or
//! modified) or from URDF-style joint origins, and stored in one internal form.

use std::fmt;

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::error::ChainError;
use super::transform::{Transform, rotation_z_to};

/// The largest number of joints a [`Chain`] may have. The dynamics keep their per-joint
/// workspace on the stack in arrays of this size, so no call allocates.
pub const MAX_DOF: usize = crate::limits::MAX_JOINTS;
/// Largest offset (m) of a joint origin, DH length or centre of mass: far beyond any limb or
/// robot arm, and small enough that every product of the dynamics stays finite.
pub const MAX_LENGTH_M: f64 = 1e4;
/// Largest link mass (kg).
pub const MAX_MASS_KG: f64 = 1e6;
/// Largest entry of a link's inertia tensor (kg·m²).
pub const MAX_INERTIA_KG_M2: f64 = 1e9;

/// What a joint does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rotation about the joint axis; the joint variable is an angle (rad), its effort a torque
    /// (N·m).
    Revolute,
    /// Translation along the joint axis; the joint variable is a length (m), its effort a force
    /// (N).
    Prismatic,
}

impl fmt::Display for JointKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        })
    }
}

impl JointKind {
    /// SI unit of the joint variable (`rad` or `m`).
    pub fn position_unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "rad",
            JointKind::Prismatic => "m",
        }
    }

    /// SI unit of the joint effort (`N m` or `N`).
    pub fn effort_unit(self) -> &'static str {
        match self {
            JointKind::Revolute => "N m",
            JointKind::Prismatic => "N",
        }
    }
}

/// Limits of one joint, in the joint's SI units (rad, rad/s, rad/s², N·m for a revolute joint;
/// m, m/s, m/s², N for a prismatic one). `None` means unlimited.
///
/// Velocity, acceleration and effort limits are symmetric bounds on the magnitude
/// (|q̇| ≤ velocity), as in Table 2 of seed 001 and URDF.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct JointLimits {
    /// `[lower, upper]` of the joint variable.
    pub position: Option<[f64; 2]>,
    /// Largest |q̇|.
    pub velocity: Option<f64>,
    /// Largest |q̈|.
    pub acceleration: Option<f64>,
    /// Largest |τ| (torque or force).
    pub effort: Option<f64>,
}

/// A motor rotor seen through a gearbox: adds `gear_ratio² · inertia · q̈` to the joint effort
/// and `gear_ratio² · inertia` to the diagonal of the mass matrix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rotor {
    /// Rotor inertia about its own axis (kg·m²), at the motor side of the gearbox.
    pub inertia: f64,
    /// Gear ratio (motor speed / joint speed), dimensionless; its sign does not matter.
    pub gear_ratio: f64,
}

impl Rotor {
    /// The reflected inertia `gear_ratio² · inertia` (kg·m²) felt at the joint.
    pub fn reflected_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.inertia
    }
}

/// Mass properties of one rigid link.
///
/// `com` is the centre of mass in the link's frame (m); `inertia` is the inertia tensor about
/// the centre of mass, in the link frame's axes (kg·m²), symmetric positive semi-definite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, link-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
}

impl Default for Inertial {
    fn default() -> Self {
        Self::massless()
    }
}

impl Inertial {
    /// A massless link (kinematics only).
    pub fn massless() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// A link with `mass` (kg), centre of mass `com` (m) and inertia about it (kg·m²).
    pub fn new(mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> Self {
        Self {
            mass,
            com: Vector3::from(com),
            inertia: Matrix3::from_fn(|i, j| inertia[i][j]),
        }
    }

    /// The same body expressed in the frame `t` maps into (COM moved, tensor rotated).
    pub fn expressed_in(&self, t: &Transform) -> Self {
        Self {
            mass: self.mass,
            com: t.apply(&self.com),
            inertia: t.rotation * self.inertia * t.rotation.transpose(),
        }
    }

    /// Two bodies rigidly joined, both expressed in the same frame (parallel-axis theorem).
    pub fn combined(&self, other: &Inertial) -> Self {
        let m = self.mass + other.mass;
        if m <= 0.0 {
            return Self {
                mass: 0.0,
                com: Vector3::zeros(),
                inertia: self.inertia + other.inertia,
            };
        }
        let c = (self.com * self.mass + other.com * other.mass) / m;
        let shift = |b: &Inertial| {
            let d = b.com - c;
            b.inertia + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * b.mass
        };
        Self {
            mass: m,
            com: c,
            inertia: shift(self) + shift(other),
        }
    }

    /// Checks the mass is finite and non-negative and the tensor finite, symmetric and positive
    /// semi-definite. `what` names the link in the error.
    pub fn validate(&self, what: &str) -> Result<(), ChainError> {
        let bad = |reason: String| ChainError::InvalidModel {
            field: what.to_string(),
            reason,
        };
        if !self.mass.is_finite() || self.mass < 0.0 || self.mass > MAX_MASS_KG {
            return Err(bad(format!(
                "mass {} kg must be finite, non-negative and at most {MAX_MASS_KG} kg",
                self.mass
            )));
        }
        if self.com.norm() > MAX_LENGTH_M || self.inertia.abs().max() > MAX_INERTIA_KG_M2 {
            return Err(bad(format!(
                "centre of mass at most {MAX_LENGTH_M} m from the link frame and inertia at most {MAX_INERTIA_KG_M2} kg m^2"
            )));
        }
        if self.com.iter().any(|v| !v.is_finite()) || self.inertia.iter().any(|v| !v.is_finite()) {
            return Err(bad("centre of mass and inertia must be finite".into()));
        }
        let scale = self.inertia.abs().max().max(1e-300);
        if (self.inertia - self.inertia.transpose()).abs().max() > 1e-9 * scale {
            return Err(bad("inertia tensor must be symmetric".into()));
        }
        let eig = self.inertia.symmetric_eigenvalues();
        if eig.min() < -1e-12 * scale {
            return Err(bad(format!(
                "inertia tensor must be positive semi-definite (smallest eigenvalue {:.3e} kg m^2)",
                eig.min()
            )));
        }
        Ok(())
    }
}

/// A joint and the link it moves, in the user's frames (the input of [`Chain::from_joints`]).
///
/// The transform from the previous link frame (or the base) to this link's frame is
/// `pre · Motion(axis, q) · post`, where `Motion` rotates about (revolute) or translates along
/// (prismatic) the unit `axis`, given in the frame `pre` leads to. URDF joints have
/// `pre = origin`, `post = identity`; DH rows are converted by [`Chain::from_dh`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Joint name (unique in the chain).
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Previous link frame → joint frame before the motion.
    pub pre: Transform,
    /// Unit joint axis in the joint frame (any non-zero vector; it is normalised).
    pub axis: Vector3<f64>,
    /// Joint frame after the motion → this link's frame.
    pub post: Transform,
    /// Limits on q, q̇, q̈ and effort.
    pub limits: JointLimits,
    /// Mass properties of the link this joint moves, in this link's frame.
    pub link: Inertial,
    /// Optional motor rotor reflected through a gearbox.
    pub rotor: Option<Rotor>,
}

/// The Denavit–Hartenberg convention of a model. Chosen per model and never guessed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DhConvention {
    /// Standard (distal, Paul/Spong): `T_{i−1,i} = RotZ(θ_i) · TransZ(d_i) · TransX(a_i) ·
    /// RotX(α_i)`; link `i` is attached to frame `i` at its distal joint.
    Standard,
    /// Modified (proximal, Craig): `T_{i−1,i} = RotX(α_{i−1}) · TransX(a_{i−1}) · RotZ(θ_i) ·
    /// TransZ(d_i)`; link `i` is attached to frame `i` at its proximal joint. Seed 001 Table 1
    /// (seed001.table1) uses this form.
    Modified,
}

impl fmt::Display for DhConvention {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        })
    }
}

/// One DH row. For a modified row, `alpha` and `a` are α_{i−1} and a_{i−1} (Craig's table
/// columns). Angles in rad, lengths in m.
///
/// For a revolute joint θ_i = q_i + `theta` (so `theta` is the joint offset) and d_i = `d`; for a
/// prismatic joint d_i = q_i + `d` and θ_i = `theta`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct DhRow {
    /// Link twist α (rad).
    pub alpha: f64,
    /// Link length a (m).
    pub a: f64,
    /// Link offset d (m); the offset of a prismatic joint's variable.
    pub d: f64,
    /// Joint angle θ (rad); the offset of a revolute joint's variable.
    pub theta: f64,
}

impl DhRow {
    /// The row's transform at joint variable 0, in `convention`: one factor `ⁱ⁻¹ᵢT` of
    /// seed 001 Eq 1 (seed001.eq1) for a modified row.
    pub fn transform(&self, convention: DhConvention) -> Transform {
        match convention {
            DhConvention::Modified => {
                Transform::rot_x(self.alpha)
                    * Transform::translation(self.a, 0.0, 0.0)
                    * Transform::rot_z(self.theta)
                    * Transform::translation(0.0, 0.0, self.d)
            }
            DhConvention::Standard => {
                Transform::rot_z(self.theta)
                    * Transform::translation(0.0, 0.0, self.d)
                    * Transform::translation(self.a, 0.0, 0.0)
                    * Transform::rot_x(self.alpha)
            }
        }
    }
}

/// A DH joint: its row, kind, limits, link and rotor (the input of [`Chain::from_dh`]).
#[derive(Debug, Clone, PartialEq)]
pub struct DhJoint {
    /// Joint name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The DH parameters (see [`DhRow`] for which entry the variable adds to).
    pub row: DhRow,
    /// Limits.
    pub limits: JointLimits,
    /// Mass properties of link `i`, in DH frame `i`.
    pub link: Inertial,
    /// Optional rotor.
    pub rotor: Option<Rotor>,
}

/// The DH description a chain was built from, kept for closed-form solvers and display.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DhDescription {
    /// Standard or modified.
    pub convention: DhConvention,
    /// One row per joint.
    pub rows: Vec<DhRow>,
    /// The fixed row after the last joint (the tool frame).
    pub tool: DhRow,
}

/// Per-joint data in the internal form used by every algorithm.
///
/// Internally each joint moves about the **z axis** of its *motion frame* `M_i`:
/// `M_i = M_{i−1} · origin_i · Z(q_i)` with `Z` a rotation about or translation along z, and
/// link `i` is rigid in `M_i`. The user's frame of link `i` (DH frame `i` or the URDF child
/// link frame) is `M_i · display_i`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Body {
    pub(crate) kind: JointKind,
    /// Rotation of `origin_i`.
    pub(crate) rot: Matrix3<f64>,
    /// The same rotation in the form the dynamics apply fastest.
    pub(crate) orot: OriginRot,
    /// Translation of `origin_i` (m).
    pub(crate) pos: Vector3<f64>,
    /// Link mass (kg).
    pub(crate) mass: f64,
    /// COM in `M_i` (m).
    pub(crate) com: Vector3<f64>,
    /// Inertia about the COM, `M_i` axes (kg·m²).
    pub(crate) inertia: Matrix3<f64>,
    /// gb²·Jm (kg·m²), 0 without a rotor.
    pub(crate) reflected: f64,
    /// `M_i` → user frame `i`.
    pub(crate) display: Transform,
}

impl Body {
    pub(crate) fn origin(&self) -> Transform {
        Transform::new(self.rot, self.pos)
    }

    /// The joint at `qi` (rad or m) as the dynamics use it: `(cos, sin)` of the rotation about
    /// z (`(1, 0)` for a prismatic joint) and the origin of `M_i` in `M_{i−1}` before that
    /// rotation (m; a prismatic joint slides it along the origin's z axis).
    #[inline(always)]
    pub(crate) fn motion(&self, qi: f64) -> (f64, f64, Vector3<f64>) {
        match self.kind {
            JointKind::Revolute => {
                let (s, c) = qi.sin_cos();
                (c, s, self.pos)
            }
            JointKind::Prismatic => (1.0, 0.0, self.pos + self.rot.column(2) * qi),
        }
    }

    /// Link mass properties in `M_i`.
    pub(crate) fn inertial(&self) -> Inertial {
        Inertial {
            mass: self.mass,
            com: self.com,
            inertia: self.inertia,
        }
    }
}

/// A joint origin's rotation, stored as a rotation about x when it is one (every DH row with
/// zero offset in either convention), so the dynamics multiply by it with four products.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum OriginRot {
    /// `RotX(θ)` with `c = cos θ`, `s = sin θ`.
    X { c: f64, s: f64 },
    /// Any rotation and its transpose.
    General { m: Matrix3<f64>, mt: Matrix3<f64> },
}

impl OriginRot {
    pub(crate) fn new(r: &Matrix3<f64>) -> Self {
        let is_x = r[(0, 0)] == 1.0
            && r[(0, 1)] == 0.0
            && r[(0, 2)] == 0.0
            && r[(1, 0)] == 0.0
            && r[(2, 0)] == 0.0
            && r[(1, 1)] == r[(2, 2)]
            && r[(2, 1)] == -r[(1, 2)];
        if is_x {
            OriginRot::X {
                c: r[(1, 1)],
                s: r[(2, 1)],
            }
        } else {
            OriginRot::General {
                m: *r,
                mt: r.transpose(),
            }
        }
    }

    /// `R · v`.
    #[inline(always)]
    pub(crate) fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            OriginRot::X { c, s } => Vector3::new(v.x, c * v.y - s * v.z, s * v.y + c * v.z),
            OriginRot::General { m, .. } => m * v,
        }
    }

    /// `Rᵀ · v`.
    #[inline(always)]
    pub(crate) fn tmul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            OriginRot::X { c, s } => Vector3::new(v.x, c * v.y + s * v.z, c * v.z - s * v.y),
            OriginRot::General { mt, .. } => mt * v,
        }
    }
}

/// Name, kind, limits and rotor of one joint of a [`Chain`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointInfo {
    /// Joint name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Limits (SI units of the joint).
    pub limits: JointLimits,
    /// Rotor, if any.
    pub rotor: Option<Rotor>,
}

/// A serial chain of revolute and prismatic joints with rigid links, a fixed tool frame after
/// the last joint and a gravity vector.
///
/// # Conventions
/// * **Frames.** The base frame is frame 0. [`Chain::frames`] returns the user's frame of each
///   link: DH frame `i` for a DH model (standard or modified, see [`DhConvention`]), the URDF
///   child link frame for a URDF model. The *end frame* is the tool frame after the last joint
///   (frame 4 of seed 001 Table 1; URDF: the frame of the fixed joint's child after the last
///   moving joint). All poses are `T_0x` (`p_base = T · p_x`).
/// * **Joint variables** `q` are angles (rad) for revolute and lengths (m) for prismatic joints,
///   measured as in the model's definition (DH: θ_i = q_i + offset; URDF: the joint position).
/// * **Gravity** is the gravitational acceleration vector in base axes (m/s²): the direction
///   things fall. Seed 001's prosthesis uses `[9.80665, 0, 0]` (the shank hangs along +x0);
///   a robot on a floor with z up uses `[0, 0, −9.81]`. Inverse dynamics accelerate the base by
///   `−gravity`.
/// * **Dynamics** are rigid-body only (no friction), plus optional rotor inertia.
///
/// # Methods by category
/// * Building: [`Chain::from_dh`], [`Chain::from_joints`], [`Chain::from_urdf_str`],
///   [`Chain::from_toml_str`], [`Chain::builtin`], [`Chain::with_gravity`],
///   [`Chain::with_mass_scale`].
/// * Kinematics: [`Chain::frames`], [`Chain::end_pose`], [`Chain::jacobian`],
///   [`Chain::position_jacobian`], [`Chain::jacobian_into`].
/// * Dynamics: [`Chain::inverse_dynamics`], [`Chain::rnea_into`], [`Chain::mass_matrix`],
///   [`Chain::gravity_torque`], [`Chain::coriolis_torque`], [`Chain::forward_dynamics`],
///   [`Chain::energy`], [`Chain::torque_by_link`].
/// * Stiffness: [`Chain::compliance`], [`Chain::compliance6`], [`Chain::deflection`].
/// * Inverse kinematics: [`Chain::ik_dls`]; closed form for the prosthesis in
///   [`super::prosthesis`].
/// * Export: [`Chain::to_urdf`].
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    pub(crate) name: String,
    pub(crate) joints: Vec<JointInfo>,
    pub(crate) bodies: Vec<Body>,
    /// `M_n` → end frame.
    pub(crate) tool: Transform,
    pub(crate) gravity: Vector3<f64>,
    pub(crate) dh: Option<DhDescription>,
}

fn check_transform(t: &Transform, what: &str) -> Result<(), ChainError> {
    let finite = t
        .rotation
        .iter()
        .chain(t.translation.iter())
        .all(|v| v.is_finite());
    let ortho = (t.rotation.transpose() * t.rotation - Matrix3::identity())
        .abs()
        .max()
        < 1e-9
        && t.rotation.determinant() > 0.0;
    if finite && ortho && t.translation.norm() > MAX_LENGTH_M {
        return Err(ChainError::InvalidModel {
            field: what.to_string(),
            reason: format!(
                "offset of {} m; a serial-chain model's offsets are at most {MAX_LENGTH_M} m",
                t.translation.norm()
            ),
        });
    }
    if finite && ortho {
        Ok(())
    } else {
        Err(ChainError::InvalidModel {
            field: what.to_string(),
            reason: "transform must be finite with an orthonormal, right-handed rotation".into(),
        })
    }
}

fn check_limits(l: &JointLimits, what: &str) -> Result<(), ChainError> {
    let bad = |reason: String| ChainError::InvalidModel {
        field: format!("{what}.limits"),
        reason,
    };
    if let Some([lo, hi]) = l.position {
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad(format!(
                "position limits [{lo}, {hi}] must be finite with lower < upper (leave them out for an unlimited joint)"
            )));
        }
    }
    for (name, v) in [
        ("velocity", l.velocity),
        ("acceleration", l.acceleration),
        ("effort", l.effort),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(format!("{name} limit {v} must be finite and positive")));
            }
        }
    }
    Ok(())
}

impl Chain {
    /// Builds a chain from joints described in the user's frames (see [`JointSpec`]).
    ///
    /// `tool` is the end frame relative to the last link's frame; `gravity` is in base axes
    /// (m/s²).
    ///
    /// # Errors
    /// [`ChainError::InvalidModel`] for no joint, more than [`MAX_DOF`] joints, duplicate names,
    /// non-finite or non-orthonormal transforms, a zero axis, invalid limits, negative mass,
    /// a non-symmetric or indefinite inertia tensor, or a non-finite gravity vector.
    pub fn from_joints(
        name: &str,
        joints: Vec<JointSpec>,
        tool: Transform,
        gravity: [f64; 3],
    ) -> Result<Self, ChainError> {
        if joints.is_empty() {
            return Err(ChainError::InvalidModel {
                field: "joint".into(),
                reason: "a chain needs at least one joint".into(),
            });
        }
        if joints.len() > MAX_DOF {
            return Err(ChainError::InvalidModel {
                field: "joint".into(),
                reason: format!(
                    "{} joints; limbkit chains have at most {MAX_DOF}",
                    joints.len()
                ),
            });
        }
        if gravity.iter().any(|g| !(g.is_finite() && g.abs() <= 1e3)) {
            return Err(ChainError::InvalidModel {
                field: "gravity".into(),
                reason: "each component must be finite and at most 1000 m/s^2 (Earth: 9.81)".into(),
            });
        }
        check_transform(&tool, "tool")?;
        let mut infos = Vec::with_capacity(joints.len());
        let mut bodies: Vec<Body> = Vec::with_capacity(joints.len());
        // `M_{i−1}` → user frame `i−1` (identity for the base).
        let mut prev_display = Transform::identity();
        for (i, j) in joints.into_iter().enumerate() {
            let what = format!("joint[{i}] ({})", j.name);
            if infos.iter().any(|k: &JointInfo| k.name == j.name) {
                return Err(ChainError::InvalidModel {
                    field: what,
                    reason: "joint names must be unique".into(),
                });
            }
            check_transform(&j.pre, &format!("{what}.origin"))?;
            check_transform(&j.post, &format!("{what}.post"))?;
            check_limits(&j.limits, &what)?;
            j.link.validate(&format!("{what}.link"))?;
            let norm = j.axis.norm();
            if !(norm.is_finite() && norm > 1e-12) {
                return Err(ChainError::InvalidModel {
                    field: format!("{what}.axis"),
                    reason: "axis must be a finite, non-zero vector".into(),
                });
            }
            if let Some(r) = j.rotor {
                if !(r.inertia.is_finite() && r.inertia >= 0.0 && r.gear_ratio.is_finite()) {
                    return Err(ChainError::InvalidModel {
                        field: format!("{what}.rotor"),
                        reason: "rotor inertia must be finite and non-negative, gear ratio finite"
                            .into(),
                    });
                }
            }
            // Rotate the joint frame so the axis is its z axis.
            let ra = Transform::new(rotation_z_to(&(j.axis / norm)), Vector3::zeros());
            let origin = prev_display * j.pre * ra;
            let display = ra.inverse() * j.post;
            let link = j.link.expressed_in(&display);
            bodies.push(Body {
                kind: j.kind,
                rot: origin.rotation,
                orot: OriginRot::new(&origin.rotation),
                pos: origin.translation,
                mass: link.mass,
                com: link.com,
                inertia: (link.inertia + link.inertia.transpose()) * 0.5,
                reflected: j.rotor.map_or(0.0, |r| r.reflected_inertia()),
                display,
            });
            infos.push(JointInfo {
                name: j.name,
                kind: j.kind,
                limits: j.limits,
                rotor: j.rotor,
            });
            prev_display = display;
        }
        Ok(Self {
            name: name.to_string(),
            joints: infos,
            bodies,
            tool: prev_display * tool,
            gravity: Vector3::from(gravity),
            dh: None,
        })
    }

    /// Builds a chain from DH rows in `convention` (see [`DhConvention`], [`DhRow`]) and a fixed
    /// tool row after the last joint.
    ///
    /// # Errors
    /// As [`Chain::from_joints`].
    pub fn from_dh(
        name: &str,
        convention: DhConvention,
        joints: Vec<DhJoint>,
        tool: DhRow,
        gravity: [f64; 3],
    ) -> Result<Self, ChainError> {
        let rows: Vec<DhRow> = joints.iter().map(|j| j.row).collect();
        let specs = joints
            .into_iter()
            .map(|j| {
                let (pre, post) = match convention {
                    DhConvention::Modified => (j.row.transform(convention), Transform::identity()),
                    DhConvention::Standard => (Transform::identity(), j.row.transform(convention)),
                };
                JointSpec {
                    name: j.name,
                    kind: j.kind,
                    pre,
                    axis: Vector3::z(),
                    post,
                    limits: j.limits,
                    link: j.link,
                    rotor: j.rotor,
                }
            })
            .collect();
        let mut chain = Self::from_joints(name, specs, tool.transform(convention), gravity)?;
        chain.dh = Some(DhDescription {
            convention,
            rows,
            tool,
        });
        Ok(chain)
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of joints (degrees of freedom).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Name, kind, limits and rotor of each joint, base to tip.
    pub fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    /// Gravitational acceleration in base axes (m/s²).
    pub fn gravity(&self) -> [f64; 3] {
        [self.gravity.x, self.gravity.y, self.gravity.z]
    }

    /// The DH description, if the chain was built from DH rows.
    pub fn dh(&self) -> Option<&DhDescription> {
        self.dh.as_ref()
    }

    /// Mass properties of link `i` (0-based) in the user's frame of that link.
    pub fn link_inertial(&self, i: usize) -> Option<Inertial> {
        self.bodies
            .get(i)
            .map(|b| b.inertial().expressed_in(&b.display.inverse()))
    }

    /// Total mass of the links (kg).
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// The same chain with gravity `g` (m/s², base axes).
    ///
    /// # Errors
    /// [`ChainError::InvalidModel`] if `g` is not finite.
    pub fn with_gravity(mut self, g: [f64; 3]) -> Result<Self, ChainError> {
        if g.iter().any(|v| !v.is_finite()) {
            return Err(ChainError::InvalidModel {
                field: "gravity".into(),
                reason: "must be finite".into(),
            });
        }
        self.gravity = Vector3::from(g);
        Ok(self)
    }

    /// The same chain with link `i`'s mass and inertia tensor multiplied by `scale[i]` and its
    /// centre of mass unchanged (how a denser or lighter print of the same shape behaves).
    ///
    /// # Errors
    /// [`ChainError::DofMismatch`] if `scale` has not one entry per link;
    /// [`ChainError::InvalidModel`] for a negative or non-finite factor.
    pub fn with_mass_scale(&self, scale: &[f64]) -> Result<Self, ChainError> {
        self.check_len("mass scale", scale.len())?;
        let mut c = self.clone();
        for (i, (b, &s)) in c.bodies.iter_mut().zip(scale).enumerate() {
            if !(s.is_finite() && s >= 0.0) {
                return Err(ChainError::InvalidModel {
                    field: format!("mass_scale[{i}]"),
                    reason: format!("factor {s} must be finite and non-negative"),
                });
            }
            b.mass *= s;
            b.inertia *= s;
        }
        Ok(c)
    }

    pub(crate) fn check_len(&self, what: &str, got: usize) -> Result<(), ChainError> {
        if got == self.dof() {
            Ok(())
        } else {
            Err(ChainError::DofMismatch {
                what: what.to_string(),
                expected: self.dof(),
                got,
            })
        }
    }
}
