"""Derived results: stopping distance and time, peak coupling forces, braking phases and the
energy audit. Pure functions of the engine's output and the assembled problem."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from brakewave.assembly import Problem
from brakewave.engines.common import RawSolution
from brakewave.engines.peaks import raise_peaks
from brakewave.physics import coupling as pc
from brakewave.physics.brakes import brake_onset_times
from brakewave.physics.coupling import coupling_stored_energy
from brakewave.physics.motion import vehicle_positions

__all__ = [
    "ONSET_SHARE",
    "Metrics",
    "brake_effective_times",
    "compute_metrics",
    "energy_audit",
    "onset_end",
    "solid_couplings",
    "stroke_used",
]


ONSET_SHARE = 0.6
"""The onset of braking gets a figure of its own (``coupling_forces_onset.png``, the report's
first coupling-force chart) only when it covers less than this share of the run (slow G
brakes and schedules of several commands have no short onset)."""


def onset_end(run_end: float, all_forces_equal_time: float | None) -> float:
    """End of the "onset of braking" window shown by the figures and the report [s]: twice
    the time at which all brake forces are equal (by then the train has run in and its
    couplings carry their quasi-static share), at least 5 s, at most ``run_end``."""
    equal = all_forces_equal_time
    equal = 0.0 if equal is None or not np.isfinite(equal) else float(equal)
    return min(float(run_end), max(2.0 * equal, 5.0))


@dataclass(frozen=True)
class Metrics:
    """Metrics of one run (SI units; coupling j at index j − 1; tension as magnitudes).

    Stopping distances and times are counted from the brake command; every other time is a
    time of the run, on the clock of ``Result.time``.

    Attributes
    ----------
    stopped : bool
        True if the train came to rest within the simulated time.
    stopping_distance, stopping_time : float
        Distance covered by the front vehicle [m] and time until the last vehicle stops [s];
        NaN if the train did not stop.
    vehicle_stopping_distance, vehicle_stopping_time : ndarray, shape (n,)
        Each vehicle's distance covered to rest [m], NaN for a vehicle still moving at the
        end of a run that did not stop, and the time it last came to rest [s], NaN if it
        never did.
    max_compression, max_tension : ndarray, shape (n − 1,)
        Peak compression and tension (magnitude) of each coupling [N], taken at every
        accepted step.
    max_compression_time, max_tension_time : ndarray, shape (n − 1,)
        When each peak occurred [s].
    first_phase_end_time, brake_effective_time : ndarray, shape (n,)
        End of each vehicle's first filling phase and the time its brake force becomes
        positive [s] (NaN if never).
    all_forces_equal_time : float
        Time at which the last cylinder reaches its final pressure [s]: from then on the
        brake forces change only through speed-dependent friction, position R's stage or the
        wheel-slide protection (with constant pad friction, the seed's case, not at all).
    max_deceleration : ndarray, shape (n,)
        Largest deceleration of each vehicle over the output samples [m/s²], along its
        motion (−a·s with s its direction: braking while it rolls backwards counts too).
    energy : dict of str to float
        The energy audit [J] and its relative ``residual`` [-] (:func:`energy_audit`).
    slide_events : ndarray of int, shape (n,)
        Slides of each vehicle [-] (:func:`slide_events`).
    max_adhesion_used : ndarray, shape (n,)
        Largest adhesion each vehicle's friction brake demanded [-].
    max_compression_deflection, max_tension_deflection : ndarray, shape (n − 1,)
        Largest deflection of each coupling in compression and in tension (magnitude) [m],
        taken at every accepted step and where a deflection rate reverses (not from the
        output samples, so it does not depend on ``output_step``).
    solid_compression, solid_tension : ndarray of bool, shape (n − 1,)
        Whether each coupling's buffers (compression) or draw gear (tension) went beyond
        their slack plus stroke, onto the solid branch of the characteristic [-]
        (:func:`solid_couplings`).
    buffer_stroke_used, draw_gear_stroke_used : ndarray, shape (n − 1,)
        Share of each coupling's buffer stroke (compression) and draw-gear stroke (tension)
        used at its largest deflection, after the slack [-]: 1 at the end of stroke, above 1
        where the elements went solid (:func:`stroke_used`).
    """

    stopped: bool
    stopping_distance: float
    stopping_time: float
    vehicle_stopping_distance: np.ndarray
    vehicle_stopping_time: np.ndarray
    max_compression: np.ndarray
    max_compression_time: np.ndarray
    max_tension: np.ndarray
    max_tension_time: np.ndarray
    first_phase_end_time: np.ndarray
    brake_effective_time: np.ndarray
    all_forces_equal_time: float
    max_deceleration: np.ndarray
    energy: dict[str, float]
    slide_events: np.ndarray
    max_adhesion_used: np.ndarray
    max_compression_deflection: np.ndarray
    max_tension_deflection: np.ndarray
    solid_compression: np.ndarray
    solid_tension: np.ndarray
    buffer_stroke_used: np.ndarray
    draw_gear_stroke_used: np.ndarray


def brake_effective_times(problem: Problem) -> np.ndarray:
    """Time at which each vehicle's brake force becomes positive [s] (NaN if never)."""
    return brake_onset_times(problem.veh, problem.fill_t, problem.fill_f, problem.fill_n)


def energy_audit(problem: Problem, raw: RawSolution) -> dict[str, float]:
    """Energy balance over the run [J]: kinetic energy lost against the work of the brakes,
    the running resistance, gravity and the couplings (stored + dissipated), with the
    relative residual ``(ΔKE − ΣW) / KE_0``."""
    n = problem.n
    inertia = problem.inertia
    y0, y_end = raw.y[0], raw.y[-1]
    kinetic_0 = 0.5 * float(np.sum(inertia * y0[n : 2 * n] ** 2))
    kinetic_end = 0.5 * float(np.sum(inertia * y_end[n : 2 * n] ** 2))
    brake = float(np.sum(y_end[3 * n - 1 : 4 * n - 1]))
    resistance = float(y_end[4 * n - 1])
    gravity = float(y_end[4 * n])
    coupling = float(y_end[4 * n + 1])
    stored = float(sum(coupling_stored_energy(y_end[1 + j], problem.cpl, j) for j in range(n - 1)))
    stored_0 = float(sum(coupling_stored_energy(y0[1 + j], problem.cpl, j) for j in range(n - 1)))
    lost = kinetic_0 - kinetic_end
    residual = (lost - brake - resistance - gravity - coupling) / kinetic_0
    return {
        "initial_kinetic_energy": kinetic_0,
        "kinetic_energy_lost": lost,
        "brake_work": brake,
        "resistance_work": resistance,
        "gravity_work": gravity,
        "coupling_work": coupling,
        "coupling_stored": stored,
        "coupling_dissipated": coupling - (stored - stored_0),
        "residual": residual,
    }


def _position_at(raw: RawSolution, time: float, n: int) -> np.ndarray:
    """Positions of all vehicles at ``time`` [m], interpolated between output samples (the
    front position and the deflections are interpolated; the positions are linear in them)."""
    t = raw.t
    if time <= t[0]:
        row = raw.y[0, :n]
    elif time >= t[-1]:
        row = raw.y[-1, :n]
    else:  # np.interp's formula for all n columns at once
        j = int(np.searchsorted(t, time, side="right")) - 1
        slope = (raw.y[j + 1, :n] - raw.y[j, :n]) / (t[j + 1] - t[j])
        row = slope * (time - t[j]) + raw.y[j, :n]
    return vehicle_positions(row[None, :], n)[0]


def _peaks(raw: RawSolution, coupling_force: np.ndarray) -> np.ndarray:
    """Peaks of the engine (every accepted step and between steps), raised where an output
    sample (interpolated inside a step) exceeds them, so the peaks bound the histories."""
    peaks = np.array(
        [raw.max_compression, raw.max_compression_time, raw.max_tension, raw.max_tension_time]
    )
    raise_peaks(peaks, raw.t, coupling_force)
    return peaks


def compute_metrics(
    problem: Problem,
    raw: RawSolution,
    acceleration: np.ndarray,
    coupling_force: np.ndarray,
    command_time: float,
    adhesion_used: np.ndarray | None = None,
    adhesion_available: np.ndarray | None = None,
) -> Metrics:
    """All metrics of a run; distances and times are counted from the brake command."""
    n = problem.n
    stopped = raw.status == 0
    x_command = _position_at(raw, command_time, n)
    x_end = _position_at(raw, raw.t[-1], n)
    resting = np.ones(n, bool) if stopped else raw.stuck[-1] != 0  # held at the end
    vehicle_distance = np.where(resting, x_end - x_command, np.nan)
    vehicle_time = raw.stop_time - command_time
    if stopped:
        stopping_time = float(np.max(vehicle_time))
        stopping_distance = float(vehicle_distance[0])
    else:
        stopping_time = stopping_distance = float("nan")
    max_c, max_c_t, max_t, max_t_t = _peaks(raw, coupling_force)
    compressed, stretched, solid_c, solid_t = solid_couplings(problem, raw)
    buffer_used, draw_gear_used = stroke_used(problem, compressed, stretched)
    return Metrics(
        stopped=stopped,
        stopping_distance=stopping_distance,
        stopping_time=stopping_time,
        vehicle_stopping_distance=vehicle_distance,
        vehicle_stopping_time=vehicle_time,
        max_compression=max_c,
        max_compression_time=max_c_t,
        max_tension=max_t,
        max_tension_time=max_t_t,
        first_phase_end_time=problem.first_phase_end,
        brake_effective_time=brake_effective_times(problem),
        all_forces_equal_time=float(np.max(problem.diagram_end)),
        max_deceleration=np.max(-acceleration * raw.direction, axis=0),
        energy=energy_audit(problem, raw),
        slide_events=slide_events(n, raw),
        max_adhesion_used=(np.zeros(n) if adhesion_used is None else np.max(adhesion_used, axis=0)),
        max_compression_deflection=compressed,
        max_tension_deflection=stretched,
        solid_compression=solid_c,
        solid_tension=solid_t,
        buffer_stroke_used=buffer_used,
        draw_gear_stroke_used=draw_gear_used,
    )


def solid_couplings(
    problem: Problem, raw: RawSolution
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per coupling: the largest deflection in compression and in tension [m] (over the
    engine's steps and the deflections' reversals inside them), and whether it passed the
    buffers' or the draw gear's slack plus stroke (the elements are solid there: the force
    rises on ``solid_stiffness``, a stiff spring standing for the end stop, docs/model.md)."""
    n = problem.n
    if raw.max_compression_deflection is not None:  # the engines' extremes, at every step
        compressed = raw.max_compression_deflection[: n - 1]
        stretched = raw.max_tension_deflection[: n - 1]
    else:  # an engine output without them: the output samples
        d = raw.y[:, 1:n]
        compressed = np.maximum(np.max(d, axis=0, initial=0.0), 0.0)
        stretched = np.maximum(np.max(-d, axis=0, initial=0.0), 0.0)
    cpl = problem.cpl[: n - 1]
    buffers = cpl[:, pc.S_SLACK] + cpl[:, pc.S_STROKE]
    draw_gear = cpl[:, pc.T_OFFSET + pc.S_SLACK] + cpl[:, pc.T_OFFSET + pc.S_STROKE]
    return compressed, stretched, compressed > buffers, stretched > draw_gear


def stroke_used(
    problem: Problem, compressed: np.ndarray, stretched: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Share of the buffers' and of the draw gear's stroke each coupling used [-]:
    ``max(0, d_max − slack) / stroke`` for its largest deflection ``d_max`` in compression
    and in tension [m] (:func:`solid_couplings`); above 1 where the elements went solid.
    The stroke is the interface's (two buffers in series), so the share is also that of
    each buffer's own stroke."""
    cpl = problem.cpl[: problem.n - 1]
    shares = []
    for offset, deflection in ((0, compressed), (pc.T_OFFSET, stretched)):
        travel = np.maximum(np.asarray(deflection, dtype=float) - cpl[:, offset + pc.S_SLACK], 0.0)
        shares.append(travel / cpl[:, offset + pc.S_STROKE])
    return shares[0], shares[1]


def slide_events(n: int, raw: RawSolution) -> np.ndarray:
    """Number of slides of each vehicle [-], as the engine counted them at every accepted step
    and event (``raw.slides``, :func:`brakewave.physics.motion.sliding_now`), so the count
    does not depend on the output step: with a dump-and-reapply WSP, the dumps (its valves'
    mode turning from reapplying to dumping); with a lagged one, the times its friction
    brake comes to be held at the available adhesion itself (the WSP still adapting to a
    drop of adhesion). 0 without WSP."""
    if raw.slides is None:
        return np.zeros(n, dtype=int)
    return np.asarray(raw.slides, dtype=int)
