"""The packaged library: vehicles, couplings and the founding cases.

The library is a set of TOML files shipped in ``brakewave/library/`` and read with
:mod:`importlib.resources` (no network, no working-directory dependence):

- ``vehicles.toml``: one table per vehicle type, keyed by its name, holding the keys of
  :class:`~brakewave.components.Vehicle` (nested ``brake``, ``distributor``, ``resistance``
  tables), plus ``extends`` to inherit from another entry;
- ``couplings.toml``: the same for :class:`~brakewave.components.Coupling` (nested ``buffers``
  and ``draw_gear`` tables);
- ``cases/NAME.toml``: ready-to-run scenario files (format: :mod:`brakewave.io.scenario_file`).

Every vehicle and coupling entry must have a ``description`` and a ``source`` citing where
each value comes from. Library files are validated like user files: an error names the
packaged file (``<brakewave>/library/vehicles.toml``) and the entry's field.
"""

from __future__ import annotations

import tomllib
from functools import lru_cache
from importlib.resources import files
from importlib.resources.abc import Traversable
from typing import Any

from brakewave.components import Coupling, Vehicle
from brakewave.errors import ScenarioError
from brakewave.io._types import TypeTables
from brakewave.io._validation import Origin, did_you_mean

__all__ = [
    "CASE_PREFIX",
    "LIBRARY_LABEL",
    "case_file",
    "coupling_library",
    "list_cases",
    "list_couplings",
    "list_vehicles",
    "load_coupling",
    "load_vehicle",
    "parse_toml",
    "vehicle_library",
]

LIBRARY_LABEL = "<brakewave>/library"
"""How packaged files are named in messages and in ``Scenario.source_file``."""
CASE_PREFIX = f"{LIBRARY_LABEL}/cases/"
_REQUIRED_KEYS = ("description", "source")


def parse_toml(text: str, file: str) -> dict[str, Any]:
    """Parse TOML ``text`` read from ``file``; a syntax error becomes a ScenarioError. A
    byte-order mark, which some Windows editors write, is skipped."""
    try:
        return tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"invalid TOML: {exc}", file=file) from None


def _library_dir() -> Traversable:
    return files("brakewave") / "library"


def _read_library_file(name: str) -> tuple[dict[str, Any], str]:
    """Parse a packaged library file; return its content and its label."""
    label = f"{LIBRARY_LABEL}/{name}"
    return parse_toml((_library_dir() / name).read_text(encoding="utf-8"), label), label


def _entries(document: dict[str, Any], file: str) -> dict[str, tuple[dict[str, Any], Origin]]:
    """The entries of a vehicle or coupling library file, each checked for its citations."""
    entries = {}
    for name, table in document.items():
        origin = Origin(file, name)
        if not isinstance(table, dict):
            raise ScenarioError("expected a table", file=file, field=name, value=table)
        for key in _REQUIRED_KEYS:
            if key not in table or not isinstance(table[key], str) or not table[key].strip():
                raise ScenarioError(
                    f"every library entry needs a {key!r} string",
                    file=file,
                    field=origin.field([key]),
                    valid="a non-empty string",
                )
        entries[name] = (table, origin)
    return entries


@lru_cache(maxsize=1)
def vehicle_library() -> TypeTables[Vehicle]:
    """The packaged vehicle types (``library/vehicles.toml``)."""
    document, label = _read_library_file("vehicles.toml")
    return TypeTables("vehicle", Vehicle, _entries(document, label))


@lru_cache(maxsize=1)
def coupling_library() -> TypeTables[Coupling]:
    """The packaged coupling types (``library/couplings.toml``)."""
    document, label = _read_library_file("couplings.toml")
    return TypeTables("coupling", Coupling, _entries(document, label))


def _unknown(kind: str, name: object, names: list[str]) -> ScenarioError:
    return ScenarioError(
        f"unknown {kind} {name!r}{did_you_mean(name, names)}",
        value=name,
        valid=f"one of the packaged {kind}s: " + ", ".join(repr(n) for n in names),
    )


def load_vehicle(name: str) -> Vehicle:
    """The packaged vehicle type ``name`` (see :func:`list_vehicles`).

    Raises
    ------
    ScenarioError
        If there is no such vehicle (with a "did you mean"), or the entry is invalid.
    """
    tables = vehicle_library()
    if not tables.knows(name):
        raise _unknown("vehicle", name, tables.names())
    vehicle = tables.build(name)
    where = tables.resolve(name).origins.get(("coupling",), tables.origin_of(name))
    coupling_library().require(vehicle.coupling, where, "coupling")
    return vehicle


def load_coupling(name: str) -> Coupling:
    """The packaged coupling type ``name`` (see :func:`list_couplings`).

    Raises
    ------
    ScenarioError
        If there is no such coupling (with a "did you mean"), or the entry is invalid.
    """
    tables = coupling_library()
    if not tables.knows(name):
        raise _unknown("coupling", name, tables.names())
    return tables.build(name)


def list_vehicles() -> list[tuple[str, str]]:
    """The packaged vehicle types as ``(name, description)`` pairs, in file order."""
    return [(name, load_vehicle(name).description) for name in vehicle_library().names()]


def list_couplings() -> list[tuple[str, str]]:
    """The packaged coupling types as ``(name, description)`` pairs, in file order."""
    return [(name, load_coupling(name).description) for name in coupling_library().names()]


def _case_names() -> list[str]:
    cases = _library_dir() / "cases"
    return sorted(p.name.removesuffix(".toml") for p in cases.iterdir() if p.name.endswith(".toml"))


def list_cases() -> list[tuple[str, str]]:
    """The packaged cases as ``(name, description)`` pairs, sorted by name."""
    pairs = []
    for name in _case_names():
        text, label = case_file(name)
        document = parse_toml(text, label)
        description = document.get("description", "")
        pairs.append((name, str(description)))
    return pairs


def case_file(name: str) -> tuple[str, str]:
    """The text of the packaged case ``name`` and its label.

    The label, ``<brakewave>/library/cases/NAME.toml``, names the case in messages.

    Raises
    ------
    ScenarioError
        If there is no such case: the message lists the cases, with a "did you mean".
    """
    names = _case_names()
    if name not in names:
        raise ScenarioError(
            f"unknown case {name!r}{did_you_mean(name, names)}",
            value=name,
            valid="a packaged case (" + ", ".join(repr(n) for n in names) + ") or the path "
            "of a scenario file (.toml)",
        )
    text = (_library_dir() / "cases" / f"{name}.toml").read_text(encoding="utf-8")
    return text, f"{CASE_PREFIX}{name}.toml"
