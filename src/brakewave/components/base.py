"""Shared building blocks of the validated parameter objects.

Every component is a frozen pydantic model that forbids unknown keys. Quantity fields are
declared with the aliases below: they accept a number in SI units or a string with a unit
(``"30 t"``) and store an SI float. The unit travels in the field's metadata so that error
messages can state the valid range in the right unit.

A check that spans several fields raises :class:`FieldError`, which names the offending field
(``speed[3]``) and its valid range, so that a file's error message can point at the value as
written.

Files have no null: an optional table (a vehicle's ``brake``, ``wsp``, ``track_brake``,
``eddy_current_brake``) set to the string ``"none"`` is ``None``, which removes one inherited
through ``extends``.
"""

from __future__ import annotations

from types import NoneType
from typing import TYPE_CHECKING, Annotated, Any, get_args

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError, model_validator

from brakewave.units import QuantityType, UnitParseError, si_unit_label, to_si

__all__ = [
    "Component",
    "Damping",
    "FieldError",
    "Force",
    "Fraction",
    "Length",
    "Mass",
    "Pressure",
    "Speed",
    "Stiffness",
    "Switch",
    "Time",
    "WholeNumber",
    "public_fields",
    "quantity",
    "show",
]


def _converter(unit: str):
    def convert(value: object) -> object:
        if isinstance(value, bool):  # TOML true/false: pydantic would take them as 1 and 0
            raise ValueError(f"expected a quantity in {si_unit_label(unit)}, not true or false")
        if hasattr(value, "magnitude") and hasattr(value, "units"):  # a pint Quantity, of any
            value = f"{value.magnitude} {value.units}"  # registry: read as its text
        is_number = isinstance(value, int | float)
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


def _python_scalar(value: object) -> object:
    """A numpy integer or boolean as the Python one (a sweep over ``np.arange`` hands them
    out); anything else unchanged, for the field's own, strict, validation."""
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


WholeNumber = Annotated[int, BeforeValidator(_python_scalar)]
"""An integer field that is validated strictly (2.0 or "2" is a mistake in a file) but takes
numpy's integers from Python."""
Switch = Annotated[bool, BeforeValidator(_python_scalar)]
"""A true/false field, strict in the same way, that takes ``numpy.bool_``."""


INTERNAL = {"internal": True}
"""``json_schema_extra`` of a field the package sets itself (a scenario's ``source_file``):
it is left out of the keys offered to a user (:func:`public_fields`)."""


def public_fields(model: Any) -> list[str]:
    """The fields of the pydantic ``model`` a user may set, in order: all but those marked
    :data:`INTERNAL`."""
    return [
        name
        for name, info in model.model_fields.items()
        if not (isinstance(info.json_schema_extra, dict) and info.json_schema_extra.get("internal"))
    ]


class FieldError(ValueError):
    """A component's check failed on one of its fields.

    Raised by validators that compare fields (``end`` beyond ``start``, speeds increasing).
    :func:`brakewave.io._validation.validate` turns it into a message that names the field
    below the component, its value as written and ``valid``.

    Parameters
    ----------
    message : str
        What is wrong, in words, with the values concerned.
    key : str, int or tuple of them
        Path of the offending field below the component, e.g. ``"end"`` or ``("speed", 2)``
        (list indices count from 0 here and are shown from 1).
    valid : str, optional
        The valid range in words, with its unit, e.g. ``"> 800 m (the start)"``.

    Examples
    --------
    >>> FieldError("a section's end must lie beyond its start", key="end", valid="> 800 m").key
    ('end',)
    """

    def __init__(
        self,
        message: str,
        *,
        key: str | int | tuple[str | int, ...] = (),
        valid: str | None = None,
        alternatives: tuple[tuple[str, str], ...] = (),
    ) -> None:
        super().__init__(message)
        self.key: tuple[str | int, ...] = key if isinstance(key, tuple) else (key,)
        self.valid = valid
        self.alternatives = alternatives
        """Other (key, valid) pairs the check may be blamed on: the message names the first
        of ``key`` and these that the file being read wrote itself (not one inherited
        through ``extends``), so it points at what the user changed."""


