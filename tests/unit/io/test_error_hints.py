"""Messages for mistakes found by checks across fields and by pydantic's type checks: each
names the field as written (down to the list item), the value as written and the valid range;
a table where an array of tables belongs, or a value where a table belongs, gets a TOML hint."""

from __future__ import annotations

import re
from collections.abc import Callable

import pytest

from brakewave.errors import ScenarioError
from brakewave.io import parse_scenario
from brakewave.scenario import Scenario

Load = Callable[[str], Scenario]

HEAD = 'initial_speed = "100 km/h"\n'
TRAIN = '[[train]]\nvehicle = "x"\n'


def schedule(step: str) -> str:
    return f"""{HEAD}[brake_command]
kind = "schedule"
[[brake_command.schedule]]
time = "0 s"
action = "service"
reduction = "1 bar"
{step}
[[train]]
vehicle = "coach-26m-disc"
"""


def vehicle(parent: str, body: str) -> str:
    return f'{HEAD}[vehicles.x]\nextends = "{parent}"\n{body}\n{TRAIN}'


def adhesion(*sections: tuple[str, str]) -> str:
    tables = "".join(
        f'[[track.adhesion.sections]]\nstart = "{a}"\nend = "{b}"\nfactor = 0.4\n'
        for a, b in sections
    )
    return f'{HEAD}[track.adhesion]\nmean = 0.12\n{tables}[[train]]\nvehicle = "coach-26m-disc"\n'


CASES = {
    "rate zero": (
        schedule('rate = "0 bar/s"'),
        "brake_command.schedule[1].rate",
        "0 bar/s",
        "> 0 Pa/s",
    ),
    "rate unit": (
        schedule('rate = "0.1 bar"'),
        "brake_command.schedule[1].rate",
        "0.1 bar",
        "> 0 Pa/s",
    ),
    "sections overlap": (
        adhesion(("800 m", "1100 m"), ("1000 m", "1200 m")),
        "track.adhesion.sections[2].start",
        "1000 m",
        "≥ 1100 m",
    ),
    "sections out of order": (
        adhesion(("800 m", "1100 m"), ("200 m", "300 m")),
        "track.adhesion.sections[2].start",
        "200 m",
        "≥ 1100 m",
    ),
    "section end before start": (
        adhesion(("800 m", "700 m")),
        "track.adhesion.sections[1].end",
        "700 m",
        "> 800 m",
    ),
    "pad curve speeds decrease": (
        vehicle(
            "coach-26m-disc",
            '[vehicles.x.brake.pad_friction_curve]\nspeed = ["0 km/h", "100 km/h", "50 km/h"]\n'
            "friction = [0.3, 0.3, 0.3]",
        ),
        "vehicles.x.brake.pad_friction_curve.speed[3]",
        "50 km/h",
        "> 27.7778 m/s = 100 km/h",
    ),
    "pad curve friction": (
        vehicle(
            "coach-26m-disc",
            '[vehicles.x.brake.pad_friction_curve]\nspeed = ["0 km/h", "100 km/h"]\n'
            "friction = [0.3, 1.3]",
        ),
        "vehicles.x.brake.pad_friction_curve.friction[2]",
        1.3,
        "> 0 and ≤ 1",
    ),
    "eddy-current force": (
        vehicle(
            "coach-26m-disc",
            '[vehicles.x.eddy_current_brake]\nspeed = ["0 km/h", "100 km/h"]\n'
            'force = ["0 kN", "900 kN"]',
        ),
        "vehicles.x.eddy_current_brake.force[2]",
        "900 kN",
        "0 … 500 kN",
    ),
    "eddy-current table lengths": (
        vehicle(
            "coach-26m-disc",
            '[vehicles.x.eddy_current_brake]\nspeed = ["0 km/h", "100 km/h"]\n'
            'force = ["0 kN", "9 kN", "10 kN"]',
        ),
        "vehicles.x.eddy_current_brake.force",
        ["0 kN", "9 kN", "10 kN"],
        "a list of 2 values",
    ),
    "eddy-current speed unit": (
        vehicle(
            "coach-26m-disc",
            '[vehicles.x.eddy_current_brake]\nspeed = ["0 km/h", "100 km"]\n'
            'force = ["0 kN", "9 kN"]',
        ),
        "vehicles.x.eddy_current_brake.speed[2]",
        "100 km",
        "m/s",
    ),
    "max_pressure_empty": (
        vehicle("wagon-4axle-block", '[vehicles.x.distributor]\nmax_pressure_empty = "4 bar"'),
        "vehicles.x.distributor.max_pressure_empty",
        "4 bar",
        "≤ 380000 Pa = 3.8 bar",
    ),
    "continuous load control": (
        vehicle(
            "wagon-4axle-block",
            '[vehicles.x.distributor]\nload_control = "continuous"\nempty_mass = "30 t"\n'
            'loaded_mass = "20 t"',
        ),
        "vehicles.x.distributor.loaded_mass",
        "20 t",
        "> 30000 kg = 30 t",
    ),
    "gradient profile": (
        f"{HEAD}[track.profile]\nposition = [0, 100, 50]\ngradient = [0, 0.01, 0.0]\n"
        '[[train]]\nvehicle = "coach-26m-disc"\n',
        "track.profile.position[3]",
        50,
        "> 100 m",
    ),
}


