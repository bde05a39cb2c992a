"""Variants: numbering, paths and reproducible draws."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brakewave.errors import ScenarioError
from brakewave.studies import count, parse_study, variant
from brakewave.studies.evaluate import max_jerk
from brakewave.studies.variants import DISTRIBUTIONS

TEXT = """
base = "coaches-10x30t"
seed = 7
samples = 4
[[grid]]
field = "train.vehicles[2].mass"
values = ["30 t", "40 t"]
[[random]]
field = "train.vehicles[*].distributor.filling_time"
distribution = "uniform"
low = "3 s"
high = "5 s"
per_item = false
[[composition]]
name = "ten"
train = [{ vehicle = "coach-26m-disc", count = 10 }]
[[composition]]
name = "five"
train = [{ vehicle = "coach-26m-disc", count = 5 }]
"""


@pytest.fixture(scope="module")
def study():
    return parse_study(TEXT, file="s.toml", directory=Path("."))


def test_numbering_and_values(study) -> None:
    assert count(study) == 2 * 2 * 4
    columns, scenario = variant(study, (1 * 2 + 0) * 4 + 1)  # composition 1, grid 0, sample 1
    assert columns["composition"] == "five"
    assert scenario.train.vehicles[1].mass == pytest.approx(30e3)
    columns, scenario = variant(study, 5)
    assert columns["composition"] == "ten" and columns["sample"] == 1
    assert scenario.train.vehicles[1].mass == pytest.approx(40e3)
    times = {v.distributor.filling_time for v in scenario.train.vehicles}
    assert len(times) == 1 and 3.0 <= times.pop() <= 5.0


def test_common_random_numbers_across_compositions(study) -> None:
    # sample s draws the same values whatever the composition and grid point
    a, _ = variant(study, 3)
    b, _ = variant(study, 2 * 4 + 3)
    key = "train.vehicles[*].distributor.filling_time"
    assert a[key] == b[key]
    assert variant(study, 3)[0] == a  # and again, bit for bit


CRN = """
base = "{base}"
seed = 1
samples = 2
[[random]]
field = "train.vehicles[*].brake.pad_friction"
distribution = "uniform"
low = 0.3
high = 0.4
per_item = true
[[random]]
{later}
[[composition]]
name = "two"
train = [{{ vehicle = "coach-26m-disc", count = 2 }}]
[[composition]]
name = "three"
train = [{{ vehicle = "coach-26m-disc", count = 3 }}]
"""


@pytest.mark.parametrize(
    ("base", "later"),
    [
        (
            "coaches-10x30t",
            'field = "initial_speed"\ndistribution = "uniform"\nlow = "150 km/h"\n'
            'high = "200 km/h"',
        ),
        (
            "coaches-10x30t-wsp",
            'field = "track.adhesion.mean"\ndistribution = "lognormal"\nmedian = 0.12\n'
            "sigma = 0.2\nlow = 0.05\nhigh = 0.3",
        ),
    ],
    ids=["initial_speed", "track.adhesion.mean"],
)
def test_a_per_item_table_does_not_shift_the_draws_of_later_tables(base, later) -> None:
    """A per-item table drew one number per vehicle from the sample's one stream, so every
    later table's draws depended on the train's length: sample 0 drew 43.67 m/s in a
    composition of two coaches and 54.84 m/s in one of three. Each table now has its own
    stream, and a sample draws the same in every composition."""
    study = parse_study(CRN.format(base=base, later=later), file="s.toml", directory=Path("."))
    field = study.random[1].path.text
    for sample in range(study.samples):
        two, two_scenario = variant(study, sample)
        three, three_scenario = variant(study, study.samples + sample)
        assert (two["composition"], three["composition"]) == ("two", "three")
        assert two[field] == three[field]
        assert two_scenario.initial_speed == three_scenario.initial_speed
        assert two_scenario.track == three_scenario.track
        for k in (1, 2):  # the vehicles both trains have
            column = f"train.vehicles[{k}].brake.pad_friction"
            assert two[column] == three[column]
    assert variant(study, 0)[0][field] != variant(study, 1)[0][field]  # two samples, two draws


SHARED = """
base = "coaches-10x30t"
seed = 2026
samples = 3
[[random]]
field = "train.vehicles[*].brake.pad_friction"
distribution = "uniform"
low = 0.3
high = 0.4
per_item = true
[[random]]
field = "train.vehicles[*].distributor.filling_time"
distribution = "normal"
mean = "4 s"
std = "0.5 s"
low = "3 s"
high = "5 s"
per_item = true
[[random]]
field = "train.vehicles[*].mass"
distribution = "choice"
values = ["30 t", "40 t", "50 t"]
weights = [1, 2, 1]
per_item = true
[[random]]
field = "train.vehicles[*].load"
distribution = "lognormal"
median = "4 t"
sigma = 0.5
high = "10 t"
per_item = true
[[random]]
field = "brake_command.time"
distribution = "uniform"
low = "0 s"
high = "1 s"
[[composition]]
name = "two"
train = [{ vehicle = "coach-26m-disc", count = 2 }]
[[composition]]
name = "three"
train = [{ vehicle = "coach-26m-disc", count = 3 }]
[[composition]]
name = "ten"
train = [{ vehicle = "coach-26m-disc", count = 10 }]
"""


def test_item_k_draws_the_same_in_a_train_of_any_length() -> None:
    """Per-item draws of every distribution, one table after another: vehicle k of a sample
    gets the same values whatever the length of its train, and so does a scalar table after
    them."""
    study = parse_study(SHARED, file="s.toml", directory=Path("."))
    fields = [p.path.text.replace("[*]", "[{k}]") for p in study.random[:4]]
    for sample in range(study.samples):
        rows = [variant(study, c * study.samples + sample)[0] for c in range(3)]
        assert [row["composition"] for row in rows] == ["two", "three", "ten"]
        assert rows[0]["brake_command.time"] == rows[1]["brake_command.time"]
        assert rows[1]["brake_command.time"] == rows[2]["brake_command.time"]
        for field in fields:
            for k in (1, 2):
                assert rows[0][field.format(k=k)] == rows[2][field.format(k=k)]
            for k in (1, 2, 3):
                assert rows[1][field.format(k=k)] == rows[2][field.format(k=k)]
            ten = [rows[2][field.format(k=k)] for k in range(1, 11)]
            assert len(set(ten)) > 1  # one draw per item, not one for all


def test_a_choice_never_picks_a_value_of_weight_zero() -> None:
    quantile = DISTRIBUTIONS["choice"].quantile
    u = np.array([0.0, 0.5, np.nextafter(1.0, 0.0)])
    picks = quantile({"values": ("a", "b", "c"), "weights": (1.0, 1.0, 0.0)}, u)
    assert list(picks) == ["a", "b", "b"]
    assert list(quantile({"values": ("a", "b", "c")}, u)) == ["a", "b", "c"]


def test_every_variant_keeps_the_base_seed_unless_the_study_varies_it() -> None:
    """The study's seed seeds its draws, not the scenarios: a Monte Carlo over pad friction
    on a WSP case repeats the base's adhesion history (docs/studies.md)."""
    text = (
        'base = "coaches-10x30t-wsp"\nseed = 3\nsamples = 3\n[[random]]\n'
        'field = "train.vehicles[*].brake.pad_friction"\ndistribution = "uniform"\n'
        'low = 0.3\nhigh = 0.4\nper_item = false\n[[composition]]\nname = "five"\n'
        'train = [{ vehicle = "coach-26m-disc", count = 5 }]\n'
    )
    study = parse_study(text, file="s.toml", directory=Path("."))
    assert [variant(study, k)[1].seed for k in range(3)] == [1, 1, 1]  # the case's seed = 1
    swept = parse_study(
        text + '[[grid]]\nfield = "seed"\nvalues = [4, 9]\n', file="s.toml", directory=Path(".")
    )
    assert [variant(swept, k)[1].seed for k in range(6)] == [4, 4, 4, 9, 9, 9]


