"""The default engine: a compiled DOPRI5 driver with standstill events.

The loop takes adaptive Dormand–Prince steps (:mod:`brakewave.numerics.dopri`) over the train's
right-hand side (:func:`brakewave.physics.motion.train_rhs`); no step crosses a corner of the
brake forces in time (``Problem.corners``): a step that ends on one evaluates its last stages
just before it and the next step starts with an evaluation just after it, so that a force
that jumps there (a filling table that starts above zero, a track brake without a rise time)
is seen on each step's own side (at the corner itself a law takes one side, and a stage there
saw the wrong one: a first-order error, 6 mm of a 1.7 km stop); and a step that would carry
a vehicle with WSP across the edge of a degraded stretch ends just before it
(:func:`_to_next_edge`). After every accepted step it

1. looks for vehicles whose speed crossed zero, and for stuck vehicles whose brake stopped
   holding them; if any, it cuts the step back to the earliest such event (located on the dense
   output) and switches that vehicle's mode: a stopping vehicle gets a speed of exactly zero and
   is held, so standstill is an event, not a smoothed friction law;
2. samples the dense output at the output times;
3. updates the coupling-force peaks at the step's end and, where a deflection rate changed sign
   inside the step, at that instant, and counts the WSP's slides (:func:`_count_slides`).

It ends when every vehicle is stuck and the command changes no brake force any more
(``Problem.hold_until``: a later release may free a held train), or at the time limit.
Compiled functions are cached on disk (:func:`brakewave.numerics.compile.kernel`), so only
the first run of a version on a machine pays for compilation.

The driver exists in three compiled copies of one source (:func:`driver_for` chooses):
:func:`integrate`, whose trial steps evaluate the right-hand side in one pass along the
train; :func:`integrate_long`, whose trial steps evaluate it in SIMD passes
(:func:`brakewave.physics.motion.rhs_passes`), for trains of
:data:`brakewave.physics.motion.PASSES_FROM` vehicles or more; and :func:`integrate_seed`,
with the single pass compiled without the equipment beyond the seed model, for shorter
trains that have none. A machine's first run of each kind compiles its copy (about 20 s).
"""

from __future__ import annotations

import numpy as np

from brakewave.engines.common import RawSolution
from brakewave.engines.peaks import (
    COMPRESSION,
    COMPRESSION_DEFLECTION,
    COMPRESSION_TIME,
    PEAK_ROWS,
    TENSION,
    TENSION_DEFLECTION,
    TENSION_TIME,
    record_deflection,
    record_peak,
)
from brakewave.numerics.compile import kernel, specialised
from brakewave.numerics.dopri import (
    C,
    component_coefficients,
    dense_coefficients,
    dense_eval,
    dense_value,
    error_estimate,
    error_norm,
    next_step_factor,
    stage_state,
    worst_component,
)
from brakewave.physics.coupling import coupling_force
from brakewave.physics.motion import (
    PASSES_FROM,
    SECTION_WIDTH,
    V_ADH_SECTION,
    V_ADH_SECTIONS,
    V_OFFSET,
    V_WSP_UTIL,
    evaluate_forces,
    force_buffers,
    holding_margin,
    passes_work,
    rhs_kernel,
    rhs_kernel_seed,
    rhs_passes,
    sliding_now,
    train_rhs,
    train_rhs_seed,
)

__all__ = ["run"]

_BISECTIONS = 60
_MAX_STALLED_EVENTS = 1000
"""Events in a row without progress in time (a vehicle stopped and released again at the same
instant) before the run fails as a step-size collapse instead of looping."""
_PEAK_BISECTIONS = 20
"""Enough for a peak: near an extremum the force error is quadratic in the time error."""
_EDGE_SHORTFALL = 1e-3
"""A step aimed at the edge of a degraded stretch ends this share of it short of the predicted
crossing (:func:`_to_next_edge`), so that the prediction's error does not carry it across."""
_EDGE_CLOSE = 1e-9
"""[s] A vehicle this close in time to an edge crosses it in an ordinary step."""


