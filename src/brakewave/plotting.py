"""Matplotlib figures of a simulation :class:`~brakewave.results.Result`.

Every ``plot_*`` function takes a result and an optional :class:`matplotlib.axes.Axes` and returns
the Axes it drew on. Without an ``ax`` a new :class:`matplotlib.figure.Figure` is made through the
object API, so no GUI backend (and no :mod:`matplotlib.pyplot`) is needed; nothing here ever
calls ``show()``.

Sign convention, as everywhere in brakewave: positive coupling force = compression (buffers),
negative = tension (draw gear); couplings are numbered 1 … n−1 from the front.

The figures follow the founding paper: coupling forces against time (figs 5–6) and the peak
compressive and tensile force along the train, compared between compositions (fig 8).
"""

from __future__ import annotations

import io
import logging
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from brakewave.figures import RUN_FIGURES

__all__ = [
    "RUN_FIGURES",
    "plot_acceleration",
    "plot_adhesion",
    "plot_brake_cylinder_pressure",
    "plot_brake_forces",
    "plot_brake_pipe_pressure",
    "plot_braking_curve",
    "plot_coupling_force_map",
    "plot_coupling_forces",
    "plot_coupling_forces_onset",
    "plot_coupling_travel",
    "plot_peak_forces",
    "plot_speed",
    "render_comparison_braking_curves",
    "render_comparison_figure",
    "render_run_figures",
    "save_comparison_figure",
    "save_run_figures",
]

logger = logging.getLogger(__name__)

#: Unit conversions for display only; the results stay in SI.
NEWTON_PER_KILONEWTON = 1.0e3
PASCAL_PER_BAR = 1.0e5
METRE_PER_SECOND_PER_KM_PER_HOUR = 1.0 / 3.6

FIGURE_SIZE = (8.0, 4.5)  # [in]
FIGURE_DPI = 120  # [1/in]
#: Most lines told apart by a legend (matplotlib's ten distinct colours); beyond, the lines are
#: coloured along the train (viridis) with a colour bar of the coupling or vehicle number.
MAX_LEGEND_LINES = 10


def _file_axes() -> Axes:
    """The Axes of a new, backend-free Figure, for rendering to a file."""
    figure = Figure(figsize=FIGURE_SIZE, dpi=FIGURE_DPI, layout="constrained")
    figure._brakewave_file = True  # fixed margins where they suffice (:func:`_fixed_margins`)
    return _own(figure.add_subplot())


def _own(ax: Axes) -> Axes:
    """Mark ``ax`` as made here: only such axes get a legend outside them (a caller's axes
    may have neighbours, or a figure without room on the right)."""
    ax._brakewave_own = True
    return ax


def _new_axes(ax: Axes | None) -> Axes:
    """Return ``ax``; when it is None, a new figure's Axes: a pyplot figure (so a notebook or
    an interactive session shows it) when the caller has already imported pyplot, otherwise a
    backend-free Figure."""
    if ax is not None:
        return ax
    if "matplotlib.pyplot" in sys.modules:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=FIGURE_SIZE, dpi=FIGURE_DPI, layout="constrained")
        return _own(ax)
    return _file_axes()


def _scenario_name(result: Any) -> str:
    """Name of the scenario that produced ``result`` (``"scenario"`` if it has none)."""
    return str(getattr(result.scenario, "name", "scenario"))


def _finish(
    ax: Axes, title: str, xlabel: str, ylabel: str, legend_entries: int, outside: bool = False
) -> Axes:
    """Set title and axis labels, a grid and (for a readable number of lines) a legend;
    ``outside`` puts the legend right of the axes, off dense time series, in axes made here
    (a caller's own axes keep it inside, where neighbouring axes or the figure's edge cannot
    cover it)."""
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    outside = outside and getattr(ax, "_brakewave_own", False)
    legend = 0 < legend_entries <= 30
    if legend:
        place = {"loc": "upper left", "bbox_to_anchor": (1.01, 1.0)} if outside else {}
        ax.legend(fontsize="small", ncols=2 if legend_entries > 6 and not outside else 1, **place)
    _fixed_margins(ax, outside and legend)
    return ax


