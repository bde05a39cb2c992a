"""Result files: tables (CSV, Parquet), the run summary (JSON) and the peak forces per coupling.

Every file is written atomically (:func:`atomic_write`: a temporary file in the same directory,
then :func:`os.replace`), and every file's content is computed before the first file is
written, so an interrupted or failed run never leaves a half-written output behind.

All quantities in the files are SI, under the names used everywhere in brakewave
(``coupling_force`` [N], positive = compression, negative = tension; couplings numbered
1 … n−1 from the front).
"""

from __future__ import annotations

import io
import json
import logging
import math
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
import pandas as pd

__all__ = [
    "PEAK_COLUMNS",
    "atomic_write",
    "atomic_write_bytes",
    "comparison_frame",
    "peaks_frame",
    "render_comparison",
    "render_run_outputs",
    "summary_json",
    "write_comparison",
    "write_payloads",
    "write_run_outputs",
]

logger = logging.getLogger(__name__)

#: Columns of ``peaks.csv`` and (after ``scenario``) of ``comparison.csv``.
PEAK_COLUMNS = (
    "coupling",
    "max_compression",
    "max_compression_time",
    "max_tension",
    "max_tension_time",
    "max_compression_deflection",
    "max_tension_deflection",
    "buffer_stroke_used",
    "draw_gear_stroke_used",
)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()
"""Mode of the files written: as ``open()`` would create them under the process's umask."""


def atomic_write(path: str | Path, writer: Callable[[IO[bytes]], object]) -> Path:
    """Write a file atomically: ``writer`` fills a temporary file that then replaces ``path``.

    The temporary file lives in the same directory (so :func:`os.replace` is atomic), is flushed
    to disk before the rename and is removed if ``writer`` fails; ``path`` then keeps whatever it
    held before.

    Parameters
    ----------
    path : str or Path
        The file to write; its directory must exist.
    writer : callable
        Called with the open binary temporary file.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as file:
            writer(file)
            file.flush()
            os.fsync(file.fileno())
        os.chmod(temporary, _FILE_MODE)  # mkstemp makes it private (0600)
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    logger.debug("wrote %s", path)
    return path


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (see :func:`atomic_write`)."""
    return atomic_write(path, lambda file: file.write(data))


def write_payloads(directory: str | Path, payloads: Mapping[str, bytes]) -> list[Path]:
    """Create ``directory`` if needed and write each ``{file name: content}`` atomically.

    Returns
    -------
    list of Path
        The files written, in the order of ``payloads``.

    Raises
    ------
    NotADirectoryError
        If ``directory`` or one of its parents is an existing file.
    """
    directory = Path(directory)
    for place in (directory, *directory.parents):
        if place.exists() and not place.is_dir():
            raise NotADirectoryError(
                f"cannot write the results into {directory}: {place} is a file, not a directory"
            )
    directory.mkdir(parents=True, exist_ok=True)
    return [atomic_write_bytes(directory / name, data) for name, data in payloads.items()]


def _jsonable(value: Any) -> Any:
    """``value`` with numpy scalars and arrays as Python objects and NaN/inf as None."""
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    return value


def summary_json(result: Any) -> str:
    """``result.summary()`` as indented, strict JSON (non-finite numbers become ``null``)."""
    return json.dumps(_jsonable(result.summary()), indent=2, allow_nan=False) + "\n"


def peaks_frame(result: Any) -> pd.DataFrame:
    """Peak forces per coupling.

    Returns
    -------
    DataFrame
        Columns ``coupling`` [-] (1 … n−1 from the front), ``max_compression`` [N],
        ``max_compression_time`` [s], ``max_tension`` [N, magnitude], ``max_tension_time``
        [s], the largest deflections ``max_compression_deflection`` and
        ``max_tension_deflection`` [m, magnitude], and the shares of the strokes they used,
        ``buffer_stroke_used`` and ``draw_gear_stroke_used`` [-] (above 1: solid).
    """
    metrics = result.metrics
    frame = pd.DataFrame(
        {name: np.asarray(getattr(metrics, name), dtype=float) for name in PEAK_COLUMNS[1:]}
    )
    frame.insert(0, "coupling", np.arange(1, len(frame) + 1))
    return frame


def comparison_frame(results: Sequence[Any], labels: Sequence[str]) -> pd.DataFrame:
    """Peak forces of several results, one row per scenario × coupling.

    Returns
    -------
    DataFrame
        Column ``scenario`` (the label) followed by the columns of :func:`peaks_frame`.
    """
    if len(results) != len(labels):
        raise ValueError(f"got {len(labels)} labels for {len(results)} results")
    frames = []
    for result, label in zip(results, labels, strict=True):
        frame = peaks_frame(result)
        frame.insert(0, "scenario", label)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def _csv_bytes(frame: pd.DataFrame) -> bytes:
    """``frame`` as UTF-8 CSV without the index, floats at full precision."""
    return frame.to_csv(index=False).encode("utf-8")


def _parquet_bytes(frame: pd.DataFrame) -> bytes:
    """``frame`` as a Parquet file (pyarrow) without the index."""
    buffer = io.BytesIO()
    frame.to_parquet(buffer, engine="pyarrow", index=False)
    return buffer.getvalue()


def render_run_outputs(result: Any) -> dict[str, bytes]:
    """The content of every table file of one run, by file name, without writing anything.

    Returns
    -------
    dict of str to bytes
        ``vehicles.csv``, ``couplings.csv``, ``vehicles.parquet``, ``couplings.parquet``,
        ``summary.json`` and ``peaks.csv``.
    """
    vehicles = result.to_dataframe(table="vehicles")
    couplings = result.to_dataframe(table="couplings")
    return {
        "vehicles.csv": _csv_bytes(vehicles),
        "couplings.csv": _csv_bytes(couplings),
        "vehicles.parquet": _parquet_bytes(vehicles),
        "couplings.parquet": _parquet_bytes(couplings),
        "summary.json": summary_json(result).encode("utf-8"),
        "peaks.csv": _csv_bytes(peaks_frame(result)),
    }


def write_run_outputs(result: Any, directory: str | Path) -> list[Path]:
    """Write the tables, the summary and the peak forces of one run into ``directory``.

    Everything is computed first, then each file is written atomically; ``directory`` is
    created if needed.

    Returns
    -------
    list of Path
        The files written (see :func:`render_run_outputs`).
    """
    return write_payloads(directory, render_run_outputs(result))


def write_comparison(
    results: Sequence[Any], labels: Sequence[str], directory: str | Path
) -> list[Path]:
    """Write ``comparison.csv`` (one row per scenario × coupling) into ``directory``.

    Returns
    -------
    list of Path
        The file written.
    """
    return write_payloads(directory, render_comparison(results, labels))


def render_comparison(results: Sequence[Any], labels: Sequence[str]) -> dict[str, bytes]:
    """The content of ``comparison.csv`` (see :func:`comparison_frame`), by file name."""
    return {"comparison.csv": _csv_bytes(comparison_frame(results, labels))}