@pytest.mark.parametrize("case", CASES)
def test_message_names_field_value_and_range(load: Load, case: str) -> None:
    text, field, value, valid = CASES[case]
    with pytest.raises(ScenarioError) as info:
        load(text)
    error = info.value
    assert error.file.endswith("case.toml")
    assert error.field == field, str(error)
    assert error.value == value, str(error)
    assert error.valid is not None and valid in error.valid, str(error)


def test_continuous_control_without_masses_says_what_to_set(load: Load) -> None:
    text = vehicle("wagon-4axle-block", '[vehicles.x.distributor]\nload_control = "continuous"')
    with pytest.raises(ScenarioError, match="set both") as info:
        load(text)
    assert info.value.field == "vehicles.x.distributor.loaded_mass"
    assert "empty_mass = 0 kg" in str(info.value)


def test_single_schedule_table_gets_the_array_hint(load: Load) -> None:
    text = f"""{HEAD}[brake_command]
kind = "schedule"
[brake_command.schedule]
time = "0 s"
action = "service"
reduction = "1 bar"
[[train]]
vehicle = "coach-26m-disc"
"""
    with pytest.raises(ScenarioError) as info:
        load(text)
    assert info.value.field == "brake_command.schedule"
    assert info.value.valid == "write [[brake_command.schedule]] for each step"
    assert "valid list" not in str(info.value)


@pytest.mark.parametrize(
    ("key", "value", "header"),
    [
        ("wsp", "true", "[vehicles.x.wsp]"),
        ("track_brake", '"off"', "[vehicles.x.track_brake]"),
        ("eddy_current_brake", "3", "[vehicles.x.eddy_current_brake]"),
    ],
)
def test_a_value_for_a_table_names_the_table_and_its_keys(
    load: Load, key: str, value: str, header: str
) -> None:
    with pytest.raises(ScenarioError) as info:
        load(vehicle("coach-26m-disc", f"{key} = {value}"))
    text = str(info.value)
    assert info.value.field == f"vehicles.x.{key}"
    assert f"a table {header} with the keys" in text
    assert f"or 'none' for no {key}" in text
    assert "instance of" not in text


def test_a_value_for_the_adhesion_table(load: Load) -> None:
    text = f'{HEAD}[track]\nadhesion = "wet"\n[[train]]\nvehicle = "coach-26m-disc"\n'
    with pytest.raises(ScenarioError) as info:
        load(text)
    assert info.value.field == "track.adhesion" and info.value.value == "wet"
    assert "a table [track.adhesion] with the keys 'mean'" in str(info.value)


