"""Brake equipment of one vehicle: the distributor (when and how the cylinder fills) and the
friction brake that turns cylinder pressure into a retarding force.

Defaults are the founding paper's values (Cruceanu et al., WSEAS, "Aspects Concerning the
Longitudinal Dynamics of Passenger Trains During Braking Actions"; ``seed`` below) or cite
``shared/reference/physics.md`` (``physics.md §x``); values we chose are marked *choice* and
explained in ``docs/model.md``.
"""

from __future__ import annotations

from collections.abc import Callable
from itertools import pairwise
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from brakewave.components.base import (
    Component,
    FieldError,
    Force,
    Fraction,
    Length,
    Mass,
    Pressure,
    Time,
    quantity,
    show,
)

__all__ = [
    "BLOCK_MATERIALS",
    "BRAKE_POSITIONS",
    "MAX_CURVE_POINTS",
    "POSITION_TIMES",
    "WEAKEST_CYLINDER",
    "BlockBrake",
    "BrakeEquipment",
    "DiscBrake",
    "Distributor",
    "EddyCurrentBrake",
    "FillingTable",
    "FrictionCurve",
    "KarwatzkiFriction",
    "TrackBrake",
    "for_position",
]


class FillingTable(Component):
    """A filling diagram given point by point: cylinder pressure as a fraction of the maximum
    against the time since the distributor started. Linear between points, constant after the
    last one."""

    time: Annotated[
        list[float],
        Field(min_length=2, description="Times since start [s] ('s' strings accepted)."),
    ]
    pressure_fraction: Annotated[
        list[float],
        Field(min_length=2, description="Pressure / maximum pressure [-] ('%' accepted)."),
    ]

    @model_validator(mode="before")
    @classmethod
    def _units(cls, data: object) -> object:
        if isinstance(data, dict):
            data = _list_in_si(data, "time", "s", "4 s")
            data = _list_in_si(data, "pressure_fraction", "", "10 %")
        return data

    @model_validator(mode="after")
    def _check(self) -> FillingTable:
        _check_table(self.time, self.pressure_fraction, "time", "pressure_fraction", "s")
        if self.time[0] != 0.0:
            raise FieldError(
                "the first time of a filling table must be 0 s",
                key=("time", 0),
                valid="0 s",
            )
        _check_each(
            self.pressure_fraction,
            "pressure_fraction",
            lambda f: 0.0 <= f <= 1.0,
            "filling table pressure fractions must lie in [0, 1]",
            "0 … 1",
        )
        return self


BRAKE_POSITIONS: dict[str, dict[str, float]] = {
    # Filling times to the maximum (UIC 543 summary, physics.md §1.3: P 3–5 s, G 18–30 s [S]):
    # the midpoints, also Pfaff's P example (4 s [S]) and G mean (24 s [C]); physics.md defines
    # the filling time to 95 %, the linear diagram reaches the maximum at it. The first phase
    # as in our P default (choice).
    # Release times: the source's P 15–20 s, G 45–60 s (same source) run from the maximum to
    # about 0.4 bar; the model releases linearly to 0, which from 3.8 bar reaches 0.4 bar at
    # 3.4/3.8 of release_time: P 18 s gives 16.1 s and G 55 s 49.2 s, both inside the ranges
    # by either reading (choice).
    "P": {"filling_time": 4.0, "first_phase_time": 0.5, "release_time": 18.0},
    "G": {"filling_time": 24.0, "first_phase_time": 0.5, "release_time": 55.0},
    # R: the times of P (physics.md §1.3: R = P with a higher, speed-dependent force).
    "R": {"filling_time": 4.0, "first_phase_time": 0.5, "release_time": 18.0},
}

POSITION_TIMES = ("filling_time", "first_phase_time", "release_time")
"""The distributor's times that follow its brake position unless given. A table (or a
study's variant) that changes ``brake_position`` drops the ones inherited with the old
position, so that extending a P vehicle with ``brake_position = "G"`` fills in G's 24 s, not
the parent's 4 s (:func:`for_position`, used by brakewave.io._types and
brakewave.studies.paths)."""


def for_position(table: dict[str, Any], position: object, keep: tuple[str, ...] = ()) -> dict:
    """A distributor's raw ``table`` about to get the brake position ``position``: without
    the :data:`POSITION_TIMES` it holds for its old position (but those in ``keep``), so
    that the new position's apply; the table itself if the position stays."""
    if table.get("brake_position", "P") == position:
        return table
    return {k: v for k, v in table.items() if k not in POSITION_TIMES or k in keep}


