"""The response object of a simulation: named arrays, metrics, tables and plots.

Sign convention everywhere: vehicle 1 is the front; couplings are numbered 1 … n − 1 from the
front (coupling j joins vehicles j and j + 1); a positive coupling force or deflection is
compression (buffers), a negative one tension (draw gear). Tension peaks are reported as
magnitudes.
"""

from __future__ import annotations

import math
import platform
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from brakewave.components.brake import WEAKEST_CYLINDER
from brakewave.metrics import Metrics
from brakewave.scenario import Scenario

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "COLUMN_UNITS",
    "WET_RAIL_ADHESION",
    "Result",
    "SolverStats",
    "implausible_values",
    "mean_deceleration",
    "not_stopped_note",
    "ranges",
    "restarted_note",
    "run_notes",
]

COLUMN_UNITS = {
    "time": "s",
    "vehicle": "-",
    "coupling": "-",
    "position": "m",
    "speed": "m/s",
    "acceleration": "m/s²",
    "brake_cylinder_pressure": "Pa",
    "brake_pipe_pressure": "Pa",
    "brake_force": "N",
    "adhesion_used": "-",
    "adhesion_available": "-",
    "coupling_force": "N",
    "coupling_deflection": "m",
    "max_compression": "N",
    "max_compression_time": "s",
    "max_tension": "N",
    "max_tension_time": "s",
    "max_compression_deflection": "m",
    "max_tension_deflection": "m",
    "buffer_stroke_used": "-",
    "draw_gear_stroke_used": "-",
}
"""SI unit of every column of :meth:`Result.to_dataframe` and :meth:`Result.peaks_dataframe`
(also in each frame's ``attrs["units"]``; docs/outputs.md)."""


@dataclass(frozen=True)
class SolverStats:
    """Cost of the integration."""

    accepted_steps: int
    rejected_steps: int
    rhs_evaluations: int
    wall_time: float
    status: str