@pytest.mark.parametrize("name", sorted(DISTRIBUTIONS))
def test_distributions_respect_bounds(name) -> None:
    parameters = {
        "normal": {"mean": 1.0, "std": 1.0, "low": 0.5, "high": 1.2},
        "lognormal": {"median": 1.0, "sigma": 0.5, "high": 1.5},
        "uniform": {"low": 2.0, "high": 3.0},
        "choice": {"values": (1.0, 2.0), "weights": (0.0, 1.0)},
    }[name]
    draws = DISTRIBUTIONS[name].draw(np.random.default_rng(0), parameters, 2000).astype(float)
    low, high = {"normal": (0.5, 1.2), "lognormal": (0.0, 1.5), "uniform": (2.0, 3.0)}.get(
        name, (2.0, 2.0)
    )
    assert draws.min() >= low and draws.max() <= high


def test_max_jerk_ignores_vehicles_at_rest() -> None:
    t = np.array([0.0, 0.1, 0.2])
    a = np.array([[0.0], [-1.0], [0.0]])
    stuck = np.array([[False], [False], [True]])
    assert max_jerk(t, a, stuck) == pytest.approx(10.0)  # |-1 - 0| / 0.1 s; the stop is skipped


def test_an_invalid_draw_names_the_random_table_and_the_variant() -> None:
    # seed 2: sample 0 draws a negative mass for vehicle 4 (the draws of docs/studies.md)
    text = """
base = "coaches-10x30t"
seed = 2
samples = 5
[[random]]
field = "train.vehicles[*].mass"
distribution = "normal"
mean = "30 t"
std = "40 t"
per_item = true
"""
    study = parse_study(text, file="s.toml", directory=Path("."))
    with pytest.raises(ScenarioError) as info:
        variant(study, 0)
    assert info.value.file == "s.toml" and info.value.field == "random[1]"
    assert "variant 0 (sample 0)" in str(info.value)
    assert "train.vehicles[4].mass" in str(info.value) and "'low' and 'high'" in str(info.value)