"""Registry: brake position → its default filling-diagram times [s]."""


class Distributor(Component):
    """The vehicle's distributor and its standard filling diagram (UIC 540 / EN 15355).

    After the braking wave reaches the vehicle and the sensitivity delay has passed, the brake
    cylinder pressure rises quickly to ``first_phase_fraction`` of ``max_pressure`` within
    ``first_phase_time`` (the *first phase*), then to ``max_pressure`` at ``filling_time`` and
    stays there. In position "R" the pressure is ``high_power_factor`` times higher while the
    vehicle runs faster than ``high_power_speed`` (the speed-dependent high-power stage).
    ``brake_position`` ("P" passenger, "G" goods, "R" rapid) sets the default times
    (``BRAKE_POSITIONS``); given times override it. ``shape = "exponential"`` replaces the
    second, linear rise by the exponential ``1 − exp(−3τ/τ_f)``, which reaches 95 % of the rise
    at ``filling_time`` (the UIC definition of the filling time, physics.md §1.3–1.4). A
    ``table`` replaces the parameterised diagram altogether.

    Load control (empty/loaded): ``"two-stage"`` uses ``max_pressure_empty`` below
    ``changeover_mass``, ``"continuous"`` interpolates linearly from ``max_pressure_empty`` at
    ``empty_mass`` to ``max_pressure`` at ``loaded_mass`` (physics.md §1.2).
    """

    brake_position: Literal["P", "G", "R"] = Field(
        "P", description="Brake position P, G or R (P with the high-power stage)."
    )
    max_pressure: Pressure = Field(
        380_000.0,
        gt=0.0,
        le=1.0e6,
        description="Maximum brake cylinder pressure (relative) [Pa]; 3.8 bar, UIC value "
        "(physics.md §1.2).",
    )
    sensitivity_delay: Time = Field(
        0.2,
        ge=0.0,
        le=10.0,
        description="Distributor response delay after the wave arrives [s]; choice within "
        "0.1–0.3 s for position P (physics.md §1.4, recommended default t_valve).",
    )
    first_phase_fraction: Fraction = Field(
        0.10,
        gt=0.0,
        lt=1.0,
        description="Pressure at the end of the first phase / max_pressure [-]; about 10 % (seed).",
    )
    first_phase_time: Time = Field(
        None,
        gt=0.0,
        le=10.0,
        description="Duration of the first phase [s]; default from brake_position (0.5 s, "
        "choice: a rapid rise, short against the filling time).",
        validate_default=False,
    )
    filling_time: Time = Field(
        None,
        gt=0.0,
        le=120.0,
        description="Time from the distributor's start to max_pressure (to 95 % for the "
        "exponential shape) [s]; default from brake_position: P 4 s, G 24 s (physics.md §1.3).",
        validate_default=False,
    )
    release_time: Time = Field(
        None,
        gt=0.0,
        le=300.0,
        description="Time to release from max_pressure to 0 [s]; default from brake_position: "
        "P 18 s, G 55 s (to 0.4 bar from 3.8 bar: 16.1 s and 49.2 s, inside the 15–20 s "
        "and 45–60 s of physics.md §1.3 [S], which run to about 0.4 bar; choice).",
        validate_default=False,
    )
    full_service_reduction: Pressure = Field(
        1.5e5,
        gt=0.0,
        le=5.0e5,
        description="Brake-pipe reduction of a full service application [Pa]; 1.5 bar "
        "(physics.md §1.1).",
    )
    minimum_reduction: Pressure = Field(
        0.3e5,
        ge=0.0,
        le=5.0e5,
        description="Smallest reduction that applies the brake [Pa]; 0.3 bar (physics.md §1.1 "
        "[S]).",
    )
    insensitivity_rate: quantity("Pa/s") = Field(
        0.3e5 / 60.0,
        ge=0.0,
        description="Brake-pipe drop rate below which the distributor does not apply [Pa/s]; "
        "0.3 bar in 60 s (UIC 541-1 summary, physics.md §1.6 [S]).",
    )
    shape: Literal["linear", "exponential"] = Field(
        "linear", description="Shape of the rise after the first phase."
    )
    table: FillingTable | None = Field(
        None, description="Optional explicit diagram; replaces the parameters above."
    )
    high_power_factor: float = Field(
        1.5,
        ge=1.0,
        le=3.0,
        description="Position R: cylinder pressure factor of the high-power stage [-]; 1.5, "
        "choice (physics.md §1.3 gives no value).",
    )
    high_power_speed: quantity("m/s") = Field(
        100 / 3.6,
        ge=0.0,
        le=120.0,
        description="Position R: speed above which the high-power stage acts [m/s]; 100 km/h, "
        "choice.",
    )
    load_control: Literal["none", "two-stage", "continuous"] = Field(
        "none", description="Empty/loaded control of the maximum pressure."
    )
    max_pressure_empty: Pressure = Field(
        220_000.0,
        gt=0.0,
        le=1.0e6,
        description="Maximum pressure when empty [Pa]; 2.2 bar (RailProfAC wagon, "
        "physics.md §1.2 [S]).",
    )
    changeover_mass: Mass = Field(
        48_000.0,
        gt=0.0,
        description="Two-stage change-over mass [kg]; 48 t (RailProfAC wagon, physics.md §1.2 "
        "[S]).",
    )
    empty_mass: Mass = Field(
        0.0, ge=0.0, description="Continuous control: mass at max_pressure_empty [kg]."
    )
    loaded_mass: Mass = Field(
        0.0, ge=0.0, description="Continuous control: mass at max_pressure [kg]."
    )

    @model_validator(mode="before")
    @classmethod
    def _position_defaults(cls, data: object) -> object:
        if isinstance(data, dict):
            position = data.get("brake_position", "P")
            preset = BRAKE_POSITIONS.get(position)
            if preset is not None:
                data = {**preset, **data}
        return data

    @model_validator(mode="after")
    def _check(self) -> Distributor:
        if self.table is None and self.first_phase_time >= self.filling_time:
            raise FieldError(
                f"first_phase_time ({self.first_phase_time:g} s) must be shorter than "
                f"filling_time ({self.filling_time:g} s)",
                key="first_phase_time",
                valid=f"> 0 s and < {self.filling_time:g} s (filling_time)",
            )
        if self.load_control == "continuous" and not self.empty_mass < self.loaded_mass:
            raise FieldError(
                "continuous load control needs empty_mass < loaded_mass, here empty_mass = "
                f"{show(self.empty_mass, 'kg')} and loaded_mass = "
                f"{show(self.loaded_mass, 'kg')}: set both, the masses at which "
                "max_pressure_empty and max_pressure apply",
                key="loaded_mass",
                valid=f"> {show(self.empty_mass, 'kg')} (empty_mass)",
            )
        if self.load_control != "none" and self.max_pressure_empty > self.max_pressure:
            raise _empty_above_loaded(self.max_pressure, self.max_pressure_empty)
        return self


