//! `limbkit knee export-mjcf`: the designed knee as an MJCF model for MuJoCo, its four-bar loop
//! closed by an equality constraint (which URDF cannot express).
//!
//! **Frames.** The thigh body is the four-bar's ground frame (welded to the world; origin at the
//! crank pivot O, x–y the linkage plane, every hinge about z), seed 000 Figure 5's conventions
//! ([`crate::mechanism::fourbar::FourBar`]). The thigh is taken as vertical with the knee below
//! it: the straight-knee shank points along −y and gravity is `(0, −9.80665, 0)` m/s² in the
//! thigh frame (the study does not fix the socket's orientation; rotate the `thigh` body to
//! change it).
//!
//! **Bodies and joints.** `crank` (hinge `crank` at O, x along O→A) carries `coupler` (hinge
//! `coupler` at A, x along A→B); `rocker` (hinge `rocker` at C = rb·e^{jθ0}, x along C→B) hangs on
//! the thigh. Each joint's `ref` is its angle in the assembled pose the model is written in, so
//! `qpos` reads absolute angles: `qpos[crank] = θ1`, `qpos[crank] + qpos[coupler] = θ2`,
//! `qpos[rocker] = θ3` (rad, counter-clockwise from the thigh's +x). The loop B is closed by
//! `<connect site1="coupler_B" site2="rocker_B"/>`, sites at r2 and r3 along the two links, with a
//! stiffer `solref`/`solimp` than MuJoCo's default and a 1 ms time step. The
//! shank body sits on the knee link (the study's `knee_link`, rotated by −`knee_zero` so that
//! at the straight knee its frame is the thigh's): knee angle = s·wrap(θ_link − zero), s = +1
//! for counter-clockwise flexion. The linkage's dimensions, branch and knee map are also
//! written as `<custom>` numerics and texts (`fourbar_r1_m`, …, `fourbar_branch`) for tools.
//!
//! **Drive.** One `<motor>` on the crank: its control is the motor torque (N·m), its `gear` the
//! signed motor-to-crank ratio N of the cycloid and belt (the drivetrain's fixed stages), its
//! `forcerange` the motor's peak torque in the study's drivetrain (capped by the driver's
//! current limit). The crank carries `armature = J·N²` (limbkit.mjcf.armature) with J the motor-shaft inertia the
//! study's drive uses (rotor + reducer input) and `damping = K_t·K_e·N²/R`, the
//! short-circuited winding of [`crate::study::chain::mjcf`] (limbkit.mjcf.damping). Stage efficiencies and
//! friction are not modelled.
//!
//! **Masses.** The study designs no link masses; the links are given the mass of an aluminium
//! bar ([`LINK_DENSITY_KG_M3`], [`LINK_SECTION_M2`]) as slender rods, and the shank the foot and
//! leg of Winter's anthropometric table ([`SHANK_MASS_FRACTION`] of the study's body mass,
//! centre of mass at [`SHANK_COM_FRACTION`] of [`SHANK_LENGTH_M`] from the knee, radius of
//! gyration [`SHANK_GYRATION_FRACTION`]). They set the dynamics only, not the kinematics the
//! tests check.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};

use super::KneeOutcome;
use crate::actuator::catalog::MotorSpec;
use crate::chain::mjcf::{
    MjcfWriter, inertial_attrs, link_geom, nums, pose_attrs, write_head, write_motor,
};
use crate::chain::{MjcfDrive, Transform};
use crate::mechanism::fourbar::{Assembly, FourBar, KneeLink, KneeMap};
use crate::study::chain::mjcf::motor_drive;
use crate::study::error::Error;

/// Density of the links' material, aluminium 6061 (kg/m³).
pub const LINK_DENSITY_KG_M3: f64 = 2700.0;
/// Cross-section of each link bar, 10 mm × 6 mm (m²).
pub const LINK_SECTION_M2: f64 = 10e-3 * 6e-3;
/// Foot and leg mass as a share of body mass (Winter, *Biomechanics and Motor Control of Human
/// Movement*, 4th ed. 2009, Table 4.1: 0.061).
pub const SHANK_MASS_FRACTION: f64 = 0.061;
/// Foot-and-leg centre of mass from the knee, as a share of the segment length (Winter 2009,
/// Table 4.1: 0.606).
pub const SHANK_COM_FRACTION: f64 = 0.606;
/// Foot-and-leg radius of gyration about the centre of mass, as a share of the length (Winter
/// 2009, Table 4.1: 0.416).
pub const SHANK_GYRATION_FRACTION: f64 = 0.416;
/// Knee-to-sole length of the shank used for its mass properties (m): an assumed adult value.
pub const SHANK_LENGTH_M: f64 = 0.45;
/// Simulation time step (s): 1 ms, so that the stiff loop constraint ([`LOOP_SOLREF`]) is
/// resolved (MuJoCo wants a time constant of at least two steps).
pub const TIMESTEP_S: f64 = 1e-3;
/// The loop constraint's `solref` (time constant 2 ms, critical damping): MuJoCo's default
/// (20 ms) lets the heavy shank on the light coupler open the loop by millimetres when the crank
/// turns at a walking pace; this keeps it below a micrometre (tested with `mj_step`).
pub const LOOP_SOLREF: [f64; 2] = [0.002, 1.0];
/// The loop constraint's `solimp` (impedance 0.9999 over a 1 mm width).
pub const LOOP_SOLIMP: [f64; 3] = [0.9999, 0.9999, 0.001];
/// Standard gravity (m/s²), along −y of the thigh frame.
const G: f64 = 9.80665;