@dataclass(frozen=True, eq=False, repr=False)
class Result:
    """Time series and metrics of one run (SI units).

    Attributes
    ----------
    scenario : Scenario
        The resolved scenario that ran (with the engine and tolerance that ran).
    engine : str
        ``"fast"`` or ``"scipy"``.
    tolerance : float
        Relative tolerance of the run [-].
    time : ndarray, shape (nt,)
        Output times [s].
    position, speed, acceleration : ndarray, shape (nt, n)
        Distance covered [m], speed [m/s] and acceleration [m/s²] of each vehicle.
    brake_cylinder_pressure, brake_force : ndarray, shape (nt, n)
        Relative cylinder pressure [Pa] and retarding brake force (magnitude) [N].
    brake_pipe_pressure : ndarray, shape (nt, n)
        Relative brake-pipe pressure at each vehicle [Pa], as its distributor sees the
        command: the 5 bar running pressure less the driver's reduction, reaching the
        vehicle after the wave's delay; 0 once an emergency has vented the pipe
        (:func:`brakewave.physics.commands.brake_pipe_pressure`: a pure delay, not a fluid
        model of the pipe).
    coupling_force, coupling_deflection : ndarray, shape (nt, n − 1)
        Force [N] and deflection [m] of each coupling, positive in compression.
    adhesion_used : ndarray, shape (nt, n)
        Adhesion the friction brake demands of the rail [-]: its retarding force (after the
        wheel-slide protection's limit, where there is one) / (``mass_total`` · g). Given for
        every vehicle, with or without WSP (0 for an unbraked vehicle); the track and
        eddy-current brakes, which do not act through the wheels, are not included.
    adhesion_available : ndarray, shape (nt, n)
        Available wheel–rail adhesion μ_i [-]; NaN for a vehicle without wheel-slide
        protection and for every vehicle when the track has no ``adhesion`` (no vehicle is
        then adhesion-limited).
    metrics : Metrics
        Stopping distance and time, peaks, braking phases, energy audit.
    stats : SolverStats
        The integrator's work: accepted and rejected steps, right-hand-side evaluations,
        wall time [s] and status.
    provenance : dict
        What produced the run (:func:`provenance`): package and library versions, engine,
        tolerance, seed and the resolved scenario, as in ``summary.json``.
    """

    scenario: Scenario
    engine: str
    tolerance: float
    time: np.ndarray
    position: np.ndarray
    speed: np.ndarray
    acceleration: np.ndarray
    brake_cylinder_pressure: np.ndarray
    brake_pipe_pressure: np.ndarray
    brake_force: np.ndarray
    coupling_force: np.ndarray
    coupling_deflection: np.ndarray
    adhesion_used: np.ndarray
    adhesion_available: np.ndarray
    metrics: Metrics
    stats: SolverStats
    provenance: dict[str, Any] = field(default_factory=dict)

    def __repr__(self) -> str:
        """One line of key figures (the arrays are attributes; :meth:`summary` has more)."""
        m = self.metrics
        parts = [
            f"scenario={self.scenario.name!r}",
            f"engine={self.engine!r}",
            f"tolerance={self.tolerance:g}",
            f"vehicles={self.n_vehicles}",
            f"samples={self.time.size} to {self.time[-1]:.2f} s",
        ]
        if m.stopped:
            parts.append(f"stopped in {m.stopping_distance:.1f} m, {m.stopping_time:.2f} s")
        else:
            parts.append("not stopped")
        if self.n_couplings:
            for side, peaks in (("compression", m.max_compression), ("tension", m.max_tension)):
                j = int(np.argmax(peaks))
                where = f"coupling {j + 1}" if peaks[j] > NO_LOAD else "no coupling loaded"
                parts.append(f"max {side} {peaks[j] / 1e3:.1f} kN ({where})")
        return f"Result({', '.join(parts)})"

    @property
    def n_vehicles(self) -> int:
        """Number of vehicles."""
        return self.speed.shape[1]

    @property
    def n_couplings(self) -> int:
        """Number of couplings."""
        return self.coupling_force.shape[1]

    def summary(self) -> dict[str, Any]:
        """Key figures as a JSON-serialisable dict (SI units; couplings numbered from 1).

        ``train_mass`` is the sum of the vehicles' masses with their loads [kg];
        ``mean_deceleration`` is v² / (2 s) from the front's speed at the brake command and
        the stopping distance [m/s²] (None if the train did not stop).

        ``slide_events`` and ``max_adhesion_used`` are the train's total and maximum;
        ``slide_events_per_vehicle`` and ``max_adhesion_used_per_vehicle`` give each vehicle's
        value (lists in vehicle order, front first; :attr:`~brakewave.metrics.Metrics.slide_events`,
        :attr:`~brakewave.metrics.Metrics.max_adhesion_used`). ``couplings_solid_in_compression``
        and ``couplings_solid_in_tension`` number the couplings whose buffers or draw gear went
        beyond their stroke (:func:`~brakewave.metrics.solid_couplings`);
        ``max_buffer_stroke_used`` and ``max_draw_gear_stroke_used`` are the largest shares
        of a stroke any coupling used (:func:`~brakewave.metrics.stroke_used`). A peak of at
        most :data:`NO_LOAD` (1 µN, rounding: an EP train of identical vehicles braking at
        once) has no coupling or time (None), as in a study's table.
        """
        m = self.metrics
        summary: dict[str, Any] = {
            "scenario": self.scenario.name,
            "stopped": bool(m.stopped),
            "stopping_distance": _num(m.stopping_distance),
            "stopping_time": _num(m.stopping_time),
            "max_compression": None,
            "max_compression_coupling": None,
            "max_compression_time": None,
            "max_tension": None,
            "max_tension_coupling": None,
            "max_tension_time": None,
            "all_forces_equal_time": _num(m.all_forces_equal_time),
            "train_mass": float(self.scenario.train.mass),
            "mean_deceleration": _num(
                mean_deceleration(self.scenario, self.time, self.speed, m.stopping_distance)
            ),
            "max_deceleration": _num(float(np.max(m.max_deceleration))),
            "energy_residual": _num(m.energy["residual"]),
            "slide_events": int(np.sum(m.slide_events)),
            "max_adhesion_used": _num(float(np.max(m.max_adhesion_used))),
            "slide_events_per_vehicle": [int(k) for k in m.slide_events],
            "max_adhesion_used_per_vehicle": [_num(a) for a in m.max_adhesion_used],
            "couplings_solid_in_compression": [
                int(j) + 1 for j in np.flatnonzero(m.solid_compression)
            ],
            "couplings_solid_in_tension": [int(j) + 1 for j in np.flatnonzero(m.solid_tension)],
            "max_buffer_stroke_used": None,
            "max_draw_gear_stroke_used": None,
            "energy": {k: _num(v) for k, v in m.energy.items()},
            "steps": self.stats.accepted_steps,
            "rejected_steps": self.stats.rejected_steps,
            "rhs_evaluations": self.stats.rhs_evaluations,
            "wall_time": self.stats.wall_time,
            "provenance": self.provenance,
        }
        if self.n_couplings:
            jc = int(np.argmax(m.max_compression))
            jt = int(np.argmax(m.max_tension))
            compressed = m.max_compression[jc] > NO_LOAD
            stretched = m.max_tension[jt] > NO_LOAD
            summary |= {
                "max_compression": float(m.max_compression[jc]),
                "max_compression_coupling": jc + 1 if compressed else None,
                "max_compression_time": float(m.max_compression_time[jc]) if compressed else None,
                "max_tension": float(m.max_tension[jt]),
                "max_tension_coupling": jt + 1 if stretched else None,
                "max_tension_time": float(m.max_tension_time[jt]) if stretched else None,
                "max_buffer_stroke_used": float(np.max(m.buffer_stroke_used)),
                "max_draw_gear_stroke_used": float(np.max(m.draw_gear_stroke_used)),
            }
        return summary

    def notes(self) -> list[str]:
        """What to know before trusting the numbers, in words: :func:`run_notes` (buffers
        gone solid, brakes that need more adhesion than a wet rail gives, a loose tolerance,
        ...), for a train that had not stopped, why (:func:`not_stopped_note`), and for one
        set moving again by a later command, where it first stood (:func:`restarted_note`);
        empty when nothing needs saying. ``brakewave run`` prints them."""
        notes = run_notes(self.summary(), self.scenario)
        extra = [not_stopped_note(self), restarted_note(self)]
        return [*notes, *(text for text in extra if text is not None)]

    def peaks_dataframe(self) -> pd.DataFrame:
        """Peak compression and tension of every coupling with their times: columns
        ``coupling`` [-] (1 = front), ``max_compression`` [N], ``max_compression_time`` [s],
        ``max_tension`` [N, magnitude], ``max_tension_time`` [s], and how far it travelled:
        ``max_compression_deflection``, ``max_tension_deflection`` [m, magnitude] and the
        shares of the stroke used, ``buffer_stroke_used``, ``draw_gear_stroke_used`` [-]
        (1 at the end of stroke; units also in ``frame.attrs["units"]``)."""
        from brakewave.io.results_files import peaks_frame

        frame = peaks_frame(self)
        frame.attrs["units"] = {name: COLUMN_UNITS[name] for name in frame.columns}
        return frame

    def to_dataframe(self, table: Literal["vehicles", "couplings"] = "vehicles") -> pd.DataFrame:
        """Tidy table: one row per output time and vehicle (or coupling), SI units.

        Parameters
        ----------
        table : {"vehicles", "couplings"}
            Which table.

        Returns
        -------
        DataFrame
            ``"vehicles"``: columns ``time`` [s], ``vehicle`` [-] (1 = front), ``position``
            [m], ``speed`` [m/s], ``acceleration`` [m/s²], ``brake_cylinder_pressure`` [Pa],
            ``brake_pipe_pressure`` [Pa], ``brake_force`` [N], ``adhesion_used`` [-] and
            ``adhesion_available`` [-].
            ``"couplings"``: ``time`` [s], ``coupling`` [-] (1 = front), ``coupling_force``
            [N] and ``coupling_deflection`` [m], positive in compression. The names are those
            of the attributes (and of ``vehicles.csv``, ``couplings.csv``); the units are not
            part of them but in ``frame.attrs["units"]`` (:data:`COLUMN_UNITS`).

        Raises
        ------
        ValueError
            For another ``table``.
        """
        import pandas as pd

        nt = self.time.size
        if table == "vehicles":
            columns = {
                "position": self.position,
                "speed": self.speed,
                "acceleration": self.acceleration,
                "brake_cylinder_pressure": self.brake_cylinder_pressure,
                "brake_pipe_pressure": self.brake_pipe_pressure,
                "brake_force": self.brake_force,
                "adhesion_used": self.adhesion_used,
                "adhesion_available": self.adhesion_available,
            }
            label, count = "vehicle", self.n_vehicles
        elif table == "couplings":
            columns = {
                "coupling_force": self.coupling_force,
                "coupling_deflection": self.coupling_deflection,
            }
            label, count = "coupling", self.n_couplings
        else:
            raise ValueError(f"unknown table {table!r}; valid: 'vehicles', 'couplings'")
        data = {
            "time": np.repeat(self.time, count),
            label: np.tile(np.arange(1, count + 1), nt),
        }
        data |= {name: values.reshape(-1) for name, values in columns.items()}
        frame = pd.DataFrame(data)
        frame.attrs["units"] = {name: COLUMN_UNITS[name] for name in frame.columns}
        return frame

    def save(self, directory: str | Path, figures: bool = True) -> list[Path]:
        """Write tables, ``summary.json`` and figures into ``directory``; returns the paths.
        Everything is rendered in memory first, then each file is written atomically.

        The files: ``vehicles.csv``/``.parquet`` and ``couplings.csv``/``.parquet``
        (:meth:`to_dataframe`), ``summary.json`` (:meth:`summary`), ``peaks.csv``
        (:meth:`peaks_dataframe`) and, unless ``figures`` is False (drawing them takes most
        of the time), the figures of :func:`brakewave.plotting.render_run_figures`.
        ``brakewave report DIR`` rebuilds the HTML report from them."""
        from brakewave.io.results_files import render_run_outputs, write_payloads

        payloads = render_run_outputs(self)
        if figures:
            from brakewave.plotting import render_run_figures

            payloads |= render_run_figures(self)
        return write_payloads(directory, payloads)

    def plot_coupling_forces(self, ax=None, couplings=None, time_range=None):
        """Force in every coupling against time, optionally over ``time_range`` = (t0, t1)
        [s] only (see :mod:`brakewave.plotting`)."""
        from brakewave.plotting import plot_coupling_forces

        return plot_coupling_forces(self, ax=ax, couplings=couplings, time_range=time_range)

    def plot_coupling_forces_onset(self, ax=None):
        """Force in every coupling over the onset of braking (the run-in of the train)."""
        from brakewave.plotting import plot_coupling_forces_onset

        return plot_coupling_forces_onset(self, ax=ax)

    def plot_coupling_force_map(self, ax=None):
        """Force in every coupling against time as a colour map (long trains)."""
        from brakewave.plotting import plot_coupling_force_map

        return plot_coupling_force_map(self, ax=ax)

    def plot_acceleration(self, ax=None):
        """Acceleration of every vehicle against time, the largest deceleration marked."""
        from brakewave.plotting import plot_acceleration

        return plot_acceleration(self, ax=ax)

    def plot_braking_curve(self, ax=None):
        """Speed of the front vehicle against the distance from the brake command. Several
        runs in one figure: ``brakewave.plotting.plot_braking_curve([r1, r2], labels=...)``."""
        from brakewave.plotting import plot_braking_curve

        return plot_braking_curve(self, ax=ax)

    def plot_peak_forces(self, ax=None):
        """Peak compression and tension along the train. To compare runs in one figure,
        ``brakewave.plotting.plot_peak_forces([r1, r2], labels=["a", "b"])`` (one colour and
        label per run; calling this method on one axes twice draws both alike)."""
        from brakewave.plotting import plot_peak_forces

        return plot_peak_forces(self, ax=ax)

    def plot_coupling_travel(self, ax=None):
        """Share of the buffers' and draw gear's stroke each coupling used, along the train."""
        from brakewave.plotting import plot_coupling_travel

        return plot_coupling_travel(self, ax=ax)

    def plot_speed(self, ax=None):
        """Speed of every vehicle against time."""
        from brakewave.plotting import plot_speed

        return plot_speed(self, ax=ax)

    def plot_brake_pipe_pressure(self, ax=None):
        """:func:`brakewave.plotting.plot_brake_pipe_pressure` of this result."""
        from brakewave.plotting import plot_brake_pipe_pressure

        return plot_brake_pipe_pressure(self, ax=ax)

    def plot_brake_cylinder_pressure(self, ax=None):
        """Brake cylinder pressure of every vehicle against time."""
        from brakewave.plotting import plot_brake_cylinder_pressure

        return plot_brake_cylinder_pressure(self, ax=ax)

    def plot_brake_forces(self, ax=None):
        """Brake force of every vehicle against time (with WSP, its cycles)."""
        from brakewave.plotting import plot_brake_forces

        return plot_brake_forces(self, ax=ax)

    def plot_adhesion(self, ax=None, vehicles=None):
        """Adhesion used and available of a few vehicles against time (adhesion model)."""
        from brakewave.plotting import plot_adhesion

        return plot_adhesion(self, ax=ax, vehicles=vehicles)


