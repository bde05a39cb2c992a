"""Benchmark: 10,000 Monte Carlo variants of the founding case on N local workers.

Scatter of pad friction, filling time and payload per vehicle (the packaged study
``founding-scatter`` with ``samples`` raised to 5,000 over its 2 valve positions). Prints the
wall time and the variants per second. Usage::

    PYTHONPATH=src python benchmarks/run_study_benchmark.py [--workers 2] [--variants 10000]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from brakewave.studies import count, parse_study, run_study

STUDY = Path(__file__).parents[1] / "src/brakewave/library/studies/founding-scatter.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--workers", type=int, default=2, help="0: run_study's default choice (workers_worth)"
    )
    parser.add_argument("--variants", type=int, default=10_000)
    args = parser.parse_args()
    text = STUDY.read_text().replace("samples = 100", f"samples = {args.variants // 2}")
    study = parse_study(text, file=str(STUDY), directory=STUDY.parent)
    with tempfile.TemporaryDirectory() as directory:
        start = time.perf_counter()
        run = run_study(study, directory, workers=args.workers or None)
        wall = time.perf_counter() - start
    failed = int((run.table["status"] != "train stopped").sum())
    print(
        f"{count(study):,} variants on {args.workers or 'the default choice of'} workers: "
        f"{wall:.1f} s, "
        f"{count(study) / wall:,.0f} variants/s, {failed} not stopped"
    )


if __name__ == "__main__":
    main()
