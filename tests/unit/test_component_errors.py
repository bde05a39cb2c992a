"""Components built in Python raise :class:`~brakewave.errors.ScenarioError` in the words of
a file's error, the call named in place of the file (they raised pydantic's ValidationError,
"Input should be greater than 0" with its errors.pydantic.dev link and no valid range or
unit), while pydantic's own validation of nested tables and files' errors stay as they were."""

from __future__ import annotations

import pydantic
import pytest

import brakewave as bw
from brakewave.components import DiscBrake, Vehicle, WheelSlideProtection
from brakewave.components.brake import BlockBrake
from brakewave.errors import ScenarioError
from brakewave.io import load_coupling, load_vehicle, parse_scenario

COACH = load_vehicle("coach-26m-disc")


CASES = {
    "vehicle mass": (
        lambda: Vehicle(name="x", mass=-3),
        "Vehicle(...), field 'mass': value out of range (got -3); valid: > 0 kg and ≤ 1e+06 kg "
        "(> 0 t and ≤ 1000 t)",
    ),
    "train without couplings": (
        lambda: bw.Train(vehicles=[COACH] * 3),
        "Train(...), field 'couplings': a train of 3 vehicles needs 2 couplings, one between "
        "each two vehicles, and has 0; valid: 2 couplings, front to rear",
    ),
    "train with too few couplings": (  # the coupling given is not printed parameter by parameter
        lambda: bw.Train(
            vehicles=[COACH] * 3, couplings=[load_coupling("uic-buffers-110mm-screw-coupling")]
        ),
        "Train(...), field 'couplings': a train of 3 vehicles needs 2 couplings, one between "
        "each two vehicles, and has 1; valid: 2 couplings, front to rear",
    ),
    "pad friction with a unit": (
        lambda: DiscBrake(pad_friction="0.35 kN"),
        "DiscBrake(...), field 'pad_friction': '0.35 kN' has the wrong dimension: expected a "
        "quantity convertible to a dimensionless number (got '0.35 kN'); valid: > 0 and ≤ 1",
    ),
    "utilisation": (
        lambda: WheelSlideProtection(utilisation=2),
        "WheelSlideProtection(...), field 'utilisation': value out of range (got 2); valid: "
        "> 0 and ≤ 1",
    ),
    "tolerance": (
        lambda: bw.SolverSettings(tolerance=1),
        "SolverSettings(...), field 'tolerance': value out of range (got 1); valid: > 1e-12 and "
        "≤ 0.01",
    ),
    "command kind": (
        lambda: bw.BrakeCommand(kind="service"),
        "BrakeCommand(...), field 'kind': Input should be 'emergency' or 'schedule' (got "
        "'service'); valid: one of 'emergency', 'schedule'",
    ),
    "initial speed of another dimension": (
        lambda: bw.Scenario(train=bw.Train(vehicles=[COACH]), initial_speed="100 kg"),
        "Scenario(...), field 'initial_speed': '100 kg' has the wrong dimension: expected a "
        "quantity convertible to m/s (got '100 kg'); valid: > 0 m/s and ≤ 150 m/s (> 0 km/h and "
        "≤ 540 km/h)",
    ),
    "brake valve outside the train": (
        lambda: bw.Scenario(
            train=bw.Train(vehicles=[COACH]),
            initial_speed=10.0,
            brake_command=bw.BrakeCommand(position=2),
        ),
        "Scenario(...), field 'brake_command.position': the driver's brake valve is outside "
        "the train of 1 vehicle (got 2); valid: an integer 1 … 1",
    ),
    "a nested table given as a dict": (
        lambda: Vehicle(mass="30 t", brake={"kind": "disc", "pad_friction": 2}),
        "Vehicle(...), field 'brake.pad_friction': value out of range (got 2); valid: > 0 and ≤ 1",
    ),
    "custom block material without its law": (
        lambda: BlockBrake(material="custom"),
        "BlockBrake(...), field 'friction': material = 'custom' needs its friction law; valid: "
        "a [brake.friction] table of the Karwatzki parameters k1 … k5",
    ),
    "adhesion with both correlations": (
        lambda: bw.components.Adhesion(correlation_time=2.0, correlation_distance=50.0),
        "Adhesion(...), field 'correlation_time': give either correlation_time (a fluctuation "
        "per vehicle in time) or correlation_distance (a fluctuation along the track), not both "
        "(got 2.0); valid: no correlation_time beside a correlation_distance (remove one of them)",
    ),
}