@kernel
def _time_to_reach(distance, v, a):
    """Smallest τ > 0 with v·τ + a·τ²/2 = ``distance`` (inf if there is none)."""
    if a == 0.0:
        return distance / v if v != 0.0 and distance / v > 0.0 else np.inf
    disc = v * v + 2.0 * a * distance
    if disc < 0.0:
        return np.inf
    q = -0.5 * (v + np.sqrt(disc)) if v >= 0.0 else -0.5 * (v - np.sqrt(disc))
    # the roots of (a/2)·τ² + v·τ − distance: q / (a/2) and −distance / q (stable forms)
    best = np.inf
    for tau in (q / (0.5 * a), -distance / q if q != 0.0 else np.inf):
        if 0.0 < tau < best:
            best = tau
    return best


@kernel
def _to_next_edge(y, k, n, veh, h):
    """``h``, or less, so that the step ends just before a vehicle limited by its adhesion
    reaches the next edge of a degraded stretch (``[[track.adhesion.sections]]``), predicted
    from the vehicle's speed and its acceleration ``k[0]`` at the step's start. The adhesion
    jumps there; a step across the jump is rejected until it is short, while a step that
    starts at the edge is not (the edges in space play the part of the corners in time)."""
    if y.shape[0] <= 4 * n + 2:  # no vehicle is adhesion-limited
        return h
    position = y[0]
    for i in range(n):
        if i > 0:
            position += y[i]
        if veh[i, V_WSP_UTIL] <= 0.0:
            continue
        place = position - veh[i, V_OFFSET]
        v, a = y[n + i], k[0, n + i]
        reach = abs(v) * h + 0.5 * abs(a) * h * h  # farthest the vehicle can get in h
        for s in range(int(veh[i, V_ADH_SECTIONS])):
            start = veh[i, V_ADH_SECTION + s]
            end = veh[i, V_ADH_SECTION + SECTION_WIDTH + s]
            for edge in (start, end):
                if abs(edge - place) < reach:
                    tau = _time_to_reach(edge - place, v, a)
                    if tau > _EDGE_CLOSE and tau < h:
                        h = tau * (1.0 - _EDGE_SHORTFALL)
    return h


@kernel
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


@kernel
def _first_stop(n, y1, coef, stuck, direction):
    """Index and θ of the earliest vehicle whose speed crossed zero in the step (−1 if none)."""
    first, theta = -1, 2.0
    for i in range(n):
        if not stuck[i] and direction[i] * y1[n + i] <= 0.0:
            th = _zero_crossing(coef, n + i, direction[i])
            if th < theta:
                first, theta = i, th
    return first, theta


@kernel
def _margin_at(theta, t, h, coef, i, n, model, ym, out):
    """Holding margin of stuck vehicle i at θ of the step, from the dense output."""
    for c in range(ym.shape[0]):
        ym[c] = dense_eval(coef, theta, c)
    evaluate_forces(t + theta * h, ym, n, model, out)
    return holding_margin(i, n, out, model[0])[1]


@kernel
def _first_release(t, h, coef, n, stuck, model, ym, out):
    """Index and θ of the earliest stuck vehicle whose brake stops holding it within the step
    (−1 if none). ``out`` holds the forces at the end of the step, and does again on return."""
    first, theta = -1, 2.0
    for i in range(n):
        if not stuck[i] or holding_margin(i, n, out, model[0])[1] >= 0.0:
            continue
        lo, hi = 0.0, 1.0
        for _ in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            if _margin_at(mid, t, h, coef, i, n, model, ym, out) >= 0.0:
                lo = mid
            else:
                hi = mid
        _margin_at(1.0, t, h, coef, i, n, model, ym, out)
        if hi < theta:
            first, theta = i, hi
    return first, theta