def test_a_swept_brake_position_brings_its_own_times() -> None:
    """Sweeping P/G/R over block coaches gave G the same 4 s filling as P: the library coach
    set P's filling time explicitly, and a variant kept it. A changed position now drops the
    old position's times, unless the variant sets them too."""
    text = """
base = "coaches-10x40t-block"
[[grid]]
field = "train.vehicles[*].distributor.brake_position"
values = ["P", "G", "R"]
"""
    study = parse_study(text, file="s.toml", directory=Path("."))
    times = [
        {
            (v.distributor.filling_time, v.distributor.release_time)
            for v in variant(study, k)[1].train.vehicles
        }
        for k in range(3)
    ]
    assert times == [{(4.0, 18.0)}, {(24.0, 55.0)}, {(4.0, 18.0)}]
    both = parse_study(
        text
        + '[[grid]]\nfield = "train.vehicles[*].distributor.filling_time"\nvalues = ["10 s"]\n',
        file="s.toml",
        directory=Path("."),
    )
    assert {v.distributor.filling_time for v in variant(both, 1)[1].train.vehicles} == {10.0}


def test_max_jerk_ends_at_each_vehicle_s_first_stop() -> None:
    """A vehicle freed after its stop rolls back and is stopped by its couplings: the jumps of
    its acceleration then (stick-slip) are no jerk of the braking."""
    t = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    a = np.array([[-1.0], [-1.2], [0.0], [2.0], [-2.0]])
    stuck = np.array([[False], [False], [True], [False], [False]])
    assert max_jerk(t, a, stuck) == pytest.approx(2.0)  # |-1.2 + 1| / 0.1 s, before the stop
    v = np.array([[1.0], [0.5], [-0.1], [-0.2], [0.1]])  # a stop between samples 1 and 2
    never_held = np.zeros_like(stuck)
    assert max_jerk(t, a, never_held, v) == pytest.approx(2.0)
    assert max_jerk(t, a, never_held) == pytest.approx(40.0)  # without the speeds: all of it


def test_a_range_of_vehicles_leaves_the_locomotive_alone() -> None:
    """``[*]`` drew the 120 t locomotive's mass with the coaches' (50–70 t): ``[2-10]``
    draws the coaches only, one each with ``per_item``."""
    text = (
        'base = "loco120-9x30t"\nseed = 3\nsamples = 2\n[[random]]\n'
        'field = "train.vehicles[2-10].mass"\ndistribution = "uniform"\nlow = "50 t"\n'
        'high = "70 t"\nper_item = true\n'
    )
    study = parse_study(text, file="s.toml", directory=Path("."))
    columns, scenario = variant(study, 1)
    masses = [v.mass for v in scenario.train.vehicles]
    assert masses[0] == 120e3 and all(50e3 <= m <= 70e3 for m in masses[1:])
    assert sorted(k for k in columns if k.startswith("train")) == sorted(
        f"train.vehicles[{k}].mass" for k in range(2, 11)
    )
    with pytest.raises(ScenarioError, match=r"range \[2-11\] beyond the end.*1 … 10"):
        parse_study(text.replace("2-10", "2-11"), file="s.toml", directory=Path("."))
    shared = text.replace("per_item = true", "per_item = false")
    masses = [
        v.mass
        for v in variant(parse_study(shared, file="s.toml", directory=Path(".")), 0)[
            1
        ].train.vehicles
    ]
    assert masses[0] == 120e3 and len(set(masses[1:])) == 1


def test_paths_that_meet_are_varied_once() -> None:
    """A grid on vehicles 1–6 and a draw on 5–10 both set vehicles 5 and 6: the draw won and
    the table recorded the grid's value. Caught where the paths lead, not by their text."""
    text = (
        'base = "coaches-10x30t"\nseed = 1\nsamples = 2\n[[grid]]\n'
        'field = "train.vehicles[1-6].mass"\nvalues = ["10 t", "50 t"]\n[[random]]\n'
        'field = "train.vehicles[5-10].mass"\ndistribution = "uniform"\nlow = "30 t"\n'
        'high = "40 t"\nper_item = false\n'
    )
    with pytest.raises(
        ScenarioError, match=r"the field train\.vehicles\[5\]\.mass is varied already by grid\[1\]"
    ):
        parse_study(text, file="s.toml", directory=Path("."))
    apart = text.replace("[5-10]", "[7-10]")
    assert count(parse_study(apart, file="s.toml", directory=Path("."))) == 4


def test_an_index_into_a_table_is_a_clear_error() -> None:
    """`track[1].gradient` raised a KeyError from deep inside, in a study and in updated()."""
    import brakewave as bw

    s = bw.load_scenario("coaches-10x30t")
    with pytest.raises(ScenarioError, match=r"track is not a list: only a list takes \[k\]"):
        s.updated({"track[1].gradient": 0.001})
    with pytest.raises(ScenarioError, match=r"train\.vehicles is a list: pick its items"):
        s.updated({"train.vehicles.mass": "30 t"})
    with pytest.raises(ScenarioError, match="expected a mapping of field paths"):
        s.updated([])
    text = 'base = "coaches-10x30t"\n[[grid]]\nfield = "track[1].gradient"\nvalues = [0.001]\n'
    with pytest.raises(ScenarioError, match="track is not a list"):
        parse_study(text, file="s.toml", directory=Path("."))
