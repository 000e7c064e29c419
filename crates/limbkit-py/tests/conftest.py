"""Shared fixtures: the repository root and the `limbkit` CLI binary the study results are
compared with (built by tools/test-all before this suite: `cargo build -p limbkit-cli`)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def cli_path() -> Path:
    """`$LIMBKIT_BIN`, else `${CARGO_TARGET_DIR:-target}/debug/limbkit`."""
    if os.environ.get("LIMBKIT_BIN"):
        return Path(os.environ["LIMBKIT_BIN"])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    if not target.is_absolute():
        target = ROOT / target
    return target / "debug" / "limbkit"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with `args` (cwd: the repository root) and returns its parsed JSON output.
    A missing binary fails the test (it must not be skipped in CI)."""
    exe = cli_path()
    if not exe.exists():
        pytest.fail(f"the limbkit CLI is not built at {exe} (run `cargo build -p limbkit-cli`)")

    def run(*args, input_text=None, cwd=None):
        p = subprocess.run(
            [str(exe), *map(str, args)],
            cwd=cwd or ROOT,
            input=input_text,
            capture_output=True,
            text=True,
            timeout=600,
        )
        if p.returncode != 0:
            raise AssertionError(f"limbkit {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}")
        return json.loads(p.stdout)

    return run


def untimed(doc):
    """`doc` without its wall-clock fields (`time_per_run_ms`, `total_time_ms`, `elapsed_ms`, …): the only
    values two runs of the same study may differ in."""
    if isinstance(doc, dict):
        return {
            k: untimed(v)
            for k, v in doc.items()
            if not (k.endswith("_ms") and ("time" in k or "elapsed" in k))
        }
    if isinstance(doc, list):
        return [untimed(v) for v in doc]
    return doc