def _fixed_margins(ax: Axes, legend_outside: bool) -> None:
    """A file's figure of one axes gets fixed margins instead of matplotlib's constrained
    layout, which measured every text of the figure again at each save and took a third of
    its drawing time (0.22 against 0.15 s a figure; ``brakewave run`` draws eight). The
    right margin leaves room for a legend outside the axes, estimated from its longest label.
    Figures with a colour bar, and pyplot's (a notebook's), keep the constrained layout."""
    figure = ax.get_figure()
    if not getattr(figure, "_brakewave_file", False) or len(figure.axes) != 1:
        return
    right = 0.97
    if legend_outside:
        labels = ax.get_legend_handles_labels()[1]
        width = 0.065 * max((len(label) for label in labels), default=0) + 0.55  # [in]
        right = max(0.55, 1.0 - (width + 0.1) / figure.get_figwidth())
    # the left margin from the longest tick label: "−4000" and the axis label beside it did
    # not fit in the 0.09 of the figure that suited "17.5"
    ticks = ax.yaxis.get_major_formatter().format_ticks(list(ax.get_yticks()))
    widest = max((len(text) for text in ticks), default=4)
    left = max(0.09, (0.5 + 0.1 * widest) / figure.get_figwidth())
    figure.set_layout_engine(None)
    figure.subplots_adjust(left=left, right=right, bottom=0.11, top=0.92)


def _plot_lines(
    ax: Axes, time: np.ndarray, values: np.ndarray, numbers: Sequence[int], labels, what: str
) -> int:
    """One line per column of ``values`` (item ``numbers[k]`` of the train, from 1) against
    ``time``; returns the number of legend entries. Up to :data:`MAX_LEGEND_LINES` lines get
    distinct colours and a legend; more are coloured along the train (viridis) with a colour
    bar of the ``what`` ("coupling", "vehicle") number, as repeated colours would be
    ambiguous."""
    if len(numbers) <= MAX_LEGEND_LINES:
        for k, label in enumerate(labels):
            ax.plot(time, values[:, k], label=label)
        return len(numbers)
    from matplotlib import colormaps
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    norm = Normalize(min(numbers), max(numbers))
    cmap = colormaps["viridis"]
    for k, number in enumerate(numbers):
        ax.plot(time, values[:, k], color=cmap(norm(number)), linewidth=0.8)
    ax.get_figure().colorbar(
        ScalarMappable(norm=norm, cmap=cmap), ax=ax, label=f"{what} number from the front [-]"
    )
    return 0


