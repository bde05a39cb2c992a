"""A multirate prototype measured against one step size (README, "Speed"; not part of the package).

    python benchmarks/multirate_prototype.py                  # 200 coaches, first 30 s
    python benchmarks/multirate_prototype.py --vehicles 50 --pad 1 --threshold 4

The benchmark train of ``run_benchmarks.py`` (library coaches from 250 km/h, resistance off,
level track) over its first seconds, before any vehicle stops, with the seed model's physics
(the package's coupling, filling-diagram and disc-brake laws) in a state of deflections,
speeds and hysteresis states only. Two integrators over it:

* one step size: DOPRI5 with the PI controller and the RMS error norm, as the fast engine;
* two levels (the recursive-refinement idea of V. Savcenco, W. Hundsdorfer and J. G. Verwer,
  "A multirate time stepping strategy for stiff ODEs", BIT 47 (2007) 137–155, with one level
  of refinement): a DOPRI5 step of the whole train; if it fails, the vehicles whose speed,
  and the couplings whose deflection or hysteresis state, has a scaled error above
  ``--threshold``, widened by ``--pad`` vehicles on either side, form windows; if the windows
  hold at most ``--share`` of the train and the rest passes the RMS test, the rest is
  accepted and every window is integrated again over the step with its own adaptive DOPRI5
  steps (RMS norm over the window), the speeds of the vehicles just outside it interpolated
  from the whole-train step's dense output.

It prints, for each, the vehicle-evaluations of the right-hand side (a whole-train evaluation
counts n), the steps, the wall time, and the errors at the end against the one-step-size
integrator at 1/1000 of the tolerance: speeds, and the peak compression and tension of every
coupling (taken at step ends), relative to the train's largest. Nothing here is a test.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_benchmarks import long_train

from brakewave.assembly import assemble
from brakewave.numerics.dopri import A, C, E, component_coefficients, dense_value
from brakewave.physics import motion as pm
from brakewave.physics.brakes import disc_brake_force, pressure_fraction
from brakewave.physics.coupling import coupling_force, hysteresis_rate

jit = numba.njit(fastmath={"nsz"}, error_model="numpy", cache=True)
V_START, V_PMAX, V_INERTIA = pm.V_START, pm.V_PMAX, pm.V_INERTIA
V_AREA, V_OPPOSING, V_GAIN, V_FRICTION = pm.V_AREA, pm.V_OPPOSING, pm.V_GAIN, pm.V_FRICTION


@jit
def rhs_window(t, y, n, a, b, v_left, v_right, veh, fill_t, fill_f, fill_n, cpl, force, dydt):
    """dy/dt of vehicles a … b and the couplings touching them; state layout: deflections
    d_0 … d_(n−2), speeds v_0 … v_(n−1), hysteresis states z_0 … z_(n−2). ``v_left`` and
    ``v_right`` are the speeds of vehicles a − 1 and b + 1 (outside the window)."""
    for j in range(max(a - 1, 0), min(b, n - 2) + 1):
        front = y[n - 1 + j] if j >= a else v_left
        rear = y[n + j] if j + 1 <= b else v_right
        rate = rear - front
        force[j] = coupling_force(y[j], rate, y[2 * n - 1 + j], cpl, j)
        dydt[j] = rate
        dydt[2 * n - 1 + j] = hysteresis_rate(rate, y[2 * n - 1 + j], cpl, j)
    for i in range(a, b + 1):
        p = veh[i, V_PMAX] * pressure_fraction(t - veh[i, V_START], fill_t, fill_f, i, fill_n[i])
        net = -disc_brake_force(
            p, veh[i, V_AREA], veh[i, V_OPPOSING], veh[i, V_GAIN], veh[i, V_FRICTION]
        )
        if i < n - 1:
            net += force[i]
        if i > 0:
            net -= force[i - 1]
        dydt[n - 1 + i] = net / veh[i, V_INERTIA]


@jit
def window_components(n, a, b, out):
    """Indices of the state components of window a … b into ``out``; returns their number."""
    count = 0
    for j in range(max(a - 1, 0), min(b, n - 2) + 1):
        out[count], out[count + 1] = j, 2 * n - 1 + j
        count += 2
    for i in range(a, b + 1):
        out[count] = n - 1 + i
        count += 1
    return count


@jit
def dopri_step(t, h, y, k, stage_y, y1, err, index, count, n, a, b, edges, model, force):
    """One DOPRI5 step of the components ``index[:count]`` of window a … b; ``k[0]`` holds
    dy/dt at (t, y). ``edges`` = (left?, right?, their dense-output coefficients, t0, h0)."""
    veh, fill_t, fill_f, fill_n, cpl = model
    has_left, has_right, c_left, c_right, t0, h0 = edges
    for s in range(1, 7):
        for c in range(count):
            i = index[c]
            acc = 0.0
            for r in range(s):
                acc += A[s, r] * k[r, i]
            stage_y[i] = y[i] + h * acc
        ts = t + C[s] * h
        theta = (ts - t0) / h0
        v_left = dense_value((c_left[0], c_left[1], c_left[2], c_left[3], c_left[4]), theta)
        v_right = dense_value((c_right[0], c_right[1], c_right[2], c_right[3], c_right[4]), theta)
        v_left = v_left if has_left else 0.0
        v_right = v_right if has_right else 0.0
        rhs_window(
            ts, stage_y, n, a, b, v_left, v_right, veh, fill_t, fill_f, fill_n, cpl, force, k[s]
        )
    for c in range(count):
        i = index[c]
        y1[i] = stage_y[i]
        e = 0.0
        for r in range(7):
            e += E[r] * k[r, i]
        err[i] = h * e


@jit
def scaled(err, y0, y1, atol, rtol, i):
    return abs(err[i]) / (atol[i] + rtol * max(abs(y0[i]), abs(y1[i])))


@jit
def integrate(t_end, y0, n, atol, rtol, model, corners, multirate, pad, share, threshold):
    """Returns (y, peak compression, peak tension, vehicle-evaluations, steps, rejected,
    window steps, window rejections, refined steps, mean vehicles per refined step)."""
    m = y0.shape[0]
    y, k, stage_y, y1, err = y0.copy(), np.zeros((7, m)), np.zeros(m), np.zeros(m), np.zeros(m)
    yw, kw, yw1, errw = np.zeros(m), np.zeros((7, m)), np.zeros(m), np.zeros(m)
    force, index_all, index_w = np.zeros(n), np.zeros(m, np.int64), np.zeros(m, np.int64)
    count_all = window_components(n, 0, n - 1, index_all)
    none = (False, False, np.zeros(5), np.zeros(5), 0.0, 1.0)
    veh, fill_t, fill_f, fill_n, cpl = model
    peak_c, peak_t = np.zeros(n - 1), np.zeros(n - 1)
    bad, active = np.zeros(n, np.int64), np.zeros(n, np.int64)
    t, h, previous = 0.0, 1e-3, 1e-4
    evals = steps = rejected = w_steps = w_rejected = refined = active_sum = corner = 0
    rhs_window(t, y, n, 0, n - 1, 0.0, 0.0, veh, fill_t, fill_f, fill_n, cpl, force, k[0])
    while t < t_end:
        while corner < corners.shape[0] and corners[corner] <= t + 1e-12:
            corner += 1
        stop = t_end if corner >= corners.shape[0] else min(t_end, corners[corner])
        at_stop = t + h >= stop
        if at_stop:
            h = stop - t
        dopri_step(
            t, h, y, k, stage_y, y1, err, index_all, count_all, n, 0, n - 1, none, model, force
        )
        evals += 6 * n
        total = 0.0
        for c in range(count_all):
            total += scaled(err, y, y1, atol, rtol, index_all[c]) ** 2
        q = np.sqrt(total / count_all)
        n_active = 0
        accept = q <= 1.0
        if not accept and multirate:
            bad[:] = 0
            active[:] = 0
            for j in range(n - 1):
                if (
                    max(
                        scaled(err, y, y1, atol, rtol, j),
                        scaled(err, y, y1, atol, rtol, 2 * n - 1 + j),
                    )
                    > threshold
                ):
                    bad[j] = bad[j + 1] = 1
            for i in range(n):
                if scaled(err, y, y1, atol, rtol, n - 1 + i) > threshold:
                    bad[i] = 1
            for i in range(n):
                if bad[i]:
                    active[max(0, i - pad) : min(n, i + pad + 1)] = 1
            n_active = active.sum()
            if n_active <= share * n:  # the rest must pass on its own
                total, count = 0.0, 0
                for j in range(n - 1):
                    if active[j] == 0 and active[j + 1] == 0:
                        total += scaled(err, y, y1, atol, rtol, j) ** 2
                        total += scaled(err, y, y1, atol, rtol, 2 * n - 1 + j) ** 2
                        count += 2
                for i in range(n):
                    if active[i] == 0:
                        total += scaled(err, y, y1, atol, rtol, n - 1 + i) ** 2
                        count += 1
                rest = np.sqrt(total / max(count, 1))
                if rest <= 1.0:
                    accept, q = True, rest
        if not accept:
            rejected += 1
            h *= min(1.0, max(0.2, 0.9 * q**-0.2))
            continue
        steps += 1
        if n_active > 0:
            refined += 1
            active_sum += n_active
            i = 0
            while i < n:
                if active[i] == 0:
                    i += 1
                    continue
                a = i
                while i < n and active[i]:
                    i += 1
                b = i - 1
                count = window_components(n, a, b, index_w)
                c_left, c_right = np.zeros(5), np.zeros(5)
                if a > 0:  # the speed of vehicle a − 1 over the step
                    c = component_coefficients(y, y1, k, h, n - 2 + a)
                    c_left[0], c_left[1], c_left[2], c_left[3], c_left[4] = c
                if b < n - 1:  # and of vehicle b + 1
                    c = component_coefficients(y, y1, k, h, n + b)
                    c_right[0], c_right[1], c_right[2], c_right[3], c_right[4] = c
                edges = (a > 0, b < n - 1, c_left, c_right, t, h)
                for c in range(count):
                    yw[index_w[c]] = y[index_w[c]]
                tw, hw, t_stop = t, 0.5 * h, t + h
                rhs_window(
                    tw,
                    yw,
                    n,
                    a,
                    b,
                    c_left[0],
                    c_right[0],
                    veh,
                    fill_t,
                    fill_f,
                    fill_n,
                    cpl,
                    force,
                    kw[0],
                )
                evals += b - a + 1
                while tw < t_stop - 1e-14 * t_stop:
                    hw = min(hw, t_stop - tw)
                    dopri_step(
                        tw,
                        hw,
                        yw,
                        kw,
                        stage_y,
                        yw1,
                        errw,
                        index_w,
                        count,
                        n,
                        a,
                        b,
                        edges,
                        model,
                        force,
                    )
                    evals += 6 * (b - a + 1)
                    total = 0.0
                    for c in range(count):
                        total += scaled(errw, yw, yw1, atol, rtol, index_w[c]) ** 2
                    qw = np.sqrt(total / count)
                    if qw <= 1.0:
                        w_steps += 1
                        tw += hw
                        for c in range(count):
                            yw[index_w[c]] = yw1[index_w[c]]
                            kw[0, index_w[c]] = kw[6, index_w[c]]
                        for j in range(max(a - 1, 0), min(b, n - 2) + 1):
                            peak_c[j] = max(peak_c[j], force[j])
                            peak_t[j] = max(peak_t[j], -force[j])
                        hw *= min(5.0, max(0.2, 0.9 * max(qw, 1e-10) ** -0.2))
                    else:
                        w_rejected += 1
                        hw *= max(0.2, 0.9 * qw**-0.2)
                for c in range(count):
                    y1[index_w[c]] = yw[index_w[c]]
        for c in range(count_all):
            y[index_all[c]] = y1[index_all[c]]
        t = stop if at_stop else t + h
        if n_active > 0:  # the last stage no longer matches the new state
            rhs_window(t, y, n, 0, n - 1, 0.0, 0.0, veh, fill_t, fill_f, fill_n, cpl, force, k[0])
            evals += n
        else:
            for c in range(count_all):
                k[0, index_all[c]] = k[6, index_all[c]]
        for j in range(n - 1):
            peak_c[j] = max(peak_c[j], force[j])
            peak_t[j] = max(peak_t[j], -force[j])
        h *= min(10.0, max(0.2, 0.9 * max(q, 1e-10) ** -0.17 * previous**0.04))
        previous = max(q, 1e-4)
    mean_active = active_sum / max(refined, 1)
    return y, peak_c, peak_t, evals, steps, rejected, w_steps, w_rejected, refined, mean_active


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vehicles", type=int, default=200)
    parser.add_argument("--duration", type=float, default=30.0, help="simulated time [s]")
    parser.add_argument("--pad", type=int, default=2, help="vehicles added on either side")
    parser.add_argument("--share", type=float, default=0.5, help="largest share in windows")
    parser.add_argument("--threshold", type=float, default=1.0, help="scaled error marking")
    args = parser.parse_args()
    n = args.vehicles
    p = assemble(long_train(n))
    veh, fill_t, fill_f, fill_n, cpl = p.model[:5]
    model = (veh, fill_t, fill_f, fill_n, cpl)
    parts = (slice(1, n), slice(n, 2 * n), slice(2 * n, 3 * n - 1))  # d, v, z of the engine
    y0 = np.concatenate([p.y0[s] for s in parts])
    atol = np.concatenate([p.atol[s] for s in parts])
    corners = np.asarray(p.corners, float)

    def run(multirate, scale=1.0):
        return integrate(
            args.duration, y0, n, atol * scale, p.rtol * scale, model, corners, multirate,
            args.pad, args.share, args.threshold,
        )  # fmt: skip

    reference = run(False, 1e-3)
    speeds = slice(n - 1, 2 * n - 1)
    print(f"{n} coaches, first {args.duration:g} s, tolerance {p.rtol:g}")
    for multirate in (False, True):
        run(multirate)  # compile or load, warm up
        start = time.perf_counter()
        out = run(multirate)
        wall = time.perf_counter() - start
        y, peak_c, peak_t, evals, steps, rejected, w_steps, w_rejected, refined, mean = out
        dv = np.max(np.abs(y[speeds] - reference[0][speeds]))
        ec = np.max(np.abs(peak_c - reference[1])) / reference[1].max()
        et = np.max(np.abs(peak_t - reference[2])) / reference[2].max()
        name = "two levels" if multirate else "one step size"
        print(
            f"{name:14s} vehicle-evaluations {evals:>11,d}  steps {steps:,d} (+{rejected:,d}"
            f" rejected)  window steps {w_steps:,d} (+{w_rejected:,d})  refined {refined:,d}"
            f" holding {mean:.1f} vehicles  wall {wall:.3f} s | errors: speed {dv:.1e} m/s,"
            f" peak compression {ec:.1e}, peak tension {et:.1e}"
        )


if __name__ == "__main__":
    main()