def show(value: float, unit: str) -> str:
    """An SI ``value`` in ``unit`` for a message, with the usual unit alongside (km/h, bar, t,
    kN).

    >>> show(50 / 3.6, "m/s")
    '13.8889 m/s = 50 km/h'
    >>> show(380_000.0, "Pa")
    '380000 Pa = 3.8 bar'
    >>> show(48_000.0, "kg")
    '48000 kg = 48 t'
    """
    text = f"{value:.6g} {unit}" if unit else f"{value:.6g}"
    alongside = _ALONGSIDE.get(unit)
    if alongside is None:
        return text
    label, factor = alongside
    return f"{text} = {value / factor:.4g} {label}"


_ALONGSIDE = {
    "m/s": ("km/h", 1 / 3.6),
    "Pa": ("bar", 1.0e5),
    "kg": ("t", 1.0e3),
    "N": ("kN", 1.0e3),
}
"""The unit shown next to an SI unit in messages, and its size in the SI unit."""


_NONE = "none"
"""How a file writes ``None`` for an optional table (TOML has no null)."""


class Component(BaseModel):
    """Base of all parameter objects: frozen, unknown keys forbidden, defaults validated;
    ``"none"`` for an optional table is ``None``.

    Building one in Python (``Vehicle(mass=-3)``) raises, for a bad value,
    :class:`~brakewave.errors.ScenarioError` in the words of a file's error, naming the call
    in place of the file (``Vehicle(...), field 'mass': value out of range (got -3); valid:
    > 0 kg and ≤ 1e+06 kg (> 0 t and ≤ 1000 t)``), not pydantic's ``ValidationError``.
    ``model_copy(update=...)``, which in pydantic takes its values unchecked, validates them
    here like a file's table and raises the same. Assigning to a field says how to make a
    changed copy instead."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)

    if not TYPE_CHECKING:  # type checkers keep pydantic's signature of each model's fields

        def __init__(self, /, **data: Any) -> None:
            try:
                super().__init__(**data)
            except ValidationError as exc:
                from brakewave.io._validation import Origin, scenario_error

                origin = Origin(file=f"{type(self).__name__}(...)")
                raise scenario_error(type(self), data, exc, origin) from None

        # pydantic calls a model's own __init__ from inside every validation (nested tables,
        # model_validate) unless marked as its own: those keep raising ValidationError, which
        # the outer validation gathers and a file's loader translates once, naming the file
        __init__.__pydantic_base_init__ = True

    def model_copy(self, *, update: Any = None, deep: bool = False) -> Any:
        """A copy with the fields in ``update`` changed, validated like a file's table (units
        and ranges; pydantic's own ``model_copy`` checks nothing)."""
        if not update:
            return super().model_copy(deep=deep)
        from brakewave.io._validation import Origin, validate

        data = {name: getattr(self, name) for name in self.model_fields_set} | dict(update)
        copy = validate(type(self), data, Origin(file=f"{type(self).__name__}.model_copy()"))
        return super(Component, copy).model_copy(deep=True) if deep else copy

    def __setattr__(self, name: str, value: Any) -> None:
        how = f"updated({name}=...)" if hasattr(self, "updated") else "model_copy(update=...)"
        raise AttributeError(
            f"{type(self).__name__} is immutable: make a changed copy with .{how} (field {name!r})"
        )

    @model_validator(mode="before")
    @classmethod
    def _none_tables(cls, data: object) -> object:
        if not isinstance(data, dict):
            return data
        removed = [k for k, v in data.items() if v == _NONE and _optional_table(cls, k)]
        return {**data, **dict.fromkeys(removed)} if removed else data

    @model_validator(mode="before")
    @classmethod
    def _no_booleans_as_numbers(cls, data: object) -> object:
        """TOML's true/false for a whole number (pydantic would take them as 1 and 0)."""
        if isinstance(data, dict):
            for key, value in data.items():
                if not isinstance(value, bool) or not isinstance(key, str):
                    continue  # (the cheap test first: this runs for every table of a study)
                info = cls.model_fields.get(key)
                if info is not None and info.annotation is int:
                    raise FieldError(
                        f"expected a whole number, not {str(value).lower()}",
                        key=key,
                        valid="a whole number",
                    )
        return data


def _optional_table(model: type[BaseModel], key: object) -> bool:
    """True if field ``key`` of ``model`` takes a component table or ``None``."""
    info = model.model_fields.get(key) if isinstance(key, str) else None
    if info is None:
        return False
    args = get_args(info.annotation)
    return NoneType in args and any(_is_model(a) for a in args)


def _is_model(annotation: Any) -> bool:
    if isinstance(annotation, type):
        return issubclass(annotation, BaseModel)
    return any(_is_model(a) for a in get_args(annotation))
