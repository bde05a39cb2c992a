"""Run a study: chunks of variants on a local process pool or a Dask cluster, written as they
finish, resumed after an interruption.

Output directory::

    DIR/study.json               the study file, its fingerprint, seed, counts, version and
                                 the scheme of the random draws
    DIR/chunks/chunk-XXXXX.parquet   one file per finished chunk (written atomically)
    DIR/results.parquet, .csv    the table, a row per variant, sorted by variant id
    DIR/summary.json, *.png      statistics and figures (:mod:`brakewave.studies.analysis`)

Chunk c holds variants ``c · chunk_size … (c + 1) · chunk_size − 1``. A chunk file is either
complete or absent, so on restart the chunks already on disk are kept, untouched, and only the
missing ones are computed.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing import get_context, parent_process
from pathlib import Path

import pandas as pd

from brakewave.errors import BrakewaveError, ScenarioError
from brakewave.io.results_files import atomic_write, atomic_write_bytes
from brakewave.studies.evaluate import METRICS, evaluate
from brakewave.studies.spec import Study
from brakewave.studies.variants import DRAW_SCHEME, check_draws, count, variant

__all__ = [
    "ResumeError",
    "StudyRun",
    "chunk_ranges",
    "compute_chunk",
    "run_study",
    "study_outputs",
    "table_payloads",
    "workers_worth",
    "write_tables",
]

logger = logging.getLogger(__name__)
_CHUNK_DIR = "chunks"
_STUDY = None  # the study of a local worker process (set by its initializer)

#: Called with (variants finished, variants in total) as chunks finish.
Progress = Callable[[int, int], None]


class ResumeError(BrakewaveError, ValueError):
    """The output directory holds the results of another study."""


class SchedulerError(BrakewaveError, RuntimeError):
    """The Dask scheduler of ``scheduler=`` cannot be reached (a wrong address, or none
    listening there)."""


@dataclass(frozen=True)
class StudyRun:
    """What :func:`run_study` did.

    Attributes
    ----------
    table : DataFrame
        A row per variant, sorted by ``variant``.
    directory : Path
        The output directory.
    computed, reused : int
        Chunks computed in this run and chunks found finished on disk [-].
    """

    table: pd.DataFrame
    directory: Path
    computed: int
    reused: int
    study: Study | None = None

    def save(self) -> list[Path]:
        """Write what ``brakewave study`` writes from the table into :attr:`directory`:
        ``results.parquet``, ``results.csv``, ``summary.json`` and the figures
        (:func:`study_outputs`), each file atomically; returns the paths."""
        from brakewave.io.results_files import write_payloads

        if self.study is None:
            raise ValueError("this StudyRun has no study to summarise; use study_outputs()")
        return write_payloads(self.directory, study_outputs(self.study, self.table))


def chunk_ranges(study: Study) -> list[tuple[int, int]]:
    """``(first, stop)`` variant ids of every chunk (stop excluded)."""
    n, size = count(study), study.chunk_size
    return [(first, min(first + size, n)) for first in range(0, n, size)]


def compute_chunk(study: Study, first: int, stop: int) -> pd.DataFrame:
    """The table rows of variants ``first … stop − 1`` (one task)."""
    rows = []
    for k in range(first, stop):
        columns, scenario = variant(study, k)
        rows.append(columns | evaluate(scenario))
    return pd.DataFrame(rows)


def _worker_init(study: Study) -> None:
    global _STUDY
    _STUDY = study
    _exit_with_parent()


def _exit_with_parent() -> None:
    """End this worker process as soon as its parent is gone, whatever killed the parent
    (SIGKILL, a crash): a daemon thread waits on the parent's sentinel (a pipe that closes,
    or on Windows the parent's process handle) and exits. Otherwise an orphaned worker would
    wait forever for tasks on a queue it holds open itself (and keep the resource tracker
    alive). A no-op outside a multiprocessing child."""
    parent = parent_process()
    if parent is None:
        return

    def watch() -> None:
        parent.join()  # returns once the parent process has ended
        os._exit(1)

    threading.Thread(target=watch, name="brakewave-parent-watch", daemon=True).start()


def _worker_chunk(first: int, stop: int) -> pd.DataFrame:
    return compute_chunk(_STUDY, first, stop)


def _chunk_path(directory: Path, first: int, study: Study) -> Path:
    return directory / _CHUNK_DIR / f"chunk-{first // study.chunk_size:05d}.parquet"


def _package_version() -> str:
    import brakewave

    return str(getattr(brakewave, "__version__", "unknown"))


def _manifest(study: Study) -> dict:
    return {
        "study": study.name,
        "study_file": study.file,
        "study_text": study.text,
        "fingerprint": study.fingerprint(),
        "seed": study.seed,
        "variants": count(study),
        "chunk_size": study.chunk_size,
        "output_step": study.output_step,
        "brakewave_version": _package_version(),
        "metrics": list(METRICS),
        "draws": DRAW_SCHEME,
    }


def prepare_directory(study: Study, directory: Path) -> None:
    """Create ``directory`` and its manifest, or check that it holds this very study."""
    manifest_path = directory / "study.json"
    (directory / _CHUNK_DIR).mkdir(parents=True, exist_ok=True)
    if manifest_path.exists():
        found = json.loads(manifest_path.read_text(encoding="utf-8"))
        if found.get("fingerprint") != study.fingerprint():
            raise ResumeError(
                f"{directory} holds the results of another study ({found.get('study_file')}); "
                "choose another output directory"
            )
        if found.get("metrics") != list(METRICS):  # chunks of an older brakewave
            raise ResumeError(
                f"{directory} holds chunks computed by a brakewave with other metrics "
                f"({found.get('brakewave_version', 'unknown')}); resuming would mix tables "
                "with and without them: choose another output directory, or remove this one"
            )
        if study.random and found.get("draws") != DRAW_SCHEME:  # drawn by an older brakewave
            raise ResumeError(
                f"{directory} holds chunks whose random draws an older brakewave made "
                f"({found.get('brakewave_version', 'unknown')}), by another scheme; resuming "
                "would mix two sets of draws: choose another output directory, or remove this one"
            )
        return
    payload = json.dumps(_manifest(study), indent=2).encode()
    atomic_write_bytes(manifest_path, payload)


def missing_chunks(study: Study, directory: Path) -> list[tuple[int, int]]:
    """The chunks with no finished file in ``directory``; stray temporaries are removed."""
    for stray in (directory / _CHUNK_DIR).glob(".chunk-*.tmp"):  # left by a killed run
        stray.unlink(missing_ok=True)
    return [r for r in chunk_ranges(study) if not _chunk_path(directory, r[0], study).exists()]


def _write_chunk(directory: Path, study: Study, first: int, table: pd.DataFrame) -> None:
    atomic_write(_chunk_path(directory, first, study), lambda f: table.to_parquet(f, index=False))


def _local(study: Study, chunks, workers: int) -> Iterator[tuple[int, pd.DataFrame]]:
    """Chunks computed in this process (one worker) or a process pool, as they finish."""
    if workers == 1:
        for first, stop in chunks:
            yield first, compute_chunk(study, first, stop)
        return
    context = get_context("spawn")  # fresh interpreters: no inherited threads or locks
    with ProcessPoolExecutor(workers, context, _worker_init, (study,)) as pool:
        try:
            futures = {pool.submit(_worker_chunk, first, stop): first for first, stop in chunks}
            for future in as_completed(futures):
                yield futures[future], future.result()
        except BaseException:  # interrupted (Ctrl-C, SIGTERM), closed early, or a task failed
            _stop_workers(pool)  # the chunks running not awaited: nobody would write them
            raise


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """Cancel the pending tasks of ``pool`` and terminate its worker processes now
    (``ProcessPoolExecutor.terminate_workers`` of Python 3.14, done alike before it). The
    pool's own thread cancels the tasks: cancelling them here as well could race with its
    marking them failed once a worker is gone (an InvalidStateError in that thread on 3.11)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    processes = dict(getattr(pool, "_processes", None) or {})
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes.values():
        with contextlib.suppress(ValueError, OSError):  # closed, or already gone
            if process.is_alive():
                process.terminate()


