"""limbkit: design, simulation and optimisation of powered prosthetic legs.

Python bindings of the limbkit Rust library (the same code as the ``limbkit`` command-line
program). Numbers are SI (m, rad, kg, s, N, N m) unless a name says otherwise (``_deg``,
``_mm``); wherever the CLI takes a quantity, a string with a unit ("30 mm", "33 deg") is
accepted too. Arrays are float64 numpy arrays.

Modules: :mod:`limbkit.units`, :mod:`limbkit.chain`, :mod:`limbkit.fourbar`,
:mod:`limbkit.cycloid`, :mod:`limbkit.gait`, :mod:`limbkit.optimize`, :mod:`limbkit.study`.

Bad input raises :class:`InputError` (a :class:`ValueError`) with the library's message;
an internal failure raises :class:`LimbkitError` (a :class:`RuntimeError`).
"""

from typing import Any, Dict

from ._limbkit import InputError, LimbkitError, __version__
from ._limbkit import reproduce as _reproduce
from . import chain, cycloid, fourbar, gait, optimize, study, units

__all__ = [
    "InputError",
    "LimbkitError",
    "__version__",
    "chain",
    "cycloid",
    "fourbar",
    "gait",
    "optimize",
    "reproduce",
    "study",
    "units",
]


def reproduce() -> Dict[str, Any]:
    """Run every built-in paper study against the papers' numbers.

    Returns the document of ``limbkit reproduce --format json``: ``{"rows": [{"id",
    "quantity", "paper", "limbkit", "unit", "status", "note", ...}, ...]}``, one row per
    number the papers print, with its unit and whether limbkit matches it.
    """
    return _reproduce()
