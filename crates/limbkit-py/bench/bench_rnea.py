#!/usr/bin/env python3
"""limbkit vs Pinocchio from Python, side by side in one run (issue 15's speed targets).

1. One call: `Chain.rnea(q, qd, qdd)` vs `pin.rnea(model, data, q, qd, qdd)` (timeit, best of
   R repeats of K calls, numpy float64 arrays of the model's size as inputs).
2. Many states: `Chain.rnea_batch` on N states (one call, GIL released, rayon) vs a Python
   loop of N `pin.rnea` calls.

Targets: (1) limbkit no slower than Pinocchio; (2) the batch at least 20x faster than the loop.
Both models are limbkit's own exports (`Chain.to_urdf()`) so the two compute the same thing.

    target/venv/bin/python crates/limbkit-py/bench/bench_rnea.py [--states 100000] [--model puma560]

Past figures (2026-12-18, the 2-core shared dev machine under load average 7-9, release wheel,
CPython 3.11, numpy 2.4.6, pin 4.1.0; best of 7):

| model | Chain.rnea | pin.rnea | pin/limbkit | rnea_batch 1e5 | pin loop 1e5 | speed-up |
|---|---|---|---|---|---|---|
| prosthesis3 | 1.15 us | 1.81 us | 1.57 | 47.6 ms | 261 ms | 5.5x |
| puma560 | 1.65 us | 2.82 us | 1.71 | 97.3 ms | 364 ms | 3.7x |
| prosthesis3, RAYON_NUM_THREADS=1 | 1.33 us | 1.38 us | 1.04 | 51.5 ms | 258 ms | 5.0x |

The batch runs at ~0.5 us per state here, the library's own RNEA cost under this load
(criterion, quiet machine: 155 ns for prosthesis3, benches/chain.rs); the two cores were busy
with other builds, so rayon added little. The 20x target needs about 8 cores at this per-state
cost, or a faster RNEA kernel.
"""

import argparse
import os
import timeit

import numpy as np
import pinocchio as pin

from limbkit.chain import Chain


def best_per_call(stmt, number, repeat):
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=100_000)
    ap.add_argument("--model", default="prosthesis3", choices=["prosthesis3", "puma560"])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()

    chain = Chain.builtin(args.model)
    model = pin.buildModelFromXML(chain.to_urdf())
    model.gravity.linear = np.array(chain.gravity_vector)
    data = model.createData()
    n = chain.dof
    if model.nq != model.nv:
        raise SystemExit("this model has continuous joints (nq != nv); pick another")

    rng = np.random.default_rng(0)
    q, qd, qdd = (rng.uniform(-1, 1, n) for _ in range(3))
    assert np.allclose(chain.rnea(q, qd, qdd), pin.rnea(model, data, q, qd, qdd), atol=1e-9)

    k = 20_000
    t_lk = best_per_call(lambda: chain.rnea(q, qd, qdd), k, args.repeat)
    t_pin = best_per_call(lambda: pin.rnea(model, data, q, qd, qdd), k, args.repeat)

    N = args.states
    Q, QD, QDD = (rng.uniform(-1, 1, (N, n)) for _ in range(3))

    def loop():
        for i in range(N):
            pin.rnea(model, data, Q[i], QD[i], QDD[i])

    t_batch = best_per_call(lambda: chain.rnea_batch(Q, QD, QDD), 1, args.repeat)
    t_loop = best_per_call(loop, 1, max(2, args.repeat // 3))

    print(f"model {args.model} (dof {n}), limbkit {__import__('limbkit').__version__}, pin {pin.__version__}, "
          f"{os.cpu_count()} CPUs (rayon threads: RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', 'all')})")
    print(f"single call   limbkit Chain.rnea  {t_lk * 1e6:8.3f} us   pin.rnea {t_pin * 1e6:8.3f} us   "
          f"ratio pin/limbkit {t_pin / t_lk:5.2f}  (target >= 1)")
    print(f"{N} states  limbkit rnea_batch {t_batch * 1e3:8.2f} ms   pin loop {t_loop * 1e3:8.2f} ms   "
          f"speed-up {t_loop / t_batch:6.1f}x  (target >= 20x)")


if __name__ == "__main__":
    main()