def _no_data(ax: Axes, text: str) -> None:
    """A note in the middle of empty axes (e.g. no couplings in a single vehicle)."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.3")
    ax.set_xticks([])
    ax.set_yticks([])


def plot_coupling_forces(
    result: Any,
    ax: Axes | None = None,
    couplings: Iterable[int] | None = None,
    time_range: tuple[float, float] | None = None,
) -> Axes:
    """Force in every coupling against time, compression up.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s] and ``coupling_force`` [N] (positive =
        compression).
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.
    couplings : int, iterable of int or "all", optional
        Coupling number(s) to draw, 1 … n−1 from the front [-]; all of them when omitted or
        ``"all"``.
    time_range : (float, float), optional
        Draw only the samples from ``t0`` to ``t1`` [s] (the force axis fits them), e.g. the
        onset of braking, ``(0, brakewave.metrics.onset_end(...))``, with the braking phases
        marked; the whole run when omitted.

    Returns
    -------
    Axes
        The axes drawn on, force in [kN] against time [s].
    """
    force = np.asarray(result.coupling_force, dtype=float)
    if couplings is None or (isinstance(couplings, str) and couplings == "all"):
        numbers = list(range(1, force.shape[1] + 1))
    else:  # one number or several
        numbers = [couplings] if isinstance(couplings, int | np.integer) else list(couplings)
    for j in numbers:
        if isinstance(j, bool) or not isinstance(j, int | np.integer):
            raise ValueError(
                f"couplings: {couplings!r} is not a coupling number or a list of them; valid: "
                f'integers 1 … {force.shape[1]} from the front, or "all" (the default)'
            )
        if not 1 <= j <= force.shape[1]:
            raise ValueError(f"coupling {j} is outside the train (1 … {force.shape[1]})")
    time = np.asarray(result.time, dtype=float)
    rows = slice(None)
    if time_range is not None:
        t0, t1 = (float(t) for t in time_range)
        if not t0 < t1:
            raise ValueError(f"time_range must run forward (t0 < t1), got ({t0:g}, {t1:g}) s")
        rows = (time >= t0) & (time <= t1)
        if not np.any(rows):
            raise ValueError(
                f"time_range ({t0:g}, {t1:g}) s holds no output sample: the run has samples "
                f"from {time[0]:g} to {time[-1]:g} s, every {_sample_step(time):g} s"
            )
    ax = _new_axes(ax)
    entries = _plot_lines(
        ax,
        time[rows],
        force[rows][:, [j - 1 for j in numbers]] / NEWTON_PER_KILONEWTON,
        numbers,
        [f"coupling {j}" for j in numbers],
        "coupling",
    )
    if time_range is not None:
        ax.set_xlim(t0, t1)
    _mark_events(
        ax, result, float(time[rows][0]), float(time[rows][-1]), phases=time_range is not None
    )
    if force.shape[1] == 0:
        _no_data(ax, "no couplings: a single vehicle")
    else:
        ax.axhline(0.0, color="black", linewidth=0.6)
    window = "" if time_range is None else f", {t0:g}–{t1:.3g} s"
    return _finish(
        ax,
        f"Coupling forces: {_scenario_name(result)}{window}",
        "time [s]",
        "coupling force [kN] (compression +, tension −)",
        entries,
        outside=True,
    )


def _sample_step(time: np.ndarray) -> float:
    """The output step of ``time`` [s] (its most common spacing; 0 for one sample)."""
    if time.size < 2:
        return 0.0
    return float(np.median(np.diff(time)))


def _events(result: Any, phases: bool = False) -> list[tuple[float, str]]:
    """The instants a reader of a force history needs: each command (a schedule's steps by
    their action), the time all brake forces are equal (the run-in is over) and the
    standstill; with ``phases`` also the braking phases between the command and the equal
    forces (the seed model's: the last vehicle's brake applying, the last first filling
    phase over), as the HTML report marks them."""
    scenario = getattr(result, "scenario", None)
    command = getattr(scenario, "brake_command", None)
    events: list[tuple[float, str]] = []
    if command is not None:
        if command.kind == "schedule":
            events += [(float(step.time), step.action) for step in command.schedule]
        else:
            events.append((float(command.time), "command"))
    metrics = getattr(result, "metrics", None)
    if phases:
        for name, what in (
            ("brake_effective_time", "last brake applies"),
            ("first_phase_end_time", "first phases over"),
        ):
            times = np.asarray(getattr(metrics, name, []), dtype=float)
            times = times[np.isfinite(times)]
            if times.size:
                events.append((float(np.max(times)), what))
    equal = getattr(metrics, "all_forces_equal_time", None)
    if equal is not None and np.isfinite(equal):
        events.append((float(equal), "forces equal"))
    stop = getattr(metrics, "stopping_time", None)
    if command is not None and stop is not None and np.isfinite(stop):
        events.append((float(command.start_time) + float(stop), "standstill"))
    return events


def _mark_events(ax: Axes, result: Any, t0: float, t1: float, phases: bool = False) -> None:
    """Dotted vertical lines, labelled at the top, at the :func:`_events` from t0 to t1."""
    from matplotlib.transforms import blended_transform_factory

    top = blended_transform_factory(ax.transData, ax.transAxes)
    shown = sorted((when, what) for when, what in _events(result, phases) if t0 <= when <= t1)
    groups: list[tuple[float, list[str]]] = []  # labels closer than a line's width: one text
    for when, what in shown:
        ax.axvline(when, color="0.45", linestyle=":", linewidth=0.9)
        if groups and when - groups[-1][0] < EVENT_LABEL_GAP * (t1 - t0):
            groups[-1][1].append(what)
        else:
            groups.append((when, [what]))
    for when, names in groups:
        ax.text(
            when, 0.99, " " + ", ".join(names), transform=top, rotation=90, va="top",
            ha="left", fontsize="x-small", color="0.3",
            bbox={"boxstyle": "square,pad=0.1", "facecolor": "white", "alpha": 0.7, "lw": 0},
        )  # fmt: skip


EVENT_LABEL_GAP = 0.025
"""Events closer than this share of the time axis share one label (the first's place)."""


def _onset_is_short(result: Any) -> bool:
    from brakewave.metrics import ONSET_SHARE, onset_end

    time = np.asarray(result.time, dtype=float)
    if time.size < 2:
        return False
    metrics = getattr(result, "metrics", None)
    end = onset_end(float(time[-1]), getattr(metrics, "all_forces_equal_time", None))
    return end - time[0] < ONSET_SHARE * (time[-1] - time[0])


def plot_coupling_forces_onset(result: Any, ax: Axes | None = None) -> Axes:
    """:func:`plot_coupling_forces` over the onset of braking, from the start of the run to
    :func:`brakewave.metrics.onset_end` (twice the time at which all brake forces are equal,
    at least 5 s): the run-in of the train, which the whole run's figure squeezes into its
    first tenth."""
    from brakewave.metrics import onset_end

    time = np.asarray(result.time, dtype=float)
    metrics = getattr(result, "metrics", None)
    end = onset_end(float(time[-1]), getattr(metrics, "all_forces_equal_time", None))
    ax = plot_coupling_forces(result, ax=ax, time_range=(float(time[0]), end))
    ax.set_title(
        f"Coupling forces, onset of braking: {_scenario_name(result)} ({time[0]:g}–{end:.3g} s)"
    )
    return ax


def _as_sequence(results: Any) -> list[Any]:
    """One result or a sequence of results, as a list."""
    if isinstance(results, Sequence) and not isinstance(results, str):
        return list(results)
    return [results]


def plot_peak_forces(
    results: Any, ax: Axes | None = None, labels: Sequence[str] | None = None
) -> Axes:
    """Peak compression (above zero) and peak tension (below zero) along the train.

    Parameters
    ----------
    results : Result or sequence of Result
        One result, or several to compare (e.g. uniform train vs locomotive + coaches). Uses
        ``metrics.max_compression`` and ``metrics.max_tension`` [N, magnitudes ≥ 0].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.
    labels : sequence of str, optional
        One label per result; the scenario names when omitted.

    Returns
    -------
    Axes
        The axes drawn on, peak force [kN] against coupling number [-].
    """
    runs = _as_sequence(results)
    if not runs:
        raise ValueError("plot_peak_forces needs at least one result")
    names = [_scenario_name(r) for r in runs] if labels is None else list(labels)
    if len(names) != len(runs):
        raise ValueError(f"got {len(names)} labels for {len(runs)} results")
    ax = _new_axes(ax)
    if all(np.size(run.metrics.max_compression) == 0 for run in runs):
        _no_data(ax, "no couplings: a single vehicle")
        return _finish(
            ax, f"Peak coupling forces: {', '.join(names)}", "coupling number [-]", "", 0
        )
    single = len(runs) == 1
    for run, name, colour in zip(runs, names, _colours(len(runs)), strict=True):
        compression = np.asarray(run.metrics.max_compression, dtype=float)
        tension = np.asarray(run.metrics.max_tension, dtype=float)
        number = np.arange(1, compression.size + 1)
        # one run: compression blue and tension red, as in the HTML report; several: one
        # colour per scenario, compression solid and tension dashed
        up, down = (COMPRESSION_COLOUR, TENSION_COLOUR) if single else (colour, colour)
        ax.plot(
            number,
            compression / NEWTON_PER_KILONEWTON,
            "o-",
            color=up,
            label=f"{name}: compression",
        )
        ax.plot(
            number, -tension / NEWTON_PER_KILONEWTON, "s--", color=down, label=f"{name}: tension"
        )
        if single:
            _mark_train_peaks(ax, run, number, compression, tension)
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.xaxis.get_major_locator().set_params(integer=True)
    subject = " vs ".join(names) if len(names) <= 2 else f"{len(names)} scenarios"
    title = f"Peak coupling forces: {subject}"
    return _finish(
        ax,
        title,
        "coupling number from the front [-]",
        "peak force [kN] (compression +, tension −)",
        len(ax.get_legend_handles_labels()[1]),
    )


def plot_coupling_travel(result: Any, ax: Axes | None = None) -> Axes:
    """How much of its stroke each coupling used: the buffers' share at the largest
    compression (above zero) and the draw gear's at the largest tension (below zero), after
    the slack [%], along the train.

    100 % is the end of stroke: beyond it the elements are solid and the force follows the
    stand-in solid stiffness (docs/model.md). The lines at ±100 % are drawn when the shares
    come within reach of them; otherwise the axes say where they are.

    Parameters
    ----------
    result : Result
        Uses ``metrics.buffer_stroke_used`` and ``metrics.draw_gear_stroke_used`` [-] and
        ``metrics.max_compression_deflection`` / ``max_tension_deflection`` [m].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, stroke used [%] against coupling number [-].
    """
    ax = _new_axes(ax)
    title = f"Stroke used by the couplings: {_scenario_name(result)}"
    metrics = result.metrics
    buffers = 100.0 * np.asarray(metrics.buffer_stroke_used, dtype=float)
    draw_gear = 100.0 * np.asarray(metrics.draw_gear_stroke_used, dtype=float)
    if buffers.size == 0:
        _no_data(ax, "no couplings: a single vehicle")
        return _finish(ax, title, "coupling number [-]", "", 0)
    number = np.arange(1, buffers.size + 1)
    squeezed = np.asarray(metrics.max_compression_deflection, dtype=float)
    stretched = np.asarray(metrics.max_tension_deflection, dtype=float)
    for shares, deflections, sign, colour, marker, what in (
        (buffers, squeezed, 1.0, COMPRESSION_COLOUR, "o-", "buffers (compression)"),
        (draw_gear, stretched, -1.0, TENSION_COLOUR, "s--", "draw gear (tension)"),
    ):
        j = int(np.argmax(shares))
        label = (
            f"{what}: at most {shares[j]:.3g} % "
            f"(coupling {j + 1}, deflection {1e3 * deflections[j]:.3g} mm)"
        )
        ax.plot(number, sign * shares, marker, color=colour, label=label)
    ax.axhline(0.0, color="black", linewidth=0.6)
    reach = max(float(np.max(buffers)), float(np.max(draw_gear)))
    if reach >= 40.0:
        for sign in (1.0, -1.0):
            ax.axhline(sign * 100.0, color="black", linestyle=":", linewidth=1.0)
        ax.text(
            0.01, 100.0, " end of stroke: solid beyond", transform=ax.get_yaxis_transform(),
            va="bottom", fontsize="x-small", color="0.3",
        )  # fmt: skip
    else:
        ax.text(
            0.99, 0.03, "end of stroke (100 %) off the scale", transform=ax.transAxes,
            ha="right", va="bottom", fontsize="x-small", color="0.3",
        )  # fmt: skip
    ax.margins(y=0.25)
    ax.xaxis.get_major_locator().set_params(integer=True)
    return _finish(
        ax,
        title,
        "coupling number from the front [-]",
        "stroke used [%] (buffers +, draw gear −)",
        2,
    )


COMPRESSION_COLOUR, TENSION_COLOUR = "#1f77b4", "#d62728"
"""Peak compression and tension of one run, as the HTML report draws them."""


def _mark_train_peaks(ax: Axes, run: Any, number, compression, tension) -> None:
    """Label the train's largest compression and tension with their coupling and time, and
    ring the couplings whose buffers or draw gear went solid (beyond their stroke: the force
    there follows the stand-in solid stiffness)."""
    metrics = run.metrics
    ax.margins(y=0.3)  # room for the labels inside the axes
    for peaks, times, sign, side in (
        (compression, getattr(metrics, "max_compression_time", None), 1.0, "compression"),
        (tension, getattr(metrics, "max_tension_time", None), -1.0, "tension"),
    ):
        if peaks.size == 0 or not np.max(peaks) > 1e-6:
            continue
        j = int(np.argmax(peaks))
        when = "" if times is None else f" at {float(np.asarray(times)[j]):.2f} s"
        if times is not None and float(np.asarray(times)[j]) >= _first_stop(run) - 1e-3:
            when += ",\nas the vehicles come to rest"
        # right of the point, or left of it in the last third of the train, so that the
        # label stays inside the axes (a peak at coupling 76 of 79 ran off the figure)
        late = number[j] - number[0] > 0.65 * max(number[-1] - number[0], 1)
        ax.annotate(
            f"max {side} {peaks[j] / NEWTON_PER_KILONEWTON:,.1f} kN\ncoupling {j + 1}{when}",
            (number[j], sign * peaks[j] / NEWTON_PER_KILONEWTON),
            xytext=(-6 if late else 6, 8 * sign),
            textcoords="offset points",
            fontsize="small",
            ha="right" if late else "left",
            va="bottom" if sign > 0 else "top",
            bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "alpha": 0.8, "lw": 0},
        )
    for solid, peaks, sign, what, marker in (
        (getattr(metrics, "solid_compression", None), compression, 1.0, "buffers solid", "o"),
        (getattr(metrics, "solid_tension", None), tension, -1.0, "draw gear solid", "s"),
    ):  # rings of the side's own marker (compression circles, tension squares)
        if solid is None or not np.any(solid):
            continue
        ring = np.asarray(solid, dtype=bool)
        ax.plot(
            number[ring],
            sign * peaks[ring] / NEWTON_PER_KILONEWTON,
            marker,
            markerfacecolor="none",
            markeredgecolor="black",
            markersize=9,
            label=what,
        )


