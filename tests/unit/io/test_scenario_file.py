"""Scenario files: composition, inheritance, overrides, and an exact message for every mistake."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from brakewave.errors import ScenarioError
from brakewave.io import load_scenario, load_vehicle, parse_scenario
from brakewave.scenario import Scenario

from .conftest import MINIMAL

Load = Callable[[str], Scenario]


def error_of(load: Load, text: str) -> ScenarioError:
    """The ScenarioError raised by loading ``text``."""
    with pytest.raises(ScenarioError) as info:
        load(text)
    return info.value


def assert_message(error: ScenarioError, *fragments: str) -> None:
    """The message names the file (``case.toml``) and holds every fragment."""
    text = str(error)
    assert "case.toml" in text, text
    for fragment in fragments:
        assert fragment in text, f"{fragment!r} not in {text!r}"


# --- what a good file gives ----------------------------------------------------------------


def test_minimal_file(load: Load, write) -> None:
    scenario = load(MINIMAL)
    assert scenario.name == "case"  # the file name without .toml
    assert scenario.source_file == str(write(MINIMAL))
    assert scenario.train.n_vehicles == 3
    assert [c.name for c in scenario.train.couplings] == ["uic-buffers-110mm-screw-coupling"] * 2
    assert scenario.train.vehicles[0] == load_vehicle("coach-26m-disc")


def test_sections_and_scalars(load: Load) -> None:
    scenario = load(
        """
        name = "mine"
        initial_speed = "250 km/h"
        description = "d"
        source = "s"
        running_resistance = false
        seed = 7
        [brake_command]
        time = "2 s"
        position = 3
        propagation_speed = "280 m/s"
        [track]
        gradient = "-5 permille"
        [solver]
        engine = "scipy"
        tolerance = 1e-8
        [[train]]
        vehicle = "coach-26m-disc"
        count = 3
        """
    )
    assert scenario.name == "mine"
    assert scenario.seed == 7
    assert scenario.running_resistance is False
    assert scenario.brake_command.time == 2.0
    assert scenario.brake_command.position == 3
    assert scenario.track.gradient == pytest.approx(-0.005)
    assert scenario.solver.engine == "scipy"
    assert scenario.solver.tolerance == 1e-8


def test_one_vehicle_train_has_no_coupling(load: Load) -> None:
    scenario = load('initial_speed = 10\n[[train]]\nvehicle = "coach-26m-disc"\n')
    assert scenario.train.n_vehicles == 1
    assert scenario.train.couplings == ()


def test_extends_changes_only_what_differs(load: Load) -> None:
    scenario = load(
        """
        initial_speed = "100 km/h"
        [[train]]
        vehicle = "heavy-coach"
        [vehicles.heavy-coach]
        extends = "coach-26m-disc"
        mass = "50 t"
        [vehicles.heavy-coach.brake]
        pad_friction = 0.38
        """
    )
    heavy = scenario.train.vehicles[0]
    base = load_vehicle("coach-26m-disc")
    assert heavy.name == "heavy-coach"
    assert heavy.mass == 50_000.0
    assert heavy.brake.pad_friction == 0.38
    assert heavy.brake.model_copy(update={"pad_friction": 0.35}) == base.brake
    expected = base.model_copy(update={"name": "heavy-coach", "mass": 50_000.0})
    assert heavy.model_copy(update={"brake": base.brake}) == expected


def test_extends_chain_and_resistance_law_change(load: Load) -> None:
    scenario = load(
        """
        initial_speed = 20
        [[train]]
        vehicle = "b"
        [vehicles.a]
        extends = "coach-26m-disc"
        length = "24.5 m"
        [vehicles.b]
        extends = "a"
        [vehicles.b.resistance]
        law = "davis"
        a = "1 kN"
        """
    )
    vehicle = scenario.train.vehicles[0]
    assert vehicle.length == 24.5
    assert vehicle.resistance.law == "davis"
    assert vehicle.resistance.a == 1000.0
    assert vehicle.resistance.headwind == 0.0  # the Davis default, nothing from 'specific'


def test_local_table_may_shadow_and_extend_a_library_entry(load: Load) -> None:
    scenario = load(MINIMAL + '[vehicles.coach-26m-disc]\nextends = "coach-26m-disc"\naxles = 2\n')
    assert all(v.axles == 2 for v in scenario.train.vehicles)


def test_per_entry_overrides(load: Load) -> None:
    scenario = load(
        """
        initial_speed = 20
        [[train]]
        vehicle = "loco-6axle-120t-disc"
        coupling = "soft-buffers"
        [[train]]
        vehicle = "coach-26m-disc"
        count = 2
        mass = "45 t"
        load = "2 t"
        [couplings.soft-buffers]
        extends = "uic-buffers-110mm-screw-coupling"
        [couplings.soft-buffers.buffers]
        stiffness_1 = "1.0 MN/m"
        """
    )
    loco, coach, _ = scenario.train.vehicles
    assert loco.coupling == "soft-buffers"
    assert coach.mass == 45_000.0
    assert coach.load == 2_000.0
    assert coach.name == "coach-26m-disc"
    first, second = scenario.train.couplings
    assert first.name == "soft-buffers"
    assert first.buffers.stiffness_1 == 1.0e6
    assert first.buffers.preload == 60_000.0  # inherited
    assert second.name == "uic-buffers-110mm-screw-coupling"


def test_vehicle_type_names_its_coupling(load: Load) -> None:
    scenario = load(
        """
        initial_speed = 20
        [[train]]
        vehicle = "c"
        count = 2
        [vehicles.c]
        extends = "coach-26m-disc"
        coupling = "stiff"
        [couplings.stiff]
        extends = "uic-buffers-110mm-screw-coupling"
        damping = "10 kN*s/m"
        """
    )
    assert scenario.train.couplings[0].name == "stiff"
    assert scenario.train.couplings[0].damping == 10_000.0


def test_parse_scenario_from_text() -> None:
    scenario = parse_scenario(MINIMAL, file="inline.toml")
    assert scenario.source_file == "inline.toml"
    assert scenario.name == "scenario"


# --- every kind of mistake ------------------------------------------------------------------

BAD_VALUES = [
    # (what is added to MINIMAL or replaces it, fragments the message must hold)
    (
        MINIMAL.replace("count = 3", 'count = 3\nmass = "-30 t"'),
        ["train[1].mass", "'-30 t'", "> 0 kg and ≤ 1e+06 kg", "out of range"],
    ),
    (
        MINIMAL.replace("count = 3", 'count = 3\nmass = "30 m"'),
        ["train[1].mass", "'30 m'", "wrong dimension", "kg"],
    ),
    (
        MINIMAL + "[solver]\ntolerance = 0.5\n",
        ["solver.tolerance", "0.5", "> 1e-12 and ≤ 0.01"],
    ),
    (
        MINIMAL + '[solver]\nengine = "rk4"\n',
        ["solver.engine", "'rk4'", "one of 'fast', 'scipy'"],
    ),
    (
        MINIMAL
        + '[vehicles.x]\nextends = "coach-26m-disc"\n[vehicles.x.brake]\npad_friction = 1.5\n',
        ["vehicles.x.brake.pad_friction", "1.5", "> 0 and ≤ 1"],
    ),
    (
        MINIMAL + '[track]\ngradient = "200 permille"\n',
        ["track.gradient", "'200 permille'", "-0.1 … 0.1"],
    ),
    (
        MINIMAL + "[brake_command]\nposition = 4\n",
        ["brake_command.position", "4", "1 … 3"],
    ),
    (
        MINIMAL.replace('initial_speed = "250 km/h"', 'initial_speed = "1000 km/h"'),
        ["initial_speed", "'1000 km/h'", "> 0 m/s and ≤ 150 m/s"],
    ),
    (
        MINIMAL.replace('initial_speed = "250 km/h"', ""),
        ["initial_speed", "missing", "> 0 m/s"],
    ),
    (
        'seed = "one"\n' + MINIMAL,
        ["seed", "'one'", "an integer ≥ 0"],
    ),
    (
        MINIMAL + "[vehicles.x]\naxles = 2.5\n",
        ["vehicles.x.mass", "missing", "> 0 kg"],
    ),
    (
        MINIMAL
        + '[vehicles.x]\nextends = "coach-26m-disc"\n[vehicles.x.resistance]\nlaw = "wende"\n',
        ["vehicles.x.resistance", "'none', 'davis', 'specific'"],
    ),
    (
        MINIMAL.replace("count = 3", "count = 0"),
        ["train[1].count", "0", "an integer, 1 … 1000"],
    ),
    (
        MINIMAL.replace("count = 3", "count = 2.5"),
        ["train[1].count", "2.5", "an integer, 1 … 1000"],
    ),
    # integers and booleans as TOML writes them: pydantic's lax mode would take these
    (
        MINIMAL + "[brake_command]\nposition = 9.0\n",
        ["field 'brake_command.position'", "9.0", "an integer ≥ 1"],
    ),
    (
        MINIMAL + '[brake_command]\nposition = "2"\n',
        ["field 'brake_command.position'", "'2'", "an integer ≥ 1"],
    ),
    (
        'seed = "3"\n' + MINIMAL,
        ["field 'seed'", "'3'", "an integer ≥ 0"],
    ),
    (
        'running_resistance = "no"\n' + MINIMAL,
        ["field 'running_resistance'", "'no'", "true or false"],
    ),
    (
        "running_resistance = 1\n" + MINIMAL,
        ["field 'running_resistance'", "(got 1)", "true or false"],
    ),
    (
        MINIMAL + "[solver]\nmax_steps = 1e6\n",
        ["field 'solver.max_steps'", "1000000.0", "an integer ≥ 100"],
    ),
]


@pytest.mark.parametrize(("text", "fragments"), BAD_VALUES)
def test_bad_values(load: Load, text: str, fragments: list[str]) -> None:
    assert_message(error_of(load, text), *fragments)


UNKNOWN_KEYS = [
    ("sed = 3\n" + MINIMAL, "sed", "seed"),
    (MINIMAL + "[solver]\ntolerence = 1e-6\n", "solver.tolerence", "tolerance"),
    (MINIMAL + "[brake_command]\npostion = 1\n", "brake_command.postion", "position"),
    (MINIMAL.replace("count = 3", "cuont = 3"), "train[1].cuont", "count"),
    (
        MINIMAL + '[vehicles.heavy-coach]\nextends = "coach-26m-disc"\n'
        "[vehicles.heavy-coach.brake]\npad_frction = 0.38\n",
        "vehicles.heavy-coach.brake.pad_frction",
        "pad_friction",
    ),
    (MINIMAL + '[vehicles.x]\nextend = "coach-26m-disc"\n', "vehicles.x.extend", "extends"),
    (
        MINIMAL + '[vehicles.x]\nextends = "coach-26m-disc"\n[vehicles.x.resistance]\nf00 = 0\n',
        "vehicles.x.resistance.f00",
        "f0",
    ),
    (
        MINIMAL + '[couplings.c]\nextends = "uic-buffers-110mm-screw-coupling"\n'
        "[couplings.c.buffers]\nstifness_1 = 1\n",
        "couplings.c.buffers.stifness_1",
        "stiffness_1",
    ),
]


@pytest.mark.parametrize(("text", "field", "suggestion"), UNKNOWN_KEYS)
def test_unknown_keys_suggest_the_closest(
    load: Load, text: str, field: str, suggestion: str
) -> None:
    error = error_of(load, text)
    assert_message(error, f"field '{field}'", f"did you mean '{suggestion}'?", "one of the keys")
    assert error.field == field


def test_name_of_a_type_is_reserved(load: Load) -> None:
    error = error_of(load, MINIMAL + '[vehicles.x]\nextends = "coach-26m-disc"\nname = "y"\n')
    assert_message(error, "vehicles.x.name", "table key")


@pytest.mark.parametrize(
    ("text", "field", "suggestion"),
    [
        (MINIMAL.replace("coach-26m-disc", "coach-26m-dsc"), "train[1].vehicle", "coach-26m-disc"),
        (
            MINIMAL.replace("count = 3", 'count = 3\ncoupling = "uic-buffers-110mm-screw"'),
            "train[1].coupling",
            "uic-buffers-110mm-screw-coupling",
        ),
        (MINIMAL + '[vehicles.x]\nextends = "coach-26m"\n', "vehicles.x.extends", "coach-26m-disc"),
        (
            MINIMAL + '[vehicles.x]\nextends = "coach-26m-disc"\ncoupling = "soft"\n'
            '[couplings.soft-buffers]\nextends = "uic-buffers-110mm-screw-coupling"\n',
            "vehicles.x.coupling",
            "soft-buffers",
        ),
    ],
)
def test_unknown_references(load: Load, text: str, field: str, suggestion: str) -> None:
    error = error_of(load, text)
    assert_message(error, f"field '{field}'", f"did you mean '{suggestion}'?", "library")
    assert error.field == field


def test_missing_vehicle_key(load: Load) -> None:
    error = error_of(load, "initial_speed = 1\n[[train]]\ncount = 2\n")
    assert_message(error, "train[1].vehicle", "missing", "coach-26m-disc")


def test_cyclic_extends(load: Load) -> None:
    error = error_of(
        load,
        MINIMAL + '[vehicles.a]\nextends = "b"\n[vehicles.b]\nextends = "c"\n'
        '[vehicles.c]\nextends = "a"\n',
    )
    assert_message(error, "cyclic 'extends'", "a → b → c → a", ".extends", "valid: a type that")


def test_non_physical_characteristic(load: Load) -> None:
    error = error_of(
        load,
        MINIMAL + '[couplings.c]\nextends = "uic-buffers-110mm-screw-coupling"\n'
        '[couplings.c.buffers]\ninflection_stroke = "250 mm"\n',
    )
    assert_message(error, "couplings.c.buffers", "precompression < inflection_stroke < stroke")


def test_non_physical_brake(load: Load) -> None:
    error = error_of(
        load,
        MINIMAL.replace("count = 3", 'count = 3\nmass = "30 t"')
        + '[vehicles.x]\nextends = "coach-26m-disc"\n'
        + '[vehicles.x.brake]\nwheel_diameter = "400 mm"\n',
    )
    assert_message(error, "vehicles.x.brake", "mean_friction_radius")


@pytest.mark.parametrize(
    ("text", "fragments"),
    [
        ('initial_speed = "250 km/h"\n', ["field 'train'", "empty", "[[train]]"]),
        ('initial_speed = "250 km/h"\ntrain = []\n', ["field 'train'", "empty"]),
        ('initial_speed = 1\ntrain = "coach"\n', ["field 'train'", "array of tables"]),
        ("vehicles = 3\n" + MINIMAL, ["field 'vehicles'", "[vehicles.NAME]"]),
        (MINIMAL + "[vehicles]\nx = 3\n", ["field 'vehicles.x'", "expected a table"]),
        ("source = 3\n" + MINIMAL, ["field 'source'", "string"]),
    ],
)
def test_bad_structure(load: Load, text: str, fragments: list[str]) -> None:
    assert_message(error_of(load, text), *fragments)


def test_toml_syntax_error_gives_the_line(load: Load) -> None:
    error = error_of(load, 'initial_speed = "250 km/h"\nseed = = 3\n')
    assert_message(error, "invalid TOML", "line 2")


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.toml"
    with pytest.raises(ScenarioError, match="file not found") as info:
        load_scenario(path)
    assert str(path) in str(info.value)
    assert info.value.file == str(path)


def test_directory_is_not_a_file(tmp_path: Path, monkeypatch) -> None:
    with pytest.raises(ScenarioError, match="not a file"):
        load_scenario(tmp_path)
    (tmp_path / "runs").mkdir()
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ScenarioError, match="not a file") as info:  # not "unknown case"
        load_scenario("runs")
    assert str(info.value) == "runs: not a file"


def test_error_in_inherited_value_points_at_the_table_that_wrote_it(load: Load) -> None:
    error = error_of(
        load,
        MINIMAL.replace("coach-26m-disc", "b")
        + '[vehicles.a]\nextends = "coach-26m-disc"\nlength = "-1 m"\n'
        '[vehicles.b]\nextends = "a"\n',
    )
    assert error.field == "vehicles.a.length"
    assert error.value == "-1 m"


def test_entries_are_counted_from_one(load: Load) -> None:
    error = error_of(
        load,
        MINIMAL + '[[train]]\nvehicle = "loco-6axle-120t-disc"\nmass = "0 t"\n',
    )
    assert error.field == "train[2].mass"
    assert error.value == "0 t"
    assert error.valid == "> 0 kg and ≤ 1e+06 kg (> 0 t and ≤ 1000 t)"


def test_unbraked_vehicle(load):
    """``brake = "none"`` replaces an inherited brake: the wagon is unbraked."""
    scenario = load(
        """
        initial_speed = "100 km/h"
        [vehicles.dead-coach]
        extends = "coach-26m-disc"
        brake = "none"
        [[train]]
        vehicle = "coach-26m-disc"
        [[train]]
        vehicle = "dead-coach"
        """
    )
    assert scenario.train.vehicles[0].brake is not None
    assert scenario.train.vehicles[1].brake is None


def test_the_source_text_is_kept_and_updated_takes_it_as_a_file_does():
    """``source`` is a key of a scenario file; the scenario keeps it (it was checked, then
    dropped), and ``updated()`` takes the file's key names, ``source`` among them."""
    case = load_scenario("coaches-10x30t")
    assert case.source.startswith("Cruceanu")
    assert case.updated(source="my citation").source == "my citation"
    with pytest.raises(ScenarioError, match="did you mean 'source'"):
        case.updated(sauce="my citation")