WEAKEST_CYLINDER = 0.5e5
"""[Pa] A maximum cylinder pressure below this (0.5 bar, against the usual 3.8 bar) is
pointed out: a pressure written without a unit is read in Pa."""


def _empty_above_loaded(loaded: float, empty: float) -> FieldError:
    """The error of a load control whose ``max_pressure_empty`` exceeds ``max_pressure``
    [Pa]. It is blamed on whichever of the two the file being read wrote (the other may be
    inherited through ``extends``), on ``max_pressure`` first when that is too low for any
    brake, as a pressure written without its unit is (3.8 is 3.8 Pa)."""
    top = show(1.0e6, "Pa")  # the upper bound of both fields
    on_empty = ("max_pressure_empty", f"> 0 Pa and ≤ {show(loaded, 'Pa')} (max_pressure)")
    on_loaded = ("max_pressure", f"≥ {show(empty, 'Pa')} (max_pressure_empty) and ≤ {top}")
    message = (
        f"max_pressure_empty ({show(empty, 'Pa')}) must not exceed max_pressure "
        f"({show(loaded, 'Pa')})"
    )
    if loaded >= WEAKEST_CYLINDER:
        return FieldError(message, key=on_empty[0], valid=on_empty[1], alternatives=(on_loaded,))
    message += f': a pressure written without a unit is read in Pa (write "{loaded:g} bar")'
    return FieldError(message, key=on_loaded[0], valid=on_loaded[1], alternatives=(on_empty,))


MAX_CURVE_POINTS = 8
"""Most points of a friction-against-speed curve (they travel in the vehicle's parameter row)."""


