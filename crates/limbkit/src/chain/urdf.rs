//! URDF import and export (the `urdf-rs` crate parses and writes the XML).
//!
//! **Import.** The robot must be a serial chain: starting from the root link (the one that is
//! no joint's child), each link has at most one child joint. `revolute`, `continuous` and
//! `prismatic` joints become chain joints (joint origin xyz/rpy, axis, limits); `fixed` joints
//! are folded into the next joint's origin, and the mass of a link attached by a fixed joint is
//! merged into the moving link it hangs on (parallel-axis theorem). Links rigid with the root
//! carry no dynamics (they are ground). The fixed transforms after the last moving joint are the
//! tool: the end frame is the frame of the last link in the chain. URDF carries no gravity, so
//! the caller gives it. `mimic`, `floating`, `planar` and `spherical` joints are refused.
//! A revolute joint whose limits are both 0 (a file written without `<limit>`) has no position
//! limit; a zero velocity or effort means "not given".
//!
//! **Export.** [`Chain::to_urdf`] writes the chain's internal form: one link per joint whose
//! frame is the joint's motion frame (z along the joint axis), so a DH model exports with
//! `axis = 0 0 1` and the URDF link frames equal the DH frames for modified DH (for standard DH
//! they are the frames *before* each row's `a`/`α`, which is where the joint moves). A fixed
//! joint to a link named `end` carries the tool frame. Reading the export back gives the same
//! kinematics and dynamics (tested).

use nalgebra::{Matrix3, Vector3};

use super::error::ChainError;
use super::model::{Chain, Inertial, JointKind, JointLimits, JointSpec};
use super::transform::Transform;

/// Checks, with a streaming reader and before urdf-rs builds its (recursive) tree, that the
/// XML nests at most [`crate::limits::MAX_XML_DEPTH`] elements deep and holds at most
/// [`crate::limits::MAX_XML_ELEMENTS`] elements, [`crate::limits::MAX_URDF_LINKS`] links and
/// as many joints. Entities are not expanded. Iterative: no input can exhaust the stack.
fn prescan(text: &str) -> Result<(), ChainError> {
    use crate::limits::{MAX_URDF_LINKS, MAX_XML_DEPTH, MAX_XML_ELEMENTS};
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let (mut depth, mut elements, mut links, mut joints) = (0usize, 0usize, 0usize, 0usize);
    loop {
        let at = reader.buffer_position();
        // Some(true) for <link>, Some(false) for <joint>.
        let kind = |n: &[u8]| match n {
            b"link" => Some(true),
            b"joint" => Some(false),
            _ => None,
        };
        let opened = match reader.read_event() {
            Ok(Event::Start(e)) => {
                plain_names(&e, at)?;
                depth += 1;
                Some((depth, kind(e.local_name().as_ref())))
            }
            Ok(Event::Empty(e)) => {
                plain_names(&e, at)?;
                Some((depth + 1, kind(e.local_name().as_ref())))
            }
            Ok(Event::End(_)) => {
                depth = depth.saturating_sub(1);
                None
            }
            Ok(Event::Eof) => break,
            Ok(_) => None,
            Err(e) => return Err(urdf_err(format!("XML at byte {at}: {e}"))),
        };
        if let Some((d, k)) = opened {
            elements += 1;
            // Links and joints are the children of <robot> (depth 2).
            match (d, k) {
                (2, Some(true)) => links += 1,
                (2, Some(false)) => joints += 1,
                _ => {}
            }
        }
        if depth > MAX_XML_DEPTH {
            return Err(urdf_err(format!(
                "elements nest deeper than {MAX_XML_DEPTH} levels (at byte {at}); a URDF nests about 4"
            )));
        }
        if elements > MAX_XML_ELEMENTS {
            return Err(urdf_err(format!(
                "more than {} XML elements",
                crate::limits::thousands(MAX_XML_ELEMENTS as u64)
            )));
        }
        if links.max(joints) > MAX_URDF_LINKS {
            return Err(urdf_err(format!(
                "more than {MAX_URDF_LINKS} links or joints; limbkit reads serial chains of at most {} moving joints",
                crate::limits::MAX_JOINTS
            )));
        }
    }
    Ok(())
}

