"""The bridge between the EN 14531-1 calculation and the dynamic simulation.

With simultaneous (EP) application and resistance off, the force-weighted mean-value method is
exact in speed for linear force rises; its distance residual is of order a·t_ae²/24 (< 1 m
here), so the dynamic stopping distance must agree within 0.5 % (the issue's criterion).
"""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.components import Specific
from brakewave.scenario import BrakeCommand
from brakewave.standards.bridge import compare


def _ep(scenario: bw.Scenario) -> bw.Scenario:
    command = scenario.brake_command.model_copy(update={"transmission": "ep"})
    return scenario.model_copy(update={"brake_command": command, "name": scenario.name + "-ep"})


@pytest.fixture(scope="module")
def ep_cases() -> dict[str, bw.Scenario]:
    return {
        "coaches-10x30t-ep": bw.load_scenario("coaches-10x30t-ep"),
        "loco120-9x30t-ep": _ep(bw.load_scenario("loco120-9x30t")),
    }


@pytest.mark.parametrize("name", ["coaches-10x30t-ep", "loco120-9x30t-ep"])
def test_ep_without_resistance_agrees_within_half_a_percent(ep_cases, name: str) -> None:
    c = compare(ep_cases[name])
    assert not ep_cases[name].running_resistance
    assert abs(c.relative_difference) < 0.005
    # and the causes say why: no wave, no resistance; the build-up residual is small and
    # negative (−a·t_ae²/24 per unit)
    causes = {cause.name: cause.delta for cause in c.causes}
    assert causes["brake-pipe wave propagation"] == 0.0
    assert causes["running resistance"] == 0.0
    assert -2.0 < causes["force build-up"] < 0.0


@pytest.mark.parametrize("name", ["coaches-10x30t", "loco120-9x30t"])
def test_causes_add_up_and_the_wave_explains_the_pneumatic_case(name: str) -> None:
    scenario = bw.load_scenario(name)
    c = compare(scenario)
    causes = {cause.name: cause.delta for cause in c.causes}
    assert_allclose(sum(causes.values()), c.difference, rtol=1e-12, atol=1e-9)
    # the pneumatic wave delays the force-weighted response by about the mean arrival time
    # (0.05 … 0.99 s behind the front: ≈ 0.5 s × 69 m/s ≈ 35 m), the dominant cause
    assert 25.0 < causes["brake-pipe wave propagation"] < 45.0
    assert abs(causes["coupling dynamics and numerics"]) < 0.001 * c.standard.stopping_distance


def test_resistance_is_explained(ep_cases) -> None:
    # resistance on: the standard's mean F_Ra versus R(v) shows up as its own cause, and the
    # time-step method (R(v)) still matches the simulation closely
    coaches = ep_cases["coaches-10x30t-ep"]
    law = Specific(f0=0.0019, f1=0.00025, f2=0.0024)
    train = coaches.train.model_copy(
        update={
            "vehicles": tuple(
                v.model_copy(update={"resistance": law}) for v in coaches.train.vehicles
            )
        }
    )
    scenario = coaches.model_copy(update={"train": train, "running_resistance": True})
    c = compare(scenario)
    causes = {cause.name: cause.delta for cause in c.causes}
    assert c.standard.mean_resistance > 0.0
    assert causes["running resistance"] != 0.0
    assert abs(causes["coupling dynamics and numerics"]) < 0.001 * c.standard.stopping_distance
    assert abs(c.relative_difference) < 0.005


def test_to_dict_keys(ep_cases) -> None:
    d = compare(ep_cases["coaches-10x30t-ep"]).to_dict()
    for key in (
        "equivalent_response_time",
        "equivalent_deceleration",
        "stopping_distance",
        "braked_weight_percentage",
        "required_adhesion",
        "dynamic_stopping_distance",
        "difference",
        "causes",
    ):
        assert key in d
    assert d["braked_weight"]["reference_speed"] == pytest.approx(200 / 3.6)
    assert len(d["units"]) == 10


def test_bridge_with_the_reference_engine(ep_cases) -> None:
    scenario = ep_cases["coaches-10x30t-ep"].model_copy(
        update={"brake_command": BrakeCommand(transmission="ep", ep_delay=0.1)}
    )
    c = compare(scenario, engine="scipy")
    assert c.engine == "scipy"
    assert abs(c.relative_difference) < 0.005


def test_block_brakes_time_step_method_agrees_with_the_simulation() -> None:
    """Speed-dependent block friction (Karwatzki): the EN 14531-2 time-step method with the
    simulator's own friction law and block forces, EP command, resistance off, agrees with the
    dynamic stopping distance within 0.5 % (the bridge criterion); the mean-value method, with
    μ averaged over the stop, is within 2 %."""
    from brakewave.standards.bridge import standard_inputs
    from brakewave.standards.timestep import time_step_stopping

    base = bw.load_scenario("coaches-10x40t-block")
    scenario = base.model_copy(
        update={
            "running_resistance": False,
            "brake_command": BrakeCommand(transmission="ep"),
        }
    )
    dynamic = bw.simulate(scenario).metrics.stopping_distance
    inputs = standard_inputs(scenario)
    steps = time_step_stopping(inputs.time_step_units, inputs.initial_speed)
    assert abs(steps.stopping_distance / dynamic - 1.0) < 5e-3
    comparison = compare(scenario)
    assert abs(comparison.relative_difference) < 2e-2


def test_a_later_command_starts_the_standard_from_the_speed_then() -> None:
    """Commanded at 10 s after coasting with resistance, the train brakes from 242.3 km/h:
    the standard took the 250 km/h of the start, and 93 m showed up as "coupling dynamics"."""
    import numpy as np

    scenario = bw.load_scenario("coaches-10x30t").updated(
        running_resistance=True, brake_command={"time": "10 s"}
    )
    comparison = compare(scenario)
    result = bw.simulate(scenario)
    v10 = float(np.interp(10.0, result.time, result.speed[:, 0]))
    assert comparison.standard.initial_speed == pytest.approx(v10, rel=1e-12)
    assert v10 < scenario.initial_speed - 2.0
    residual = comparison.causes[-1]
    assert residual.name == "coupling dynamics and numerics" and abs(residual.delta) < 5.0