class FrictionCurve(Component):
    """A friction coefficient against speed, linear between points and constant beyond."""

    speed: Annotated[list[float], Field(min_length=2, max_length=MAX_CURVE_POINTS)] = Field(
        ..., description="Speeds [m/s], strictly increasing ('km/h' strings accepted)."
    )
    friction: Annotated[list[float], Field(min_length=2, max_length=MAX_CURVE_POINTS)] = Field(
        ..., description="Friction coefficients [-], each in (0, 1]."
    )

    @model_validator(mode="before")
    @classmethod
    def _units(cls, data: object) -> object:
        if isinstance(data, dict):
            data = _list_in_si(data, "speed", "m/s", "100 km/h")
            data = _list_in_si(data, "friction", "", "35 %")
        return data

    @model_validator(mode="after")
    def _check(self) -> FrictionCurve:
        _check_table(self.speed, self.friction, "speed", "friction", "m/s")
        _check_each(
            self.friction,
            "friction",
            lambda mu: 0.0 < mu <= 1.0,
            "friction coefficients must lie in (0, 1]",
            "> 0 and ≤ 1",
        )
        return self


def _check_table(x: list[float], values: list[float], x_name: str, name: str, unit: str) -> None:
    """A table against ``x`` (speed or time, in ``unit``): as many values as ``x`` points, the
    points strictly increasing."""
    if len(x) != len(values):
        raise FieldError(
            f"'{x_name}' and '{name}' must have the same length: {len(x)} {x_name} points, "
            f"{len(values)} {name} values",
            key=name,
            valid=f"a list of {len(x)} values, one per {x_name} point",
        )
    for k, (a, b) in enumerate(pairwise(x), start=1):
        if b <= a:
            what = "curve speeds" if x_name == "speed" else f"{x_name} points"
            raise FieldError(
                f"{what} must increase strictly, but {show(b, unit)} follows {show(a, unit)}",
                key=(x_name, k),
                valid=f"> {show(a, unit)}, the point before it",
            )


def _check_each(
    values: list[float], name: str, ok: Callable[[float], bool], message: str, valid: str
) -> None:
    """Raise ``message`` for the first of the ``values`` (the list field ``name``) that is not
    ``ok``; ``valid`` is the range in words, with its unit."""
    for k, value in enumerate(values):
        if not ok(value):
            raise FieldError(message, key=(name, k), valid=valid)


def _list_in_si(data: dict, name: str, unit: str, example: str) -> dict:
    """``data`` with the list ``data[name]`` (numbers, or strings with a unit) in SI ``unit``;
    a :class:`FieldError` naming the first bad item otherwise (``example`` in its range)."""
    from brakewave.units import UnitParseError, to_si

    if not isinstance(data.get(name), list):
        return data
    converted = []
    for k, value in enumerate(data[name]):
        try:
            converted.append(to_si(value, unit))
        except UnitParseError as exc:
            valid = f"a number in {unit} or a string with a unit, e.g. {example!r}"
            raise FieldError(str(exc), key=(name, k), valid=valid) from None
    return {**data, name: converted}


class _CylinderAndRigging(Component):
    """Brake cylinders and the rigging that turns their force into the normal force on the
    friction elements (pads or blocks):

    ``N = max(0, π d_cf²/4 · p_cf − F_R − R_reg) · i · n_cf · η``
    """

    cylinder_diameter: Length = Field(
        0.245, gt=0.0, le=1.0, description="Brake cylinder diameter d_cf [m]; 245 mm (seed)."
    )
    cylinder_count: int = Field(
        8,
        ge=1,
        le=64,
        description="Active brake cylinders n_cf [-]; one per disc, 4 axles × 2 discs (seed).",
    )
    return_spring_force: Force = Field(
        1_000.0, ge=0.0, description="Cylinder return spring force F_R [N]; 1 kN (seed)."
    )
    slack_adjuster_force: Force = Field(
        1_200.0,
        ge=0.0,
        description="Force of the automatic slack regulator R_reg [N]; 1.2 kN (seed).",
    )
    rigging_ratio: float = Field(
        2.1, gt=0.0, le=50.0, description="Rigging amplification ratio i [-]; 2.1 (seed)."
    )
    rigging_efficiency: Fraction = Field(
        0.9, gt=0.0, le=1.0, description="Mechanical efficiency of the rigging η [-]; 0.9 (seed)."
    )