@pytest.mark.parametrize(
    ("parent", "key"),
    [
        ("coach-26m-disc-mg", "track_brake"),
        ("coach-26m-disc-ecb", "eddy_current_brake"),
        ("coach-26m-disc-wsp", "wsp"),
        ("coach-26m-disc", "brake"),
    ],
)
def test_none_removes_an_inherited_table(load: Load, parent: str, key: str) -> None:
    scenario = load(vehicle(parent, f'{key} = "none"'))
    assert getattr(scenario.train.vehicles[0], key) is None


def test_none_then_a_new_rail_brake(load: Load) -> None:
    """An Mg coach turned into an eddy-current coach: the inherited track brake removed."""
    scenario = load(
        vehicle("coach-26m-disc-mg", 'track_brake = "none"\n[vehicles.x.eddy_current_brake]')
    )
    coach = scenario.train.vehicles[0]
    assert coach.track_brake is None and coach.eddy_current_brake is not None


def test_both_rail_brakes_point_at_the_way_out(load: Load) -> None:
    with pytest.raises(ScenarioError, match="not both") as info:
        load(vehicle("coach-26m-disc-mg", "[vehicles.x.eddy_current_brake]"))
    assert "track_brake = 'none'" in info.value.valid


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ('initial_speed = true\n[[train]]\nvehicle = "coach-26m-disc"\n', "initial_speed"),
        (
            'initial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\nmass = true\n',
            "train[1].mass",
        ),
        (
            'initial_speed = "100 km/h"\n[brake_command]\nposition = true\n'
            '[[train]]\nvehicle = "coach-26m-disc"\n',
            "brake_command.position",
        ),
    ],
)
def test_true_or_false_is_not_a_number(text, field):
    """TOML booleans are not taken as 1 (pydantic's lax mode would)."""
    with pytest.raises(ScenarioError, match=rf"field '{re.escape(field)}': expected a"):
        parse_scenario(text, file="bool.toml")


def test_a_single_train_table_gets_the_array_hint():
    text = 'initial_speed = "100 km/h"\n[train]\nvehicle = "coach-26m-disc"\n'
    with pytest.raises(ScenarioError, match=r"valid: write \[\[train\]\] \(two brackets\)"):
        parse_scenario(text, file="train.toml")


def test_a_cycling_wsp_needs_a_utilisation_above_one_half():
    text = (
        'initial_speed = "100 km/h"\n[track.adhesion]\nmean = 0.1\n'
        '[vehicles.v]\nextends = "coach-26m-disc-wsp"\n[vehicles.v.wsp]\nutilisation = 0.4\n'
        '[[train]]\nvehicle = "v"\n'
    )
    with pytest.raises(ScenarioError, match=r"vehicles.v.wsp.utilisation.*valid: > 0.5 … 1"):
        parse_scenario(text, file="wsp.toml")
    parse_scenario(
        text.replace("utilisation = 0.4", 'utilisation = 0.4\ncontrol = "lag"'), file="w"
    )


@pytest.mark.parametrize(
    ("text", "field", "valid"),
    [
        (
            '[vehicles.c]\nextends = "coach-26m-disc"\n[vehicles.c.brake]\nkind = "disc"\n'
            'mean_friction_radius = 0.5\n[[train]]\nvehicle = "c"\ncount = 2\n',
            "vehicles.c.brake.mean_friction_radius",
            "valid: > 0 m and < 0.46 m (half the wheel_diameter)",
        ),
        (
            '[couplings.bad]\nextends = "uic-buffers-110mm-screw-coupling"\n'
            '[couplings.bad.buffers]\ninflection_stroke = "250 mm"\n'
            '[[train]]\nvehicle = "coach-26m-disc"\ncount = 2\ncoupling = "bad"\n',
            "couplings.bad.buffers.inflection_stroke",
            "valid: > 0.002 m (precompression) and < 0.22 m (stroke)",
        ),
        (
            '[brake_command]\nkind = "schedule"\n[[brake_command.schedule]]\ntime = "5 s"\n'
            'action = "emergency"\n[[brake_command.schedule]]\ntime = "2 s"\n'
            'action = "release"\n[[train]]\nvehicle = "coach-26m-disc"\ncount = 2\n',
            "brake_command.schedule[2].time",
            "valid: ≥ 5 s (the step before)",
        ),
    ],
)
def test_checks_across_fields_name_the_field_and_its_range(text, field, valid) -> None:
    """A check that compares fields names the one to change and its valid range, like a
    single field's check (they named the table and gave no range)."""
    with pytest.raises(ScenarioError) as caught:
        parse_scenario('initial_speed = "100 km/h"\n' + text, file="bad.toml")
    message = str(caught.value)
    assert message.startswith(f"bad.toml, field '{field}': ")
    assert message.endswith(valid)


