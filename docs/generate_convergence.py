"""Regenerate docs/convergence.md: how close every packaged case is to converged at the
default tolerance, and how far the reference engine agrees with the fast one.

For each case of ``brakewave.list_cases()``: the fast engine at tolerances 1e-5, 1e-6 (the
default) and 1e-7 against a reference run at 1e-9, and the scipy engine at 1e-6 against the
fast engine at 1e-6. Errors are relative: the stopping distance to its converged value; the
peak compression and peak tension of the train (the largest over its couplings) each to its
converged value, and whether the coupling that carries it is the same. Usage::

    python docs/generate_convergence.py            # about 5 minutes on 2 cores

The page states the date and the package version it was measured with.
"""

from __future__ import annotations

import datetime
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import brakewave as bw

TOLERANCES = (1e-5, 1e-6, 1e-7)
REFERENCE = 1e-9
PAGE = Path(__file__).with_name("convergence.md")
MOVED = " \\*"  # a peak at another coupling than in the converged run


def _peaks(result) -> tuple[float, int, float, int, float]:
    m = result.metrics
    if m.max_compression.size == 0:
        return (math.nan, 0, math.nan, 0, m.stopping_distance)
    jc, jt = int(np.argmax(m.max_compression)), int(np.argmax(m.max_tension))
    return (
        float(m.max_compression[jc]),
        jc + 1,
        float(m.max_tension[jt]),
        jt + 1,
        m.stopping_distance,
    )


def _relative(value: float, reference: float) -> float:
    if not (math.isfinite(value) and math.isfinite(reference)) or reference == 0.0:
        return math.nan
    return abs(value / reference - 1.0)


def _errors(result, reference) -> tuple[float, float, float, bool]:
    """The stopping distance's relative error; the peak compression's and peak tension's
    errors as shares of the train's largest converged peak (as the engines' tests measure
    them: a small peak next to a large one carries no relative precision; at least 1 N, so
    that a train without coupling forces shows none); and whether both peaks sit at the
    reference's couplings (where they are loaded at all)."""
    c, jc, t, jt, s = _peaks(result)
    c0, jc0, t0, jt0, s0 = _peaks(reference)
    scale = max(c0, t0, 1.0) if math.isfinite(c0) else math.nan
    same = (jc == jc0 or c0 < 1e-6) and (jt == jt0 or t0 < 1e-6)
    return _relative(s, s0), abs(c - c0) / scale, abs(t - t0) / scale, same


def _fmt(value: float) -> str:
    if not math.isfinite(value):
        return "n/a"
    return "0" if value == 0.0 else f"{value:.1e}"


def measure() -> list[dict]:
    rows = []
    for name, _ in bw.list_cases():
        scenario = bw.load_scenario(name)
        started = time.perf_counter()
        reference = bw.simulate(scenario, tolerance=REFERENCE)
        runs = {tol: bw.simulate(scenario, tolerance=tol) for tol in TOLERANCES}
        scipy = bw.simulate(scenario, engine="scipy", tolerance=1e-6)
        c0, _, t0, _, s0 = _peaks(reference)
        row = {
            "case": name,
            "stopping_distance": s0,
            "max_compression": c0,
            "max_tension": t0,
            "errors": {tol: _errors(r, reference) for tol, r in runs.items()},
            "scipy": _errors(scipy, runs[1e-6]),
            "steps": runs[1e-6].stats.accepted_steps,
            "steps_reference": reference.stats.accepted_steps,
        }
        rows.append(row)
        print(f"{name}: {time.perf_counter() - started:.1f} s", file=sys.stderr)
    return rows


def render(rows: list[dict]) -> str:
    today = datetime.date.today().isoformat()
    lines = [
        "# Convergence of the packaged cases",
        "",
        f"Measured {today} with brakewave {bw.__version__} by",
        "`python docs/generate_convergence.py` (regenerate after any change to the physics or",
        "the numerics). For every packaged case",
        f"the fast engine at tolerances {', '.join(f'{t:g}' for t in TOLERANCES)} (1e-6 is the",
        f"default) against a run at {REFERENCE:g}, and the scipy reference engine at 1e-6",
        "against the fast engine at 1e-6. Each entry gives three errors: s, the stopping",
        "distance's, relative to its converged value; C and T, the train's peak compression and",
        "peak tension (the largest over its couplings), as shares of the train's largest peak,",
        "the measure of the engines' tests (a small peak next to a large one carries no relative",
        "precision: in `freight-loco-20x90t-G` the compression peak of 35 kN, next to 110 kN of",
        "tension, is 0.16 % off at 1e-6 in its own terms, 0.05 % in the train's). \\* marks a",
        "peak at another coupling than in the converged run (two couplings with nearly the same",
        "peak).",
        "",
        "A small peak converges more slowly in relative terms than a large one: the errors are",
        "of a few newtons, and peaks are taken at step ends and at the reversals of the",
        'couplings between them (docs/model.md, "Numerics"). The issue\'s acceptance for the',
        "engines' agreement is 0.5 % at the default tolerance.",
        "",
        "| case | stopping distance [m] | peak compression [kN] | peak tension [kN] "
        "| 1e-5: s, C, T | 1e-6: s, C, T | 1e-7: s, C, T | scipy vs fast at 1e-6: s, C, T "
        "| steps at 1e-6 (1e-9) |",
        "|---|---:|---:|---:|---|---|---|---|---:|",
    ]
    for row in rows:
        cells = []
        for errors in [row["errors"][t] for t in TOLERANCES] + [row["scipy"]]:
            s, c, t, same = errors
            mark = "" if same else MOVED
            cells.append(f"{_fmt(s)}, {_fmt(c)}, {_fmt(t)}{mark}")
        compression = row["max_compression"] / 1e3
        tension = row["max_tension"] / 1e3
        lines.append(
            f"| `{row['case']}` | {row['stopping_distance']:,.1f} | {compression:,.2f} "
            f"| {tension:,.2f} | {' | '.join(cells)} | {row['steps']:,} "
            f"({row['steps_reference']:,}) |"
        )
    worst = max((max(v for v in row["scipy"][:3] if math.isfinite(v)), row["case"]) for row in rows)
    worst_default = max(
        (max(v for v in row["errors"][1e-6][:3] if math.isfinite(v)), row["case"]) for row in rows
    )
    lines += [
        "",
        f"Largest error at the default tolerance: {worst_default[0]:.1e} (`{worst_default[1]}`);"
        f" largest disagreement of the engines: {worst[0]:.1e} (`{worst[1]}`).",
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    PAGE.write_text(render(measure()))
    print(f"wrote {PAGE}", file=sys.stderr)


if __name__ == "__main__":
    main()