class DiscBrake(_CylinderAndRigging):
    """Disc brake with individual riggings and automatic slack regulator, seed eq. (2):

    ``F_f = max(0, π d_cf²/4 · p_cf − F_R − R_reg) · C_d · μ_g``,
    ``C_d = i · n_cf · 2 r_m / D_o · η``
    """

    kind: Literal["disc"] = "disc"
    mean_friction_radius: Length = Field(
        0.25,
        gt=0.0,
        le=1.0,
        description="Mean friction radius of the disc r_m [m]; choice: 610 mm disc (seed) "
        "less half a 110 mm radial pad height.",
    )
    wheel_diameter: Length = Field(
        0.92,
        gt=0.2,
        le=2.0,
        description="Wheel diameter on the rolling circle D_o [m]; 920 mm (seed).",
    )
    pad_friction: Fraction = Field(
        0.35,
        gt=0.0,
        le=1.0,
        description="Disc/pad friction coefficient μ_g, constant (UIC 541-3) [-]; 0.35 "
        "(the seed's typical value; design value of physics.md §2.2 [C]).",
    )
    pad_friction_curve: FrictionCurve | None = Field(
        None, description="μ_g against speed; replaces the constant pad_friction."
    )

    @model_validator(mode="after")
    def _check(self) -> DiscBrake:
        if self.mean_friction_radius >= self.wheel_diameter / 2:
            raise FieldError(
                "mean_friction_radius must be smaller than half the wheel_diameter "
                f"({self.mean_friction_radius:g} m against {self.wheel_diameter:g} m)",
                key="mean_friction_radius",
                valid=f"> 0 m and < {self.wheel_diameter / 2:g} m (half the wheel_diameter)",
                alternatives=(
                    ("wheel_diameter", f"> {2 * self.mean_friction_radius:g} m (twice r_m)"),
                ),
            )
        return self


class KarwatzkiFriction(Component):
    """Block friction of the Karwatzki form (physics.md §2.2, Pfaff ShuntingBrakingCurves):

    ``μ = k1 · (F + k2)/(F + k3) · (v + k4)/(v + k5)``, F the force on one block, v the speed.
    """

    k1: float = Field(..., gt=0.0, le=1.0, description="Scale k1 [-].")
    k2: Force = Field(..., ge=0.0, description="Force term k2 [N] (e.g. '62.5 kN').")
    k3: Force = Field(..., gt=0.0, description="Force term k3 [N].")
    k4: quantity("m/s") = Field(..., ge=0.0, description="Speed term k4 [m/s] (e.g. '100 km/h').")
    k5: quantity("m/s") = Field(..., gt=0.0, description="Speed term k5 [m/s].")


BLOCK_MATERIALS: dict[str, KarwatzkiFriction] = {
    # Cast iron (P10): μ = 0.6 (1.6F + 100)/(8F + 100) · (V + 100)/(5V + 100), F in kN, V in
    # km/h (eu07/maszyna, physics.md §2.2), rewritten in the generic form.
    "cast-iron": KarwatzkiFriction(k1=0.024, k2=62.5e3, k3=12.5e3, k4=100 / 3.6, k5=20 / 3.6),
    # Composite K block (Pfaff ShuntingBrakingCurves, physics.md §2.2).
    "K": KarwatzkiFriction(k1=0.055, k2=200e3, k3=50e3, k4=150 / 3.6, k5=75 / 3.6),
    # LL blocks are designed to mimic cast iron (UIC 541-4, physics.md §2.2); no numeric law is
    # published, so the cast-iron law stands in (choice, docs/brake-equipment.md).
    "LL": KarwatzkiFriction(k1=0.024, k2=62.5e3, k3=12.5e3, k4=100 / 3.6, k5=20 / 3.6),
}
"""Registry: block material → its Karwatzki parameters."""


