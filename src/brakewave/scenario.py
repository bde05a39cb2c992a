"""A scenario: the train, the driver's brake command, the initial speed, the track and the
solver settings. It is everything a simulation needs, validated."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from pydantic import Field, model_validator

from brakewave.components import Track
from brakewave.components.base import (
    INTERNAL,
    Component,
    FieldError,
    Pressure,
    Speed,
    Switch,
    Time,
    WholeNumber,
    quantity,
)
from brakewave.train import Train

__all__ = ["BrakeCommand", "CommandStep", "Scenario", "SolverSettings"]


class CommandStep(Component):
    """One step of a schedule of driver's commands (:mod:`brakewave.physics.commands`)."""

    time: Time = Field(..., ge=0.0, le=3600.0, description="Time of the step [s].")
    action: Literal["emergency", "service", "release"] = Field(
        ..., description="Emergency, service application (graduated further) or release."
    )
    reduction: Pressure = Field(
        0.0,
        ge=0.0,
        le=5.0e5,
        description="Brake-pipe pressure reduction [Pa]: for 'service' the reduction reached "
        "(0.4–1.5 bar; 1.5 bar = full service, physics.md §1.1); for 'release' the reduction "
        "that remains (0 = full release).",
    )
    rate: quantity("Pa/s") | None = Field(
        None,
        gt=0.0,
        description="Rate of the brake-pipe drop [Pa/s] ('0.01 bar/s'): the pipe drops "
        "gradually and the cylinder follows p(ΔBP(t)) as fast as its filling allows; below "
        "the distributor's insensitivity limit the step does not brake. None: a normal, fast "
        "application. Service steps only.",
    )

    @model_validator(mode="after")
    def _check(self) -> CommandStep:
        given = self.model_fields_set
        if self.action == "service" and "reduction" not in given:
            raise FieldError(
                f"the 'service' step at {self.time:g} s needs its brake-pipe 'reduction'",
                key="reduction",
                valid="0 … 500000 Pa (0 … 5 bar); 0.4–1.5 bar is usual, 1.5 bar = full service "
                "(physics.md §1.1)",
            )
        # by value, not by presence: a saved scenario (provenance, a study's variants) holds
        # every field with its default, which must read back
        unused = {"emergency": ("reduction", "rate"), "release": ("rate",)}
        idle = {"reduction": 0.0, "rate": None}
        extra = [name for name in unused.get(self.action, ()) if getattr(self, name) != idle[name]]
        if extra:
            why, valid = _UNUSED[self.action]
            raise FieldError(
                f"the '{self.action}' step at {self.time:g} s does not use "
                f"{' or '.join(repr(e) for e in extra)} ({why}): remove it",
                key=extra[0],
                valid=valid[extra[0]],
            )
        return self


_UNUSED = {
    "emergency": (
        "an emergency vents the brake pipe completely",
        {
            "reduction": "0, or no reduction (an 'emergency' step takes none: 'service' and "
            "'release' steps do)",
            "rate": "no rate (an 'emergency' step takes none: 'service' steps do, > 0 Pa/s)",
        },
    ),
    "release": (
        "a rate is how fast a service step draws the brake pipe down; a release sets the "
        "reduction that remains",
        {"rate": "no rate (a 'release' step takes none: 'service' steps do, > 0 Pa/s)"},
    ),
}
"""Why an action does not use a step's field, and the valid value of each such field."""


