"""Wheel–rail adhesion along the track and the vehicles' wheel-slide protection (WSP).

The available adhesion of vehicle i is ``μ_i(t, x) = μ_mean · f(x) · (1 + ε_i(t))`` with a
deterministic factor f(x) for degraded stretches of the track (wet rail, leaves) and a seeded
random fluctuation ε_i of relative standard deviation ``scatter`` (an Ornstein–Uhlenbeck
process): in time, with ``correlation_time``, independent per vehicle; or, with
``correlation_distance``, a field ε(x) along the track that every vehicle meets as it passes
(the rail's contamination), ``μ_i = μ_mean · f(x_i) · (1 + ε(x_i))``. Sources:
physics.md §2.4 (dry 0.20–0.40, wet 0.10–0.20, leaves down to 0.01; braking design limit
0.15 [U]). See :mod:`brakewave.physics.adhesion` for the WSP law.
"""

from __future__ import annotations

from itertools import pairwise
from typing import Literal

from pydantic import (
    Field,
    SerializerFunctionWrapHandler,
    field_validator,
    model_serializer,
    model_validator,
)

from brakewave.components.base import Component, FieldError, Fraction, Length, Time

__all__ = ["Adhesion", "AdhesionSection", "WheelSlideProtection"]


class AdhesionSection(Component):
    """A stretch of track from ``start`` to ``end`` [m] (from the train's starting point)
    where the adhesion is multiplied by ``factor``."""

    start: Length = Field(..., description="Start of the stretch [m].")
    end: Length = Field(..., description="End of the stretch [m].")
    factor: Fraction = Field(..., gt=0.0, le=2.0, description="Adhesion factor there [-].")

    @model_validator(mode="after")
    def _check(self) -> AdhesionSection:
        if self.end <= self.start:
            raise FieldError(
                f"a section's end must lie beyond its start ({self.start:g} m)",
                key="end",
                valid=f"> {self.start:g} m, the start",
            )
        return self


class Adhesion(Component):
    """Wheel–rail adhesion (physics.md §2.4)."""

    mean: Fraction = Field(
        0.15,
        gt=0.0,
        le=0.6,
        description="Mean adhesion coefficient [-]; 0.15, the braking design limit "
        "(physics.md §2.4 [U]; wet rail 0.10–0.20 [C]).",
    )
    scatter: Fraction = Field(
        0.1,
        ge=0.0,
        le=0.5,
        description="Relative standard deviation of the fluctuation [-]; choice.",
    )
    correlation_time: Time = Field(
        1.0,
        ge=0.05,
        le=600.0,
        description="Correlation time of a fluctuation per vehicle [s]; choice. At least "
        "0.05 s: the field is sampled every quarter of it, and a fluctuation faster than the "
        "WSP's dump (0.2 s) means nothing to the brake (1e-4 s took 113 s for 10 coaches).",
    )
    correlation_distance: Length | None = Field(
        None,
        ge=1.0,
        le=10_000.0,
        description="Correlation distance of a fluctuation along the track, the same for "
        "every vehicle at the same place [m]; replaces correlation_time. At least 1 m (14 ms "
        "at 250 km/h; 0.01 m ran into the step limit).",
    )
    sections: list[AdhesionSection] = Field(
        default_factory=list,
        max_length=8,
        description="Degraded (or better) stretches, in order along the track and not overlapping.",
    )

    @field_validator("sections")
    @classmethod
    def _in_order(cls, sections: list[AdhesionSection]) -> list[AdhesionSection]:
        for k, (before, after) in enumerate(pairwise(sections), start=1):
            if after.start < before.end:
                raise FieldError(
                    "adhesion sections must be in order along the track and must not "
                    f"overlap, but this one starts at {after.start:g} m, before the end of the "
                    f"section before it ({before.start:g} m … {before.end:g} m)",
                    key=(k, "start"),
                    valid=f"≥ {before.end:g} m, the end of the section before it",
                )
        return sections

    @model_validator(mode="after")
    def _one_correlation(self) -> Adhesion:
        if self.correlation_distance is not None and "correlation_time" in self.model_fields_set:
            raise FieldError(
                "give either correlation_time (a fluctuation per vehicle in time) or "
                "correlation_distance (a fluctuation along the track), not both",
                key="correlation_time",
                valid="no correlation_time beside a correlation_distance (remove one of them)",
                alternatives=(
                    ("correlation_distance", "none beside a correlation_time (remove one of them)"),
                ),
            )
        return self

    @model_serializer(mode="wrap")
    def _saved(self, handler: SerializerFunctionWrapHandler) -> dict:
        """The saved form (provenance, a study's variants) leaves out the correlation time
        beside a correlation distance: it does not apply, and read back it would count as
        given next to the distance (an error)."""
        data = handler(self)
        if self.correlation_distance is not None:
            data.pop("correlation_time", None)
        return data


class WheelSlideProtection(Component):
    """Wheel-slide protection of a vehicle (EN 15595 / UIC 541-05, physics.md §2.4).

    ``control = "cycle"`` (default): when the brake asks more of the wheels than the adhesion
    gives, the wheelset slides, the WSP dumps brake force for ``dump_time`` and reapplies it
    over ``reapply_time`` until the wheels slide again, so the force runs in a sawtooth between
    (2·``utilisation`` − 1) and 1 times the available adhesion, ``utilisation`` of it on
    average; with ample adhesion the WSP does nothing. ``control = "lag"``: a smoothed limit,
    the force follows ``utilisation`` of the available adhesion with the lag
    ``response_time`` (cheaper to integrate, no cycling). Laws:
    :mod:`brakewave.physics.adhesion`."""

    control: Literal["cycle", "lag"] = Field(
        "cycle", description="Dump-and-reapply cycles, or a lagged limit."
    )
    utilisation: Fraction = Field(
        0.85,
        gt=0.0,
        le=1.0,
        description="Share of the available adhesion used on average [-]; 0.85 (physics.md "
        "§2.4: the modelling advice, and 'adhesion utilisation > 85 %' in the UIC 541-05 "
        "tests [S]).",
    )
    response_time: Time = Field(
        0.5,
        gt=0.0,
        le=10.0,
        description="control = 'lag': time constant of the limit [s]; choice.",
    )
    dump_time: Time = Field(
        0.2,
        gt=0.0,
        le=5.0,
        description="control = 'cycle': time to dump the force across the band [s]; 0.2 s, "
        "choice (a dump valve vents a brake cylinder in a few tenths of a second).",
    )
    reapply_time: Time = Field(
        1.0,
        gt=0.0,
        le=10.0,
        description="control = 'cycle': time to reapply it across the band [s]; 1 s, choice "
        "(reapplied in pulses, slower than the dump; a cycle of 1–2 s).",
    )
    switch_time: Time = Field(
        0.05,
        gt=0.0,
        le=1.0,
        description="control = 'cycle': time constant of detecting a slide or a recovery and "
        "switching the valves [s]; 0.05 s, choice.",
    )

    @model_validator(mode="after")
    def _band(self) -> WheelSlideProtection:
        if self.control == "cycle" and not self.utilisation > 0.5:
            raise FieldError(
                "with control = 'cycle' the force runs between 2·utilisation − 1 and 1 of the "
                "adhesion, so utilisation must exceed 0.5",
                key="utilisation",
                valid="> 0.5 … 1 (or control = 'lag')",
            )
        return self
