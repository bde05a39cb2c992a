"""The ``brakewave`` command.

::

    brakewave run [SCENARIO] [-o DIR] [--engine fast|scipy] [--tolerance X] [--report]
    brakewave compare A B ... [-o DIR] [--engine fast|scipy] [--tolerance X] [--report]
    brakewave cases
    brakewave report DIR [-o FILE]
    brakewave study STUDY.toml [-o DIR] [--workers N] [--scheduler ADDRESS] [--report]
    brakewave stopping-distance SCENARIO [--json] [--engine fast|scipy]
    brakewave --version

A user mistake (bad scenario, missing file, bad option value) prints one line
``error: <message>`` to stderr and exits with code 2, before any output is created; a numerical
failure prints ``error: ...`` and exits with code 1. Heavy modules (the simulator, pandas,
matplotlib) are imported inside the commands so that ``brakewave --help`` starts fast.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table
from typer.core import TyperGroup

from brakewave.commands import output_path
from brakewave.figures import FIGURE_GROUPS

try:  # typer >= 0.24 vendors click; its errors derive from TyperException
    from typer import TyperException as _CliError
except ImportError:  # pragma: no cover - older typer on top of click
    from click import ClickException as _CliError

if TYPE_CHECKING:
    from collections.abc import Callable, Iterator, Sequence

__all__ = ["app", "main"]

DEFAULT_CASE = "coaches-10x30t"
OUTPUT_ROOT = Path("brakewave-output")
USER_ERROR_EXIT_CODE = 2
FAILURE_EXIT_CODE = 1


class UserError(_CliError):
    """A mistake in the user's input: exit code 2."""

    exit_code = USER_ERROR_EXIT_CODE


class RunFailure(_CliError):
    """The run itself failed (integration, writing the outputs): exit code 1."""

    exit_code = FAILURE_EXIT_CODE


class _OneLineErrors(TyperGroup):
    """Print every click error (usage or ours) as a single ``error: <message>`` line."""

    def main(self, *args: Any, standalone_mode: bool = True, **kwargs: Any) -> Any:
        try:
            code = super().main(*args, standalone_mode=False, **kwargs)
        except _CliError as error:
            _report(error)
            code = error.exit_code
        except typer.Abort:
            typer.echo("error: aborted", err=True)
            code = FAILURE_EXIT_CODE
        code = code if isinstance(code, int) else 0
        if standalone_mode:
            sys.exit(code)
        return code


def _report(error: Exception) -> None:
    """Print ``error`` as one ``error: <message>`` line on stderr (help was already shown for a
    bare command)."""
    if type(error).__name__ == "NoArgsIsHelpError":
        return
    message = error.format_message().replace("Value error, ", "")
    typer.echo(f"error: {' '.join(message.split())}", err=True)


app = typer.Typer(
    cls=_OneLineErrors,
    help="Longitudinal dynamics of trains during braking: coupling forces, speeds, stopping.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)
stdout = Console()
stderr = Console(stderr=True)


class Engine(StrEnum):
    """Integration engines."""

    fast = "fast"
    scipy = "scipy"


def _version() -> str:
    """The package version: ``brakewave.__version__``, else the installed distribution's."""
    import brakewave

    version = getattr(brakewave, "__version__", None)
    if version is None:
        from importlib.metadata import PackageNotFoundError
        from importlib.metadata import version as installed

        try:
            version = installed("brakewave")
        except PackageNotFoundError:
            version = "unknown"
    return str(version)


def _print_version(value: bool) -> None:
    if value:
        typer.echo(f"brakewave {_version()}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_print_version, is_eager=True, help="Show the version and exit."
        ),
    ] = False,
) -> None:
    """Simulate trains braking: in-train coupling forces, speeds and stopping distances."""


EngineOption = Annotated[
    Engine | None,
    typer.Option("--engine", help="Integration engine (default: the scenario's)."),
]
ReportOption = Annotated[
    bool,
    typer.Option("--report", help="Also write report.html, a self-contained HTML report."),
]
ToleranceOption = Annotated[
    float | None,
    typer.Option(
        "--tolerance",
        callback=lambda value: _positive(value),
        help="Relative tolerance of the step control (default: the scenario's).",
    ),
]


