"""Studies: parameter sweeps and Monte Carlo over a base scenario (``docs/studies.md``).

    study file ──load_study──▶ Study ──variants──▶ scenarios ──run_study (pool or Dask)──▶
    chunk files ──▶ results table ──analysis──▶ summary.json, figures

>>> from brakewave.studies import load_study, run_study  # doctest: +SKIP
"""

from brakewave.studies.analysis import render_analysis, summary
from brakewave.studies.runner import (
    ResumeError,
    SchedulerError,
    StudyRun,
    run_study,
    study_outputs,
    write_tables,
)
from brakewave.studies.spec import Study, load_study, parse_study
from brakewave.studies.variants import count, variant

__all__ = [
    "ResumeError",
    "SchedulerError",
    "Study",
    "StudyRun",
    "count",
    "load_study",
    "parse_study",
    "render_analysis",
    "run_study",
    "study_outputs",
    "summary",
    "variant",
    "write_tables",
]
