"""The distributor's response to a schedule of driver's commands: the brake cylinder pressure
of one vehicle as a piecewise-linear function of time.

Each command reaches the vehicle after the pneumatic wave (distance / propagation speed; the
emergency and the service wave travel at their own speeds, physics.md §1.5) or at once with an
EP command, plus the distributor's sensitivity delay. Its target pressure:

- emergency: the maximum pressure p_max (empty/loaded controlled);
- service application by a brake-pipe reduction ΔBP: ``p = p_max · min(1, ΔBP / ΔBP_full)``,
  ΔBP_full = 1.5 bar (full service, physics.md §1.1; p = 2.53·ΔBP for p_max = 3.8 bar,
  physics.md §1.2). A reduction below the minimum effective one (0.3 bar, physics.md §1.1) or a
  drop slower than the insensitivity limit (0.3 bar in 60 s, physics.md §1.6) does not brake.
  A service step never lowers the pressure (graduated application);
- release: to the pressure of the reduction that remains (0 = full release).

The cylinder moves towards each target with the rates of the filling diagram: the first phase
(φ_1·p_max in t_1) while below φ_1·p_max, then the linear rise (p_max − φ_1·p_max)/(t_f − t_1);
it releases at p_max / t_release (physics.md §1.3). A new command interrupts the movement.

A service step with a brake-pipe drop ``rate`` r (fast enough to pass the insensitivity limit)
reduces the pipe gradually, ΔBP(t) = ΔBP_0 + r·(t − t_0) up to the step's reduction. The
distributor responds once ΔBP reaches the minimum reduction, and the cylinder then follows the
moving target p(ΔBP(t)) (slope p_max·r/ΔBP_full) wherever its filling rates can keep up, and
fills at those rates where they cannot (:func:`_follow`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "RUNNING_PRESSURE",
    "Rates",
    "Target",
    "brake_pipe_pressure",
    "pipe_course",
    "pipe_reductions",
    "pressure_path",
    "service_target",
]


@dataclass(frozen=True)
class Rates:
    """Pressure rates of one distributor [Pa/s] and the first-phase level [Pa]."""

    first_phase_level: float
    first_phase_rate: float
    application_rate: float
    release_rate: float


@dataclass(frozen=True)
class Target:
    """A command as the vehicle receives it: when [s], which pressure [Pa], and whether it may
    lower the pressure (releases) or only raise it (applications)."""

    time: float
    pressure: float
    lowers: bool
    ramp: float = math.inf
    """[Pa/s] A gradual application: the target follows the line ``start`` + ``ramp``·(t −
    ``time``) up to ``pressure`` from ``onset`` on (inf: the target is ``pressure`` at once)."""
    start: float = 0.0
    """[Pa] The line's value at ``time`` (below the first response while the pipe has not yet
    dropped the minimum reduction)."""
    onset: float = -math.inf
    """[s] When the distributor responds to a gradual application (the pipe has dropped the
    minimum reduction); the goal stays where it was until then."""

    def goal(self, floor: float) -> tuple[float, ...]:
        """The target as a line over time, never below ``floor`` (the goal so far):
        (value at ``time``, slope [Pa/s], cap, ``time``, onset)."""
        cap = max(floor, self.pressure)
        if math.isinf(self.ramp):
            return cap, 0.0, cap, self.time, self.time
        return self.start, self.ramp, cap, self.time, max(self.time, self.onset)


RUNNING_PRESSURE = 5.0e5
"""[Pa] The brake pipe's running (release) pressure, 5.0 bar (UIC 541-03, physics.md §1.1 [C])."""


def _along(segment: tuple[float, float, float, float], t):
    """The reduction [Pa] of a segment (t0, r0, rate, r1) of :func:`pipe_course` at time
    ``t`` ≥ t0 (a float or an array)."""
    t0, r0, rate, r1 = segment
    return np.minimum(r1, r0 + rate * (t - t0)) if rate > 0.0 else r0 + 0.0 * t