def _positive(value: float | None) -> float | None:
    """Option callback: reject a tolerance outside the range ``solver.tolerance`` takes."""
    if value is not None and not 1e-12 < value <= 1e-2:
        raise typer.BadParameter(
            f"{value:g} is out of range; valid: above 1e-12 and at most 1e-2 (as "
            "solver.tolerance; the default is the scenario's, 1e-6 unless it sets one)"
        )
    return value


def _load(name_or_path: str) -> Any:
    """Load a packaged case or a scenario file; user mistakes become :class:`UserError`."""
    import brakewave
    from brakewave.errors import ScenarioError

    try:
        return brakewave.load_scenario(name_or_path)
    except ScenarioError as error:
        raise UserError(str(error)) from error
    except OSError as error:
        raise UserError(f"{name_or_path}: {error.strerror or error}") from error


def _say_if_compiling(engine: str, scenario: Any) -> None:
    """Say once on stderr that the kernels are being compiled when numba's disk cache holds
    none for this engine and train (:func:`brakewave.numerics.compile.announce_compiling`;
    a first run is otherwise silent for up to a minute)."""
    from brakewave.assembly import assemble
    from brakewave.errors import ScenarioError
    from brakewave.numerics.compile import announce_compiling
    from brakewave.simulation import kernels_for

    with contextlib.suppress(ScenarioError):  # (the run itself reports it)
        kernels = kernels_for(engine, assemble(scenario))
        announce_compiling(kernels, lambda text: stderr.print(text, markup=False))


def _simulate(scenario: Any, engine: Engine | None, tolerance: float | None) -> Any:
    """Simulate with a status line on stderr; map errors to exit codes."""
    import brakewave
    from brakewave.errors import IntegrationError, ScenarioError

    _say_if_compiling(engine.value if engine else scenario.solver.engine, scenario)
    try:
        with stderr.status(f"Simulating {scenario.name} …"):
            return brakewave.simulate(
                scenario, engine=engine.value if engine else None, tolerance=tolerance
            )
    except ScenarioError as error:
        raise UserError(str(error)) from error
    except IntegrationError as error:
        raise RunFailure(_failure_message(scenario, error)) from error


def _failure_message(scenario: Any, error: Exception) -> str:
    """The integration failure, after the scenario's file (or name: ``compare`` runs several),
    with the setting to change when it hit the step limit."""
    text = str(error)
    if getattr(error, "setting", ""):  # the step limit: where a file user raises it
        text = f"{error.where} ({error.setting}: raise max_steps in the [solver] table of the "
        text += "scenario file)"
    from brakewave.io.library import LIBRARY_LABEL

    source = scenario.source_file or ""
    packaged = not source or source.startswith(LIBRARY_LABEL)  # a packaged case: its name
    return f"{scenario.name if packaged else source}: {text}"


def _note_not_stopped(result: Any) -> None:
    """Say why the stopping distance and time are n/a
    (:func:`brakewave.results.not_stopped_note`)."""
    from brakewave.results import not_stopped_note, restarted_note

    text = not_stopped_note(result)
    if text is not None:
        stderr.print(f"note: {text}", markup=False, highlight=False)
    text = restarted_note(result)
    if text is not None:
        stderr.print(f"note: {result.scenario.name}: {text}", markup=False, highlight=False)


def _note_run(result: Any) -> None:
    """Print the run's notes (:func:`brakewave.results.run_notes`): buffers gone solid,
    brakes that need more adhesion than a wet rail gives, and the like."""
    from brakewave.results import run_notes

    for text in run_notes(result.summary(), result.scenario):
        stderr.print(f"note: {result.scenario.name}: {text}", markup=False, highlight=False)


