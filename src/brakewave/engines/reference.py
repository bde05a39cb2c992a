"""The reference engine: scipy's ``solve_ivp`` (RK45) over the same right-hand side.

Standstill is handled with solve_ivp's terminal events: one per vehicle, the speed of a
moving vehicle (a stop) or the holding margin of a stuck one (a release). At each event the
integration restarts from the event state with the vehicle's mode switched, and with every
other vehicle's whose event falls on the same instant (:func:`_settle`). The run ends at a
standstill once the command changes no brake force any more (``Problem.hold_until``). Peaks
are taken at every accepted step (``sol.t``) and at the events. Slower than the fast engine by
design: it is the yardstick the fast engine is tested against.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from brakewave.engines.common import RawSolution
from brakewave.engines.peaks import (
    COMPRESSION,
    COMPRESSION_DEFLECTION,
    COMPRESSION_TIME,
    PEAK_ROWS,
    TENSION,
    TENSION_DEFLECTION,
    TENSION_TIME,
    raise_deflections,
    raise_peaks,
    record_deflection,
    record_peak,
)
from brakewave.physics.coupling import coupling_force
from brakewave.physics.motion import (
    evaluate_forces,
    evaluate_samples,
    force_buffers,
    holding_margin,
    sliding_rows,
    train_rhs,
)

__all__ = ["run"]

_MAX_STALLED_EVENTS = 1000
"""Events in a row without progress in time before the run fails (as in the fast engine)."""


class _Train:
    """The problem's right-hand side and event functions for solve_ivp."""

    def __init__(self, problem) -> None:
        self.p = problem
        n = problem.n
        self.stuck = np.zeros(n, np.int64)
        self.direction = np.ones(n)
        self.dydt = np.zeros((1, problem.y0.size))
        self.out = force_buffers(n)

    window = (-np.inf, np.inf)
    """The open interval between the corners of the current solve_ivp call: the right-hand
    side takes its time in it, so that a force that jumps at a corner is seen on the side of
    the interval being integrated (at the corner itself a law takes one side, and an RK stage
    there saw the wrong one: a first-order error, 6 mm of a 1.7 km stop)."""

    def rhs(self, t, y):
        low, high = self.window
        t = min(max(t, low), high)
        train_rhs(t, y, self.p.n, self.stuck, self.direction, self.p.model, self.dydt, 0, self.out)
        return self.dydt[0].copy()

    def margin(self, t, y, i):
        evaluate_forces(t, y, self.p.n, self.p.model, self.out)
        return holding_margin(i, self.p.n, self.out, self.p.veh)

    def events(self, t0: float, y0: np.ndarray):
        """The terminal events from (``t0``, ``y0``): a moving vehicle's speed along its
        motion, a stuck one's holding margin. A vehicle freed at ``t0`` starts at speed 0,
        which solve_ivp would take for its stop again at once; its event counts only after
        ``t0`` (the stop that ends a creep is a later root)."""
        n = self.p.n
        after = t0 + 1e-12 * max(1.0, abs(t0))
        out = []
        for i in range(n):
            if self.stuck[i]:

                def event(t, y, i=i):
                    return self.margin(t, y, i)[1]
            elif y0[n + i] == 0.0:

                def event(t, y, i=i, s=self.direction[i]):
                    return s * y[n + i] if t > after else 1.0
            else:

                def event(t, y, i=i, s=self.direction[i]):
                    return s * y[n + i]

            event.terminal = True
            event.direction = -1.0
            out.append(event)
        return out

    def forces(self, t, y):
        """:func:`brakewave.physics.motion.evaluate_samples` at the columns of ``y`` (shape
        (m, k)) with the current modes: (accelerations, coupling forces, ...)."""
        k = t.size
        stuck = np.repeat(self.stuck[None, :], k, axis=0)
        direction = np.repeat(self.direction[None, :], k, axis=0)
        y_rows = np.ascontiguousarray(y.T)
        return evaluate_samples(t, y_rows, stuck, direction, self.p.n, self.p.model)