WET_RAIL_ADHESION = 0.20
"""The upper end of a wet rail's adhesion (0.10–0.20, physics.md §2.4 [C]): a friction brake
that needs more, with nothing to limit it, is pointed out (:func:`run_notes`)."""


def ranges(numbers: list[int]) -> str:
    """``[1, 2, 3, 7]`` as ``"1–3, 7"``."""
    runs: list[list[int]] = []
    for k in numbers:
        if runs and k == runs[-1][1] + 1:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    return ", ".join(f"{a}–{b}" if b > a else f"{a}" for a, b in runs)


def run_notes(summary: dict[str, Any], scenario: Scenario) -> list[str]:
    """What a user should know before trusting a run's numbers, in words, from its
    ``summary()`` and scenario (so the report of a saved run shows the same as the command
    line): buffers or draw gear gone solid (their force then follows the stand-in solid
    stiffness); friction brakes that need more adhesion than a wet rail gives while nothing
    limits them to it (no adhesion model, or no WSP: their wheels never slide); a tolerance
    looser than :data:`LOOSE_TOLERANCE`; a negative stopping distance (the train rolled
    back); an energy audit that does not close (beyond :data:`ENERGY_RESIDUAL_LIMIT`);
    vehicles with WSP on a track without an adhesion model (their WSP never acts); a
    ``brake_command.time`` given with a schedule (the steps' own times apply)."""
    notes = []
    for side, elements in (("compression", "buffers"), ("tension", "draw gear")):
        couplings = summary.get(f"couplings_solid_in_{side}") or []
        if couplings:
            notes.append(
                f"the {elements} went solid (beyond their stroke) at "
                f"coupling{'s' if len(couplings) > 1 else ''} {ranges(couplings)}; the force "
                "there rises on the solid stiffness, a stand-in for the end stop (docs/model.md)"
            )
    used = summary.get("max_adhesion_used_per_vehicle") or []
    model = scenario.track.adhesion is not None
    high = [
        i + 1
        for i, (vehicle, demand) in enumerate(zip(scenario.train.vehicles, used, strict=False))
        if demand is not None
        and demand > WET_RAIL_ADHESION
        and not (model and vehicle.wsp is not None)
    ]
    if high:
        worst = max(float(used[k - 1]) for k in high)
        many = len(high) > 1
        notes.append(
            f"the friction brake{'s' if many else ''} of vehicle{'s' if many else ''} "
            f"{ranges(high)} need{'' if many else 's'} up to {worst:.2f} of wheel–rail adhesion, "
            "more than a wet rail gives (0.10–0.20; dry 0.20–0.40). Nothing limits the brake "
            "force to the adhesion here: on a wet rail these wheels would slide and the train "
            "stop later. A track [adhesion] model with wheel-slide protection limits it "
            "(docs/brake-equipment.md)"
        )
    command = scenario.brake_command
    if command.kind == "schedule" and "time" in command.model_fields_set:
        notes.append(
            f"brake_command.time = {command.time:g} s is not used with a schedule: the steps "
            f"give their own times (the first at {command.schedule[0].time:g} s)"
        )
    idle = [k for k, v in enumerate(scenario.train.vehicles, start=1) if v.wsp is not None]
    if idle and not model:
        many = len(idle) > 1
        notes.append(
            f"vehicle{'s' if many else ''} {ranges(idle)} {'have' if many else 'has'} wheel-slide "
            "protection ([wsp]), but the track has no adhesion model ([track.adhesion]): "
            "nothing limits the brakes to the adhesion, so the WSP never acts and no wheel "
            "slides (docs/brake-equipment.md)"
        )
    notes += implausible_values(scenario)
    tolerance = (summary.get("provenance") or {}).get("tolerance")
    if tolerance is not None and tolerance > LOOSE_TOLERANCE:
        notes.append(
            f"the tolerance {tolerance:g} is looser than {LOOSE_TOLERANCE:g}: peaks can be off by "
            "several per cent, and the engines then disagree (at 1e-2 the founding case's peak "
            "compression doubles); the default 1e-6 is within 0.05 % on every packaged case "
            "(docs/convergence.md)"
        )
    distance = summary.get("stopping_distance")
    if distance is not None and distance < 0.0:
        notes.append(
            f"the stopping distance is negative ({distance:,.1f} m): the train rolled back "
            "before its brakes held it, and stopped behind where the command found it"
        )
    residual = summary.get("energy_residual")
    if residual is not None and abs(residual) > ENERGY_RESIDUAL_LIMIT:
        notes.append(
            f"the energy audit does not close: residual {residual:.1e} of the initial kinetic "
            "energy, where a converged run gives below 1e-6 (a train barely moving, whose "
            "kinetic energy is smaller than the couplings' stored energy, or too loose a "
            "tolerance; docs/model.md, the energy audit)"
        )
    return notes