class BlockBrake(_CylinderAndRigging):
    """Tread brake with brake blocks (EN 14531-1 force chain, physics.md §2.1, r = D/2):

    ``N = max(0, π d_cf²/4 · p_cf − F_R − R_reg) · i · n_cf · η``,  ``F_f = N · μ(v, N / n_blocks)``

    Defaults: the RailProfAC EN 14531-1 freight wagon (physics.md §2.1): one 16 in. cylinder
    (A = 0.1295 m²), spring 1.5 kN, rigging spring 2 kN, η = 0.83, 16 blocks; i = 12.6 is our
    choice to reproduce that example's total block force of 478 kN at 3.8 bar. The chain keeps
    the seed's form: the rigging spring F_s,rig comes off the piston force with F_R (as R_reg),
    where EN 14531-1 adds it after the rigging, and there is no cylinder efficiency η_C (0.98 in
    the example); i absorbs both.
    """

    kind: Literal["block"] = "block"
    cylinder_diameter: Length = Field(
        0.406,
        gt=0.0,
        le=1.0,
        description="d_cf [m]; 16 in., A = 0.1295 m² (RailProfAC wagon, physics.md §2.1).",
    )
    cylinder_count: int = Field(
        1, ge=1, le=64, description="Active brake cylinders n_cf [-]; 1 (RailProfAC wagon)."
    )
    return_spring_force: Force = Field(
        1_500.0, ge=0.0, description="F_R [N]; 1.5 kN, F_s,C of the RailProfAC wagon."
    )
    slack_adjuster_force: Force = Field(
        2_000.0,
        ge=0.0,
        description="Rigging return spring / slack adjuster [N]; 2 kN, F_s,rig of the "
        "RailProfAC wagon (taken off the piston force, see the class docstring).",
    )
    rigging_ratio: float = Field(
        12.6,
        gt=0.0,
        le=50.0,
        description="Total rigging ratio i [-]; 12.6, choice: gives the RailProfAC wagon's "
        "478 kN total block force at 3.8 bar.",
    )
    rigging_efficiency: Fraction = Field(
        0.83, gt=0.0, le=1.0, description="η_rig [-]; 0.83 (RailProfAC wagon)."
    )
    block_count: int = Field(
        16, ge=1, le=64, description="Brake blocks n_blocks [-]; 16 (RailProfAC wagon)."
    )
    material: Literal["cast-iron", "K", "LL", "custom"] = Field(
        "cast-iron", description="Block material; 'custom' takes `friction`."
    )
    friction: KarwatzkiFriction | None = Field(
        None, description="Karwatzki parameters of a 'custom' material."
    )

    @model_validator(mode="after")
    def _check(self) -> BlockBrake:
        if self.material == "custom" and self.friction is None:
            raise FieldError(
                "material = 'custom' needs its friction law",
                key="friction",
                valid="a [brake.friction] table of the Karwatzki parameters k1 … k5",
            )
        if self.material != "custom" and self.friction is not None:
            raise FieldError(
                f"friction is the law of material = 'custom', not of {self.material!r}",
                key="friction",
                valid="material = 'custom' with it, or no friction table",
            )
        return self

    @property
    def friction_law(self) -> KarwatzkiFriction:
        """The block friction parameters in force."""
        return self.friction if self.friction is not None else BLOCK_MATERIALS[self.material]


class TrackBrake(Component):
    """Magnetic track brake (Mg): magnets pressed on the rails, independent of wheel–rail
    adhesion (physics.md §2.3). Retarding force ``F = n_magnets · F_attraction · μ_Mg(v)``.

    It acts with an emergency command only: lowered ``delay`` after the vehicle's distributor
    starts (the wave's arrival plus the distributor's sensitivity delay) if the vehicle runs at
    or above ``activation_speed`` when the emergency reaches it, its force rising linearly over
    ``rise_time`` (0: at once), and lifted when the vehicle slows below ``release_speed`` or a
    later release command reaches it.
    """

    magnet_count: int = Field(
        4, ge=1, le=16, description="Magnets [-]; 4: one per rail on each of two bogies (choice)."
    )
    attraction_force: Force = Field(
        70_000.0,
        gt=0.0,
        le=2.0e5,
        description="Attractive force of one magnet [N]; 70 kN, the upper mainline value "
        "(35 to > 70 kN, physics.md §2.3 [S]).",
    )
    friction: FrictionCurve = Field(
        default_factory=lambda: FrictionCurve(
            speed=[0.0, 50 / 3.6, 100 / 3.6, 200 / 3.6, 300 / 3.6],
            friction=[0.25, 0.15, 0.12, 0.10, 0.10],
        ),
        description="Shoe/rail friction against speed; default about 0.1 at high speed rising "
        "to 0.25 at standstill (physics.md §2.3 [U], choice).",
    )
    delay: Time = Field(
        1.0, ge=0.0, le=10.0, description="Lowering time after the distributor starts [s]; choice."
    )
    rise_time: Time = Field(
        0.0,
        ge=0.0,
        le=10.0,
        description="Time over which the force rises linearly to its full value once lowered "
        "[s]; 0: at once (the magnets pull themselves onto the rail, physics.md §2.3 [C]; "
        "choice).",
    )
    activation_speed: quantity("m/s") = Field(
        0.0,
        ge=0.0,
        description="Applied only if the vehicle runs at or above this speed when the "
        "emergency reaches it [m/s].",
    )
    release_speed: quantity("m/s") = Field(
        0.0, ge=0.0, description="Lifted below this speed [m/s] (0: acts to standstill)."
    )


