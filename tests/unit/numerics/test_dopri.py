"""Dormand–Prince 5(4) coefficients, error norm, step control and dense output
(brakewave.numerics.dopri). Order tests use a plain fixed-step driver written here."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from brakewave.numerics import dopri


def _oscillator(t, y):
    return np.array([y[1], -y[0]])


def _exact(t):
    return np.array([math.cos(t), -math.sin(t)])


def _step(f, t, y, h):
    """One DOPRI5 step: new state, the 7 stages and the error estimate."""
    k = np.zeros((7, y.size))
    k[0] = f(t, y)
    for s in range(1, 7):
        k[s] = f(t + dopri.C[s] * h, y + h * (dopri.A[s, :s] @ k[:s]))
    y1 = y + h * (dopri.B @ k)
    return y1, k, h * (dopri.E @ k)


def _solve(h, t_end=2.0):
    y, t = np.array([1.0, 0.0]), 0.0
    for _ in range(round(t_end / h)):
        y, _, _ = _step(_oscillator, t, y, h)
        t += h
    return y


def test_tableau_consistency():
    # Exact rational coefficients in doubles: rounding only.
    assert_allclose(dopri.A.sum(axis=1), dopri.C, rtol=0, atol=1e-14)
    assert_allclose(dopri.B.sum(), 1.0, atol=1e-15)
    assert_allclose(dopri.E.sum(), 0.0, atol=1e-15)
    assert np.array_equal(dopri.A[6, :6], dopri.B[:6])  # FSAL
    assert dopri.B[6] == 0.0


@pytest.mark.parametrize("q", [1, 2, 3, 4, 5])
def test_quadrature_order_conditions_of_the_fifth_order_weights(q):
    # Σ b_i c_i^(q−1) = 1/q for q ≤ 5 (Hairer et al. I, §II.2): rounding only.
    assert_allclose(np.sum(dopri.B * dopri.C ** (q - 1)), 1.0 / q, rtol=1e-14)


@pytest.mark.parametrize("q", [1, 2, 3, 4])
def test_embedded_fourth_order_weights(q):
    b_hat = dopri.B - dopri.E
    # Σ b̂_i c_i^(q−1) = 1/q for q ≤ 4: rounding only.
    assert_allclose(np.sum(b_hat * dopri.C ** (q - 1)), 1.0 / q, rtol=1e-14)


def test_global_error_is_fifth_order():
    errors = [np.max(np.abs(_solve(h) - _exact(2.0))) for h in (0.2, 0.1, 0.05)]
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    # Fifth order: ratio 2^5 = 32 when h halves; ±15 % for the pre-asymptotic terms.
    assert_allclose(ratios, 32.0, rtol=0.15)


def test_exponential_decay_fifth_order():
    def f(t, y):
        return -y

    errors = []
    for h in (0.1, 0.05, 0.025):
        y, t = np.array([1.0]), 0.0
        for _ in range(round(2.0 / h)):
            y, _, _ = _step(f, t, y, h)
            t += h
        errors.append(abs(y[0] - math.exp(-2.0)))
    # Fifth order: ratio ≈ 32 when h halves; ±15 % for the pre-asymptotic terms.
    assert_allclose(np.array(errors[:-1]) / np.array(errors[1:]), 32.0, rtol=0.15)


def test_error_estimate_is_fifth_order_locally():
    """The embedded estimate is the local error of the 4th-order solution: O(h^5)."""
    est = [
        np.max(np.abs(_step(_oscillator, 0.0, np.array([1.0, 0.0]), h)[2])) for h in (0.4, 0.2, 0.1)
    ]
    # Ratio 2^5 = 32 per halving; ±15 % for higher-order terms.
    assert_allclose(np.array(est[:-1]) / np.array(est[1:]), 32.0, rtol=0.15)


def test_dense_output_endpoints_and_slope():
    h, y0 = 0.3, np.array([1.0, 0.0])
    y1, k, _ = _step(_oscillator, 0.0, y0, h)
    coef = np.zeros((5, 2))
    dopri.dense_coefficients(y0, y1, k, h, coef)
    for i in range(2):
        # The interpolant passes through both step ends: rounding only.
        assert_allclose(dopri.dense_eval(coef, 0.0, i), y0[i], atol=1e-15)
        assert_allclose(dopri.dense_eval(coef, 1.0, i), y1[i], atol=1e-15)
        eps = 1e-6
        slope = (dopri.dense_eval(coef, eps, i) - dopri.dense_eval(coef, 0.0, i)) / (eps * h)
        # Hermite condition y'(t0) = k1; forward difference error O(eps·h·y'') ≈ 1e-6.
        assert_allclose(slope, k[0, i], atol=1e-5)


def test_one_component_of_the_dense_output_is_the_same_polynomial():
    """The driver forms single components (the couplings that reverse within a step) with
    component_coefficients/dense_value: the same numbers as the whole dense output."""
    h, y0 = 0.3, np.array([1.0, 0.0])
    y1, k, _ = _step(_oscillator, 0.0, y0, h)
    coef = np.zeros((5, 2))
    dopri.dense_coefficients(y0, y1, k, h, coef)
    for i in range(2):
        c = dopri.component_coefficients(y0, y1, k, h, i)
        assert np.array_equal(np.array(c), coef[:, i])
        for theta in (0.0, 0.137, 0.5, 1.0):
            assert dopri.dense_value(c, theta) == dopri.dense_eval(coef, theta, i)


def test_dense_output_is_fourth_order():
    """Interpolation error inside one step is O(h^5) (a 4th-order continuous extension)."""
    errors = []
    for h in (0.4, 0.2, 0.1):
        y0 = np.array([1.0, 0.0])
        y1, k, _ = _step(_oscillator, 0.0, y0, h)
        coef = np.zeros((5, 2))
        dopri.dense_coefficients(y0, y1, k, h, coef)
        err = 0.0
        for theta in (0.25, 0.5, 0.75):
            got = np.array([dopri.dense_eval(coef, theta, i) for i in range(2)])
            err = max(err, np.max(np.abs(got - _exact(theta * h))))
        errors.append(err)
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    # Local error h^5 → ratio 32 per halving; accept ≥ 2^4.5 (order at least 4.5 locally).
    assert np.all(ratios > 2**4.5), ratios


def test_error_norm_is_scaled_rms():
    y0 = np.array([1.0, -2.0, 0.0])
    y1 = np.array([1.5, -1.0, 0.0])
    err = np.array([1e-3, -2e-3, 1e-6])
    atol = np.array([1e-6, 1e-6, 1e-6])
    rtol = 1e-3
    scale = atol + rtol * np.maximum(np.abs(y0), np.abs(y1))
    expected = math.sqrt(np.mean((err / scale) ** 2))
    # Same sum: rounding only.
    assert_allclose(dopri.error_norm(y0, y1, err, atol, rtol), expected, rtol=1e-14)
    worst = dopri.worst_component(y0, y1, err, atol, rtol)
    assert worst == int(np.argmax(np.abs(err) / scale)) == 2  # 1e-6 against atol alone


def test_error_norm_names_a_non_finite_component():
    y = np.zeros(4)
    err = np.array([1e-3, np.nan, 1.0, np.nan])
    assert np.isnan(dopri.error_norm(y, y, err, np.full(4, 1e-6), 1e-3))
    assert dopri.worst_component(y, y, err, np.full(4, 1e-6), 1e-3) == 1


def test_step_factor_limits_and_values():
    assert dopri.next_step_factor(0.0, 1e-4, True) == dopri.MAX_FACTOR
    # err = 1 after err = 1: the safety factor alone, 0.9 (Hairer's DOPRI5 controller).
    assert_allclose(dopri.next_step_factor(1.0, 1.0, True), 0.9, rtol=1e-14)
    # A tiny error grows the step by at most MAX_FACTOR.
    assert dopri.next_step_factor(1e-20, 1e-4, True) == pytest.approx(dopri.MAX_FACTOR)
    # A rejected step shrinks, by at most MIN_FACTOR.
    assert dopri.next_step_factor(2.0, 1e-4, False) < 1.0
    assert dopri.next_step_factor(1e12, 1e-4, False) == pytest.approx(dopri.MIN_FACTOR)
    # Rejected, err = 2: 1 / (2^0.17 / 0.9) (exponent 1/5 − 0.75·β).
    assert_allclose(
        dopri.next_step_factor(2.0, 1e-4, False), 0.9 / 2 ** (0.2 - 0.75 * 0.04), rtol=1e-14
    )
    for err in np.logspace(-8, 0, 9):
        fac = dopri.next_step_factor(err, 1e-4, True)
        assert 1 / dopri.MAX_FACTOR <= fac <= dopri.MAX_FACTOR


def test_step_factor_decreases_with_error():
    errs = np.logspace(-6, 0, 13)
    facs = [dopri.next_step_factor(e, 0.5, True) for e in errs]
    assert np.all(np.diff(facs) <= 0)
