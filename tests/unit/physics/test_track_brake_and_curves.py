"""Speed-dependent friction curves (disc pads, track-brake shoes) and the magnetic track brake
(physics.md §2.2–2.3)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.components import FrictionCurve, TrackBrake
from brakewave.errors import ScenarioError
from brakewave.physics import motion as pm
from brakewave.physics.brakes import curve_columns, curve_value, track_brake_force
from brakewave.scenario import BrakeCommand

KMH = 1 / 3.6


def _row(curve: FrictionCurve) -> np.ndarray:
    row = np.zeros((1, 1 + 2 * pm.CURVE_WIDTH))
    row[0, 0] = len(curve.speed)
    row[0, 1:] = curve_columns(curve)
    return row


def test_curve_value_is_linear_between_points_and_constant_beyond():
    curve = FrictionCurve(speed=["0 km/h", "100 km/h", "200 km/h"], friction=[0.4, 0.3, 0.2])
    row = _row(curve)
    for speed, expected in [(0.0, 0.4), (50 * KMH, 0.35), (150 * KMH, 0.25), (300 * KMH, 0.2)]:
        # linear interpolation: rounding only
        assert_allclose(curve_value(row, 0, 0, 1, pm.CURVE_WIDTH, speed), expected, rtol=1e-12)


def test_curve_validation():
    with pytest.raises(ValueError, match="increase strictly"):
        FrictionCurve(speed=[0.0, 0.0], friction=[0.3, 0.3])
    with pytest.raises(ValueError, match=r"\(0, 1\]"):
        FrictionCurve(speed=[0.0, 1.0], friction=[0.3, 1.3])
    with pytest.raises(ValueError, match="same length"):
        FrictionCurve(speed=[0.0, 1.0, 2.0], friction=[0.3, 0.3])


def test_track_brake_force_law():
    """F = n · F_attraction · μ(v) from its start until its end while v ≥ the release speed."""
    inf = float("inf")
    assert track_brake_force(1.0, 10.0, 2.0, inf, 140e3, 0.0, 0.2, 0.0) == 0.0  # not yet lowered
    assert track_brake_force(3.0, 10.0, 2.0, inf, 140e3, 0.0, 0.2, 0.0) == pytest.approx(28e3)
    assert track_brake_force(3.0, 4.0, 2.0, inf, 140e3, 5.0, 0.2, 0.0) == 0.0  # lifted below 5 m/s
    assert track_brake_force(3.0, 10.0, 2.0, 3.0, 140e3, 0.0, 0.2, 0.0) == 0.0  # released at 3 s


def _mg_scenario(**track):
    scenario = bw.load_scenario("coaches-10x30t-mg")
    if not track:
        return scenario
    vehicles = tuple(
        v.model_copy(update={"track_brake": TrackBrake(**track)}) for v in scenario.train.vehicles
    )
    return scenario.model_copy(
        update={"train": scenario.train.model_copy(update={"vehicles": vehicles})}
    )


def test_track_brake_columns_follow_the_emergency_command():
    """Lowered `delay` after the distributor starts; 4 × 35 kN in the library coach."""
    p = assemble(_mg_scenario())
    assert_allclose(p.veh[:, pm.V_MG_FORCE], 4 * 35e3, rtol=1e-12)
    assert_allclose(p.veh[:, pm.V_MG_STARTS], p.veh[:, pm.V_START] + 1.0, rtol=1e-12)
    assert set(p.veh[:, pm.V_MG_STARTS]) <= set(p.corners)  # its drop is a corner


def _without_track_brake(scenario):
    vehicles = tuple(v.model_copy(update={"track_brake": None}) for v in scenario.train.vehicles)
    return scenario.model_copy(
        update={"train": scenario.train.model_copy(update={"vehicles": vehicles})}
    )


def _schedule(scenario, *steps):
    command = BrakeCommand(kind="schedule", schedule=list(steps))
    return scenario.model_copy(update={"brake_command": command})


def test_track_brake_needs_an_emergency():
    service = _schedule(_mg_scenario(), {"time": 0, "action": "service", "reduction": "1.5 bar"})
    assert np.all(assemble(service).veh[:, pm.V_MG_FORCE] == 0.0)


@pytest.mark.parametrize("engine", ["fast", "scipy"])
def test_track_brake_is_not_lowered_below_its_activation_speed(engine):
    """The run starts at 250 km/h: with an activation speed of 300 km/h the magnets stay up,
    and the run is that of the same train without track brakes."""
    slow = bw.simulate(_mg_scenario(activation_speed="300 km/h"), engine=engine)
    plain = bw.simulate(_without_track_brake(_mg_scenario()), engine=engine)
    assert_allclose(slow.metrics.stopping_distance, plain.metrics.stopping_distance, rtol=1e-5)
    assert_allclose(slow.brake_force[-1], plain.brake_force[-1], rtol=1e-6)


def test_track_brake_activation_is_judged_when_the_emergency_arrives():
    """Full service from 250 km/h, emergency at 35 s (about 75 km/h): with an activation
    speed of 100 km/h the magnets stay up; with 50 km/h they drop and shorten the stop."""
    steps = (
        {"time": 0, "action": "service", "reduction": "1.5 bar"},
        {"time": 35, "action": "emergency"},
    )
    late = bw.simulate(_schedule(_mg_scenario(activation_speed="100 km/h"), *steps))
    plain = bw.simulate(_schedule(_without_track_brake(_mg_scenario()), *steps))
    lowered = bw.simulate(_schedule(_mg_scenario(activation_speed="50 km/h"), *steps))
    k = np.searchsorted(late.time, 35.0)
    assert 50 / 3.6 < late.speed[k, 0] < 100 / 3.6  # the premise
    assert_allclose(late.metrics.stopping_distance, plain.metrics.stopping_distance, rtol=1e-5)
    assert lowered.metrics.stopping_distance < plain.metrics.stopping_distance - 10.0


def test_track_brake_is_lifted_by_a_release():
    """Emergency at 0 s, full release at 5 s: once the release has reached a vehicle its
    magnets are up, and once the cylinders are empty no brake force is left."""
    steps = ({"time": 0, "action": "emergency"}, {"time": 5, "action": "release"})
    scenario = _schedule(_mg_scenario(), *steps)
    p = assemble(scenario)
    ends = p.veh[:, pm.V_MG_ENDS]
    assert np.all(np.isfinite(ends)) and np.all(ends > 5.0) and set(ends) <= set(p.corners)
    result = bw.simulate(scenario)
    late = result.time > 40.0  # release time 15–20 s (physics.md §1.3) plus the wave
    assert np.all(result.brake_force[late] == 0.0)
    assert result.speed[-1, 0] > 10.0  # coasting


def test_track_brake_shortens_the_stop_and_balances():
    """The Mg force adds to the disc brakes (independent of adhesion): a shorter stop, and the
    energy audit still closes (1e-6, as for the founding cases)."""
    plain = bw.simulate(bw.load_scenario("coaches-10x30t"))
    mg = bw.simulate(_mg_scenario())
    assert mg.metrics.stopping_distance < 0.85 * plain.metrics.stopping_distance
    assert abs(mg.metrics.energy["residual"]) < 1e-6
    # after the drop, the retarding force exceeds the disc brake's by n·F·μ(v)
    k = np.searchsorted(mg.time, 10.0)
    speed = mg.speed[k, 0]
    curve = mg.scenario.train.vehicles[0].track_brake.friction
    mu = np.interp(speed, curve.speed, curve.friction)
    extra = mg.brake_force[k, 0] - plain.brake_force[np.searchsorted(plain.time, 10.0), 0]
    assert_allclose(extra, 140e3 * mu, rtol=1e-9)  # same disc force at full pressure


def test_pad_friction_curve_sets_the_disc_brake_force():
    """Disc force = (A p − F_R − R_reg) · C_d · μ(v) with μ from the pad curve."""
    result = bw.simulate(bw.load_scenario("coaches-10x30t-pad-curve"))
    brake = result.scenario.train.vehicles[0].brake
    curve = brake.pad_friction_curve
    k = np.searchsorted(result.time, 20.0)  # full pressure
    speed = result.speed[k, 0]
    constant = bw.simulate(bw.load_scenario("coaches-10x30t")).brake_force[k, 0] / 0.35
    expected = constant * np.interp(speed, curve.speed, curve.friction)
    assert_allclose(result.brake_force[k, 0], expected, rtol=1e-12)  # rounding only


def test_a_second_emergency_after_a_release_lowers_the_magnets_again():
    """Emergency at 0 s, release at 5 s, emergency again at 30 s: two windows, and from
    about 35 s the brake force is the disc's plus the Mg's again."""
    steps = (
        {"time": 0, "action": "emergency"},
        {"time": 5, "action": "release"},
        {"time": 30, "action": "emergency"},
    )
    scenario = _schedule(_mg_scenario(), *steps)
    p = assemble(scenario)
    assert np.all(p.veh[:, pm.V_MG_WINDOWS] == 2)
    with_mg = bw.simulate(scenario)
    plain = bw.simulate(_schedule(_without_track_brake(_mg_scenario()), *steps))
    k = np.searchsorted(with_mg.time, 40.0)
    assert with_mg.brake_force[k, 0] > plain.brake_force[k, 0] + 10e3


def test_the_activation_speed_is_judged_when_the_emergency_arrives_not_when_the_magnets_drop():
    """A 5 s lowering delay from 100 km/h with an activation speed of 90 km/h: the train is
    still above 90 km/h when the emergency arrives (it is below when the magnets come down),
    so they are lowered."""
    scenario = _mg_scenario(activation_speed="90 km/h", delay="5 s")
    scenario = scenario.updated(initial_speed="100 km/h")
    with_mg = bw.simulate(scenario)
    plain = bw.simulate(_without_track_brake(scenario))
    k = np.searchsorted(with_mg.time, 6.0)
    assert with_mg.speed[k, 0] < 90 / 3.6  # (below it when the magnets drop)
    assert with_mg.brake_force[k, 0] > plain.brake_force[k, 0] + 10e3


def test_more_emergency_applications_than_windows_is_an_error():
    steps = []
    for k in range(pm.MG_WINDOWS + 1):
        steps += [
            {"time": 20 * k, "action": "emergency"},
            {"time": 20 * k + 5, "action": "release"},
        ]
    with pytest.raises(ScenarioError, match="at most this many"):
        assemble(_schedule(_mg_scenario(), *steps))