class EddyCurrentBrake(Component):
    """Linear eddy-current brake (WB/ECB): magnets held a few mm above the rail induce eddy
    currents whose field brakes the vehicle without contact, independent of wheel–rail
    adhesion (physics.md §2.3). Retarding force ``F = F_ECB(v)`` from a table against speed
    (linear between points, constant beyond): it vanishes at standstill, rises steeply and is
    fairly flat at high speed.

    Like the track brake it acts with an emergency command: lowered ``delay`` after the
    vehicle's distributor starts (the wave's arrival plus its sensitivity delay) if the vehicle
    then runs at or above ``activation_speed``, its force rising linearly to the curve over
    ``rise_time`` (1 s) as the coils are excited, and switched off below ``release_speed``,
    where
    the friction brakes take over (ICE 3: 50 km/h, physics.md §2.3 [C]), or by a later release
    command.

    Default curve, per vehicle with two braked bogies: 2 × the physics.md §2.3 values per
    bogie of the ICE 3 (about 200–220 kN at 300 km/h for four bogies, 35–40 kN at 50 km/h
    [S]): 105 kN at 300 km/h and 19 kN at 50 km/h; 60 kN at 100 km/h and 100 kN at 200 km/h
    in between are a choice that follows the source's "peaks and is fairly flat".
    """

    speed: Annotated[list[float], Field(min_length=2, max_length=MAX_CURVE_POINTS)] = Field(
        [0.0, 50 / 3.6, 100 / 3.6, 200 / 3.6, 300 / 3.6],
        description="Speeds [m/s], strictly increasing ('km/h' strings accepted).",
    )
    force: Annotated[list[float], Field(min_length=2, max_length=MAX_CURVE_POINTS)] = Field(
        [0.0, 19.0e3, 60.0e3, 100.0e3, 105.0e3],
        description="Retarding force at those speeds [N] ('kN' strings accepted), each 0 … 500 kN.",
    )
    delay: Time = Field(
        1.0,
        ge=0.0,
        le=10.0,
        description="Lowering time after the distributor starts [s]; 1 s, choice.",
    )
    rise_time: Time = Field(
        1.0,
        ge=0.0,
        le=10.0,
        description="Time over which the force rises linearly to the curve once lowered, as the "
        "coils' current builds up [s]; 1 s, choice (no source gives it; a step of 100 kN on a "
        "30 t coach would shake the train far more than a real ECB does).",
    )
    activation_speed: quantity("m/s") = Field(
        0.0,
        ge=0.0,
        description="Applied only if the vehicle runs at or above this speed when the "
        "emergency reaches it [m/s].",
    )
    release_speed: quantity("m/s") = Field(
        50 / 3.6,
        ge=0.0,
        description="Switched off below this speed [m/s]; 50 km/h, the ICE 3's hand-over to "
        "the friction brakes (physics.md §2.3 [C]).",
    )

    @model_validator(mode="before")
    @classmethod
    def _units(cls, data: object) -> object:
        if isinstance(data, dict):
            data = _list_in_si(data, "speed", "m/s", "100 km/h")
            data = _list_in_si(data, "force", "N", "60 kN")
        return data

    @model_validator(mode="after")
    def _check(self) -> EddyCurrentBrake:
        _check_table(self.speed, self.force, "speed", "force", "m/s")
        _check_each(
            self.force,
            "force",
            lambda f: 0.0 <= f <= 5.0e5,
            "eddy-current brake forces must lie in 0 … 500 kN",
            "0 … 500 kN (0 … 500000 N)",
        )
        return self


BrakeEquipment = DiscBrake | BlockBrake
"""The friction brakes, told apart by ``kind`` (the discriminator of ``Vehicle.brake``)."""
