"""The packaged library: every entry loads, is cited, and the founding cases are as published."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from brakewave.errors import ScenarioError
from brakewave.io import (
    list_cases,
    list_couplings,
    list_vehicles,
    load_coupling,
    load_scenario,
    load_vehicle,
)

FOUNDING_CASES = ["coaches-10x30t", "coaches-10x50t", "loco120-9x30t", "loco120-9x50t"]


def test_list_cases_holds_the_founding_cases() -> None:
    names = [name for name, _ in list_cases()]
    assert names == sorted(names)
    assert set(FOUNDING_CASES) <= set(names)  # the four founding cases, and variants of them
    assert all(description for _, description in list_cases())


@pytest.mark.parametrize(("name", "_"), list_vehicles())
def test_every_vehicle_loads_and_is_cited(name: str, _: str) -> None:
    vehicle = load_vehicle(name)
    assert vehicle.name == name
    assert vehicle.description and vehicle.source
    assert load_coupling(vehicle.coupling).name == vehicle.coupling


@pytest.mark.parametrize(("name", "_"), list_couplings())
def test_every_coupling_loads_and_is_cited(name: str, _: str) -> None:
    coupling = load_coupling(name)
    assert coupling.name == name
    assert coupling.description and coupling.source


def test_coach_values_are_the_seed_values() -> None:
    coach = load_vehicle("coach-26m-disc")
    assert coach.mass == 30_000.0
    assert coach.length == 26.0
    assert coach.brake is not None
    assert coach.brake.cylinder_diameter == pytest.approx(0.245)
    assert coach.brake.cylinder_count == 8
    assert coach.distributor.max_pressure == pytest.approx(380_000.0)
    assert coach.resistance.law == "sauthoff" and coach.resistance.area == pytest.approx(1.45)
    assert coach.resistance.f0 == pytest.approx(0.0019)


def test_coupling_values() -> None:
    coupling = load_coupling("uic-buffers-110mm-screw-coupling")
    assert coupling.buffers.stroke == pytest.approx(0.22)
    assert coupling.buffers.energy_absorption == pytest.approx(0.6)
    assert coupling.draw_gear.preload == pytest.approx(50_000.0)


@pytest.mark.parametrize(
    ("name", "first_mass", "coach_mass"),
    [
        ("coaches-10x30t", 30_000.0, 30_000.0),
        ("coaches-10x50t", 50_000.0, 50_000.0),
        ("loco120-9x30t", 120_000.0, 30_000.0),
        ("loco120-9x50t", 120_000.0, 50_000.0),
    ],
)
def test_founding_cases(name: str, first_mass: float, coach_mass: float) -> None:
    scenario = load_scenario(name)
    train = scenario.train
    assert scenario.name == name
    assert scenario.source_file == f"<brakewave>/library/cases/{name}.toml"
    assert train.n_vehicles == 10
    assert len(train.couplings) == 9
    assert train.vehicles[0].mass == first_mass
    assert all(v.mass == coach_mass for v in train.vehicles[1:])
    # 250 km/h exactly, converted once: the tolerance is float rounding only.
    assert_allclose(scenario.initial_speed, 250.0 / 3.6, rtol=1e-15)
    assert scenario.running_resistance is False
    assert scenario.brake_command.position == 1
    assert scenario.brake_command.time == 0.0


def test_case_label_loads_back() -> None:
    scenario = load_scenario("coaches-10x30t")
    assert load_scenario(scenario.source_file) == scenario


def test_unknown_case_lists_cases_with_did_you_mean() -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario("coaches-10x30")
    text = str(info.value)
    assert "did you mean 'coaches-10x30t'?" in text
    assert all(name in text for name in FOUNDING_CASES)


@pytest.mark.parametrize(("loader", "name"), [(load_vehicle, "coach-26m"), (load_coupling, "uic")])
def test_unknown_library_names(loader, name: str) -> None:
    with pytest.raises(ScenarioError, match="unknown"):
        loader(name)
    with pytest.raises(ScenarioError, match="did you mean 'coach-26m-disc'"):
        load_vehicle("coach-26m-dsc")


def test_extending_a_vehicle_with_another_brake_position_takes_that_position_s_times() -> None:
    """A coach extended with ``brake_position = "G"`` kept its parent's 4 s filling (given
    explicitly in the library) and ran as P; a file's own time still wins."""
    from brakewave.io import parse_scenario

    text = """
initial_speed = "140 km/h"
[vehicles.g]
extends = "coach-24m-block"
[vehicles.g.distributor]
brake_position = "G"
[vehicles.slow]
extends = "g"
[vehicles.slow.distributor]
filling_time = "30 s"
[vehicles.back]
extends = "slow"
[vehicles.back.distributor]
brake_position = "P"
[[train]]
vehicle = "g"
[[train]]
vehicle = "slow"
[[train]]
vehicle = "back"
"""
    vehicles = parse_scenario(text, file="t.toml").train.vehicles
    times = [(v.distributor.filling_time, v.distributor.release_time) for v in vehicles]
    assert times == [(24.0, 55.0), (30.0, 55.0), (4.0, 18.0)]
