"""Derived results (brakewave.metrics) on hand-made engine outputs."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.engines.common import RawSolution
from brakewave.io.scenario_file import parse_scenario
from brakewave.metrics import (
    brake_effective_times,
    compute_metrics,
    energy_audit,
    solid_couplings,
    stroke_used,
)
from brakewave.physics import coupling as pc
from brakewave.physics import motion as pm
from brakewave.physics.coupling import coupling_stored_energy


def _raw(t, y, status=0, stop_time=None, n=2):
    nc = n - 1
    return RawSolution(
        t=np.asarray(t, float),
        y=np.asarray(y, float),
        stuck=np.zeros((len(t), n), bool),
        direction=np.ones((len(t), n)),
        max_compression=np.full(nc, 5e3),
        max_compression_time=np.full(nc, 1.0),
        max_tension=np.full(nc, 2e3),
        max_tension_time=np.full(nc, 2.0),
        stop_time=np.full(n, np.nan) if stop_time is None else np.asarray(stop_time, float),
        status=status,
        accepted_steps=10,
        rejected_steps=1,
        rhs_evaluations=70,
    )


def test_brake_effective_time_of_the_linear_diagram(make_scenario):
    """Brake force starts when π d²/4 · p > F_R + R_reg: at φ* = 2200 / (A · 3.8 bar) on the
    second, linear branch of the diagram (0.1 at 0.5 s → 1 at 4 s)."""
    s = make_scenario(n=3)
    p = assemble(s)
    area = np.pi * 0.245**2 / 4
    phi = 2200.0 / (area * 3.8e5)
    expected = p.veh[:, pm.V_START] + 0.5 + (phi - 0.1) / 0.9 * 3.5
    # Linear interpolation: rounding only.
    assert_allclose(brake_effective_times(p), expected, rtol=1e-12)
    assert np.all(brake_effective_times(p) > p.first_phase_end)


def test_brake_effective_time_nan_without_brake(make_scenario, coach):
    p = assemble(make_scenario(vehicles=(coach, coach.model_copy(update={"brake": None}))))
    out = brake_effective_times(p)
    assert np.isfinite(out[0]) and np.isnan(out[1])


def test_energy_audit_closes_on_a_consistent_state(make_scenario):
    p = assemble(make_scenario(n=2, initial_speed=20.0))
    n = 2
    y0 = p.y0.copy()
    y1 = y0.copy()
    y1[1] = 0.05  # compressed coupling
    y1[n : 2 * n] = [10.0, 12.0]
    ke0 = 0.5 * p.inertia.sum() * 400.0
    ke1 = 0.5 * (p.inertia[0] * 100.0 + p.inertia[1] * 144.0)
    y1[3 * n - 1 : 4 * n - 1] = [0.4 * (ke0 - ke1), 0.3 * (ke0 - ke1)]
    y1[4 * n - 1] = 0.1 * (ke0 - ke1)
    y1[4 * n] = 0.15 * (ke0 - ke1)
    y1[4 * n + 1] = 0.05 * (ke0 - ke1)
    audit = energy_audit(p, _raw([0.0, 10.0], [y0, y1]))
    # Sums of O(1e6) J terms: rounding only.
    assert_allclose(audit["initial_kinetic_energy"], ke0, rtol=1e-14)
    assert_allclose(audit["kinetic_energy_lost"], ke0 - ke1, rtol=1e-14)
    assert_allclose(audit["brake_work"], 0.7 * (ke0 - ke1), rtol=1e-14)
    assert_allclose(audit["residual"], 0.0, atol=1e-14)
    stored = coupling_stored_energy(0.05, p.cpl, 0)
    assert_allclose(audit["coupling_stored"], stored, rtol=1e-14)
    assert_allclose(audit["coupling_dissipated"], 0.05 * (ke0 - ke1) - stored, rtol=1e-12)


def test_energy_audit_residual_is_relative(make_scenario):
    p = assemble(make_scenario(n=1, initial_speed=20.0))
    y0 = p.y0.copy()
    y1 = y0.copy()
    y1[1] = 0.0  # speed 0: all kinetic energy lost, none accounted for
    audit = energy_audit(p, _raw([0.0, 5.0], [y0, y1], n=1))
    # (ΔKE − 0)/KE0 = 1 exactly.
    assert_allclose(audit["residual"], 1.0, rtol=1e-15)


def test_stopping_distance_and_time(make_scenario):
    p = assemble(make_scenario(n=2, initial_speed=20.0))
    n = 2
    t = [0.0, 1.0, 2.0, 3.0]
    y = np.zeros((4, p.y0.size))
    y[:, 0] = [0.0, 10.0, 30.0, 40.0]  # front position
    y[:, 1] = [0.0, 0.01, 0.02, 0.0]  # deflection: rear = front + d
    y[0, n : 2 * n] = 20.0
    raw = _raw(t, y, status=0, stop_time=[2.8, 3.0])
    acc = np.array([[0.0, 0.0], [-1.0, -2.0], [-3.0, -1.0], [0.0, 0.0]])
    forces = np.array([[0.0], [2e3], [4e3], [1e3]])  # all below the engine's 5 kN peak
    m = compute_metrics(p, raw, acc, forces, command_time=0.5)
    # Interpolated positions: front at 0.5 s is 5 m, rear 5.005 m.
    assert m.stopped
    assert_allclose(m.stopping_distance, 35.0, rtol=1e-14)
    assert_allclose(m.vehicle_stopping_distance, [35.0, 40.0 - 5.005], rtol=1e-14)
    assert_allclose(m.stopping_time, 2.5, rtol=1e-14)
    assert_allclose(m.vehicle_stopping_time, [2.3, 2.5], rtol=1e-14)
    assert list(m.max_deceleration) == [3.0, 2.0]
    assert list(m.max_compression) == [5e3]
    assert m.all_forces_equal_time == np.max(p.diagram_end)
    assert np.array_equal(m.first_phase_end_time, p.first_phase_end)


def test_not_stopped_gives_nan(make_scenario):
    p = assemble(make_scenario(n=2, initial_speed=20.0))
    y = np.zeros((2, p.y0.size))
    y[:, 2:4] = 20.0
    m = compute_metrics(p, _raw([0.0, 1.0], y, status=1), np.zeros((2, 2)), np.zeros((2, 1)), 0.0)
    assert not m.stopped
    assert np.isnan(m.stopping_distance) and np.isnan(m.stopping_time)


def test_output_samples_raise_the_engine_peaks(make_scenario):
    """The peaks bound the reported histories: a sample above the engine's peak replaces it."""
    p = assemble(make_scenario(n=2, initial_speed=20.0))
    y = np.zeros((3, p.y0.size))
    y[:, 2:4] = 20.0  # speeds
    raw = _raw([0.0, 1.0, 2.0], y, status=1)
    forces = np.array([[0.0], [9e3], [-7e3]])
    m = compute_metrics(p, raw, np.zeros((3, 2)), forces, 0.0)
    assert m.max_compression[0] == max(9e3, raw.max_compression[0])
    assert m.max_tension[0] == max(7e3, raw.max_tension[0])


