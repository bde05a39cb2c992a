"""What a run report shows, gathered from a :class:`~brakewave.results.Result` or read back
from an output directory of ``brakewave run``.

:class:`RunData` is the one input of the run report, so a report rebuilt from files is the
same as one made right after the simulation. Reading a directory does not simulate again: the
time series come from ``vehicles.parquet`` and ``couplings.parquet``, the peaks from
``peaks.csv``, the key figures, energy audit and provenance from ``summary.json``; only the
braking-phase times (a function of the scenario alone) are recomputed by assembling the
resolved scenario recorded in the provenance.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from brakewave.scenario import Scenario

__all__ = [
    "REQUIRED_FILES",
    "ReportInputError",
    "RunData",
    "run_data_from_directory",
    "run_data_from_result",
]

#: Files of a run directory that a report is rebuilt from.
REQUIRED_FILES = ("summary.json", "vehicles.parquet", "couplings.parquet", "peaks.csv")


class ReportInputError(ValueError):
    """A run directory that a report cannot be built from (missing or inconsistent files)."""


@dataclass(frozen=True, eq=False)
class RunData:
    """Everything a run report shows (SI units; vehicle and coupling arrays front to rear).

    Attributes
    ----------
    scenario : Scenario
        The resolved scenario.
    summary : dict
        ``Result.summary()`` (key figures, energy audit, provenance).
    time : ndarray, shape (nt,)
        Output times [s].
    position, speed, brake_cylinder_pressure : ndarray, shape (nt, n)
        Distance covered [m], speed [m/s] and relative cylinder pressure [Pa] per vehicle.
    coupling_force : ndarray, shape (nt, n − 1)
        Force in each coupling [N], positive in compression.
    max_compression, max_tension : ndarray, shape (n − 1,)
        Peak compression and tension (magnitude) per coupling [N].
    first_phase_end_time, brake_effective_time : ndarray, shape (n,)
        End of each vehicle's first filling phase and time its brake force becomes positive [s].
    brake_force : ndarray, shape (nt, n), or None
        Retarding brake force of each vehicle [N] (None for a directory written without it).
    adhesion_used, adhesion_available : ndarray, shape (nt, n), or None
        Adhesion the friction brake demands and the available adhesion [-] (NaN without an
        adhesion model; see :class:`~brakewave.results.Result`).
    buffer_stroke_used, draw_gear_stroke_used : ndarray, shape (n − 1,), or None
        Share of the buffers' and of the draw gear's stroke each coupling used [-] (None for
        a directory written before ``peaks.csv`` had them).
    """

    scenario: Scenario
    summary: dict[str, Any]
    time: np.ndarray
    position: np.ndarray
    speed: np.ndarray
    brake_cylinder_pressure: np.ndarray
    coupling_force: np.ndarray
    max_compression: np.ndarray
    max_tension: np.ndarray
    first_phase_end_time: np.ndarray
    brake_effective_time: np.ndarray
    brake_force: np.ndarray | None = None
    adhesion_used: np.ndarray | None = None
    adhesion_available: np.ndarray | None = None
    buffer_stroke_used: np.ndarray | None = None
    draw_gear_stroke_used: np.ndarray | None = None

    @property
    def name(self) -> str:
        """Scenario name."""
        return self.scenario.name

    @property
    def n_vehicles(self) -> int:
        """Number of vehicles [-]."""
        return self.scenario.train.n_vehicles


def run_data_from_result(result: Any) -> RunData:
    """The report data of a fresh :class:`~brakewave.results.Result`."""
    m = result.metrics
    return RunData(
        scenario=result.scenario,
        summary=json.loads(_summary_text(result)),
        time=result.time,
        position=result.position,
        speed=result.speed,
        brake_cylinder_pressure=result.brake_cylinder_pressure,
        coupling_force=result.coupling_force,
        max_compression=np.asarray(m.max_compression, dtype=float),
        max_tension=np.asarray(m.max_tension, dtype=float),
        first_phase_end_time=np.asarray(m.first_phase_end_time, dtype=float),
        brake_effective_time=np.asarray(m.brake_effective_time, dtype=float),
        brake_force=result.brake_force,
        adhesion_used=result.adhesion_used,
        adhesion_available=result.adhesion_available,
        buffer_stroke_used=np.asarray(m.buffer_stroke_used, dtype=float),
        draw_gear_stroke_used=np.asarray(m.draw_gear_stroke_used, dtype=float),
    )


def _summary_text(result: Any) -> str:
    """The summary as strict JSON text (the same as ``summary.json``)."""
    from brakewave.io.results_files import summary_json

    return summary_json(result)


def _wide(frame: Any, label: str, column: str, count: int) -> np.ndarray:
    """A tidy table's ``column`` as an array (nt, count), rows by time, columns by ``label``."""
    table = frame.pivot(index="time", columns=label, values=column).sort_index()
    if table.shape[1] != count:
        raise ReportInputError(f"{label} table has {table.shape[1]} {label}s, expected {count}")
    return table.to_numpy(dtype=float)


