//! MJCF export (MuJoCo's model format) of a serial chain, and the small XML writer the
//! exports share ([`MjcfWriter`], on `quick-xml`, which escapes every attribute).
//!
//! **Frames.** As the URDF export ([`super::urdf`]): one body per joint whose frame is the
//! joint's motion frame `M_i` (z along the joint axis), placed in its parent by the joint origin
//! (`pos` and `quat`, MuJoCo's `w x y z` order), each joint a `hinge` (revolute) or `slide`
//! (prismatic) about the body's z axis at its origin, so a MuJoCo `qpos` is limbkit's `q`. The
//! tool frame is a site `end` in the last body. Angles are written in radians
//! (`<compiler angle="radian">`; MJCF's default is degrees).
//!
//! **Dynamics.** Each body's `<inertial>` holds the link's mass, centre of mass and the full
//! tensor about it in body axes (`fullinertia = Ixx Iyy Izz Ixy Ixz Iyz`), every number written
//! with Rust's shortest round-trip formatting, so MuJoCo reads the same doubles. Gravity is the
//! model's (`<option gravity>`, the direction things fall, as limbkit's). MuJoCo refuses a
//! moving body whose mass or smallest principal inertia is below `mjMINVAL` (1e-15): such a link
//! (a massless DH link, Puma 560's link 1 which has inertia but no mass) gets
//! [`MJCF_PAD_MASS_KG`] added to its mass at its centre of mass and/or [`MJCF_PAD_INERTIA_KG_M2`]
//! added to each principal moment, and an XML comment names it. The padding changes a joint
//! torque by at most `pad·(|g| + |a|)·r + pad·|q̈|` (1e-9 × 30 m/s² × 1 m ≈ 3e-8 N·m for a
//! metre-sized arm), below the 1e-6 N·m to which the MuJoCo tests compare torques. MuJoCo also
//! requires the principal moments to satisfy the triangle inequality `A + B ≥ C`, true of every
//! physical body: a tensor that breaks it is refused here, naming the link. One exception keeps
//! models such as Corke's Puma 560 exportable and the torques exact: the first body turns
//! about (or slides along) an axis fixed in the base, so only its moment about that axis (body
//! z) enters any joint torque; when its tensor is not a rigid body's (Puma 560's link 1: 0.35
//! kg·m² about the axis and nothing else), its moments about the body's x and y axes are raised
//! until it is ([`first_body_inertia`]), and a comment says so.
//!
//! **Actuators.** One `<motor>` per joint. Without a drive its control is the joint effort
//! (`gear = 1`, `forcerange` = the joint's effort limit when given). With an [`MjcfDrive`] (a
//! motor behind a gearbox, built by the study layer from a catalog motor) the control is the
//! motor torque, `gear` the ratio, `forcerange` the motor's torque limit, and the joint carries
//! the drive's `armature` (reflected rotor inertia) and `damping` (short-circuited winding).
//! Without a drive, a joint with a model rotor gets its reflected inertia as `armature`, the
//! term limbkit's RNEA adds, so `mj_inverse` and RNEA agree. Velocity and acceleration limits
//! have no MJCF field and are written in a comment; gearbox efficiency is not modelled by
//! MuJoCo's `gear`.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use quick_xml::Writer;
use quick_xml::events::{BytesEnd, BytesStart, BytesText, Event};

use super::error::ChainError;
use super::model::{Chain, JointKind};
use super::transform::Transform;

/// Mass (kg) added to a moving body lighter than MuJoCo accepts (see the module docs).
pub const MJCF_PAD_MASS_KG: f64 = 1e-9;
/// Inertia (kg·m²) added to each principal moment of a moving body whose smallest moment is
/// below it (see the module docs).
pub const MJCF_PAD_INERTIA_KG_M2: f64 = 1e-9;
/// Radius of the capsules drawn along the links (m); visual only: geoms collide with nothing
/// and carry no mass (`inertiafromgeom="false"`).
pub const MJCF_LINK_RADIUS_M: f64 = 0.01;

/// A motor behind a gearbox on one joint, as MJCF writes it.
#[derive(Debug, Clone, PartialEq)]
pub struct MjcfDrive {
    /// The motor's name (written in the actuator's name and a comment).
    pub motor: String,
    /// Gear ratio N (motor speed / joint speed, > 0): the actuator's `gear`, so the joint
    /// effort is N × the motor torque.
    pub gear: f64,
    /// Reflected rotor inertia `N²·J_rotor` (kg·m², or kg for a prismatic joint): the joint's
    /// `armature`.
    pub armature: f64,
    /// Viscous joint damping (N·m·s/rad): the joint's `damping`.
    pub damping: f64,
    /// Largest motor torque (N·m, at the motor): the actuator's `forcerange` and `ctrlrange`
    /// `[-limit, limit]`; `None` leaves the actuator unlimited.
    pub torque_limit: Option<f64>,
}

