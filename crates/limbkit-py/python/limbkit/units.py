"""Quantities with units, read by the library's one unit parser.

``parse("30 mm")`` is 0.03 (m); ``parse("33 deg")`` is 0.5760 (rad); a bare number is SI.
"""

from typing import List, Optional, Tuple

from ._limbkit import units as _units

__all__ = ["parse", "dimension_of", "dimensions"]


def parse(text: str, dimension: Optional[str] = None) -> float:
    """The SI value of ``text`` ("30 mm" -> 0.03, "4000 mAh" -> 14400.0 C).

    With ``dimension`` ("length", "angle", "torque", ... see :func:`dimensions`) the unit must
    be of that dimension. Raises :class:`limbkit.InputError` for a malformed number, an
    unknown unit, a unit of another dimension or a non-finite value.
    """
    return _units.parse(text, dimension)


def dimension_of(text: str) -> Optional[str]:
    """The dimension of the unit in ``text`` ("30 mm" -> "length"); ``None`` for a bare number."""
    return _units.dimension_of(text)


def dimensions() -> List[Tuple[str, str]]:
    """Every dimension name :func:`parse` accepts, with its SI unit: ``[("length", "m"), ...]``."""
    return _units.dimensions()
