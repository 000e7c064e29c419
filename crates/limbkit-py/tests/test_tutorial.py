"""The tutorial script runs to the end (with or without matplotlib)."""

import subprocess
import sys
from pathlib import Path


def test_tutorial_runs(tmp_path):
    script = Path(__file__).resolve().parents[1] / "examples" / "tutorial.py"
    p = subprocess.run([sys.executable, str(script), "--out", str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    assert "peak |torque|" in p.stdout and "knee study verdict" in p.stdout