def test_positions_between_samples_are_those_of_np_interp():
    """The stopping distances interpolate the states at the command and the end: all
    columns at once, with np.interp's formula (clamped beyond the samples)."""
    from brakewave.metrics import _position_at

    rng = np.random.default_rng(3)
    n = 4
    t = np.cumsum(rng.uniform(0.05, 0.2, 30))
    y = rng.normal(size=(30, 4 * n + 2))
    raw = _raw(t, y, n=n)
    for time in (t[0] - 1.0, t[0], t[3], 0.5 * (t[7] + t[8]), t[-1], t[-1] + 2.0):
        row = np.array([np.interp(time, t, y[:, c]) for c in range(n)])
        expected = pm.vehicle_positions(row[None, :], n)[0]
        assert np.array_equal(_position_at(raw, time, n), expected), time


def test_every_metric_is_documented_with_its_unit():
    # The class docstring named no attribute: a user could not tell a per-vehicle array
    # (max_deceleration) from a train value, nor the units.
    import dataclasses
    import re

    from brakewave.metrics import Metrics

    doc = Metrics.__doc__
    for f in dataclasses.fields(Metrics):
        entry = re.search(
            rf"^    [a-z_, ]*\b{f.name}\b[a-z_, ]* : [^\n]+\n((?:        .+\n)+)", doc, re.M
        )
        assert entry, f.name
        assert f.name == "stopped" or re.search(r"\[[^\]]+\]", entry[1]), f.name