def restarted_note(result: Result) -> str | None:
    """For a stopped train that had come to rest once before a later command freed it (a
    release at standstill, the couplings relaxing), where its first standstill was and that
    the stopping distance and time are those of the final one; None otherwise."""
    command = result.scenario.brake_command
    metrics = result.metrics
    if not metrics.stopped or command.kind != "schedule":
        return None
    resting = np.all(np.asarray(result.speed) == 0.0, axis=1)
    if not resting.any():
        return None
    k = int(np.argmax(resting))
    first, start = float(result.time[k]), float(command.start_time)
    final = start + float(metrics.stopping_time)
    later = [step for step in command.schedule if first < step.time < final]
    if not later or final <= first:
        return None
    moved = float(result.position[-1, 0] - result.position[k, 0])
    way = "back" if moved < 0.0 else "on"
    return (
        f"the train first came to rest {first - start:.2f} s after the command, "
        f"{float(result.position[k, 0] - _front_at(result, start)):,.1f} m on; the "
        f"{later[0].action} at {later[0].time:g} s set it moving again ({abs(moved):.2f} m {way} "
        f"at the front), and it came to rest for good {final - start:.2f} s after the command: "
        "the stopping distance and time given are those of this final standstill"
    )


def _front_at(result: Result, when: float) -> float:
    """The front vehicle's position [m] at run time ``when`` (interpolated in the samples)."""
    return float(np.interp(when, result.time, result.position[:, 0]))


