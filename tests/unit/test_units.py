"""Unit strings become SI floats at the edges (brakewave.units)."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from brakewave import units
from brakewave.units import UnitParseError, si_unit_label, to_si


@pytest.mark.parametrize(
    ("text", "unit", "expected"),
    [
        ("250 km/h", "m/s", 250 / 3.6),
        ("3.8 bar", "Pa", 3.8e5),
        ("245 mm", "m", 0.245),
        ("30 t", "kg", 30e3),
        ("1.2 kN", "N", 1200.0),
        ("1.46 MN/m", "N/m", 1.46e6),
        ("6.48 N*s^2/m^2", "N*s^2/m^2", 6.48),
        ("60 %", "", 0.6),
        ("5 permille", "", 0.005),
        ("5 ‰", "", 0.005),
        ("2 mm", "m", 0.002),
        (" 15 km/h ", "m/s", 15 / 3.6),
    ],
)
def test_conversions(text, unit, expected):
    # pint's conversion factors are exact decimal ratios: rounding only.
    assert_allclose(to_si(text, unit), expected, rtol=1e-12)


def test_numbers_pass_through():
    assert to_si(12.5, "m") == 12.5
    assert to_si(3, "kg") == 3.0 and isinstance(to_si(3, "kg"), float)


@pytest.mark.parametrize("bad", ["3 kg", "5 m"])
def test_wrong_dimension(bad):
    with pytest.raises(UnitParseError, match="wrong dimension"):
        to_si(bad, "m" if bad == "3 kg" else "")


@pytest.mark.parametrize("bad", [True, None, [1.0]])
def test_non_quantities(bad):
    with pytest.raises(UnitParseError):
        to_si(bad, "m")


def test_unparseable_string():
    with pytest.raises(UnitParseError, match="cannot read"):
        to_si("fast as lightning", "m/s")


def test_unit_parse_error_is_a_value_error():
    assert issubclass(UnitParseError, ValueError)


def test_labels():
    assert si_unit_label("") == "a dimensionless number"
    assert si_unit_label("kg") == "kg"


def test_registry_keeps_pint_definitions_in_the_user_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    registry = units._registry.__wrapped__()
    assert registry.Quantity("250 km/h").to("m/s").magnitude == pytest.approx(250 / 3.6)
    assert list((tmp_path / "pint").glob("*.pickle"))  # parsed once, read from there next time


def test_registry_without_a_usable_cache_parses_the_definitions(tmp_path, monkeypatch):
    blocked = tmp_path / "a-file"
    blocked.write_text("not a directory")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocked))
    registry = units._registry.__wrapped__()
    assert registry.Quantity("3.8 bar").to("Pa").magnitude == pytest.approx(3.8e5)


@pytest.mark.parametrize(
    ("text", "unit"),
    [
        ("60 ton", "kg"),
        ("60 tons", "kg"),
        ("5 ton/m", "kg/m"),
        ("30 ton_force", "N"),
        ("30 kiloton", "kg"),
        ("30 short_ton + 1 ton", "kg"),
    ],
)
def test_ton_is_refused_as_ambiguous(text, unit):
    """pint reads "ton" as the US short ton: "60 ton" was 54.4 t and "30 ton_force" 9 % short
    of 30 tonne-force, silently."""
    with pytest.raises(
        UnitParseError, match=r"ambiguous: '\w*ton\w*' is the US short ton.*write 't'"
    ):
        to_si(text, unit)


def test_tonnes_and_an_explicit_short_ton_are_read():
    assert to_si("60 t", "kg") == to_si("60 tonne", "kg") == to_si("60 metric_ton", "kg") == 6e4
    assert to_si("1 short_ton", "kg") == pytest.approx(907.18474)
    assert to_si("3 tf", "N") == pytest.approx(3 * 9806.65)


@pytest.mark.parametrize(
    ("text", "unit", "example"),
    [
        ("250", "m/s", "250 km/h"),
        ("3.8", "Pa", "3.8 bar"),
        (" 30 ", "kg", "30 t"),
        ("12.5", "m", "12.5 m"),
        ("0.01", "Pa/s", "0.01 bar/s"),
    ],
)
def test_a_number_in_a_string_is_told_its_unit(text, unit, example):
    """'250' for a speed said "'250' has the wrong dimension": pint reads it as a number
    without a dimension. The message says that the unit is missing and how to write it."""
    with pytest.raises(UnitParseError) as info:
        to_si(text, unit)
    assert str(info.value) == (
        f"no unit given: write the value with its unit, e.g. {example!r} (a plain number, "
        f"without quotes, is read in {unit})"
    )


def test_a_fraction_in_a_string_needs_no_unit():
    assert to_si("0.35", "") == 0.35
