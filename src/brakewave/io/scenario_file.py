"""Scenario files: a train, a brake command and the conditions of one simulation, in TOML.

Format
------
A scenario file is a TOML document. Quantities are a number in SI units (``mass = 30000``) or
a string with a unit read by pint (``"30 t"``, ``"250 km/h"``, ``"245 mm"``, ``"3.8 bar"``,
``"5 permille"``, ``"60 %"``). Every key is checked: an unknown key is an error with a
"did you mean". Defaults are those of the model classes named below. This docstring is an
overview; ``docs/scenario-files.md`` is the full reference, with every key's unit, default,
valid range and source, the vehicle library and the packaged cases.

.. code-block:: toml

    name = "coaches-10x30t"
    description = "10 coaches of 30 t, emergency brake from 250 km/h"
    source = "Cruceanu et al. (WSEAS), case 1"
    initial_speed = "250 km/h"
    running_resistance = false
    seed = 0

    [brake_command]
    kind = "emergency"
    time = "0 s"
    position = 1
    propagation_speed = "250 m/s"

    [track]
    gradient = "0 permille"

    [solver]
    tolerance = 1e-6

    [[train]]
    vehicle = "coach-26m-disc"
    count = 10
    mass = "30 t"

    [vehicles.heavy-coach]
    extends = "coach-26m-disc"
    mass = "50 t"
    [vehicles.heavy-coach.brake]
    pad_friction = 0.38

    [couplings.soft-buffers]
    extends = "uic-buffers-110mm-screw-coupling"
    [couplings.soft-buffers.buffers]
    stiffness_1 = "1.0 MN/m"

Top-level keys
~~~~~~~~~~~~~~
``name`` : str, optional
    Name of the scenario; default the file name without ``.toml``.
``description`` : str, optional
    One line saying what the scenario is.
``source`` : str, optional
    Where the scenario comes from (paper, report); documentation only, not stored on the
    :class:`~brakewave.scenario.Scenario`.
``initial_speed`` : quantity, required
    Speed of the whole train when the simulation starts [m/s], e.g. ``"250 km/h"``.
``running_resistance`` : bool, optional
    Include the vehicles' running resistance (``false``: the founding paper's first
    approximation).
``seed`` : int, optional
    Seed of every random draw [-].
``[brake_command]`` : table, optional
    Keys of :class:`~brakewave.scenario.BrakeCommand`: ``kind`` (``"emergency"``, the
    default, or ``"schedule"``), ``time`` [s] (of the emergency command), ``position``
    (vehicle holding the driver's brake valve, 1 = front; at most the number of vehicles),
    ``propagation_speed`` [m/s] (emergency wave), ``service_propagation_speed`` [m/s]
    (service and release wave), ``transmission`` (``"pneumatic"`` or ``"ep"``: every
    distributor at once) and ``ep_delay`` [s]. With ``kind = "schedule"`` the
    ``[[brake_command.schedule]]`` tables (:class:`~brakewave.scenario.CommandStep`, in time
    order) give the driver's commands: ``time`` [s], ``action`` (``"emergency"``,
    ``"service"`` or ``"release"``), ``reduction`` [Pa] (the brake-pipe reduction reached by
    a service step, or that remains after a release) and ``rate`` [Pa/s] (of a service
    step's brake-pipe drop; below the distributor's ``insensitivity_rate`` it does not
    brake).
``[track]`` : table, optional
    Keys of :class:`~brakewave.components.Track`: ``gradient`` [-] (``"5 permille"``,
    positive uphill) or ``[track.profile]`` with lists ``position`` [m] and ``gradient`` [-];
    and ``[track.adhesion]`` (:class:`~brakewave.components.Adhesion`: ``mean`` [-],
    ``scatter`` [-], ``correlation_time`` [s] or ``correlation_distance`` [m], and up to 8
    ``[[track.adhesion.sections]]``, in order along the track, with ``start`` [m], ``end``
    [m] and ``factor`` [-]), the wheel–rail adhesion that limits the friction brake of
    vehicles with ``[wsp]``.
``[solver]`` : table, optional
    Keys of :class:`~brakewave.scenario.SolverSettings`: ``engine`` (``"fast"`` or
    ``"scipy"``), ``tolerance`` [-], ``max_time`` [s], ``output_step`` [s], ``max_steps`` [-].
``[[train]]`` : array of tables, required
    The composition, front to rear, one table per group of identical vehicles (below).
``[vehicles.NAME]`` : tables, optional
    Vehicle types local to the scenario (below).
``[couplings.NAME]`` : tables, optional
    Coupling types local to the scenario (below).

``[[train]]`` entries
~~~~~~~~~~~~~~~~~~~~~
``vehicle`` : str, required
    A vehicle type: a ``[vehicles.NAME]`` table of this file or a library vehicle
    (:func:`brakewave.io.list_vehicles`); a local table shadows a library entry of that name.
``count`` : int, optional
    Number of consecutive vehicles of this entry, 1 … 1000 (``MAX_VEHICLES`` in the whole
    train); default 1.
``mass``, ``load`` : quantity, optional
    Override the type's vehicle mass and payload [kg] for this entry.
``coupling`` : str, optional
    Override the type's ``coupling`` for this entry: the coupling behind each of its
    vehicles, a ``[couplings.NAME]`` table or a library coupling.

The coupling between vehicles j and j + 1 is the one named by vehicle j's ``coupling``. A train
of one vehicle has no coupling. Error messages name entries ``train[k]``, k counted from 1.

Vehicle and coupling types
~~~~~~~~~~~~~~~~~~~~~~~~~~
A ``[vehicles.NAME]`` table holds the keys of :class:`~brakewave.components.Vehicle`
(``mass``, ``load``, ``rotating_mass_fraction``, ``length``, ``axles``, ``coupling``,
``description``, ``source`` and the tables ``[brake]`` (``kind = "disc"``,
:class:`~brakewave.components.DiscBrake`, or ``kind = "block"``,
:class:`~brakewave.components.BlockBrake`; ``brake = "none"`` for an unbraked vehicle),
``[distributor]`` (:class:`~brakewave.components.Distributor`, with an optional
``[distributor.table]`` :class:`~brakewave.components.FillingTable`), ``[wsp]``
(:class:`~brakewave.components.WheelSlideProtection`), ``[track_brake]``
(:class:`~brakewave.components.TrackBrake`) or ``[eddy_current_brake]``
(:class:`~brakewave.components.brake.EddyCurrentBrake`); ``"none"`` for any of these three
removes one inherited through ``extends``), and ``[resistance]``
(``law = "none"``, ``"davis"`` or ``"specific"``: :class:`~brakewave.components.NoResistance`,
:class:`~brakewave.components.Davis`, :class:`~brakewave.components.Specific`)). A
``[couplings.NAME]`` table holds the keys of :class:`~brakewave.components.Coupling`
(``damping``, ``transition_stroke``, ``description``, ``source`` and the tables ``[buffers]``
and ``[draw_gear]`` of :class:`~brakewave.components.CouplingSide`).

``extends = "PARENT"`` (a table of the same section or a library entry) inherits the
parent's values: the table is deep-merged over the parent's, so it states only what differs.
A nested table that sets another ``law`` (or ``kind``) than the parent's replaces the parent's
table whole. ``name`` cannot be set: a type's name is its table key, and becomes the
component's ``name``. Every type is validated as it is resolved, so an error names the table
that holds the offending value (``vehicles.heavy-coach.brake.pad_friction``, the library
entry, or ``train[2].mass``). Types that no ``[[train]]`` entry uses are validated too.

Errors
------
Every mistake raises :class:`~brakewave.errors.ScenarioError`, whose message reads
``FILE, field 'FIELD': WHAT (got VALUE); valid: RANGE``.
"""

