"""Shared pieces of the MuJoCo tests: the built `limbkit` binary and a runner.

The binary is `${CARGO_TARGET_DIR:-target}/debug/limbkit` (relative paths from the repository
root); `tools/test-mujoco` builds it first. Override with `LIMBKIT_BIN`.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[4]
DATA = Path(__file__).resolve().parent / "data"


def limbkit_bin() -> Path:
    if os.environ.get("LIMBKIT_BIN"):
        return Path(os.environ["LIMBKIT_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", "target"))
    if not target.is_absolute():
        target = REPO / target
    return target / "debug" / "limbkit"


@pytest.fixture(scope="session")
def limbkit():
    """Runs `limbkit ARGS...` and returns its stdout; a non-zero exit fails the test."""
    exe = limbkit_bin()
    if not exe.exists():
        pytest.fail(f"{exe} not found: run `cargo build -p limbkit-cli` first")

    def run(*args, expect=0):
        p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        assert p.returncode == expect, (
            f"limbkit {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}"
        )
        return p.stdout if expect == 0 else p.stderr

    return run


@pytest.fixture(scope="session")
def limbkit_json(limbkit):
    """Runs `limbkit ARGS... --format json` and parses the document."""

    def run(*args):
        return json.loads(limbkit(*args, "--format", "json"))

    return run