def _first_stop(run: Any) -> float:
    """Run time [s] at which the first vehicle comes to rest for good (the earliest of the
    vehicles' last stops, ``metrics.vehicle_stopping_time`` after the command; ∞ if none
    does)."""
    stops = np.asarray(getattr(run.metrics, "vehicle_stopping_time", []), dtype=float)
    stops = stops[np.isfinite(stops)]
    if stops.size == 0:
        return float("inf")
    command = getattr(getattr(run.scenario, "brake_command", None), "start_time", 0.0)
    return float(command) + float(np.min(stops))


def _colours(count: int) -> list[str]:
    """``count`` colours from matplotlib's default cycle, repeating when needed."""
    cycle = [f"C{i}" for i in range(10)]
    return [cycle[i % len(cycle)] for i in range(count)]


def _vehicle_labels(result: Any, count: int) -> list[str]:
    """Legend labels of the vehicles: "i: name" when the scenario names them."""
    try:
        names = [v.name for v in result.scenario.train.vehicles]
    except AttributeError:
        names = []
    if len(names) != count:
        return [f"vehicle {i}" for i in range(1, count + 1)]
    return [f"{i}: {name}" for i, name in enumerate(names, start=1)]


def _plot_per_vehicle(
    result: Any, ax: Axes | None, values: np.ndarray, title: str, ylabel: str
) -> Axes:
    """Draw one line per vehicle (columns of ``values``) against ``result.time``."""
    ax = _new_axes(ax)
    labels = _vehicle_labels(result, values.shape[1])
    numbers = list(range(1, values.shape[1] + 1))
    entries = _plot_lines(ax, result.time, values, numbers, labels, "vehicle")
    title = f"{title}: {_scenario_name(result)}"
    return _finish(ax, title, "time [s]", ylabel, entries, outside=True)