NO_LOAD = 1e-6
"""[N] A peak force up to this is rounding, not a load (an EP train of identical vehicles
braking at once: 3e-15 N); :meth:`Result.summary` gives it no coupling or time."""

LIGHTEST_VEHICLE = 1000.0
"""[kg] A vehicle lighter than this is pointed out: rail vehicles weigh tonnes, and a mass
written without a unit is read in kg (:func:`implausible_values`)."""
WEAKEST_MAGNET = 1000.0
"""[N] A track brake magnet attracting less than this (1 kN, against 35 to over 70 kN,
physics.md §2.3) is pointed out: a force written without a unit is read in N."""
FASTEST_TRAIN = 350.0 / 3.6
"""[m/s] 350 km/h, about the fastest trains in service: a higher initial speed is pointed
out (a speed written without a unit is read in m/s)."""


def mean_deceleration(scenario: Scenario, time, speed, stopping_distance) -> float:
    """v² / (2 s) [m/s²]: the front vehicle's speed at the brake command (from the run's
    ``time`` and ``speed`` histories) squared over twice the stopping distance, counted from
    the command; the deceleration a single mass would need for the same stop. NaN if the
    train did not stop."""
    distance = math.nan if stopping_distance is None else float(stopping_distance)
    if not (math.isfinite(distance) and distance > 0.0):
        return math.nan
    start = scenario.brake_command.start_time
    v = float(np.interp(start, np.asarray(time), np.asarray(speed)[:, 0]))
    return v * v / (2.0 * distance)


