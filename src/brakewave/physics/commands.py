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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Rates", "Target", "pressure_path", "service_target"]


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


def service_target(reduction: float, p_max: float, full: float, minimum: float) -> float:
    """Cylinder pressure [Pa] for a brake-pipe reduction [Pa] (0 if below ``minimum``)."""
    if reduction < minimum:
        return 0.0
    return p_max * min(1.0, reduction / full)


def _rise(t: float, p: float, target: float, rates: Rates, until: float) -> list[tuple]:
    """Points of the rise from p at t towards target, stopping at ``until``."""
    points = []
    for level, rate in (
        (min(target, rates.first_phase_level), rates.first_phase_rate),
        (target, rates.application_rate),
    ):
        if p >= level:
            continue
        reach = t + (level - p) / rate
        if reach >= until:
            return [*points, (until, p + rate * (until - t))]
        t, p = reach, level
        points.append((t, p))
    return points


def _fall(t: float, p: float, target: float, rates: Rates, until: float) -> list[tuple]:
    """Points of the release from p at t towards target, stopping at ``until``."""
    if p <= target:
        return []
    reach = t + (p - target) / rates.release_rate
    if reach >= until:
        return [(until, p - rates.release_rate * (until - t))]
    return [(reach, target)]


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
        goal = command.pressure if command.lowers else max(goal, command.pressure)
        until = targets[k + 1].time if k + 1 < len(targets) else np.inf
        move = _rise if goal > p else _fall
        if t > points[-1][0]:
            points.append((t, p))
        points += move(t, p, goal, rates, until)
    times, pressures = (np.array(column) for column in zip(*points, strict=True))
    keep = np.concatenate(([True], np.diff(times) > 0))
    return times[keep], pressures[keep]


def _pressure_at(points: list[tuple], t: float) -> float:
    """Pressure at t on the path so far (its last value after its end)."""
    times = [q[0] for q in points]
    values = [q[1] for q in points]
    return float(np.interp(t, times, values))