/// A streaming MJCF/XML writer: elements opened and closed explicitly (so nesting depth costs
/// no recursion), attributes escaped by `quick-xml`, numbers in shortest round-trip form.
pub struct MjcfWriter {
    w: Writer<Vec<u8>>,
}

impl Default for MjcfWriter {
    fn default() -> Self {
        Self::new()
    }
}

/// An attribute list: names and already formatted values.
pub type Attrs<'a> = [(&'a str, String)];

/// An `<inertial>`'s attributes and what was padded (`"mass"`, `"inertia"`; empty if nothing).
pub type InertialAttrs = (Vec<(&'static str, String)>, Vec<&'static str>);

impl MjcfWriter {
    /// An empty document, indented by two spaces.
    pub fn new() -> Self {
        Self {
            w: Writer::new_with_indent(Vec::new(), b' ', 2),
        }
    }

    /// Writes one event. The sink is a `Vec<u8>`, whose `io::Write` never fails, and
    /// `quick-xml` validates nothing it could refuse, so the result is always `Ok`.
    fn event(&mut self, e: Event<'_>) {
        let written = self.w.write_event(e);
        debug_assert!(written.is_ok(), "writing XML into memory cannot fail");
    }

    fn start<'a>(name: &'a str, attrs: &'a Attrs<'a>) -> BytesStart<'a> {
        let mut s = BytesStart::new(name);
        for (k, v) in attrs {
            s.push_attribute((*k, v.as_str()));
        }
        s
    }

    /// Opens `<name attrs…>`.
    pub fn open(&mut self, name: &str, attrs: &Attrs<'_>) {
        self.event(Event::Start(Self::start(name, attrs)))
    }

    /// Writes `<name attrs…/>`.
    pub fn empty(&mut self, name: &str, attrs: &Attrs<'_>) {
        self.event(Event::Empty(Self::start(name, attrs)))
    }

    /// Closes `</name>`.
    pub fn close(&mut self, name: &str) {
        self.event(Event::End(BytesEnd::new(name)))
    }

    /// Writes `<!-- text -->` (a `--` in `text`, which XML forbids in comments, becomes `- -`).
    pub fn comment(&mut self, text: &str) {
        let safe = text.replace("--", "- -");
        let safe = if safe.ends_with('-') {
            format!("{safe} ")
        } else {
            safe
        };
        self.event(Event::Comment(BytesText::from_escaped(format!(" {safe} "))))
    }

    /// The document, with an XML declaration.
    pub fn finish(self) -> String {
        let body = String::from_utf8_lossy(&self.w.into_inner()).into_owned();
        format!("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n{body}\n")
    }
}

