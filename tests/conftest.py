"""Shared fixtures of the test suite: packaged parts and small scenarios built in Python.

Founding-case results are computed once per session (the fast engine costs milliseconds once
numba's on-disk cache is warm; the scipy engine about a second per case).
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

import brakewave as bw
from brakewave.components import Coupling, CouplingSide, Distributor, FillingTable, Vehicle
from brakewave.io.library import load_coupling, load_vehicle
from brakewave.scenario import Scenario
from brakewave.train import Train

FOUNDING_CASES = ("coaches-10x30t", "coaches-10x50t", "loco120-9x30t", "loco120-9x50t")


@pytest.fixture(scope="session")
def coach() -> Vehicle:
    """The packaged founding-paper coach (30 t, disc brake of seed eq. 2)."""
    return load_vehicle("coach-26m-disc")


@pytest.fixture(scope="session")
def uic_coupling() -> Coupling:
    """The packaged UIC buffers + screw coupling."""
    return load_coupling("uic-buffers-110mm-screw-coupling")


@pytest.fixture(scope="session")
def make_scenario(coach: Vehicle, uic_coupling: Coupling) -> Callable[..., Scenario]:
    """Factory: a scenario of ``vehicles`` (default ``n`` founding coaches) joined by
    ``coupling`` (default the UIC coupling), resistance off, level track."""

    def _make(
        n: int = 1,
        vehicles: tuple[Vehicle, ...] | None = None,
        coupling: Coupling | None = None,
        initial_speed: float = 250 / 3.6,
        **updates,
    ) -> Scenario:
        vehicles = vehicles if vehicles is not None else (coach,) * n
        coupling = coupling if coupling is not None else uic_coupling
        train = Train(vehicles=vehicles, couplings=(coupling,) * (len(vehicles) - 1))
        fields = {"train": train, "initial_speed": initial_speed, "running_resistance": False}
        fields |= updates
        return Scenario(**fields)

    return _make


@pytest.fixture(scope="session")
def founding_scenarios() -> dict[str, Scenario]:
    """The four packaged founding cases."""
    return {name: bw.load_scenario(name) for name in FOUNDING_CASES}


@pytest.fixture(scope="session")
def founding_fast(founding_scenarios) -> dict[str, bw.Result]:
    """The four founding cases run with the fast engine at the default tolerance."""
    return {name: bw.simulate(s, engine="fast") for name, s in founding_scenarios.items()}


@pytest.fixture(scope="session")
def founding_scipy(founding_scenarios) -> dict[str, bw.Result]:
    """The four founding cases run with the scipy reference engine at the default tolerance."""
    return {name: bw.simulate(s, engine="scipy") for name, s in founding_scenarios.items()}


@pytest.fixture(scope="session")
def linear_coupling() -> Callable[..., Coupling]:
    """Factory: a coupling linear through the origin on both sides (preload = stiffness ·
    precompression, stiffness_2 = stiffness_1, solid stiffness the same, β0 = 0), with strokes
    far beyond any deflection the tests reach."""

    def _make(stiffness: float, damping: float = 0.0) -> Coupling:
        x1 = 0.01
        side = CouplingSide(
            preload=stiffness * x1,
            precompression=x1,
            stiffness_1=stiffness,
            inflection_stroke=0.5,
            stiffness_2=stiffness,
            stroke=1.0,
            solid_stiffness=stiffness,
            energy_absorption=0.0,
        )
        return Coupling(buffers=side, draw_gear=side, damping=damping)

    return _make


@pytest.fixture(scope="session")
def step_distributor() -> Distributor:
    """A filling diagram that is a step to full pressure at the distributor's start (no
    sensitivity delay)."""
    return Distributor(
        table=FillingTable(time=[0.0, 1e-9], pressure_fraction=[1.0, 1.0]), sensitivity_delay=0.0
    )