@pytest.mark.parametrize(
    ("text", "field", "message", "valid"),
    [
        (  # said "give `friction` exactly when material = 'custom'", no field or range
            vehicle("coach-24m-block", '[vehicles.x.brake]\nmaterial = "custom"'),
            "vehicles.x.brake.friction",
            "material = 'custom' needs its friction law",
            "a [brake.friction] table of the Karwatzki parameters k1 … k5",
        ),
        (  # said "List should have at least 1 item after validation"; valid "a quantity in m"
            f"{HEAD}[track.profile]\nposition = []\ngradient = []\n"
            '[[train]]\nvehicle = "coach-26m-disc"\n',
            "track.profile.position",
            "too few items (0), at least 1",
            "a list of at least 1 item, each a quantity in m",
        ),
        (
            vehicle(
                "coach-26m-disc",
                '[vehicles.x.brake.pad_friction_curve]\nspeed = ["0 km/h"]\nfriction = [0.3]',
            ),
            "vehicles.x.brake.pad_friction_curve.speed",
            "too few items (1), at least 2",
            "a list of 2 … 8 items",
        ),
    ],
)
def test_cross_field_and_length_errors_name_the_field_and_range(text, field, message, valid):
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="e.toml")
    error = info.value
    assert (error.field, error.message, error.valid) == (field, message, valid)


def test_the_keys_offered_leave_out_what_the_package_sets_itself():
    """'source_file', which the loader writes, was offered among the valid keys."""
    import brakewave as bw

    with pytest.raises(ScenarioError) as info:
        parse_scenario(
            f'{HEAD}sourcefile = "x"\n[[train]]\nvehicle = "coach-26m-disc"\n', file="e.toml"
        )
    assert "source_file" not in info.value.valid and "'solver'" in info.value.valid
    with pytest.raises(ScenarioError) as info:
        bw.load_scenario("coaches-10x30t").updated(sourcefile="x")
    assert "source_file" not in str(info.value)


def test_an_adhesion_fluctuation_faster_than_the_wsp_is_refused():
    """A correlation time of 1e-4 s (valid then) took 113 s for ten coaches, 0.01 m of
    correlation distance ran into the step limit: both now have a lower limit."""
    text = adhesion().replace("mean = 0.12\n", 'mean = 0.12\ncorrelation_time = "1e-4 s"\n')
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="fast.toml")
    assert info.value.field == "track.adhesion.correlation_time"
    assert info.value.valid == "0.05 … 600 s"
    text = adhesion().replace("mean = 0.12\n", 'mean = 0.12\ncorrelation_distance = "1 cm"\n')
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="fast.toml")
    assert info.value.valid == "1 … 10000 m"


