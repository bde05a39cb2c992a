"""Validated parameter objects (brakewave.components, Train, Scenario): ranges and checks."""

from __future__ import annotations

import pytest

import brakewave as bw
from brakewave.components import (
    Coupling,
    CouplingSide,
    Davis,
    DiscBrake,
    Distributor,
    FillingTable,
    GradientProfile,
    Specific,
    Track,
    Vehicle,
)
from brakewave.errors import ScenarioError
from brakewave.scenario import BrakeCommand, Scenario, SolverSettings
from brakewave.train import Train

SIDE = dict(
    preload=60e3,
    precompression=0.002,
    stiffness_1=1.46e6,
    inflection_stroke=0.132,
    stiffness_2=8.52e6,
    stroke=0.22,
    energy_absorption=0.6,
)

Invalid = ScenarioError
"""What building a component with a bad value raises (it raised pydantic's ValidationError)."""


def test_validation_errors_are_value_errors():
    assert issubclass(Invalid, ValueError)


@pytest.mark.parametrize("mass", [-1.0, 0.0, 2e6, "-30 t"])
def test_vehicle_mass_range(mass):
    with pytest.raises(Invalid, match="mass"):
        Vehicle(mass=mass)


def test_vehicle_accepts_units_and_stores_si():
    v = Vehicle(mass="30 t", load="2 t", length="26 m")
    assert (v.mass, v.load, v.mass_total, v.length) == (30e3, 2e3, 32e3, 26.0)


def test_unknown_key_is_rejected():
    with pytest.raises(Invalid, match="mas"):
        Vehicle(mass=1e4, mas=3)


def test_components_are_frozen():
    v = Vehicle(mass=1e4)
    with pytest.raises(AttributeError, match=r"immutable: make a changed copy with \.model_copy"):
        v.mass = 2e4


@pytest.mark.parametrize("beta", [-0.1, 1.0, 1.5, "120 %"])
def test_energy_absorption_range(beta):
    with pytest.raises(Invalid, match="energy_absorption"):
        CouplingSide(**(SIDE | {"energy_absorption": beta}))


def test_energy_absorption_accepts_percent():
    assert CouplingSide(**(SIDE | {"energy_absorption": "60 %"})).energy_absorption == 0.6


@pytest.mark.parametrize(
    "strokes",
    [
        dict(precompression=0.2, inflection_stroke=0.132, stroke=0.22),
        dict(precompression=0.002, inflection_stroke=0.3, stroke=0.22),
        dict(precompression=0.002, inflection_stroke=0.22, stroke=0.22),
        dict(precompression=0.05, inflection_stroke=0.05, stroke=0.22),
    ],
)
def test_stroke_order(strokes):
    with pytest.raises(Invalid):
        CouplingSide(**(SIDE | strokes))


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("preload", -1.0),
        ("stiffness_1", -5.0),
        ("stiffness_2", 2e9),
        ("precompression", 0.0),
        ("slack", -0.01),
        ("solid_stiffness", 0.0),
    ],
)
def test_coupling_side_ranges(field, value):
    with pytest.raises(Invalid, match=field):
        CouplingSide(**(SIDE | {field: value}))


def test_coupling_ranges():
    side = CouplingSide(**SIDE)
    with pytest.raises(Invalid, match="damping"):
        Coupling(buffers=side, draw_gear=side, damping=-1.0)
    with pytest.raises(Invalid, match="transition_stroke"):
        Coupling(buffers=side, draw_gear=side, transition_stroke=0.0)
    with pytest.raises(Invalid, match="draw_gear"):
        Coupling(buffers=side)


def test_disc_brake_defaults_are_the_seed_values():
    b = DiscBrake()
    assert (
        b.cylinder_diameter,
        b.cylinder_count,
        b.return_spring_force,
        b.slack_adjuster_force,
        b.rigging_ratio,
        b.rigging_efficiency,
        b.mean_friction_radius,
        b.wheel_diameter,
        b.pad_friction,
    ) == (0.245, 8, 1000.0, 1200.0, 2.1, 0.9, 0.25, 0.92, 0.35)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("pad_friction", 0.0),
        ("pad_friction", 1.2),
        ("rigging_efficiency", 1.1),
        ("cylinder_count", 0),
        ("cylinder_diameter", -0.2),
        ("return_spring_force", -1.0),
    ],
)
def test_disc_brake_ranges(field, value):
    with pytest.raises(Invalid, match=field):
        DiscBrake(**{field: value})


