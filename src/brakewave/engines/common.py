"""What every engine returns, and the registry of engines."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["ENGINES", "STATUS", "RawSolution", "get_engine"]

STATUS = {
    0: "train stopped",
    1: "time limit reached",
    2: "step limit reached",
    3: "step size collapsed",
    4: "non-finite state",
}
"""Kernel status codes; 2–4 are failures."""


@dataclass
class RawSolution:
    """Output samples and per-step findings of one integration (SI units).

    ``y`` holds the state vector at each output time (layout of
    :mod:`brakewave.physics.motion`); ``stuck`` and ``direction`` the vehicles' standstill
    flags and directions of motion there. Peaks are taken at every accepted step.
    """

    t: np.ndarray
    y: np.ndarray
    stuck: np.ndarray
    direction: np.ndarray
    max_compression: np.ndarray
    max_compression_time: np.ndarray
    max_tension: np.ndarray
    max_tension_time: np.ndarray
    stop_time: np.ndarray
    status: int
    accepted_steps: int
    rejected_steps: int
    rhs_evaluations: int
    failure_time: float = float("nan")
    failure_component: int = -1
    max_compression_deflection: np.ndarray | None = None
    """Largest deflection of each coupling in compression [m], at every accepted step and
    where a deflection rate reverses inside one (None: not tracked)."""
    max_tension_deflection: np.ndarray | None = None
    """The same in tension [m, magnitude]."""
    slides: np.ndarray | None = None
    """Slides of each vehicle with WSP [-] (:func:`brakewave.physics.motion.sliding_now`),
    counted at every accepted step and event, so not depending on the output step (None: the
    train has no WSP states)."""


def _fast(problem):
    from brakewave.engines.fast import run

    return run(problem)


def _scipy(problem):
    from brakewave.engines.reference import run

    return run(problem)


ENGINES: dict[str, Callable] = {"fast": _fast, "scipy": _scipy}
"""Registry: engine name → function(problem) -> RawSolution."""


def get_engine(name: str) -> Callable:
    """The engine registered as ``name``."""
    try:
        return ENGINES[name]
    except KeyError:
        raise ValueError(f"unknown engine {name!r}; valid: {', '.join(ENGINES)}") from None
