"""Chain.rnea, mass_matrix and gravity against Pinocchio (the `pin` package) on the URDF limbkit
exports of prosthesis3 and Puma 560, for 50 seeded random states each, within 1e-9 (absolute,
N m and kg m²: both compute the same rigid-body model in double precision, so their results
differ by round-off only, about 1e-14 here)."""

import numpy as np
import pinocchio as pin
import pytest

from limbkit.chain import Chain

TOL = 1e-9
STATES = 50


def pin_model(chain: Chain):
    model = pin.buildModelFromXML(chain.to_urdf())
    # URDF carries no gravity: give Pinocchio the chain's own (prosthesis3: +x0, Puma: -z).
    model.gravity.linear = np.array(chain.gravity_vector)
    return model


def pin_q(model, q):
    """Pinocchio's configuration for joint angles q: a continuous joint (no limits in the
    URDF) is stored as (cos q, sin q)."""
    out = []
    for joint, qi in zip(list(model.joints)[1:], q):
        if joint.nq == 2:
            out += [np.cos(qi), np.sin(qi)]
        else:
            out.append(qi)
    return np.array(out)


@pytest.fixture(params=["prosthesis3", "puma560"])
def case(request):
    chain = Chain.builtin(request.param)
    model = pin_model(chain)
    assert model.nv == chain.dof
    return chain, model, model.createData()


def states(dof, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (STATES, dof))
    qd = rng.uniform(-2.0, 2.0, (STATES, dof))
    qdd = rng.uniform(-5.0, 5.0, (STATES, dof))
    return q, qd, qdd


def test_rnea_matches_pinocchio(case):
    chain, model, data = case
    q, qd, qdd = states(chain.dof, 15)
    for k in range(STATES):
        ours = chain.rnea(q[k], qd[k], qdd[k])
        theirs = pin.rnea(model, data, pin_q(model, q[k]), qd[k], qdd[k])
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=TOL)
    # the batch form is the same computation, state by state
    batch = chain.rnea_batch(q, qd, qdd)
    single = np.array([chain.rnea(q[k], qd[k], qdd[k]) for k in range(STATES)])
    assert np.array_equal(batch, single)


def test_mass_matrix_matches_pinocchio(case):
    chain, model, data = case
    q, _, _ = states(chain.dof, 16)
    for k in range(STATES):
        m = pin.crba(model, data, pin_q(model, q[k]))
        m = np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle
        np.testing.assert_allclose(chain.mass_matrix(q[k]), m, rtol=0, atol=TOL)
    batch = chain.mass_matrix_batch(q)
    assert batch.shape == (STATES, chain.dof, chain.dof)
    assert np.array_equal(batch[7], chain.mass_matrix(q[7]))


def test_gravity_matches_pinocchio(case):
    chain, model, data = case
    q, _, _ = states(chain.dof, 17)
    for k in range(STATES):
        g = pin.computeGeneralizedGravity(model, data, pin_q(model, q[k]))
        np.testing.assert_allclose(chain.gravity(q[k]), g, rtol=0, atol=TOL)
    assert np.array_equal(chain.gravity_batch(q)[3], chain.gravity(q[3]))


def test_gravity_is_not_trivially_zero(case):
    # the comparison above would pass for two zero vectors: make sure gravity acts
    chain, model, data = case
    q, _, _ = states(chain.dof, 18)
    assert np.abs(chain.gravity(q[0])).max() > 0.1


def test_fk_and_jacobian_match_pinocchio(case):
    chain, model, data = case
    q, _, _ = states(chain.dof, 19)
    fid = model.getFrameId("end")
    for k in range(10):
        pq = pin_q(model, q[k])
        pin.framesForwardKinematics(model, data, pq)
        np.testing.assert_allclose(chain.fk(q[k]), data.oMf[fid].homogeneous, rtol=0, atol=1e-12)
        pin.computeJointJacobians(model, data, pq)
        j = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(chain.jacobian(q[k]), j, rtol=0, atol=1e-12)


def test_coriolis_and_forward_dynamics_match_pinocchio(case):
    chain, model, data = case
    q, qd, qdd = states(chain.dof, 20)
    for k in range(STATES):
        pq = pin_q(model, q[k])
        nle = pin.nonLinearEffects(model, data, pq, qd[k])
        g = pin.computeGeneralizedGravity(model, data, pq)
        np.testing.assert_allclose(chain.coriolis(q[k], qd[k]), nle - g, rtol=0, atol=TOL)
        tau = qdd[k] * 3.0
        qdd_pin = pin.aba(model, data, pq, qd[k], tau)
        # q̈ solves M q̈ = τ − b: the Puma's light wrist (q̈ up to ~1e5 rad/s² here) makes M
        # ill-conditioned, so round-off grows with |q̈|: compare relatively (1e-9 of the
        # largest component).
        ours = chain.forward_dynamics(q[k], qd[k], tau)
        np.testing.assert_allclose(ours, qdd_pin, rtol=0, atol=1e-9 * np.abs(qdd_pin).max())
