"""The Python entry points name what they take when given something else."""

from __future__ import annotations

import pytest

import brakewave as bw
from brakewave.errors import ScenarioError


def test_simulate_takes_a_case_name_or_path(tmp_path):
    by_name = bw.simulate("coaches-10x30t")
    scenario = bw.load_scenario("coaches-10x30t")
    assert by_name.metrics.stopping_distance == bw.simulate(scenario).metrics.stopping_distance


@pytest.mark.parametrize("bad", [None, {}, 5])
def test_simulate_and_load_scenario_reject_other_types(bad):
    with pytest.raises(TypeError, match=r"simulate\(\) takes a Scenario.*got"):
        bw.simulate(bad)
    with pytest.raises(TypeError, match=r"load_scenario\(\) takes a packaged case.s name"):
        bw.load_scenario(bad)


@pytest.mark.parametrize("tolerance", ["abc", 1e-12, 0.1, True])
def test_tolerance_out_of_range_states_the_range(tolerance):
    with pytest.raises(ScenarioError, match="valid: a number above 1e-12 and at most 1e-2"):
        bw.simulate(bw.load_scenario("coaches-10x30t"), tolerance=tolerance)


def test_a_failure_names_the_component_of_the_state():
    """IntegrationError names the vehicle or coupling of the worst state component, the WSP
    states included (n = 10: WSP forces from 42, valve modes from 52)."""
    from brakewave.simulation import _component_name

    assert _component_name(3, 10) == "coupling 3 (deflection)"
    assert _component_name(12, 10) == "vehicle 3 (speed)"
    assert _component_name(21, 10) == "coupling 2 (hysteresis state)"
    assert _component_name(35, 10) == "work integrals"
    assert _component_name(43, 10) == "vehicle 2 (WSP force)"
    assert _component_name(61, 10) == "vehicle 10 (WSP valve mode)"


def test_updated_validates_like_a_file():
    """``Scenario.updated`` takes units and checks ranges and keys; ``model_copy`` does not."""
    scenario = bw.load_scenario("coaches-10x30t")
    assert scenario.updated(initial_speed="160 km/h").initial_speed == pytest.approx(160 / 3.6)
    limited = scenario.updated(solver={"max_time": "100 s"})
    tight = limited.updated(solver={"tolerance": 1e-8})
    assert tight.solver.tolerance == 1e-8 and tight.solver.max_time == 100.0  # merged
    with pytest.raises(ScenarioError, match=r"updated\(\), field 'initial_speed'.*valid: > 0"):
        scenario.updated(initial_speed=-5)
    with pytest.raises(ScenarioError, match="did you mean 'seed'"):
        scenario.updated(speed=3)
    service = bw.load_scenario("coaches-10x30t-service")  # a schedule: steps without defaults
    assert service.updated(initial_speed="100 km/h").brake_command == service.brake_command


def test_updated_merges_nested_tables():
    """A dict merges at any depth: changing the scatter keeps the adhesion's mean, correlation
    and degraded stretch (a one-level merge replaced the whole adhesion table by defaults)."""
    wsp = bw.load_scenario("coaches-10x30t-wsp")
    calm = wsp.updated(track={"adhesion": {"scatter": 0.0}})
    before, after = wsp.track.adhesion, calm.track.adhesion
    assert after.scatter == 0.0 and before.scatter == 0.15
    assert after.mean == before.mean == 0.12
    assert after.correlation_time == before.correlation_time
    assert after.sections == before.sections and len(after.sections) == 1
    assert calm.train == wsp.train and calm.brake_command == wsp.brake_command
    clean = wsp.updated(track={"adhesion": {"sections": []}})
    assert clean.track.adhesion.sections == [] and clean.track.adhesion.scatter == 0.15


def test_updated_takes_the_train_as_a_file_writes_it():
    """``[[train]]`` entries with library vehicles, counts and overrides, checked like a file."""
    base = bw.load_scenario("coaches-10x30t")
    mixed = base.updated(
        train=[
            {"vehicle": "loco-6axle-120t-disc"},
            {"vehicle": "coach-26m-disc", "count": 3, "mass": "50 t"},
        ]
    )
    assert mixed.train.n_vehicles == 4 and len(mixed.train.couplings) == 3
    assert mixed.train.vehicles[0].mass == 120e3
    assert [v.mass for v in mixed.train.vehicles[1:]] == [50e3] * 3
    assert mixed.initial_speed == base.initial_speed
    with pytest.raises(ScenarioError, match=r"updated\(\), field 'train\[1\]\.vehicle'"):
        base.updated(train=[{"vehicle": "coach-26m-disk"}])
    with pytest.raises(ScenarioError) as info:
        base.updated(
            train=[{"vehicle": "coach-26m-disc", "count": 2}], brake_command={"position": 5}
        )
    assert str(info.value) == (
        "scenario 'coaches-10x30t', updated(), field 'brake_command.position': the driver's "
        "brake valve is outside the train of 2 vehicles (got 5); valid: an integer 1 … 2"
    )