def test_friction_radius_within_wheel():
    with pytest.raises(Invalid, match="mean_friction_radius"):
        DiscBrake(mean_friction_radius=0.5, wheel_diameter=0.92)


def test_distributor_checks():
    assert Distributor(max_pressure="3.8 bar").max_pressure == 3.8e5
    with pytest.raises(Invalid, match="first_phase_time"):
        Distributor(first_phase_time=5.0, filling_time=4.0)
    with pytest.raises(Invalid, match="first_phase_fraction"):
        Distributor(first_phase_fraction=1.0)
    with pytest.raises(Invalid, match="max_pressure"):
        Distributor(max_pressure=-1.0)
    with pytest.raises(Invalid, match="shape"):
        Distributor(shape="cubic")


@pytest.mark.parametrize(
    ("time", "fraction", "match"),
    [
        ([0.0, 1.0, 2.0], [0.0, 1.0], "same length"),
        ([0.1, 1.0], [0.0, 1.0], "first time"),
        ([0.0, 1.0, 1.0], [0.0, 0.5, 1.0], "increase strictly"),
        ([0.0, 1.0], [0.0, 1.2], r"\[0, 1\]"),
        ([0.0], [0.0], "time"),
    ],
)
def test_filling_table_checks(time, fraction, match):
    with pytest.raises(Invalid, match=match):
        FillingTable(time=time, pressure_fraction=fraction)


def test_resistance_ranges():
    with pytest.raises(Invalid, match="a"):
        Davis(a=-1.0)
    with pytest.raises(Invalid, match="f0"):
        Specific(f0=0.2)
    with pytest.raises(Invalid):
        Vehicle(mass=1e4, resistance={"law": "magic"})


def test_track_checks():
    with pytest.raises(Invalid, match="gradient"):
        Track(gradient=0.2)
    assert Track(gradient="5 permille").gradient == 0.005
    with pytest.raises(Invalid, match="increase strictly"):
        GradientProfile(position=[0.0, 0.0], gradient=[0.0, 0.01])
    with pytest.raises(Invalid, match="100"):
        GradientProfile(position=[0.0, 10.0], gradient=[0.0, 0.5])
    with pytest.raises(Invalid, match="same length"):
        GradientProfile(position=[0.0, 10.0], gradient=[0.0])


def test_train_needs_n_minus_1_couplings():
    side = CouplingSide(**SIDE)
    c = Coupling(buffers=side, draw_gear=side)
    v = Vehicle(mass=3e4)
    with pytest.raises(Invalid, match="needs 2 couplings"):
        Train(vehicles=(v, v, v), couplings=(c,))
    with pytest.raises(Invalid):
        Train(vehicles=(), couplings=())
    t = Train(vehicles=(v, v), couplings=(c,))
    assert t.n_vehicles == 2 and t.length == 2 * v.length and t.mass == 6e4


def test_scenario_checks():
    train = Train(vehicles=(Vehicle(mass=3e4),))
    with pytest.raises(Invalid, match="outside the train"):
        Scenario(train=train, initial_speed=10.0, brake_command=BrakeCommand(position=2))
    with pytest.raises(Invalid, match="initial_speed"):
        Scenario(train=train, initial_speed=0.0)
    with pytest.raises(Invalid, match="initial_speed"):
        Scenario(train=train, initial_speed="600 km/h")
    assert Scenario(train=train, initial_speed="250 km/h").initial_speed == 250 / 3.6
    with pytest.raises(Invalid, match="propagation_speed"):
        BrakeCommand(propagation_speed=0.0)