def _interior_peaks(sol, n, cpl, peaks) -> None:
    """Peaks between accepted steps: where a coupling's deflection rate changes sign, locate
    the instant on the dense output (brentq) and take the force there (ḋ = 0)."""
    rates = sol.y[n + 1 : 2 * n] - sol.y[n : 2 * n - 1]
    steps, couplings = np.nonzero(rates[:, :-1].T * rates[:, 1:].T < 0.0)
    for k, j in zip(steps, couplings, strict=True):

        def rate(t, j=j):
            state = sol.sol(t)
            return state[n + j + 1] - state[n + j]

        a, b = sol.t[k], sol.t[k + 1]
        ends = rate(a), rate(b)
        if ends[0] * ends[1] > 0.0:
            # the dense output's ends differ from the steps' states by rounding (or a segment
            # joins at a stop event): no reversal on it, and the step ends hold the peaks
            continue
        when = a if ends[0] == 0.0 else b if ends[1] == 0.0 else brentq(rate, a, b, xtol=1e-12)
        state = sol.sol(when)
        record_peak(peaks, j, coupling_force(state[1 + j], 0.0, state[2 * n + j], cpl, j), when)
        record_deflection(peaks, j, state[1 + j])


def _switch_mode(train: _Train, index: int, t: float, y: np.ndarray, stop_time) -> None:
    """Apply a stop (vehicle moving) or a release (vehicle stuck) event to vehicle ``index``."""
    n = train.p.n
    if train.stuck[index]:
        net, _ = train.margin(t, y, index)
        train.stuck[index] = 0
        train.direction[index] = 1.0 if net > 0.0 else -1.0
    else:
        y[n + index] = 0.0
        train.stuck[index] = 1
        stop_time[index] = t
        net, margin = train.margin(t, y, index)
        if margin < 0.0:
            train.stuck[index] = 0
            train.direction[index] = 1.0 if net > 0.0 else -1.0


def _settle(train: _Train, t: float, y: np.ndarray, stop_time) -> None:
    """Switch every vehicle whose event falls on the instant ``t`` too: solve_ivp reports the
    first root only, and an event function that starts past its root never fires again (a
    vehicle whose speed had crossed zero ran on backwards, braked the wrong way). Vehicles
    stopping together (their speeds crossed zero at ``t``) are held, held ones that their
    brake no longer holds are freed, until nothing changes."""
    n = train.p.n
    for _ in range(2 * n + 1):
        changed = False
        for i in range(n):
            if not train.stuck[i] and train.direction[i] * y[n + i] < 0.0:  # (a vehicle
                _switch_mode(train, i, t, y, stop_time)  # just freed has v = 0: it stays so)
                changed = True
            elif train.stuck[i] and train.margin(t, y, i)[1] < 0.0:
                _switch_mode(train, i, t, y, stop_time)
                changed = True
        if not changed:
            return


def _rejected(nfev: int, calls: int, accepted: int) -> int:
    """Rejected steps, which solve_ivp does not report, from its evaluation count: RK45 makes
    2 evaluations per call (f at the start and the initial-step estimate) and 6 per attempted
    step (FSAL)."""
    return (nfev - 2 * calls) // 6 - accepted