@kernel
def _release_held(n, stuck, direction, out, veh):
    """Free the stuck vehicles whose brake cannot hold them; True if any changed."""
    changed = False
    for i in range(n):
        if stuck[i]:
            net, margin = holding_margin(i, n, out, veh)
            if margin < 0.0:
                stuck[i] = 0
                direction[i] = 1.0 if net > 0.0 else -1.0
                changed = True
    return changed


@kernel
def _interior_peaks(t, h, theta_end, y, y_end, y1, k, n, cpl, peaks):
    """Peaks between the ends of a step: where a coupling's deflection rate changes sign
    within the step, its deflection is extreme; locate that instant on the dense output and
    take the force there (the loading curve's extreme, ḋ = 0). The step goes from ``y`` to
    ``y1`` with stages ``k`` and ends at θ = ``theta_end`` in ``y_end``; only the reversing
    couplings' components of the dense output are formed."""
    for j in range(n - 1):
        r0 = y[n + j + 1] - y[n + j]
        r1 = y_end[n + j + 1] - y_end[n + j]
        if r0 * r1 >= 0.0:
            continue
        rear = component_coefficients(y, y1, k, h, n + j + 1)
        front = component_coefficients(y, y1, k, h, n + j)
        lo, hi = 0.0, theta_end
        for _ in range(_PEAK_BISECTIONS):
            mid = 0.5 * (lo + hi)
            rate = dense_value(rear, mid) - dense_value(front, mid)
            if rate * r0 > 0.0:
                lo = mid
            else:
                hi = mid
        d = dense_value(component_coefficients(y, y1, k, h, 1 + j), lo)
        z = dense_value(component_coefficients(y, y1, k, h, 2 * n + j), lo)
        record_peak(peaks, j, coupling_force(d, 0.0, z, cpl, j), t + lo * h)
        record_deflection(peaks, j, d)  # the deflection is extreme there too


@kernel
def _stopping(n, y1, stuck, direction):
    """Whether a moving vehicle's speed crossed zero in the step (:func:`_first_stop`)."""
    for i in range(n):  # noqa: SIM110 (numba compiles no generator expressions)
        if not stuck[i] and direction[i] * y1[n + i] <= 0.0:
            return True
    return False


@kernel
def _releasing(n, stuck, out, veh):
    """Whether a held vehicle's brake no longer holds it at the step's end
    (:func:`_first_release`)."""
    for i in range(n):  # noqa: SIM110 (numba compiles no generator expressions)
        if stuck[i] and holding_margin(i, n, out, veh)[1] < 0.0:
            return True
    return False


@kernel
def _count_slides(n, y, out, veh, sliding, slides):
    """Count each vehicle's slides at the point (t, y) an accepted step or an event reached
    (of a train with WSP states), with ``out`` its forces: a slide begins where
    :func:`sliding_now` turns true. A call of its own, made only for a train with WSP states:
    inlined, or called for every train, it cost the founding case on the driver with all the
    equipment 10 % and 2 % (pairwise)."""
    for i in range(n):
        now = sliding_now(i, n, y, out[4][i], out[5][i], veh)
        if now and not sliding[i]:
            slides[i] += 1
        sliding[i] = now


@kernel
def _end_step_peaks(t, n, y, out, peaks):
    for j in range(n - 1):
        record_peak(peaks, j, out[0][j], t)
        record_deflection(peaks, j, y[1 + j])


