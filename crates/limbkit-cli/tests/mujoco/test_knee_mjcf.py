"""`limbkit knee export-mjcf` checked by MuJoCo: the four-bar loop closed by MuJoCo's equality
constraint gives the knee angle of limbkit's closed form (`limbkit fourbar analyze`, circle
intersection on the stated branch) within 0.05° over a full crank turn.

How MuJoCo's constrained positions are found: the crank's qpos is set (a position drive), and
the two passive joints (coupler, rocker) are projected onto the constraint manifold by
Gauss–Newton on MuJoCo's own constraint: after `mj_fwdPosition`, `efc_pos` is the `connect`
residual (the 3-D gap between the sites coupler_B and rocker_B) and `efc_J` its Jacobian; the
passive joints move by −pinv(J_passive)·residual until the gap is below 1e-12 m. The crank
steps 1° at a time from the model's assembled pose, each step starting from the previous
solution, so the assembly never jumps branch. A second check drives the crank through the
model's own motor actuator (a PD law on the motor torque, gear = the drive ratio) with
mj_step, and reads the knee from the simulated, softly constrained state.
"""

import math

import mujoco
import numpy as np
import pytest

TOL_DEG = 0.05  # the bound


@pytest.fixture(scope="module")
def knee_xml(limbkit):
    return limbkit("knee", "export-mjcf")


def custom(m, name):
    return float(m.numeric(name).data[0])


def text(m, name):
    """A `<custom><text>` value (the Python bindings have no named accessor for texts)."""
    k = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TEXT, name)
    assert k >= 0, name
    a, n = m.text_adr[k], m.text_size[k]
    return bytes(m.text_data[a : a + n]).split(b"\0")[0].decode()


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def knee_of(m, d):
    """Knee angle (rad, flexion +) from MuJoCo's joint positions and the model's knee map."""
    q = lambda j: d.qpos[m.joint(j).qposadr[0]]
    theta2 = q("crank") + q("coupler")
    theta3 = q("rocker")
    link = theta2 if text(m, "knee_link") == "coupler" else theta3
    return custom(m, "knee_flexion_sign") * wrap(link - custom(m, "knee_zero_rad"))


def project(m, d, passive, tol=1e-12, iters=50):
    """Moves the passive joints until MuJoCo's connect residual vanishes; returns its norm."""
    for _ in range(iters):
        mujoco.mj_fwdPosition(m, d)
        r = d.efc_pos[: d.nefc].copy()
        if np.linalg.norm(r) < tol:
            break
        J = d.efc_J[: d.nefc * m.nv].reshape(d.nefc, m.nv)[:, passive]
        d.qpos[passive] -= np.linalg.lstsq(J, r, rcond=None)[0]
    mujoco.mj_fwdPosition(m, d)
    return float(np.linalg.norm(d.efc_pos[: d.nefc]))


def closed_form(limbkit_json, m, thetas):
    """Knee angles (rad) of limbkit's closed form at crank angles `thetas` (rad)."""
    doc = limbkit_json(
        "fourbar", "analyze",
        "--r1", f"{custom(m, 'fourbar_r1_m')!r} m",
        "--r2", f"{custom(m, 'fourbar_r2_m')!r} m",
        "--r3", f"{custom(m, 'fourbar_r3_m')!r} m",
        "--rb", f"{custom(m, 'fourbar_rb_m')!r} m",
        "--theta0", f"{custom(m, 'fourbar_theta0_rad')!r} rad",
        "--branch", text(m, "fourbar_branch"),
        "--knee-link", text(m, "knee_link"),
        "--knee-zero", f"{custom(m, 'knee_zero_rad')!r} rad",
        "--knee-flexion", "ccw" if custom(m, "knee_flexion_sign") > 0 else "cw",
        "--theta1", ", ".join(f"{float(wrap(t))!r} rad" for t in thetas),
    )
    return doc


