"""Closed-form solutions against whole simulations. Each case states its derivation."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble, wave_arrival_times
from brakewave.engines.fast import run
from brakewave.physics import motion as pm
from brakewave.physics.motion import evaluate_samples
from brakewave.scenario import SolverSettings

V0 = 250 / 3.6


def _single_vehicle_closed_form(coach, v0, t_start):
    """Single vehicle, linear filling diagram, no resistance, level track.

    The cylinder pressure is p(τ) = p_max·φ(τ), φ rising linearly 0 → f1 over [0, t1] and
    f1 → 1 over [t1, t_f] (τ = t − t_start). Seed eq. (2) gives F = (A·p − F_R − R_reg)·C_d·μ
    once positive: zero until φ reaches φ* = (F_R + R_reg)/(A·p_max) (> f1, so on the second
    branch) at τ* = t1 + (φ* − f1)/(1 − f1)·(t_f − t1), then linear in time up to F_max at
    t_f, then constant. With a = F_max/(m(1 + ξ)) and T = t_f − τ*:

        v(τ) = v0                                 τ ≤ τ*
             = v0 − a (τ − τ*)²/(2T)              τ* ≤ τ ≤ t_f
             = v1 − a (τ − t_f),  v1 = v0 − aT/2  τ ≥ t_f
        stop at τ_s = t_f + v1/a,
        distance = v0·(t_start + τ*) + v0·T − a T²/6 + v1²/(2a).
    """
    b, d = coach.brake, coach.distributor
    area = math.pi * b.cylinder_diameter**2 / 4
    opposing = b.return_spring_force + b.slack_adjuster_force
    gain = (
        b.rigging_ratio
        * b.cylinder_count
        * 2
        * b.mean_friction_radius
        / b.wheel_diameter
        * b.rigging_efficiency
    )
    f_max = (area * d.max_pressure - opposing) * gain * b.pad_friction
    inertia = coach.mass_total * (1 + coach.rotating_mass_fraction)
    a = f_max / inertia
    phi = opposing / (area * d.max_pressure)
    f1, t1, tf = d.first_phase_fraction, d.first_phase_time, d.filling_time
    tau_star = t1 + (phi - f1) / (1 - f1) * (tf - t1)
    T = tf - tau_star
    v1 = v0 - a * T / 2

    def speed(t):
        tau = np.asarray(t) - t_start
        return np.where(
            tau <= tau_star,
            v0,
            np.where(tau <= tf, v0 - a * (tau - tau_star) ** 2 / (2 * T), v1 - a * (tau - tf)),
        )

    stop_time = t_start + tf + v1 / a
    distance = v0 * (t_start + tau_star) + v0 * T - a * T**2 / 6 + v1**2 / (2 * a)
    return speed, stop_time, distance


@pytest.mark.parametrize("engine", ["fast", "scipy"])
def test_single_vehicle_braking_after_a_delay(make_scenario, coach, engine):
    s = make_scenario(n=1, initial_speed=V0)
    t_start = float(wave_arrival_times(s)[0]) + coach.distributor.sensitivity_delay
    speed, stop_time, distance = _single_vehicle_closed_form(coach, V0, t_start)
    r = bw.simulate(s, engine=engine)
    # The run's relative tolerance is 1e-6 and the motion is piecewise polynomial (degree
    # ≤ 3, which DOPRI5 integrates exactly between kinks); allow a global error of 10× the
    # tolerance for the stopping distance and time (at 1e-9 both engines agree with the
    # closed form to 1e-9).
    assert_allclose(r.metrics.stopping_distance, distance, rtol=1e-5)
    assert_allclose(r.metrics.stopping_time, stop_time, rtol=1e-5)
    # Speeds at every sample: 1e-4 m/s, 100× the absolute speed tolerance (1 m/s × 1e-6).
    assert_allclose(r.speed[:, 0], speed(r.time), rtol=0, atol=1e-4)


def test_single_vehicle_brake_force_is_piecewise_linear(make_scenario, coach):
    s = make_scenario(n=1)
    r = bw.simulate(s)
    t_start = float(wave_arrival_times(s)[0]) + 0.2
    area = math.pi * 0.245**2 / 4
    phi = np.interp(r.time - t_start, [0.0, 0.5, 4.0], [0.0, 0.1, 1.0], left=0.0)
    expected = np.maximum(0.0, area * 3.8e5 * phi - 2200.0) * (2.1 * 8 * 0.5 / 0.92 * 0.9) * 0.35
    # Seed eq. (2) on the linear diagram, evaluated independently: rounding only.
    assert_allclose(r.brake_force[:, 0], expected, rtol=1e-12, atol=1e-8)


def _two_masses(make_scenario, coach, linear_coupling, step_distributor, damping):
    front = coach.model_copy(
        update={"distributor": step_distributor, "rotating_mass_fraction": 0.0}
    )
    rear = front.model_copy(update={"brake": None, "mass": 50e3})
    k = 1.0e6
    s = make_scenario(
        vehicles=(front, rear),
        coupling=linear_coupling(k, damping),
        initial_speed=30.0,
        solver=SolverSettings(max_time=4.0, output_step=0.001),
    )
    return s, k


def _spring_response(s, k, damping):
    """Two masses joined by a linear spring k (and dashpot ρ), a step brake force F on the
    front mass only at t_s. With d = x2 − x1 and P = k d + ρ ḋ:

        m1 ẍ1 = −F + P,  m2 ẍ2 = −P  ⇒  d̈ + (ρ/μ) ḋ + (k/μ) d = F/m1,  μ = m1 m2/(m1 + m2).

    From rest (d = ḋ = 0): the static share is P* = k d* = F m2/(m1 + m2), and
    d = d*[1 − e^(−ζωτ)(cos ω_d τ + ζ/√(1 − ζ²) sin ω_d τ)], ω² = k/μ, ζ = ρ/(2√(kμ)),
    ω_d = ω√(1 − ζ²). Undamped (ζ = 0): P = P*(1 − cos ωτ), peak 2P* at τ = π/ω.
    """
    p = assemble(s)
    m1, m2 = p.inertia
    force = (
        p.veh[0, pm.V_GAIN]
        * p.veh[0, pm.V_FRICTION]
        * (p.veh[0, pm.V_AREA] * p.veh[0, pm.V_PMAX] - p.veh[0, pm.V_OPPOSING])
    )
    mu = m1 * m2 / (m1 + m2)
    omega = math.sqrt(k / mu)
    zeta = damping / (2 * math.sqrt(k * mu))
    wd = omega * math.sqrt(1 - zeta**2)
    d_star = force / (m1 * omega**2)
    p_star = force * m2 / (m1 + m2)
    t_s = p.veh[0, pm.V_START]

    def coupling_force(t):
        tau = np.maximum(np.asarray(t) - t_s, 0.0)
        e = np.exp(-zeta * omega * tau)
        d = d_star * (1 - e * (np.cos(wd * tau) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * tau)))
        d_rate = d_star * e * (omega**2 / wd) * np.sin(wd * tau)
        return k * d + damping * d_rate

    return coupling_force, p_star, t_s + math.pi / omega


def test_two_masses_undamped_peak_is_twice_the_static_share(
    make_scenario, coach, linear_coupling, step_distributor
):
    s, k = _two_masses(make_scenario, coach, linear_coupling, step_distributor, 0.0)
    exact, p_star, t_peak = _spring_response(s, k, 0.0)
    r = bw.simulate(s)
    early = r.time < t_peak + 2.0
    # History over ~5 periods: 2e-3 of P*. The local deflection tolerance is 1e-7 m × k =
    # 0.1 N (4e-6 P*); phase error accumulates over ~250 steps (observed 7e-4 P* at 1e-6,
    # converging to the closed form as the tolerance tightens: 2e-6 P* at 1e-10).
    assert_allclose(r.coupling_force[early, 0], exact(r.time[early]), rtol=0, atol=2e-3 * p_star)
    # Peaks at step ends / on the 1 ms grid: within 1e-3 of 2P* (cos error ≤ (ω·Δt)²/2).
    assert_allclose(r.metrics.max_compression[0], 2 * p_star, rtol=1e-3)
    assert_allclose(r.coupling_force[:, 0].max(), 2 * p_star, rtol=1e-3)


def test_two_masses_damped_peak_is_smaller(make_scenario, coach, linear_coupling, step_distributor):
    s0, k = _two_masses(make_scenario, coach, linear_coupling, step_distributor, 0.0)
    p = assemble(s0)
    mu = np.prod(p.inertia) / p.inertia.sum()
    damping = 2 * 0.2 * math.sqrt(k * mu)  # ζ = 0.2
    s, _ = _two_masses(make_scenario, coach, linear_coupling, step_distributor, damping)
    exact, p_star, t_peak = _spring_response(s, k, damping)
    r = bw.simulate(s)
    early = r.time < t_peak + 2.0
    # Same bound as the undamped case: 2e-3 of P*.
    assert_allclose(r.coupling_force[early, 0], exact(r.time[early]), rtol=0, atol=2e-3 * p_star)
    assert p_star < r.metrics.max_compression[0] < 2 * p_star * 0.9


def _simultaneous(problem, friction=None):
    veh = problem.veh.copy()
    veh[:, pm.V_START] = 0.5
    if friction is not None:
        veh[:, pm.V_FRICTION] = friction
    return replace(problem, veh=veh)


def _peak_force(problem, raw):
    stuck = raw.stuck.astype(np.int64)
    _, cf, *_ = evaluate_samples(raw.t, raw.y, stuck, raw.direction, problem.n, problem.model)
    return max(np.abs(cf).max(), raw.max_compression.max(), raw.max_tension.max())


def test_uniform_train_braking_at_once_has_no_coupling_force(founding_scenarios):
    """Identical vehicles whose brakes start at the same instant decelerate identically
    (equal brake force per unit mass), so no coupling deflects: P ≡ 0 (seed eq. 1 with all
    F_f,i/m_i equal is solved by x_i(t) all equal)."""
    p = _simultaneous(assemble(founding_scenarios["coaches-10x30t"]))
    raw = run(p)
    assert raw.status == 0
    # Rounding only (the normal peak is ~2e4 N): below 1 N.
    assert _peak_force(p, raw) < 1.0


def test_mixed_train_with_equal_deceleration_has_no_coupling_force(founding_scenarios):
    """Locomotive + coaches with the pad friction scaled so that F_f,i / (m_i(1+ξ_i)) is the
    same for every vehicle at every instant (same cylinder, pressure and filling; only
    C_d·μ differs), all starting together: again x_i(t) all equal, P ≡ 0."""
    p = assemble(founding_scenarios["loco120-9x50t"])
    target = 0.35 * p.veh[1, pm.V_GAIN] / p.inertia[1]  # the coaches' μ·C_d/m(1+ξ)
    friction = target * p.inertia / p.veh[:, pm.V_GAIN]
    q = _simultaneous(p, friction)
    raw = run(q)
    assert raw.status == 0
    # Rounding only (the normal peak is ~5e4 N): below 1 N.
    assert _peak_force(q, raw) < 1.0


def test_sensitivity_delays_compensating_the_wave_give_no_coupling_force(make_scenario, coach):
    """The same at scenario level: sensitivity delay_i = 1 s − wave arrival_i, so every
    distributor starts at 1 s."""
    s = make_scenario(n=6)
    arrivals = wave_arrival_times(s)
    vehicles = tuple(
        coach.model_copy(
            update={
                "distributor": coach.distributor.model_copy(update={"sensitivity_delay": 1.0 - a})
            }
        )
        for a in arrivals
    )
    r = bw.simulate(make_scenario(vehicles=vehicles))
    # Start times equal to rounding (1e-16 s): forces below 1 N against ~1e4 N normally.
    assert np.abs(r.coupling_force).max() < 1.0
    assert r.metrics.max_compression.max() < 1.0 and r.metrics.max_tension.max() < 1.0
