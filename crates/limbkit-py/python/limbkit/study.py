"""The library's studies, run from Python with the CLI's input and output.

:func:`run` takes the command's name and its input (a study file as TOML text or a dict of
its tables; ``None`` for the built-in default) and returns exactly the document the CLI prints
with ``--format json`` for the same input.
"""

from os import PathLike, fspath
from typing import Any, Dict, Mapping, Optional, Union

from . import _limbkit

__all__ = ["run", "NAMES", "default_study"]

#: Study names :func:`run` accepts ("cycloid" is an alias of "cycloid_design").
NAMES = (
    "knee",
    "knee_pareto",
    "leg_simulate",
    "leg_optimize",
    "leg_pareto",
    "battery",
    "cycloid",
    "cycloid_design",
    "fourbar_synthesize",
    "fourbar_analyze",
)

Study = Union[None, str, Mapping[str, Any]]
Files = Optional[Mapping[str, Union[bytes, str, "PathLike[str]"]]]


def _name(name: str) -> str:
    return "cycloid_design" if name == "cycloid" else name


def _files(files: Files) -> Dict[str, bytes]:
    out: Dict[str, bytes] = {}
    for key, value in (files or {}).items():
        if isinstance(value, (bytes, bytearray, memoryview)):
            out[key] = bytes(value)
        else:
            with open(fspath(value), "rb") as f:
                out[key] = f.read()
    return out


def run(name: str, study: Study = None, files: Files = None) -> Dict[str, Any]:
    """Run study ``name`` ("knee", "knee_pareto", "leg_simulate", "leg_optimize", "leg_pareto",
    "battery", "cycloid", "fourbar_synthesize"; also "fourbar_analyze") on ``study`` and return
    the document of
    ``limbkit <command> --format json`` for the same input (a dict; numbers carry their unit
    in their key: ``torque_nm``, ``angle_deg``).

    ``study``: TOML text of a study file, or a dict with the study file's tables
    (``{"battery": {"capacity": "4000 mAh"}}``), or ``None`` / ``{}`` for the built-in
    default study. ``files``: the files the study names (``[gait] file``, ``moment_file``,
    ``force_file``, ``[motor] file``, a leg's model file), keyed by the name as written in the
    study, each as bytes or a path to read; limbkit reads nothing else from disk.
    """
    n = _name(name)
    f = _files(files)
    if study is None:
        return _limbkit.study_run_value(n, {}, f)
    if isinstance(study, str):
        return _limbkit.study_run_toml(n, study, f)
    return _limbkit.study_run_value(n, dict(study), f)


def default_study(name: str) -> Optional[str]:
    """The built-in default study file of ``name`` as TOML text (``--print-default``), or
    ``None`` for a command without one."""
    return _limbkit.study_default(_name(name))
