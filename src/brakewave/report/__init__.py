"""Self-contained HTML reports of runs, comparisons and studies.

Every report is built by pure functions (data → HTML string) and is one file that works
offline: the figures are hand-written SVG drawn in Python, the only script is a few lines of
inline JavaScript for the legend toggles, and the page references no URL.

>>> from brakewave.report import render_run_report  # doctest: +SKIP
>>> html = render_run_report(bw.simulate(bw.load_scenario("coaches-10x30t")))  # doctest: +SKIP
"""

from __future__ import annotations

from brakewave.report.compare_report import render_comparison_report
from brakewave.report.data import RunData, run_data_from_directory, run_data_from_result
from brakewave.report.run_report import render_run_data, render_run_report
from brakewave.report.study_report import render_study_report

__all__ = [
    "REPORT_FILE",
    "RunData",
    "render_comparison_report",
    "render_run_data",
    "render_run_report",
    "render_study_report",
    "report_payload",
    "run_data_from_directory",
    "run_data_from_result",
]

#: File name of a report inside an output directory.
REPORT_FILE = "report.html"


def report_payload(html: str) -> dict[str, bytes]:
    """``{"report.html": bytes}``, ready for :func:`brakewave.io.results_files.write_payloads`."""
    return {REPORT_FILE: html.encode("utf-8")}