def _safe_name(name: str) -> str:
    """``name`` usable as one directory name (anything but letters, digits, ``._-`` → ``_``)."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", name).strip(".") or "scenario"


_OUTPUT_KINDS = {
    "run": "vehicles.parquet",
    "compare": "comparison.csv",
    "study": "study.json",
}
"""A file that marks an output directory of each command (their summary.json differ)."""


def _check_output(directory: Path, kind: str | None = None) -> None:
    """Fail (exit 2) before any work if the results could not be written into
    ``directory``: it, or the nearest of its parents that exists, is a file, or cannot be
    written (permissions, a read-only file system); or, for the command ``kind``, it holds
    another command's results (a run's and a study's summary.json would overwrite each other
    and ``brakewave report`` mix them)."""
    if directory.exists() and not directory.is_dir():
        raise UserError(f"{directory}: output path exists and is not a directory")
    for other, marker in _OUTPUT_KINDS.items():
        if kind is not None and other != kind and (directory / marker).is_file():
            raise UserError(
                f"{directory}: holds the results of brakewave {other} ({marker}); choose "
                f"another output directory for brakewave {kind}"
            )
    existing = next(p for p in (directory, *directory.parents) if p.exists() or p == Path("/"))
    if not existing.is_dir():
        raise UserError(f"{directory}: output path lies below {existing}, which is a file")
    if not os.access(existing, os.W_OK | os.X_OK) or not _can_create_in(existing):
        raise UserError(f"{directory}: cannot write into {existing} (no permission or read-only)")


def _can_create_in(directory: Path) -> bool:
    """Whether a file can be created in ``directory`` (tried and removed at once): permission
    bits say nothing for root, nor for file systems such as /proc."""
    import tempfile

    try:
        with tempfile.TemporaryFile(dir=directory, prefix=".brakewave-check-"):
            return True
    except OSError:
        return False


def _write(directory: Path, payloads: dict[str, bytes]) -> list[Path]:
    """Write every prepared file into ``directory``; OS failures exit with code 1."""
    from brakewave.io.results_files import write_payloads

    try:
        return write_payloads(directory, payloads)
    except OSError as error:
        raise RunFailure(f"cannot write {directory}: {error.strerror or error}") from error


def _number(value: Any, spec: str, scale: float = 1.0) -> str:
    """``value / scale`` formatted with ``spec``; "n/a" when missing (None)."""
    if value is None:
        return "n/a"
    return format(value if scale == 1.0 else value / scale, spec)


def _kilonewton(value: Any) -> str:
    """A force [N] shown in kN."""
    return _number(value, ",.1f", 1.0e3)


def _summary_table(result: Any) -> Table:
    """The headline numbers of one run."""
    s = result.summary()
    table = Table(title=f"brakewave run: {escape(result.scenario.name)}")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    rows = [
        ("train mass", _number(s["train_mass"], ",.1f", 1e3), "t"),
        ("stopping distance", _number(s["stopping_distance"], ",.1f"), "m"),
        ("stopping time", _number(s["stopping_time"], ".2f"), "s"),
        ("mean deceleration", _number(s["mean_deceleration"], ".3f"), "m/s² (v² / 2s)"),
        ("max compression", _kilonewton(s["max_compression"]), _at_coupling(s, "compression")),
        ("max tension", _kilonewton(s["max_tension"]), _at_coupling(s, "tension")),
        *_stroke_rows(s),
        *_adhesion_rows(result.scenario, s),
        ("energy residual", _number(s["energy_residual"], ".2e"), "-"),
        ("steps", _number(s["steps"], ","), "-"),
        ("wall time", _number(result.stats.wall_time, ".3f"), "s"),
    ]
    for row in rows:
        table.add_row(*row)
    table.caption = f"engine {result.engine}, tolerance {result.tolerance:g}"
    return table


def _at_coupling(s: dict[str, Any], kind: str) -> str:
    """The unit of a peak row and the coupling it occurred in (none in a single vehicle)."""
    coupling = s[f"max_{kind}_coupling"]
    if s[f"max_{kind}"] is None:
        return "kN (no couplings)"
    return "kN (no coupling loaded)" if coupling is None else f"kN (coupling {coupling})"


def _stroke_rows(s: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The largest share of their stroke the buffers and the draw gear used [%] (none in a
    single vehicle): how near the couplings came to going solid."""
    if s.get("max_buffer_stroke_used") is None:
        return []
    return [
        (f"{what} stroke used", _number(s[key], ".3g", 0.01), "% (max)")
        for what, key in (
            ("buffer", "max_buffer_stroke_used"),
            ("draw-gear", "max_draw_gear_stroke_used"),
        )
    ]