def test_solver_settings_ranges():
    with pytest.raises(Invalid, match="tolerance"):
        SolverSettings(tolerance=0.1)
    with pytest.raises(Invalid, match="tolerance"):
        SolverSettings(tolerance=1e-13)
    with pytest.raises(Invalid, match="engine"):
        SolverSettings(engine="euler")
    with pytest.raises(Invalid, match="max_steps"):
        SolverSettings(max_steps=10)


def test_a_filling_table_takes_units_like_the_other_lists():
    """`[distributor.table]` lists take strings with units, as every quantity may (they took
    plain SI numbers only: "0 s" was "Input should be a valid number")."""
    from brakewave.components import FillingTable

    table = FillingTable(time=["0 s", "500 ms", "4 s"], pressure_fraction=["0 %", "10 %", 1.0])
    assert table.time == [0.0, 0.5, 4.0]
    assert table.pressure_fraction == [0.0, 0.1, 1.0]


@pytest.mark.parametrize(("position", "low", "high"), [("P", 15.0, 20.0), ("G", 45.0, 60.0)])
def test_release_times_reach_the_sources_point_inside_its_range(position, low, high):
    """physics.md §1.3 gives release times from the maximum to about 0.4 bar (P 15–20 s,
    G 45–60 s); the model releases linearly to 0, so from 3.8 bar it passes 0.4 bar at
    3.4/3.8 of ``release_time``. G's former 50 s passed it after 44.7 s."""
    from brakewave.components import Distributor

    release = Distributor(brake_position=position, max_pressure=3.8e5).release_time
    assert low <= release <= high
    assert low <= release * (3.8 - 0.4) / 3.8 <= high


@pytest.mark.parametrize("case", [name for name, _ in bw.list_cases()])
def test_every_packaged_case_reads_back_from_its_saved_form(case) -> None:
    """A saved scenario holds every field with its default: the schedule's release steps
    with rate None and the emergency's reduction 0, the track's default correlation time
    beside its correlation distance. Those read back as "given" and were refused, so
    `brakewave report DIR` failed on `coaches-10x30t-service` and `coaches-10x30t-wsp-track`,
    and no study could be based on them."""
    scenario = bw.load_scenario(case)
    again = Scenario.model_validate(scenario.model_dump(mode="json"))
    assert again == scenario


def test_what_a_step_or_a_track_cannot_use_is_still_refused() -> None:
    from brakewave.components.adhesion import Adhesion
    from brakewave.scenario import CommandStep

    with pytest.raises(ValueError, match="does not use 'rate'"):
        CommandStep(time=10, action="release", rate=1e4)
    with pytest.raises(ValueError, match="does not use 'reduction'"):
        CommandStep(time=0, action="emergency", reduction=1e5)
    with pytest.raises(ValueError, match="not both"):
        Adhesion(correlation_time=2.0, correlation_distance=50.0)
    CommandStep(time=0, action="emergency", reduction=0.0, rate=None)  # the saved form


def test_friction_curves_take_percentages_like_every_fraction() -> None:
    """``friction = ["38 %", 0.3]`` was refused ("unable to parse string as a number")
    where a scalar ``pad_friction = "35 %"`` and a filling table's fractions took it."""
    from brakewave.components.brake import FrictionCurve
    from brakewave.io import parse_scenario

    curve = FrictionCurve(speed=["0 km/h", "100 km/h"], friction=["38 %", 0.3])
    assert curve.friction == pytest.approx([0.38, 0.3])
    text = """
name = "x"
initial_speed = "100 km/h"
[vehicles.c]
extends = "coach-26m-disc-mg"
[vehicles.c.track_brake.friction]
speed = ["0 km/h", "100 km/h"]
friction = ["25 %", "100 permille"]
[[train]]
vehicle = "c"
count = 2
"""
    brake = parse_scenario(text, file="x.toml").train.vehicles[0].track_brake
    assert brake.friction.friction == pytest.approx([0.25, 0.1])
    with pytest.raises(bw.ScenarioError, match="friction") as info:
        parse_scenario(text.replace('"25 %"', '"25 kg"'), file="x.toml")
    assert "x.toml" in str(info.value) and "35 %" in str(info.value)