/// Refuses an element whose attributes do not parse, or whose element or attribute names carry
/// a namespace prefix (`xacro:macro`, `:upper`): URDF uses none, and the URDF crate's XML
/// layer panics on an unbound prefix (found by the `urdf` fuzz target).
fn plain_names(e: &quick_xml::events::BytesStart<'_>, at: u64) -> Result<(), ChainError> {
    let prefixed = |name: &[u8]| name.contains(&b':') && !name.starts_with(b"xmlns:");
    if prefixed(e.name().as_ref()) {
        return Err(urdf_err(format!(
            "element <{}> at byte {at} has a namespace prefix; URDF uses none (xacro files must be expanded first)",
            String::from_utf8_lossy(e.name().as_ref())
        )));
    }
    for a in e.attributes() {
        let a = a.map_err(|err| urdf_err(format!("XML attribute at byte {at}: {err}")))?;
        if prefixed(a.key.as_ref()) {
            return Err(urdf_err(format!(
                "attribute '{}' at byte {at} has a namespace prefix; URDF uses none",
                String::from_utf8_lossy(a.key.as_ref())
            )));
        }
    }
    Ok(())
}

fn urdf_err(reason: impl Into<String>) -> ChainError {
    ChainError::Urdf {
        reason: reason.into(),
    }
}

fn inertial_of(l: &urdf_rs::Link) -> Inertial {
    let i = &l.inertial.inertia;
    let frame = Transform::from_xyz_rpy(l.inertial.origin.xyz.0, l.inertial.origin.rpy.0);
    let local = Inertial {
        mass: l.inertial.mass.value,
        com: Vector3::zeros(),
        inertia: Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        ),
    };
    local.expressed_in(&frame)
}