def _read_scenario(summary: dict[str, Any], path: Path) -> Scenario:
    """The resolved scenario recorded in ``summary.json``'s provenance."""
    try:
        return Scenario.model_validate(summary["provenance"]["scenario"])
    except (KeyError, TypeError, ValueError) as error:
        raise ReportInputError(f"{path}: no valid scenario in provenance ({error})") from None


def run_data_from_directory(directory: str | Path) -> RunData:
    """Read the report data back from an output directory of ``brakewave run``.

    Raises
    ------
    ReportInputError
        If a required file is missing or damaged, or the files do not fit together.
    """
    directory = Path(directory)
    missing = [name for name in REQUIRED_FILES if not (directory / name).is_file()]
    if missing:
        raise ReportInputError(
            f"{directory}: not a brakewave run directory (missing {', '.join(missing)})"
        )
    try:
        summary = json.loads((directory / "summary.json").read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise ReportInputError(f"{directory / 'summary.json'}: invalid JSON ({error})") from None
    scenario = _read_scenario(summary, directory / "summary.json")
    n = scenario.train.n_vehicles
    try:
        return _run_data(directory, scenario, summary, n)
    except ReportInputError:
        raise
    except (OSError, ValueError, KeyError) as error:  # a damaged or foreign table
        raise ReportInputError(
            f"{directory}: unreadable results table ({type(error).__name__}: {error})"
        ) from None


def _run_data(directory: Path, scenario: Any, summary: dict, n: int) -> RunData:
    """:class:`RunData` from the tables of a run directory."""
    import pandas as pd

    from brakewave.assembly import assemble
    from brakewave.metrics import brake_effective_times

    vehicles = pd.read_parquet(directory / "vehicles.parquet")
    couplings = pd.read_parquet(directory / "couplings.parquet")
    peaks = pd.read_csv(directory / "peaks.csv")
    problem = assemble(scenario)
    return RunData(
        scenario=scenario,
        summary=summary,
        time=np.sort(vehicles["time"].unique()).astype(float),
        position=_wide(vehicles, "vehicle", "position", n),
        speed=_wide(vehicles, "vehicle", "speed", n),
        brake_cylinder_pressure=_wide(vehicles, "vehicle", "brake_cylinder_pressure", n),
        coupling_force=_coupling_force(couplings, n, vehicles["time"].nunique()),
        max_compression=peaks["max_compression"].to_numpy(dtype=float),
        max_tension=peaks["max_tension"].to_numpy(dtype=float),
        first_phase_end_time=np.asarray(problem.first_phase_end, dtype=float),
        brake_effective_time=np.asarray(brake_effective_times(problem), dtype=float),
        **{
            name: _wide(vehicles, "vehicle", name, n)
            for name in ("brake_force", "adhesion_used", "adhesion_available")
            if name in vehicles.columns
        },
        **{
            name: peaks[name].to_numpy(dtype=float)
            for name in ("buffer_stroke_used", "draw_gear_stroke_used")
            if name in peaks.columns
        },
    )


def _coupling_force(couplings: Any, n: int, nt: int) -> np.ndarray:
    """Coupling forces (nt, n − 1) from the tidy couplings table (no columns for one vehicle)."""
    if n == 1:
        return np.zeros((nt, 0))
    return _wide(couplings, "coupling", "coupling_force", n - 1)
