"""Force laws of the buffers and draw gear (brakewave.physics.coupling)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad, solve_ivp

from brakewave.physics import coupling as pc

# One coupling row with distinct numbers on each side, so a mixed-up column shows.
BUFFERS = dict(
    slack=0.001,
    preload=60e3,
    precompression=0.002,
    c1=1.46e6,
    inflection=0.132,
    c2=8.52e6,
    stroke=0.220,
    solid=1e8,
    beta=0.6,
)
DRAW = dict(
    slack=0.0,
    preload=50e3,
    precompression=0.003,
    c1=1.0e6,
    inflection=0.100,
    c2=4.0e6,
    stroke=0.150,
    solid=2e8,
    beta=0.3,
)
DAMPING = 2.0e4
TRANSITION = 0.002


def _row(buffers=BUFFERS, draw=DRAW, damping=DAMPING, transition=TRANSITION) -> np.ndarray:
    row = np.zeros((1, pc.N_COUPLING_PARAMS))
    for offset, side in ((0, buffers), (pc.T_OFFSET, draw)):
        row[0, offset + pc.S_SLACK] = side["slack"]
        row[0, offset + pc.S_PRELOAD] = side["preload"]
        row[0, offset + pc.S_PRECOMPRESSION] = side["precompression"]
        row[0, offset + pc.S_C1] = side["c1"]
        row[0, offset + pc.S_INFLECTION] = side["inflection"]
        row[0, offset + pc.S_C2] = side["c2"]
        row[0, offset + pc.S_STROKE] = side["stroke"]
        row[0, offset + pc.S_SOLID] = side["solid"]
        row[0, offset + pc.C_BETA] = side["beta"]
    row[0, pc.C_DAMPING] = damping
    row[0, pc.C_TRANSITION] = transition
    return row


CPL = _row()
SIDES = [(0, BUFFERS), (pc.T_OFFSET, DRAW)]


def _expected_loading(s: float, p: dict) -> float:
    """The loading curve of the module docstring, written out branch by branch."""
    u = s - p["slack"]
    f1 = p["preload"]
    f2 = f1 + p["c1"] * (p["inflection"] - p["precompression"])
    f3 = f2 + p["c2"] * (p["stroke"] - p["inflection"])
    if u <= 0:
        return 0.0
    if u <= p["precompression"]:
        return f1 * u / p["precompression"]
    if u <= p["inflection"]:
        return f1 + p["c1"] * (u - p["precompression"])
    if u <= p["stroke"]:
        return f2 + p["c2"] * (u - p["inflection"])
    return f3 + p["solid"] * (u - p["stroke"])


@pytest.mark.parametrize(("k", "p"), SIDES, ids=["buffers", "draw_gear"])
def test_loading_curve_values_at_breakpoints(k, p):
    slack, x1, x2, x3 = p["slack"], p["precompression"], p["inflection"], p["stroke"]
    f2 = p["preload"] + p["c1"] * (x2 - x1)
    f3 = f2 + p["c2"] * (x3 - x2)
    expected = {
        0.0: 0.0,
        slack: 0.0,
        slack + x1 / 2: p["preload"] / 2,
        slack + x1: p["preload"],
        slack + x2: f2,
        slack + x3: f3,
        slack + x3 + 0.01: f3 + p["solid"] * 0.01,
    }
    got = [pc.side_loading_force(s, CPL, 0, k) for s in expected]
    # Piecewise-linear arithmetic on O(1e5) N values: a few ulps.
    assert_allclose(got, list(expected.values()), rtol=1e-12, atol=1e-6)


@pytest.mark.parametrize(("k", "p"), SIDES, ids=["buffers", "draw_gear"])
def test_loading_curve_matches_definition_everywhere(k, p):
    s = np.linspace(0.0, p["slack"] + p["stroke"] + 0.02, 2001)
    got = [pc.side_loading_force(x, CPL, 0, k) for x in s]
    # Same formula evaluated independently: rounding only.
    assert_allclose(got, [_expected_loading(x, p) for x in s], rtol=1e-12, atol=1e-6)


@pytest.mark.parametrize(("k", "p"), SIDES, ids=["buffers", "draw_gear"])
def test_loading_curve_is_continuous_at_every_breakpoint(k, p):
    eps = 1e-10
    for b in (
        p["slack"],
        p["slack"] + p["precompression"],
        p["slack"] + p["inflection"],
        p["slack"] + p["stroke"],
    ):
        below = pc.side_loading_force(b - eps, CPL, 0, k)
        above = pc.side_loading_force(b + eps, CPL, 0, k)
        # A jump must be smaller than the steepest slope (solid 2e8 N/m, precompression
        # 60 kN / 2 mm = 3e7 N/m) times the 2e-10 m gap: < 0.04 N.
        assert abs(above - below) < 2 * eps * 2e8 + 1e-6


@pytest.mark.parametrize(("k", "p"), SIDES, ids=["buffers", "draw_gear"])
def test_loading_curve_is_monotonic(k, p):
    s = np.linspace(0.0, p["slack"] + p["stroke"] + 0.05, 5001)
    f = np.array([pc.side_loading_force(x, CPL, 0, k) for x in s])
    assert np.all(np.diff(f) >= 0.0)


@pytest.mark.parametrize(("k", "p"), SIDES, ids=["buffers", "draw_gear"])
def test_work_is_the_integral_of_the_loading_force(k, p):
    breaks = [
        p["slack"],
        p["slack"] + p["precompression"],
        p["slack"] + p["inflection"],
        p["slack"] + p["stroke"],
    ]
    for s in np.linspace(0.0, p["slack"] + p["stroke"] + 0.03, 37):
        numeric, _ = quad(
            lambda x: pc.side_loading_force(x, CPL, 0, k),
            0.0,
            s,
            points=[b for b in breaks if b < s] or None,
            epsabs=1e-9,
            epsrel=1e-12,
            limit=200,
        )
        # quad on a piecewise-linear integrand with its breakpoints given is exact to
        # rounding; 1e-10 relative of the work plus 1e-8 J absolute.
        assert_allclose(pc.side_loading_work(s, CPL, 0, k), numeric, rtol=1e-10, atol=1e-8)


def test_compression_loading_and_unloading_curves():
    """z = +1 in compression gives the loading curve, z = −1 the unloading curve (1 − β0)·F_L."""
    for d in (0.0005, 0.002, 0.05, 0.18, 0.23):
        f_load = _expected_loading(d, BUFFERS)
        loading = pc.coupling_force(d, 0.0, 1.0, CPL, 0)
        unloading = pc.coupling_force(d, 0.0, -1.0, CPL, 0)
        # Exact algebra on doubles: a few ulps.
        assert_allclose(loading, f_load, rtol=1e-12, atol=1e-9)
        assert_allclose(unloading, (1 - BUFFERS["beta"]) * f_load, rtol=1e-12, atol=1e-9)
        if f_load > 0:
            assert loading > unloading


def test_tension_loading_and_unloading_curves():
    """In tension loading is ḋ < 0 (z → −1): F = −F_L; unloading (z = +1): −(1 − β0)·F_L."""
    for d in (0.001, 0.02, 0.12, 0.16):
        f_load = _expected_loading(d, DRAW)
        loading = pc.coupling_force(-d, 0.0, -1.0, CPL, 0)
        unloading = pc.coupling_force(-d, 0.0, 1.0, CPL, 0)
        # Exact algebra on doubles: a few ulps.
        assert_allclose(loading, -f_load, rtol=1e-12, atol=1e-9)
        assert_allclose(unloading, -(1 - DRAW["beta"]) * f_load, rtol=1e-12, atol=1e-9)


def test_hysteresis_state_is_clipped():
    d = 0.05
    assert pc.coupling_force(d, 0.0, 3.0, CPL, 0) == pc.coupling_force(d, 0.0, 1.0, CPL, 0)
    assert pc.coupling_force(d, 0.0, -7.0, CPL, 0) == pc.coupling_force(d, 0.0, -1.0, CPL, 0)


def test_damping_term_is_linear_in_rate():
    d, z = 0.05, 0.3
    base = pc.coupling_force(d, 0.0, z, CPL, 0)
    for rate in (-0.5, 0.1, 2.0):
        # One multiply-add on O(1e5) N: rounding only.
        assert_allclose(
            pc.coupling_force(d, rate, z, CPL, 0) - base, DAMPING * rate, rtol=1e-9, atol=1e-6
        )


def test_no_force_passes_through_open_slack_damping_included():
    """Inside a side's slack the vehicles are not in contact: no elastic, hysteretic or
    damping force (the damper is part of the element; it transmitted ρ·ḋ through the gap
    before, which cut a slack train's peak tension from 44 to 9 kN)."""
    slack = BUFFERS["slack"]
    for d in (0.0, 0.25 * slack, 0.999 * slack):
        for rate in (-0.5, 0.0, 0.25):
            assert pc.coupling_force(d, rate, 0.7, CPL, 0) == 0.0


def test_damping_acts_once_the_slack_is_closed():
    slack = BUFFERS["slack"]
    d = slack + 0.1 * BUFFERS["precompression"]  # in contact, on the preload ramp
    assert_allclose(
        pc.coupling_force(d, 0.25, 0.0, CPL, 0) - pc.coupling_force(d, 0.0, 0.0, CPL, 0),
        DAMPING * 0.25,
        rtol=1e-12,
    )
    # the draw gear has no slack: any tension deflection is in contact
    assert pc.coupling_force(-1e-9, -0.25, 0.0, CPL, 0) < DAMPING * -0.25 * 0.99


def test_load_unload_cycle_absorbs_beta_of_the_loading_work():
    """Loading along z = +1 to s and back along z = −1 absorbs β0 · W_L(s)."""
    s = 0.15
    loading, _ = quad(
        lambda x: pc.coupling_force(x, 0.0, 1.0, CPL, 0),
        0,
        s,
        points=[0.001, 0.003, 0.133],
        limit=200,
    )
    unloading, _ = quad(
        lambda x: pc.coupling_force(x, 0.0, -1.0, CPL, 0),
        0,
        s,
        points=[0.001, 0.003, 0.133],
        limit=200,
    )
    work = pc.side_loading_work(s, CPL, 0, 0)
    # quad on piecewise-linear integrands with breakpoints: exact to ~1e-10 relative.
    assert_allclose(loading - unloading, BUFFERS["beta"] * work, rtol=1e-9)


def test_stored_energy_is_the_mid_curve_work():
    for d, side, k in ((0.1, BUFFERS, 0), (-0.12, DRAW, pc.T_OFFSET)):
        expected = (1 - side["beta"] / 2) * pc.side_loading_work(abs(d), CPL, 0, k)
        # Same formula: rounding only.
        assert_allclose(pc.coupling_stored_energy(d, CPL, 0), expected, rtol=1e-14)
    assert pc.coupling_stored_energy(0.0, CPL, 0) == 0.0


def test_hysteresis_rate_formula():
    for rate, z in ((0.1, 0.0), (-0.1, 0.0), (0.3, 1.0), (-0.3, -1.0), (0.2, -0.5)):
        expected = (rate - z * abs(rate)) / TRANSITION
        # Same formula: rounding only.
        assert_allclose(pc.hysteresis_rate(rate, z, CPL, 0), expected, rtol=1e-14, atol=1e-14)
    # Saturated states do not move while the deflection keeps going the same way.
    assert pc.hysteresis_rate(0.3, 1.0, CPL, 0) == 0.0
    assert pc.hysteresis_rate(-0.3, -1.0, CPL, 0) == 0.0


def _z_along(d_of_t, d_rate_of_t, t_end, z0=0.0):
    sol = solve_ivp(
        lambda t, z: [pc.hysteresis_rate(d_rate_of_t(t), z[0], CPL, 0)],
        (0, t_end),
        [z0],
        rtol=1e-10,
        atol=1e-12,
        dense_output=True,
        max_step=t_end / 2000,
    )
    return sol


@pytest.mark.parametrize("speed", [0.001, 0.1, 1.0])
def test_z_saturates_after_a_few_transition_strokes_rate_independently(speed):
    """With ḋ > 0 constant, dz/dd = (1 − z)/δ: 1 − z = (1 − z0)·exp(−Δd/δ), whatever ḋ."""
    z0 = -1.0
    strokes = np.array([0.5, 1.0, 3.0, 5.0])
    t = strokes * TRANSITION / speed
    sol = _z_along(lambda t: speed * t, lambda t: speed, t[-1], z0)
    # solve_ivp at rtol 1e-10 on a smooth exponential.
    assert_allclose(sol.sol(t)[0], 1 - (1 - z0) * np.exp(-strokes), rtol=1e-7, atol=1e-8)
    assert sol.sol(t[-1])[0] > 1 - 2 * np.exp(-5.0) - 1e-8


def test_z_stays_within_bounds_under_reversals():
    amplitude, omega = 0.01, 3.0
    sol = _z_along(
        lambda t: amplitude * np.sin(omega * t),
        lambda t: amplitude * omega * np.cos(omega * t),
        10.0,
    )
    z = sol.sol(np.linspace(0, 10, 4001))[0]
    # z obeys ż = (ḋ − z|ḋ|)/δ: |z| ≤ 1 is invariant; allow integrator rounding.
    assert np.all(np.abs(z) <= 1.0 + 1e-9)
    assert z.max() > 0.99 and z.min() < -0.99


def test_the_branch_free_coupling_pass_is_the_coupling_law():
    """The SIMD coupling pass of long trains (sums of clipped ramps, both sides evaluated)
    gives coupling_force's forces (branch by branch) and hysteresis_rate's rates, to
    rounding, across the slack, every branch of both sides and the solid ends, with the
    hysteresis state beyond ±1 and at rest."""
    rng = np.random.default_rng(5)
    count = 4001
    reach = [BUFFERS["slack"] + BUFFERS["stroke"], DRAW["slack"] + DRAW["stroke"]]
    d = rng.uniform(-1.2 * reach[1], 1.2 * reach[0], count)
    d[:5] = [0.0, BUFFERS["slack"], -DRAW["slack"], 1e-12, -1e-12]
    ahead = rng.uniform(0.0, 30.0, count)
    behind = ahead + rng.uniform(-2.0, 2.0, count)
    behind[5] = ahead[5]  # at rest relative to each other
    z = rng.uniform(-1.5, 1.5, count)
    cpl = np.repeat(CPL, count, axis=0)
    forces, rates, changes = np.zeros(count), np.zeros(count), np.zeros(count)
    pc.coupling_pass(d, ahead, behind, z, pc.coupling_table(cpl), forces, rates, changes)
    for j in range(count):
        rate = behind[j] - ahead[j]
        assert rates[j] == rate
        # sums of a few products of O(1e6) N: 1e-12 relative plus 1e-8 N
        expected = pc.coupling_force(d[j], rate, z[j], cpl, j)
        assert_allclose(forces[j], expected, rtol=1e-12, atol=1e-8)
        assert_allclose(changes[j], pc.hysteresis_rate(rate, z[j], cpl, j), rtol=1e-14)