class BrakeCommand(Component):
    """The driver's brake command.

    ``kind = "emergency"`` vents the brake pipe at ``time`` from the driver's brake valve in
    vehicle ``position`` (1 = the front). The braking wave then runs along the brake pipe at
    ``propagation_speed``: it reaches vehicle i at ``time + |s_i − s_valve| / c`` where s is the
    distance along the train of the vehicle's centre (the valve at the leading end of the
    valve's vehicle when it is the first or the last vehicle, otherwise at its centre).

    ``transmission = "ep"`` (electro-pneumatic brake) commands every distributor at once,
    ``ep_delay`` after the command, instead of by the pneumatic wave; each distributor then
    responds after its own ``sensitivity_delay``, as to the wave (physics.md §1.7: 0.1–0.5 s
    in all; 0.4 s with the defaults).

    ``kind = "schedule"`` runs the ``schedule`` of steps instead (emergency, service
    application, graduated application, graduated or full release, at any times); service and
    release steps travel at ``service_propagation_speed``. ``time`` is then ignored: distances
    and times are counted from the first step.
    """

    kind: Literal["emergency", "schedule"] = "emergency"
    time: Time = Field(0.0, ge=0.0, le=3600.0, description="Time of the command [s].")
    position: WholeNumber = Field(
        1,
        ge=1,
        strict=True,  # a TOML integer: 2.0 or "2" is a mistake, as for [[train]] count
        description="Vehicle holding the driver's brake valve (1 = front) [-].",
    )
    propagation_speed: Speed = Field(
        250.0,
        gt=0.0,
        le=400.0,
        description="Braking-wave propagation velocity [m/s]; 250 m/s, UIC 540 minimum for an "
        "emergency application (physics.md §1.5).",
    )
    service_propagation_speed: Speed = Field(
        180.0,
        gt=0.0,
        le=400.0,
        description="Propagation velocity of a service or release command [m/s]; 180 m/s, a "
        "choice within the 150–200 m/s assumed for service braking (physics.md §1.5).",
    )
    schedule: list[CommandStep] = Field(
        default_factory=list, description="Steps of a 'schedule' command, in time order."
    )
    transmission: Literal["pneumatic", "ep"] = Field(
        "pneumatic", description="How the command reaches the distributors."
    )
    ep_delay: Time = Field(
        0.2,
        ge=0.0,
        le=5.0,
        description="Electrical and EP-valve delay of the command [s], before each "
        "distributor's sensitivity_delay; 0.2 s, a choice: with the distributor's 0.2 s, "
        "0.4 s in all, within the 0.1–0.5 s of physics.md §1.7.",
    )

    @model_validator(mode="after")
    def _check(self) -> BrakeCommand:
        if self.kind == "schedule" and not self.schedule:
            raise FieldError(
                "a 'schedule' command needs at least one [[brake_command.schedule]] step",
                key="schedule",
                valid="at least one [[brake_command.schedule]] table with 'time' and 'action' "
                "(or kind = 'emergency' without steps)",
            )
        if self.kind == "emergency" and self.schedule:
            default = "" if "kind" in self.model_fields_set else " (the default)"
            raise FieldError(
                f"steps are given but kind is 'emergency'{default}; set kind = 'schedule'",
                key="kind",
                valid="'schedule' with [[brake_command.schedule]] steps ('emergency' takes none)",
            )
        times = [step.time for step in self.schedule]
        if times != sorted(times):
            listed = ", ".join(f"{t:g}" for t in times)
            k = next(k for k in range(1, len(times)) if times[k] < times[k - 1])
            raise FieldError(
                f"schedule steps must be in time order (times {listed} s)",
                key=("schedule", k, "time"),
                valid=f"≥ {times[k - 1]:g} s (the step before)",
            )
        _check_releases(self.schedule)
        return self

    @property
    def start_time(self) -> float:
        """Time of the first command [s]."""
        return self.schedule[0].time if self.kind == "schedule" else self.time


def _check_releases(schedule: list[CommandStep]) -> None:
    """A release must follow an application: one before any releases nothing. And it may
    only lower the brake-pipe reduction: one that leaves more reduction than the pipe has when
    it comes (:func:`brakewave.physics.commands.pipe_reductions`: a gradual drop may still be
    on its way) would apply the brake instead."""
    from brakewave.physics.commands import pipe_reductions

    reductions = pipe_reductions(schedule)
    applied = False
    for k, (step, reduction) in enumerate(zip(schedule, reductions, strict=True)):
        if step.action == "release" and not applied:
            raise FieldError(
                f"step {k + 1} (release at {step.time:g} s) comes before any application, and "
                "a release before any application releases nothing",
                key=("schedule", k, "action"),
                valid="'emergency' or 'service' (a release follows an application)",
            )
        applied = True
        if step.action == "release" and step.reduction > reduction:
            raise FieldError(
                f"step {k + 1} (release at {step.time:g} s) leaves a reduction of "
                f"{step.reduction / 1e5:g} bar, but the brake pipe is reduced by only "
                f"{reduction / 1e5:.3g} bar then: a release can only lower the reduction",
                key=("schedule", k, "reduction"),
                valid=f"0 … {reduction:.6g} Pa (0 … {reduction / 1e5:.3g} bar)",
            )


class SolverSettings(Component):
    """Numerical settings. ``tolerance`` is the relative tolerance of the adaptive step
    control; absolute tolerances are derived from it and the scenario's scales."""

    engine: Literal["fast", "scipy"] = Field("fast", description="Integration engine.")
    tolerance: float = Field(1.0e-6, gt=1.0e-12, le=1.0e-2, description="Relative tolerance [-].")
    max_time: Time = Field(600.0, gt=0.0, le=36_000.0, description="Time limit [s].")
    output_step: Time = Field(
        0.02, gt=0.0, le=10.0, description="Interval of the output samples [s]."
    )
    max_steps: WholeNumber = Field(
        5_000_000, ge=100, strict=True, description="Maximum number of steps [-]."
    )

    @model_validator(mode="after")
    def _samples(self) -> SolverSettings:
        if self.output_step > self.max_time:  # a run of one sample at 0 and one at the end
            raise FieldError(
                f"output_step ({self.output_step:g} s) is longer than max_time "
                f"({self.max_time:g} s)",
                key="output_step",
                valid=f"> 0 s and ≤ {self.max_time:g} s (max_time)",
                alternatives=(("max_time", f"≥ {self.output_step:g} s (output_step)"),),
            )
        return self


