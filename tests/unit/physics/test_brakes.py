"""Filling diagram and disc brake force (brakewave.physics.brakes), seed eq. (2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from brakewave.components import DiscBrake, Distributor, FillingTable
from brakewave.physics.brakes import (
    brake_gain,
    cylinder_area,
    disc_brake_force,
    filling_table,
    pressure_fraction,
)

# The seed's numbers (seed-model.md, table of eq. 2).
D_CF = 0.245  # m
P_MAX = 3.8e5  # Pa
F_R = 1000.0  # N
R_REG = 1200.0  # N
I_RIG = 2.1
N_CF = 8
R_M = 0.25  # m
D_O = 0.92  # m
ETA = 0.9
MU = 0.35


def _seed_force(p: float) -> float:
    """Seed eq. (2) written out by hand."""
    f_p = math.pi * D_CF**2 * p / 4 - F_R
    c_d = I_RIG * N_CF * 2 * R_M / D_O * ETA
    return max(0.0, f_p - R_REG) * c_d * MU


def _eval(times, fractions, tau):
    t = np.asarray(times, float)[None, :]
    f = np.asarray(fractions, float)[None, :]
    return pressure_fraction(tau, t, f, 0, t.shape[1])


def test_seed_force_by_hand():
    # π·0.245²/4 = 0.047143 m²; ·3.8e5 Pa = 17914.5 N; − 2200 N = 15714.5 N;
    # C_d = 2.1·8·0.5/0.92·0.9 = 8.2174; ·0.35 → 45 196 N.
    assert 45_150 < _seed_force(P_MAX) < 45_250


def test_disc_brake_force_is_seed_eq_2():
    brake = DiscBrake()
    area, gain = cylinder_area(brake), brake_gain(brake)
    # Same formula, different association order: a few ulps.
    assert_allclose(area, math.pi * 0.245**2 / 4, rtol=1e-14)
    assert_allclose(gain, 2.1 * 8 * 2 * 0.25 / 0.92 * 0.9, rtol=1e-14)
    for p in (0.5e5, 1e5, 2e5, P_MAX):
        got = disc_brake_force(p, area, F_R + R_REG, gain, MU)
        # Same formula: rounding only.
        assert_allclose(got, _seed_force(p), rtol=1e-12)


def test_disc_brake_force_zero_below_first_phase_threshold():
    brake = DiscBrake()
    area, gain = cylinder_area(brake), brake_gain(brake)
    threshold = (F_R + R_REG) / area  # ≈ 46.7 kPa, 12.3 % of 3.8 bar
    first_phase = 0.1 * P_MAX
    assert first_phase < threshold
    for p in (0.0, 1e4, first_phase, threshold * (1 - 1e-9)):
        assert disc_brake_force(p, area, F_R + R_REG, gain, MU) == 0.0
    assert disc_brake_force(threshold * 1.01, area, F_R + R_REG, gain, MU) > 0.0


def test_disc_brake_force_is_linear_above_threshold():
    brake = DiscBrake()
    area, gain = cylinder_area(brake), brake_gain(brake)
    p = np.linspace(1e5, P_MAX, 7)
    f = np.array([disc_brake_force(x, area, F_R + R_REG, gain, MU) for x in p])
    slope = np.diff(f) / np.diff(p)
    # Slope is area·C_d·μ exactly; differences of O(1e4) N lose ~1e-12 relative.
    assert_allclose(slope, area * gain * MU, rtol=1e-9)


def test_linear_filling_table():
    d = Distributor(first_phase_fraction=0.1, first_phase_time=0.5, filling_time=4.0)
    times, fractions = filling_table(d)
    assert_allclose(times, [0.0, 0.5, 4.0], rtol=0)  # copied parameters
    assert_allclose(fractions, [0.0, 0.1, 1.0], rtol=0)


def test_linear_filling_values():
    times, fractions = filling_table(Distributor())
    cases = {-1.0: 0.0, 0.0: 0.0, 0.25: 0.05, 0.5: 0.1, 2.25: 0.55, 4.0: 1.0, 100.0: 1.0}
    got = [_eval(times, fractions, t) for t, _ in cases.items()]
    # Linear interpolation on doubles: rounding only.
    assert_allclose(got, list(cases.values()), rtol=1e-12, atol=1e-15)


def test_exponential_filling_follows_its_formula():
    d = Distributor(
        shape="exponential", first_phase_fraction=0.1, first_phase_time=0.5, filling_time=4.0
    )
    times, fractions = filling_table(d)
    assert times[0] == 0.0 and fractions[0] == 0.0
    assert np.all(np.diff(times) > 0) and np.all(np.diff(fractions) > 0)
    tau = (times[1:] - 0.5) / 3.5
    expected = 0.1 + 0.9 * (1 - np.exp(-3 * tau))
    # The module docstring's formula, evaluated at the table's own points: rounding only;
    # the table ends at τ = 3 on the maximum itself (1 − e^(−9) rounded up to 1).
    assert_allclose(fractions[1:-1], expected[:-1], rtol=1e-12)
    assert fractions[-1] == 1.0 and tau[-1] == 3.0
    assert_allclose(_eval(times, fractions, 0.5), 0.1, rtol=1e-12)  # first phase end, exact


def test_exponential_filling_reaches_95_percent_at_filling_time():
    """Distributor docs: ``filling_time`` is "Time from the distributor's start to max_pressure
    (95 % for the exponential shape)"; the exponential rise is "scaled to reach 95 % at
    filling_time" (physics.md §1.4: τ = t_f/3, reaches 95 % at t_f, then keeps approaching
    the maximum)."""
    d = Distributor(shape="exponential", first_phase_time=0.5, filling_time=4.0)
    times, fractions = filling_table(d)
    at_filling_time = _eval(times, fractions, 4.0)
    # 1 − e^(−3) = 0.950; with the first phase folded in, 0.1 + 0.9·0.950 = 0.955: ±1 %.
    assert 0.94 <= at_filling_time <= 0.96


def test_table_filling_is_used_verbatim():
    table = FillingTable(time=[0.0, 0.3, 1.0, 6.0], pressure_fraction=[0.0, 0.15, 0.2, 1.0])
    times, fractions = filling_table(Distributor(table=table))
    assert_allclose(times, table.time, rtol=0)  # copied
    assert_allclose(fractions, table.pressure_fraction, rtol=0)
    # Linear between points, constant after the last: rounding only.
    assert_allclose(_eval(times, fractions, 0.15), 0.075, rtol=1e-12)
    assert_allclose(_eval(times, fractions, 3.5), 0.6, rtol=1e-12)
    assert _eval(times, fractions, 60.0) == 1.0


def test_step_table():
    times, fractions = filling_table(
        Distributor(table=FillingTable(time=[0.0, 1e-9], pressure_fraction=[1.0, 1.0]))
    )
    assert _eval(times, fractions, 0.0) == 0.0
    assert _eval(times, fractions, 1e-12) == 1.0
    assert _eval(times, fractions, 5.0) == 1.0


@pytest.mark.parametrize("tau", [0.1, 0.5, 0.7, 3.0, 9.0])
def test_padded_rows_use_their_own_count(tau):
    """Rows of different lengths share one padded array; each row reads only its points."""
    t = np.array([[0.0, 0.5, 4.0, 0.0, 0.0], [0.0, 0.2, 0.6, 1.0, 8.0]])
    f = np.array([[0.0, 0.1, 1.0, 0.0, 0.0], [0.0, 0.3, 0.4, 0.5, 1.0]])
    # np.interp is the reference linear interpolation: rounding only.
    assert_allclose(
        pressure_fraction(tau, t, f, 0, 3), np.interp(tau, t[0, :3], f[0, :3]), rtol=1e-12
    )
    assert_allclose(pressure_fraction(tau, t, f, 1, 5), np.interp(tau, t[1], f[1]), rtol=1e-12)


def test_filling_continuity_at_breakpoints():
    times, fractions = filling_table(Distributor())
    for b in times:
        below, above = _eval(times, fractions, b - 1e-12), _eval(times, fractions, b + 1e-12)
        # Steepest slope 0.1/0.5 s⁻¹ over 2e-12 s.
        assert abs(above - below) < 1e-11