def _dask(study: Study, chunks, address: str) -> Iterator[tuple[int, pd.DataFrame]]:
    """Chunks computed on the Dask cluster at ``address``, as they finish."""
    from distributed import Client
    from distributed import as_completed as dask_completed

    try:
        client = Client(address)
    except (OSError, ValueError) as error:  # timed out, refused, or not an address
        raise SchedulerError(
            f"cannot connect to the Dask scheduler at {address!r}: {error} (an address such as "
            "'tcp://host:8786' of a running scheduler)"
        ) from error
    with client:
        shared = client.scatter(study, broadcast=True)
        futures = [client.submit(compute_chunk, shared, a, b, pure=False) for a, b in chunks]
        firsts = {f.key: a for f, (a, _) in zip(futures, chunks, strict=True)}
        try:
            for future in dask_completed(futures):
                yield firsts[future.key], future.result()
        finally:
            client.cancel(futures)


def run_study(
    study: Study,
    directory: str | Path,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Progress | None = None,
) -> StudyRun:
    """Run every variant of ``study`` not yet finished in ``directory``; assemble the table.

    Parameters
    ----------
    study : Study
        From :func:`brakewave.studies.load_study`.
    directory : str or Path
        Output directory; a directory of an interrupted run of the same study is resumed.
    workers : int, optional
        Local worker processes [-]. By default the first chunk runs in this process, and the
        rest on all cores (``os.cpu_count()``) if its time says they would take longer than
        a worker's start-up saves (:func:`workers_worth`), else here as well. Ignored with
        ``scheduler``.
    scheduler : str, optional
        Address of a Dask distributed scheduler (``"tcp://host:8786"``); brakewave must be
        installed on its workers.
    progress : callable, optional
        Called with (variants finished, variants in total) after every chunk.

    Raises
    ------
    ResumeError
        If ``directory`` holds another study's results.
    """
    directory = Path(directory)
    existed = directory.exists()
    new = not (directory / "study.json").exists()
    if new:
        check_draws(study)  # an invalid draw found before anything is written
    prepare_directory(study, directory)
    todo = missing_chunks(study, directory)
    total = count(study)
    done = total - sum(stop - first for first, stop in todo)
    if progress is not None:
        progress(done, total)
    sizes = dict(todo)
    try:
        with _source(study, todo, workers, scheduler) as finished:
            for first, table in finished:
                _write_chunk(directory, study, first, table)
                done += sizes[first] - first
                if progress is not None:
                    progress(done, total)
    except ScenarioError:  # an invalid draw: this study cannot be finished as written
        if new:  # nothing of it kept, so that the corrected study may use the directory
            _remove_start(directory, existed, finished=True)
        raise
    except BaseException:  # interrupted, or a worker lost: finished chunks kept to resume
        if new:
            _remove_start(directory, existed, finished=False)
        raise
    table = assemble_table(directory)
    return StudyRun(table, directory, len(todo), len(chunk_ranges(study)) - len(todo), study)


