"""Shared building blocks of the validated parameter objects.

Every component is a frozen pydantic model that forbids unknown keys. Quantity fields are
declared with the aliases below: they accept a number in SI units or a string with a unit
(``"30 t"``) and store an SI float. The unit travels in the field's metadata so that error
messages can state the valid range in the right unit.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, BeforeValidator, ConfigDict

from brakewave.units import QuantityType, UnitParseError, to_si

__all__ = [
    "Component",
    "Damping",
    "Force",
    "Fraction",
    "Length",
    "Mass",
    "Pressure",
    "Speed",
    "Stiffness",
    "Time",
    "quantity",
]


def _converter(unit: str):
    def convert(value: object) -> object:
        is_number = isinstance(value, int | float) and not isinstance(value, bool)
        if isinstance(value, str) or is_number:
            try:
                return to_si(value, unit)
            except UnitParseError as exc:
                raise ValueError(str(exc)) from None
        return value

    return convert


def quantity(unit: str):
    """Annotated float type for a quantity stored in the SI unit ``unit``."""
    return Annotated[float, QuantityType(unit), BeforeValidator(_converter(unit))]


Mass = quantity("kg")
Length = quantity("m")
Speed = quantity("m/s")
Time = quantity("s")
Force = quantity("N")
Pressure = quantity("Pa")
Stiffness = quantity("N/m")
Damping = quantity("N*s/m")
Fraction = quantity("")


class Component(BaseModel):
    """Base of all parameter objects: frozen, unknown keys forbidden, defaults validated."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)
