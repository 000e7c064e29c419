"""limbkit.gait: read into arrays (values checked against the file's own text), summaries equal
to the CLI's JSON for the same file and options."""

import math

import numpy as np
import pytest

import limbkit
from limbkit import gait

HORST = "data/gait/horst2019_s01/trials/S01_0002"
NORMATIVE = "data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv"


def test_read_mot_arrays(root):
    path = root / "data/gait/fukuchi2018_gaitkit_example/right_angles.mot"
    doc = gait.read(path)
    assert doc["kind"] == "recording"
    t = doc["time_s"]
    assert t.dtype == np.float64 and t.shape == (374,)
    knee = doc["channels"]["knee_angle_r"]
    assert knee.shape == t.shape
    # the file's second data row: 0.006700  -12.0494  13.4493  7.6511 (degrees, inDegrees=yes)
    assert t[1] == pytest.approx(0.0067)
    assert knee[1] == pytest.approx(13.4493) or knee[1] == pytest.approx(math.radians(13.4493))


def test_read_normative(root):
    doc = gait.read(root / NORMATIVE)
    assert doc["kind"] == "normative"
    assert doc["pct"][0] == 0 and doc["pct"][-1] == 100
    assert all(c["mean"].shape == doc["pct"].shape for c in doc["curves"].values())


def test_read_errors(tmp_path):
    with pytest.raises(limbkit.InputError):
        gait.read(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1\n")
    with pytest.raises(limbkit.InputError):
        gait.read(bad)
    with pytest.raises(limbkit.InputError):
        gait.read(bad, lowpass="fast")


def _same_as_cli(ours, doc):
    curves = doc.pop("curves")
    ours = dict(ours)
    # a warning names the option as the caller spells it: the CLI's flag, Python's keyword
    ours["warnings"] = [w.replace("(`cycle_time`)", "(--cycle-time)") for w in ours["warnings"]]
    our_curves = ours.pop("curves")
    assert ours == doc
    assert set(our_curves) == set(curves)
    for k, v in curves.items():
        expect = np.array([math.nan if x is None else x for x in v], dtype=np.float64)
        assert our_curves[k].dtype == np.float64
        np.testing.assert_array_equal(our_curves[k], expect)


def test_summarize_normative_equals_cli(root, cli, monkeypatch):
    monkeypatch.chdir(root)  # the document names the file as given
    _same_as_cli(gait.summarize(NORMATIVE), cli("gait", "summarize", NORMATIVE, "--format", "json"))


def test_summarize_opensim_trial_equals_cli(root, cli, monkeypatch):
    monkeypatch.chdir(root)
    doc = cli(
        "gait", "summarize", f"{HORST}_IK.mot", "--moment-file", f"{HORST}_ID.sto", "--subject-mass", "68.9kg",
        "--force-file", f"{HORST}_Gait_forces.sto", "--heel-strike", "force:ground_force_1_v_2>20N+knee",
        "--format", "json",
    )
    ours = gait.summarize(
        f"{HORST}_IK.mot", moment_file=f"{HORST}_ID.sto", force_file=f"{HORST}_Gait_forces.sto",
        subject_mass="68.9 kg", heel_strike="force:ground_force_1_v_2>20N+knee",
    )
    _same_as_cli(ours, doc)
    assert ours["n_strides"] >= 1