/// Numbers (SI) separated by spaces, each in Rust's shortest round-trip form (exact when read
/// back): positional between 1e-4 and 1e9, scientific (`5.508e-8`) outside, `0` for ±0.
pub fn nums(v: &[f64]) -> String {
    v.iter()
        .map(|&x| {
            let a = x.abs();
            if a == 0.0 {
                "0".to_string()
            } else if (1e-4..1e9).contains(&a) {
                x.to_string()
            } else {
                format!("{x:e}")
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `pos` and `quat` (w x y z) attributes of a rigid transform.
pub fn pose_attrs(t: &Transform) -> [(&'static str, String); 2] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(t.rotation));
    let p = t.translation;
    [
        ("pos", nums(&[p.x, p.y, p.z])),
        ("quat", nums(&[q.w, q.i, q.j, q.k])),
    ]
}

/// The `<inertial>` of a body as MuJoCo will accept it, with what was padded (empty if
/// nothing). `what` names the link in errors.
///
/// # Errors
/// [`ChainError::InvalidModel`] if the principal moments break the triangle inequality.
pub fn inertial_attrs(
    mass: f64,
    com: &Vector3<f64>,
    inertia: &Matrix3<f64>,
    what: &str,
) -> Result<InertialAttrs, ChainError> {
    let mut padded = Vec::new();
    let mut m = mass;
    if m < MJCF_PAD_MASS_KG {
        m += MJCF_PAD_MASS_KG;
        padded.push("mass");
    }
    let mut i = (inertia + inertia.transpose()) * 0.5;
    let mut eig: Vec<f64> = i.symmetric_eigenvalues().iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    if eig[0] < MJCF_PAD_INERTIA_KG_M2 {
        i += Matrix3::identity() * MJCF_PAD_INERTIA_KG_M2;
        eig.iter_mut().for_each(|e| *e += MJCF_PAD_INERTIA_KG_M2);
        padded.push("inertia");
    }
    // MuJoCo's compiler check; physical tensors meet it, rounding aside.
    if eig[0] + eig[1] < eig[2] * (1.0 - 1e-9) {
        return Err(ChainError::InvalidModel {
            field: format!("{what}.inertia"),
            reason: format!(
                "principal moments {:e}, {:e}, {:e} kg m^2 break the triangle inequality A + B >= C that every rigid body meets (MuJoCo refuses it)",
                eig[0], eig[1], eig[2]
            ),
        });
    }
    let attrs = vec![
        ("pos", nums(&[com.x, com.y, com.z])),
        ("mass", nums(&[m])),
        (
            "fullinertia",
            nums(&[
                i[(0, 0)],
                i[(1, 1)],
                i[(2, 2)],
                i[(0, 1)],
                i[(0, 2)],
                i[(1, 2)],
            ]),
        ),
    ];
    Ok((attrs, padded))
}

/// Whether the principal moments of `i` (kg·m²) meet the triangle inequality (with MuJoCo's
/// rounding slack).
fn is_rigid_body(i: &Matrix3<f64>) -> bool {
    let mut e: Vec<f64> = i.symmetric_eigenvalues().iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e[0] + e[1] >= e[2] * (1.0 - 1e-9)
}

/// The first body's tensor `i` (body axes, z the joint axis) with `s·(x xᵀ + y yᵀ)` added,
/// `s` doubling from `I_zz` until the principal moments meet the triangle inequality, and
/// whether anything was added. Only `I_zz` of the first body enters the joint torques (its
/// angular velocity and acceleration are along z), so this changes none of them.
pub fn first_body_inertia(i: &Matrix3<f64>) -> (Matrix3<f64>, bool) {
    if is_rigid_body(i) {
        return (*i, false);
    }
    let mut s = i[(2, 2)].abs().max(MJCF_PAD_INERTIA_KG_M2);
    let perp = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 0.0));
    for _ in 0..200 {
        let j = i + perp * s;
        if is_rigid_body(&j) {
            return (j, true);
        }
        s *= 2.0;
    }
    (*i, false)
}

/// A visual capsule from the body origin to `to` (m, body frame), or a sphere if `to` is the
/// origin.
pub fn link_geom(w: &mut MjcfWriter, to: &Vector3<f64>) {
    let r = MJCF_LINK_RADIUS_M;
    if to.norm() > 1e-9 {
        w.empty(
            "geom",
            &[
                ("type", "capsule".into()),
                ("fromto", nums(&[0.0, 0.0, 0.0, to.x, to.y, to.z])),
                ("size", nums(&[r])),
            ],
        )
    } else {
        w.empty("geom", &[("type", "sphere".into()), ("size", nums(&[r]))])
    }
}

/// The document head every export shares: `<compiler>` (radians, limits only where written,
/// inertia from `<inertial>` only), `<option>` with gravity, and defaults that make geoms visual
/// only (no contacts). Opens `<mujoco>`; the caller closes it.
/// `timestep` (s) is written when given (MuJoCo's default is 2 ms).
pub fn write_head(
    w: &mut MjcfWriter,
    model: &str,
    gravity: [f64; 3],
    timestep: Option<f64>,
    note: &str,
) {
    w.open("mujoco", &[("model", model.to_string())]);
    w.comment(note);
    w.empty(
        "compiler",
        &[
            ("angle", "radian".into()),
            ("autolimits", "false".into()),
            ("inertiafromgeom", "false".into()),
        ],
    );
    let mut option = vec![("gravity", nums(&gravity))];
    if let Some(dt) = timestep {
        option.push(("timestep", nums(&[dt])));
    }
    w.empty("option", &option);
    w.open("default", &[]);
    w.empty(
        "geom",
        &[
            ("contype", "0".into()),
            ("conaffinity", "0".into()),
            ("rgba", "0.6 0.6 0.65 1".into()),
        ],
    );
    w.close("default");
}

impl Chain {
    /// The chain as an MJCF document (see the module documentation for frames, padding and
    /// actuators). `drives` is empty (no motors) or holds one entry per joint.
    ///
    /// # Errors
    /// [`ChainError::DofMismatch`] for a `drives` of another length; [`ChainError::InvalidModel`]
    /// for an inertia MuJoCo refuses (naming the link).
    pub fn to_mjcf(&self, drives: &[Option<MjcfDrive>]) -> Result<String, ChainError> {
        if !drives.is_empty() && drives.len() != self.dof() {
            return Err(ChainError::DofMismatch {
                what: "motors".into(),
                got: drives.len(),
                expected: self.dof(),
            });
        }
        let drive = |i: usize| drives.get(i).and_then(|d| d.as_ref());
        let mut w = MjcfWriter::new();
        let g = self.gravity();
        let note = format!(
            "{} exported by limbkit {}: one body per joint in the joint's motion frame (z = joint axis), qpos = limbkit's q; gravity [{}, {}, {}] m/s^2 in the base frame; SI units, angles in rad.",
            self.name,
            env!("CARGO_PKG_VERSION"),
            g[0],
            g[1],
            g[2]
        );
        write_head(&mut w, &self.name, g, None, &note);
        w.open("worldbody", &[]);
        for (i, (info, b)) in self.joints.iter().zip(&self.bodies).enumerate() {
            let link = format!("{}_link", info.name);
            let [pos, quat] = pose_attrs(&b.origin());
            w.open("body", &[("name", link.clone()), pos, quat]);
            let (inertia, balanced) = if i == 0 {
                first_body_inertia(&b.inertia)
            } else {
                (b.inertia, false)
            };
            if balanced {
                w.comment(&format!(
                    "{link}: moments about body x and y raised to make the tensor a rigid body's; the first body turns about z only, so no joint torque changes"
                ));
            }
            let (inertial, padded) = inertial_attrs(
                b.mass,
                &b.com,
                &inertia,
                &format!("joint[{i}] ({})", info.name),
            )?;
            if !padded.is_empty() {
                w.comment(&format!(
                    "{link}: {} padded by {MJCF_PAD_MASS_KG:e} (kg, kg m^2) because MuJoCo refuses a massless moving body",
                    padded.join(" and ")
                ));
            }
            w.empty("inertial", &inertial);
            self.write_joint(&mut w, i, drive(i));
            let next = match self.bodies.get(i + 1) {
                Some(n) => n.pos,
                None => self.tool.translation,
            };
            link_geom(&mut w, &next);
            if i + 1 == self.dof() {
                let [pos, quat] = pose_attrs(&self.tool);
                w.empty("site", &[("name", "end".into()), pos, quat]);
            }
        }
        for _ in 0..self.dof() {
            w.close("body");
        }
        w.close("worldbody");
        w.open("actuator", &[]);
        for (i, info) in self.joints.iter().enumerate() {
            write_motor(&mut w, &info.name, info.limits.effort, drive(i));
        }
        w.close("actuator");
        w.close("mujoco");
        Ok(w.finish())
    }

    fn write_joint(&self, w: &mut MjcfWriter, i: usize, drive: Option<&MjcfDrive>) {
        let info = &self.joints[i];
        let l = &info.limits;
        let kind = match info.kind {
            JointKind::Revolute => "hinge",
            JointKind::Prismatic => "slide",
        };
        let mut attrs = vec![
            ("name", info.name.clone()),
            ("type", kind.into()),
            ("axis", "0 0 1".into()),
        ];
        match l.position {
            Some([lo, hi]) => {
                attrs.push(("limited", "true".into()));
                attrs.push(("range", nums(&[lo, hi])));
            }
            None => attrs.push(("limited", "false".into())),
        }
        let armature = match drive {
            Some(d) => d.armature,
            None => self.bodies[i].reflected,
        };
        attrs.push(("armature", nums(&[armature])));
        attrs.push(("damping", nums(&[drive.map_or(0.0, |d| d.damping)])));
        if l.velocity.is_some() || l.acceleration.is_some() {
            let u = info.kind.position_unit();
            let show = |v: Option<f64>| v.map_or("none".to_string(), |v| v.to_string());
            w.comment(&format!(
                "{}: velocity limit {} {u}/s, acceleration limit {} {u}/s^2 (MJCF has no field for them)",
                info.name,
                show(l.velocity),
                show(l.acceleration)
            ));
        }
        w.empty("joint", &attrs);
    }
}

/// One `<motor>` on `joint`: the motor torque through `drive`'s gear, or the joint effort
/// (gear 1, limited by `effort` when given).
pub fn write_motor(
    w: &mut MjcfWriter,
    joint: &str,
    effort: Option<f64>,
    drive: Option<&MjcfDrive>,
) {
    let (name, gear, limit) = match drive {
        Some(d) => (format!("{joint}_{}", d.motor), d.gear, d.torque_limit),
        None => (format!("{joint}_effort"), 1.0, effort),
    };
    let mut attrs = vec![
        ("name", name),
        ("joint", joint.to_string()),
        ("gear", nums(&[gear])),
    ];
    match limit {
        Some(f) => {
            attrs.push(("forcelimited", "true".into()));
            attrs.push(("forcerange", nums(&[-f, f])));
            attrs.push(("ctrllimited", "true".into()));
            attrs.push(("ctrlrange", nums(&[-f, f])));
        }
        None => {
            attrs.push(("forcelimited", "false".into()));
            attrs.push(("ctrllimited", "false".into()));
        }
    }
    w.empty("motor", &attrs);
}
