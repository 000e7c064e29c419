"""Particle swarm optimisation (the library's PSO: seeded, deterministic, Deb's feasibility
rules for constraints g_k(x) <= 0) on a Python objective.

>>> from limbkit.optimize import pso
>>> r = pso(lambda x: float((x ** 2).sum()), [(-5, 5)] * 3, seed=1)
>>> r.status, r.best_value
"""

from dataclasses import dataclass
from typing import Any, Callable, Dict, Optional, Sequence, Tuple

import numpy as np

from ._limbkit import optimize as _optimize

__all__ = ["pso", "PsoResult"]


@dataclass(frozen=True)
class PsoResult:
    """The outcome of one PSO run.

    ``status``: why it stopped ("max_generations", "max_evaluations", "target_reached",
    "stalled", "time_limit", "cancelled", "no_feasible_point"). ``best``: the best design
    (array, in bounds order), ``best_value`` its objective (the objective's unit),
    ``feasible``/``violation``/``constraints`` its constraint standing. ``history``: arrays per
    generation (entry 0 the initial swarm): "best", "best_violation", "mean" (NaN when no
    position had a finite objective), "feasible_fraction", "evaluations".
    """

    status: str
    seed: int
    best: np.ndarray
    best_value: float
    feasible: bool
    violation: float
    constraints: np.ndarray
    generations: int
    evaluations: int
    objective_calls: int
    history: Dict[str, np.ndarray]


def pso(
    objective: Callable[[np.ndarray], Any],
    bounds: Sequence[Tuple[float, float]],
    *,
    seed: int,
    constraints: int = 0,
    vectorized: bool = False,
    preset: str = "clerc_kennedy",
    particles: Optional[int] = None,
    generations: Optional[int] = None,
    target: Optional[float] = None,
    max_evaluations: Optional[int] = None,
) -> PsoResult:
    """Minimise ``objective`` over the box ``bounds`` (one ``(lo, hi)`` per variable).

    ``objective(x)`` gets a float64 array of shape ``(dim,)`` and returns the objective (a
    float), or with ``constraints=m`` the pair ``(f, g)`` with ``m`` values g_k (feasible when
    every g_k <= 0). With ``vectorized=True`` it gets the whole swarm, shape
    ``(particles, dim)``, and returns ``particles`` objectives (and a ``(particles, m)`` array
    of g). ``preset``: "clerc_kennedy" (40 particles, 200 generations, the default),
    "ege_kucuk_2023" (seed 001's setting), "bratton_kennedy_2007", "shi_eberhart_1998";
    ``particles``/``generations`` override it. ``target``: stop when a feasible value reaches
    it. Same ``seed``, same result, bit for bit. An exception raised by ``objective`` stops the
    run and is re-raised.
    """
    lo = [float(b[0]) for b in bounds]
    hi = [float(b[1]) for b in bounds]
    d = _optimize.pso(
        objective,
        lo,
        hi,
        seed=seed,
        constraints=constraints,
        vectorized=vectorized,
        preset=preset,
        particles=particles,
        generations=generations,
        target=target,
        max_evaluations=max_evaluations,
    )
    return PsoResult(
        status=d["status"],
        seed=d["seed"],
        best=d["best_x"],
        best_value=d["best_value"],
        feasible=d["feasible"],
        violation=d["violation"],
        constraints=d["constraints"],
        generations=d["generations"],
        evaluations=d["evaluations"],
        objective_calls=d["objective_calls"],
        history=d["history"],
    )