def plot_speed(result: Any, ax: Axes | None = None) -> Axes:
    """Speed of every vehicle against time.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s] and ``speed`` [m/s].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, speed [km/h] against time [s].
    """
    speed = np.asarray(result.speed, dtype=float) / METRE_PER_SECOND_PER_KM_PER_HOUR
    return _plot_per_vehicle(result, ax, speed, "Speed", "speed [km/h]")


def plot_acceleration(result: Any, ax: Axes | None = None) -> Axes:
    """Acceleration of every vehicle against time (braking negative): the deceleration the
    passengers feel and its jerks, with the train's largest deceleration marked.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s], ``acceleration`` [m/s²] and
        ``metrics.max_deceleration`` [m/s²] (per vehicle, from the output samples).
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, acceleration [m/s²] against time [s].
    """
    acceleration = np.asarray(result.acceleration, dtype=float)
    ax = _plot_per_vehicle(
        result, ax, acceleration, "Acceleration", "acceleration [m/s²] (braking −)"
    )
    largest = np.asarray(getattr(result.metrics, "max_deceleration", []), dtype=float)
    if largest.size and np.isfinite(largest).any():
        i = int(np.nanargmax(largest))
        ax.axhline(-largest[i], color="0.3", linestyle=":", linewidth=0.9)
        ax.annotate(
            f"max deceleration {largest[i]:.2f} m/s² (vehicle {i + 1})",
            (0.01, -largest[i]),
            xycoords=("axes fraction", "data"),
            va="top",
            fontsize="small",
        )
    return ax