@pytest.mark.parametrize("case", CASES)
def test_building_a_component_raises_a_scenario_error(case: str) -> None:
    build, message = CASES[case]
    with pytest.raises(ScenarioError) as info:
        build()
    assert str(info.value) == message
    assert not isinstance(info.value, pydantic.ValidationError)
    assert info.value.__cause__ is None and info.value.__suppress_context__  # no chained trace


def test_an_unknown_keyword_says_did_you_mean() -> None:
    with pytest.raises(ScenarioError) as info:
        Vehicle(mass="30 t", masss=3)
    assert str(info.value).startswith(
        "Vehicle(...), field 'masss': unknown key 'masss'; did you mean 'mass'? (got 3); valid: "
        "one of the keys 'axles', 'brake', "
    )


def test_pydantic_still_validates_nested_tables_itself() -> None:
    """pydantic calls a model's own __init__ inside validation unless it is marked as its
    own: the nested tables would then raise ScenarioError inside the outer validation.
    ``model_validate`` keeps pydantic's error, with the full location of the nested field."""
    with pytest.raises(pydantic.ValidationError) as info:
        Vehicle.model_validate({"mass": "30 t", "brake": {"kind": "disc", "pad_friction": 2}})
    assert [error["loc"] for error in info.value.errors()] == [("brake", "disc", "pad_friction")]
    vehicle = Vehicle(mass="30 t", brake={"kind": "block", "material": "K"}, wsp={})
    assert vehicle.brake.friction_law.k1 == 0.055 and vehicle.wsp.utilisation == 0.85


def test_a_files_error_still_names_the_file_once() -> None:
    """No ScenarioError of a component's call inside a file's (no double wrapping)."""
    text = (
        'initial_speed = "100 km/h"\n[vehicles.c]\nextends = "coach-26m-disc"\n'
        '[vehicles.c.brake]\npad_friction = "0.35 kN"\n[[train]]\nvehicle = "c"\n'
    )
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="bad.toml")
    assert str(info.value) == (
        "bad.toml, field 'vehicles.c.brake.pad_friction': '0.35 kN' has the wrong dimension: "
        "expected a quantity convertible to a dimensionless number (got '0.35 kN'); valid: > 0 "
        "and ≤ 1"
    )


def test_valid_components_are_built_as_before() -> None:
    train = bw.Train(vehicles=[COACH] * 2, couplings=[load_coupling("uic-buffers-105mm-freight")])
    scenario = bw.Scenario(train=train, initial_speed="100 km/h")
    assert scenario.initial_speed == pytest.approx(100 / 3.6)
    assert scenario.model_copy(update={"seed": 3}).seed == 3
    assert Vehicle(mass="30 t").mass == 30e3


def test_a_speed_without_its_unit_is_told_so() -> None:
    """``updated(initial_speed="250")`` said "'250' has the wrong dimension"."""
    with pytest.raises(ScenarioError) as info:
        bw.load_scenario("coaches-10x30t").updated(initial_speed="250")
    assert str(info.value) == (
        "scenario 'coaches-10x30t', updated(), field 'initial_speed': no unit given: write the "
        "value with its unit, e.g. '250 km/h' (a plain number, without quotes, is read in m/s) "
        "(got '250'); valid: > 0 m/s and ≤ 150 m/s (> 0 km/h and ≤ 540 km/h)"
    )
