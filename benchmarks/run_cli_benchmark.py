"""Benchmark: ``brakewave run`` from a fresh shell, with numba's compile cache warm.

DESIGN.md's budget: the founding case run from a cold shell, outputs and plots written, in
≤ 5 s. Each run is a new process (``brakewave run -o DIR`` with the console script of this
Python), so every import, pint's unit registry and the loading of the compiled kernels count,
as they do for a user. A first, untimed run warms the caches. Then a breakdown of one run by
phase, measured in another fresh process one phase after the other (the command itself
draws the figures in two forked processes while it reads, simulates and writes the tables,
so it takes less than their sum). Usage::

    python benchmarks/run_cli_benchmark.py [--runs 5]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PHASES = """\
import time
marks = [time.perf_counter()]
def mark():
    marks.append(time.perf_counter())
import brakewave as bw
from brakewave import cli
mark()
scenario = bw.load_scenario("coaches-10x30t")
mark()
result = bw.simulate(scenario)
mark()
from brakewave.io.results_files import render_run_outputs
tables = render_run_outputs(result)
mark()
import matplotlib
matplotlib.use("Agg")
from brakewave import plotting
mark()
figures = plotting.render_run_figures(result)
mark()
print(" ".join(f"{b - a:.3f}" for a, b in zip(marks, marks[1:])), len(figures))
"""
PHASE_NAMES = (
    "import brakewave and the CLI",
    "load the scenario (pint's registry, validation)",
    "simulate (loading the compiled kernels from the cache)",
    "tables and summary.json (pandas, pyarrow)",
    "import matplotlib",
    "the figures ({count} for the founding case)",
)


def command() -> list[str]:
    """The ``brakewave`` console script installed beside this Python."""
    script = Path(sys.executable).parent / "brakewave"
    found = script if script.exists() else shutil.which("brakewave")
    if found is None:
        raise SystemExit("no brakewave command beside this Python: pip install . first")
    return [str(found)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    brakewave = command()
    with tempfile.TemporaryDirectory() as directory:
        out = ["-o", str(Path(directory) / "out")]
        subprocess.run([*brakewave, "run", *out], check=True, capture_output=True)  # warm-up
        times = []
        for _ in range(args.runs):
            start = time.perf_counter()
            subprocess.run([*brakewave, "run", *out], check=True, capture_output=True)
            times.append(time.perf_counter() - start)
    phases = subprocess.run(
        [sys.executable, "-c", PHASES], check=True, capture_output=True, text=True
    )
    print(
        f"brakewave run (founding case, warm compile cache), {args.runs} fresh processes: "
        f"median {statistics.median(times):.2f} s, fastest {min(times):.2f} s (budget 5 s)"
    )
    print("one run by phase, one after the other, in another fresh process:")
    *seconds, count = phases.stdout.split()
    for name, took in zip(PHASE_NAMES, seconds, strict=True):
        print(f"  {name.format(count=count):55s} {float(took):6.2f} s")


if __name__ == "__main__":
    main()