from __future__ import annotations

from os import PathLike
from pathlib import Path
from typing import Any

import numpy as np

from brakewave.components import Coupling, Vehicle
from brakewave.errors import ScenarioError
from brakewave.io._types import TypeTables, layer
from brakewave.io._validation import Origin, check_keys, missing_file, validate
from brakewave.io.library import (
    CASE_PREFIX,
    case_file,
    coupling_library,
    list_cases,
    parse_toml,
    vehicle_library,
)
from brakewave.scenario import Scenario
from brakewave.train import MAX_VEHICLES, Train

__all__ = [
    "load_scenario",
    "parse_scenario",
    "scenario_from_document",
    "train_from_entries",
]

_SCENARIO_KEYS = (
    "name",
    "description",
    "source",
    "initial_speed",
    "running_resistance",
    "seed",
    "brake_command",
    "track",
    "solver",
)
_TOP_KEYS = (*_SCENARIO_KEYS, "train", "vehicles", "couplings")
_OVERRIDES = ("mass", "load", "coupling")
_ENTRY_KEYS = ("vehicle", "count", *_OVERRIDES)


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load a packaged case by name or a scenario file by path.

    Parameters
    ----------
    name_or_path : str or Path
        A packaged case (``"coaches-10x30t"``, see :func:`brakewave.io.list_cases`; its
        ``source_file`` label ``"<brakewave>/library/cases/coaches-10x30t.toml"`` works too)
        or the path of a TOML scenario file (format: this module's docstring). A string is
        taken as a path when it ends with ``.toml``, holds a path separator or names an
        existing file or directory (a directory is an error: "not a file").

    Returns
    -------
    Scenario
        The validated scenario; ``source_file`` is the path, or the label of the case.

    Raises
    ------
    ScenarioError
        For an unknown case, a missing or unreadable file, or any invalid content.
    """
    if not isinstance(name_or_path, str | PathLike):
        raise TypeError(
            "load_scenario() takes a packaged case's name (brakewave cases lists them) or a "
            f"scenario file's path; got {type(name_or_path).__name__}"
        )
    if isinstance(name_or_path, str) and not _is_path(name_or_path):
        text, label = case_file(name_or_path)
        return parse_scenario(text, file=label, default_name=name_or_path)
    if isinstance(name_or_path, str) and name_or_path.startswith(CASE_PREFIX):
        name = name_or_path.removeprefix(CASE_PREFIX).removesuffix(".toml")
        text, label = case_file(name)
        return parse_scenario(text, file=label, default_name=name)
    path = Path(name_or_path)
    return parse_scenario(_read_file(path), file=str(path), default_name=path.stem)


def _is_path(text: str) -> bool:
    """True if ``text`` reads as a file path rather than a case name."""
    return text.endswith(".toml") or "/" in text or "\\" in text or Path(text).exists()


def _read_file(path: Path) -> str:
    """The text of a scenario file."""
    if not path.exists():
        if path.parent == Path() and path.stem in {name for name, _ in list_cases()}:
            raise ScenarioError(
                f"file not found; a packaged case is named {path.stem!r}: give the name "
                "without .toml to load it",
                file=str(path),
            )
        raise ScenarioError(missing_file(path), file=str(path))
    if not path.is_file():
        raise ScenarioError("not a file", file=str(path))
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read the file: {exc}", file=str(path)) from None


def parse_scenario(text: str, *, file: str, default_name: str = "scenario") -> Scenario:
    """Build a scenario from the TOML ``text`` of a scenario file.

    Parameters
    ----------
    text : str
        The file's content (format: this module's docstring).
    file : str
        The file's name, used in messages and stored as ``source_file``.
    default_name : str
        The scenario's name when the file sets none.
    """
    return scenario_from_document(parse_toml(text, file), file=file, default_name=default_name)


def scenario_from_document(
    document: dict[str, Any], *, file: str, default_name: str = "scenario"
) -> Scenario:
    """Build a scenario from an already parsed scenario document (nested dicts and lists, as
    TOML gives them); errors name ``file``. Used by :func:`parse_scenario` and by studies,
    which vary a document before it is validated."""
    top = Origin(file)
    check_keys(document, _TOP_KEYS, top)
    _check_string(document, "source", top)
    vehicles = _local_types(document, "vehicles", vehicle_library(), top)
    couplings = _local_types(document, "couplings", coupling_library(), top)
    _validate_local_types(vehicles, couplings)
    train = _build_train(document, vehicles, couplings, top)
    _check_brake_position(document, train.n_vehicles, top)
    fields = {key: document[key] for key in _SCENARIO_KEYS if key in document}
    fields.setdefault("name", default_name)
    return validate(Scenario, {**fields, "train": train, "source_file": file}, top)


def train_from_entries(entries: Any, *, file: str) -> Train:
    """The train of ``[[train]]`` entries as a scenario file writes them
    (``[{"vehicle": "coach-26m-disc", "count": 10, "mass": "50 t"}]``), with the library's
    vehicle and coupling types; errors name ``file``."""
    top = Origin(file)
    vehicles = _local_types({}, "vehicles", vehicle_library(), top)
    couplings = _local_types({}, "couplings", coupling_library(), top)
    return _build_train({"train": entries}, vehicles, couplings, top)


def _check_string(table: dict[str, Any], key: str, origin: Origin) -> None:
    if key in table and not isinstance(table[key], str):
        raise ScenarioError(
            "expected a string", file=origin.file, field=origin.field([key]), value=table[key]
        )


def _local_types(
    document: dict[str, Any], section: str, library: TypeTables, top: Origin
) -> TypeTables:
    """The ``[vehicles.*]`` or ``[couplings.*]`` types of the file, over the library."""
    raw = document.get(section, {})  # an absent section defines no types
    if not isinstance(raw, dict):
        raise ScenarioError(
            f"expected tables [{section}.NAME]", file=top.file, field=section, value=raw
        )
    tables = {}
    for name, table in raw.items():
        origin = Origin(top.file, f"{section}.{name}")
        if not isinstance(table, dict):
            raise ScenarioError(
                f"expected a table [{section}.{name}]",
                file=top.file,
                field=origin.prefix,
                value=table,
            )
        tables[name] = (table, origin)
    kind = library.kind
    return TypeTables(kind, library.model, tables, library, f"[{section}.*] table")


def _validate_local_types(vehicles: TypeTables, couplings: TypeTables) -> None:
    """Build every local type, used or not, and check the couplings they name."""
    for name in vehicles.tables:
        vehicle = vehicles.build(name)
        _require_coupling(vehicle, vehicles, name, couplings)
    for name in couplings.tables:
        couplings.build(name)


def _require_coupling(
    vehicle: Vehicle, vehicles: TypeTables, name: str, couplings: TypeTables
) -> Coupling:
    """The coupling named by the ``coupling`` of type ``name`` (where it was written)."""
    where = vehicles.resolve(name).origins.get(("coupling",), vehicles.origin_of(name))
    return couplings.build(couplings.require(vehicle.coupling, where, "coupling"))


def _train_entries(document: dict[str, Any], top: Origin) -> list[dict[str, Any]]:
    """The ``[[train]]`` tables, checked to be a non-empty array of tables."""
    if "train" not in document or document["train"] == []:
        raise ScenarioError(
            "the train is empty: add at least one [[train]] table",
            file=top.file,
            field="train",
            valid="an array of tables [[train]] with a 'vehicle' key",
        )
    entries = document["train"]
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise ScenarioError(
            "expected an array of tables [[train]]",
            file=top.file,
            field="train",
            value=entries,
            valid="write [[train]] (two brackets) before each group of vehicles",
        )
    return entries


def _build_train(
    document: dict[str, Any], vehicles: TypeTables, couplings: TypeTables, top: Origin
) -> Train:
    """The train of the ``[[train]]`` entries: vehicles front to rear and their couplings."""
    composition: list[Vehicle] = []
    behind: list[Coupling] = []
    for k, entry in enumerate(_train_entries(document, top), start=1):
        origin = Origin(top.file, f"train[{k}]")
        check_keys(entry, _ENTRY_KEYS, origin)
        vehicle = _entry_vehicle(entry, vehicles, origin)
        coupling = _entry_coupling(entry, vehicle, vehicles, couplings, origin)
        count = _count(entry, origin)
        if len(composition) + count > MAX_VEHICLES:
            raise ScenarioError(
                f"the train would have {len(composition) + count} vehicles, more than "
                f"{MAX_VEHICLES}",
                file=origin.file,
                field=origin.field(["count"]),
                value=count,
                valid=f"1 … {MAX_VEHICLES - len(composition)} (at most {MAX_VEHICLES} vehicles "
                "in the train)",
            )
        composition += [vehicle] * count
        behind += [coupling] * count
    return Train(vehicles=tuple(composition), couplings=tuple(behind[:-1]))


def _entry_vehicle(entry: dict[str, Any], vehicles: TypeTables, origin: Origin) -> Vehicle:
    """The vehicle of one ``[[train]]`` entry, its overrides merged over its type."""
    if "vehicle" not in entry:
        raise ScenarioError(
            "missing required key",
            file=origin.file,
            field=origin.field(["vehicle"]),
            valid=vehicles.choices(),
        )
    name = vehicles.require(entry["vehicle"], origin, "vehicle")
    overrides = {key: entry[key] for key in _OVERRIDES if key in entry}
    if not overrides:
        return vehicles.build(name)
    return vehicles.build(name, layer(overrides, origin))


def _entry_coupling(
    entry: dict[str, Any],
    vehicle: Vehicle,
    vehicles: TypeTables,
    couplings: TypeTables,
    origin: Origin,
) -> Coupling:
    """The coupling behind each vehicle of one ``[[train]]`` entry."""
    if "coupling" in entry:
        return couplings.build(couplings.require(vehicle.coupling, origin, "coupling"))
    return _require_coupling(vehicle, vehicles, vehicle.name, couplings)


def _count(entry: dict[str, Any], origin: Origin) -> int:
    """The ``count`` of a ``[[train]]`` entry (1 when absent)."""
    if "count" not in entry:
        return 1
    count = entry["count"]
    if isinstance(count, np.integer):  # from Python: a sweep over numpy's integers
        count = int(count)
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_VEHICLES:
        raise ScenarioError(
            "invalid vehicle count",
            file=origin.file,
            field=origin.field(["count"]),
            value=count,
            valid=f"an integer, 1 … {MAX_VEHICLES}",
        )
    return count


def _check_brake_position(document: dict[str, Any], n_vehicles: int, top: Origin) -> None:
    """``brake_command.position`` must name a vehicle of the train."""
    command = document.get("brake_command", {})
    if not isinstance(command, dict) or "position" not in command:
        return
    position = command["position"]
    if isinstance(position, int) and not isinstance(position, bool) and position > n_vehicles:
        raise ScenarioError(
            f"the driver's brake valve must be in a vehicle of the train of {n_vehicles}",
            file=top.file,
            field="brake_command.position",
            value=position,
            valid=f"an integer 1 … {n_vehicles}",
        )