def test_knee_model_loads_with_its_drive(knee_xml):
    m = mujoco.MjModel.from_xml_string(knee_xml)
    assert m.neq == 1 and m.eq_type[0] == mujoco.mjtEq.mjEQ_CONNECT
    assert m.nu == 1 and m.actuator_trnid[0, 0] == m.joint("crank").id
    n = custom(m, "motor_to_crank_ratio")
    assert abs(n) > 1 and m.actuator_gear[0, 0] == n
    crank = m.joint("crank").dofadr[0]
    assert m.dof_armature[crank] > 0 and m.dof_damping[crank] > 0
    # The model is written in an assembled pose: the loop is closed at qpos0.
    d = mujoco.MjData(m)
    mujoco.mj_fwdPosition(m, d)
    assert np.linalg.norm(d.efc_pos[: d.nefc]) < 1e-12


def test_knee_angle_follows_the_closed_form_over_a_crank_turn(knee_xml, limbkit_json):
    m = mujoco.MjModel.from_xml_string(knee_xml)
    m.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    d = mujoco.MjData(m)
    crank = m.joint("crank").qposadr[0]
    passive = [m.joint("coupler").qposadr[0], m.joint("rocker").qposadr[0]]
    start = d.qpos[crank]
    thetas = [start + math.radians(k) for k in range(361)]
    knees, gaps = [], []
    for t in thetas:
        d.qpos[crank] = t
        gaps.append(project(m, d, passive))
        knees.append(knee_of(m, d))
    assert max(gaps) < 1e-10, f"loop not closed: gap {max(gaps):.2e} m"
    doc = closed_form(limbkit_json, m, thetas)
    poses = doc["poses"]
    assert len(poses) == len(thetas) and all(p["assembled"] for p in poses), (
        "the designed linkage must turn fully (a crank-rocker)"
    )
    err = max(
        abs(math.degrees(wrap(k - p["knee_angle"]))) for k, p in zip(knees, poses)
    )
    assert err <= TOL_DEG, f"largest knee-angle difference {err:.2e} deg"
    # Not trivial: the knee swings through tens of degrees over the turn.
    assert math.degrees(max(knees) - min(knees)) > 30


def test_motor_driven_simulation_keeps_the_loop(knee_xml, limbkit_json):
    """The crank turned slowly by the model's motor (PD on the motor torque) with mj_step:
    MuJoCo's soft constraint keeps the gap small and the knee near the closed form."""
    m = mujoco.MjModel.from_xml_string(knee_xml)
    m.opt.gravity[:] = 0  # the check is kinematic; gravity only adds a steady load
    d = mujoco.MjData(m)
    crank_q = m.joint("crank").qposadr[0]
    crank_v = m.joint("crank").dofadr[0]
    n = m.actuator_gear[0, 0]
    start, speed = d.qpos[crank_q], 2 * math.pi / 4.0  # one turn in 4 s
    kp, kd = 20.0 / abs(n), 1.0 / abs(n)  # N·m at the motor per rad / rad/s at the crank
    samples = []
    steps = int(4.0 / m.opt.timestep)
    for k in range(steps):
        t = d.time
        err = start + speed * t - d.qpos[crank_q]
        d.ctrl[0] = np.clip(
            np.sign(n) * (kp * err + kd * (speed - d.qvel[crank_v])),
            *m.actuator_ctrlrange[0],
        )
        mujoco.mj_step(m, d)
        if k % 50 == 0:
            samples.append((float(d.qpos[crank_q]), knee_of(m, d), float(np.linalg.norm(d.efc_pos[: d.nefc]))))
    assert samples[-1][0] - start > math.radians(300), "the motor turned the crank"
    gap = max(g for _, _, g in samples)
    assert gap < 1e-5, f"loop gap {gap:.2e} m"  # MuJoCo's soft constraint, the export's solref
    doc = closed_form(limbkit_json, m, [t for t, _, _ in samples])
    err = max(
        abs(math.degrees(wrap(k - p["knee_angle"]))) for (_, k, _), p in zip(samples, doc["poses"])
    )
    assert err < TOL_DEG, f"simulated knee differs from the closed form by {err:.3f} deg"
