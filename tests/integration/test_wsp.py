"""Wheel–rail adhesion and wheel-slide protection (physics.md §2.4; the founding paper: with
antiskid equipment the brake force of each vehicle fluctuates randomly, reproducibly)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.physics import motion as pm
from brakewave.physics.adhesion import fluctuation_table


@pytest.fixture(scope="module")
def wsp_scenario():
    return bw.load_scenario("coaches-10x30t-wsp")


@pytest.fixture(scope="module")
def wsp_run(wsp_scenario):
    return bw.simulate(wsp_scenario)


def test_the_fluctuation_is_an_ornstein_uhlenbeck_process():
    """Mean 1, relative std = scatter, autocorrelation e^(−1) at one correlation time; the
    tolerances are a few standard errors of 50 independent streams of 4000 samples."""
    dt, table = fluctuation_table(50, seed=3, scatter=0.1, correlation_time=1.0, t_end=1000.0)
    eps = table - 1.0
    assert_allclose(eps.mean(), 0.0, atol=0.005)
    assert_allclose(eps.std(), 0.1, rtol=0.05)
    lag = round(1.0 / dt)
    corr = np.mean([np.corrcoef(e[:-lag], e[lag:])[0, 1] for e in eps])
    assert_allclose(corr, np.exp(-1.0), atol=0.03)


def test_same_seed_same_numbers_other_seed_other_fluctuations(wsp_scenario, wsp_run):
    again = bw.simulate(wsp_scenario)
    assert np.array_equal(again.brake_force, wsp_run.brake_force)  # bit for bit
    other = bw.simulate(wsp_scenario.model_copy(update={"seed": 2}))
    k = np.searchsorted(wsp_run.time, 20.0)  # both still braking at 20 s
    assert not np.allclose(other.brake_force[k], wsp_run.brake_force[k])
    assert wsp_run.provenance["seed"] == 1


def test_identical_vehicles_brake_differently(wsp_run):
    """All coaches are identical; their brake forces differ and fluctuate (seed model)."""
    full = (wsp_run.time > 10.0) & (wsp_run.time < 40.0)
    forces = wsp_run.brake_force[full]
    assert np.min(np.std(forces, axis=1)) > 500.0  # [N] across the train at every instant
    assert np.min(np.std(forces, axis=0)) > 500.0  # [N] over time for every vehicle


def test_the_brake_never_uses_more_than_the_available_adhesion(wsp_run):
    used, available = wsp_run.adhesion_used, wsp_run.adhesion_available
    assert np.all(used <= available * (1 + 1e-12))  # F = min(D, L, A) ≤ A
    # Once the WSP has adapted it uses about its 85 % (the demand, 0.148 g, exceeds it).
    full = (wsp_run.time > 10.0) & (wsp_run.time < 40.0)
    ratio = np.median(used[full] / available[full])
    assert 0.8 < ratio < 0.9
    assert wsp_run.summary()["slide_events"] > 0
    assert np.all(wsp_run.metrics.max_adhesion_used <= np.nanmax(available, axis=0))


def test_wsp_run_balances_and_the_engines_agree(wsp_scenario, wsp_run):
    """Energy audit (1e-6) and fast vs scipy (0.5 %), as for the founding cases."""
    assert abs(wsp_run.metrics.energy["residual"]) < 1e-6
    ref = bw.simulate(wsp_scenario, engine="scipy")
    assert_allclose(ref.metrics.stopping_distance, wsp_run.metrics.stopping_distance, rtol=5e-3)
    scale = max(wsp_run.metrics.max_compression.max(), wsp_run.metrics.max_tension.max())
    assert_allclose(ref.metrics.max_compression, wsp_run.metrics.max_compression, atol=5e-3 * scale)


def test_the_leafy_stretch_lowers_the_adhesion_there(wsp_run):
    """Factor 0.4 between 800 m and 1100 m of the track (measured from the train's start)."""
    x = wsp_run.position[:, 0] - 13.0  # the front coach's centre, 13 m behind the front
    inside = (x > 850.0) & (x < 1050.0)
    outside = (x > 200.0) & (x < 700.0)
    ratio = np.mean(wsp_run.adhesion_available[inside, 0]) / np.mean(
        wsp_run.adhesion_available[outside, 0]
    )
    assert_allclose(ratio, 0.4, rtol=0.15)  # the random fluctuation averages over ~5 s


def test_without_wsp_nothing_changes():
    """No adhesion model or no WSP: no extra states and the founding case is untouched."""
    p = assemble(bw.load_scenario("coaches-10x30t"))
    assert p.y0.size == pm.state_size(p.n)
    r = bw.simulate(bw.load_scenario("coaches-10x30t"))
    assert np.all(np.isnan(r.adhesion_available)) and r.summary()["slide_events"] == 0