def _remove_start(directory: Path, existed: bool, *, finished: bool) -> None:
    """Undo :func:`prepare_directory` of a new study that failed: its manifest, the chunk
    folder, and the directory if this run created it. Finished chunks are removed only with
    ``finished`` (a drawn value out of range: the study must change, and its chunks would
    belong to another study); otherwise they are kept for a resume, and with them the
    manifest."""
    chunks = directory / _CHUNK_DIR
    done = sorted(chunks.glob("chunk-*.parquet"))
    if done and not finished:
        return
    for path in (*done, *chunks.glob(".chunk-*.tmp")):
        path.unlink(missing_ok=True)
    (directory / "study.json").unlink(missing_ok=True)
    with contextlib.suppress(OSError):
        chunks.rmdir()
        if not existed:
            directory.rmdir()


WORKER_START = 2.5
"""[s] What a local worker costs before its first variant: spawning it, importing brakewave
and loading the compiled kernels (measured on 2 cores, 2026-12-18: 32 variants of the
founding case took 0.4 s in this process and 2.5–3.1 s on 2 workers)."""


def workers_worth(remaining: float, cores: int, chunks: int) -> int:
    """How many local workers the default takes for chunks that would take ``remaining``
    seconds in this process: all ``cores`` (no more than there are ``chunks``) where that
    saves more than a worker's start-up (:data:`WORKER_START`), else 1 (this process)."""
    pool = max(1, min(cores, chunks))
    return pool if pool > 1 and remaining * (1.0 - 1.0 / pool) > WORKER_START else 1


