"""One variant, lean: assemble, integrate, and reduce the run to the study's metrics.

No :class:`~brakewave.results.Result` is built: a study keeps one row per variant. Peaks of
the coupling forces come from every accepted step (as in :func:`brakewave.simulate`); the
maximum deceleration and jerk come from the output samples, so their resolution is the
study's ``output_step``. The jerk is the largest ``|Δa / Δt|`` of a vehicle between two
consecutive samples at which it is moving (the step of the deceleration to zero when a vehicle
comes to rest is left out).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from brakewave.assembly import assemble
from brakewave.engines import get_engine
from brakewave.engines.common import STATUS
from brakewave.metrics import compute_metrics
from brakewave.physics.motion import evaluate_samples
from brakewave.scenario import Scenario
from brakewave.simulation import integrate

__all__ = ["METRICS", "evaluate", "max_jerk"]

#: Metric columns of a study table and their SI units (``"-"``: dimensionless; ``None``: a
#: count or an index).
METRICS: dict[str, str | None] = {
    "stopping_distance": "m",
    "stopping_time": "s",
    "max_compression": "N",
    "max_compression_coupling": None,
    "max_compression_time": "s",
    "max_tension": "N",
    "max_tension_coupling": None,
    "max_tension_time": "s",
    "max_deceleration": "m/s^2",
    "max_jerk": "m/s^3",
    "max_buffer_stroke_used": "-",
    "max_draw_gear_stroke_used": "-",
}


def max_jerk(
    time: np.ndarray,
    acceleration: np.ndarray,
    stuck: np.ndarray,
    speed: np.ndarray | None = None,
) -> float:
    """Largest jerk magnitude between consecutive samples of moving vehicles [m/s³], each
    vehicle until its first stop.

    After a stop a vehicle may be freed, roll back a little and stop again on its couplings
    (stick-slip at standstill): its acceleration then jumps by a few m/s² between samples,
    which is no jerk of the braking and dominated the metric (12 m/s³ against 1.4 m/s³ while
    braking, for ``loco120-9x30t``).

    Parameters
    ----------
    time : ndarray, shape (k,)
        Sample times [s].
    acceleration : ndarray, shape (k, n)
        Acceleration of each vehicle [m/s²].
    stuck : ndarray of bool, shape (k, n)
        True where a vehicle is at rest.
    speed : ndarray, shape (k, n), optional
        Speed of each vehicle [m/s]: a sign change (a stop and restart between two samples)
        counts as a stop too.
    """
    if time.shape[0] < 2:
        return 0.0
    dt = np.diff(time)[:, None]
    stopped = stuck.astype(bool)
    if speed is not None:  # a stop between samples: the speed changed sign
        reversed_ = np.zeros_like(stopped)
        reversed_[1:] = np.sign(speed[1:]) * np.sign(speed[0]) < 0.0
        stopped = stopped | reversed_
    braking = np.cumsum(stopped, axis=0) == 0  # until the first stop
    moving = braking[1:] & braking[:-1] & (dt > 0.0)
    jerk = np.abs(np.diff(acceleration, axis=0)) / np.where(dt > 0.0, dt, 1.0)
    return float(np.max(jerk, where=moving, initial=0.0))


def evaluate(scenario: Scenario) -> dict[str, Any]:
    """The metrics of one variant (SI units, couplings numbered from 1).

    A failed integration (step limit, step-size collapse, non-finite state) is not raised: its
    metrics are NaN and ``status`` names the failure, so one bad variant does not stop a study.
    """
    problem, raw = integrate(get_engine(scenario.solver.engine), assemble(scenario))
    row: dict[str, Any] = {"status": STATUS[raw.status], "steps": raw.accepted_steps}
    if raw.status >= 2:
        return row | {name: float("nan") for name in METRICS}
    stuck = raw.stuck.astype(np.int64)
    samples = evaluate_samples(raw.t, raw.y, stuck, raw.direction, problem.n, problem.model)
    acceleration, coupling = samples[0], samples[1]
    metrics = compute_metrics(
        problem, raw, acceleration, coupling, scenario.brake_command.start_time
    )
    row |= {
        "stopping_distance": metrics.stopping_distance,
        "stopping_time": metrics.stopping_time,
        "max_deceleration": float(np.max(metrics.max_deceleration)),
        "max_jerk": max_jerk(raw.t, acceleration, raw.stuck, raw.y[:, problem.n : 2 * problem.n]),
        "max_buffer_stroke_used": _largest(metrics.buffer_stroke_used),
        "max_draw_gear_stroke_used": _largest(metrics.draw_gear_stroke_used),
    }
    return row | _peaks(
        metrics.max_compression,
        metrics.max_tension,
        metrics.max_compression_time,
        metrics.max_tension_time,
    )


def _largest(shares: np.ndarray) -> float:
    """The train's largest share of a stroke used [-] (NaN for one vehicle: no coupling)."""
    return float(np.max(shares)) if shares.size else float("nan")


_NONE = 1e-6
"""[N] A peak up to this is rounding (an EP train braking at once: 3e-15 N), not a load."""


def _peaks(
    compression: np.ndarray,
    tension: np.ndarray,
    compression_time: np.ndarray,
    tension_time: np.ndarray,
) -> dict[str, Any]:
    """Train peaks of compression and tension [N], their couplings and times [s] (NaN for one
    vehicle, and the coupling and time for a peak of at most 1 µN, rounding: no coupling was
    loaded that way)."""
    nan = float("nan")
    if compression.size == 0:
        return dict.fromkeys(
            (f"max_{side}{what}" for side in ("compression", "tension")
             for what in ("", "_coupling", "_time")),
            nan,
        )  # fmt: skip
    row: dict[str, Any] = {}
    for side, peaks, times in (
        ("compression", compression, compression_time),
        ("tension", tension, tension_time),
    ):
        j = int(np.argmax(peaks))
        loaded = peaks[j] > _NONE
        row[f"max_{side}"] = float(peaks[j])
        row[f"max_{side}_coupling"] = float(j + 1) if loaded else nan
        row[f"max_{side}_time"] = float(times[j]) if loaded else nan
    return row
