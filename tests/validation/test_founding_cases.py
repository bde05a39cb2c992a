"""The founding paper's four cases (Cruceanu, Spiroiu, Crăciun, Tudorache, Dumitriu, "Aspects
Concerning the Longitudinal Dynamics of Passenger Trains During Braking Actions", WSEAS;
restated in shared/spec/seed-model.md): the runs complete and the qualitative results the
paper describes hold. The paper prints no table of numbers to compare against, so the checks
are qualitative, except the brake force of one vehicle, which is the paper's eq. (2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw

CASES = ("coaches-10x30t", "coaches-10x50t", "loco120-9x30t", "loco120-9x50t")


@pytest.mark.parametrize("case", CASES)
def test_case_runs_to_a_stop(founding_fast, case):
    r = founding_fast[case]
    assert r.n_vehicles == 10 and r.n_couplings == 9
    assert r.stats.status == "train stopped"
    assert r.metrics.stopped
    assert r.scenario.initial_speed == pytest.approx(250 / 3.6, rel=1e-15)  # unit conversion
    assert r.speed[0, 0] == pytest.approx(250 / 3.6, rel=1e-15)
    assert 1000 < r.metrics.stopping_distance < 5000


@pytest.mark.parametrize("case", CASES)
def test_front_brakes_first(founding_fast, case):
    """The braking wave runs from the driver's valve at the front: each vehicle's brake
    becomes effective after the one ahead of it."""
    r = founding_fast[case]
    effective = r.metrics.brake_effective_time
    assert np.all(np.diff(effective) > 0)
    # At the instant the front brake acts, the rear has no brake force yet.
    k = np.argmax(r.brake_force[:, 0] > 0)
    assert np.all(r.brake_force[k, 1:] == 0.0)
    assert np.all(np.diff(r.metrics.first_phase_end_time) > 0)


@pytest.mark.parametrize("case", CASES)
def test_train_runs_in_on_itself(founding_fast, case):
    """While the front brakes and the rear does not yet, the rear vehicles run in: every
    coupling is compressed during the braking phases (before all brake forces are equal)."""
    r = founding_fast[case]
    phases = r.time <= r.metrics.all_forces_equal_time
    assert np.all(r.coupling_force[phases].max(axis=0) > 0.0)
    assert np.all(r.metrics.max_compression > 0.0)
    assert np.all(r.metrics.max_compression_time <= r.metrics.all_forces_equal_time)


@pytest.mark.parametrize("case", ["coaches-10x30t", "coaches-10x50t"])
def test_uniform_train_is_mostly_compressed(founding_fast, case):
    """Identical vehicles: the dynamic forces are compressive; tension is far smaller."""
    m = founding_fast[case].metrics
    assert np.all(m.max_compression > m.max_tension)
    # The largest compression is inside the train, not at its ends.
    assert 0 < int(np.argmax(m.max_compression)) < 8


@pytest.mark.parametrize(
    ("light", "heavy"), [("coaches-10x30t", "coaches-10x50t"), ("loco120-9x30t", "loco120-9x50t")]
)
def test_heavier_train_takes_longer_to_stop(founding_fast, light, heavy):
    a, b = founding_fast[light].metrics, founding_fast[heavy].metrics
    assert b.stopping_time > a.stopping_time
    assert b.stopping_distance > a.stopping_distance


@pytest.mark.parametrize("case", CASES)
def test_peaks_reported_for_all_couplings(founding_fast, case):
    r = founding_fast[case]
    m = r.metrics
    for arr in (m.max_compression, m.max_compression_time, m.max_tension, m.max_tension_time):
        assert arr.shape == (9,)
        assert np.all(np.isfinite(arr)) and np.all(arr >= 0.0)
    peaks = r.peaks_dataframe()
    assert list(peaks["coupling"]) == list(range(1, 10))


@pytest.mark.parametrize("case", CASES)
def test_peaks_bound_the_reported_histories(founding_fast, case):
    """A reported maximum is at least every value of the reported force history."""
    r = founding_fast[case]
    m = r.metrics
    over_c = r.coupling_force.max(axis=0) - m.max_compression
    over_t = -r.coupling_force.min(axis=0) - m.max_tension
    # Rounding only: 1e-12 of the peak.
    assert np.all(over_c <= 1e-12 * m.max_compression), f"history exceeds peak by {over_c} N"
    assert np.all(over_t <= 1e-12 * m.max_tension), f"history exceeds peak by {over_t} N"


@pytest.mark.parametrize("case", CASES)
def test_coach_brake_force_at_full_pressure_is_eq_2(founding_fast, case):
    """Seed eq. (2) with the paper's numbers at 3.8 bar: F_f = (π·0.245²/4·3.8e5 − 1000 −
    1200)·(2.1·8·2·0.25/0.92·0.9)·0.35 ≈ 45.2 kN for every coach."""
    r = founding_fast[case]
    full = r.time > r.metrics.all_forces_equal_time
    expected = (
        (math.pi * 0.245**2 / 4 * 3.8e5 - 1000 - 1200) * (2.1 * 8 * 2 * 0.25 / 0.92 * 0.9) * 0.35
    )
    coaches = slice(1, 10) if case.startswith("loco") else slice(0, 10)
    # Same formula, evaluated independently: rounding only.
    assert_allclose(r.brake_cylinder_pressure[full], 3.8e5, rtol=1e-12)
    assert_allclose(r.brake_force[full, coaches], expected, rtol=1e-12)


def test_locomotive_brakes_less_per_unit_mass(founding_fast):
    """Case 3: the 120 t locomotive (12 cylinders, 1250 mm wheels) has less brake force per
    unit mass than the coaches behind it, so the coaches hold it back: tension at its
    coupling exceeds the compression there."""
    m = founding_fast["loco120-9x30t"].metrics
    assert m.max_tension[0] > m.max_compression[0]


def test_ep_command_removes_the_run_in():
    """With an EP command every identical coach brakes at the same instant with the same
    deceleration, so the couplings carry no force at all (to rounding), while the pneumatic
    wave of the same train compresses them; the EP train also stops shorter (no wave delay)."""
    pneumatic = bw.simulate(bw.load_scenario("coaches-10x30t"))
    ep = bw.simulate(bw.load_scenario("coaches-10x30t-ep"))
    assert np.max(np.abs(ep.coupling_force)) < 1.0  # [N], against peaks of ~18 kN
    assert pneumatic.summary()["max_compression"] > 10e3
    assert ep.metrics.stopping_distance < pneumatic.metrics.stopping_distance