def _attempt_source(
    t,
    h,
    y,
    y1,
    err,
    k,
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
    adh,
    vt,
    ct,
    equipped,
    cf,
    bf,
    pf,
    gf,
    uf,
    af,
    work,
    atol,
    rtol,
    t_cap,
):
    """One DOPRI5 trial step from (t, y) with ``k[0]`` = f(t, y): fills ``k``, the new state
    ``y1`` (its forces in ``out``) and the error estimate ``err``; returns the error norm.
    The stages take their time at most ``t_cap`` (just before the corner a step ends on, so
    that a force jumping there is seen on the step's side; ∞ otherwise)."""
    if LONG_TRAIN:  # a constant of each compiled copy (specialised): the other branch is pruned
        for s in range(1, 7):
            stage_state(s, y, k, h, y1)
            rhs_passes(
                min(t + C[s] * h, t_cap), y1, n, stuck, direction, veh, fill_t, fill_f, fill_n,
                cpl, profile_x, profile_g, adh, vt, ct, equipped, k, s, cf, bf, pf, gf, uf, af,
                work
            )  # fmt: skip
    else:
        for s in range(1, 7):
            stage_state(s, y, k, h, y1)
            rhs_kernel(
                min(t + C[s] * h, t_cap), y1, n, stuck, direction, veh, fill_t, fill_f, fill_n,
                cpl, profile_x, profile_g, adh, k, s, cf, bf, pf, gf, uf, af
            )  # fmt: skip
    error_estimate(k, h, err)
    return error_norm(y, y1, err, atol, rtol)


MAX_PREALLOCATED_BYTES = 1 << 26
"""Cap on the output states reserved up front (64 MiB); beyond it the arrays grow by doubling."""


