"""Study files: keys, units and one clear error per mistake."""

from __future__ import annotations

from pathlib import Path

import pytest

from brakewave.errors import ScenarioError
from brakewave.studies import count, parse_study

BASE = """
base = "coaches-10x30t"
seed = 1
samples = 3
[[grid]]
field = "initial_speed"
values = ["200 km/h", "250 km/h"]
[[random]]
field = "train.vehicles[*].brake.pad_friction"
distribution = "normal"
mean = 0.35
std = 0.02
low = 0.3
high = 0.4
per_item = true
[limits]
max_compression = "500 kN"
"""


def _parse(text: str):
    return parse_study(text, file="s.toml", directory=Path("."))


def test_units_are_converted_and_variants_counted() -> None:
    study = _parse(BASE)
    assert study.grid[0].values == pytest.approx((200 / 3.6, 250 / 3.6))
    assert study.limits == {"max_compression": 500e3}
    assert count(study) == 2 * 3


@pytest.mark.parametrize(
    ("change", "field", "words"),
    [
        (("seed = 1", "sed = 1"), "sed", "did you mean 'seed'"),
        (('"200 km/h"', '"200 kg"'), "grid[1].values[1]", "wrong dimension"),
        (('"200 km/h"', '"900 km/h"'), "grid[1].values[1]", "out of range"),
        (("pad_friction", "pad_fiction"), "random[1].field", "did you mean 'pad_friction'"),
        (('"normal"', '"gauss"'), "random[1].distribution", "unknown distribution"),
        (("high = 0.4", "high = 1.4"), "random[1].high", "out of range"),
        (("per_item = true", ""), "random[1].per_item", "true or false"),
        (
            ('max_compression = "500 kN"', 'max_pressure = "5 bar"'),
            "limits.max_pressure",
            "unknown key",
        ),
        (("coaches-10x30t", "coaches-10x31t"), "base", "unknown case"),
    ],
)
def test_mistakes_name_file_field_and_range(change, field, words) -> None:
    with pytest.raises(ScenarioError) as info:
        _parse(BASE.replace(*change))
    assert info.value.file == "s.toml"
    assert info.value.field == field
    assert words in str(info.value)


def test_composition_errors_name_the_composition() -> None:
    text = (
        BASE + '[[composition]]\nname = "a"\ntrain = [{ vehicle = "coach-26m-disk", count = 2 }]\n'
    )
    with pytest.raises(ScenarioError) as info:
        _parse(text)
    assert info.value.file == "s.toml"
    assert info.value.field == "composition[1].train[1].vehicle"


def test_inline_base_and_compositions() -> None:
    text = """
[base]
initial_speed = "100 km/h"
[[base.train]]
vehicle = "coach-26m-disc"
count = 3
[[composition]]
name = "three"
train = [{ vehicle = "coach-26m-disc", count = 3 }]
[[composition]]
name = "five heavy"
train = [{ vehicle = "coach-26m-disc", count = 5, mass = "50 t" }]
"""
    study = _parse(text)
    assert [c.name for c in study.compositions] == ["three", "five heavy"]
    assert len(study.compositions[1].scenario["train"]["vehicles"]) == 5
    assert study.seed is None and count(study) == 2


TWO_TRAINS = """
base = "coaches-10x30t"
[[grid]]
field = "{field}"
values = {values}
[[composition]]
name = "ten"
train = [{{ vehicle = "coach-26m-disc", count = 10 }}]
[[composition]]
name = "six"
train = [{{ vehicle = "coach-26m-disc", count = 6 }}]
"""


@pytest.mark.parametrize(
    ("field", "values", "where", "words"),
    [
        (
            "brake_command.position",
            "[1, 10]",
            "grid[1].values[2]",
            "the driver's brake valve is outside the train of 6 vehicles (at "
            "brake_command.position) in composition 'six' (got 10); valid: an integer 1 … 6",
        ),
        ("train.vehicles[8].mass", '["30 t"]', "grid[1].field", "index out of range"),
    ],
)
def test_grid_is_checked_against_every_composition(field, values, where, words) -> None:
    # Checked against the first composition only, these studies started and stopped with
    # an error in the middle of the run, after the variants of the ten-coach train.
    with pytest.raises(ScenarioError) as info:
        _parse(TWO_TRAINS.format(field=field, values=values))
    assert info.value.field == where
    assert words in str(info.value) and "in composition 'six'" in str(info.value)


@pytest.mark.parametrize(
    ("change", "text"),
    [
        (("initial_speed", "train.vehicles[11].mass"), '["30 t"]'),
        (("initial_speed", "track.adhesion.mean"), "[0.1]"),
    ],
)
def test_a_path_missing_from_the_scenario_names_the_field_key(change, text) -> None:
    study = BASE.replace(*change).replace('["200 km/h", "250 km/h"]', text)
    with pytest.raises(ScenarioError) as info:
        _parse(study)
    assert info.value.field == "grid[1].field"


@pytest.mark.parametrize(
    "second",
    [
        '[[grid]]\nfield = "initial_speed"\nvalues = ["150 km/h", "160 km/h"]\n',
        '[[random]]\nfield = "initial_speed"\ndistribution = "uniform"\nlow = "100 km/h"\n'
        'high = "160 km/h"\n',
    ],
)
def test_a_field_varied_twice_is_an_error_naming_both_tables(second) -> None:
    """The later table silently won: a grid axis vanished, or each grid point repeated the
    same draws."""
    text = 'base = "coaches-10x30t"\nseed = 1\n[[grid]]\nfield = "initial_speed"\n'
    text += 'values = ["100 km/h"]\n' + second
    with pytest.raises(ScenarioError) as info:
        parse_study(text, file="s.toml", directory=Path("."))
    assert info.value.field in ("grid[2].field", "random[1].field")
    assert "varied already by grid[1]" in str(info.value)


def test_a_small_study_is_cut_into_chunks_the_workers_can_share() -> None:
    """Nine variants made one chunk of the default 50, run by one worker of two."""
    text = 'base = "coaches-10x30t"\n[[grid]]\nfield = "initial_speed"\n'
    text += "values = [" + ", ".join(f'"{v} km/h"' for v in range(100, 190, 10)) + "]\n"
    assert parse_study(text, file="s.toml", directory=Path(".")).chunk_size == 1
    many = 'base = "coaches-10x30t"\nseed = 1\nsamples = 2000\n[[random]]\n'
    many += (
        'field = "initial_speed"\ndistribution = "uniform"\nlow = "100 km/h"\nhigh = "200 km/h"\n'
    )
    assert parse_study(many, file="s.toml", directory=Path(".")).chunk_size == 50
    given = text.replace("[[grid]]", "chunk_size = 7\n[[grid]]", 1)
    assert parse_study(given, file="s.toml", directory=Path(".")).chunk_size == 7
