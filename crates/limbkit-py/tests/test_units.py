"""limbkit.units.parse: values by hand (1 mm = 1e-3 m, 1 deg = pi/180 rad, 1 mAh = 3.6 C)."""

import math

import pytest

import limbkit
from limbkit import units


def test_parse_values():
    assert units.parse("30 mm") == pytest.approx(0.03, rel=1e-15)
    assert units.parse("33 deg") == pytest.approx(33 * math.pi / 180, rel=1e-15)
    assert units.parse("4000 mAh") == pytest.approx(14400.0, rel=1e-15)
    assert units.parse("2910 g") == pytest.approx(2.91, rel=1e-15)
    assert units.parse("0.25") == 0.25  # a bare number is SI
    assert units.parse("30 mm", "length") == pytest.approx(0.03)


def test_dimension_of():
    assert units.dimension_of("30 mm") == "length"
    assert units.dimension_of("12") is None
    assert ("length", "m") in units.dimensions()


@pytest.mark.parametrize("text,dim", [("30 parsecs", None), ("abc", None), ("nan", None), ("30 mm", "angle")])
def test_bad_quantities(text, dim):
    with pytest.raises(limbkit.InputError) as e:
        units.parse(text, dim)
    assert isinstance(e.value, ValueError)
    assert str(e.value)


def test_unknown_dimension():
    with pytest.raises(limbkit.InputError, match="dimension"):
        units.parse("1 m", "lengthiness")