def plot_brake_cylinder_pressure(result: Any, ax: Axes | None = None) -> Axes:
    """Brake cylinder pressure of every vehicle against time: the braking wave.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s] and ``brake_cylinder_pressure`` [Pa, relative].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, pressure [bar] against time [s].
    """
    pressure = np.asarray(result.brake_cylinder_pressure, dtype=float) / PASCAL_PER_BAR
    available = getattr(result, "adhesion_available", None)
    if available is not None and np.any(np.isfinite(available)):  # WSP acts on the force
        return _plot_per_vehicle(
            result,
            ax,
            pressure,
            "Brake cylinder pressure as the distributor sets it (WSP acts on the force)",
            "brake cylinder pressure [bar]",
        )
    return _plot_per_vehicle(
        result, ax, pressure, "Brake cylinder pressure", "brake cylinder pressure [bar]"
    )


def plot_brake_pipe_pressure(result: Any, ax: Axes | None = None) -> Axes:
    """Brake-pipe pressure at every vehicle against time, as its distributor receives the
    driver's commands (:attr:`brakewave.results.Result.brake_pipe_pressure`).

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s] and ``brake_pipe_pressure`` [Pa, relative].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, pressure [bar] against time [s].
    """
    pressure = np.asarray(result.brake_pipe_pressure, dtype=float) / PASCAL_PER_BAR
    return _plot_per_vehicle(
        result,
        ax,
        pressure,
        "Brake-pipe pressure as the distributors receive it",
        "brake-pipe pressure [bar]",
    )


def plot_braking_curve(
    results: Any, ax: Axes | None = None, labels: Sequence[str] | None = None
) -> Axes:
    """Speed of the front vehicle against the distance it covers from the brake command: the
    braking curve, the stopping distance marked.

    Parameters
    ----------
    results : Result or sequence of Result
        One result, or several to compare; uses ``position`` [m] and ``speed`` [m/s] of
        vehicle 1 and ``metrics.stopping_distance`` [m].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.
    labels : sequence of str, optional
        One label per result; the scenario names when omitted.

    Returns
    -------
    Axes
        The axes drawn on, speed [km/h] against distance [m].
    """
    runs = _as_sequence(results)
    names = [_scenario_name(r) for r in runs] if labels is None else list(labels)
    if len(names) != len(runs):
        raise ValueError(f"got {len(names)} labels for {len(runs)} results")
    ax = _new_axes(ax)
    colours = [COMPRESSION_COLOUR] if len(runs) == 1 else _colours(len(runs))
    for result, name, colour in zip(runs, names, colours, strict=True):
        time = np.asarray(result.time, dtype=float)
        position = np.asarray(result.position, dtype=float)[:, 0]
        speed = np.asarray(result.speed, dtype=float)[:, 0] / METRE_PER_SECOND_PER_KM_PER_HOUR
        command = float(getattr(result.scenario.brake_command, "start_time", 0.0))
        start = max(int(np.searchsorted(time, command, side="right")) - 1, 0)
        origin = float(np.interp(command, time, position))
        stop = getattr(result.metrics, "stopping_distance", float("nan"))
        shown = f"{name}: {stop:,.1f} m" if np.isfinite(stop) else f"{name}: not stopped"
        ax.plot(position[start:] - origin, speed[start:], color=colour, label=shown)
        if np.isfinite(stop):
            ax.axvline(stop, color=colour, linestyle="--", linewidth=0.9)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    subject = " vs ".join(names) if len(names) <= 2 else f"{len(names)} scenarios"
    ax = _finish(
        ax,
        f"Braking curve: {subject}",
        "distance from the brake command [m] (dashed: stopping distance)",
        "speed [km/h] (front vehicle)",
        len(runs),
    )
    return ax