def sample_capacity(t0: float, t_end: float, output_step: float, m: int) -> int:
    """Rows to reserve for the output samples: one per output time up to ``t_end`` and the
    last state, at most :data:`MAX_PREALLOCATED_BYTES` of states of ``m`` components.

    The rows are reserved, not written (``np.empty``): the pages of rows never written are
    never touched, so a long time limit costs address space only. Zero-filled arrays grown by
    doubling from 1024 rows cost the founding case about a fifth of its run time in page
    faults (measured)."""
    rows = int((t_end - t0) / output_step) + 2
    return max(16, min(rows, MAX_PREALLOCATED_BYTES // (8 * m)))


@kernel
def _grow(times, states, stucks, directions):
    """The output sample arrays, doubled in length (the first rows copied)."""
    size = 2 * times.shape[0]
    count = times.shape[0]
    grown_times = np.empty(size)
    grown_states = np.empty((size, states.shape[1]))
    grown_stucks = np.empty((size, stucks.shape[1]), np.int64)
    grown_directions = np.empty((size, directions.shape[1]))
    for r in range(count):  # explicit loops: slice assignment costs seconds of compilation
        grown_times[r] = times[r]
        for c in range(states.shape[1]):
            grown_states[r, c] = states[r, c]
        for c in range(stucks.shape[1]):
            grown_stucks[r, c] = stucks[r, c]
            grown_directions[r, c] = directions[r, c]
    return grown_times, grown_states, grown_stucks, grown_directions


@kernel(inline="always")
def _put_sample(times, states, stucks, directions, row, t, y, stuck, direction):
    """Write one output sample into row ``row`` of the sample arrays."""
    times[row] = t
    for c in range(y.shape[0]):
        states[row, c] = y[c]
    for c in range(stuck.shape[0]):
        stucks[row, c] = stuck[c]
        directions[row, c] = direction[c]


def _integrate_source(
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
    adh,
    vt,
    ct,
    equipped,
    atol,
    rtol,
    output_step,
    max_steps,
    corners,
    hold_until,
    capacity,
):
    """Integrate the train from (t0, y0) until it stops or ``t_end``; see the module doc.
    No step crosses one of the sorted ``corners`` (kinks of the brake forces in time). The
    output arrays start with ``capacity`` rows (:func:`sample_capacity`) and double when full;
    the first ``n_out`` rows are written."""
    model = (veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh)
    m = y0.shape[0]
    k = np.zeros((7, m))
    y = y0.copy()
    y1 = np.zeros(m)
    ym = np.zeros(m)
    sample = np.zeros(m)
    err = np.zeros(m)
    coef = np.zeros((5, m))
    out = force_buffers(n)
    work = passes_work(n)  # used by the copy for long trains only
    stuck = np.zeros(n, np.int64)
    direction = np.ones(n)
    for i in range(n):
        if y[n + i] < 0.0:
            direction[i] = -1.0
    peaks = np.zeros((PEAK_ROWS, max(n - 1, 1)))
    stop_time = np.full(n, np.nan)
    slides = np.zeros(n, np.int64)
    sliding = np.zeros(n, np.bool_)
    wsp_states = m > 4 * n + 2
    times = np.empty(capacity)  # uninitialised: only the rows written are touched
    states = np.empty((capacity, m))
    stucks = np.empty((capacity, n), np.int64)
    directions = np.empty((capacity, n))

    t = t0
    _put_sample(times, states, stucks, directions, 0, t, y, stuck, direction)
    n_out = 1
    next_out = t0 + output_step
    h = 1e-3  # the first trial step (not tied to output_step, so the steps are not either)
    previous_err = 1e-4
    nfev = accepted = rejected = nonfinite = 0
    status = 1
    failure_component = -1
    corner = 0
    stalled = 0
    fresh = True  # k[0] and ``out`` are to be evaluated at (t, y)
    # t is a corner the last step ended on: evaluate just beyond it. So too at the start,
    # where a command at t0 may switch a force on
    on_corner = True
    moved = True  # (t, y) is a new point: record its peaks, release vehicles it frees
    while True:
        # One call site of the right-hand side besides the stages (_attempt): each inlined
        # copy costs seconds of compilation on a cold cache.
        if fresh:
            # just after a corner the forces are those of the step ahead (a jump at the corner
            # is seen on that side); elsewhere at t itself
            t_fresh = np.nextafter(t, np.inf) if on_corner else t
            train_rhs(t_fresh, y, n, stuck, direction, model, k, 0, out)
            nfev += 1
            fresh = False
        if moved:
            _end_step_peaks(t, n, y, out, peaks)
            if SLIDES and wsp_states:  # (SLIDES: False in the seed model's copy, no WSP)
                _count_slides(n, y, out, veh, sliding, slides)
            if _release_held(n, stuck, direction, out, veh):
                fresh = True
                continue
            moved = False
            if stuck.sum() == n and t >= hold_until:  # held, and no command can free it
                status = 0
                break
        if t >= t_end:
            break
        if accepted + rejected >= max_steps:
            status = 2
            break
        h = min(h, t_end - t)
        while corner < corners.shape[0] and corners[corner] <= t + 1e-12 * max(1.0, abs(t)):
            corner += 1
        to_corner = False
        if corner < corners.shape[0] and corners[corner] - t <= h:
            h = corners[corner] - t
            to_corner = True
        shorter = _to_next_edge(y, k, n, veh, h)
        if shorter < h:
            to_corner = False
        h = shorter
        t_cap = np.nextafter(corners[corner], -np.inf) if to_corner else np.inf
        if h < 1e-12 * max(1.0, abs(t)):
            status = 3
            break
        en = _attempt(
            t, h, y, y1, err, k, n, stuck, direction, veh, fill_t, fill_f, fill_n, cpl,
            profile_x, profile_g, adh, vt, ct, equipped, out[0], out[1], out[2], out[3], out[4],
            out[5], work, atol, rtol, t_cap
        )  # fmt: skip
        nfev += 6
        if not np.isfinite(en):
            nonfinite += 1
            rejected += 1
            failure_component = worst_component(y, y1, err, atol, rtol)
            if nonfinite > 50:
                status = 4
                break
            h *= 0.1
            continue
        nonfinite = 0
        if en > 1.0:
            rejected += 1
            failure_component = worst_component(y, y1, err, atol, rtol)
            h *= next_step_factor(en, previous_err, False)
            continue
        accepted += 1
        first = freed = -1
        theta = 1.0
        # The whole dense output only where it is used: an output sample or an event in the
        # step (most steps of a long train have neither).
        if (
            next_out <= t + h
            or _stopping(n, y1, stuck, direction)
            or _releasing(n, stuck, out, veh)
        ):
            dense_coefficients(y, y1, k, h, coef)
            first, theta = _first_stop(n, y1, coef, stuck, direction)
            freed, theta_free = _first_release(t, h, coef, n, stuck, model, ym, out)
            if freed >= 0 and theta_free < theta:
                first, theta = -1, theta_free
            else:
                freed = -1
        event = first >= 0 or freed >= 0
        if event:
            for i in range(m):
                ym[i] = dense_eval(coef, theta, i)
            _interior_peaks(t, h, theta, y, ym, y1, k, n, cpl, peaks)
        else:
            theta = 1.0
            _interior_peaks(t, h, 1.0, y, y1, y1, k, n, cpl, peaks)
        t_new = t + theta * h
        if event and t_new <= t + 1e-12 * max(1.0, abs(t)):
            stalled += 1  # an event at the very start of the step: no progress
            if stalled > _MAX_STALLED_EVENTS:
                status = 3
                failure_component = n + (first if first >= 0 else freed)
                break
        else:
            stalled = 0
        while next_out <= t_new:
            if n_out == times.shape[0]:
                times, states, stucks, directions = _grow(times, states, stucks, directions)
            theta_out = (next_out - t) / h
            for i in range(m):
                sample[i] = dense_eval(coef, theta_out, i)
            _put_sample(
                times, states, stucks, directions, n_out, next_out, sample, stuck, direction
            )
            n_out += 1
            next_out = t0 + n_out * output_step
        t = t_new
        moved = True
        on_corner = False
        if event:
            for i in range(m):
                y[i] = dense_eval(coef, theta, i)
            if first >= 0:
                y[n + first] = 0.0
                stuck[first] = 1
                stop_time[first] = t_new
            fresh = True
        elif to_corner:  # the last stage saw the corner's near side: evaluate anew beyond it
            t = corners[corner]
            on_corner = fresh = True
            for i in range(m):
                y[i] = y1[i]
            h *= next_step_factor(en, previous_err, True)
            previous_err = max(en, 1e-4)
        else:
            for i in range(m):  # the last stage was evaluated here: k[6] and ``out`` (FSAL)
                y[i] = y1[i]
                k[0, i] = k[6, i]
            h *= next_step_factor(en, previous_err, True)
            previous_err = max(en, 1e-4)
    if times[n_out - 1] < t:
        if n_out == times.shape[0]:
            times, states, stucks, directions = _grow(times, states, stucks, directions)
        _put_sample(times, states, stucks, directions, n_out, t, y, stuck, direction)
        n_out += 1
    return (
        times, states, stucks, directions, n_out, peaks, stop_time, status, accepted, rejected,
        nfev, t, failure_component, slides
    )  # fmt: skip


SLIDES = True
"""False in the copy for trains without equipment beyond the seed model, which have no WSP:
the branch that counts the slides at every step is compiled out (the founding case took
1.02–1.04 of the time with it, pairwise; the copy with all the equipment takes 1.018, the
WSP case 1.013, against the code before the slides were counted)."""
LONG_TRAIN = False
"""In the copies of the driver for long trains True: the stages take the right-hand side's
SIMD passes (:func:`brakewave.physics.motion.rhs_passes`, from
:data:`brakewave.physics.motion.PASSES_FROM` vehicles on)."""
_attempt = kernel(inline="always")(_attempt_source)
integrate = kernel(_integrate_source)
integrate.__doc__ = _integrate_source.__doc__
_attempt_long = kernel(inline="always")(
    specialised(_attempt_source, "_attempt_long", LONG_TRAIN=True)
)
integrate_long = kernel(specialised(_integrate_source, "integrate_long", _attempt=_attempt_long))
"""The driver for trains of :data:`brakewave.physics.motion.PASSES_FROM` vehicles or more
(:func:`run` chooses)."""
_attempt_seed = kernel(inline="always")(
    specialised(_attempt_source, "_attempt_seed", rhs_kernel=rhs_kernel_seed)
)
integrate_seed = kernel(
    specialised(
        _integrate_source,
        "integrate_seed",
        _attempt=_attempt_seed,
        train_rhs=train_rhs_seed,
        SLIDES=False,
    )
)
"""The driver for shorter trains none of whose vehicles has brake equipment beyond the seed
model (:func:`brakewave.physics.motion.equipped_vehicles` empty), such as the founding case:
its steps evaluate :func:`brakewave.physics.motion.rhs_kernel_seed`, compiled without that
equipment, which the founding case would otherwise pay for unused (DESIGN.md: ≤ 10 %; it
measured 6–10 % on the AMD EPYC host of 2026-12-17). Events and samples use the full
right-hand side, which gives these trains the same forces."""


_NO_TABLES = (np.zeros((1, 1)), np.zeros((1, 1)), np.zeros(0, np.int64))
"""Stand-ins for :attr:`brakewave.assembly.Problem.passes_tables` in :func:`integrate`,
which does not read them (the tables are worked out for long trains only)."""


def driver_for(problem):
    """The compiled copy of the driver that integrates ``problem``: :func:`integrate_long` for
    a train of :data:`brakewave.physics.motion.PASSES_FROM` vehicles or more,
    :func:`integrate_seed` for a shorter one without equipment beyond the seed model
    (:attr:`brakewave.assembly.Problem.plain`), :func:`integrate` otherwise."""
    if problem.n >= PASSES_FROM:
        return integrate_long
    return integrate_seed if problem.plain else integrate


def run(problem, capacity: int | None = None, driver=None) -> RawSolution:
    """Integrate an assembled :class:`~brakewave.assembly.Problem` with the fast engine.
    ``capacity``: output rows to reserve (default :func:`sample_capacity`); ``driver``: the
    compiled copy of the driver (default :func:`driver_for`; a shorter train may take
    :func:`integrate` in place of :func:`integrate_seed`, as the benchmark does to time the
    equipment compiled in)."""
    p = problem
    if capacity is None:
        capacity = sample_capacity(p.t0, p.t_end, p.output_step, p.y0.size)
    tables = p.passes_tables if p.n >= PASSES_FROM else _NO_TABLES  # (unread by the others)
    (t, y, stuck, direction, n_out, peaks, stop_time, status, accepted, rejected, nfev, t_last,
     failure_component, slides) = (driver or driver_for(p))(
        p.y0, p.t0, p.t_end, p.n, *p.model, *tables, p.atol, p.rtol, p.output_step,
        p.max_steps, p.corners, p.hold_until, capacity
    )  # fmt: skip
    # The rows written, as views: a copy would touch their pages once more, and the rows
    # reserved beyond them were never touched (sample_capacity).
    t, y, stuck, direction = (a[:n_out] for a in (t, y, stuck, direction))
    peaks = peaks[:, : p.n - 1].copy()
    return RawSolution(
        t=t,
        y=y,
        stuck=stuck.astype(bool),
        direction=direction,
        max_compression=peaks[COMPRESSION],
        max_compression_time=peaks[COMPRESSION_TIME],
        max_tension=peaks[TENSION],
        max_tension_time=peaks[TENSION_TIME],
        max_compression_deflection=peaks[COMPRESSION_DEFLECTION],
        max_tension_deflection=peaks[TENSION_DEFLECTION],
        stop_time=stop_time,
        status=int(status),
        accepted_steps=int(accepted),
        rejected_steps=int(rejected),
        rhs_evaluations=int(nfev),
        failure_time=float(t_last),
        failure_component=int(failure_component),
        slides=slides if p.y0.size > 4 * p.n + 2 else None,
    )