class Scenario(Component):
    """Everything one simulation needs."""

    name: str = Field("scenario", description="Name of the scenario.")
    description: str = ""
    source: str = Field("", description="Where the scenario's values come from (citations).")
    train: Train
    initial_speed: Speed = Field(..., gt=0.0, le=150.0, description="Initial speed [m/s].")
    brake_command: BrakeCommand = Field(default_factory=BrakeCommand)
    track: Track = Field(default_factory=Track)
    running_resistance: Switch = Field(
        True,
        strict=True,  # true or false: "no" or 0 is a mistake
        description="Include running resistance (off = the founding paper's first approximation).",
    )
    solver: SolverSettings = Field(default_factory=SolverSettings)
    seed: WholeNumber = Field(0, ge=0, strict=True, description="Seed of every random draw [-].")
    source_file: str | None = Field(
        None, description="File the scenario was read from.", json_schema_extra=INTERNAL
    )

    def __repr__(self) -> str:
        """One line: name, composition, speed, command and solver (the fields hold the
        rest; ``model_dump()`` all of it)."""
        speed = self.initial_speed
        command = self.brake_command
        return (
            f"Scenario(name={self.name!r}, train={self.train.composition()!r}, "
            f"initial_speed={speed:.4g} m/s ({speed * 3.6:.4g} km/h), "
            f"brake_command={command.kind!r} at {command.start_time:g} s, "
            f"engine={self.solver.engine!r}, tolerance={self.solver.tolerance:g})"
        )

    __str__ = __repr__

    def updated(self, values: Mapping[str, Any] | None = None, /, **changes: Any) -> Scenario:
        """A copy with ``changes`` to its top-level fields, validated like a scenario file:
        a bad value raises :class:`~brakewave.errors.ScenarioError` naming the field and the
        valid range (``model_copy(update=...)`` validates too, but replaces tables). Values
        may carry units, ``scenario.updated(initial_speed="160 km/h")``; a table may be given
        as a component (it replaces the table) or as a dict of the keys that change, at any
        depth (``solver={"tolerance": 1e-8}`` keeps the other solver settings,
        ``track={"adhesion": {"scatter": 0.0}}`` the adhesion's mean and sections). The train
        may also be given as the ``[[train]]`` entries of a file, naming library vehicles:
        ``train=[{"vehicle": "coach-26m-disc", "count": 5, "mass": "50 t"}]``.

        ``values`` sets fields anywhere in the scenario by the field paths of a study
        (docs/studies.md): ``{"train.vehicles[4].mass": "45 t"}`` changes vehicle 4 only
        (vehicles and couplings count from 1), ``{"train.vehicles[*].brake.pad_friction":
        0.3}`` every vehicle's, keeping the rest of each table; a new ``brake_position``
        brings its own filling and release times, as in a study. The ``changes`` apply after
        them.

        Examples
        --------
        >>> import brakewave as bw
        >>> bw.load_scenario("coaches-10x30t").updated(initial_speed="160 km/h").initial_speed
        44.44444444444444
        >>> s = bw.load_scenario("coaches-10x30t").updated({"train.vehicles[4].mass": "45 t"})
        >>> [v.mass for v in s.train.vehicles[2:5]]
        [30000.0, 45000.0, 30000.0]
        """
        from brakewave.io._validation import Origin, validate
        from brakewave.io.scenario_file import train_from_entries

        origin = Origin(file=f"scenario {self.name!r}, updated()")
        if values is not None:
            return _set_paths(self, values, origin).updated(**changes)
        if isinstance(changes.get("train"), list):  # [[train]] entries, as a file writes them
            changes = changes | {"train": train_from_entries(changes["train"], file=origin.file)}
        data = _merged(self.model_dump(exclude_unset=True), changes)  # defaults are not values
        return validate(Scenario, data, origin)

    @model_validator(mode="after")
    def _check(self) -> Scenario:
        n = self.train.n_vehicles
        if self.brake_command.position > n:
            raise FieldError(
                f"the driver's brake valve is outside the train of {n} "
                f"vehicle{'s' if n > 1 else ''}",
                key=("brake_command", "position"),
                valid=f"an integer 1 … {n}",
            )
        return self


def _set_paths(scenario: Scenario, values: Mapping[str, Any], origin: Any) -> Scenario:
    """``scenario`` with each field path of ``values`` set (:meth:`Scenario.updated`)."""
    import json

    from brakewave.errors import ScenarioError
    from brakewave.io._validation import validate
    from brakewave.studies.paths import locations, parse_path, set_values

    if not isinstance(values, Mapping):
        raise ScenarioError(
            "expected a mapping of field paths to values",
            file=origin.file,
            value=values,
            valid="a dict such as {'train.vehicles[4].mass': '45 t'}",
        )
    data = json.loads(json.dumps(scenario.model_dump(), allow_nan=True))  # tuples as lists
    assignments = []
    for text, value in values.items():
        path = parse_path(text, origin.file, str(text))
        assignments += [(where, value) for where in locations(data, path, origin.file, text)]
    return validate(Scenario, set_values(data, assignments), origin)


def _merged(data: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``data`` (a scenario as written) with ``changes``: a component replaces its table as
    written, a dict merges into the table it names (recursively), anything else replaces."""
    data = dict(data)
    for key, value in changes.items():
        if isinstance(value, Component):
            value = value.model_dump(exclude_unset=True)
        elif isinstance(value, dict) and isinstance(data.get(key), dict):
            value = _merged(data[key], value)  # the table's other keys stay
        data[key] = value
    return data
