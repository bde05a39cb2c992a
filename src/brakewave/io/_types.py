"""Named, inheritable component types (vehicles, couplings) read from tables.

A type is a table of a component's keys, optionally with ``extends = "parent"``: the table is
deep-merged over its parent (nested tables merge key by key; a nested table that sets a
different ``law`` or ``kind`` than the parent's replaces it whole, since its keys belong to
another model; one that sets a different ``brake_position`` drops the parent's times that
follow the position, :data:`brakewave.components.brake.POSITION_TIMES`). Every leaf
remembers where it was written (:class:`Layered`), so that an error points at the table that
holds the offending value, whether a library entry, a ``[vehicles.X]`` table or a
``[[train]]`` override.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from pydantic import BaseModel

from brakewave.components.brake import for_position
from brakewave.errors import ScenarioError
from brakewave.io._validation import Origin, did_you_mean, validate

__all__ = ["Layered", "TypeTables", "layer", "merge"]

M = TypeVar("M", bound=BaseModel)
_DISCRIMINATORS = ("law", "kind")
_META_KEYS = ("extends",)


@dataclass(frozen=True)
class Layered:
    """A raw table and the origin of each of its leaves (by key path)."""

    data: dict[str, Any]
    origins: dict[tuple[str, ...], Origin]


def layer(table: Mapping[str, Any], origin: Origin) -> Layered:
    """A raw table whose leaves were all written in ``origin``."""
    return Layered(dict(table), {path: origin for path in _leaves(table)})


def merge(base: Layered, top: Layered) -> Layered:
    """Deep-merge ``top`` over ``base`` (see the module docstring)."""
    data = _merge_dicts(base.data, top.data)
    kept = {path: o for path, o in base.origins.items() if path in set(_leaves(data))}
    return Layered(data, kept | top.origins)


def _merge_dicts(base: Mapping[str, Any], top: Mapping[str, Any]) -> dict[str, Any]:
    merged = dict(base)
    if "brake_position" in top:  # the old position's times go: the new one's apply
        merged = dict(for_position(merged, top["brake_position"]))
    for key, value in top.items():
        old = merged.get(key)
        if isinstance(old, dict) and isinstance(value, dict) and not _retagged(old, value):
            merged[key] = _merge_dicts(old, value)
        else:
            merged[key] = value
    return merged


def _retagged(base: Mapping[str, Any], top: Mapping[str, Any]) -> bool:
    """True when ``top`` selects another model of a union than ``base`` does."""
    return any(k in top and k in base and top[k] != base[k] for k in _DISCRIMINATORS)


def _leaves(table: Mapping[str, Any], prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    paths = []
    for key, value in table.items():
        if isinstance(value, dict):
            paths += _leaves(value, (*prefix, key))
        else:
            paths.append((*prefix, key))
    return paths


@dataclass
class TypeTables(Generic[M]):
    """The types of one component kind defined in one file, with a fallback (the library).

    Attributes
    ----------
    kind : str
        ``"vehicle"`` or ``"coupling"``, for messages.
    model : type
        The component class, :class:`~brakewave.components.Vehicle` or ``Coupling``.
    tables : dict
        Raw table and origin of each type, by name.
    parent : TypeTables, optional
        Where names not defined here are looked up (the packaged library).
    section : str
        How the types are written, for messages: ``"[vehicles.*] table"``.
    """

    kind: str
    model: type[M]
    tables: dict[str, tuple[dict[str, Any], Origin]]
    parent: TypeTables[M] | None = None
    section: str = "library entry"
    _built: dict[str, M] = field(default_factory=dict, repr=False)

    def names(self) -> list[str]:
        """All names known here and in the parent."""
        inherited = self.parent.names() if self.parent is not None else []
        return list(self.tables) + [n for n in inherited if n not in self.tables]

    def knows(self, name: object) -> bool:
        """True if ``name`` is a type defined here or in the parent."""
        return isinstance(name, str) and name in self.names()

    def require(self, name: object, origin: Origin, key: str) -> str:
        """Check that ``name`` (written at ``origin.key``) names a type; return it."""
        if self.knows(name):
            return str(name)
        raise ScenarioError(
            f"unknown {self.kind} {name!r}{did_you_mean(name, self.names())}",
            file=origin.file,
            field=origin.field([key]),
            value=name,
            valid=self.choices(),
        )

    def choices(self) -> str:
        own = ", ".join(repr(n) for n in self.tables) or "none"
        if self.parent is None:
            return f"a {self.kind} of the library: {own}"
        inherited = ", ".join(repr(n) for n in self.parent.names())
        return f"a library {self.kind} ({inherited}) or a {self.section} ({own})"

    def origin_of(self, name: str) -> Origin:
        """Where the table of type ``name`` was written."""
        if name in self.tables:
            return self.tables[name][1]
        if self.parent is None:
            raise KeyError(name)
        return self.parent.origin_of(name)

    def resolve(self, name: str) -> Layered:
        """The raw table of type ``name`` with its ``extends`` chain merged in."""
        return self._resolve(name, ())

    def _resolve(self, name: str, chain: tuple[str, ...]) -> Layered:
        if name not in self.tables:
            if self.parent is None:
                raise KeyError(name)
            return self.parent.resolve(name)
        table, origin = self.tables[name]
        own = layer({k: v for k, v in table.items() if k not in _META_KEYS}, origin)
        if "extends" not in table:
            return own
        chain = (*chain, name)
        ancestor = table["extends"]
        if ancestor == name and self.parent is not None:  # shadows a library entry
            base = self.parent.resolve(self.parent.require(ancestor, origin, "extends"))
        elif ancestor in chain:
            others = sorted(set(self.tables) - set(chain))
            raise ScenarioError(
                "cyclic 'extends': " + " → ".join((*chain, ancestor)),
                file=origin.file,
                field=origin.field(["extends"]),
                value=ancestor,
                valid="a type that does not extend this one, directly or through others"
                + (
                    f" (here: {', '.join(repr(n) for n in others)}, or a library type)"
                    if others
                    else ", e.g. a library type"
                ),
            )
        else:
            base = self._resolve(self.require(ancestor, origin, "extends"), chain)
        return merge(base, own)

    def build(self, name: str, overrides: Layered | None = None) -> M:
        """The validated component of type ``name``, with optional overrides merged over it.

        The component's ``name`` is set to the type's name.
        """
        if overrides is None and name not in self.tables and self.parent is not None:
            return self.parent.build(name)
        if overrides is None and name in self._built:
            return self._built[name]
        layered = self.resolve(name)
        if overrides is not None:
            layered = merge(layered, overrides)
        origin = self.origin_of(name)
        self._check_reserved(layered, origin)
        data = {**layered.data, "name": name}
        component = validate(
            self.model, data, origin, layered.origins, _META_KEYS, reserved=("name",)
        )
        if overrides is None:
            self._built[name] = component
        return component

    def _check_reserved(self, layered: Layered, origin: Origin) -> None:
        if "name" in layered.data:
            where = layered.origins.get(("name",), origin)
            raise ScenarioError(
                f"'name' cannot be set: the name of a {self.kind} type is its table key",
                file=where.file,
                field=where.field(["name"]),
                value=layered.data["name"],
            )
