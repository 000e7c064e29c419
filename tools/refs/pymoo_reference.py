#!/usr/bin/env python3
"""Reference values for limbkit's NSGA-II tests, computed by pymoo (an independent implementation).

For ZDT1, ZDT2, ZDT3 (30 variables) and DTLZ2 (12 variables, 3 objectives), pymoo's NSGA2 with its
defaults (population 100, SBX p = 0.9 eta = 15, polynomial mutation eta = 20, p = 1/n) runs
n_gen = 251 (pymoo counts the initial population as generation 1, so this is limbkit's
"--generations 250": 25,100 evaluations) for seeds 1..5. Printed as JSON on stdout:

  problems.<name>.reference_point        the hypervolume reference (1.1 per objective)
  problems.<name>.hv_true_front          pymoo's HV of its own analytic front (pareto_front())
  problems.<name>.hv_runs / hv_median    pymoo's HV of each seed's final front, and the median
  problems.<name>.igd_runs / igd_median  pymoo's IGD of each final front against pareto_front()
  problems.<name>.check_front / check_hv seed 1's final front and pymoo's HV of it (to test the
                                         hypervolume code on identical points)

With --time it instead prints the wall time of the ZDT1 100 x 250 run (median of 7, seconds).

Usage: python3 tools/refs/pymoo_reference.py > crates/limbkit/tests/refs/pymoo_nsga2.json
       python3 tools/refs/pymoo_reference.py --time
"""

import json
import statistics
import sys
import time

import numpy as np
import pymoo
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.indicators.hv import HV
from pymoo.indicators.igd import IGD
from pymoo.optimize import minimize
from pymoo.problems import get_problem

PROBLEMS = {
    "zdt1": lambda: get_problem("zdt1", n_var=30),
    "zdt2": lambda: get_problem("zdt2", n_var=30),
    "zdt3": lambda: get_problem("zdt3", n_var=30),
    "dtlz2": lambda: get_problem("dtlz2", n_var=12, n_obj=3),
}
SEEDS = [1, 2, 3, 4, 5]
N_GEN = 251


def run(problem, seed):
    return minimize(problem, NSGA2(pop_size=100), ("n_gen", N_GEN), seed=seed, verbose=False)


def timing():
    problem = PROBLEMS["zdt1"]()
    times = []
    for seed in range(7):
        t0 = time.perf_counter()
        run(problem, seed)
        times.append(time.perf_counter() - t0)
    print(json.dumps({"pymoo": pymoo.__version__, "zdt1_100x250_median_s": statistics.median(times),
                      "runs_s": times}, indent=1))


def main():
    if "--time" in sys.argv:
        timing()
        return
    out = {"generator": "tools/refs/pymoo_reference.py", "pymoo": pymoo.__version__,
           "numpy": np.__version__, "population": 100, "pymoo_n_gen": N_GEN,
           "limbkit_generations": N_GEN - 1, "seeds": SEEDS, "problems": {}}
    for name, make in PROBLEMS.items():
        problem = make()
        ref = np.full(problem.n_obj, 1.1)
        hv = HV(ref_point=ref)
        pf = problem.pareto_front() if name != "dtlz2" else problem.pareto_front(
            ref_dirs=__import__("pymoo.util.ref_dirs", fromlist=["get_reference_directions"])
            .get_reference_directions("das-dennis", 3, n_partitions=40))
        igd = IGD(pf)
        hvs, igds, check = [], [], None
        for seed in SEEDS:
            res = run(problem, seed)
            hvs.append(float(hv(res.F)))
            igds.append(float(igd(res.F)))
            if check is None:
                check = res.F
        out["problems"][name] = {
            "reference_point": ref.tolist(),
            "hv_true_front": float(hv(pf)),
            "hv_runs": hvs,
            "hv_median": statistics.median(hvs),
            "igd_runs": igds,
            "igd_median": statistics.median(igds),
            "check_front": check.tolist(),
            "check_hv": float(hv(check)),
        }
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