def _unit_forgotten(
    what: str,
    values: list[tuple[int, float]],
    limit: float,
    quantity: str,
    si: str,
    meant: str,
    aside=lambda value: "",
    least: str = "little",
) -> list[str]:
    """The note of :func:`implausible_values` for the values (vehicle number, SI value)
    below ``limit`` among ``values``, if any: ``what`` of those vehicles is the smallest of
    them in ``si`` units (``aside(value)`` after it), as a ``quantity`` written without its
    unit reads, where ``meant`` was meant."""
    small = [(k, v) for k, v in values if v < limit]
    if not small:
        return []
    many, value = len(small) > 1, min(v for _, v in small)
    return [
        f"{what} of vehicle{'s' if many else ''} {ranges([k for k, _ in small])} is "
        f"{f'as {least} as ' if many else ''}{value:g} {si}{aside(value)}: a {quantity} "
        f'written without a unit is read in {si} (write "{value:g} {meant}")'
    ]


def _light_masses(what: str, masses: list[tuple[int, float]], consequence: str) -> list[str]:
    """:func:`_unit_forgotten` for the masses (vehicle number, kg) lighter than
    :data:`LIGHTEST_VEHICLE`, ``consequence`` after the value."""
    return _unit_forgotten(what, masses, LIGHTEST_VEHICLE, "mass", "kg", "t", lambda _: consequence)


