"""Studies end to end: the same table on 1 or 2 workers and on a Dask cluster; resume after a
killed run without recomputing finished chunks."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

import brakewave
from brakewave.studies import load_study, parse_study, run_study, runner

TEXT = """
name = "small"
base = "coaches-10x30t"
seed = 11
samples = {samples}
chunk_size = {chunk}
output_step = "0.2 s"
[[grid]]
field = "brake_command.position"
values = [1, 10]
[[random]]
field = "train.vehicles[*].brake.pad_friction"
distribution = "normal"
mean = 0.35
std = 0.03
low = 0.25
high = 0.45
per_item = true
[[random]]
field = "train.vehicles[*].load"
distribution = "uniform"
low = "0 t"
high = "10 t"
per_item = false
"""


def _study(tmp_path: Path, samples: int = 8, chunk: int = 4):
    path = tmp_path / "small.toml"
    path.write_text(TEXT.format(samples=samples, chunk=chunk))
    return path, parse_study(path.read_text(), file=str(path), directory=tmp_path)


@pytest.fixture(scope="module")
def reference(tmp_path_factory) -> pd.DataFrame:
    tmp = tmp_path_factory.mktemp("one")
    _, study = _study(tmp)
    return run_study(study, tmp / "out", workers=1).table


def test_same_table_on_two_workers(tmp_path, reference) -> None:
    _, study = _study(tmp_path)
    table = run_study(study, tmp_path / "out", workers=2).table
    assert len(table) == 16 and (table["status"] == "train stopped").all()
    pd.testing.assert_frame_equal(table, reference)  # bit for bit


def test_the_default_takes_workers_only_where_they_pay_for_their_start(
    tmp_path, reference, monkeypatch
) -> None:
    """Without `workers`, a small study of the founding case ran on every core, and 50
    variants took 8.8 s on 2 workers against 2.9 s in one process (a worker's start-up
    dominated). The first chunk now runs here, timed, and the rest on all cores only where
    its time says they save more than their start-up; the table is the same either way."""
    assert runner.workers_worth(0.25, 2, 5) == 1  # 50 founding-case variants
    assert runner.workers_worth(50.0, 2, 200) == 2  # 10,000 of them
    assert runner.workers_worth(4.0, 2, 10) == 1 and runner.workers_worth(6.0, 2, 10) == 2
    assert runner.workers_worth(100.0, 8, 3) == 3 and runner.workers_worth(100.0, 1, 3) == 1
    pools = []
    local = runner._local

    def recording(study, chunks, workers):
        pools.append(workers)
        yield from local(study, chunks, 1)  # (no processes spawned in the test)

    monkeypatch.setattr(runner, "_local", recording)
    monkeypatch.setattr(runner.os, "cpu_count", lambda: 2)
    _, study = _study(tmp_path)
    table = run_study(study, tmp_path / "small").table  # 16 variants: milliseconds each
    assert pools == [2 - 1]  # the rest here too
    pd.testing.assert_frame_equal(table, reference)
    monkeypatch.setattr(runner, "WORKER_START", 1e-6)  # as if workers started at once
    pools.clear()
    table = run_study(study, tmp_path / "cheap-workers").table
    assert pools == [2]
    pd.testing.assert_frame_equal(table, reference)


def test_dask_local_cluster(tmp_path, reference) -> None:
    distributed = pytest.importorskip("distributed")
    _, study = _study(tmp_path)
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        table = run_study(study, tmp_path / "out", scheduler=cluster.scheduler_address).table
    pd.testing.assert_frame_equal(table, reference)


def test_resume_after_kill_recomputes_nothing(tmp_path) -> None:
    path, study = _study(tmp_path, samples=60, chunk=5)  # 120 variants, 24 chunks
    out = tmp_path / "out"
    # The child imports the very package under test (installed or a checkout), so it shares
    # numba's on-disk cache with this process and does not compile the kernels afresh.
    env = {**os.environ, "PYTHONPATH": str(Path(brakewave.__file__).parents[1])}
    command = [sys.executable, "-m", "brakewave.cli", "study", str(path), "-o", str(out)]
    log = tmp_path / "stderr.txt"
    with log.open("wb") as stderr:
        process = subprocess.Popen([*command, "--workers", "1"], env=env, stderr=stderr)
    chunks = out / "chunks"
    deadline = time.monotonic() + 600  # generous: a cold compile cache alone takes a minute
    while len(list(chunks.glob("chunk-*.parquet"))) < 3 and time.monotonic() < deadline:
        if process.poll() is not None:
            break
        time.sleep(0.005)
    process.send_signal(signal.SIGKILL)
    process.wait()
    before = {p.name: p.stat().st_mtime_ns for p in chunks.glob("chunk-*.parquet")}
    printed = log.read_text(errors="replace")
    assert 3 <= len(before) < 24, f"the run was not interrupted part-way; it printed {printed}"
    run = run_study(study, out, workers=1)
    assert run.reused == len(before) and run.computed == 24 - len(before)
    after = {p.name: p.stat().st_mtime_ns for p in chunks.glob("chunk-*.parquet")}
    assert all(after[name] == mtime for name, mtime in before.items())  # untouched
    fresh = run_study(study, tmp_path / "fresh", workers=1).table
    pd.testing.assert_frame_equal(run.table, fresh)


def test_a_study_run_saves_what_the_command_writes(tmp_path) -> None:
    """From Python, run_study wrote only the chunks: results.parquet, summary.json and the
    figures needed functions the docs did not name. StudyRun.save() writes them, the same
    bytes as `brakewave study` (the tables and summary)."""
    from typer.testing import CliRunner

    from brakewave.cli import app

    path, study = _study(tmp_path, samples=2, chunk=2)
    run = run_study(study, tmp_path / "py", workers=1)
    names = {p.name for p in run.save()}
    assert {"results.parquet", "results.csv", "summary.json", "histograms.png"} <= names
    done = CliRunner().invoke(
        app, ["study", str(path), "-o", str(tmp_path / "cli"), "--workers", "1"]
    )
    assert done.exit_code == 0, done.output
    for name in ("results.csv", "summary.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


def _processes() -> dict[int, tuple[int, str, str]]:
    """Every process of /proc: pid → (parent pid, start time, state)."""
    found = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rpartition(")")[2].split()
            except OSError:  # ended meanwhile
                continue
            found[int(entry.name)] = (int(fields[1]), fields[19], fields[0])
    return found


def _alive(started: dict[int, str]) -> list[int]:
    """The processes of ``started`` (pid → start time) still running (not zombies, and not
    another process that took the pid)."""
    now = _processes()
    return [
        pid
        for pid, start in started.items()
        if pid in now and now[pid][1] == start and now[pid][2] not in "ZX"
    ]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="finds processes in /proc")
def test_sigterm_stops_the_workers(tmp_path) -> None:
    """`kill PID` (SIGTERM) of `brakewave study --workers 2` killed the command alone: its
    spawned workers and the resource tracker waited forever, orphaned. Now the command stops
    them, says so, exits with 128 + 15 and keeps the finished chunks for a resume."""
    path, study = _study(tmp_path, samples=500, chunk=5)  # 1000 variants, 200 chunks
    out = tmp_path / "out"
    env = {**os.environ, "PYTHONPATH": str(Path(brakewave.__file__).parents[1])}
    command = [sys.executable, "-m", "brakewave.cli", "study", str(path), "-o", str(out)]
    log = tmp_path / "stderr.txt"
    with log.open("wb") as stderr:
        process = subprocess.Popen(
            [*command, "--workers", "2"], env=env, stderr=stderr, stdout=subprocess.DEVNULL
        )
    children: dict[int, str] = {}  # pid → start time
    try:
        deadline = time.monotonic() + 600  # generous: a cold compile cache alone takes a minute
        while process.poll() is None and time.monotonic() < deadline:
            children = {
                pid: start
                for pid, (parent, start, _) in _processes().items()
                if parent == process.pid
            }
            workers = [
                pid
                for pid in children
                if b"spawn_main" in Path(f"/proc/{pid}/cmdline").read_bytes()
            ]
            if len(workers) == 2 and any(out.glob("chunks/chunk-*.parquet")):
                break
            time.sleep(0.01)
        process.send_signal(signal.SIGTERM)
        code = process.wait(timeout=60)
        grace = time.monotonic() + 5
        while _alive(children) and time.monotonic() < grace:
            time.sleep(0.05)
        survivors = _alive(children)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        for pid in _alive(children):  # leave nothing behind, even when the test fails
            os.kill(pid, signal.SIGKILL)
    printed = log.read_text(errors="replace")
    assert len(children) >= 3, printed  # the two workers and the resource tracker
    assert survivors == [], f"processes left running after SIGTERM: {survivors}"
    assert code == 128 + signal.SIGTERM, f"exit code {code}; it printed {printed}"
    assert "error: terminated" in printed
    done = sorted(out.glob("chunks/chunk-*.parquet"))
    assert 1 <= len(done) < 200 and (out / "study.json").exists()
    assert all(len(pd.read_parquet(chunk)) == 5 for chunk in done)  # whole chunks only
    assert len(runner.missing_chunks(study, out)) == 200 - len(done)  # a resume computes the rest


def test_chunks_of_a_brakewave_with_other_metrics_are_not_resumed(tmp_path) -> None:
    """Resumed after an upgrade that added metrics, a study mixed chunks with and without
    them, and their statistics covered only some variants."""
    import json

    from brakewave.studies import ResumeError
    from brakewave.studies.runner import prepare_directory

    _, study = _study(tmp_path, samples=2, chunk=2)
    prepare_directory(study, tmp_path / "out")
    manifest = tmp_path / "out" / "study.json"
    older = json.loads(manifest.read_text())
    del older["metrics"]  # as an older brakewave wrote it
    manifest.write_text(json.dumps(older))
    with pytest.raises(ResumeError, match="chunks computed by a brakewave with other metrics"):
        prepare_directory(study, tmp_path / "out")


def test_chunks_drawn_by_another_scheme_are_not_resumed(tmp_path) -> None:
    """The draws of a sample changed when each [[random]] table got its own stream: chunks
    drawn before would have been resumed with chunks drawn after."""
    import json

    from brakewave.studies import ResumeError
    from brakewave.studies.runner import prepare_directory

    _, study = _study(tmp_path, samples=2, chunk=2)
    prepare_directory(study, tmp_path / "out")
    manifest = tmp_path / "out" / "study.json"
    older = json.loads(manifest.read_text())
    del older["draws"]  # as an older brakewave wrote it
    manifest.write_text(json.dumps(older))
    with pytest.raises(ResumeError, match="random draws an older brakewave made"):
        prepare_directory(study, tmp_path / "out")


CRN = """
base = "coaches-10x30t"
seed = 1
samples = 2
[[random]]
field = "train.vehicles[*].brake.pad_friction"
distribution = "uniform"
low = 0.3
high = 0.4
per_item = true
[[random]]
field = "initial_speed"
distribution = "uniform"
low = "150 km/h"
high = "200 km/h"
[[composition]]
name = "two"
train = [{vehicle = "coach-26m-disc", count = 2}]
[[composition]]
name = "three"
train = [{vehicle = "coach-26m-disc", count = 3}]
"""


def test_every_composition_runs_the_same_draws(tmp_path) -> None:
    """The audit's case: sample 0 ran at 43.67 m/s with two coaches and at 54.84 m/s with
    three, the per-item pad friction before it having drawn one number more."""
    path = tmp_path / "crn.toml"
    path.write_text(CRN)
    table = run_study(load_study(path), tmp_path / "o", workers=1).table
    two, three = (
        table[table["composition"] == name].set_index("sample") for name in ("two", "three")
    )
    assert (table["status"] == "train stopped").all()
    shared = ["initial_speed", *(f"train.vehicles[{k}].brake.pad_friction" for k in (1, 2))]
    pd.testing.assert_frame_equal(two[shared], three[shared])
    assert three["train.vehicles[3].brake.pad_friction"].notna().all()
    assert two["train.vehicles[3].brake.pad_friction"].isna().all()
