"""Quantities at the edges: unit strings are turned into SI floats once, where they are read.

A scenario value may be a plain number (taken to be in SI units already) or a string with a
unit, parsed by pint: ``"30 t"``, ``"250 km/h"``, ``"245 mm"``, ``"3.8 bar"``, ``"5 permille"``.
The core never converts.

>>> to_si("250 km/h", "m/s")
69.44444444444444
>>> to_si("3.8 bar", "Pa")
380000.0
>>> to_si(12.5, "m")
12.5
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

__all__ = ["QuantityType", "UnitParseError", "si_unit_label", "to_si"]


class UnitParseError(ValueError):
    """A value could not be read as a quantity of the expected dimension."""


@lru_cache(maxsize=1)
def _registry() -> Any:
    """pint's registry. Parsing pint's unit definitions takes most of a second at every
    start; pint keeps them parsed in the user's cache directory (``cache_folder``, a pickle
    keyed on the definitions file's content) and reads them from there in about a tenth of
    that. Where that directory cannot be written or read, or holds a cache this pint cannot
    load (a damaged file, another pint's pickle), the definitions are parsed: the registry is
    the same either way."""
    import pint  # imported lazily: only a run that reads units needs it

    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # any failure of the cache only costs the parsing it would have saved
        return pint.UnitRegistry()


def to_si(value: object, unit: str) -> float:
    """Convert ``value`` to a float in the SI unit ``unit``.

    Parameters
    ----------
    value : float or str
        A number (already in ``unit``) or a string with a unit, e.g. ``"30 t"``.
    unit : str
        The SI unit the result is expressed in, e.g. ``"kg"``, ``"m/s"``, ``"Pa"``, ``""``
        for a dimensionless value (then ``"60 %"`` gives 0.6).

    Returns
    -------
    float
        The value in ``unit``.

    Raises
    ------
    UnitParseError
        If the string cannot be parsed, has the wrong dimension, or is a bare number where a
        unit is expected (``"250"`` for a speed: write ``"250 km/h"``, or the number 250 for
        250 m/s).
    """
    if isinstance(value, bool):
        raise UnitParseError(f"expected a quantity in {si_unit_label(unit)}, got a boolean")
    if isinstance(value, int | float):
        return float(value)
    if not isinstance(value, str):
        raise UnitParseError(f"expected a number or a string with a unit ({si_unit_label(unit)})")
    text = value.strip().replace("‰", " permille")
    if unit and _is_number(text):  # pint reads it as a dimensionless number
        example = f"{text} {_EXAMPLE_UNITS.get(unit, unit)}"
        raise UnitParseError(
            f"no unit given: write the value with its unit, e.g. {example!r} (a plain "
            f"number, without quotes, is read in {unit})"
        )
    registry = _registry()
    try:
        quantity = registry.Quantity(text)
    except Exception as exc:  # pint raises several unrelated types for bad strings
        raise UnitParseError(f"cannot read {value!r} as a quantity: {exc}") from None
    _check_unambiguous(value, text, quantity)
    try:
        if unit:
            return float(quantity.to(unit).magnitude)
        return float(quantity.to("dimensionless").magnitude)
    except Exception:
        raise UnitParseError(
            f"{value!r} has the wrong dimension: expected a quantity convertible to "
            f"{si_unit_label(unit)}"
        ) from None


_EXAMPLE_UNITS = {
    "m/s": "km/h",
    "Pa": "bar",
    "kg": "t",
    "N": "kN",
    "N/m": "MN/m",
    "N*s/m": "kN*s/m",
    "Pa/s": "bar/s",
}
"""The unit of the example in the message of a string without a unit, by SI unit (the SI
unit itself where it is the usual one: m, s)."""


def _is_number(text: str) -> bool:
    """True if ``text`` is a plain, finite number (``"250"``, ``"3.8e5"``)."""
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


_AMBIGUOUS_TON = re.compile(r"(?:kilo|mega|giga)?tons?(?:_force)?")
"""Words pint reads as the US short ton (907.2 kg), or its force or multiples, where a
railway engineer means the metric tonne: ``ton``, ``tons``, ``ton_force``, ``kiloton``.
``short_ton``, ``long_ton``, ``metric_ton``, ``tonne`` and ``t`` say which they mean."""


def _check_unambiguous(value: str, text: str, quantity: Any) -> None:
    """Refuse a unit word pint reads otherwise than meant (:data:`_AMBIGUOUS_TON`)."""
    for word in re.findall(r"[A-Za-z_]+", text):
        if _AMBIGUOUS_TON.fullmatch(word):
            raise UnitParseError(
                f"{value!r} is ambiguous: {word!r} is the US short ton (907.2 kg) to pint, "
                "not the metric tonne: write 't' or 'tonne' for 1000 kg, 'tf' for its force "
                "(or 'short_ton' if that is meant)"
            )


def si_unit_label(unit: str) -> str:
    """Human-readable label of an SI unit (``""`` becomes ``"a dimensionless number"``)."""
    return unit if unit else "a dimensionless number"


@dataclass(frozen=True)
class QuantityType:
    """Marker carried in the metadata of a pydantic field that holds a quantity.

    ``Annotated[float, QuantityType("kg")]`` tells the validators (see
    :mod:`brakewave.components.base`) to accept ``"30 t"`` and store 30000.0, and tells the
    error formatter which unit to name in a valid range.
    """

    unit: str
