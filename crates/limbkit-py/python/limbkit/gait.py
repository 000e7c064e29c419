"""Gait recordings: read a file into arrays, summarise strides into mean ± SD curves and
design targets (the ``limbkit gait summarize`` pipeline).

Options are the gait table's keys of a study file (and the CLI's flags in snake_case):
``markers="leg2d,unit=m"``, ``heel_strike="force:FP2.ForY>20N"``, ``lowpass="6 Hz"``,
``subject_mass="68.9 kg"``, ``side="left"``, ``points=101``, ``columns=[...]``,
``time_column=...``, ``max_gap="0.1 s"``, ``cycle_time="1.1 s"``, ``input_format="mot"``.

pandas is optional: ``as_frame=True`` returns DataFrames and needs pandas installed.
"""

import math
from os import PathLike, fspath
from typing import Any, Dict, Optional, Union

import numpy as np

from ._limbkit import gait as _gait

__all__ = ["read", "summarize"]

Path = Union[str, "PathLike[str]"]


def _pandas():
    try:
        import pandas  # noqa: PLC0415
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("as_frame=True needs pandas (pip install pandas)") from e
    return pandas


def read(path: Path, as_frame: bool = False, **options: Any) -> Any:
    """Read the gait file at ``path`` (CSV/TSV/text, C3D, OpenSim .mot/.sto, normative table).

    A recording gives ``{"kind": "recording", "source", "time_s" (s), "rate_hz",
    "channels": {name: array}, "units": {name: unit as declared, or None}, "events": [...]}``;
    channel values are as the file declares them (``units``), NaN for a missing sample. A
    normative table gives ``{"kind": "normative", "source", "pct", "curves": {name:
    {"group", "mean", "sd"}}}``. With ``as_frame=True`` a recording becomes a pandas DataFrame
    indexed by ``time_s`` (one column per channel; ``attrs`` hold units, events and the rate),
    a normative table a DataFrame indexed by ``pct``.
    """
    doc = _gait.read(fspath(path), options or None)
    if not as_frame:
        return doc
    pd = _pandas()
    if doc["kind"] == "recording":
        df = pd.DataFrame(doc["channels"], index=pd.Index(doc["time_s"], name="time_s"))
        df.attrs.update(units=doc["units"], events=doc["events"], rate_hz=doc["rate_hz"], source=doc["source"])
        return df
    cols = {}
    for name, c in doc["curves"].items():
        cols[name + "_mean"] = c["mean"]
        if c["sd"] is not None:
            cols[name + "_sd"] = c["sd"]
    return pd.DataFrame(cols, index=pd.Index(doc["pct"], name="pct"))


def _curve_array(values: Any) -> np.ndarray:
    return np.array([math.nan if v is None else v for v in values], dtype=np.float64)


def summarize(
    path: Path,
    moment_file: Optional[Path] = None,
    force_file: Optional[Path] = None,
    as_frame: bool = False,
    **options: Any,
) -> Dict[str, Any]:
    """Summarise the gait file at ``path``: strides, knee figures, mean ± SD curves, design
    targets.

    Returns the document of ``limbkit gait summarize --format json`` with the same keys and
    units (``knee_rom_mean_deg``, ``stride_duration_mean_s``, ...), except that
    ``doc["curves"]`` holds float64 arrays (``pct`` and ``<signal>_mean_<unit>`` /
    ``<signal>_sd_<unit>``, an SD of fewer than 2 strides as NaN), or with ``as_frame=True`` a
    DataFrame indexed by ``pct``. ``moment_file`` (an OpenSim ``_ID.sto``, with
    ``subject_mass``) and ``force_file`` (``_forces.sto``) join the recording as on the CLI.
    """
    doc = _gait.summarize(
        fspath(path),
        options or None,
        None if moment_file is None else fspath(moment_file),
        None if force_file is None else fspath(force_file),
    )
    curves = {k: _curve_array(v) for k, v in doc["curves"].items()}
    if as_frame:
        pd = _pandas()
        pct = curves.pop("pct")
        doc["curves"] = pd.DataFrame(curves, index=pd.Index(pct, name="pct"))
    else:
        doc["curves"] = curves
    return doc