def _adhesion_rows(scenario: Any, s: dict[str, Any]) -> list[tuple[str, str, str]]:
    """Slide events and adhesion used, for a train with wheel-slide protection or a track
    with an adhesion model (none otherwise): the total of slide events and the vehicle with
    the most, the largest adhesion used and the vehicle that used it (vehicles from 1)."""
    has_wsp = any(vehicle.wsp is not None for vehicle in scenario.train.vehicles)
    if not has_wsp and scenario.track.adhesion is None:
        return []
    slides = s["slide_events_per_vehicle"]
    used = [-1.0 if a is None else a for a in s["max_adhesion_used_per_vehicle"]]
    most = max(range(len(slides)), key=slides.__getitem__)
    largest = max(range(len(used)), key=used.__getitem__)
    slide_unit = f"- (most in vehicle {most + 1}: {slides[most]})" if slides[most] else "-"
    return [
        ("slide events", _number(s["slide_events"], ","), slide_unit),
        (
            "max adhesion used",
            _number(s["max_adhesion_used"], ".3f"),
            f"- (vehicle {largest + 1})",
        ),
    ]


def _print_written(paths: Sequence[Path], directory: Path) -> None:
    stdout.print(f"wrote {len(paths)} files to {directory}{os.sep}", markup=False)
    for path in paths:
        stdout.print(f"  {path.name}", markup=False, highlight=False)


@app.command()
def run(
    scenario: Annotated[
        str, typer.Argument(help="Packaged case name or scenario file (.toml).")
    ] = DEFAULT_CASE,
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
    engine: EngineOption = None,
    tolerance: ToleranceOption = None,
    report: ReportOption = False,
) -> None:
    """Simulate one scenario: summary table, CSV/Parquet tables, summary.json and figures."""
    with _figure_processes() as figures:  # matplotlib loads meanwhile
        loaded = _load(scenario)
        directory = output if output is not None else OUTPUT_ROOT / _safe_name(loaded.name)
        _check_output(directory, "run")
        result = _simulate(loaded, engine, tolerance)
        payloads = _render(result, figures)
    if report:
        from brakewave.report import render_run_report, report_payload

        payloads |= report_payload(render_run_report(result))
    stdout.print(_summary_table(result))
    _print_written(_write(directory, payloads), directory)
    _note_run(result)  # before the not-stopped note, which points to "the notes above"
    _note_not_stopped(result)
    _warn_stale(directory, payloads)


def _warn_stale(directory: Path, payloads: dict[str, bytes]) -> None:
    """Point out a report or figures of an earlier run left beside this run's files."""
    from brakewave.report import REPORT_FILE

    if REPORT_FILE not in payloads and (directory / REPORT_FILE).exists():
        stderr.print(
            f"note: {directory / REPORT_FILE} is from an earlier run (this run wrote no "
            "report; add --report to replace it)"
        )
    figures = [name for group in FIGURE_GROUPS for name in group]
    stale = [f for f in figures if f not in payloads and (directory / f).exists()]
    if stale:
        stderr.print(
            f"note: {', '.join(stale)} in {directory} {'is' if len(stale) == 1 else 'are'} from "
            "an earlier run (this run has nothing to draw there)",
            markup=False,
        )


def _render(result: Any, figures: _FigureProcesses | None = None) -> dict[str, bytes]:
    """Every output file of one run, in memory. With ``figures`` (:func:`_figure_processes`)
    those processes draw the figures while this one writes the tables; without, everything
    is drawn here, in order."""
    from brakewave.io.results_files import render_run_outputs

    if figures is None:
        payloads = render_run_outputs(result)
        payloads.update(_run_figures(result, None))
        return payloads
    figures.start(result)
    payloads = render_run_outputs(result)
    payloads.update(figures.collect())
    return payloads