def pipe_course(steps) -> list[tuple[float, float, float, float]]:
    """The brake-pipe reduction at the driver's valve, one segment (t0, r0, rate, r1) per step
    of a schedule: from the step's time t0 on, until the next step, r0 rising at ``rate``
    [Pa/s] up to r1 (both inf once an emergency has vented the pipe). A service step with a
    ``rate`` drops the pipe gradually from where it was to its reduction, one without at once
    (never lowering it); a release sets the reduction that remains."""
    course = []
    segment = (0.0, 0.0, 0.0, 0.0)
    for step in steps:
        now = float(_along(segment, step.time))
        if step.action == "emergency":
            segment = (step.time, math.inf, 0.0, math.inf)
        elif step.action == "release":
            segment = (step.time, step.reduction, 0.0, step.reduction)
        elif step.rate is None:
            segment = (step.time, max(now, step.reduction), 0.0, max(now, step.reduction))
        else:
            segment = (step.time, now, step.rate, max(now, step.reduction))
        course.append(segment)
    return course


def pipe_reductions(steps) -> list[float]:
    """The brake-pipe reduction [Pa] at the driver's valve when each step of a schedule comes,
    before it acts (inf once an emergency has vented the pipe; :func:`pipe_course`)."""
    course = pipe_course(steps)
    return [float(_along(course[k - 1], step.time)) if k else 0.0 for k, step in enumerate(steps)]


def brake_pipe_pressure(
    times: np.ndarray,
    steps,
    emergency_delays: np.ndarray,
    service_delays: np.ndarray,
    running: float = RUNNING_PRESSURE,
) -> np.ndarray:
    """The brake-pipe pressure [Pa] at each vehicle (columns) at ``times`` (rows), as the
    distributors see the command: the running pressure less the reduction at the driver's
    valve (:func:`pipe_course`), each step's course reaching the vehicle after its wave's delay
    (``emergency_delays`` for an emergency, ``service_delays`` for a service step or a
    release; with an EP command both are the EP delay); a step that a later one overtakes on
    its way never arrives (as for the distributor), and the pipe is at 0 once an emergency has
    vented it. The model of the wave is a pure delay (physics.md §1.5): each drop arrives as
    it left the valve, a gradual one as a ramp, a step at once; a real pipe's pressure falls
    more gradually along the train."""
    times = np.asarray(times, dtype=float)
    course = pipe_course(steps)
    out = np.empty((times.size, len(emergency_delays)))
    for i in range(out.shape[1]):
        delays = [
            emergency_delays[i] if step.action == "emergency" else service_delays[i]
            for step in steps
        ]
        arrivals = [step.time + d for step, d in zip(steps, delays, strict=True)]
        kept = [k for k in range(len(steps)) if all(arrivals[k] < a for a in arrivals[k + 1 :])]
        reduction = np.zeros(times.size)
        for j, k in enumerate(kept):
            end = arrivals[kept[j + 1]] if j + 1 < len(kept) else math.inf
            here = (times >= arrivals[k]) & (times < end)
            reduction[here] = _along(course[k], times[here] - delays[k])
        out[:, i] = np.maximum(running - reduction, 0.0)
    return out


def service_target(reduction: float, p_max: float, full: float, minimum: float) -> float:
    """Cylinder pressure [Pa] for a brake-pipe reduction [Pa] (0 if below ``minimum``)."""
    if reduction < minimum:
        return 0.0
    return p_max * min(1.0, reduction / full)


def _fall(t: float, p: float, target: float, rates: Rates, until: float) -> list[tuple]:
    """Points of the release from p at t towards target, stopping at ``until``."""
    if p <= target:
        return []
    reach = t + (p - target) / rates.release_rate
    if reach >= until:
        return [(until, p - rates.release_rate * (until - t))]
    return [(reach, target)]