LOAD_CONTROL_CASES = {
    "pressure without its unit": (
        "max_pressure = 3.8",
        "vehicles.x.distributor.max_pressure",
        3.8,
        "max_pressure_empty (220000 Pa = 2.2 bar) must not exceed max_pressure (3.8 Pa = "
        '3.8e-05 bar): a pressure written without a unit is read in Pa (write "3.8 bar")',
        "≥ 220000 Pa = 2.2 bar (max_pressure_empty) and ≤ 1e+06 Pa = 10 bar",
    ),
    "pressure below the inherited empty one": (
        'max_pressure = "2 bar"',
        "vehicles.x.distributor.max_pressure",
        "2 bar",
        "max_pressure_empty (220000 Pa = 2.2 bar) must not exceed max_pressure (200000 Pa = 2 bar)",
        "≥ 220000 Pa = 2.2 bar (max_pressure_empty) and ≤ 1e+06 Pa = 10 bar",
    ),
    "both written, the pressure without its unit": (
        'max_pressure = 3.8\nmax_pressure_empty = "2.2 bar"',
        "vehicles.x.distributor.max_pressure",
        3.8,
        "max_pressure_empty (220000 Pa = 2.2 bar) must not exceed max_pressure (3.8 Pa = "
        '3.8e-05 bar): a pressure written without a unit is read in Pa (write "3.8 bar")',
        "≥ 220000 Pa = 2.2 bar (max_pressure_empty) and ≤ 1e+06 Pa = 10 bar",
    ),
    "both written, the empty pressure too high": (
        'max_pressure = "3 bar"\nmax_pressure_empty = "3.5 bar"',
        "vehicles.x.distributor.max_pressure_empty",
        "3.5 bar",
        "max_pressure_empty (350000 Pa = 3.5 bar) must not exceed max_pressure (300000 Pa = 3 bar)",
        "> 0 Pa and ≤ 300000 Pa = 3 bar (max_pressure)",
    ),
}


@pytest.mark.parametrize("case", LOAD_CONTROL_CASES)
def test_a_load_control_error_is_blamed_on_the_users_table(case: str) -> None:
    """A wagon extending the library's with ``max_pressure = 3.8`` (3.8 Pa): the inherited
    max_pressure_empty of 2.2 bar then exceeds it, and the message named the packaged
    library's max_pressure_empty (got '2.2 bar') instead of the user's max_pressure, without
    the "write 3.8 bar" that the same mistake on a coach is told."""
    body, field, value, message, valid = LOAD_CONTROL_CASES[case]
    text = vehicle("wagon-4axle-block", f"[vehicles.x.distributor]\n{body}")
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="wagon.toml")
    error = info.value
    assert (error.file, error.field, error.value) == ("wagon.toml", field, value)
    assert (error.message, error.valid) == (message, valid)


def test_both_correlations_name_the_field_and_the_way_out() -> None:
    """They named the table 'track.adhesion', without the value or a valid part."""
    text = adhesion().replace(
        "mean = 0.12\n", 'mean = 0.12\ncorrelation_time = "2 s"\ncorrelation_distance = "50 m"\n'
    )
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="both.toml")
    error = info.value
    assert (error.field, error.value) == ("track.adhesion.correlation_time", "2 s")
    assert error.valid == "no correlation_time beside a correlation_distance (remove one of them)"


@pytest.mark.parametrize("reduction", ["", 'reduction = "0.5 bar"\n'])
def test_a_release_before_any_application_is_refused(reduction: str) -> None:
    """A schedule whose first step is a release without a reduction was accepted, and the
    run braked nothing for 600 s (with 0.5 bar left it was refused, naming 'brake_command')."""
    text = (
        f'{HEAD}[brake_command]\nkind = "schedule"\n[[brake_command.schedule]]\ntime = "0 s"\n'
        f'action = "release"\n{reduction}[[brake_command.schedule]]\ntime = "5 s"\n'
        'action = "service"\nreduction = "1 bar"\n[[train]]\nvehicle = "coach-26m-disc"\n'
    )
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="release.toml")
    assert str(info.value) == (
        "release.toml, field 'brake_command.schedule[1].action': step 1 (release at 0 s) comes "
        "before any application, and a release before any application releases nothing (got "
        "'release'); valid: 'emergency' or 'service' (a release follows an application)"
    )


def command(body: str) -> str:
    return f'{HEAD}[brake_command]\n{body}\n[[train]]\nvehicle = "coach-26m-disc"\n'


SERVICE = 'time = "0 s"\naction = "service"\nreduction = "0.4 bar"\n'


def second_step(body: str) -> str:
    """A schedule of a 0.4 bar service step at 0 s and the step ``body`` at 5 s."""
    steps = f'[[brake_command.schedule]]\n{SERVICE}[[brake_command.schedule]]\ntime = "5 s"\n'
    return command(f'kind = "schedule"\n{steps}{body}')


