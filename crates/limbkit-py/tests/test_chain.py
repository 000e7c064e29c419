"""Chain API: constructors, shapes, dtypes, errors, batch forms, IK branches, compliance."""

import numpy as np
import pytest

import limbkit
from limbkit.chain import Chain


@pytest.fixture(scope="module")
def leg():
    return Chain.builtin("prosthesis3")


Q = np.array([0.3, -0.1, 0.1])
QD = np.array([1.0, -0.5, 0.25])
QDD = np.array([2.0, 1.0, -1.0])


def test_builtins_and_properties(leg):
    assert leg.dof == 3 and leg.name
    assert len(leg.joint_names) == 3
    assert leg.gravity_vector == [9.80665, 0.0, 0.0]
    assert leg.total_mass > 0
    puma = Chain.builtin("puma560")
    assert puma.dof == 6
    assert "puma" in repr(puma).lower()


def test_unknown_builtin_is_input_error():
    with pytest.raises(limbkit.InputError, match="puma560") as e:
        Chain.builtin("nope")
    assert isinstance(e.value, ValueError)


def test_urdf_round_trip_from_text_and_path(leg, tmp_path):
    urdf = leg.to_urdf()
    assert urdf.lstrip().startswith("<?xml")
    back = Chain.from_urdf(urdf, gravity=leg.gravity_vector)
    p = tmp_path / "leg.urdf"
    p.write_text(urdf)
    from_path = Chain.from_urdf(p, gravity=leg.gravity_vector)
    for c in (back, from_path):
        np.testing.assert_allclose(c.rnea(Q, QD, QDD), leg.rnea(Q, QD, QDD), rtol=0, atol=1e-12)
    # without gravity a URDF gets g0 along -z
    assert Chain.from_urdf(urdf).gravity_vector == [0.0, 0.0, -9.80665]


def test_from_toml_text_and_path(tmp_path, root):
    text = (root / "crates/limbkit/models/prosthesis3.toml").read_text()
    a = Chain.from_toml(text)
    p = tmp_path / "m.toml"
    p.write_text(text)
    b = Chain.from_toml(str(p))
    assert np.array_equal(a.rnea(Q, QD, QDD), Chain.builtin("prosthesis3").rnea(Q, QD, QDD))
    assert np.array_equal(a.mass_matrix(Q), b.mass_matrix(Q))
    with pytest.raises(limbkit.InputError):
        Chain.from_toml("[chain]\nname = 3\n")
    with pytest.raises(limbkit.InputError):
        Chain.from_urdf("<robot name='x'><link name='a'/>")


def test_shapes_and_dtypes(leg):
    assert leg.fk(Q).shape == (4, 4)
    assert leg.fk(Q, all_frames=True).shape == (4, 4, 4)
    assert leg.jacobian(Q).shape == (6, 3)
    for v in (leg.rnea(Q, QD, QDD), leg.gravity(Q), leg.coriolis(Q, QD), leg.forward_dynamics(Q, QD, QDD)):
        assert v.shape == (3,) and v.dtype == np.float64
    assert leg.mass_matrix(Q).shape == (3, 3)
    assert leg.compliance(Q, [1e5] * 3).shape == (3, 3)
    assert leg.compliance(Q, [1e5] * 3, full=True).shape == (6, 6)
    assert leg.deflection(Q, [1e5] * 3, [1.0, 2.0, 3.0]).shape == (3,)
    # lists and integer arrays are accepted
    assert np.array_equal(leg.rnea(list(Q), list(QD), list(QDD)), leg.rnea(Q, QD, QDD))
    assert np.array_equal(leg.gravity(np.array([0, 0, 0])), leg.gravity(np.zeros(3)))


def test_non_contiguous_input(leg):
    big = np.zeros((3, 2))
    big[:, 0] = Q
    assert np.array_equal(leg.gravity(big[:, 0]), leg.gravity(Q))