def test_couplings_beyond_their_stroke_are_solid(make_scenario):
    """Three couplings: the first within its buffers' stroke, the second 1 mm beyond it in
    compression, the third 1 mm beyond the draw gear's in tension."""
    p = assemble(make_scenario(n=4, initial_speed=20.0))
    buffers = p.cpl[0, pc.S_SLACK] + p.cpl[0, pc.S_STROKE]
    draw_gear = p.cpl[0, pc.T_OFFSET + pc.S_SLACK] + p.cpl[0, pc.T_OFFSET + pc.S_STROKE]
    y = np.zeros((3, p.y0.size))
    y[1, 1:4] = [buffers - 1e-3, buffers + 1e-3, -0.5 * draw_gear]
    y[2, 1:4] = [-1e-3, 0.0, -(draw_gear + 1e-3)]
    compressed, stretched, solid_c, solid_t = solid_couplings(p, _raw([0, 1, 2], y, n=4))
    assert_allclose(compressed, [buffers - 1e-3, buffers + 1e-3, 0.0], rtol=1e-15)
    assert_allclose(stretched, [1e-3, 0.0, draw_gear + 1e-3], rtol=1e-15)
    assert list(solid_c) == [False, True, False] and list(solid_t) == [False, False, True]


def test_stroke_used_counts_from_the_end_of_the_slack(make_scenario, uic_coupling):
    """Share of the stroke used = (d − slack) / stroke: 0 within the slack, 1 at the end of
    stroke, above 1 where the coupling is solid (as :func:`solid_couplings` says)."""
    slack = uic_coupling.draw_gear.model_copy(update={"slack": 0.03})
    loose = uic_coupling.model_copy(update={"draw_gear": slack})
    p = assemble(make_scenario(n=4, initial_speed=20.0, coupling=loose))
    buffer_stroke, draw_stroke = p.cpl[0, pc.S_STROKE], p.cpl[0, pc.T_OFFSET + pc.S_STROKE]
    compressed = np.array([0.5 * buffer_stroke, buffer_stroke, buffer_stroke + 0.01])
    stretched = np.array([0.02, 0.03 + draw_stroke, 0.03 + 0.25 * draw_stroke])
    buffers, draw_gear = stroke_used(p, compressed, stretched)
    assert_allclose(buffers, [0.5, 1.0, 1.0 + 0.01 / buffer_stroke], rtol=1e-12)
    assert_allclose(draw_gear, [0.0, 1.0, 0.25], rtol=1e-12)


def test_deceleration_is_taken_along_the_motion(make_scenario):
    """A vehicle rolling backwards (direction −1) and braked has a positive acceleration:
    that is its deceleration (it counted as none before)."""
    p = assemble(make_scenario(n=2, initial_speed=20.0))
    y = np.zeros((3, p.y0.size))
    y[:, 2:4] = [20.0, -5.0]  # speeds: the second vehicle rolls backwards
    raw = _raw([0.0, 1.0, 2.0], y, status=1)
    raw.direction[:, 1] = -1.0
    acc = np.array([[-1.0, 0.5], [-0.5, 2.0], [0.0, -3.0]])
    m = compute_metrics(p, raw, acc, np.zeros((3, 1)), 0.0)
    assert list(m.max_deceleration) == [1.0, 2.0]


WEAK_COUPLINGS = """\
name = "solid"
initial_speed = "160 km/h"
running_resistance = false
[brake_command]
kind = "emergency"
[couplings.weak]
extends = "uic-buffers-110mm-screw-coupling"
[couplings.weak.buffers]
preload = "5 kN"
stiffness_1 = "0.2 MN/m"
inflection_stroke = "10 mm"
stiffness_2 = "0.5 MN/m"
stroke = "20 mm"
[couplings.weak.draw_gear]
preload = "5 kN"
stiffness_1 = "0.2 MN/m"
inflection_stroke = "10 mm"
stiffness_2 = "0.5 MN/m"
stroke = "20 mm"
[[train]]
vehicle = "coach-26m-disc"
count = 2
mass = "30 t"
[[train]]
vehicle = "coach-26m-disc"
count = 3
mass = "30 t"
coupling = "weak"
[[train]]
vehicle = "coach-26m-disc"
count = 1
mass = "30 t"
[[train]]
vehicle = "coach-26m-disc"
count = 1
mass = "30 t"
coupling = "weak"
[[train]]
vehicle = "coach-26m-disc"
count = 3
mass = "30 t"
"""


def test_couplings_gone_solid_do_not_depend_on_the_output_step():
    """Couplings 3–5 and 7 of 20 mm stroke go solid under an emergency from 160 km/h. The
    deflections were taken from the output samples, so with an output step of 2 s none
    was solid; the engines now keep each coupling's extremes at every step."""
    scenario = parse_scenario(WEAK_COUPLINGS, file="weak.toml")
    for engine in ("fast", "scipy"):
        for step in ("0.02 s", "2 s"):
            m = bw.simulate(scenario.updated(solver={"output_step": step}), engine=engine).metrics
            assert list(np.flatnonzero(m.solid_compression) + 1) == [3, 4, 5, 7], (engine, step)
            assert m.max_compression_deflection.max() > 0.020
