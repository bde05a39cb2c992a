"""Brake equipment of one vehicle: the distributor (when and how the cylinder fills) and the
friction brake that turns cylinder pressure into a retarding force.

Defaults are the founding paper's values (Cruceanu et al., WSEAS, "Aspects Concerning the
Longitudinal Dynamics of Passenger Trains During Braking Actions"; ``seed`` below) or cite
``shared/reference/physics.md`` (``physics.md §x``); values we chose are marked *choice* and
explained in ``docs/model.md``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from brakewave.components.base import Component, Force, Fraction, Length, Pressure, Time

__all__ = ["BrakeEquipment", "DiscBrake", "Distributor", "FillingTable"]


class FillingTable(Component):
    """A filling diagram given point by point: cylinder pressure as a fraction of the maximum
    against the time since the distributor started. Linear between points, constant after the
    last one."""

    time: Annotated[list[float], Field(min_length=2, description="Times since start [s].")]
    pressure_fraction: Annotated[
        list[float], Field(min_length=2, description="Pressure / maximum pressure [-].")
    ]

    @model_validator(mode="after")
    def _check(self) -> FillingTable:
        if len(self.time) != len(self.pressure_fraction):
            raise ValueError("'time' and 'pressure_fraction' must have the same length")
        if self.time[0] != 0.0:
            raise ValueError("the first time of a filling table must be 0 s")
        if any(b <= a for a, b in zip(self.time, self.time[1:], strict=False)):
            raise ValueError("filling table times must increase strictly")
        if any(not 0.0 <= f <= 1.0 for f in self.pressure_fraction):
            raise ValueError("filling table pressure fractions must lie in [0, 1]")
        return self


class Distributor(Component):
    """The vehicle's distributor and its standard filling diagram (UIC 540 / EN 15355).

    After the braking wave reaches the vehicle and the sensitivity delay has passed, the brake
    cylinder pressure rises quickly to ``first_phase_fraction`` of ``max_pressure`` within
    ``first_phase_time`` (the *first phase*), then to ``max_pressure`` at ``filling_time`` and
    stays there. ``shape = "exponential"`` replaces the second, linear rise by
    the exponential ``1 − exp(−3τ/τ_f)``, which reaches 95 % of the rise at ``filling_time``
    (the UIC definition of the filling time, physics.md §1.3–1.4). A
    ``table`` replaces the parameterised diagram altogether.
    """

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
        0.5,
        gt=0.0,
        le=10.0,
        description="Duration of the first phase [s]; choice: a rapid rise, short against "
        "the filling time.",
    )
    filling_time: Time = Field(
        4.0,
        gt=0.0,
        le=120.0,
        description="Time from the distributor's start to max_pressure (to 95 % for the "
        "exponential shape) [s]; 4 s, position P (physics.md §1.3, 3–5 s).",
    )
    shape: Literal["linear", "exponential"] = Field(
        "linear", description="Shape of the rise after the first phase."
    )
    table: FillingTable | None = Field(
        None, description="Optional explicit diagram; replaces the parameters above."
    )

    @model_validator(mode="after")
    def _check(self) -> Distributor:
        if self.table is None and self.first_phase_time >= self.filling_time:
            raise ValueError(
                f"first_phase_time ({self.first_phase_time} s) must be shorter than "
                f"filling_time ({self.filling_time} s)"
            )
        return self


class DiscBrake(Component):
    """Disc brake with individual riggings and automatic slack regulator, seed eq. (2):

    ``F_f = (π d_cf² p_cf / 4 − F_R − R_reg) · i · n_cf · 2 r_m / D_o · η · μ_g``
    """

    kind: Literal["disc"] = "disc"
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
        "(seed, physics.md §2.2).",
    )

    @model_validator(mode="after")
    def _check(self) -> DiscBrake:
        if self.mean_friction_radius >= self.wheel_diameter / 2:
            raise ValueError(
                f"mean_friction_radius ({self.mean_friction_radius} m) must be smaller than "
                f"half the wheel_diameter ({self.wheel_diameter / 2} m)"
            )
        return self


# One kind for now; further kinds join a discriminated union on ``kind``.
BrakeEquipment = DiscBrake