def plot_coupling_force_map(result: Any, ax: Axes | None = None) -> Axes:
    """Force in every coupling against time as a colour map (compression red, tension blue,
    symmetric about zero): a long train's run-in and its waves at a glance, where one line
    per coupling cannot be told apart.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s] and ``coupling_force`` [N].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, coupling number against time [s], colour in [kN].
    """
    force = np.asarray(result.coupling_force, dtype=float) / NEWTON_PER_KILONEWTON
    time = np.asarray(result.time, dtype=float)
    ax = _new_axes(ax)
    if force.shape[1] == 0:
        _no_data(ax, "no couplings: a single vehicle")
        return _finish(ax, f"Coupling forces: {_scenario_name(result)}", "", "", 0)
    bound = float(np.max(np.abs(force))) or 1.0
    image = ax.imshow(
        force.T,
        aspect="auto",
        origin="lower",
        interpolation="nearest",
        cmap="RdBu_r",
        vmin=-bound,
        vmax=bound,
        extent=(float(time[0]), float(time[-1]), 0.5, force.shape[1] + 0.5),
    )
    ax.get_figure().colorbar(image, ax=ax, label="coupling force [kN] (compression +, tension −)")
    ax.yaxis.get_major_locator().set_params(integer=True)
    _finish(
        ax,
        f"Coupling forces along the train: {_scenario_name(result)}",
        "time [s]",
        "coupling number from the front [-]",
        0,
    )
    ax.grid(False)  # no lines across the map
    return ax


def plot_brake_forces(result: Any, ax: Axes | None = None) -> Axes:
    """Retarding brake force of every vehicle against time (friction brake after any WSP
    limit, plus the track or eddy-current brake): with wheel-slide protection, its cycles.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s] and ``brake_force`` [N].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    Axes
        The axes drawn on, force [kN] against time [s].
    """
    force = np.asarray(result.brake_force, dtype=float) / NEWTON_PER_KILONEWTON
    return _plot_per_vehicle(result, ax, force, "Brake force", "brake force [kN]")