class _FigureProcesses:
    """Processes forked to draw a run's figures, one per group of :data:`FIGURE_GROUPS`:
    each imports matplotlib and the plotting module at once, waits for the result
    (:meth:`start`), draws its group and sends the PNGs back (:meth:`collect`)."""

    def __init__(self, context: Any, groups: Sequence[tuple[str, ...]]) -> None:
        self._groups = groups
        self._links: list[Any] = []
        self._processes: list[Any] = []
        for _ in groups:
            here, there = context.Pipe()
            process = context.Process(target=_figure_worker, args=(there,), daemon=True)
            process.start()
            there.close()
            self._links.append(here)
            self._processes.append(process)

    def start(self, result: Any) -> None:
        """Send every process the result and its group of figures."""
        for link, names in zip(self._links, self._groups, strict=True):
            link.send((result, names))

    def collect(self) -> dict[str, bytes]:
        """The figures of every group, in the groups' order; a failure in a process is
        raised here with its traceback."""
        figures: dict[str, bytes] = {}
        for link in self._links:
            status, value = link.recv()
            if status != "ok":
                raise RuntimeError(f"drawing the figures failed:\n{value}")
            figures.update(value)
        return figures

    def close(self) -> None:
        """Stop the processes (at once: a run that failed does not wait for them)."""
        for link in self._links:
            link.close()
        for process in self._processes:
            if process.is_alive():
                process.terminate()
            process.join()


def _figure_worker(link: Any) -> None:
    """A figure process (:class:`_FigureProcesses`)."""
    import traceback

    _figures(lambda plotting: None)  # import matplotlib and plotting while the run simulates
    try:
        result, names = link.recv()
    except EOFError:  # the run ended without figures
        return
    try:
        link.send(("ok", _run_figures(result, names)))
    except Exception:  # reported to the parent, which raises it
        link.send(("error", traceback.format_exc()))


@contextlib.contextmanager
def _figure_processes() -> Iterator[_FigureProcesses | None]:
    """The figure processes (:class:`_FigureProcesses`, one per group) forked now: they import
    matplotlib while this process reads the scenario and simulates, and draw the figures
    while it writes the tables, so that on two cores ``brakewave run`` of the founding case
    takes about a second less than drawing everything here (benchmarks/run_cli_benchmark.py,
    DESIGN's 5 s budget). None where forking is not safe: no ``fork`` start method (Windows,
    macOS by default) or other threads running (a fork copies their locks but not the
    threads). Leaving the block stops them at once, so a user mistake does not wait."""
    import multiprocessing
    import threading

    if "fork" not in multiprocessing.get_all_start_methods() or threading.active_count() > 1:
        yield None
        return
    processes = _FigureProcesses(multiprocessing.get_context("fork"), FIGURE_GROUPS)
    try:
        yield processes
    finally:
        processes.close()


def _run_figures(result: Any, names: tuple[str, ...] | None) -> dict[str, bytes]:
    """The run's PNG figures ``names`` (all: None), by
    :func:`brakewave.plotting.render_run_figures`."""
    return _figures(lambda p: p.render_run_figures(result, names))


def _figures(render: Callable[[Any], Any]) -> Any:
    """Call ``render(plotting module)`` with matplotlib on the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    from brakewave import plotting

    return render(plotting)


def _labels(scenarios: Sequence[Any]) -> list[str]:
    """Scenario names, made unique with ``#k`` suffixes when repeated."""
    labels: list[str] = []
    for scenario in scenarios:
        label, k = scenario.name, 2
        while label in labels:
            label, k = f"{scenario.name}#{k}", k + 1
        labels.append(label)
    return labels


