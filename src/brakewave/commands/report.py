"""``brakewave report DIR``: rebuild the HTML report of a run from its output directory.

The report is made from the files ``brakewave run`` wrote (``summary.json``,
``vehicles.parquet``, ``couplings.parquet``, ``peaks.csv``); nothing is simulated again. It is
written atomically to ``DIR/report.html`` (or ``--output``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from brakewave.commands import output_path

__all__ = ["register"]


def report(
    directory: Annotated[
        Path,
        typer.Argument(help="Output directory of `brakewave run` or `brakewave study`."),
    ],
    output: Annotated[
        Path | None,
        typer.Option(
            "-o",
            "--output",
            help="Report file.",
            show_default="DIRECTORY/report.html",
            parser=output_path,
        ),
    ] = None,
) -> None:
    """Write a self-contained HTML report of a run or a study from its output directory."""
    from brakewave.cli import RunFailure, UserError, _check_output, stdout
    from brakewave.io.results_files import atomic_write_bytes
    from brakewave.report import REPORT_FILE, render_run_data, run_data_from_directory
    from brakewave.report.data import ReportInputError

    if not directory.exists():
        raise UserError(f"{directory}: not found")
    if not directory.is_dir():
        raise UserError(f"{directory}: not a directory")
    if (directory / "comparison.csv").is_file() and not (directory / "summary.json").is_file():
        raise UserError(
            f"{directory}: holds a comparison (comparison.csv), whose files keep the peaks but "
            "not the runs' time series: its report comes from `brakewave compare A B ... "
            "--report` (which runs the scenarios again); `brakewave report` rebuilds the "
            "reports of a run or a study"
        )
    target = output if output is not None else directory / REPORT_FILE
    if target.is_dir():
        raise UserError(f"{target}: is a directory")
    _check_output(target.parent)  # a file where its directory should be, no permission: exit 2
    try:
        html = (
            _study_report(directory)
            if (directory / "results.parquet").is_file()
            else render_run_data(run_data_from_directory(directory))
        )
    except ReportInputError as error:
        raise UserError(str(error)) from error
    try:
        target.parent.mkdir(parents=True, exist_ok=True)  # as run and study make theirs
        atomic_write_bytes(target, html.encode("utf-8"))
    except OSError as error:
        raise RunFailure(f"cannot write {target}: {error.strerror or error}") from error
    stdout.print(f"wrote {target}", markup=False, highlight=False)


def _study_report(directory: Path) -> str:
    """The report of a ``brakewave study`` output directory (results.parquet, summary.json)."""
    import json

    import pandas as pd

    from brakewave.report import render_study_report
    from brakewave.report.data import ReportInputError

    try:
        summary = json.loads((directory / "summary.json").read_text(encoding="utf-8"))
        table = pd.read_parquet(directory / "results.parquet")
    except (OSError, ValueError) as error:
        raise ReportInputError(f"{directory}: not a readable study directory ({error})") from None
    return render_study_report(table, summary)


def register(app: typer.Typer) -> None:
    """Add ``report`` to the ``brakewave`` command."""
    app.command(name="report")(report)
