"""Field paths of a study: which scenario value a variation changes.

Syntax
------
A path names one field of the resolved :class:`~brakewave.scenario.Scenario` (the keys of
its classes, as in the scenario-file docs), from the top, joined by dots::

    initial_speed
    brake_command.position
    solver.tolerance
    track.gradient
    train.vehicles[3].mass              vehicle 3 (vehicles and couplings count from 1)
    train.vehicles[*].brake.pad_friction   every vehicle
    train.vehicles[2-21].mass           vehicles 2 to 21 (both included): the wagons behind a
                                        locomotive
    train.couplings[*].buffers.stiffness_1
    train.vehicles[*].distributor.filling_time

``[k]`` picks item k (from 1) of a list, ``[j-k]`` items j to k, ``[*]`` every item. A path
with ``[*]`` or ``[j-k]`` matches several values (:func:`locations`); the values are set alike
or, for random draws with ``per_item = true``, one each.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, get_args

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from brakewave.components.base import public_fields
from brakewave.components.brake import POSITION_TIMES, for_position
from brakewave.errors import ScenarioError
from brakewave.io._validation import did_you_mean
from brakewave.scenario import Scenario
from brakewave.units import QuantityType

__all__ = ["FieldPath", "Location", "locations", "parse_path", "set_values", "show_location"]

_SEGMENT = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\*|[0-9]+(?:-[0-9]+)?)\])?$")

#: One concrete location: keys and 0-based list indices into a scenario dump.
Location = tuple[str | int, ...]


@dataclass(frozen=True)
class FieldPath:
    """A parsed field path.

    Attributes
    ----------
    text : str
        The path as written.
    parts : tuple
        Keys (str), 0-based indices (int), ``"*"`` for every item and 0-based ``range``
        objects for ``[j-k]``.
    unit : str or None
        SI unit of the field when it holds a quantity (``""`` for a fraction), else None.
    numeric : bool
        True if the field holds a number (quantity, float or int).

    Plain data only, so that a study pickles to worker processes.
    """

    text: str
    parts: tuple[str | int | range, ...]
    unit: str | None
    numeric: bool

    @property
    def many(self) -> bool:
        """Whether the path can match several values (``[*]`` or ``[j-k]``)."""
        return any(part == "*" or isinstance(part, range) for part in self.parts)


def parse_path(text: object, file: str, field: str) -> FieldPath:
    """Parse ``text`` (written at ``file``, ``field``) into a :class:`FieldPath`.

    Raises
    ------
    ScenarioError
        For a malformed path or one that names no field of a scenario.
    """
    if not isinstance(text, str) or not text:
        raise ScenarioError("expected a field path", file=file, field=field, value=text)
    parts: list[str | int] = []
    for segment in text.split("."):
        match = _SEGMENT.match(segment)
        if match is None:
            raise ScenarioError(
                f"malformed path segment {segment!r}",
                file=file,
                field=field,
                value=text,
                valid="keys joined by '.', a list item as name[k] (k from 1) or name[*]",
            )
        name, index = match.groups()
        parts.append(name)
        if index is None:
            continue
        if index == "*":
            parts.append("*")
        elif "-" in index:
            first, last = (int(k) for k in index.split("-"))
            if not 1 <= first <= last:
                raise ScenarioError(
                    f"empty or reversed range [{index}] in {segment!r}",
                    file=file,
                    field=field,
                    value=text,
                    valid="[j-k] with 1 ≤ j ≤ k (items j to k, both included)",
                )
            parts.append(range(first - 1, last))
        else:
            parts.append(int(index) - 1)
    info = _field_info(parts, text, file, field)
    unit = _unit(info)
    numeric = unit is not None or info.annotation in (float, int)
    return FieldPath(text, tuple(parts), unit, numeric)


def _field_info(parts: Sequence[str | int], text: str, file: str, field: str) -> FieldInfo:
    """The pydantic field at the end of ``parts``, walking from :class:`Scenario`."""
    candidates: list[type[BaseModel]] = [Scenario]
    info: FieldInfo | None = None
    for part in parts:
        if not isinstance(part, str) or part == "*":
            continue
        holders = [m for m in candidates if part in public_fields(m)]
        if not holders:
            keys = sorted({k for m in candidates for k in public_fields(m)})
            raise ScenarioError(
                f"no field {part!r} in this path{did_you_mean(part, keys)}",
                file=file,
                field=field,
                value=text,
                valid="one of " + ", ".join(repr(k) for k in keys) if keys else None,
            )
        info = holders[0].model_fields[part]
        candidates = _models_in(info.annotation)
    if info is None or candidates:
        raise ScenarioError(
            "the path must end on a value, not a table", file=file, field=field, value=text
        )
    return info


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The pydantic models inside an annotation (through unions, optionals, tuples)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [model for arg in get_args(annotation) for model in _models_in(arg)]


def _unit(info: FieldInfo) -> str | None:
    units = [m.unit for m in info.metadata if isinstance(m, QuantityType)]
    return units[0] if units else None


def locations(data: Mapping[str, Any], path: FieldPath, file: str, field: str) -> list[Location]:
    """Every concrete location of ``path`` in the scenario dump ``data`` (``[*]`` expanded).

    Raises
    ------
    ScenarioError
        If an index is outside its list or the path passes through an absent table (an
        unbraked vehicle's ``brake``).
    """
    found: list[Location] = [()]
    for part in path.parts:
        expanded: list[Location] = []
        for location in found:
            node = _get(data, location)
            if node is None:
                raise ScenarioError(
                    f"the path passes through an absent table at {show_location(location)}",
                    file=file,
                    field=field,
                    value=path.text,
                )
            where = show_location(location)
            item = part == "*" or isinstance(part, int | range)
            if item != isinstance(node, list):  # an index into a table, a key into a list
                raise ScenarioError(
                    f"{where} is {'not ' if item else ''}a list: "
                    + ("only a list takes [k], [j-k] or [*]" if item else "pick its items with "
                       "[k], [j-k] or [*]"),
                    file=file,
                    field=field,
                    value=path.text,
                )  # fmt: skip
            if part == "*":
                expanded += [(*location, k) for k in range(len(node))]
            elif isinstance(part, range):
                if part.stop > len(node):
                    raise ScenarioError(
                        f"range [{part.start + 1}-{part.stop}] beyond the end at {where}",
                        file=file,
                        field=field,
                        value=path.text,
                        valid=f"items within 1 … {len(node)}",
                    )
                expanded += [(*location, k) for k in part]
            elif isinstance(part, int) and not 0 <= part < len(node):
                raise ScenarioError(
                    f"index out of range at {where}",
                    file=file,
                    field=field,
                    value=path.text,
                    valid=f"1 … {len(node)}",
                )
            else:
                expanded.append((*location, part))
        found = expanded
    return found


def _get(data: Any, location: Location) -> Any:
    for part in location:
        data = data[part]
    return data


def show_location(location: Location) -> str:
    """A concrete location as a path, items counted from 1 (``train.vehicles[5].mass``)."""
    text = ""
    for part in location:
        text += f"[{part + 1}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text or "the top"


def set_values(data: Any, assignments: Sequence[tuple[Location, Any]]) -> Any:
    """A copy of ``data`` with each ``(location, value)`` set; untouched branches are shared,
    not copied (``data`` itself is not modified). Setting another ``brake_position`` drops the
    distributor's times of the old position that the variant does not set itself
    (:data:`~brakewave.components.brake.POSITION_TIMES`), as ``extends`` does."""
    assigned = {tuple(location) for location, _ in assignments}
    for location, value in assignments:
        if location and location[-1] == "brake_position":
            data = _change_position(data, tuple(location), value, assigned)
        data = _set(data, location, value)
    return data


def _change_position(data: Any, location: Location, value: Any, assigned: set) -> Any:
    """``data`` without the position's times beside ``location`` if ``value`` changes it."""
    parent = location[:-1]
    table = _get(data, parent)
    if not isinstance(table, Mapping):
        return data
    given = tuple(k for k in POSITION_TIMES if (*parent, k) in assigned)
    retimed = for_position(dict(table), value, keep=given)
    return _set(data, parent, retimed) if len(retimed) < len(table) else data


def _get(node: Any, location: Location) -> Any:
    for head in location:
        node = node[head]
    return node


def _set(node: Any, location: Location, value: Any) -> Any:
    if not location:
        return value
    head, rest = location[0], location[1:]
    if isinstance(node, Mapping):
        return {**node, head: _set(node[head], rest, value)}
    items = list(node)
    items[head] = _set(items[head], rest, value)
    return items