/// The linkage's pose the model is written in: the crank at the heel-strike phase of the
/// design if the loop closes there, else the first crank angle (1° steps) where it does.
fn reference_pose(
    fb: &FourBar,
    branch: crate::mechanism::fourbar::Branch,
    phase0: f64,
) -> Option<Assembly> {
    std::iter::once(phase0)
        .chain((0..360).map(|k| -PI + f64::from(k) * PI / 180.0))
        .find_map(|t| fb.pose(t, branch).assembly().copied())
}

/// A slender rod of length `l` (m) along x from the body origin: (mass kg, COM, inertia).
fn rod(l: f64) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m = LINK_DENSITY_KG_M3 * LINK_SECTION_M2 * l;
    let i = m * l * l / 12.0;
    // Width 10 mm across the rod in the plane, 6 mm out of it: the small axial moment.
    let ax = m * (10e-3_f64.powi(2) + 6e-3_f64.powi(2)) / 12.0;
    (
        m,
        Vector3::new(l / 2.0, 0.0, 0.0),
        Matrix3::from_diagonal(&Vector3::new(ax, i, i)),
    )
}

fn rot_z(a: f64) -> Transform {
    Transform::rot_z(a)
}

/// Writes one link body's inertial, hinge (with `ref`) and capsule to `(l, 0, 0)`.
fn link_body(
    w: &mut MjcfWriter,
    name: &str,
    at: Transform,
    reference: f64,
    l: f64,
    drive: Option<&MjcfDrive>,
) -> Result<(), Error> {
    let [pos, quat] = pose_attrs(&at);
    w.open("body", &[("name", name.to_string()), pos, quat]);
    let (m, c, i) = rod(l);
    let (inertial, _) = inertial_attrs(m, &c, &i, name)?;
    w.empty("inertial", &inertial);
    w.empty(
        "joint",
        &[
            ("name", name.to_string()),
            ("type", "hinge".into()),
            ("axis", "0 0 1".into()),
            ("limited", "false".into()),
            ("ref", nums(&[reference])),
            ("armature", nums(&[drive.map_or(0.0, |d| d.armature)])),
            ("damping", nums(&[drive.map_or(0.0, |d| d.damping)])),
        ],
    );
    link_geom(w, &Vector3::new(l, 0.0, 0.0));
    Ok(())
}

/// The shank body on the knee link: rotated by −zero from the link's frame, whose absolute
/// angle is the link angle, so at the straight knee (link angle = zero) it is the thigh frame.
fn shank_body(w: &mut MjcfWriter, knee: &KneeMap, body_mass: f64) -> Result<(), Error> {
    let [pos, quat] = pose_attrs(&rot_z(-knee.zero));
    w.open("body", &[("name", "shank".to_string()), pos, quat]);
    let m = SHANK_MASS_FRACTION * body_mass;
    let k = SHANK_GYRATION_FRACTION * SHANK_LENGTH_M;
    let c = Vector3::new(0.0, -SHANK_COM_FRACTION * SHANK_LENGTH_M, 0.0);
    // Slender segment along −y: no moment about its long axis (padded by inertial_attrs).
    let i = Matrix3::from_diagonal(&Vector3::new(m * k * k, 0.0, m * k * k));
    let (inertial, _) = inertial_attrs(m, &c, &i, "shank")?;
    w.empty("inertial", &inertial);
    link_geom(w, &Vector3::new(0.0, -SHANK_LENGTH_M, 0.0));
    w.empty(
        "site",
        &[
            ("name", "ankle".into()),
            ("pos", nums(&[0.0, -SHANK_LENGTH_M, 0.0])),
        ],
    );
    w.close("body");
    Ok(())
}