def test_errors_are_input_errors(leg):
    with pytest.raises(limbkit.InputError, match="q: expected 3"):
        leg.rnea([0.0, 0.0], QD, QDD)
    with pytest.raises(limbkit.InputError, match=r"qd\[1\]"):
        leg.rnea(Q, [0.0, np.nan, 0.0], QDD)
    with pytest.raises(limbkit.InputError, match=r"shape \(N, 3\)"):
        leg.rnea_batch(np.zeros((4, 2)), np.zeros((4, 2)), np.zeros((4, 2)))
    with pytest.raises(limbkit.InputError, match="expected 4 states"):
        leg.rnea_batch(np.zeros((4, 3)), np.zeros((5, 3)), np.zeros((4, 3)))
    with pytest.raises(limbkit.InputError, match="stiffness"):
        leg.compliance(Q, [1e5, -1.0, 1e5])
    with pytest.raises(ValueError):  # numpy's own conversion error
        leg.rnea("abc", QD, QDD)


def test_batches_equal_single_calls(leg):
    rng = np.random.default_rng(3)
    n = 257
    q, qd, qdd = (rng.uniform(-2, 2, (n, 3)) for _ in range(3))
    assert leg.rnea_batch(q, qd, qdd).shape == (n, 3)
    k = 100
    assert np.array_equal(leg.fk_batch(q)[k], leg.fk(q[k]))
    assert np.array_equal(leg.jacobian_batch(q)[k], leg.jacobian(q[k]))
    assert np.array_equal(leg.coriolis_batch(q, qd)[k], leg.coriolis(q[k], qd[k]))
    assert np.array_equal(leg.forward_dynamics_batch(q, qd, qdd)[k], leg.forward_dynamics(q[k], qd[k], qdd[k]))
    assert np.array_equal(leg.gravity_batch(q)[k], leg.gravity(q[k]))
    assert leg.rnea_batch(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3))).shape == (0, 3)


def test_dynamics_identity(leg):
    # tau = M qdd + C qd + G: RNEA against CRBA + the bias terms
    lhs = leg.rnea(Q, QD, QDD)
    rhs = leg.mass_matrix(Q) @ QDD + leg.coriolis(Q, QD) + leg.gravity(Q)
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12)
    # forward dynamics inverts RNEA
    np.testing.assert_allclose(leg.forward_dynamics(Q, QD, lhs), QDD, rtol=0, atol=1e-9)


def test_compliance_is_j_k_inv_jt(leg):
    k = np.array([107875.0, 90000.0, 50000.0])
    j = leg.jacobian(Q)
    np.testing.assert_allclose(leg.compliance(Q, k, full=True), j @ np.diag(1 / k) @ j.T, rtol=1e-12, atol=0)
    f = np.array([117.68, 117.68, 1176.8])
    np.testing.assert_allclose(leg.deflection(Q, k, f), leg.compliance(Q, k) @ f, rtol=1e-12, atol=1e-18)


def test_ik_every_branch_reaches_the_target(leg):
    target = leg.fk(Q)[:3, 3]
    sols = leg.ik(target)
    assert len(sols) >= 2
    for s in sols:
        assert isinstance(s["branch"], str) and s["q"].shape == (3,)
        np.testing.assert_allclose(leg.fk(s["q"])[:3, 3], target, rtol=0, atol=1e-9)
    assert any(np.allclose(s["q"], Q, atol=1e-9) for s in sols)
    (num,) = leg.ik(target, method="numeric", q0=Q + 0.05)
    assert num["branch"] == "numeric"
    np.testing.assert_allclose(leg.fk(num["q"])[:3, 3], target, atol=1e-6)
    with pytest.raises(limbkit.InputError):
        leg.ik([10.0, 0.0, 0.0])
    with pytest.raises(limbkit.InputError, match="method"):
        leg.ik(target, method="magic")


def test_ik_matches_cli(leg, cli):
    target = leg.fk(Q)[:3, 3]
    doc = cli("chain", "ik", "--target", ",".join(repr(float(v)) for v in target), "--format", "json")
    ours = leg.ik(target)
    assert [s["branch"] for s in doc["ik_solutions"]] == [s["branch"] for s in ours]
    for a, b in zip(doc["ik_solutions"], ours):
        assert a["q"] == b["q"].tolist()


def test_dynamics_match_cli(leg, cli):
    doc = cli("chain", "dynamics", "--q", "0.3,-0.1,0.1", "--qd", "1,-0.5,0.25", "--qdd", "2,1,-1", "--format", "json")
    s = doc  # one state: its fields at the top level
    assert s["tau"] == leg.rnea(Q, QD, QDD).tolist()
    assert s["G"] == leg.gravity(Q).tolist()
    assert s["Cqd"] == leg.coriolis(Q, QD).tolist()
    assert s["M"] == leg.mass_matrix(Q).tolist()