def _goal_at(goal: tuple[float, ...], floor: float, t: float) -> float:
    """Value of a goal line of :meth:`Target.goal` at time t (≥ its start)."""
    value, slope, cap, start, onset = goal
    if t < onset:
        return floor
    return min(cap, max(floor, value + slope * (t - start)))


def _follow(t, p, goal, floor, rates: Rates, until: float) -> list[tuple]:
    """Points of the rise from p at t behind a goal (:meth:`Target.goal`; a constant one
    too): at the filling rates while below it, along it where they can keep up, stopping at
    ``until``."""
    value, slope, cap, start, onset = goal
    points = []
    for _ in range(16):  # a handful of events: first phase, catching up, the goal's corners
        g = _goal_at(goal, floor, t)
        if p >= cap or t >= until:
            break
        ramp_value = value + slope * (t - start)
        g_slope = slope if t >= onset and floor <= ramp_value < cap else 0.0
        fill = rates.first_phase_rate if p < rates.first_phase_level else rates.application_rate
        on_goal = p >= g - 1e-9 * cap
        rate = g_slope if on_goal and g_slope <= fill else fill
        events = [until - t]
        if onset > t:
            events.append(onset - t)
        if slope > 0.0:
            for corner in (start + (floor - value) / slope, start + (cap - value) / slope):
                if corner > t:
                    events.append(corner - t)
        if p < rates.first_phase_level and rate > 0.0:
            events.append((rates.first_phase_level - p) / rate)
        catch = (g - p) / (rate - g_slope) if not on_goal and rate > g_slope else math.inf
        dt = min(*events, catch)
        if math.isinf(dt):
            break  # resting on a constant goal
        t = t + dt
        # along the goal while on it and moving with it; a goal that does not move (as
        # before the onset, where it is the floor) leaves p where it is: taking the goal's
        # value at the interval's end instead drew a line from the floor up to the onset
        # (2026-12-18: a 1 bar drop at 0.02 bar/s braked from the first second, 15 s before
        # the pipe had dropped the minimum reduction)
        tracking = dt == catch or (on_goal and rate == g_slope and g_slope > 0.0)
        p = _goal_at(goal, floor, t) if tracking else p + rate * dt
        p = cap if p >= cap - 1e-9 * cap else p  # reached (up to rounding)
        points.append((t, p))
    return points


def pressure_path(targets: list[Target], rates: Rates) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints (times [s], pressures [Pa]) of the cylinder pressure under ``targets``
    (sorted by time); 0 before the first and constant after the last breakpoint."""
    targets = sorted(targets, key=lambda c: c.time)
    points = [(targets[0].time, 0.0)]
    goal = 0.0
    for k, command in enumerate(targets):
        t, p = points[-1][0], points[-1][1]
        t = max(t, command.time)
        p = _pressure_at(points, t)
        until = targets[k + 1].time if k + 1 < len(targets) else np.inf
        if t > points[-1][0]:
            points.append((t, p))
        if not command.lowers and not math.isinf(command.ramp):
            line = command.goal(goal)
            points += _follow(t, p, line, goal, rates, until)
            goal = _goal_at(line, goal, until) if not math.isinf(until) else line[2]
            continue
        goal = command.pressure if command.lowers else max(goal, command.pressure)
        if goal > p:  # towards a constant goal: the same rise
            points += _follow(t, p, (goal, 0.0, goal, t, t), goal, rates, until)
        else:
            points += _fall(t, p, goal, rates, until)
    times, pressures = (np.array(column) for column in zip(*points, strict=True))
    keep = np.concatenate(([True], np.diff(times) > 0))
    return times[keep], pressures[keep]


def _pressure_at(points: list[tuple], t: float) -> float:
    """Pressure at t on the path so far (its last value after its end)."""
    times = [q[0] for q in points]
    values = [q[1] for q in points]
    return float(np.interp(t, times, values))
