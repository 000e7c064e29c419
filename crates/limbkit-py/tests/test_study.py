"""limbkit.study.run: the same document as the CLI's `--format json` for the same input (the
built-in defaults, a study file given as TOML text and as a dict, a knee study on a
recording), and input errors."""

import shutil

import pytest

import limbkit
from limbkit import study

from conftest import untimed

CLI = {
    "battery": ["battery"],
    "knee": ["knee", "study"],
    "leg_simulate": ["leg", "simulate"],
    "leg_optimize": ["leg", "optimize"],
    "cycloid": ["cycloid", "design"],
    "fourbar_synthesize": ["fourbar", "synthesize"],
    "leg_pareto": ["leg", "pareto"],
}


@pytest.mark.parametrize("name", [n for n in CLI if n != "leg_optimize"])
def test_default_study_equals_cli(name, cli):
    ours = limbkit.fourbar.synthesize() if name == "fourbar_synthesize" else study.run(name)
    assert untimed(ours) == untimed(cli(*CLI[name], "--format", "json"))


def test_leg_optimize_equals_cli(tmp_path, cli):
    # the default study with 2 PSO repeats instead of 10 (the debug CLI takes a minute for 10)
    text = study.default_study("leg_optimize")
    assert "repeats = 10" in text
    text = text.replace("repeats = 10", "repeats = 2", 1)
    (tmp_path / "leg.toml").write_text(text)
    doc = cli("leg", "optimize", tmp_path / "leg.toml", "--format", "json")
    assert untimed(study.run("leg_optimize", study=text)) == untimed(doc)


def test_knee_pareto_equals_cli_and_its_front_reruns(tmp_path, cli):
    # the default study with a small budget: 2 geometry runs, NSGA-II 12 x 8, one belt ratio
    text = study.default_study("knee_pareto")
    for old, new in [
        ("repeats = 10", "repeats = 2"),
        ("population = 40", "population = 12"),
        ("generations = 100             # 40 x (1 + 100) = 4040 designs", "generations = 8 #"),
        ("belt_ratios = [4, 6, 8, 10, 12]", "belt_ratios = [12]"),
    ]:
        assert old in text, old
        text = text.replace(old, new, 1)
    (tmp_path / "knee.toml").write_text(text)
    doc = cli("knee", "pareto", tmp_path / "knee.toml", "--format", "json")
    ours = study.run("knee_pareto", study=text)
    assert untimed(ours) == untimed(doc)
    assert ours["front"] and ours["objectives"][0]["key"] == "energy"
    assert all(0 < p["objectives"][1] <= 1 for p in ours["front"])


def test_study_file_as_text_and_dict_equals_cli(tmp_path, cli):
    text = study.default_study("battery")
    assert "[battery]" in text
    edited = tmp_path / "battery.toml"
    edited.write_text(text.replace('capacity = "', 'capacity = "3000 mAh" # was "', 1))
    doc = cli("battery", edited, "--format", "json")
    assert study.run("battery", study=edited.read_text()) == doc
    import tomllib

    assert study.run("battery", study=tomllib.loads(edited.read_text())) == doc
    assert doc != study.run("battery")  # the edit changed the answer


def test_knee_study_on_a_recording_equals_cli(tmp_path, root, cli):
    trial = root / "data/gait/horst2019_s01/trials"
    names = ["S01_0002_IK.mot", "S01_0002_ID.sto", "S01_0002_Gait_forces.sto"]
    for n in names:
        shutil.copy(trial / n, tmp_path / n)
    text = study.default_study("knee").replace(
        'builtin = "horst2019-s01"',
        'file = "S01_0002_IK.mot"\nmoment_file = "S01_0002_ID.sto"\nforce_file = "S01_0002_Gait_forces.sto"\n'
        'columns = ["knee=knee_angle_r", "knee_moment=knee_angle_r_moment"]\nsubject_mass = "68.9 kg"\n'
        'heel_strike = "force:ground_force_1_v_2>20N+knee"',
        1,
    )
    (tmp_path / "knee.toml").write_text(text)
    doc = cli("knee", "study", tmp_path / "knee.toml", "--format", "json")
    ours = study.run("knee", study=text, files={n: tmp_path / n for n in names})
    assert untimed(ours) == untimed(doc)


def test_errors():
    with pytest.raises(limbkit.InputError, match="unknown"):
        study.run("nope")
    with pytest.raises(limbkit.InputError, match="capacity"):
        study.run("battery", study={"battery": {"capacity": "3 parsecs"}})
    with pytest.raises(limbkit.InputError):
        study.run("battery", study="[battery\n")
    with pytest.raises(limbkit.InputError):
        study.run("knee", study={"gait": {"file": "missing.mot"}})


def test_reproduce_rows(cli):
    doc = limbkit.reproduce()
    assert doc == cli("reproduce", "--format", "json")
    assert {"id", "paper", "limbkit", "unit", "status"} <= set(doc["rows"][0])


def test_cycloid_design_profile_and_files(tmp_path, cli):
    flags = dict(lobes=12, pin_circle_diameter="54.6 mm", eccentricity="1.4 mm", pin_radius="3.175 mm", thickness="6 mm")
    d = limbkit.cycloid.design(**flags)
    assert d["document"] == cli("cycloid", "design", "--lobes", "12", "--pin-circle-diameter", "54.6mm",
                                "--eccentricity", "1.4mm", "--pin-radius", "3.175mm", "--thickness", "6mm",
                                "--points", "360", "--format", "json")
    p = d["profile"]
    assert p.shape == (360, 2) and p.dtype.name == "float64"
    r = (p ** 2).sum(axis=1) ** 0.5
    assert 0.015 < r.min() < r.max() < 0.0273  # inside the pin circle (radius 27.3 mm)
    assert d["findings"] is not None
    if d["valid"]:
        for kind in ("dxf", "stl", "svg"):
            out = tmp_path / f"disc.{kind}"
            getattr(limbkit.cycloid, f"write_{kind}")(out, **flags)
            assert out.stat().st_size > 100
    # the paper's Table 4 disc is invalid: no CAD files, an input error that says why
    assert limbkit.cycloid.design()["valid"] is False
    with pytest.raises(limbkit.InputError, match="invalid"):
        limbkit.cycloid.write_dxf(tmp_path / "t4.dxf")