impl Chain {
    /// Reads a URDF serial chain (see the module documentation for what is accepted), with
    /// `gravity` in base axes (m/s²).
    ///
    /// # Errors
    /// [`ChainError::Urdf`] for XML that does not parse or a robot that is not a supported
    /// serial chain; [`ChainError::InvalidModel`] for invalid values.
    pub fn from_urdf_str(text: &str, gravity: [f64; 3]) -> Result<Chain, ChainError> {
        prescan(text)?;
        let robot = urdf_rs::read_from_string(text).map_err(|e| urdf_err(e.to_string()))?;
        let children: std::collections::HashSet<&str> =
            robot.joints.iter().map(|j| j.child.link.as_str()).collect();
        let roots: Vec<&urdf_rs::Link> = robot
            .links
            .iter()
            .filter(|l| !children.contains(l.name.as_str()))
            .collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => return Err(urdf_err("no root link (every link is a joint's child)")),
            many => {
                return Err(urdf_err(format!(
                    "{} root links ({}); a chain has one",
                    many.len(),
                    many.iter()
                        .map(|l| l.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        };
        let link_by_name = |name: &str| {
            robot
                .links
                .iter()
                .find(|l| l.name == name)
                .ok_or_else(|| urdf_err(format!("joint refers to missing link '{name}'")))
        };
        let mut specs: Vec<JointSpec> = Vec::new();
        // Fixed transforms accumulated since the last moving link's frame (or the base).
        let mut pending = Transform::identity();
        let mut current = root.name.clone();
        let mut visited = vec![current.clone()];
        loop {
            let children: Vec<&urdf_rs::Joint> = robot
                .joints
                .iter()
                .filter(|j| j.parent.link == current)
                .collect();
            let j = match children.as_slice() {
                [] => break,
                [j] => *j,
                many => {
                    return Err(urdf_err(format!(
                        "link '{current}' has {} child joints; limbkit reads serial chains only",
                        many.len()
                    )));
                }
            };
            if j.mimic.is_some() {
                return Err(urdf_err(format!(
                    "joint '{}': mimic joints are not supported",
                    j.name
                )));
            }
            let child = link_by_name(&j.child.link)?;
            if visited.contains(&child.name) {
                return Err(urdf_err(format!("link '{}' is reached twice", child.name)));
            }
            visited.push(child.name.clone());
            let origin = Transform::from_xyz_rpy(j.origin.xyz.0, j.origin.rpy.0);
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    Some(JointKind::Revolute)
                }
                urdf_rs::JointType::Prismatic => Some(JointKind::Prismatic),
                urdf_rs::JointType::Fixed => None,
                ref other => {
                    return Err(urdf_err(format!(
                        "joint '{}' is {other:?}; only revolute, continuous, prismatic and fixed joints are supported",
                        j.name
                    )));
                }
            };
            match kind {
                Some(kind) => {
                    let lim = &j.limit;
                    let given = |v: f64| (v.is_finite() && v > 0.0).then_some(v);
                    let position = match j.joint_type {
                        urdf_rs::JointType::Continuous => None,
                        _ if lim.lower == 0.0 && lim.upper == 0.0 => None,
                        _ if lim.lower.is_finite() && lim.upper.is_finite() => {
                            Some([lim.lower, lim.upper])
                        }
                        _ => None,
                    };
                    specs.push(JointSpec {
                        name: j.name.clone(),
                        kind,
                        pre: pending * origin,
                        axis: Vector3::from(j.axis.xyz.0),
                        post: Transform::identity(),
                        limits: JointLimits {
                            position,
                            velocity: given(lim.velocity),
                            acceleration: given(lim.acceleration),
                            effort: given(lim.effort),
                        },
                        link: inertial_of(child),
                        rotor: None,
                    });
                    pending = Transform::identity();
                }
                None => {
                    pending = pending * origin;
                    if let Some(last) = specs.last_mut() {
                        // The joint frame is `pre · Motion`; the fixed child sits at `pending`
                        // from it (the axis rotation is applied later by from_joints).
                        let extra = inertial_of(child).expressed_in(&pending);
                        last.link = last.link.combined(&extra);
                    }
                }
            }
            current = child.name.clone();
        }
        if specs.is_empty() {
            return Err(urdf_err("no revolute, continuous or prismatic joint"));
        }
        let name = if robot.name.is_empty() {
            "urdf"
        } else {
            &robot.name
        };
        Chain::from_joints(name, specs, pending, gravity)
    }

    /// The chain as URDF text (see the module documentation for the frames used). Gravity is
    /// written in a comment because URDF has no place for it.
    ///
    /// # Errors
    /// [`ChainError::Urdf`] if the XML writer fails.
    pub fn to_urdf(&self) -> Result<String, ChainError> {
        let pose = |t: &Transform| urdf_rs::Pose {
            xyz: urdf_rs::Vec3(t.translation.into()),
            rpy: urdf_rs::Vec3(t.rpy()),
        };
        let mut links = vec![urdf_rs::Link {
            name: "base".into(),
            inertial: urdf_rs::Inertial::default(),
            visual: vec![],
            collision: vec![],
        }];
        let mut joints = Vec::new();
        let mut parent = "base".to_string();
        for (info, b) in self.joints.iter().zip(&self.bodies) {
            let child = format!("{}_link", info.name);
            let i = &b.inertia;
            links.push(urdf_rs::Link {
                name: child.clone(),
                inertial: urdf_rs::Inertial {
                    origin: urdf_rs::Pose {
                        xyz: urdf_rs::Vec3(b.com.into()),
                        rpy: urdf_rs::Vec3([0.0; 3]),
                    },
                    mass: urdf_rs::Mass { value: b.mass },
                    inertia: urdf_rs::Inertia {
                        ixx: i[(0, 0)],
                        ixy: i[(0, 1)],
                        ixz: i[(0, 2)],
                        iyy: i[(1, 1)],
                        iyz: i[(1, 2)],
                        izz: i[(2, 2)],
                    },
                },
                visual: vec![],
                collision: vec![],
            });
            let l = &info.limits;
            let (joint_type, lower, upper) = match (b.kind, l.position) {
                (JointKind::Revolute, Some([lo, hi])) => (urdf_rs::JointType::Revolute, lo, hi),
                (JointKind::Revolute, None) => (urdf_rs::JointType::Continuous, 0.0, 0.0),
                (JointKind::Prismatic, Some([lo, hi])) => (urdf_rs::JointType::Prismatic, lo, hi),
                (JointKind::Prismatic, None) => (
                    urdf_rs::JointType::Prismatic,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                ),
            };
            joints.push(urdf_rs::Joint {
                name: info.name.clone(),
                joint_type,
                origin: pose(&b.origin()),
                parent: urdf_rs::LinkName {
                    link: parent.clone(),
                },
                child: urdf_rs::LinkName {
                    link: child.clone(),
                },
                axis: urdf_rs::Axis {
                    xyz: urdf_rs::Vec3([0.0, 0.0, 1.0]),
                },
                limit: urdf_rs::JointLimit {
                    lower,
                    upper,
                    effort: l.effort.unwrap_or(0.0),
                    velocity: l.velocity.unwrap_or(0.0),
                    acceleration: l.acceleration.unwrap_or(f64::INFINITY),
                    deceleration: l.acceleration.unwrap_or(f64::INFINITY),
                    jerk: f64::INFINITY,
                },
                calibration: None,
                dynamics: None,
                mimic: None,
                safety_controller: None,
            });
            parent = child;
        }
        links.push(urdf_rs::Link {
            name: "end".into(),
            inertial: urdf_rs::Inertial::default(),
            visual: vec![],
            collision: vec![],
        });
        joints.push(urdf_rs::Joint {
            name: "end_fixed".into(),
            joint_type: urdf_rs::JointType::Fixed,
            origin: pose(&self.tool),
            parent: urdf_rs::LinkName { link: parent },
            child: urdf_rs::LinkName { link: "end".into() },
            axis: urdf_rs::Axis::default(),
            limit: urdf_rs::JointLimit::default(),
            calibration: None,
            dynamics: None,
            mimic: None,
            safety_controller: None,
        });
        let robot = urdf_rs::Robot {
            name: self.name.clone(),
            version: None,
            links,
            joints,
            materials: vec![],
        };
        let xml = urdf_rs::write_to_string(&robot).map_err(|e| urdf_err(e.to_string()))?;
        let g = self.gravity;
        let rotors = if self.joints.iter().any(|j| j.rotor.is_some()) {
            " Rotor inertias are not exported (URDF has no field for them)."
        } else {
            ""
        };
        Ok(format!(
            "<?xml version=\"1.0\"?>\n<!-- {} exported by limbkit {}. Gravity is not part of URDF: this model uses [{}, {}, {}] m/s^2 in the base frame.{rotors} -->\n{xml}\n",
            self.name,
            env!("CARGO_PKG_VERSION"),
            g.x,
            g.y,
            g.z
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pendulum about the y axis hanging from a fixed mount 1 m up, with a bob on a fixed
    /// joint and a tip frame: every URDF feature the reader folds (fixed joints before, between
    /// and after, an inertial origin with rpy, a non-z axis).
    const PENDULUM: &str = r#"<robot name="pendulum">
  <link name="world"/>
  <link name="mount"><inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0.3 -0.2 0.9"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="bob"><inertial><mass value="2"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <link name="tip"/>
  <joint name="fix_mount" type="fixed"><parent link="world"/><child link="mount"/><origin xyz="0 0 1"/></joint>
  <joint name="swing" type="continuous"><parent link="mount"/><child link="arm"/><axis xyz="0 1 0"/></joint>
  <joint name="fix_bob" type="fixed"><parent link="arm"/><child link="bob"/><origin xyz="0 0 -0.5"/></joint>
  <joint name="fix_tip" type="fixed"><parent link="bob"/><child link="tip"/><origin xyz="0 0 -0.1"/></joint>
</robot>"#;

    #[test]
    fn pendulum_by_hand() {
        let g = 9.81;
        let c = Chain::from_urdf_str(PENDULUM, [0.0, 0.0, -g]).unwrap();
        assert_eq!(c.dof(), 1);
        assert_eq!(c.joints()[0].limits.position, None, "continuous joint");
        let q: f64 = 0.7;
        // The tip is 0.6 m below the axis: Ry(q) · (0, 0, −0.6) = (−0.6 sin q, 0, −0.6 cos q).
        let t = c.end_pose(&[q]).unwrap().translation;
        assert!((t.x + 0.6 * q.sin()).abs() < 1e-15);
        assert!((t.z - (1.0 - 0.6 * q.cos())).abs() < 1e-15);
        // The mount's 5 kg is ground; arm COM 0.25 m and bob 0.5 m from the axis.
        let gq = c.gravity_torque(&[q]).unwrap();
        assert!((gq[0] - g * q.sin() * (1.0 * 0.25 + 2.0 * 0.5)).abs() < 1e-12);
        let m = c.mass_matrix(&[q]).unwrap();
        let want = 1.0 * 0.25 * 0.25 + 2.0 * 0.5 * 0.5 + 0.01 + 0.002;
        assert!((m[(0, 0)] - want).abs() < 1e-14, "{}", m[(0, 0)]);
        // The frame of the arm link is the URDF child frame (its y axis stays the joint axis).
        let f = c.frames(&[q]).unwrap()[0];
        assert!((f.rotation.column(1) - Vector3::y()).norm() < 1e-15);
        assert!((c.total_mass() - 3.0).abs() < 1e-15);
    }

    /// Inputs that once overflowed the stack or ran for minutes (issue 19): deep nesting and
    /// long chains are refused by the streaming pre-scan, before urdf-rs recurses.
    #[test]
    fn deep_or_huge_xml_is_refused_before_parsing() {
        let nested = format!(
            "<robot name=\"n\">{}{}</robot>",
            "<a>".repeat(100_000),
            "</a>".repeat(100_000)
        );
        let e = Chain::from_urdf_str(&nested, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("nest deeper than 64"), "{e}");
        let mut long = String::from("<robot name=\"l\">");
        for k in 0..20_000 {
            long.push_str(&format!("<link name=\"l{k}\"/>"));
        }
        long.push_str("</robot>");
        let e = Chain::from_urdf_str(&long, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("more than 1000 links"), "{e}");
        let many = format!(
            "<robot name=\"m\"><link name=\"a\">{}</link></robot>",
            "<b/>".repeat(100_001)
        );
        let e = Chain::from_urdf_str(&many, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("XML elements"), "{e}");
        // At the limits, a real chain still reads.
        assert!(
            prescan(&format!(
                "<robot name=\"r\">{}{}</robot>",
                "<a>".repeat(63),
                "</a>".repeat(63)
            ))
            .is_ok()
        );
    }

    /// The `urdf` fuzz target's crash of stop 22: an attribute with an unbound namespace prefix
    /// (`xmlns="-0.32":upper=…`) made the URDF crate's XML layer panic; it is refused.
    #[test]
    fn fuzz_crash_unbound_namespace_prefix_is_refused() {
        let bytes = include_bytes!("../../tests/data/fuzz/urdf-crash-e27549ea.urdf");
        let text = std::str::from_utf8(bytes).unwrap();
        let e = Chain::from_urdf_str(text, [0.0; 3]).unwrap_err();
        assert!(
            e.to_string().contains("XML attribute") || e.to_string().contains("namespace prefix"),
            "{e}"
        );
        let xacro = PENDULUM
            .replace("<robot name", "<robot xmlns:xacro=\"x\" name")
            .replace("<link name", "<xacro:link name");
        let e = Chain::from_urdf_str(&xacro, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("namespace prefix"), "{e}");
    }

    #[test]
    fn trees_and_unsupported_joints_are_refused() {
        let tree = PENDULUM.replace(
            "<link name=\"tip\"/>",
            "<link name=\"tip\"/><link name=\"other\"/><joint name=\"j2\" type=\"fixed\"><parent link=\"arm\"/><child link=\"other\"/></joint>",
        );
        let e = Chain::from_urdf_str(&tree, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("serial"), "{e}");
        let floating = PENDULUM.replace("type=\"continuous\"", "type=\"floating\"");
        let e = Chain::from_urdf_str(&floating, [0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("Floating"), "{e}");
        let e = Chain::from_urdf_str("<robot", [0.0; 3]).unwrap_err();
        assert!(matches!(e, ChainError::Urdf { .. }));
    }
}
