"""The linear eddy-current brake (physics.md §2.3): a force against speed, independent of
adhesion, with the emergency command, switched off below its release speed."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.components import Vehicle
from brakewave.components.brake import EddyCurrentBrake, TrackBrake
from brakewave.io import parse_scenario
from brakewave.physics import motion as pm


@pytest.fixture(scope="module")
def runs():
    return (
        bw.simulate(bw.load_scenario("coaches-10x30t")),
        bw.simulate(bw.load_scenario("coaches-10x30t-ecb")),
    )


def test_default_curve_and_units():
    ecb = EddyCurrentBrake(force=["0 kN", "20 kN"], speed=["0 km/h", "100 km/h"])
    assert ecb.force == [0.0, 20e3]
    assert_allclose(ecb.speed, [0.0, 100 / 3.6])
    default = EddyCurrentBrake()
    assert default.force[-1] == 105e3 and default.release_speed == pytest.approx(50 / 3.6)


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"speed": [0.0, 10.0], "force": [0.0, 1e3, 2e3]}, "same length"),
        ({"speed": [10.0, 5.0], "force": [0.0, 1e3]}, "increase strictly"),
        ({"speed": [0.0, 10.0], "force": [0.0, 6e5]}, "0 … 500 kN"),
    ],
)
def test_bad_curves_are_refused(fields, message):
    with pytest.raises(ValueError, match=message):
        EddyCurrentBrake(**fields)


def test_a_vehicle_has_one_rail_brake_only():
    coach = bw.io.load_vehicle("coach-26m-disc-ecb")
    with pytest.raises(ValueError, match="not both"):
        Vehicle(**{**coach.model_dump(), "track_brake": TrackBrake().model_dump()})


def test_scenario_error_names_the_file_and_field():
    text = """
name = "x"
initial_speed = "100 km/h"
[vehicles.c]
extends = "coach-26m-disc"
[vehicles.c.eddy_current_brake]
speed = ["0 km/h", "100 km/h"]
force = ["0 kN", "900 kN"]
[[train]]
vehicle = "c"
count = 2
"""
    with pytest.raises(bw.ScenarioError) as excinfo:
        parse_scenario(text, file="ecb.toml")
    assert "ecb.toml" in str(excinfo.value) and "eddy_current_brake" in str(excinfo.value)


def test_columns_hold_the_force_curve_from_the_emergency_start():
    p = assemble(bw.load_scenario("coaches-10x30t-ecb"))
    assert np.all(p.veh[:, pm.V_MG_FORCE] == 1.0)
    assert_allclose(p.veh[:, pm.V_MG_STARTS], p.veh[:, pm.V_START] + 1.0, rtol=1e-12)
    assert_allclose(p.veh[:, pm.V_MG_RELEASE], 50 / 3.6)
    assert set(p.veh[:, pm.V_MG_STARTS]) <= set(p.corners)


def test_the_force_is_the_curve_at_the_speed_and_stops_below_the_release_speed(runs):
    plain, ecb = runs
    curve = ecb.scenario.train.vehicles[0].eddy_current_brake
    for t in (6.0, 10.0):
        k, k0 = np.searchsorted(ecb.time, t), np.searchsorted(plain.time, t)
        speed = ecb.speed[k, 0]
        assert speed > 50 / 3.6
        extra = ecb.brake_force[k, 0] - plain.brake_force[k0, 0]  # discs at full pressure
        # The same table lookup: rounding only.
        assert_allclose(extra, np.interp(speed, curve.speed, curve.force), rtol=1e-9)
    slow = (ecb.speed[:, 0] < 50 / 3.6 - 0.1) & (ecb.speed[:, 0] > 0.0)
    disc = plain.brake_force[np.searchsorted(plain.time, 40.0), 0]  # full-pressure disc force
    assert slow.any()
    assert_allclose(ecb.brake_force[slow, 0], disc, rtol=1e-9)  # the discs alone


def test_it_shortens_the_stop_and_the_run_balances(runs):
    plain, ecb = runs
    assert ecb.metrics.stopping_distance < 0.6 * plain.metrics.stopping_distance
    assert abs(ecb.metrics.energy["residual"]) < 1e-6


def test_the_rail_brakes_force_rises_over_its_rise_time():
    """The law: 0 before the brake is down, linear over ``rise`` [s], then full (0: at
    once)."""
    from brakewave.physics.brakes import track_brake_force

    def force(t, rise):
        return track_brake_force(t, 30.0, 2.0, np.inf, 1.0, 50 / 3.6, 80e3, rise)

    assert force(1.99, 1.0) == 0.0
    assert force(2.25, 1.0) == pytest.approx(20e3, rel=1e-12)
    assert force(2.75, 1.0) == pytest.approx(60e3, rel=1e-12)
    assert force(3.0, 1.0) == force(9.0, 1.0) == 80e3
    assert force(2.0, 0.0) == 80e3  # no rise: at once
    assert track_brake_force(2.5, 10.0, 2.0, np.inf, 1.0, 50 / 3.6, 80e3, 1.0) == 0.0  # slow


def test_the_eddy_current_brake_builds_up_over_a_second(runs):
    """The force used to step from 0 to the curve's 105 kN when the brake came down; on the
    30 t coaches that shook the train to a peak compression of 359 kN and 9.6 m/s². The
    coils' current now builds up over ``rise_time`` (1 s, a choice): the extra force over the
    discs is the curve times the fraction risen, and the step ends where the rise does."""
    plain, ecb = runs
    p = assemble(ecb.scenario)
    start = p.veh[0, pm.V_MG_STARTS]
    assert_allclose(p.veh[:, pm.V_MG_RISE], 1.0)
    assert set(p.veh[:, pm.V_MG_STARTS] + 1.0) <= set(p.corners)
    curve = ecb.scenario.train.vehicles[0].eddy_current_brake
    for k in np.flatnonzero((ecb.time > start + 0.05) & (ecb.time < start + 0.95))[::10]:
        k0 = np.searchsorted(plain.time, ecb.time[k])
        assert plain.time[k0] == pytest.approx(ecb.time[k], abs=1e-12)
        extra = ecb.brake_force[k, 0] - plain.brake_force[k0, 0]  # the same disc pressure
        full = np.interp(ecb.speed[k, 0], curve.speed, curve.force)
        assert_allclose(extra, full * (ecb.time[k] - start), rtol=1e-9)
    assert np.max(ecb.metrics.max_compression) < 250e3
