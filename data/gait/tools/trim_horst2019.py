#!/usr/bin/env python3
"""Trims the Horst et al. 2019 subject-S01 OpenSim files to what limbkit needs (run once; the
outputs are committed). Python standard library only. Run from the repository root:

    python3 data/gait/tools/trim_horst2019.py /path/to/shared/data/gait/horst2019_s01_opensim

For each trial S01_00NN (NN = 02..19) it writes into data/gait/horst2019_s01/trials/:
  S01_00NN_IK.mot          columns time, knee_angle_r of S01_00NN_IK.mot
  S01_00NN_ID.sto          columns time, knee_angle_r_moment of S01_00NN_ID.sto
  S01_00NN_Gait_forces.sto columns time, ground_force_1_v_2 of S01_00NN_Gait_forces.sto
                           (plate 1 = the right foot's, axis 2 = y = vertical, up positive),
                           rows with time <= 0.300 s only
Every kept cell is copied byte for byte; the header lines are kept, with nColumns= set to the
number of columns kept. No value is computed, rounded or resampled.
"""
import os
import sys

SRC = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/gait/horst2019_s01_opensim"
OUT = "data/gait/horst2019_s01/trials"
FORCE_END_S = 0.300

KEEP = {
    "IK.mot": ["time", "knee_angle_r"],
    "ID.sto": ["time", "knee_angle_r_moment"],
    "Gait_forces.sto": ["time", "ground_force_1_v_2"],
}


def trim(path, keep, t_end=None):
    lines = open(path).read().split("\n")
    end = next(i for i, l in enumerate(lines) if l.strip() == "endheader")
    labels = lines[end + 1].split("\t")
    idx = [labels.index(k) for k in keep]
    out = []
    for l in lines[: end + 1]:
        out.append("nColumns=%d" % len(keep) if l.startswith("nColumns=") else l)
    out.append("\t".join(labels[i] for i in idx))
    for l in lines[end + 2 :]:
        if not l.strip():
            continue
        cells = l.split("\t")
        if t_end is not None and float(cells[0]) > t_end + 1e-9:
            break
        out.append("\t".join(cells[i] for i in idx))
    return "\n".join(out) + "\n"


def main():
    os.makedirs(OUT, exist_ok=True)
    for n in range(2, 20):
        trial = "S01_%04d" % n
        for suffix, keep in KEEP.items():
            name = "%s_%s" % (trial, suffix)
            t_end = FORCE_END_S if suffix == "Gait_forces.sto" else None
            text = trim(os.path.join(SRC, "trials", name), keep, t_end)
            with open(os.path.join(OUT, name), "w") as f:
                f.write(text)


if __name__ == "__main__":
    main()
