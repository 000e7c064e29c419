"""limbkit.optimize.pso on Python objectives: known minima, determinism, the vectorised form
giving the per-point result bit for bit, constraints, errors."""

import numpy as np
import pytest

import limbkit
from limbkit.optimize import pso


def sphere(x):
    return float(np.sum((x - 1.5) ** 2))


def test_sphere_minimum_and_result_fields():
    r = pso(sphere, [(-5, 5)] * 3, seed=7)
    assert r.status in ("max_generations", "stalled")
    np.testing.assert_allclose(r.best, [1.5] * 3, atol=1e-4)
    assert r.best_value < 1e-8 and r.feasible
    assert r.best.shape == (3,) and r.best.dtype == np.float64
    h = r.history
    assert h["best"].shape == (r.generations + 1,)
    assert np.all(np.diff(h["best"]) <= 0)  # the global best never gets worse
    assert r.evaluations == 40 * (r.generations + 1)


def test_same_seed_same_result_and_vectorised_equal():
    a = pso(sphere, [(-5, 5)] * 2, seed=3, generations=30)
    b = pso(sphere, [(-5, 5)] * 2, seed=3, generations=30)
    v = pso(lambda X: np.sum((X - 1.5) ** 2, axis=1), [(-5, 5)] * 2, seed=3, generations=30, vectorized=True)
    assert np.array_equal(a.best, b.best) and a.best_value == b.best_value
    assert np.array_equal(a.best, v.best) and a.best_value == v.best_value
    assert np.array_equal(a.history["best"], v.history["best"])
    c = pso(sphere, [(-5, 5)] * 2, seed=4, generations=30)
    assert not np.array_equal(a.history["mean"], c.history["mean"])


def test_constraints():
    # min x0^2 + x1^2 subject to x0 + x1 >= 1: optimum (0.5, 0.5), value 0.5
    r = pso(lambda x: (float(x @ x), [1.0 - x[0] - x[1]]), [(-2, 2)] * 2, seed=1, constraints=1)
    assert r.feasible and r.constraints.shape == (1,)
    # the objective is flat along the constraint near the optimum: check the value (to 1e-5,
    # i.e. x within ~3e-3 of (0.5, 0.5)) and that the point is on the constraint's side
    assert r.best_value == pytest.approx(0.5, abs=1e-5)
    np.testing.assert_allclose(r.best, [0.5, 0.5], atol=5e-3)
    vec = pso(
        lambda X: (np.sum(X * X, axis=1), (1.0 - X[:, 0] - X[:, 1])[:, None]),
        [(-2, 2)] * 2, seed=1, constraints=1, vectorized=True,
    )
    assert np.array_equal(vec.best, r.best)


def test_objective_errors_propagate():
    def bad(x):
        raise ZeroDivisionError("boom")

    with pytest.raises(ZeroDivisionError, match="boom"):
        pso(bad, [(0, 1)], seed=0)
    with pytest.raises(limbkit.InputError, match="particles"):
        pso(lambda X: np.zeros(3), [(0, 1)], seed=0, vectorized=True)


def test_bad_settings_are_input_errors():
    with pytest.raises(limbkit.InputError):
        pso(sphere, [(1, 0)], seed=0)
    with pytest.raises(limbkit.InputError, match="preset"):
        pso(sphere, [(0, 1)], seed=0, preset="nope")
    with pytest.raises(limbkit.InputError):
        pso(sphere, [(0, 1)], seed=0, particles=0)
