"""The names of a run's figures, without matplotlib: :mod:`brakewave.plotting` draws them and
:mod:`brakewave.cli` splits them between its drawing processes (importing this is cheap, so
``brakewave --help`` does not load matplotlib)."""

from __future__ import annotations

__all__ = ["FIGURE_GROUPS", "RUN_FIGURES"]

RUN_FIGURES = (
    "coupling_forces.png",
    "coupling_forces_onset.png",
    "coupling_force_map.png",
    "peak_forces.png",
    "coupling_travel.png",
    "speed.png",
    "brake_cylinder_pressure.png",
    "brake_pipe_pressure.png",
    "brake_forces.png",
    "adhesion.png",
    "acceleration.png",
    "braking_curve.png",
)
"""The figures of one run, in the order :func:`brakewave.plotting.render_run_figures` gives
them (each drawn only where it applies)."""

FIGURE_GROUPS = (RUN_FIGURES[:5], RUN_FIGURES[5:])
"""The run's figures in two groups of about equal drawing time, one per forked process of
``brakewave run``; each a run of :data:`RUN_FIGURES`, so the files come in its order."""