def implausible_values(scenario: Scenario) -> list[str]:
    """Values no train has, which a number written without its unit gives (it is read in SI
    units: 60 is 60 kg, 3.8 is 3.8 Pa, 100 is 100 m/s), in words: vehicles lighter than
    :data:`LIGHTEST_VEHICLE`, and a tare or a load lighter than it (of a vehicle with a
    load) or a load control's masses lighter than it, maximum cylinder pressures (and the
    empty stage's, under a load control) below :data:`WEAKEST_CYLINDER`, track brake
    magnets attracting less than :data:`WEAKEST_MAGNET`, an
    initial speed above :data:`FASTEST_TRAIN`, and service steps whose reduction is below the
    distributors' ``minimum_reduction`` (they apply no brake at all)."""
    notes = []
    vehicles = scenario.train.vehicles
    light = [k for k, v in enumerate(vehicles, start=1) if v.mass_total < LIGHTEST_VEHICLE]
    if light:
        mass, many = min(vehicles[k - 1].mass_total for k in light), len(light) > 1
        notes.append(
            f"vehicle{'s' if many else ''} {ranges(light)} weigh{'' if many else 's'} "
            f"{'as little as ' if many else ''}{mass:g} kg, where rail vehicles weigh tonnes: a "
            f'mass written without a unit is read in kg (write "{mass:g} t")'
        )
    laden = [(k, v) for k, v in enumerate(vehicles, start=1) if v.load > 0.0]
    if not light:  # a tare or a load in kg hides inside a total of tonnes
        notes += _light_masses("the tare", [(k, v.mass) for k, v in laden], "")
        notes += _light_masses("the load", [(k, v.load) for k, v in laden], "")
    for name, control in (
        ("changeover_mass", "two-stage"),
        ("empty_mass", "continuous"),
        ("loaded_mass", "continuous"),
    ):
        masses = [
            (k, getattr(v.distributor, name))
            for k, v in enumerate(vehicles, start=1)
            if v.distributor.load_control == control
        ]
        always = ", so its load control always sees a loaded vehicle"
        notes += _light_masses(f"the distributor's {name}", masses, always)
    magnets = [
        (k, v.track_brake.attraction_force)
        for k, v in enumerate(vehicles, start=1)
        if v.track_brake is not None
    ]
    notes += _unit_forgotten(
        "the track brake magnets' attraction_force", magnets, WEAKEST_MAGNET, "force", "N",
        "kN", lambda _: " (35 to over 70 kN is usual)", "low",
    )  # fmt: skip
    braked = [(k, v) for k, v in enumerate(vehicles, start=1) if v.brake is not None]
    for key, what, usual in (
        ("max_pressure", "the maximum cylinder pressure", ""),
        (
            "max_pressure_empty",
            "the empty stage's maximum cylinder pressure (max_pressure_empty)",
            ", 2.2 bar empty",
        ),
    ):
        pressures = [
            (k, getattr(v.distributor, key))
            for k, v in braked
            if key == "max_pressure" or v.distributor.load_control != "none"
        ]
        notes += _unit_forgotten(
            what, pressures, WEAKEST_CYLINDER, "pressure", "Pa", "bar",
            lambda p, usual=usual: f" ({p / 1e5:.3g} bar; 3.8 bar is usual{usual})", "low",
        )  # fmt: skip
    if scenario.initial_speed > FASTEST_TRAIN:
        speed = scenario.initial_speed
        notes.append(
            f"the initial speed is {speed * 3.6:,.0f} km/h, above the fastest trains' 350 km/h: "
            f'a speed written without a unit is read in m/s (write "{speed:g} km/h")'
        )
    command = scenario.brake_command
    least = min((v.distributor.minimum_reduction for _, v in braked), default=0.0)
    for k, step in enumerate(command.schedule if command.kind == "schedule" else (), start=1):
        if step.action == "service" and step.reduction < least:
            hint = ""
            if step.reduction < 0.01e5:
                hint = " (a pressure written without a unit is read in Pa: "
                hint += f'write "{step.reduction:g} bar")'
            notes.append(
                f"step {k} (service at {step.time:g} s) reduces the brake pipe by "
                f"{step.reduction / 1e5:.3g} bar, less than the distributors' minimum_reduction of "
                f"{least / 1e5:.3g} bar: it applies no brake{hint}"
            )
    return notes