def run(problem) -> RawSolution:
    """Integrate an assembled :class:`~brakewave.assembly.Problem` with scipy's RK45."""
    p = problem
    n = p.n
    train = _Train(p)
    peaks = np.zeros((PEAK_ROWS, n - 1))
    stop_time = np.full(n, np.nan)
    wsp = p.y0.size > 4 * n + 2  # the train has WSP states
    slides = np.zeros(n, np.int64)
    sliding = np.zeros(n, bool)
    t, y = p.t0, p.y0.copy()
    samples_t, samples_y, samples_s, samples_d = [], [], [], []
    next_out = 0
    accepted = nfev = calls = stalled = 0
    status, failure_component = 1, -1
    while t < p.t_end:
        if accepted >= p.max_steps:
            status = 2
            break
        t_start = t
        ahead = p.corners[p.corners > t + 1e-12 * max(1.0, abs(t))]
        t_bound = min(p.t_end, ahead[0]) if ahead.size else p.t_end
        train.window = (np.nextafter(t, np.inf), np.nextafter(t_bound, -np.inf))
        sol = solve_ivp(
            train.rhs,
            (t, t_bound),
            y,
            method="RK45",
            rtol=p.rtol,
            atol=p.atol,
            events=train.events(t, y),
            dense_output=True,
        )
        nfev += sol.nfev
        calls += 1
        accepted += sol.t.size - 1
        t_stop = sol.t[-1]
        out_times = p.t0 + p.output_step * np.arange(next_out, int(t_stop / p.output_step) + 1)
        out_times = out_times[out_times <= t_stop]
        if out_times.size:
            samples_t.append(out_times)
            samples_y.append(sol.sol(out_times).T)
            samples_s.append(np.repeat(train.stuck[None, :], out_times.size, axis=0))
            samples_d.append(np.repeat(train.direction[None, :], out_times.size, axis=0))
            next_out += out_times.size
        forces = train.forces(sol.t, sol.y)
        raise_peaks(peaks, sol.t, forces[1])
        raise_deflections(peaks, sol.y[1:n].T)
        _interior_peaks(sol, n, p.cpl, peaks)
        if wsp:  # the slides begun at the accepted steps (the first point is the last one's)
            now = sliding_rows(np.ascontiguousarray(sol.y.T), forces[5], forces[6], n, p.veh)
            for row in now[1:] if calls > 1 else now:
                slides += row & ~sliding
                sliding = row
        t, y = t_stop, sol.y[:, -1].copy()
        corner = sol.status == 0 and t_bound < p.t_end  # a corner of the brake forces
        if not corner and sol.status != 1:
            status = 1 if sol.status == 0 else 3
            break
        if not corner:  # an event
            index = next(i for i, e in enumerate(sol.t_events) if e.size)
            t_event = float(sol.t_events[index][0])
            no_progress = t_event <= t_start + 1e-12 * max(1.0, abs(t_start))
            stalled = stalled + 1 if no_progress else 0
            if stalled > _MAX_STALLED_EVENTS:  # stopped and released at the same instant
                status, failure_component = 3, n + index
                break
            t, y = t_event, sol.y_events[index][0].copy()
            _switch_mode(train, index, t, y, stop_time)
        _settle(train, t, y, stop_time)
        raise_peaks(peaks, np.array([t]), train.forces(np.array([t]), y[:, None])[1])
        if train.stuck.all() and t >= p.hold_until:  # held, and no command can free it
            status = 0
            break
    samples_t.append(np.array([t]))
    samples_y.append(y[None, :])
    samples_s.append(train.stuck[None, :].copy())
    samples_d.append(train.direction[None, :].copy())
    times = np.concatenate(samples_t)
    keep = np.concatenate(([True], np.diff(times) > 0))
    return RawSolution(
        t=times[keep],
        y=np.concatenate(samples_y)[keep],
        stuck=np.concatenate(samples_s)[keep].astype(bool),
        direction=np.concatenate(samples_d)[keep],
        max_compression=peaks[COMPRESSION],
        max_compression_time=peaks[COMPRESSION_TIME],
        max_tension=peaks[TENSION],
        max_tension_time=peaks[TENSION_TIME],
        max_compression_deflection=peaks[COMPRESSION_DEFLECTION],
        max_tension_deflection=peaks[TENSION_DEFLECTION],
        stop_time=stop_time,
        slides=slides if wsp else None,
        status=status,
        failure_component=failure_component,
        accepted_steps=accepted,
        rejected_steps=_rejected(nfev, calls, accepted),
        rhs_evaluations=nfev,
        failure_time=t,
    )
