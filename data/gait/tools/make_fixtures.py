#!/usr/bin/env python3
"""Makes the derived gait fixtures that limbkit's tests read (run once; outputs are committed).

Needs numpy, scipy and ezc3d (PyPI). Run from the repository root:

    python3 data/gait/tools/make_fixtures.py /path/to/shared/data/gait

It writes, each from the source data named:
  data/gait/csu_hmc_treadmill_2d/refresults_leg2d_velocities_moments.csv
        refresults.mat (GaitAnalysisToolKit leg2d.m output), columns 4-9, read with scipy.io.loadmat
  data/gait/csu_hmc_treadmill_2d/rawdata.c3d
        rawdata.txt written as a C3D file with ezc3d (markers in mm, X forward, Y lateral = 0, Z up;
        FP2.ForY as one analog channel at the point rate; foot-strike/foot-off events)
  data/gait/fukuchi2018_gaitkit_example/right_angles.mot
        angles_sagittal.csv (right side) as an OpenSim .mot table (degrees, flexion positive)
  crates/limbkit/tests/data/gait/filtfilt_scipy.json
        scipy.signal.butter(2, Wn) + scipy.signal.filtfilt (default padding) on a fixed test signal
No value here is computed by limbkit.
"""
import json
import os
import sys

import numpy as np
import scipy
import scipy.io
import scipy.signal

SRC = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/gait"
OUT = "data/gait"


def velocities_moments():
    mat = scipy.io.loadmat(os.path.join(SRC, "csu_hmc_treadmill_2d", "refresults.mat"))
    r = mat["refresults"]
    raw = np.loadtxt(os.path.join(SRC, "csu_hmc_treadmill_2d", "rawdata.txt"), comments="%")
    t = raw[:, 0]
    # leg2d signs: hip flexion, knee flexion, ankle PLANTARflexion positive. limbkit (and the
    # angle CSVs) use ankle DORSIflexion positive, so the ankle velocity and moment are negated.
    sign = np.array([1.0, 1.0, -1.0])
    vel = np.degrees(r[:, 3:6]) * sign
    mom = r[:, 6:9] * sign
    path = os.path.join(OUT, "csu_hmc_treadmill_2d", "refresults_leg2d_velocities_moments.csv")
    with open(path, "w") as f:
        f.write("time_s,hip_velocity_deg_s,knee_velocity_deg_s,ankle_velocity_deg_s,"
                "hip_moment_n_m_per_kg,knee_moment_n_m_per_kg,ankle_moment_n_m_per_kg\n")
        for k in range(len(t)):
            f.write("%.2f,%.6f,%.6f,%.6f,%.7f,%.7f,%.7f\n" % ((t[k],) + tuple(vel[k]) + tuple(mom[k])))


def c3d():
    import ezc3d
    raw = np.loadtxt(os.path.join(SRC, "csu_hmc_treadmill_2d", "rawdata.txt"), comments="%")
    t = raw[:, 0]
    names = ["RSHO", "RGTRO", "RLEK", "RLM", "RHEE", "RMT5"]
    n = len(t)
    pts = np.zeros((4, len(names), n))
    for i in range(len(names)):
        x = raw[:, 1 + 2 * i] * 1000.0
        y = raw[:, 2 + 2 * i] * 1000.0
        pts[0, i] = x
        pts[1, i] = 0.0
        pts[2, i] = y
        pts[3, i] = 1.0
    # The marker dropout of rawdata.txt (NaN) stays NaN: ezc3d writes it as an invalid point.
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [100.0]
    c["parameters"]["POINT"]["LABELS"]["value"] = names
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c["data"]["points"] = pts
    c["parameters"]["ANALOG"]["RATE"]["value"] = [100.0]
    c["parameters"]["ANALOG"]["LABELS"]["value"] = ["FP2.ForY"]
    c["parameters"]["ANALOG"]["UNITS"]["value"] = ["N"]
    c["data"]["analogs"] = raw[:, 14].reshape(1, 1, n)
    # C3D event times count from the first frame (t = 0 s); rawdata.txt starts at 7.00 s.
    for ts in (7.21, 8.41, 9.60):
        c.add_event([0, ts - t[0]], context="Right", label="Foot Strike")
    for ts in (7.99, 9.18):
        c.add_event([0, ts - t[0]], context="Right", label="Foot Off")
    c.write(os.path.join(OUT, "csu_hmc_treadmill_2d", "rawdata.c3d"))


def mot():
    d = np.genfromtxt(os.path.join(SRC, "fukuchi2018_gaitkit_example", "angles_sagittal.csv"),
                      delimiter=",", names=True)
    cols = ["right_thigh_angle_deg", "right_knee_flexion_deg", "right_ankle_dorsiflexion_deg"]
    mot_names = ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"]
    path = os.path.join(OUT, "fukuchi2018_gaitkit_example", "right_angles.mot")
    with open(path, "w") as f:
        f.write("right_angles\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=yes\nendheader\n"
                % (len(d), len(cols) + 1))
        f.write("time\t" + "\t".join(mot_names) + "\n")
        for row in d:
            f.write("%.6f\t" % row["time_s"] + "\t".join("%.4f" % row[c] for c in cols) + "\n")


def filtfilt_vectors():
    fs = 100.0
    n = 240
    t = np.arange(n) / fs
    # A deterministic test signal: offset, two sines (1.1 Hz, 13 Hz) and a step.
    x = 0.3 + np.sin(2 * np.pi * 1.1 * t) + 0.25 * np.sin(2 * np.pi * 13.0 * t + 0.4)
    x = x + np.where(t > 1.3, 0.5, 0.0)
    cases = []
    for fc in (4.0, 6.0, 10.0):
        b, a = scipy.signal.butter(2, fc / (fs / 2.0))
        y = scipy.signal.filtfilt(b, a, x)
        cases.append({"cutoff_hz": fc, "b": b.tolist(), "a": a.tolist(), "y": y.tolist()})
    doc = {
        "generated_by": "scipy %s, numpy %s (data/gait/tools/make_fixtures.py)"
                        % (scipy.__version__, np.__version__),
        "definition": "b, a = scipy.signal.butter(2, cutoff_hz / (fs_hz / 2)); "
                      "y = scipy.signal.filtfilt(b, a, x) with its defaults "
                      "(padtype='odd', padlen=3*max(len(a), len(b)) = 9, initial state lfilter_zi * first value)",
        "fs_hz": fs,
        "x": x.tolist(),
        "cases": cases,
    }
    os.makedirs("crates/limbkit/tests/data/gait", exist_ok=True)
    with open("crates/limbkit/tests/data/gait/filtfilt_scipy.json", "w") as f:
        json.dump(doc, f, indent=1)


if __name__ == "__main__":
    velocities_moments()
    c3d()
    mot()
    filtfilt_vectors()
