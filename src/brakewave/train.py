"""The train: an ordered list of vehicles (vehicle 1 at the front) and the n − 1 couplings
between them (coupling j joins vehicles j and j + 1)."""

from __future__ import annotations

from pydantic import Field, model_validator

from brakewave.components import Coupling, Vehicle
from brakewave.components.base import Component, FieldError

__all__ = ["Train"]


MAX_VEHICLES = 1000
"""The most vehicles a train may have: the longest trains run have about 700 (a 7.3 km ore
train of 682 wagons, 2001); beyond that a count is taken for a slip (``count = 20000`` for 20)
rather than run for minutes or exhaust the memory."""


class Train(Component):
    """An ordered composition. ``couplings[j]`` joins ``vehicles[j]`` and ``vehicles[j + 1]``."""

    vehicles: tuple[Vehicle, ...] = Field(
        ..., min_length=1, max_length=MAX_VEHICLES, description="Front to rear (1 … 1000)."
    )

    def composition(self) -> str:
        """The vehicles front to rear with their masses, runs of one type and mass counted:
        ``"loco-6axle-120t-disc 120 t + 9 × coach-26m-disc 30 t"`` (so a changed mass
        shows)."""
        runs: list[list] = []
        for vehicle in self.vehicles:
            key = (vehicle.name, vehicle.mass_total)
            if runs and runs[-1][0] == key:
                runs[-1][1] += 1
            else:
                runs.append([key, 1])
        return " + ".join(
            f"{'' if count == 1 else f'{count} × '}{name} {mass / 1e3:.4g} t"
            for (name, mass), count in runs
        )

    def __repr__(self) -> str:
        return f"Train({self.composition()})"

    __str__ = __repr__
    couplings: tuple[Coupling, ...] = Field((), description="n − 1 couplings, front to rear.")

    @model_validator(mode="after")
    def _check(self) -> Train:
        n = len(self.vehicles)
        if len(self.couplings) != n - 1:
            vehicles = f"{n} vehicle{'s' if n > 1 else ''}"
            raise FieldError(
                f"a train of {vehicles} needs {n - 1} couplings, one between each two vehicles, "
                f"and has {len(self.couplings)}",
                key="couplings",
                valid=f"{n - 1} couplings, front to rear",
            )
        return self

    @property
    def n_vehicles(self) -> int:
        """Number of vehicles n [-]."""
        return len(self.vehicles)

    @property
    def length(self) -> float:
        """Length over buffers [m]."""
        return sum(v.length for v in self.vehicles)

    @property
    def mass(self) -> float:
        """Total mass including payload [kg]."""
        return sum(v.mass_total for v in self.vehicles)