_WHERE_MAX_TIME = (
    "in the [solver] table of the scenario file, or scenario.updated(solver={'max_time': ...}) "
    "in Python"
)
"""Where a user raises ``solver.max_time``, in :func:`not_stopped_note`'s words."""


def not_stopped_note(result: Result) -> str | None:
    """Why a run has no stopping distance and time, in words (None if the train stopped): it
    was still moving at ``solver.max_time``, or, where every vehicle had stopped once, what
    set it moving again: a later command, nothing to hold an unbraked vehicle, or brakes too
    weak to hold. Starts with the scenario's name."""
    if result.metrics.stopped:
        return None
    scenario = result.scenario
    limit = f"solver.max_time = {scenario.solver.max_time:g} s"
    first_stops = result.metrics.vehicle_stopping_time
    if not all(math.isfinite(t) for t in first_stops):
        command = scenario.brake_command.start_time
        if command >= float(result.time[-1]):
            return (
                f"{scenario.name} had not stopped at {limit}: the brake command comes at "
                f"{command:g} s, after the run's end, so there is no stopping distance or time "
                f"(raise max_time beyond the command: {_WHERE_MAX_TIME})"
            )
        if not np.any(np.asarray(result.brake_force) > 0.0):
            return (
                f"{scenario.name} had not stopped at {limit}: no brake applied at all, so there "
                "is no stopping distance or time (the notes above may say why; a service step "
                "below the distributors' minimum_reduction, or a drop slower than their "
                "insensitivity, does not brake)"
            )
        return (
            f"{scenario.name} had not stopped at {limit}: no stopping distance "
            f"or time (raise max_time: {_WHERE_MAX_TIME})"
        )
    from brakewave.assembly import assemble
    from brakewave.physics.resistance import resistance_coefficients

    def holds_nothing(vehicle: Any) -> bool:  # no brake, and R(0) = 0
        a, _, c, dv = resistance_coefficients(vehicle.resistance, vehicle.mass_total)
        return vehicle.brake is None and (not scenario.running_resistance or a + c * dv * dv <= 0)

    moving = [i + 1 for i in range(result.n_vehicles) if result.speed[-1, i] != 0.0]
    which = f" (vehicle{'s' if len(moving) > 1 else ''} {ranges(moving)})" if moving else ""
    text = (
        f"{scenario.name} was moving again at {limit}{which} after each of its "
        "vehicles had stopped: no stopping distance or time. "
    )
    free = [k for k in moving if holds_nothing(scenario.train.vehicles[k - 1])]
    if assemble(scenario).hold_until > max(first_stops):
        return text + "A later command released the brakes."
    if free:
        many = len(free) > 1
        moves = (
            "the gradient rolls the train away"
            if scenario.track.sloped
            else "the couplings keep it rocking"
        )
        return text + (
            f"Vehicle{'s' if many else ''} {ranges(free)} ha{'ve' if many else 's'} neither a "
            f"brake nor running resistance, so nothing holds it at standstill and {moves}: "
            "switch running_resistance on or give it a brake."
        )
    return (
        text
        + "Their brakes (and resistance) cannot hold them against the gradient and the couplings."
    )


LOOSE_TOLERANCE = 1e-5
"""A tolerance looser than this is pointed out (:func:`run_notes`; docs/convergence.md)."""
ENERGY_RESIDUAL_LIMIT = 1e-3
"""An energy residual beyond this is pointed out (:func:`run_notes`)."""


def _num(value: float) -> float | None:
    """A float for JSON (None for NaN)."""
    value = float(value)
    return None if np.isnan(value) else value


def provenance(scenario: Scenario, engine: str, tolerance: float) -> dict[str, Any]:
    """What produced a run: package and library versions, engine, tolerance, seed and the
    resolved scenario with every default."""
    import numba
    import scipy

    from brakewave import __version__

    return {
        "package": "brakewave",
        "version": __version__,
        "engine": engine,
        "tolerance": tolerance,
        "seed": scenario.seed,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "scipy": scipy.__version__,
        "scenario": scenario.model_dump(mode="json"),
    }
