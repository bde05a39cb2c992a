"""The default engine: a compiled DOPRI5 driver with standstill events.

The loop takes adaptive Dormand–Prince steps (:mod:`brakewave.numerics.dopri`) over the train's
right-hand side (:func:`brakewave.physics.motion.train_rhs`). After every accepted step it

1. looks for vehicles whose speed crossed zero and, if any, cuts the step back to the earliest
   crossing (located on the dense output), sets that vehicle's speed to exactly zero and marks it
   stuck: standstill is an event, not a smoothed friction law;
2. frees stuck vehicles whose brake can no longer hold the other forces on them;
3. samples the dense output at the output times and updates the coupling-force peaks.

It ends when every vehicle is stuck or at the time limit. Compiled functions are cached on
disk by numba (``cache=True``), so only the first run on a machine pays for compilation.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from brakewave.engines.common import RawSolution
from brakewave.numerics.dopri import (
    A,
    C,
    E,
    dense_coefficients,
    dense_eval,
    error_norm,
    next_step_factor,
)
from brakewave.physics.coupling import coupling_force
from brakewave.physics.motion import evaluate_forces, holding_margin, train_rhs

__all__ = ["run"]

_BISECTIONS = 60
_PEAK_BISECTIONS = 20
"""Enough for a peak: near an extremum the force error is quadratic in the time error."""


@njit(cache=True, error_model="numpy")
def _grow(samples, width, dtype_like):
    out = np.empty((samples.shape[0] * 2, width), dtype_like.dtype)
    out[: samples.shape[0]] = samples
    return out


@njit(cache=True, error_model="numpy")
def _zero_crossing(coef, index, sign):
    """θ ∈ (0, 1] of the first zero of ``sign · y_index(θ)`` on the dense output (bisection;
    the value is positive at θ = 0 and not positive at θ = 1)."""
    lo, hi = 0.0, 1.0
    for _ in range(_BISECTIONS):
        mid = 0.5 * (lo + hi)
        if sign * dense_eval(coef, mid, index) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


@njit(cache=True, error_model="numpy")
def _update_peaks(t, forces, n_c, max_c, max_c_t, max_t, max_t_t):
    for j in range(n_c):
        if forces[j] > max_c[j]:
            max_c[j] = forces[j]
            max_c_t[j] = t
        if -forces[j] > max_t[j]:
            max_t[j] = -forces[j]
            max_t_t[j] = t


@njit(cache=True, error_model="numpy")
def _release_held(n, stuck, direction, cf, bf, gf):
    """Free the stuck vehicles whose brake cannot hold them; True if any changed."""
    changed = False
    for i in range(n):
        if stuck[i]:
            net, margin = holding_margin(i, n, cf, bf, gf)
            if margin < 0.0:
                stuck[i] = 0
                direction[i] = 1.0 if net > 0.0 else -1.0
                changed = True
    return changed


@njit(cache=True, error_model="numpy")
def _margin_at(
    theta,
    t,
    h,
    coef,
    i,
    n,
    veh,
    fill_t,
    fill_f,
    fill_n,
    cpl,
    profile_x,
    profile_g,
    ym,
    cf,
    bf,
    pf,
    gf,
):
    """Holding margin of stuck vehicle i at θ of the step, from the dense output."""
    for c in range(ym.shape[0]):
        ym[c] = dense_eval(coef, theta, c)
    evaluate_forces(
        t + theta * h, ym, n, veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, cf, bf, pf, gf
    )
    return holding_margin(i, n, cf, bf, gf)[1]


@njit(cache=True, error_model="numpy")
def _first_release(
    t, h, coef, n, stuck, veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, ym, cf, bf, pf, gf
):
    """Index and θ of the earliest stuck vehicle whose brake stops holding it within the step
    (the buffers hold the state at the end of the step; −1 if none)."""
    first, theta = -1, 2.0
    for i in range(n):
        if not stuck[i] or holding_margin(i, n, cf, bf, gf)[1] >= 0.0:
            continue
        lo, hi = 0.0, 1.0
        for _ in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            if (
                _margin_at(
                    mid,
                    t,
                    h,
                    coef,
                    i,
                    n,
                    veh,
                    fill_t,
                    fill_f,
                    fill_n,
                    cpl,
                    profile_x,
                    profile_g,
                    ym,
                    cf,
                    bf,
                    pf,
                    gf,
                )
                >= 0.0
            ):
                lo = mid
            else:
                hi = mid
        _margin_at(
            1.0,
            t,
            h,
            coef,
            i,
            n,
            veh,
            fill_t,
            fill_f,
            fill_n,
            cpl,
            profile_x,
            profile_g,
            ym,
            cf,
            bf,
            pf,
            gf,
        )
        if hi < theta:
            first, theta = i, hi
    return first, theta


@njit(cache=True, error_model="numpy")
def _interior_peaks(t, h, theta_end, y, y_end, coef, n, cpl, max_c, max_c_t, max_t, max_t_t):
    """Peaks between the ends of a step: where a coupling's deflection rate changes sign
    within the step, its deflection is extreme; locate that instant on the dense output and
    take the force there (the loading curve's extreme, ḋ = 0)."""
    for j in range(n - 1):
        r0 = y[n + j + 1] - y[n + j]
        r1 = y_end[n + j + 1] - y_end[n + j]
        if r0 * r1 >= 0.0:
            continue
        lo, hi = 0.0, theta_end
        for _ in range(_PEAK_BISECTIONS):
            mid = 0.5 * (lo + hi)
            rate = dense_eval(coef, mid, n + j + 1) - dense_eval(coef, mid, n + j)
            if rate * r0 > 0.0:
                lo = mid
            else:
                hi = mid
        force = coupling_force(
            dense_eval(coef, lo, 1 + j), 0.0, dense_eval(coef, lo, 2 * n + j), cpl, j
        )
        when = t + lo * h
        if force > max_c[j]:
            max_c[j] = force
            max_c_t[j] = when
        if -force > max_t[j]:
            max_t[j] = -force
            max_t_t[j] = when


@njit(cache=True, error_model="numpy")
def _first_stop(n, y1, coef, stuck, direction):
    """Index and θ of the earliest vehicle whose speed crossed zero in the step (−1 if none)."""
    first, theta = -1, 2.0
    for i in range(n):
        if not stuck[i] and direction[i] * y1[n + i] <= 0.0:
            th = _zero_crossing(coef, n + i, direction[i])
            if th < theta:
                first, theta = i, th
    return first, theta


@njit(cache=True, error_model="numpy")
def integrate(
    y0,
    t0,
    t_end,
    n,
    veh,
    fill_t,
    fill_f,
    fill_n,
    cpl,
    profile_x,
    profile_g,
    atol,
    rtol,
    output_step,
    max_steps,
    corners,
):
    """Integrate the train from (t0, y0) until it stops or ``t_end``; see the module doc.
    No step crosses one of the sorted ``corners`` (kinks of the brake forces in time)."""
    corner = 0
    m = y0.shape[0]
    n_c = n - 1
    k = np.zeros((7, m))
    y = y0.copy()
    y1 = np.zeros(m)
    ym = np.zeros(m)
    err = np.zeros(m)
    coef = np.zeros((5, m))
    cf = np.zeros(max(n_c, 1))
    bf = np.zeros(n)
    pf = np.zeros(n)
    gf = np.zeros(n)
    stuck = np.zeros(n, np.int64)
    direction = np.ones(n)
    for i in range(n):
        if y[n + i] < 0.0:
            direction[i] = -1.0
    max_c = np.zeros(max(n_c, 1))
    max_c_t = np.zeros(max(n_c, 1))
    max_t = np.zeros(max(n_c, 1))
    max_t_t = np.zeros(max(n_c, 1))
    stop_time = np.full(n, np.nan)
    cap = 1024
    out_t = np.zeros((cap, 1))
    out_y = np.zeros((cap, m))
    out_s = np.zeros((cap, n), np.int64)
    out_d = np.zeros((cap, n))
    n_out = 0

    t = t0
    train_rhs(
        t,
        y,
        n,
        stuck,
        direction,
        veh,
        fill_t,
        fill_f,
        fill_n,
        cpl,
        profile_x,
        profile_g,
        k,
        0,
        cf,
        bf,
        pf,
        gf,
    )
    nfev = 1
    _update_peaks(t, cf, n_c, max_c, max_c_t, max_t, max_t_t)
    out_t[0, 0] = t
    out_y[0] = y
    out_s[0] = stuck
    out_d[0] = direction
    n_out = 1
    next_out = t0 + output_step
    h = min(output_step, 1e-3)
    previous_err = 1e-4
    accepted = 0
    rejected = 0
    status = 1
    failure_component = -1
    nonfinite = 0
    while t < t_end:
        if accepted + rejected >= max_steps:
            status = 2
            break
        h = min(h, t_end - t)
        while corner < corners.shape[0] and corners[corner] <= t + 1e-12 * max(1.0, abs(t)):
            corner += 1
        if corner < corners.shape[0]:
            h = min(h, corners[corner] - t)
        if h < 1e-12 * max(1.0, abs(t)):
            status = 3
            break
        for s in range(1, 7):
            for i in range(m):
                acc = 0.0
                for r in range(s):
                    acc += A[s, r] * k[r, i]
                y1[i] = y[i] + h * acc
            train_rhs(
                t + C[s] * h,
                y1,
                n,
                stuck,
                direction,
                veh,
                fill_t,
                fill_f,
                fill_n,
                cpl,
                profile_x,
                profile_g,
                k,
                s,
                cf,
                bf,
                pf,
                gf,
            )
        nfev += 6
        worst, worst_q = 0, -1.0
        for i in range(m):
            acc = 0.0
            for r in range(7):
                acc += E[r] * k[r, i]
            err[i] = h * acc
            q = abs(err[i]) / (atol[i] + rtol * max(abs(y[i]), abs(y1[i])))
            if q > worst_q or q != q:
                worst, worst_q = i, q
        en = error_norm(y, y1, err, atol, rtol)
        if not np.isfinite(en):
            nonfinite += 1
            rejected += 1
            failure_component = worst
            if nonfinite > 50:
                status = 4
                break
            h *= 0.1
            continue
        nonfinite = 0
        if en > 1.0:
            rejected += 1
            failure_component = worst
            h *= next_step_factor(en, previous_err, False)
            continue
        accepted += 1
        dense_coefficients(y, y1, k, h, coef)
        first, theta = _first_stop(n, y1, coef, stuck, direction)
        freed, theta_free = _first_release(
            t,
            h,
            coef,
            n,
            stuck,
            veh,
            fill_t,
            fill_f,
            fill_n,
            cpl,
            profile_x,
            profile_g,
            ym,
            cf,
            bf,
            pf,
            gf,
        )
        if freed >= 0 and theta_free < theta:
            first, theta = -1, theta_free
        else:
            freed = -1
        event = first >= 0 or freed >= 0
        t_new = t + theta * h if event else t + h
        if event:
            for i in range(m):
                ym[i] = dense_eval(coef, theta, i)
            _interior_peaks(t, h, theta, y, ym, coef, n, cpl, max_c, max_c_t, max_t, max_t_t)
        else:
            _interior_peaks(t, h, 1.0, y, y1, coef, n, cpl, max_c, max_c_t, max_t, max_t_t)
        while n_out_needed(next_out, t_new):
            if n_out >= out_t.shape[0]:
                out_t = _grow(out_t, 1, out_t)
                out_y = _grow(out_y, m, out_y)
                out_s = _grow(out_s, n, out_s)
                out_d = _grow(out_d, n, out_d)
            th = (next_out - t) / h
            for i in range(m):
                out_y[n_out, i] = dense_eval(coef, th, i)
            out_t[n_out, 0] = next_out
            out_s[n_out] = stuck
            out_d[n_out] = direction
            n_out += 1
            next_out = t0 + (n_out) * output_step
        if not event:
            t = t_new
            y[:] = y1
            for i in range(m):
                k[0, i] = k[6, i]
            h *= next_step_factor(en, previous_err, True)
            previous_err = max(en, 1e-4)
        else:
            y[:] = ym
            if first >= 0:
                y[n + first] = 0.0
                stuck[first] = 1
                stop_time[first] = t_new
            t = t_new
            train_rhs(
                t,
                y,
                n,
                stuck,
                direction,
                veh,
                fill_t,
                fill_f,
                fill_n,
                cpl,
                profile_x,
                profile_g,
                k,
                0,
                cf,
                bf,
                pf,
                gf,
            )
            nfev += 1
        _update_peaks(t, cf, n_c, max_c, max_c_t, max_t, max_t_t)
        if _release_held(n, stuck, direction, cf, bf, gf):
            train_rhs(
                t,
                y,
                n,
                stuck,
                direction,
                veh,
                fill_t,
                fill_f,
                fill_n,
                cpl,
                profile_x,
                profile_g,
                k,
                0,
                cf,
                bf,
                pf,
                gf,
            )
            nfev += 1
        if stuck.sum() == n:
            status = 0
            break
    if n_out >= out_t.shape[0]:
        out_t = _grow(out_t, 1, out_t)
        out_y = _grow(out_y, m, out_y)
        out_s = _grow(out_s, n, out_s)
        out_d = _grow(out_d, n, out_d)
    if out_t[n_out - 1, 0] < t:
        out_t[n_out, 0] = t
        out_y[n_out] = y
        out_s[n_out] = stuck
        out_d[n_out] = direction
        n_out += 1
    return (
        out_t[:n_out, 0].copy(),
        out_y[:n_out].copy(),
        out_s[:n_out].copy(),
        out_d[:n_out].copy(),
        max_c[:n_c].copy(),
        max_c_t[:n_c].copy(),
        max_t[:n_c].copy(),
        max_t_t[:n_c].copy(),
        stop_time,
        status,
        accepted,
        rejected,
        nfev,
        t,
        failure_component,
    )


@njit(cache=True, error_model="numpy")
def n_out_needed(next_out, t_new):
    """Whether the next output time falls within the step just taken."""
    return next_out <= t_new


def run(problem) -> RawSolution:
    """Integrate an assembled :class:`~brakewave.assembly.Problem` with the fast engine."""
    p = problem
    (
        t,
        y,
        stuck,
        direction,
        max_c,
        max_c_t,
        max_t,
        max_t_t,
        stop_time,
        status,
        accepted,
        rejected,
        nfev,
        t_last,
        failure_component,
    ) = integrate(
        p.y0,
        p.t0,
        p.t_end,
        p.n,
        p.veh,
        p.fill_t,
        p.fill_f,
        p.fill_n,
        p.cpl,
        p.profile_x,
        p.profile_g,
        p.atol,
        p.rtol,
        p.output_step,
        p.max_steps,
        p.corners,
    )
    return RawSolution(
        t=t,
        y=y,
        stuck=stuck.astype(bool),
        direction=direction,
        max_compression=max_c,
        max_compression_time=max_c_t,
        max_tension=max_t,
        max_tension_time=max_t_t,
        stop_time=stop_time,
        status=int(status),
        accepted_steps=int(accepted),
        rejected_steps=int(rejected),
        rhs_evaluations=int(nfev),
        failure_time=float(t_last),
        failure_component=int(failure_component),
    )
