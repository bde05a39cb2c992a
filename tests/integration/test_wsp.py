"""Wheel–rail adhesion and wheel-slide protection (physics.md §2.4; the founding paper: with
antiskid equipment the brake force of each vehicle fluctuates randomly, reproducibly)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.io import parse_scenario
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
    dt, table = fluctuation_table(50, seed=3, scatter=0.1, correlation=1.0, extent=1000.0)
    eps = table - 1.0
    assert_allclose(eps.mean(), 0.0, atol=0.005)
    assert_allclose(eps.std(), 0.1, rtol=0.05)
    lag = round(1.0 / dt)
    corr = np.mean([np.corrcoef(e[:-lag], e[lag:])[0, 1] for e in eps])
    assert_allclose(corr, np.exp(-1.0), atol=0.03)


def test_the_fluctuation_table_is_the_seeded_recursion_bit_for_bit():
    """Each vehicle's stream is x_0 = σ·w_0, x_k = a·x_(k−1) + σ·√(1 − a²)·w_k with
    a = e^(−Δ/τ_c) and w the standard normals of ``default_rng([seed, i])``, on a floor of
    0.05 (the table is 1 + x), written here in Python; the package computes it in a compiled
    loop, which must give the same numbers bit for bit (the seeded results depend on them)."""
    n, seed, scatter, correlation, extent = 3, 11, 0.15, 1.0, 30.0
    step, table = fluctuation_table(n, seed, scatter, correlation, extent)
    assert step == correlation / 4 and table.shape == (n, 122)
    decay = np.exp(-step / correlation)
    kick = scatter * np.sqrt(1.0 - decay**2)
    for i in range(n):
        noise = np.random.default_rng([seed, i]).standard_normal(table.shape[1])
        x, expected = scatter * noise[0], []
        for k in range(table.shape[1]):
            if k:
                x = decay * x + kick * noise[k]
            expected.append(max(1.0 + x, 0.05))
        assert np.array_equal(table[i], expected)


@pytest.mark.parametrize("case", ["coaches-6x30t-wsp-cycle", "coaches-10x30t-wsp-lag"])
def test_slides_are_counted_by_the_engine_not_from_the_samples(case):
    """The slides were counted between output samples: `coaches-10x30t-wsp` gave 410 at an
    output step of 0.005–0.1 s, 344 at 0.5 s and 78 at 2 s, the lagged case 101, 98 and 89
    at 0.005, 0.02 and 0.1 s. The engines now count them at every accepted step: the same
    counts at any output step, and from both engines."""
    scenario = bw.load_scenario(case)
    fine = bw.simulate(scenario.updated(solver={"output_step": 0.005})).metrics.slide_events
    coarse = bw.simulate(scenario.updated(solver={"output_step": 1.0})).metrics.slide_events
    reference = bw.simulate(scenario, engine="scipy").metrics.slide_events
    assert fine.sum() > 50 and np.all(fine > 0)
    assert np.array_equal(coarse, fine) and np.array_equal(reference, fine)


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


@pytest.fixture(scope="module")
def track_run():
    return bw.simulate(bw.load_scenario("coaches-10x30t-wsp-track"))


def test_the_track_field_is_an_ornstein_uhlenbeck_process_in_distance():
    """Along the track: one field (every row the same), std = scatter, autocorrelation e^(−1)
    at one correlation distance (a few standard errors of 40,000 samples)."""
    dx, table = fluctuation_table(
        3, seed=5, scatter=0.1, correlation=50.0, extent=500_000.0, along_track=True
    )
    assert dx == 12.5
    assert np.array_equal(table[0], table[1]) and np.array_equal(table[0], table[2])
    eps = table[0] - 1.0
    assert_allclose(eps.std(), 0.1, rtol=0.05)
    lag = round(50.0 / dx)
    assert_allclose(np.corrcoef(eps[:-lag], eps[lag:])[0, 1], np.exp(-1.0), atol=0.03)


def test_every_vehicle_meets_the_same_rail(track_run):
    """With a correlation distance, the adhesion is a property of the place: every coach finds
    at each point of the track the same field μ(x) = μ_mean · (1 + ε(x)), the last one later
    than the first, while at the same instant the two see different values."""
    run = track_run
    problem = assemble(run.scenario)
    offsets = problem.veh[:, pm.V_OFFSET]  # centres behind the train's front
    step, origin = problem.veh[0, pm.V_ADH_DX], problem.veh[0, pm.V_ADH_X0]
    grid = origin + step * np.arange(problem.adh.shape[1])
    place = run.position - offsets[None, :]
    for i in range(run.n_vehicles):
        expected = 0.12 * np.interp(place[:, i], grid, problem.adh[0])
        # The same formula from the output positions: rounding only.
        assert_allclose(run.adhesion_available[:, i], expected, rtol=1e-9)
    assert np.std(run.adhesion_available[:, 0]) > 0.5 * 0.15 * 0.12  # it does fluctuate
    moving = run.speed[:, -1] > 1.0
    same_time = np.abs(run.adhesion_available[moving, 0] - run.adhesion_available[moving, -1])
    assert np.median(same_time) > 1e-3
    assert run.provenance["seed"] == 1


def test_the_track_field_run_balances_and_repeats(track_run):
    assert abs(track_run.metrics.energy["residual"]) < 1e-6
    again = bw.simulate(bw.load_scenario("coaches-10x30t-wsp-track"))
    assert np.array_equal(again.brake_force, track_run.brake_force)


def test_the_track_field_run_agrees_with_the_reference_engine(track_run):
    """The most tolerance-sensitive of the packaged WSP cases (with an earlier form of the
    cycle's law, a looser tolerance on the valve modes let the reference engine drift 1.4 %)."""
    ref = bw.simulate(bw.load_scenario("coaches-10x30t-wsp-track"), engine="scipy")
    scale = max(track_run.metrics.max_compression.max(), track_run.metrics.max_tension.max())
    assert_allclose(ref.metrics.stopping_distance, track_run.metrics.stopping_distance, rtol=5e-3)
    assert_allclose(
        ref.metrics.max_compression, track_run.metrics.max_compression, atol=5e-3 * scale
    )
    assert_allclose(ref.metrics.max_tension, track_run.metrics.max_tension, atol=5e-3 * scale)


def test_one_correlation_only():
    text = """
name = "both"
initial_speed = "100 km/h"
[track.adhesion]
correlation_time = "1 s"
correlation_distance = "50 m"
[[train]]
vehicle = "coach-26m-disc-wsp"
count = 2
"""
    with pytest.raises(bw.ScenarioError) as excinfo:
        parse_scenario(text, file="both.toml")
    message = str(excinfo.value)
    assert "both.toml" in message and "correlation_distance" in message


def test_steps_end_at_the_edges_of_a_degraded_stretch():
    """The adhesion jumps at the leafy stretch's edges: the fast engine ends a step just before
    each vehicle reaches one (as on the corners in time), so no step is rejected for crossing
    it and the peaks are closer to a tight-tolerance run than the error control alone left them
    (331 rejected steps and a peak-tension error of 0.016 % before). Shown with the lagged WSP,
    whose own law rejects no steps (the cycles' switches reject some)."""
    lagged = bw.load_scenario("coaches-10x30t-wsp-lag")
    run = bw.simulate(lagged)
    assert run.stats.rejected_steps < 150
    tight = bw.simulate(lagged, tolerance=1e-9)
    for key in ("max_tension", "max_compression", "stopping_distance"):
        assert_allclose(run.summary()[key], tight.summary()[key], rtol=1e-4, err_msg=key)


@pytest.fixture(scope="module")
def cycle_run():
    return bw.simulate(bw.load_scenario("coaches-6x30t-wsp-cycle"))


def test_the_wsp_dumps_and_reapplies_in_a_cycle(cycle_run):
    """Constant adhesion 0.08 against a demand of about 0.15 g: every coach's friction brake
    runs in a sawtooth between about η_low = 2·0.85 − 1 = 0.7 and 1.0 of the available adhesion
    (holding 1.0 while it slides, before each dump), 0.84 on average, one dump per cycle of
    about t_dump + t_reapply + detection ≈ 1.7 s; never more than the adhesion."""
    r = cycle_run
    braking = (r.time > 10.0) & (r.time < 0.9 * r.metrics.stopping_time)
    ratio = r.adhesion_used[braking] / r.adhesion_available[braking]
    assert np.all(ratio <= 1.0 + 1e-12)
    assert 0.6 < ratio.min() < 0.7 and ratio.max() > 0.999
    assert_allclose(ratio.mean(), 0.84, atol=0.02)
    period = r.metrics.stopping_time / np.mean(r.metrics.slide_events)  # dumps of the stop
    assert 1.4 < period < 2.1
    sliding = np.mean(ratio > 0.999)
    assert 0.05 < sliding < 0.35  # held at the adhesion for a fraction of each cycle
    assert abs(r.metrics.energy["residual"]) < 1e-6


def test_the_cycle_needs_a_demand_above_the_adhesion():
    """On a good rail (adhesion 0.3 > the demand of 0.15 g) the WSP takes nothing off: the
    brake force is that of the same coaches without WSP."""
    good = bw.load_scenario("coaches-6x30t-wsp-cycle")
    adhesion = good.track.adhesion.model_copy(update={"mean": 0.3})
    good = good.model_copy(update={"track": good.track.model_copy(update={"adhesion": adhesion})})
    with_wsp = bw.simulate(good)
    vehicles = tuple(v.model_copy(update={"wsp": None}) for v in good.train.vehicles)
    plain = bw.simulate(
        good.model_copy(update={"train": good.train.model_copy(update={"vehicles": vehicles})})
    )
    assert with_wsp.summary()["slide_events"] == 0
    assert_allclose(with_wsp.metrics.stopping_distance, plain.metrics.stopping_distance, rtol=1e-6)


def test_the_cycle_converges_and_the_engines_agree_on_it(cycle_run):
    """The slides' timing is set where the force crosses the thresholds, not by the slow
    passage of the switch through its fold: the peaks converge as the tolerance tightens."""
    scenario = bw.load_scenario("coaches-6x30t-wsp-cycle")
    tight = bw.simulate(scenario, tolerance=1e-8)
    ref = bw.simulate(scenario, engine="scipy")
    scale = cycle_run.metrics.max_compression.max()
    for other in (tight, ref):
        assert_allclose(
            other.metrics.stopping_distance, cycle_run.metrics.stopping_distance, rtol=1e-4
        )
        assert_allclose(
            other.metrics.max_compression, cycle_run.metrics.max_compression, atol=5e-3 * scale
        )
        assert_allclose(other.metrics.max_tension, cycle_run.metrics.max_tension, atol=5e-3 * scale)


def test_a_stopped_vehicle_is_held_not_dumped():
    """Near standstill the WSP stops dumping and reapplies, so the brake holds the stopped
    train (a low utilisation, whose deep dumps once let the coaches roll back and the
    reference engine fail at standstill)."""
    scenario = bw.load_scenario("coaches-6x30t-wsp-cycle")
    vehicles = tuple(
        v.model_copy(update={"wsp": v.wsp.model_copy(update={"utilisation": 0.55})})
        for v in scenario.train.vehicles
    )
    scenario = scenario.model_copy(
        update={"train": scenario.train.model_copy(update={"vehicles": vehicles})}
    )
    for engine in ("fast", "scipy"):
        run = bw.simulate(scenario, engine=engine)
        assert run.metrics.stopped and run.speed.min() >= 0.0
        assert np.all(run.brake_force[-1] > 0.0)  # reapplied at standstill
