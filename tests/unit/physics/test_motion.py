"""Equations of motion of the train (brakewave.physics.motion), seed eq. (1)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from brakewave.assembly import assemble
from brakewave.components import Davis, GradientProfile, Track
from brakewave.physics import motion as pm
from brakewave.physics.brakes import disc_brake_force, pressure_fraction
from brakewave.physics.coupling import coupling_force, hysteresis_rate
from brakewave.physics.resistance import GRAVITY, running_resistance


@pytest.fixture(scope="module")
def problem(make_scenario, coach):
    """Three vehicles of different mass, resistance on, a 5 ‰ up-gradient."""
    vehicles = (
        coach.model_copy(update={"mass": 30e3, "resistance": Davis(a=500.0, b=10.0, c=5.0)}),
        coach.model_copy(update={"mass": 50e3, "resistance": Davis(a=800.0, b=12.0, c=6.0)}),
        coach.model_copy(update={"mass": 40e3, "resistance": Davis(a=600.0, b=11.0, c=5.5)}),
    )
    scenario = make_scenario(
        vehicles=vehicles, running_resistance=True, track=Track(gradient=0.005)
    )
    return assemble(scenario)


def _state(n, t_rng):
    rng = np.random.default_rng(t_rng)
    y = np.zeros(pm.state_size(n))
    y[0] = 120.0
    y[1:n] = rng.uniform(-0.05, 0.08, n - 1)
    y[n : 2 * n] = rng.uniform(20, 30, n)
    y[2 * n : 3 * n - 1] = rng.uniform(-1, 1, n - 1)
    return y


def _rhs(p, t, y, stuck=None, direction=None):
    n = p.n
    stuck = np.zeros(n, np.int64) if stuck is None else stuck
    direction = np.ones(n) if direction is None else direction
    dydt = np.zeros((1, y.size))
    out = pm.force_buffers(n)
    cf, bf, pf, gf, _, _ = out
    pm.train_rhs(t, y, n, stuck, direction, p.model, dydt, 0, out)
    return dydt[0], cf[: n - 1], bf, pf, gf


def test_state_size():
    assert pm.state_size(1) == 6
    assert pm.state_size(10) == 42


def test_kinematics_rows(problem):
    n = problem.n
    y = _state(n, 1)
    dydt, *_ = _rhs(problem, 3.0, y)
    assert dydt[0] == y[n]  # front position rate is the front speed
    # ḋ_j = v_(j+1) − v_j exactly.
    assert_allclose(dydt[1:n], y[n + 1 : 2 * n] - y[n : 2 * n - 1], rtol=0, atol=0)


def test_forces_are_the_force_laws(problem):
    n, p = problem.n, problem
    y = _state(n, 2)
    t = 2.5
    dydt, cf, bf, pf, gf = _rhs(p, t, y)
    for j in range(n - 1):
        rate = y[n + j + 1] - y[n + j]
        assert cf[j] == coupling_force(y[1 + j], rate, y[2 * n + j], p.cpl, j)
        assert dydt[2 * n + j] == hysteresis_rate(rate, y[2 * n + j], p.cpl, j)
    for i in range(n):
        pressure = p.veh[i, pm.V_PMAX] * pressure_fraction(
            t - p.veh[i, pm.V_START], p.fill_t, p.fill_f, i, p.fill_n[i]
        )
        assert pf[i] == pressure
        assert bf[i] == disc_brake_force(
            pressure,
            p.veh[i, pm.V_AREA],
            p.veh[i, pm.V_OPPOSING],
            p.veh[i, pm.V_GAIN],
            p.veh[i, pm.V_FRICTION],
        )
        assert gf[i] == p.veh[i, pm.V_MASS] * GRAVITY * 0.005


def test_equation_1_per_vehicle(problem):
    """m_i(1+ξ_i) a_i = P_i − P_(i−1) − F_f,i − R_i − G_i (P_0 = P_n = 0)."""
    n, p = problem.n, problem
    y = _state(n, 3)
    dydt, cf, bf, _, gf = _rhs(p, 3.0, y)
    padded = np.concatenate(([0.0], cf, [0.0]))
    for i in range(n):
        r = running_resistance(y[n + i], *p.veh[i, pm.V_RES_A : pm.V_RES_DV + 1])
        expected = (padded[i + 1] - padded[i] - bf[i] - r - gf[i]) / p.veh[i, pm.V_INERTIA]
        # Same sum in another order: rounding of O(1e5) N terms.
        assert_allclose(dydt[n + i], expected, rtol=1e-12, atol=1e-12)


def test_coupling_forces_cancel_in_the_momentum_balance(problem):
    n, p = problem.n, problem
    y = _state(n, 4)
    dydt, cf, bf, _, gf = _rhs(p, 4.0, y)
    r = np.array(
        [running_resistance(y[n + i], *p.veh[i, pm.V_RES_A : pm.V_RES_DV + 1]) for i in range(n)]
    )
    momentum = np.sum(p.veh[:, pm.V_INERTIA] * dydt[n : 2 * n])
    external = np.sum(bf + r + gf)
    # Couplings cancel exactly up to rounding of the O(1e5) N coupling forces.
    assert_allclose(momentum, -external, rtol=1e-12, atol=1e-9 * np.abs(cf).max())


def test_work_rates(problem):
    n, p = problem.n, problem
    y = _state(n, 5)
    dydt, cf, bf, _, gf = _rhs(p, 4.0, y)
    v = y[n : 2 * n]
    r = np.array(
        [running_resistance(v[i], *p.veh[i, pm.V_RES_A : pm.V_RES_DV + 1]) for i in range(n)]
    )
    # Each rate is the same product/sum of the same terms: rounding only.
    assert_allclose(dydt[3 * n - 1 : 4 * n - 1], bf * np.abs(v), rtol=1e-14)
    assert_allclose(dydt[4 * n - 1], np.sum(r * v), rtol=1e-12)
    assert_allclose(dydt[4 * n], np.sum(gf * v), rtol=1e-12)
    assert_allclose(dydt[4 * n + 1], np.sum(cf * np.diff(v)), rtol=1e-12)


def test_stuck_vehicle_has_zero_acceleration(problem):
    n, p = problem.n, problem
    y = _state(n, 6)
    y[n + 1] = 0.0
    stuck = np.array([0, 1, 0], np.int64)
    dydt, *_ = _rhs(p, 4.0, y, stuck=stuck)
    assert dydt[n + 1] == 0.0
    assert dydt[n] != 0.0 and dydt[n + 2] != 0.0


def test_friction_opposes_backward_motion(problem):
    """A vehicle moving backwards (direction −1) gets its brake and resistance forward."""
    n, p = problem.n, problem
    y = _state(n, 7)
    y[n + 2] = -0.5
    forward, cf, bf, _, gf = _rhs(p, 4.0, y, direction=np.array([1.0, 1.0, -1.0]))
    r = running_resistance(0.5, *p.veh[2, pm.V_RES_A : pm.V_RES_DV + 1])
    expected = (-cf[1] + bf[2] + r - gf[2]) / p.veh[2, pm.V_INERTIA]
    # Rounding of O(1e5) N terms.
    assert_allclose(forward[n + 2], expected, rtol=1e-12, atol=1e-12)


def test_holding_margin(problem):
    n = problem.n
    cf = np.array([12e3, -4e3])
    bf = np.array([40e3, 10e3, 3e3])
    gf = np.array([1e3, 2e3, 3e3])
    out = (cf, bf, np.zeros(3), gf, np.zeros(3), np.zeros(3))
    # Running resistance at rest, R(0) = a + c·Δv² (Davis rows of the fixture, Δv = 0), also
    # holds a vehicle, as it also decelerates a released one in train_rhs.
    net, margin = pm.holding_margin(1, n, out, problem.veh)
    assert net == -2e3 + (-4e3) - 12e3
    assert margin == 10e3 + 800.0 - 18e3
    net, margin = pm.holding_margin(0, n, out, problem.veh)
    assert (net, margin) == (12e3 - 1e3, 40e3 + 500.0 - 11e3)


def test_a_vehicle_is_released_exactly_when_it_can_move(problem):
    """The holding rule agrees with the equations of motion: over a sweep of coupling
    compressions, a stuck vehicle's margin is negative exactly when, released in the direction
    of the net force, it would accelerate that way. (A rule that ignored the resistance at rest
    released vehicles that then decelerated at once, and the engines chattered.)"""
    n, i = problem.n, 1
    t = 60.0  # every cylinder at its maximum pressure
    checked_released = checked_held = 0
    for d in np.linspace(0.0, 0.02, 8001):  # 0 … ~60 kN on the buffer curve (z = 0)
        y = np.zeros(pm.state_size(n))
        y[2] = d  # coupling 2 compressed: pushes vehicle 2 forward
        out = pm.force_buffers(n)
        pm.evaluate_forces(t, y, n, problem.model, out)
        net, margin = pm.holding_margin(i, n, out, problem.veh)
        direction = np.ones(n)
        direction[i] = np.sign(net) if net != 0.0 else 1.0
        dydt, *_ = _rhs(problem, t, y, direction=direction)
        moves_along_net = np.sign(net) * dydt[n + i] > 0.0
        assert (margin < 0.0) == moves_along_net, (d, net, margin)
        checked_released += margin < 0.0
        checked_held += margin >= 0.0
    assert checked_released > 100 and checked_held > 100  # both regimes were exercised


def test_gradient_profile_is_a_step_function(make_scenario):
    profile = GradientProfile(position=[-1000.0, 100.0, 300.0], gradient=[0.0, 0.01, -0.02])
    p = assemble(make_scenario(n=1, track=Track(profile=profile)))
    y = np.zeros(pm.state_size(1))
    offset = p.veh[0, pm.V_OFFSET]
    weight = p.veh[0, pm.V_MASS] * GRAVITY
    for x, grade in ((0.0, 0.0), (100.0, 0.01), (299.0, 0.01), (300.0, -0.02), (900.0, -0.02)):
        y[0] = x + offset
        _, _, _, _, gf = _rhs(p, 0.0, y)
        # m·g·i, one product: rounding only.
        assert_allclose(gf[0], weight * grade, rtol=1e-14, atol=0)


def test_evaluate_samples_matches_train_rhs(problem):
    n, p = problem.n, problem
    ys = np.array([_state(n, s) for s in (10, 11, 12)])
    ts = np.array([0.5, 2.0, 6.0])
    stuck = np.zeros((3, n), np.int64)
    direction = np.ones((3, n))
    acc, cpl, brake, pressure, gravity, _, _ = pm.evaluate_samples(
        ts, ys, stuck, direction, n, p.model
    )
    assert acc.shape == (3, n) and cpl.shape == (3, n - 1)
    for k in range(3):
        dydt, cf, bf, pf, gf = _rhs(p, ts[k], ys[k])
        assert np.array_equal(acc[k], dydt[n : 2 * n])
        assert np.array_equal(cpl[k], cf)
        assert np.array_equal(brake[k], bf)
        assert np.array_equal(pressure[k], pf)
        assert np.array_equal(gravity[k], gf)


def test_a_coasting_train_starts_in_equilibrium(make_scenario, coach):
    """With resistance and a gradient, the couplings start deflected so that every vehicle
    decelerates alike before its brake acts (they started undeflected and rang with up to
    twice these forces); without resistance on level track they start undeflected."""
    import brakewave as bw

    heavy = coach.model_copy(update={"mass": 50e3, "resistance": Davis(a=900.0, c=9.0)})
    light = coach.model_copy(update={"mass": 30e3, "resistance": Davis(a=300.0, c=3.0)})
    scenario = make_scenario(
        vehicles=(heavy, light, light, heavy, light),
        running_resistance=True,
        track=Track(gradient=0.004),
        brake_command={"time": 20.0},
    )
    p = assemble(scenario)
    n = p.n
    dydt, cf, bf, *_ = _rhs(p, 0.0, p.y0)
    assert np.all(bf == 0.0)  # no brake yet
    acceleration = dydt[n : 2 * n]
    assert_allclose(acceleration, acceleration.mean(), rtol=1e-12)
    assert np.all(p.y0[2 * n : 3 * n - 1] == 0.0)  # mid-band
    assert np.abs(cf).max() > 1e3  # the first heavy coach is pushed by the rest
    result = bw.simulate(scenario)
    before = result.time < 20.0
    assert np.abs(result.coupling_force[before]).max() < 1.001 * np.abs(cf).max()
    energy = result.metrics.energy
    assert abs(energy["residual"]) < 1e-9
    level = assemble(make_scenario(n=4))
    assert np.all(level.y0[1:4] == 0.0)
