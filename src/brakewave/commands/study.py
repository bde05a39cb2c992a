"""The ``brakewave study`` command: run a parameter sweep or Monte Carlo study.

::

    brakewave study STUDY.toml [-o DIR] [--workers N] [--scheduler ADDRESS] [--report]
"""

from __future__ import annotations

import math
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from brakewave.commands import output_path

__all__ = ["register"]

_OUTPUT_ROOT = Path("brakewave-output")
#: Exit code after SIGTERM: 128 + 15, what a shell reports for a process killed by it.
TERMINATED_EXIT_CODE = 128 + 15


class _Terminated(BaseException):
    """SIGTERM arrived while the study ran (a BaseException, like KeyboardInterrupt, so that
    no ``except Exception`` on the way swallows it)."""


def register(app: typer.Typer) -> None:
    """Add the ``study`` command to ``app``."""
    app.command(name="study")(study)


def study(
    study_file: Annotated[Path, typer.Argument(help="Study file (.toml).")],
    output: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--output",
            help="Output directory.",
            show_default="brakewave-output/NAME",
            parser=output_path,
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option(
            "--workers",
            min=1,
            help="Local worker processes.",
            show_default="all cores where they save more than their start-up, else 1",
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", help="Address of a Dask distributed scheduler."),
    ] = None,
    report: Annotated[
        bool,
        typer.Option("--report", help="Also write report.html, a self-contained HTML report."),
    ] = False,
) -> None:
    """Run every variant of a study (resuming an interrupted one); table, summary, figures."""
    from brakewave.cli import RunFailure, UserError, _check_output, _safe_name, _write, stderr
    from brakewave.errors import ScenarioError
    from brakewave.studies import ResumeError, SchedulerError, count, load_study

    try:
        loaded = load_study(study_file)
    except ScenarioError as error:
        raise UserError(str(error)) from error
    directory = output if output is not None else _OUTPUT_ROOT / _safe_name(loaded.name)
    _check_output(directory, "study")
    stderr.print(f"study {loaded.name}: {count(loaded):,} variants", markup=False)
    try:
        with _sigterm_stops():
            run = _run(loaded, directory, workers, scheduler, stderr)
    except _Terminated:
        typer.echo("error: terminated; run the same command again to resume", err=True)
        raise typer.Exit(TERMINATED_EXIT_CODE) from None
    except (ResumeError, ScenarioError, SchedulerError) as error:
        raise UserError(str(error)) from error
    except OSError as error:
        raise RunFailure(f"cannot write {directory}: {error.strerror or error}") from error
    payloads = _outputs(loaded, run.table)
    if report:
        from brakewave.report import render_study_report, report_payload
        from brakewave.studies import summary

        payloads |= report_payload(render_study_report(run.table, summary(run.table, loaded)))
    _report(loaded, run, _write(directory, payloads), directory)


