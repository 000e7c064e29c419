#!/usr/bin/env python3
"""limbkit from Python in four steps (the package README's tutorial, runnable):

1. load a leg from a URDF file,
2. compute joint torques along a trajectory (one call for every sample),
3. run seed 000's knee study on a gait recording (an OpenSim trial shipped in data/gait/),
4. plot the torques and the knee's crank schedule with matplotlib, if it is installed.

    python crates/limbkit-py/examples/tutorial.py [--out DIR]
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np

import limbkit
from limbkit.chain import Chain

ROOT = Path(__file__).resolve().parents[3]
TRIAL = ROOT / "data/gait/horst2019_s01/trials/S01_0002"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, default=Path(tempfile.mkdtemp(prefix="limbkit-tutorial-")))
    out = ap.parse_args().out
    out.mkdir(parents=True, exist_ok=True)

    # 1. A URDF model: here the built-in prosthesis exported to a file, as any URDF would be.
    urdf = out / "prosthesis3.urdf"
    urdf.write_text(Chain.builtin("prosthesis3").to_urdf())
    leg = Chain.from_urdf(urdf, gravity=[9.80665, 0.0, 0.0])  # URDF has no gravity: say it
    print(f"loaded {leg.name}: {leg.dof} joints {leg.joint_names}, {leg.total_mass:.3f} kg")

    # 2. Torques along a 1 s trajectory sampled at 1 kHz: q(t) = a sin(2 pi t) per joint.
    t = np.linspace(0.0, 1.0, 1001)
    a = np.array([0.3, -0.6, 0.2])  # rad
    w = 2 * np.pi
    q = np.sin(w * t)[:, None] * a
    qd = w * np.cos(w * t)[:, None] * a
    qdd = -(w**2) * np.sin(w * t)[:, None] * a
    tau = leg.rnea_batch(q, qd, qdd)  # (1001, 3) N m, one call, in parallel
    print(f"peak |torque| per joint: {np.abs(tau).max(axis=0).round(3)} N m")

    # 3. The knee study on a recording: start from the built-in study file, point its [gait]
    # table at the recording; the files it names are passed as bytes in `files` (limbkit reads
    # nothing else from disk).
    names = [f"S01_0002_{k}" for k in ("IK.mot", "ID.sto", "Gait_forces.sto")]
    study = limbkit.study.default_study("knee").replace(
        'builtin = "horst2019-s01"',
        f'file = "{names[0]}"\nmoment_file = "{names[1]}"\nforce_file = "{names[2]}"\n'
        'columns = ["knee=knee_angle_r", "knee_moment=knee_angle_r_moment"]\n'
        'subject_mass = "68.9 kg"\nheel_strike = "force:ground_force_1_v_2>20N+knee"',
        1,
    )
    files = {name: (TRIAL.parent / name).read_bytes() for name in names}
    knee = limbkit.study.run("knee", study=study, files=files)
    verdict = knee["drive"]["verdict"]  # the document of `limbkit knee study --format json`
    print("knee study verdict:", verdict["summary"])

    # 4. Plots, when matplotlib is there (never required).
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no plot")
        return
    fig, ax = plt.subplots()
    for j in range(leg.dof):
        ax.plot(t, tau[:, j], label=leg.joint_names[j])
    ax.set_xlabel("time (s)")
    ax.set_ylabel("joint torque (N m)")
    ax.legend()
    fig.savefig(out / "torques.png", dpi=120)
    print("wrote", out / "torques.png")


if __name__ == "__main__":
    main()