def test_model_copy_validates_its_update():
    """pydantic's model_copy takes ``update`` unchecked: a negative speed ran and gave a
    stopping distance of −23 m, a speed with its unit failed deep in the assembly."""
    s = bw.load_scenario("coaches-10x30t")
    with pytest.raises(ScenarioError, match=r"field 'initial_speed': value out of range"):
        s.model_copy(update={"initial_speed": -5.0})
    assert s.model_copy(update={"initial_speed": "160 km/h"}).initial_speed == 160 / 3.6
    coach = s.train.vehicles[0]
    assert coach.model_copy(update={"mass": "40 t"}).mass == 40e3
    with pytest.raises(ScenarioError, match="needs 9 couplings"):
        s.train.model_copy(update={"couplings": s.train.couplings[:3]})
    assert s.model_copy() == s and s.model_copy(deep=True) == s


def test_assigning_a_field_says_how_to_make_a_changed_copy():
    s = bw.load_scenario("coaches-10x30t")
    with pytest.raises(AttributeError, match=r"\.updated\(initial_speed=\.\.\.\)"):
        s.initial_speed = 10.0


def test_a_case_name_with_toml_points_to_the_case():
    with pytest.raises(ScenarioError, match="a packaged case is named 'coaches-10x30t'"):
        bw.load_scenario("coaches-10x30t.toml")


def test_the_library_is_listed_from_the_package_namespace():
    assert ("coaches-10x30t" in dict(bw.list_cases())) and bw.load_vehicle("coach-26m-disc")
    assert "coach-26m-disc" in dict(bw.list_vehicles())
    assert bw.load_coupling(dict(bw.list_couplings()).popitem()[0])


def test_a_pint_quantity_is_taken_with_its_unit():
    import pint

    ureg = pint.UnitRegistry()  # the user's own registry, not brakewave's
    s = bw.load_scenario("coaches-10x30t")
    assert s.updated(initial_speed=50 * ureg("km/h")).initial_speed == 50 / 3.6
    with pytest.raises(ScenarioError, match="wrong dimension"):
        s.updated(initial_speed=50 * ureg("kg"))


def test_numpy_numbers_from_a_sweep_are_taken():
    """A loop over np.arange handed out np.int64, which the strict integer fields, a train
    entry's count and simulate()'s tolerance refused ("out of range" for 1e-6 as float32)."""
    import numpy as np

    s = bw.load_scenario("coaches-10x30t")
    assert s.updated(brake_command={"position": np.int64(2)}).brake_command.position == 2
    assert type(s.updated(seed=np.int64(3)).seed) is int
    assert s.updated(solver={"max_steps": np.int32(1000)}).solver.max_steps == 1000
    assert s.updated(running_resistance=np.bool_(False)).running_resistance is False
    five = s.updated(train=[{"vehicle": "coach-26m-disc", "count": np.int64(5)}])
    assert five.train.n_vehicles == 5
    assert bw.simulate(five, tolerance=np.float32(1e-6)).tolerance == pytest.approx(1e-6)
    for strict in ({"brake_command": {"position": 2.0}}, {"seed": "3"}):  # still mistakes
        with pytest.raises(ScenarioError, match="valid integer"):
            s.updated(**strict)
    with pytest.raises(ScenarioError, match="tolerance is not a number"):
        bw.simulate(s, tolerance="1e-6")


def test_an_empty_engine_name_is_refused_not_ignored():
    with pytest.raises(ScenarioError, match="unknown engine ''; valid: fast, scipy"):
        bw.simulate("coaches-10x30t", engine="")


def test_updated_sets_fields_anywhere_by_a_studys_paths():
    """Changing one vehicle meant rebuilding the train, and a dict for its brake reset the
    brake's other values (12 cylinders became 8). Paths change one field and keep the rest."""
    s = bw.load_scenario("loco120-9x30t")
    t = s.updated(
        {"train.vehicles[4].mass": "45 t", "train.vehicles[*].brake.pad_friction": 0.3},
        initial_speed="160 km/h",
    )
    assert [v.mass for v in t.train.vehicles][2:5] == [30e3, 45e3, 30e3]
    assert {v.brake.pad_friction for v in t.train.vehicles} == {0.3}
    loco, changed = s.train.vehicles[0].brake, t.train.vehicles[0].brake
    assert (
        changed.cylinder_count == loco.cylinder_count
        and changed.wheel_diameter == loco.wheel_diameter
    )
    assert t.initial_speed == pytest.approx(160 / 3.6)
    g = s.updated({"train.vehicles[2].distributor.brake_position": "G"}).train.vehicles[1]
    assert g.distributor.filling_time == 24.0  # G's own times, not P's 4 s
    with pytest.raises(ScenarioError, match=r"index out of range.*valid: 1 … 10"):
        s.updated({"train.vehicles[11].mass": "45 t"})
    with pytest.raises(ScenarioError, match="did you mean 'mass'"):
        s.updated({"train.vehicles[4].mas": "45 t"})
    with pytest.raises(ScenarioError, match=r"field 'train.vehicles\[4\].mass'.*valid: > 0 kg"):
        s.updated({"train.vehicles[4].mass": "-4 t"})
    with pytest.raises(ScenarioError, match="expected a mapping of field paths"):
        s.updated(["train.vehicles[4].mass"])


def test_the_step_limit_names_the_setting_and_how_to_raise_it_in_python():
    with pytest.raises(bw.IntegrationError) as caught:
        bw.simulate(bw.load_scenario("coaches-10x30t").updated(solver={"max_steps": 100}))
    text = str(caught.value)
    assert text.startswith("step limit reached at t = ")
    assert "(solver.max_steps = 100: raise it, in Python with scenario.updated(solver=" in text
