"""From pydantic validation errors to :class:`~brakewave.errors.ScenarioError`.

A component is validated from a raw table read from a file. When pydantic rejects it, the
first error is translated into one message that names the file, the field as the user wrote
it (``vehicles.heavy-coach.brake.pad_friction``, ``train[2].mass``), the value as written
(``"-30 t"``, not the converted SI float) and the valid range with its unit, read from the
field's constraints and its :class:`~brakewave.units.QuantityType` (``"> 0 kg and ≤ 1e+06 kg"``).
A check across fields that raises :class:`~brakewave.components.base.FieldError` names the
field below the component and its own valid range. A table written where a list of tables
belongs, or a value where a table belongs, gets a hint on how to write it in TOML.

Indices in field names count from 1, as the vehicles of a train do.
"""

from __future__ import annotations

import difflib
import pathlib
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from types import NoneType
from typing import Annotated, Any, Literal, TypeVar, get_args, get_origin

import annotated_types as at
from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo

from brakewave.components.base import _ALONGSIDE, FieldError, public_fields
from brakewave.errors import ScenarioError
from brakewave.units import QuantityType, si_unit_label

__all__ = [
    "Origin",
    "check_keys",
    "did_you_mean",
    "join_path",
    "scenario_error",
    "valid_range",
    "validate",
]

Path = tuple[str | int, ...]
M = TypeVar("M", bound=BaseModel)
_MISSING = object()
_RANGE_ERRORS = {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}
_BOUND_KEYS = {"gt": at.Gt, "ge": at.Ge, "lt": at.Lt, "le": at.Le}
_TABLE_ERRORS = {"model_type", "model_attributes_type"}


@dataclass(frozen=True)
class Origin:
    """Where a table was written: the file and the table's field path in it.

    Attributes
    ----------
    file : str
        The file, as shown in messages (``"<brakewave>/library/vehicles.toml"`` for packaged
        files).
    prefix : str
        Field path of the table in the file, e.g. ``"vehicles.heavy-coach"``, ``"train[2]"``;
        ``""`` for the top level.
    """

    file: str
    prefix: str = ""

    def field(self, parts: Sequence[str | int] = ()) -> str:
        """The field path of ``parts`` inside this table."""
        return join_path(self.prefix, parts)


def join_path(prefix: str, parts: Iterable[str | int]) -> str:
    """Join a table prefix and the parts of a path below it (indices count from 1)."""
    text = prefix
    for part in parts:
        if isinstance(part, int):
            text += f"[{part + 1}]"
        else:
            text = f"{text}.{part}" if text else part
    return text