def _adaptive(study: Study, chunks, cores: int) -> Iterator[tuple[int, pd.DataFrame]]:
    """The default without ``workers``: the first chunk in this process, timed; the rest on
    as many workers as its time says they pay for (:func:`workers_worth`). A study of 50
    founding-case variants took 8.8 s on 2 workers against 2.9 s in one process."""
    if cores == 1 or len(chunks) < 2:
        yield from _local(study, chunks, 1)
        return
    (first, stop), rest = chunks[0], chunks[1:]
    start = time.perf_counter()
    table = compute_chunk(study, first, stop)
    per_variant = (time.perf_counter() - start) / (stop - first)
    yield first, table
    remaining = per_variant * sum(b - a for a, b in rest)
    yield from _local(study, rest, workers_worth(remaining, cores, len(rest)))


@contextmanager
def _source(study: Study, todo, workers: int | None, scheduler: str | None):
    if scheduler is not None:
        generator = _dask(study, todo, scheduler)
    elif workers is None:
        generator = _adaptive(study, todo, os.cpu_count() or 1)
    else:
        generator = _local(study, todo, max(1, min(workers, len(todo) or 1)))
    try:
        yield generator
    finally:
        generator.close()


def assemble_table(directory: str | Path) -> pd.DataFrame:
    """All chunk files of ``directory`` as one table, sorted by variant id; the couplings of
    the peaks as whole numbers (missing where there is none)."""
    paths = sorted((Path(directory) / _CHUNK_DIR).glob("chunk-*.parquet"))
    tables = [pd.read_parquet(path) for path in paths]
    table = pd.concat(tables, ignore_index=True) if tables else pd.DataFrame({"variant": []})
    for column in ("max_compression_coupling", "max_tension_coupling"):
        if column in table:
            table[column] = table[column].round().astype("Int64")
    return table.sort_values("variant", kind="stable").reset_index(drop=True)


def table_payloads(table: pd.DataFrame) -> dict[str, bytes]:
    """``results.parquet`` and ``results.csv`` of a study table, in memory."""
    parquet, csv = io.BytesIO(), io.StringIO()
    table.to_parquet(parquet, index=False)
    table.to_csv(csv, index=False)
    return {"results.parquet": parquet.getvalue(), "results.csv": csv.getvalue().encode()}


def study_outputs(study: Study, table: pd.DataFrame) -> dict[str, bytes]:
    """Everything ``brakewave study`` writes, in memory (file name → content): the tables
    (:func:`table_payloads`), ``summary.json`` and the figures
    (:func:`~brakewave.studies.analysis.render_analysis`)."""
    from brakewave.studies.analysis import render_analysis

    return table_payloads(table) | render_analysis(table, study)


def write_tables(directory: str | Path, table: pd.DataFrame) -> list[Path]:
    """Write ``results.parquet`` and ``results.csv`` atomically."""
    from brakewave.io.results_files import write_payloads

    return write_payloads(directory, table_payloads(table))
