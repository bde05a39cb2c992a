"""Whole runs with the brake equipment beyond the founding case: tread brakes with
speed-dependent friction, brake position G and empty/loaded control."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.io import load_vehicle

CASES = (
    "coaches-10x40t-block",
    "freight-loco-20x90t-G",
    "coaches-10x30t-mg",
    "coaches-10x30t-ecb",
    "coaches-10x30t-pad-curve",
    "coaches-10x40t-block-R",
)


@pytest.fixture(scope="module")
def runs():
    return {
        (case, engine): bw.simulate(bw.load_scenario(case), engine=engine)
        for case in CASES
        for engine in ("fast", "scipy")
    }


@pytest.mark.parametrize("case", CASES)
def test_energy_audit_closes(runs, case):
    """Brake work now depends on speed and block force; the audit still closes (1e-6 as for
    the founding cases)."""
    result = runs[(case, "fast")]
    assert result.metrics.stopped
    assert abs(result.metrics.energy["residual"]) < 1e-6


@pytest.mark.parametrize("case", CASES)
def test_engines_agree(runs, case):
    """Fast vs scipy at the default tolerance: stopping distance within 0.5 %, peaks within
    0.5 % of the largest peak of the train (as for the founding cases)."""
    fast, ref = runs[(case, "fast")], runs[(case, "scipy")]
    assert_allclose(fast.metrics.stopping_distance, ref.metrics.stopping_distance, rtol=5e-3)
    scale = max(fast.metrics.max_compression.max(), fast.metrics.max_tension.max())
    assert_allclose(fast.metrics.max_compression, ref.metrics.max_compression, atol=5e-3 * scale)
    assert_allclose(fast.metrics.max_tension, ref.metrics.max_tension, atol=5e-3 * scale)


def test_block_friction_grows_as_the_train_slows(runs):
    """Cast-iron blocks (Karwatzki): at full cylinder pressure the brake force of a coach is
    larger at 30 km/h than at 120 km/h."""
    result = runs[("coaches-10x40t-block", "fast")]
    speed = result.speed[:, 0] * 3.6
    full = result.time > 6.0  # every cylinder at its maximum
    fast_force = result.brake_force[full & (speed < 121) & (speed > 119), 0]
    slow_force = result.brake_force[full & (speed < 31) & (speed > 29), 0]
    assert fast_force.size and slow_force.size
    assert slow_force.mean() > 1.3 * fast_force.mean()


def test_empty_wagons_brake_with_the_empty_pressure():
    """Two-stage load control: an empty wagon (22 t < 48 t) fills to 2.2 bar, a loaded one to
    3.8 bar (physics.md §1.2); in G the cylinder reaches its maximum only after 24 s."""
    loaded = load_vehicle("wagon-4axle-block")
    empty = loaded.model_copy(update={"load": 0.0})
    scenario = bw.load_scenario("freight-loco-20x90t-G")
    train = scenario.train.model_copy(
        update={
            "vehicles": (scenario.train.vehicles[0], loaded, empty),
            "couplings": scenario.train.couplings[:2],
        }
    )
    s = scenario.model_copy(update={"train": train})
    result = bw.simulate(s)
    top = result.brake_cylinder_pressure.max(axis=0)
    assert_allclose(top[1:], [3.8e5, 2.2e5], rtol=1e-12)  # table values reached exactly
    start = result.metrics.brake_effective_time[1]
    at_20s = np.interp(start + 20.0, result.time, result.brake_cylinder_pressure[:, 1])
    assert at_20s < 3.8e5  # still filling 20 s after the start in G


def test_position_r_high_power_stage():
    """Position R: 1.5 × the cylinder pressure above 100 km/h, the plain pressure below it;
    the same train in P (defaults) stops longer from the same speed."""
    r_case = bw.load_scenario("coaches-10x40t-block-R")
    result = bw.simulate(r_case)
    speed = result.speed[:, 0] * 3.6
    full = result.time > 6.0  # every cylinder at its maximum
    fast = full & (speed > 105.0)
    slow = full & (speed < 95.0) & (speed > 1.0)
    assert fast.any() and slow.any()
    assert_allclose(result.brake_cylinder_pressure[fast, 0], 1.5 * 3.8e5, rtol=1e-12)
    assert_allclose(result.brake_cylinder_pressure[slow, 0], 3.8e5, rtol=1e-12)
    p_vehicle = load_vehicle("coach-24m-block")
    p_train = r_case.train.model_copy(update={"vehicles": (p_vehicle,) * 10})
    p_result = bw.simulate(r_case.model_copy(update={"train": p_train}))
    assert result.metrics.stopping_distance < 0.95 * p_result.metrics.stopping_distance
