"""`limbkit chain export-mjcf` checked by MuJoCo itself.

MuJoCo's inverse dynamics (`mj_inverse`: qfrc_inverse = M(q) q̈ + c(q, q̇) − passive −
constraint forces) must give the same joint efforts as limbkit's RNEA (`limbkit chain dynamics
--states FILE --format json`) within 1e-6 N·m (N for a prismatic joint) on 20 random states,
seed 18, of prosthesis3, the Puma 560 and a user's URDF (data/user_arm.urdf).

The Puma 560: Corke's link 3 tensor (0.066, 0.086, 0.0125 kg m^2) breaks the triangle
inequality A + B >= C of every rigid body, so MuJoCo refuses it and `export-mjcf
--model builtin:puma560` exits 2 naming joint3's inertia (tested here). The torque comparison
uses data/puma560_physical.toml, the built-in with that Izz raised to 0.021 kg m^2, for both
limbkit and MuJoCo. Its link 1 (no mass, 0.35 kg m^2 about the axis only) is exported with its
off-axis moments raised, which changes no joint torque (the first body turns about z only).

What keeps the comparison exact:
* the models are exported without --motor, so every joint has damping 0, frictionloss 0 and
  armature 0 (no built-in model has a rotor) — MuJoCo's passive forces are zero;
* constraints (joint limits, contacts, the equality constraints) are disabled, so
  qfrc_constraint is zero; geoms collide with nothing anyway (contype 0);
* the integrator and time step do not enter mj_inverse when damping is 0;
* massless moving links (Puma 560's link 1 has inertia but no mass, the user's wrist has
  neither) are padded by 1e-9 kg / 1e-9 kg m^2 because MuJoCo refuses them: at most
  1e-9 × (|g| + |a|) × r + 1e-9 × |q̈| ≈ 1e-7 N·m here, below the tolerance.
"""

import csv

import mujoco
import numpy as np
import pytest

from conftest import DATA

TOL = 1e-6  # N·m (N): the bound; padding contributes < 1e-7
N_STATES = 20
SEED = 18

MODELS = {
    "prosthesis3": "builtin:prosthesis3",
    "puma560": str(DATA / "puma560_physical.toml"),
    "user_arm": str(DATA / "user_arm.urdf"),
}


def load(xml: str) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(xml)


def random_states(m: mujoco.MjModel, rng: np.random.Generator):
    """20 states: q uniform inside each joint's range (±π if unlimited), q̇ in ±2, q̈ in ±5."""
    lo = np.where(m.jnt_limited, m.jnt_range[:, 0], -np.pi)
    hi = np.where(m.jnt_limited, m.jnt_range[:, 1], np.pi)
    for _ in range(N_STATES):
        yield (
            rng.uniform(lo, hi),
            rng.uniform(-2.0, 2.0, m.nv),
            rng.uniform(-5.0, 5.0, m.nv),
        )


def write_states(path, states, n):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([f"{p}{k}" for p in ("q", "qd", "qdd") for k in range(1, n + 1)])
        for q, qd, qdd in states:
            w.writerow([repr(float(v)) for v in (*q, *qd, *qdd)])


def mujoco_inverse(m, q, qd, qdd):
    d = mujoco.MjData(m)
    d.qpos[:] = q
    d.qvel[:] = qd
    d.qacc[:] = qdd
    mujoco.mj_inverse(m, d)
    return d.qfrc_inverse.copy()