def did_you_mean(word: object, choices: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest choice, or ``""`` when none is close."""
    choices = list(choices)
    matches = difflib.get_close_matches(str(word), choices, n=1, cutoff=0.6)
    matches += [c for c in choices if str(word) and str(word) in c]  # a shortened name
    return f"; did you mean {matches[0]!r}?" if matches else ""


def missing_file(path: pathlib.Path) -> str:
    """ "file not found", with the closest name among the ``.toml`` files beside it (a
    different case, a typo)."""
    try:
        near = sorted(p.name for p in path.parent.glob("*.toml") if p.is_file())
    except OSError:
        near = []
    close = [n for n in near if n.lower() == path.name.lower()]  # freight-g.toml: freight-G.toml
    hint = f"; did you mean {close[0]!r}?" if close else did_you_mean(path.name, near)
    return "file not found" + hint


def check_keys(table: Mapping[str, Any], allowed: Iterable[str], origin: Origin) -> None:
    """Raise a :class:`ScenarioError` for the first key of ``table`` not in ``allowed``."""
    allowed = list(allowed)
    for key in table:
        if key not in allowed:
            raise ScenarioError(
                f"unknown key {key!r}{did_you_mean(key, allowed)}",
                file=origin.file,
                field=origin.field([key]),
                value=table[key],
                valid="one of the keys " + ", ".join(repr(k) for k in sorted(allowed)),
            )


def validate(
    model: type[M],
    data: Mapping[str, Any],
    origin: Origin,
    origins: Mapping[tuple[str, ...], Origin] | None = None,
    extra_keys: Sequence[str] = (),
    reserved: Sequence[str] = (),
) -> M:
    """Validate ``data`` as a ``model``, translating the first error into a ScenarioError.

    Parameters
    ----------
    model : type
        The pydantic model.
    data : mapping
        The raw table, values as written in the file.
    origin : Origin
        The table being validated; errors that no entry of ``origins`` claims point here.
    origins : mapping, optional
        Where each leaf of ``data`` was written, by its path (inherited tables mix files).
    extra_keys : sequence of str
        Keys the file format adds at the top level of the table (``extends``), offered in the
        "did you mean" of an unknown key.
    reserved : sequence of str
        Top-level keys of the model that the file format sets itself (``name``), left out of
        the keys offered for an unknown key.
    """
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise scenario_error(model, data, exc, origin, origins, extra_keys, reserved) from None


def scenario_error(
    model: type[BaseModel],
    data: Mapping[str, Any],
    exc: ValidationError,
    origin: Origin,
    origins: Mapping[tuple[str, ...], Origin] | None = None,
    extra_keys: Sequence[str] = (),
    reserved: Sequence[str] = (),
) -> ScenarioError:
    """The :class:`ScenarioError` of pydantic's ``exc``, raised validating ``data`` as a
    ``model``: its first error (an unknown key first) in words (arguments: :func:`validate`;
    :class:`~brakewave.components.base.Component` uses it for the models built in Python)."""
    errors = exc.errors()
    # An unknown key is most often a misspelt one, whose absence gives the other errors.
    error = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    top_keys = [k for k in public_fields(model) if k not in reserved] + list(extra_keys)
    return _translate(model, data, error, origin, origins or {}, top_keys)


def _translate(
    model: type[BaseModel],
    data: Mapping[str, Any],
    error: Mapping[str, Any],
    origin: Origin,
    origins: Mapping[tuple[str, ...], Origin],
    top_keys: Sequence[str],
) -> ScenarioError:
    """Build the ScenarioError of one pydantic error (see :func:`validate`)."""
    cause = error.get("ctx", {}).get("error")
    field_error = cause if isinstance(cause, FieldError) else None
    key, field_valid = (), None
    if field_error is not None:
        key, field_valid = _blamed(field_error, tuple(error["loc"]), model, origin, origins)
    loc = tuple(error["loc"]) + key
    parts, info, parent = _walk(model, loc)
    where = _origin_of(parts, origins, origin)
    raw = _lookup(data, parts)
    value = None if raw is _MISSING or isinstance(raw, dict) or _holds_models(raw) else raw
    kind = error["type"]
    if kind == "extra_forbidden":
        allowed = public_fields(parent) if parent is not None else []
        if len(parts) == 1:
            allowed = list(top_keys)
        key = parts[-1]
        message = f"unknown key {key!r}{did_you_mean(key, allowed)}"
        valid = "one of the keys " + ", ".join(repr(k) for k in sorted(allowed))
    elif kind == "missing":
        message, valid = "missing required key", _describe(info)
    elif kind in _RANGE_ERRORS:
        message, valid = "value out of range", _describe(info) or _ctx_range(error, info)
    elif kind in ("too_short", "too_long"):
        message, valid = _length_hint(error, info)
    elif kind == "list_type" and info is not None:
        message, valid = _list_hint(info, where.field(parts), raw)
    elif kind in _TABLE_ERRORS and info is not None:
        message, valid = _table_hint(info, where.field(parts), parts)
    elif field_error is not None:
        message, valid = str(field_error), field_valid
    else:
        message = str(error["msg"]).removeprefix("Value error, ")
        valid = None if kind == "value_error" and value is None else _describe(info)
    return ScenarioError(
        message, file=where.file, field=where.field(parts), value=value, valid=valid
    )


def _blamed(
    field_error: FieldError,
    loc: Path,
    model: type[BaseModel],
    origin: Origin,
    origins: Mapping[tuple[str, ...], Origin],
) -> tuple[Path, str | None]:
    """The (key, valid) of a :class:`FieldError` to name: of its key and its alternatives,
    the first written in the file being read (``origin``), else its key."""
    candidates = [(field_error.key, field_error.valid)]
    candidates += [((k,), v) for k, v in field_error.alternatives]
    for key, valid in candidates:
        parts = _walk(model, loc + key)[0]
        if _origin_of(parts, origins, origin).file == origin.file:
            return key, valid
    return candidates[0]


def _ctx_range(error: Mapping[str, Any], info: FieldInfo | None) -> str | None:
    """The bound pydantic reports in a range error, in words (for constraints that
    :func:`_describe` does not see, such as those of list items)."""
    ctx = error.get("ctx", {})
    bounds = [cls(**{key: ctx[key]}) for key, cls in _BOUND_KEYS.items() if key in ctx]
    units = _units(info)
    return valid_range(bounds, units[0] if units else "") or None


def _list_hint(info: FieldInfo, field: str, raw: object) -> tuple[str, str]:
    """Message and valid text of a list field given something else (often a single table)."""
    models = _models_in(info.annotation)
    if not models:
        return "expected a list", "a list [a, b, ...]"
    noun = _noun(models[0])
    if isinstance(raw, dict):
        message = f"expected an array of tables, not a single table [{field}]"
    else:
        message = "expected an array of tables"
    return message, f"write [[{field}]] for each {noun}"


def _table_hint(info: FieldInfo, field: str, parts: Path) -> tuple[str, str | None]:
    """Message and valid text of a table field given a plain value (``wsp = true``)."""
    models = _models_in(info.annotation)
    if not models:
        return "expected a table", None
    header = f"[[{field.rsplit('[', 1)[0]}]]" if parts and isinstance(parts[-1], int) else None
    header = header or f"[{field}]"
    tags = _tags(info)
    if tags:
        keys = f"{info.discriminator} = one of {tags} and that kind's keys"
    else:
        keys = "the keys " + ", ".join(repr(k) for k in public_fields(models[0]))
    valid = f"a table {header} with {keys}"
    if _allows_none(info.annotation) and not isinstance(parts[-1], int):
        valid += f", or 'none' for no {parts[-1]}"
    return f"{field.rsplit('.', 1)[-1]} must be a table, not a value", valid


def _noun(model: type[BaseModel]) -> str:
    """What one table of ``model`` is called in a hint: the last word of the class name
    (``CommandStep`` → ``"step"``, ``AdhesionSection`` → ``"section"``)."""
    words = re.findall(r"[A-Z][a-z0-9]*", model.__name__)
    return words[-1].lower() if words else "entry"


def _allows_none(annotation: Any) -> bool:
    """True if ``annotation`` is an optional type (``X | None``)."""
    return NoneType in get_args(annotation)


def _units(info: FieldInfo | None) -> list[str]:
    """The SI unit of a quantity field (also ``quantity | None``) as ``[unit]``; ``[]`` if the
    field is not a quantity (``""`` is the unit of a dimensionless quantity)."""
    if info is None:
        return []
    units = [m.unit for m in info.metadata if isinstance(m, QuantityType)]
    return units + _nested_units(info.annotation)


def _nested_units(annotation: Any) -> list[str]:
    """The units of the quantity types inside ``annotation`` (``Annotated`` in a union)."""
    if get_origin(annotation) is Annotated:
        return [m.unit for m in annotation.__metadata__ if isinstance(m, QuantityType)]
    return [unit for arg in get_args(annotation) for unit in _nested_units(arg)]


def _base_type(annotation: Any) -> Any:
    """``annotation`` without ``| None`` and ``Annotated`` (``float | None`` → ``float``)."""
    args = [a for a in get_args(annotation) if a is not NoneType]
    if _allows_none(annotation) and len(args) == 1:
        annotation = args[0]
    if get_origin(annotation) is Annotated:
        annotation = get_args(annotation)[0]
    return annotation


def _walk(
    model: type[BaseModel], loc: Path
) -> tuple[Path, FieldInfo | None, type[BaseModel] | None]:
    """Follow a pydantic error location through the model classes.

    Returns the path as the user wrote it (discriminator tags dropped), the field's info and
    the model holding the last part (``None`` where the location leaves the models).
    """
    parts: list[str | int] = []
    info: FieldInfo | None = None
    holder: type[BaseModel] | None = None
    candidates: list[type[BaseModel]] = [model]
    for segment in loc:
        if isinstance(segment, int):
            parts.append(segment)
            continue
        tagged = _by_tag(candidates, info, segment)
        if tagged is not None:
            candidates = [tagged]
            continue
        holder = candidates[0] if len(candidates) == 1 else None
        info = holder.model_fields.get(segment) if holder is not None else None
        candidates = _models_in(info.annotation) if info is not None else []
        parts.append(segment)
    return tuple(parts), info, holder


def _by_tag(
    candidates: list[type[BaseModel]], info: FieldInfo | None, segment: str
) -> type[BaseModel] | None:
    """The member of a discriminated union whose tag is ``segment``, if any."""
    if len(candidates) < 2 or info is None or not isinstance(info.discriminator, str):
        return None
    for candidate in candidates:
        tag_field = candidate.model_fields.get(info.discriminator)
        if tag_field is not None and tag_field.default == segment:
            return candidate
    return None


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The pydantic models inside a type annotation (through unions, optionals, tuples)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [model for arg in get_args(annotation) for model in _models_in(arg)]


def _origin_of(parts: Path, origins: Mapping[tuple[str, ...], Origin], default: Origin) -> Origin:
    """The origin of the deepest written leaf on ``parts`` (``default`` if none)."""
    keys = tuple(p for p in parts if isinstance(p, str))
    for length in range(len(keys), 0, -1):
        if keys[:length] in origins:
            return origins[keys[:length]]
    return default


def _lookup(data: Any, parts: Path) -> Any:
    """The raw value at ``parts`` in ``data``, or ``_MISSING`` (through the fields of the
    components and the tuples that Python gives where a file writes tables and lists)."""
    for part in parts:
        if (
            isinstance(part, str)
            and isinstance(data, BaseModel)
            and part in type(data).model_fields
        ):
            data = getattr(data, part)
            continue
        in_list = isinstance(part, int) and isinstance(data, list | tuple) and part < len(data)
        in_table = isinstance(part, str) and isinstance(data, dict) and part in data
        if not (in_list or in_table):
            return _MISSING
        data = data[part]
    return data


def _holds_models(value: Any) -> bool:
    """True for a component, or a list of them, given in Python: shown by its field path,
    not its repr of every parameter."""
    if isinstance(value, list | tuple):
        return any(_holds_models(item) for item in value)
    return isinstance(value, BaseModel)


def _length_hint(error: Mapping[str, Any], info: FieldInfo | None) -> tuple[str, str]:
    """Message and valid range of a list with too few or too many items."""
    metadata = info.metadata if info is not None else ()
    low = next((m.min_length for m in metadata if getattr(m, "min_length", None)), None)
    high = next((m.max_length for m in metadata if getattr(m, "max_length", None)), None)
    actual = error.get("ctx", {}).get("actual_length")
    if error["type"] == "too_short":
        message = f"too few items ({actual}), at least {low}"
    else:
        message = f"too many items ({actual}), at most {high}"
    if low is not None and high is not None:
        count = f"{low} … {high} items"
    elif low is not None:
        count = f"at least {low} item{'s' if low > 1 else ''}"
    else:
        count = f"at most {high} items"
    item = _describe(info)
    return message, f"a list of {count}" + (f", each {item}" if item else "")


def _describe(info: FieldInfo | None) -> str | None:
    """The valid values of a field in words, e.g. ``"> 0 kg and ≤ 1e+06 kg"``."""
    if info is None:
        return None
    annotation = _base_type(info.annotation)
    if get_origin(annotation) is Literal:
        return "one of " + ", ".join(repr(arg) for arg in get_args(annotation))
    if annotation is bool:
        return "true or false"
    units = _units(info)
    bounds = valid_range(info.metadata, units[0] if units else "")
    if annotation is int:
        return "an integer" + (f" {bounds}" if bounds else "")
    if units:
        return bounds or f"a quantity in {si_unit_label(units[0])}"
    if annotation is float:
        return bounds or "a number"
    if annotation is str:
        return "a string"
    tags = _tags(info)
    return f"a table with {info.discriminator} = one of {tags}" if tags else None


def _tags(info: FieldInfo) -> str:
    """The tags of a discriminated-union field, e.g. ``"'none', 'davis', 'specific'"``."""
    if not isinstance(info.discriminator, str):
        return ""
    tags = [m.model_fields[info.discriminator].default for m in _models_in(info.annotation)]
    return ", ".join(repr(tag) for tag in tags)


def valid_range(metadata: Iterable[object], unit: str) -> str:
    """The bounds in ``metadata`` (annotated-types constraints) in words, with the unit.

    >>> valid_range([at.Ge(ge=0.0), at.Le(le=1.0)], "")
    '0 … 1'
    >>> valid_range([at.Gt(gt=0.0), at.Le(le=1.0e6)], "kg")
    '> 0 kg and ≤ 1e+06 kg (> 0 t and ≤ 1000 t)'
    >>> valid_range([at.Ge(ge=0.0), at.Le(le=5.0e5)], "Pa")
    '0 … 500000 Pa (0 … 5 bar)'
    """
    text = _bounds(metadata, unit, 1.0)
    alongside = _ALONGSIDE.get(unit)
    if alongside is None or not text:
        return text
    label, factor = alongside
    usual = _bounds(metadata, label, factor)
    return f"{text} ({usual})" if usual else text


def _bounds(metadata: Iterable[object], unit: str, factor: float) -> str:
    """The bounds of :func:`valid_range` in ``unit``, an SI unit's ``factor`` in size."""
    suffix = f" {unit}" if unit else ""
    lower = [(">", m.gt / factor) for m in metadata if isinstance(m, at.Gt)]
    lower += [("≥", m.ge / factor) for m in metadata if isinstance(m, at.Ge)]
    upper = [("<", m.lt / factor) for m in metadata if isinstance(m, at.Lt)]
    upper += [("≤", m.le / factor) for m in metadata if isinstance(m, at.Le)]
    if len(lower) == 1 and len(upper) == 1 and lower[0][0] == "≥" and upper[0][0] == "≤":
        return f"{lower[0][1]:g} … {upper[0][1]:g}{suffix}"
    return " and ".join(f"{op} {bound:g}{suffix}" for op, bound in lower + upper)