COMMAND_CASES = {
    "rate on a release": (
        second_step('action = "release"\nrate = "0.1 bar/s"'),
        "brake_command.schedule[2].rate",
        "the 'release' step at 5 s does not use 'rate' (a rate is how fast a service step "
        "draws the brake pipe down; a release sets the reduction that remains): remove it",
        "0.1 bar/s",
        "no rate (a 'release' step takes none: 'service' steps do, > 0 Pa/s)",
    ),
    "reduction on an emergency": (
        second_step('action = "emergency"\nreduction = "1 bar"'),
        "brake_command.schedule[2].reduction",
        "the 'emergency' step at 5 s does not use 'reduction' (an emergency vents the brake "
        "pipe completely): remove it",
        "1 bar",
        "0, or no reduction (an 'emergency' step takes none: 'service' and 'release' steps do)",
    ),
    "service without its reduction": (
        second_step('action = "service"'),
        "brake_command.schedule[2].reduction",
        "the 'service' step at 5 s needs its brake-pipe 'reduction'",
        None,
        "0 … 500000 Pa (0 … 5 bar); 0.4–1.5 bar is usual, 1.5 bar = full service (physics.md §1.1)",
    ),
    "schedule without steps": (
        command('kind = "schedule"'),
        "brake_command.schedule",
        "a 'schedule' command needs at least one [[brake_command.schedule]] step",
        None,
        "at least one [[brake_command.schedule]] table with 'time' and 'action' (or kind = "
        "'emergency' without steps)",
    ),
    "steps of an emergency": (
        command(f'kind = "emergency"\n[[brake_command.schedule]]\n{SERVICE}'),
        "brake_command.kind",
        "steps are given but kind is 'emergency'; set kind = 'schedule'",
        "emergency",
        "'schedule' with [[brake_command.schedule]] steps ('emergency' takes none)",
    ),
    "steps of the default emergency": (
        command(f"position = 1\n[[brake_command.schedule]]\n{SERVICE}"),
        "brake_command.kind",
        "steps are given but kind is 'emergency' (the default); set kind = 'schedule'",
        None,
        "'schedule' with [[brake_command.schedule]] steps ('emergency' takes none)",
    ),
    "a release leaving more than the pipe has": (
        second_step('action = "release"\nreduction = "0.5 bar"'),
        "brake_command.schedule[2].reduction",
        "step 2 (release at 5 s) leaves a reduction of 0.5 bar, but the brake pipe is reduced "
        "by only 0.4 bar then: a release can only lower the reduction",
        "0.5 bar",
        "0 … 40000 Pa (0 … 0.4 bar)",
    ),
}


@pytest.mark.parametrize("case", COMMAND_CASES)
def test_brake_command_mistakes_name_the_field_and_its_valid_values(case: str) -> None:
    """They named the step or the command ('brake_command.schedule[1]', 'brake_command'), put
    the valid range in the message or gave none, and a rate on a release was told that "an
    emergency vents the brake pipe"."""
    text, field, message, value, valid = COMMAND_CASES[case]
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, file="cmd.toml")
    error = info.value
    assert (error.field, error.message, error.value, error.valid) == (field, message, value, valid)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            "[vehicles.x.wsp]\nutilisation = 0.4",
            "case.toml, field 'vehicles.x.wsp.utilisation': with control = 'cycle' the force runs "
            "between 2·utilisation − 1 and 1 of the adhesion, so utilisation must exceed 0.5 "
            "(got 0.4); valid: > 0.5 … 1 (or control = 'lag')",
        ),
        (
            '[vehicles.x.distributor.table]\ntime = ["0.1 s", "4 s"]\npressure_fraction = [0, 1]',
            "case.toml, field 'vehicles.x.distributor.table.time[1]': the first time of a filling "
            "table must be 0 s (got '0.1 s'); valid: 0 s",
        ),
    ],
)
def test_the_value_is_given_once(body: str, message: str) -> None:
    """The message said "(got 0.4) (got 0.4)": the check's own words and the format's."""
    with pytest.raises(ScenarioError) as info:
        parse_scenario(vehicle("coach-26m-disc", body), file="case.toml")
    assert str(info.value) == message