@contextmanager
def _sigterm_stops() -> Iterator[None]:
    """While the study runs, SIGTERM (``kill PID``) stops it as Ctrl-C does: raised as
    :class:`_Terminated` in the main thread, so that the worker processes are terminated and
    the finished chunks kept (rather than the process dying at once with its workers left
    behind). A second SIGTERM kills at once. The previous handler is restored afterwards;
    nothing is installed outside the main thread (``signal`` refuses it there)."""

    def handler(signum, frame) -> None:
        signal.signal(signal.SIGTERM, previous)  # a second SIGTERM acts as before
        raise _Terminated

    try:
        previous = signal.signal(signal.SIGTERM, handler) or signal.SIG_DFL  # None: not Python's
    except ValueError:  # not the main thread of the main interpreter
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _run(loaded, directory: Path, workers, scheduler, console):
    """Run the study with a progress bar (time left estimated from the finished chunks)."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from brakewave.studies import run_study

    columns = (BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), TimeRemainingColumn())
    with Progress("variants", *columns, console=console, transient=True) as bar:
        task = bar.add_task("variants", total=None)

        def update(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        return run_study(loaded, directory, workers=workers, scheduler=scheduler, progress=update)


def _outputs(loaded, table) -> dict[str, bytes]:
    """The results tables, summary.json and figures, in memory."""
    import matplotlib

    matplotlib.use("Agg")
    from brakewave.studies import study_outputs

    return study_outputs(loaded, table)


def _report(loaded, run, paths, directory: Path) -> None:
    """The statistics table and the files written."""
    from rich.table import Table

    from brakewave.cli import _print_written, stdout
    from brakewave.studies import summary

    content = summary(run.table, loaded)
    from rich import box

    # no vertical rules: the eight columns fit an 80-column terminal (they were cut to
    # "121,7…" and "max_draw_gear_stroke_u…")
    table = Table(title=f"brakewave study: {loaded.name}", box=box.SIMPLE_HEAD)
    longest = max((len(m) for m in content["metrics"]), default=6)
    # names must stay whole: two start "stopping", two "max_compression"
    table.add_column("metric", no_wrap=True, min_width=longest)
    for name in ("mean", "p5", "p50", "p95", "p99"):
        table.add_column(name, justify="right", no_wrap=True, min_width=6)
    table.add_column("unit", no_wrap=True, min_width=5)
    for metric, stats in content["metrics"].items():
        if stats["count"] and metric in content["units"]:
            unit, scale = _display_unit(metric, content["units"].get(metric, "-"))
            values = [_statistic(stats[k] / scale) for k in ("mean", "p5", "p50", "p95", "p99")]
            table.add_row(metric, *values, unit)
    table.caption = (
        f"{len(run.table):,} variants ({run.computed} chunks computed, {run.reused} reused)"
        + (f", seed {loaded.seed}" if loaded.seed is not None else ", no random draws")
    )
    stdout.print(table)
    for metric, item in content["exceedance"].items():
        probability = item["probability"]
        shown = "n/a" if probability is None else f"{probability:.4f}"
        unit, scale = _display_unit(metric, content["units"].get(metric, "-"))
        limit = f"{item['limit'] / scale:g}" + (f" {unit}" if unit != "-" else "")
        moving = item.get("not_stopped", 0)
        among = f" (of {item['count']:,} variants, {moving:,} not stopped)" if moving else ""
        stdout.print(f"P({metric} > {limit}) = {shown}{among}", markup=False)
    _print_influences(content)
    _note_statuses(content["status"])
    _print_written(paths, directory)


def _print_influences(content) -> None:
    """The strongest influences on the stopping distance and the peak compression: rank
    correlation ρ of a numeric parameter, correlation ratio η of a factor (docs/studies.md)."""
    from brakewave.cli import stdout
    from brakewave.studies.analysis import noise_level, strongest

    for metric in content.get("sensitivity", {}):
        ranked = [item for item in strongest(content, metric) if abs(item[1]) >= 0.05]
        if ranked:
            count = content.get("metrics", {}).get(metric, {}).get("count", 0)
            level = noise_level(count)

            shown = ", ".join(_influence(*item, level) for item in ranked)
            stdout.print(f"most influential on {metric}: {shown}", markup=False)
            numeric = [v for _, v, factor in ranked if not factor]
            if numeric and all(abs(v) < level for v in numeric):
                stdout.print(
                    f"  (with {count:,} variants a |ρ| below {level:.2f} can come from chance "
                    "alone, 95 %: more variants tell these apart)",
                    markup=False,
                )


def _influence(name: str, value: float, factor: bool, level: float) -> str:
    """One influence in words: "name (η 0.81)", "name (ρ -0.30)", or with ", within chance
    ±0.59" when |ρ| is below the ``level`` chance alone gives."""
    if factor:
        return f"{name} (η {value:.2f})"
    chance = f", within chance ±{level:.2f}" if abs(value) < level else ""
    return f"{name} (ρ {value:+.2f}{chance})"


def _note_statuses(statuses: dict[str, int]) -> None:
    """Say how many variants failed or had not stopped: their metrics are NaN, left out of
    the statistics (the status column of the results says which)."""
    from brakewave.cli import stderr
    from brakewave.engines.common import STATUS

    failed = {k: v for k, v in statuses.items() if k not in (STATUS[0], STATUS[1])}
    moving = statuses.get(STATUS[1], 0)
    parts = []
    if moving:
        parts.append(f"{moving:,} had not stopped at solver.max_time")
    if failed:
        parts.append(
            f"{sum(failed.values()):,} failed ("
            + ", ".join(f"{count:,} {status}" for status, count in failed.items())
            + ")"
        )
    if parts:
        stderr.print(
            f"note: {' and '.join(parts)}; their stopping distance and time (and, for a failed "
            "one, every metric) are missing from the statistics; the status column of "
            "results.csv names them",
            markup=False,
        )


def _display_unit(metric: str, unit: str) -> tuple[str, float]:
    """The unit a study's metric is shown in on the command line and the factor its SI value
    is divided by: forces in kN, the shares of a stroke in % (as their limits are given);
    the tables and summary.json keep SI."""
    if unit == "N":
        return "kN", 1e3
    if metric.endswith("_stroke_used"):
        return "%", 0.01
    return unit, 1.0


def _statistic(value: float) -> str:
    """A statistic in a column of six characters, so that the table fits 80 columns: four
    significant digits, no exponent from 1000 on (45,380 rather than 4.538e+04), fewer digits
    below 0.1 (0.0276, 0.0012)."""
    size = abs(value)
    if size >= 1000.0:
        return f"{value:,.0f}"
    if size >= 0.1 or size == 0.0 or not math.isfinite(value):
        return f"{value:.4g}"
    return f"{value:.3g}" if size >= 0.01 else f"{value:.2g}"