def plot_adhesion(result: Any, ax: Axes | None = None, vehicles: Iterable[int] | None = None):
    """Adhesion used by the friction brake (solid) and available (dashed, same colour) of a
    few vehicles against time, for a run with an adhesion model.

    Parameters
    ----------
    result : Result
        A simulation result; uses ``time`` [s], ``adhesion_used`` and ``adhesion_available``
        [-].
    ax : Axes, optional
        Axes to draw on; a new figure when omitted.
    vehicles : iterable of int, optional
        Vehicles to show, numbered from 1; default the first, the middle and the last with an
        adhesion model.

    Returns
    -------
    Axes
        The axes drawn on, adhesion [-] against time [s]. Without an adhesion model (no
        vehicle with wheel-slide protection, or a track without ``adhesion``) the axes say so.

    Raises
    ------
    ValueError
        If a vehicle number is outside the train.
    """
    available = np.asarray(result.adhesion_available, dtype=float)
    used = np.asarray(result.adhesion_used, dtype=float)
    limited = [i for i in range(available.shape[1]) if np.any(np.isfinite(available[:, i]))]
    if vehicles is None:
        chosen = sorted({limited[0], limited[len(limited) // 2], limited[-1]}) if limited else []
    else:
        chosen = [v - 1 for v in vehicles]
    for i in chosen:
        if not 0 <= i < used.shape[1]:
            raise ValueError(f"vehicle {i + 1} is outside the train (1 … {used.shape[1]})")
    ax = _new_axes(ax)
    if not chosen:
        _no_data(ax, "no adhesion model (no vehicle with WSP on a track with adhesion)")
    labels = _vehicle_labels(result, used.shape[1])
    for i in chosen:
        (line,) = ax.plot(result.time, used[:, i], label=f"{labels[i]}: used")
        ax.plot(
            result.time,
            available[:, i],
            linestyle="--",
            color=line.get_color(),
            label=f"{labels[i]}: available",
        )
    return _finish(
        ax,
        f"Adhesion: {_scenario_name(result)}",
        "time [s]",
        "adhesion [-]",
        2 * len(chosen),
        outside=True,
    )


def _png_bytes(ax: Axes) -> bytes:
    """Render the figure holding ``ax`` to PNG bytes."""
    buffer = io.BytesIO()
    ax.get_figure().savefig(buffer, format="png")
    return buffer.getvalue()


def render_run_figures(result: Any, names: Iterable[str] | None = None) -> dict[str, bytes]:
    """Render the figures of one run to PNG, by file name, without writing anything.

    Parameters
    ----------
    result : Result
        The run.
    names : iterable of str, optional
        Render only these of :data:`RUN_FIGURES` (all by default).

    Returns
    -------
    dict of str to bytes
        ``coupling_forces.png``, ``coupling_forces_onset.png`` (when the onset of braking
        is shorter than :data:`brakewave.metrics.ONSET_SHARE` of the run), ``peak_forces.png``,
        ``coupling_travel.png``, ``speed.png``,
        ``brake_cylinder_pressure.png`` and ``brake_forces.png`` (for a result with brake
        forces); ``brake_pipe_pressure.png`` for a schedule of commands; ``adhesion.png`` for
        a run with an adhesion model.
    """
    wanted = set(RUN_FIGURES if names is None else names)
    plots = {
        "coupling_forces.png": plot_coupling_forces,
        "coupling_forces_onset.png": plot_coupling_forces_onset,
        "peak_forces.png": plot_peak_forces,
        "speed.png": plot_speed,
        "brake_cylinder_pressure.png": plot_brake_cylinder_pressure,
    }
    if getattr(result.metrics, "buffer_stroke_used", None) is not None:
        plots["coupling_travel.png"] = plot_coupling_travel
    if getattr(result, "acceleration", None) is not None:
        plots["acceleration.png"] = plot_acceleration
    if not _onset_is_short(result):  # the whole run's figure shows it as well
        del plots["coupling_forces_onset.png"]
    if np.shape(result.coupling_force)[1] > MAX_LEGEND_LINES:  # lines no longer told apart
        plots["coupling_force_map.png"] = plot_coupling_force_map
    if getattr(result, "brake_force", None) is not None:
        plots["brake_forces.png"] = plot_brake_forces
    command = getattr(getattr(result, "scenario", None), "brake_command", None)
    if getattr(command, "kind", None) == "schedule" and hasattr(result, "brake_pipe_pressure"):
        plots["brake_pipe_pressure.png"] = plot_brake_pipe_pressure  # (an emergency: a step)
    available = getattr(result, "adhesion_available", None)
    if available is not None and np.any(np.isfinite(available)):
        plots["adhesion.png"] = plot_adhesion
    if getattr(result, "position", None) is not None:
        plots["braking_curve.png"] = plot_braking_curve
    return {  # in the order of RUN_FIGURES, whichever process draws which
        name: _png_bytes(plots[name](result, ax=_file_axes()))
        for name in RUN_FIGURES
        if name in plots and name in wanted
    }


def render_comparison_figure(results: Sequence[Any], labels: Sequence[str] | None) -> bytes:
    """Render the peak-force comparison of several results to PNG bytes."""
    return _png_bytes(plot_peak_forces(results, ax=_file_axes(), labels=labels))


def render_comparison_braking_curves(results: Sequence[Any], labels: Sequence[str] | None) -> bytes:
    """Render the braking curves of several results in one figure to PNG bytes."""
    return _png_bytes(plot_braking_curve(results, ax=_file_axes(), labels=labels))


def save_run_figures(result: Any, directory: str | Path) -> list[Path]:
    """Write the figures of one run into ``directory`` (created if needed), atomically.

    All figures are rendered before the first file is written.

    Returns
    -------
    list of Path
        The files written.
    """
    from brakewave.io.results_files import write_payloads

    return write_payloads(directory, render_run_figures(result))


def save_comparison_figure(
    results: Sequence[Any], labels: Sequence[str] | None, path: str | Path
) -> Path:
    """Write the peak-force comparison of several results to the PNG file ``path``, atomically.

    Returns
    -------
    Path
        The file written.
    """
    from brakewave.io.results_files import atomic_write_bytes

    data = render_comparison_figure(results, labels)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return atomic_write_bytes(path, data)