/// The designed knee of `out` as an MJCF document (see the module docs). `motor` is the study's
/// motor (its datasheet gives the damping).
///
/// # Errors
/// [`Error::Internal`] if the designed linkage assembles nowhere (the synthesis keeps only
/// linkages that do); the motor errors of [`motor_drive`] (a motor file without rotor
/// inertia, torque constant or resistance).
pub fn export_mjcf(out: &KneeOutcome, motor: &MotorSpec) -> Result<String, Error> {
    let rec = &out.design.design.linkage;
    let fb = FourBar::new(
        rec.r1_mm * 1e-3,
        rec.r2_mm * 1e-3,
        rec.r3_mm * 1e-3,
        rec.rb_mm * 1e-3,
        rec.theta0_rad,
    )?;
    let spec = &out.spec;
    let branch = spec.branch;
    let p = reference_pose(&fb, branch, out.design.design.phase0_rad).ok_or_else(|| {
        Error::Internal("the designed linkage assembles at no crank angle".into())
    })?;
    let n = out.chain.fixed_ratio;
    let mut drive = motor_drive(motor, n.abs(), "motor-to-crank ratio")?;
    drive.gear = n;
    drive.armature = out.drive.motor.inertia_kg_m2 * n * n;
    drive.torque_limit = Some(out.chain.drivetrain.motor().peak_torque());

    let mut w = MjcfWriter::new();
    let note = format!(
        "Designed knee of the limbkit knee study (limbkit {}): four-bar r1 {} mm, r2 {} mm, r3 {} mm, rb {} mm, theta0 {} rad, branch {}, shank on the {}; crank driven by {} through a motor-to-crank ratio of {} (cycloid x belt). qpos: crank = theta1, crank + coupler = theta2, rocker = theta3 (rad, absolute). Link and shank masses are placeholders (see limbkit's study::knee::mjcf).",
        env!("CARGO_PKG_VERSION"),
        rec.r1_mm,
        rec.r2_mm,
        rec.r3_mm,
        rec.rb_mm,
        rec.theta0_rad,
        branch,
        spec.knee.link,
        motor.id,
        n
    );
    write_head(
        &mut w,
        "limbkit_knee",
        [0.0, -G, 0.0],
        Some(TIMESTEP_S),
        &note,
    );
    write_custom(&mut w, &fb, out);
    w.open("worldbody", &[]);
    w.open("body", &[("name", "thigh".to_string())]);
    link_geom(&mut w, &Vector3::new(fb.pivot_c()[0], fb.pivot_c()[1], 0.0));
    // Crank and coupler.
    link_body(
        &mut w,
        "crank",
        rot_z(p.theta1),
        p.theta1,
        fb.r1(),
        Some(&drive),
    )?;
    let rel = p.theta2 - p.theta1;
    let mut at = rot_z(rel);
    at.translation = Vector3::new(fb.r1(), 0.0, 0.0);
    link_body(&mut w, "coupler", at, rel, fb.r2(), None)?;
    w.empty(
        "site",
        &[
            ("name", "coupler_B".into()),
            ("pos", nums(&[fb.r2(), 0.0, 0.0])),
        ],
    );
    if spec.knee.link == KneeLink::Coupler {
        shank_body(&mut w, &spec.knee, out.gait.body_mass_kg)?;
    }
    w.close("body");
    w.close("body");
    // Rocker.
    let mut at = rot_z(p.theta3);
    let c = fb.pivot_c();
    at.translation = Vector3::new(c[0], c[1], 0.0);
    link_body(&mut w, "rocker", at, p.theta3, fb.r3(), None)?;
    w.empty(
        "site",
        &[
            ("name", "rocker_B".into()),
            ("pos", nums(&[fb.r3(), 0.0, 0.0])),
        ],
    );
    if spec.knee.link == KneeLink::Rocker {
        shank_body(&mut w, &spec.knee, out.gait.body_mass_kg)?;
    }
    w.close("body");
    w.close("body");
    w.close("worldbody");
    w.open("equality", &[]);
    w.empty(
        "connect",
        &[
            ("name", "loop_B".into()),
            ("site1", "coupler_B".into()),
            ("site2", "rocker_B".into()),
            ("solref", nums(&LOOP_SOLREF)),
            ("solimp", nums(&LOOP_SOLIMP)),
        ],
    );
    w.close("equality");
    w.open("actuator", &[]);
    write_motor(&mut w, "crank", None, Some(&drive));
    w.close("actuator");
    w.close("mujoco");
    Ok(w.finish())
}

/// `<custom>`: the linkage as numbers (m, rad) and names, for tools reading the model.
fn write_custom(w: &mut MjcfWriter, fb: &FourBar, out: &KneeOutcome) {
    let spec = &out.spec;
    w.open("custom", &[]);
    for (name, v) in [
        ("fourbar_r1_m", fb.r1()),
        ("fourbar_r2_m", fb.r2()),
        ("fourbar_r3_m", fb.r3()),
        ("fourbar_rb_m", fb.rb()),
        ("fourbar_theta0_rad", fb.theta0()),
        ("knee_zero_rad", spec.knee.zero),
        ("knee_flexion_sign", spec.knee.flexion.sign()),
        ("motor_to_crank_ratio", out.chain.fixed_ratio),
    ] {
        w.empty("numeric", &[("name", name.into()), ("data", nums(&[v]))]);
    }
    for (name, v) in [
        ("fourbar_branch", spec.branch.name()),
        ("knee_link", spec.knee.link.name()),
    ] {
        w.empty("text", &[("name", name.into()), ("data", v.into())]);
    }
    w.close("custom");
}