def test_a_byte_order_mark_is_skipped(tmp_path: Path) -> None:
    """Some Windows editors start a UTF-8 file with one: "Invalid statement (line 1)"."""
    path = tmp_path / "bom.toml"
    path.write_bytes("\ufeff".encode() + MINIMAL.encode())
    assert (
        load_scenario(path).train.n_vehicles == parse_scenario(MINIMAL, file="m").train.n_vehicles
    )


def test_an_output_step_longer_than_the_run_is_refused() -> None:
    text = MINIMAL + '\n[solver]\nmax_time = "5 s"\noutput_step = "8 s"\n'
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="s.toml")
    assert info.value.field == "solver.output_step"
    assert "valid: > 0 s and ≤ 5 s (max_time)" in str(info.value)


def test_a_constant_gradient_beside_a_profile_is_refused() -> None:
    """The profile replaced it without a word."""
    text = MINIMAL + (
        '\n[track]\ngradient = "10 permille"\n[track.profile]\n'
        'position = ["0 m", "500 m"]\ngradient = ["0", "5 permille"]\n'
    )
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="s.toml")
    assert info.value.field == "track.gradient" and "replaces it" in str(info.value)
    fine = text.replace('gradient = "10 permille"\n', "")
    assert parse_scenario(fine, file="s.toml").track.profile is not None


def test_a_count_beyond_any_real_train_is_an_error(load: Load) -> None:
    """``count = 20000`` (a slip for 20) ran for minutes, and 1e8 ended in a MemoryError
    traceback; a train of more than 1000 vehicles is now an error naming the entry."""
    error = error_of(load, MINIMAL.replace("count = 3", "count = 20000"))
    assert error.field == "train[1].count" and error.value == 20000
    assert error.valid == "an integer, 1 … 1000"
    two = MINIMAL.replace("count = 3", "count = 600") + (
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 600\n'
    )
    error = error_of(load, two)
    assert error.field == "train[2].count" and "1 … 400" in error.valid
    assert load(MINIMAL.replace("count = 3", "count = 1000")).train.n_vehicles == 1000