@pytest.mark.parametrize("name", MODELS)
def test_mj_inverse_equals_rnea(name, limbkit, limbkit_json, tmp_path):
    model = MODELS[name]
    m = load(limbkit("chain", "export-mjcf", "--model", model))
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    assert m.nq == m.nv == m.njnt == m.nu
    assert not np.any(m.dof_damping) and not np.any(m.dof_armature)
    assert not np.any(m.dof_frictionloss)
    states = list(random_states(m, np.random.default_rng(SEED)))
    path = tmp_path / "states.csv"
    write_states(path, states, m.nv)
    doc = limbkit_json("chain", "dynamics", "--model", model, "--states", path)
    rnea = [np.array(s["tau"]) for s in doc["states"]]
    assert len(rnea) == N_STATES
    worst = 0.0
    for (q, qd, qdd), tau in zip(states, rnea):
        mj = mujoco_inverse(m, q, qd, qdd)
        worst = max(worst, float(np.max(np.abs(mj - tau))))
        # Not trivially zero: gravity and inertia load every state.
        assert np.max(np.abs(tau)) > 1e-3
    assert worst <= TOL, f"{name}: largest |mj_inverse - RNEA| = {worst:.3e}"


@pytest.mark.parametrize("name", MODELS)
def test_frames_match_forward_kinematics(name, limbkit, limbkit_json):
    """The site `end` sits where limbkit's forward kinematics puts the end frame."""
    model = MODELS[name]
    m = load(limbkit("chain", "export-mjcf", "--model", model))
    rng = np.random.default_rng(SEED + 1)
    for q, _, _ in list(random_states(m, rng))[:5]:
        d = mujoco.MjData(m)
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        fk = limbkit_json(
            "chain", "fk", "--model", model, "--q", ",".join(repr(float(v)) for v in q)
        )
        t = np.array(fk["T_end"])
        site = m.site("end").id
        assert np.allclose(d.site_xpos[site], t[:3, 3], atol=1e-12)
        assert np.allclose(d.site_xmat[site].reshape(3, 3), t[:3, :3], atol=1e-12)


def test_motor_terms_from_the_datasheet(limbkit, limbkit_json, tmp_path):
    """With --motor and --ratio: gear N, armature Jm N², damping Kt Ke N² / R and force range
    ±τ_max from the motor file (`limbkit motor show --format json`), and MuJoCo's inverse
    dynamics then adds exactly armature·q̈ + damping·q̇ to RNEA."""
    motor, ratio = "maxon_ec4pole30_305014", 120.0
    xml = limbkit(
        "chain", "export-mjcf", "--model", "builtin:prosthesis3",
        "--motor", motor, "--ratio", ratio,
    )
    m = load(xml)
    sheet = limbkit_json("motor", "show", motor)
    values = {v["field"]: v["si"] for v in sheet["motor"]["values"]}
    jm = values["rotor_inertia"]
    kt = values["torque_constant"]
    ke = 1.0 / values["speed_constant"]
    r = values["terminal_resistance"]
    assert np.allclose(m.actuator_gear[:, 0], ratio, rtol=0, atol=0)
    assert np.allclose(m.dof_armature, jm * ratio**2, rtol=1e-15)
    assert np.allclose(m.dof_damping, kt * ke * ratio**2 / r, rtol=1e-15)
    assert np.all(m.actuator_forcerange[:, 1] > 0)
    assert np.allclose(m.actuator_forcerange[:, 0], -m.actuator_forcerange[:, 1])
    m.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    # Explicit integrator: MuJoCo's Euler integrates damping implicitly and mj_inverse follows.
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    states = list(random_states(m, np.random.default_rng(SEED + 2)))
    path = tmp_path / "states.csv"
    write_states(path, states, m.nv)
    doc = limbkit_json("chain", "dynamics", "--model", "builtin:prosthesis3", "--states", path)
    for (q, qd, qdd), s in zip(states, doc["states"]):
        expected = np.array(s["tau"]) + jm * ratio**2 * qdd + kt * ke * ratio**2 / r * qd
        assert np.max(np.abs(mujoco_inverse(m, q, qd, qdd) - expected)) <= TOL


def test_unphysical_builtin_puma_is_refused_naming_the_link(limbkit):
    err = limbkit("chain", "export-mjcf", "--model", "builtin:puma560", expect=2)
    assert "joint3" in err and "inertia" in err and "triangle" in err
