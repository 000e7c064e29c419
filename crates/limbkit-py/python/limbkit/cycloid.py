"""Cycloidal reducer discs (seed 000, corrected Eqs 1-3): design, validation with findings
and suggested fixes, pin loads, Hertz stress, efficiency, CAD files.

Flags are those of ``limbkit cycloid design`` in snake_case, lengths in m or with units:
``design(lobes=12, pin_circle_diameter="54.6 mm", eccentricity="1.4 mm", pin_radius="3.175 mm",
thickness="6 mm")``; with no flags, the paper's Table 4 disc.
"""

from os import PathLike, fspath
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _limbkit

__all__ = ["design", "write_dxf", "write_stl", "write_svg"]


def _find(doc: Any, key: str) -> Any:
    """The first value of ``key`` in the nested document (depth first), or None."""
    if isinstance(doc, dict):
        if key in doc:
            return doc[key]
        for v in doc.values():
            found = _find(v, key)
            if found is not None:
                return found
    elif isinstance(doc, list):
        for v in doc:
            found = _find(v, key)
            if found is not None:
                return found
    return None


def design(**flags: Any) -> Dict[str, Any]:
    """Design and check a cycloidal disc.

    ``flags`` are those of ``limbkit cycloid design`` in snake_case (``points`` defaults to
    360 here). Returns a dict: ``"document"``, the document of ``limbkit cycloid design
    --points N --format json`` for the same flags (geometry, validation, load case and
    efficiency, in the units their keys name); ``"profile"``, the disc profile as a float64
    array of shape ``(N, 2)`` (x, y in m, disc frame); ``"profile_phi"``, the parameter angle
    of each point (rad); ``"findings"``, the validation findings with their suggested fixes;
    ``"loads"``, the load case (pin forces, Hertz stress), or None without one; ``"valid"``.
    """
    flags = dict(flags)
    flags.setdefault("points", 360)
    doc = _limbkit.cycloid_design(flags)
    pts = np.asarray(_find(doc, "profile"), dtype=np.float64).reshape(-1, 3)
    return {
        "document": doc,
        "profile": pts[:, 1:3] / 1000.0,
        "profile_phi": pts[:, 0].copy(),
        "findings": _find(doc, "findings"),
        "loads": _find(doc, "load"),
        "valid": _find(doc, "valid"),
    }


def _write(name: str, path: Union[str, "PathLike[str]"], flags: Dict[str, Any]) -> None:
    data = _limbkit.cycloid_file(flags, name)
    with open(fspath(path), "wb") as f:
        f.write(data)


def write_dxf(path: Union[str, "PathLike[str]"], **flags: Any) -> None:
    """Write the disc of ``flags`` (see :func:`design`) as a DXF drawing (mm) to ``path``
    (``disc.dxf`` of ``limbkit cycloid design --out``). An invalid disc raises
    :class:`limbkit.InputError` (no CAD files for it, as on the CLI)."""
    _write("disc.dxf", path, flags)


def write_stl(path: Union[str, "PathLike[str]"], **flags: Any) -> None:
    """Write the disc of ``flags`` as an STL solid (mm) to ``path`` (``disc.stl``)."""
    _write("disc.stl", path, flags)


def write_svg(path: Union[str, "PathLike[str]"], **flags: Any) -> None:
    """Write the drawing of the disc of ``flags`` as SVG to ``path`` (``disc.svg``)."""
    _write("disc.svg", path, flags)