def _comparison_name(labels: Sequence[str]) -> str:
    """Default directory of a comparison: ``compare-A-vs-B-vs-C``; where that is longer than
    :data:`_LONGEST_NAME`, the first three names, how many more, and a hash of all of them
    (``compare-A-vs-B-vs-C-and-2-more-1a2b3c4d``), so that two comparisons differing in a
    later scenario do not share a directory."""
    import hashlib

    name = _safe_name("compare-" + "-vs-".join(labels))
    if len(name) <= _LONGEST_NAME:
        return name
    digest = hashlib.sha256("\0".join(labels).encode()).hexdigest()[:8]
    shown = "-vs-".join(label[:30] for label in labels[:3])
    return _safe_name(f"compare-{shown}-and-{len(labels) - 3}-more-{digest}")


_LONGEST_NAME = 120
"""Longest default directory name of a comparison (file systems take 255 bytes)."""


def _coupling_number(coupling: int | None) -> str:
    """A coupling's number, or "n/a" for a single vehicle (no couplings)."""
    return "n/a" if coupling is None else str(coupling)


def _peaks_table(results: Sequence[Any], labels: Sequence[str]) -> Table:
    """Peak compression and tension (and their couplings) per scenario."""
    table = Table(
        title="Peak coupling forces", caption="magnitudes; couplings numbered from the front"
    )
    for name in (
        "scenario",
        "max\ncompression\n[kN]",
        "coupling",
        "max\ntension\n[kN]",
        "coupling",
        "stopping\ndistance\n[m]",
    ):
        if name == "scenario":
            table.add_column(name, no_wrap=True)
        else:
            table.add_column(escape(name), justify="right")
    for result, label in zip(results, labels, strict=True):
        s = result.summary()
        table.add_row(
            escape(label),
            _kilonewton(s["max_compression"]),
            _coupling_number(s["max_compression_coupling"]),
            _kilonewton(s["max_tension"]),
            _coupling_number(s["max_tension_coupling"]),
            _number(s["stopping_distance"], ",.1f"),
        )
    return table


@app.command()
def compare(
    scenarios: Annotated[
        list[str], typer.Argument(help="Two or more packaged case names or scenario files.")
    ],
    output: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--output",
            help="Output directory.",
            parser=output_path,
            show_default="brakewave-output/compare-A-vs-B",
        ),
    ] = None,
    engine: EngineOption = None,
    tolerance: ToleranceOption = None,
    report: ReportOption = False,
) -> None:
    """Simulate several scenarios and compare their peak coupling forces along the train and
    their braking curves."""
    from brakewave.io.results_files import render_comparison

    if len(scenarios) < 2:
        raise UserError("compare needs at least two scenarios")
    loaded = [_load(name) for name in scenarios]
    labels = _labels(loaded)
    if output is None:  # named after the scenarios: another comparison does not overwrite it
        output = OUTPUT_ROOT / _comparison_name(labels)
    _check_output(output, "compare")
    results = [_simulate(s, engine, tolerance) for s in loaded]
    payloads = render_comparison(results, labels)
    payloads["comparison_peaks.png"] = _figures(
        lambda p: p.render_comparison_figure(results, labels)
    )
    payloads["comparison_braking_curves.png"] = _figures(
        lambda p: p.render_comparison_braking_curves(results, labels)
    )
    if report:
        from brakewave.report import render_comparison_report, report_payload

        payloads |= report_payload(render_comparison_report(results, labels))
    stdout.print(_peaks_table(results, labels))
    _print_written(_write(output, payloads), output)
    for result in results:
        _note_run(result)
        _note_not_stopped(result)


@app.command()
def cases() -> None:
    """List the packaged cases."""
    from brakewave.io import list_cases

    table = Table(title="Packaged cases")
    table.add_column("name", style="bold")
    table.add_column("description")
    for name, description in list_cases():
        table.add_row(escape(name), escape(description))
    stdout.print(table)


def _register_commands() -> None:
    from brakewave.commands import register_all

    register_all(app)


_register_commands()


def main() -> None:
    """Entry point of the ``brakewave`` console script."""
    app()


if __name__ == "__main__":
    main()
