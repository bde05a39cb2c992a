"""Benchmarks of brakewave (DESIGN.md "Budgets"). Run from the repository root:

    python benchmarks/run_benchmarks.py            # full run (a few minutes on 2 cores)
    python benchmarks/run_benchmarks.py --quick    # fewer repetitions, smaller trains

It measures, after a warm-up (numba compiles once and caches on disk):

(a) the founding case ``coaches-10x30t`` with the fast engine, median over >= 20 runs, both the
    whole ``simulate()`` call and the engine alone
    (``brakewave.engines.fast.run(brakewave.assembly.assemble(scenario))``), and with the scipy
    reference engine at the same tolerance; the ratio scipy / fast and the step counts;
(b) a 200-vehicle train of library coaches from 250 km/h with ``solver.max_time = 120 s``;
(c) the cost against the number of vehicles (10, 25, 50, 100, 200): time per simulated second
    and per vehicle, with the exponent of a power-law fit;
(d) accepted and rejected steps of every run;
(e) what the brake equipment beyond the seed model costs: the founding case with the shipped
    kernel against a copy of the package compiled with ``brakewave.physics.motion.EQUIPMENT =
    False`` (the seed model's kernel; the shipped engine runs the founding case, which has no
    such equipment, on a driver compiled without it too, so the founding case is also timed on
    the driver with all of it compiled in, ``brakewave.engines.fast.integrate``, what a
    train with any equipment takes), and the 10-coach WSP cases with random adhesion
    ``coaches-10x30t-wsp`` (dump-and-reapply cycles; adhesion random in time, with a leafy
    stretch), ``coaches-10x30t-wsp-track`` (along the track) and ``coaches-10x30t-wsp-lag``
    (the first with the lagged WSP) against the founding case; each in fresh processes
    (``benchmarks/time_engine.py``), alternated over a few rounds.

It prints a table and writes ``benchmarks/results.json``. Timings are wall-clock
(``time.perf_counter``) on whatever machine runs it; nothing here is a test.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))  # run from a source tree without installing

import numpy as np  # noqa: E402

import brakewave as bw  # noqa: E402
from brakewave.assembly import assemble  # noqa: E402
from brakewave.engines import fast, reference  # noqa: E402
from brakewave.io import parse_scenario  # noqa: E402

FOUNDING_CASE = "coaches-10x30t"
WSP_CASES = ("coaches-10x30t-wsp", "coaches-10x30t-wsp-track", "coaches-10x30t-wsp-lag")
"""10-coach WSP cases with random adhesion: dump-and-reapply cycles with the adhesion random in
time and a leafy stretch, and random along the track; and the first with the lagged WSP."""
SOURCE = HERE.parent / "src"
TRAIN_SIZES = (10, 25, 50, 100, 200)

LONG_TRAIN = """\
name = "coaches-{n}"
description = "{n} library coaches of 30 t, emergency brake from 250 km/h (benchmark)"
initial_speed = "250 km/h"
running_resistance = false

[solver]
max_time = "120 s"

[[train]]
vehicle = "coach-26m-disc"
count = {n}
mass = "30 t"
"""


def long_train(n: int):
    """A train of ``n`` library coaches, otherwise as the founding case, max_time 120 s."""
    return parse_scenario(LONG_TRAIN.format(n=n), file=f"<benchmark coaches-{n}>")


def timed(function, repeats: int) -> tuple[float, list[float], object]:
    """Median wall time [s] of ``repeats`` calls, all times, and the last return value."""
    times, value = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        value = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), times, value


def founding_case(repeats: int, scipy_repeats: int) -> dict:
    """(a): fast engine (whole simulate() and engine alone) against the scipy engine."""
    scenario = bw.load_scenario(FOUNDING_CASE)
    problem = assemble(scenario)
    bw.simulate(scenario)  # warm-up: loads (or compiles) the cached kernels
    fast.run(problem)
    t_sim, sims, result = timed(lambda: bw.simulate(scenario), repeats)
    t_engine, engines, raw = timed(lambda: fast.run(assemble(scenario)), repeats)
    reference.run(problem)  # warm-up of the scipy path (numba RHS called from Python)
    t_scipy, scipys, raw_scipy = timed(lambda: reference.run(assemble(scenario)), scipy_repeats)
    summary = result.summary()
    return {
        "case": FOUNDING_CASE,
        "tolerance": problem.rtol,
        "repeats_fast": repeats,
        "repeats_scipy": scipy_repeats,
        "simulate_median_s": t_sim,
        "fast_engine_median_s": t_engine,
        "scipy_engine_median_s": t_scipy,
        "simulate_min_s": min(sims),
        "fast_engine_min_s": min(engines),
        "scipy_engine_min_s": min(scipys),
        "ratio_scipy_over_fast_engine": t_scipy / t_engine,
        "ratio_scipy_over_fast_simulate": t_scipy / t_sim,
        "fast_steps": raw.accepted_steps,
        "fast_rejected_steps": raw.rejected_steps,
        "fast_rhs_evaluations": raw.rhs_evaluations,
        "scipy_steps": raw_scipy.accepted_steps,
        "scipy_rhs_evaluations": raw_scipy.rhs_evaluations,
        "simulated_time_s": float(raw.t[-1]),
        "stopping_distance_m": summary["stopping_distance"],
        "max_compression_N": summary["max_compression"],
        "max_tension_N": summary["max_tension"],
    }


def scaling(sizes, repeats: int) -> list[dict]:
    """(b)–(d): cost of trains of ``sizes`` vehicles (engine alone, median of ``repeats``)."""
    rows = []
    for n in sizes:
        scenario = long_train(n)
        fast.run(assemble(scenario))  # warm-up
        t_engine, engines, raw = timed(lambda s=scenario: fast.run(assemble(s)), repeats)
        t_sim, sims, result = timed(lambda s=scenario: bw.simulate(s), max(1, repeats // 2))
        simulated = float(raw.t[-1])
        rows.append(
            {
                "vehicles": n,
                "repeats": repeats,
                "engine_median_s": t_engine,
                "simulate_median_s": t_sim,
                "engine_min_s": min(engines),
                "simulate_min_s": min(sims),
                "simulated_time_s": simulated,
                "stopped": raw.status == 0,
                "status": result.stats.status,
                "steps": raw.accepted_steps,
                "rejected_steps": raw.rejected_steps,
                "rhs_evaluations": raw.rhs_evaluations,
                "engine_s_per_simulated_s": t_engine / simulated,
                "engine_us_per_simulated_s_per_vehicle": 1e6 * t_engine / simulated / n,
                "engine_us_per_step_per_vehicle": 1e6 * t_engine / raw.accepted_steps / n,
            }
        )
        print(
            f"  {n:4d} vehicles: {1e3 * t_engine:8.1f} ms (fastest {1e3 * min(engines):.1f}), "
            f"{raw.accepted_steps} steps",
            flush=True,
        )
    return rows


def _engine_times(source: Path, cases: list[str], repeats: int) -> dict[str, dict]:
    """Run ``time_engine.py`` in a fresh process on ``cases`` with brakewave from ``source``."""
    command = [sys.executable, str(HERE / "time_engine.py"), str(source), *cases]
    done = subprocess.run(
        [*command, "--repeats", str(repeats)], capture_output=True, text=True, check=False
    )
    if done.returncode:
        raise RuntimeError(f"{' '.join(command)} failed:\n{done.stderr}")
    records = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("{")]
    return {r["case"]: r for r in records}


def seed_model_copy(directory: Path) -> Path:
    """A copy of the package in ``directory`` whose kernel is compiled without the equipment
    beyond the seed model (``EQUIPMENT = False``); returns the directory holding it."""
    target = directory / "brakewave"
    shutil.copytree(
        SOURCE / "brakewave", target, ignore=shutil.ignore_patterns("__pycache__", "*.nb[ic]")
    )
    motion = target / "physics" / "motion.py"
    text = motion.read_text(encoding="utf-8")
    if text.count("\nEQUIPMENT = True\n") != 1:
        raise RuntimeError(f"{motion}: no line 'EQUIPMENT = True' to switch off")
    motion.write_text(text.replace("\nEQUIPMENT = True\n", "\nEQUIPMENT = False\n"), "utf-8")
    return directory


def equipment_cost(repeats: int, rounds: int) -> dict:
    """(e): the founding case with and without the equipment compiled in, and the WSP cases."""
    full = f"{FOUNDING_CASE}@full"  # on the driver with all the equipment compiled in
    shipped_cases = [FOUNDING_CASE, full, *WSP_CASES]
    times = {case: [] for case in shipped_cases} | {"seed": []}
    with tempfile.TemporaryDirectory(prefix="brakewave-seed-kernel-") as tmp:
        seed_source = seed_model_copy(Path(tmp))
        # Compile both on disk first: code freshly compiled in the process that times it ran
        # 10-25 % faster on the founding case than the same code loaded from numba's cache
        # (page faults, benchmarks/README.md), and users always run the cached code.
        _engine_times(SOURCE, shipped_cases, 1)
        _engine_times(seed_source, [FOUNDING_CASE], 1)  # (it has no WSP: the founding case only)
        for _ in range(rounds):  # alternated, so that a change of machine load hits both
            shipped = _engine_times(SOURCE, shipped_cases, repeats)
            seed = _engine_times(seed_source, [FOUNDING_CASE], repeats)
            for case in shipped_cases:
                times[case] += shipped[case]["times_s"]
            times["seed"] += seed[FOUNDING_CASE]["times_s"]
    if seed[FOUNDING_CASE]["steps"] != shipped[FOUNDING_CASE]["steps"]:
        raise RuntimeError("the seed model's kernel took other steps than the shipped one")
    median = {key: statistics.median(values) for key, values in times.items()}
    fastest = {key: min(values) for key, values in times.items()}
    founding_rate = median[FOUNDING_CASE] / shipped[FOUNDING_CASE]["simulated_time_s"]
    return {
        "case": FOUNDING_CASE,
        "repeats": repeats * rounds,
        "shipped_median_s": median[FOUNDING_CASE],
        "seed_model_median_s": median["seed"],
        "shipped_min_s": fastest[FOUNDING_CASE],
        "seed_model_min_s": fastest["seed"],
        "unused_equipment_cost_median": median[FOUNDING_CASE] / median["seed"] - 1.0,
        "unused_equipment_cost_min": fastest[FOUNDING_CASE] / fastest["seed"] - 1.0,
        "full_driver_median_s": median[full],
        "full_driver_min_s": fastest[full],
        "equipment_compiled_in_cost_median": median[full] / median["seed"] - 1.0,
        "simulated_time_s": shipped[FOUNDING_CASE]["simulated_time_s"],
        "steps": shipped[FOUNDING_CASE]["steps"],
        "wsp": {
            case: {
                "median_s": median[case],
                "min_s": fastest[case],
                "over_founding_median": median[case] / median[FOUNDING_CASE],
                "over_founding_min": fastest[case] / fastest[FOUNDING_CASE],
                "over_founding_per_simulated_s": median[case]
                / shipped[case]["simulated_time_s"]
                / founding_rate,
                "steps": shipped[case]["steps"],
                "rejected_steps": shipped[case]["rejected_steps"],
                "simulated_time_s": shipped[case]["simulated_time_s"],
            }
            for case in WSP_CASES
        },
    }


def fitted_exponent(rows: list[dict], key: str) -> float:
    """Exponent p of a least-squares fit ``key ∝ n^p`` over the rows."""
    n = np.array([r["vehicles"] for r in rows], float)
    y = np.array([r[key] for r in rows], float)
    return float(np.polyfit(np.log(n), np.log(y), 1)[0])


def machine() -> dict:
    import numba
    import scipy

    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "cpu_count": os.cpu_count(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "scipy": scipy.__version__,
        "brakewave": bw.__version__,
    }


def print_report(report: dict) -> None:
    a = report["founding_case"]
    print()
    print(
        f"(a) founding case {a['case']} (rtol {a['tolerance']:g}, "
        f"{a['simulated_time_s']:.2f} s simulated)"
    )
    print(
        f"    simulate(), fast engine    median of {a['repeats_fast']:3d}: "
        f"{1e3 * a['simulate_median_s']:9.2f} ms   (fastest {1e3 * a['simulate_min_s']:.2f})"
    )
    print(
        f"    fast engine alone          median of {a['repeats_fast']:3d}: "
        f"{1e3 * a['fast_engine_median_s']:9.2f} ms   (fastest {1e3 * a['fast_engine_min_s']:.2f})"
        f"   steps {a['fast_steps']} (rejected {a['fast_rejected_steps']})"
    )
    print(
        f"    scipy engine (RK45) alone  median of {a['repeats_scipy']:3d}: "
        f"{1e3 * a['scipy_engine_median_s']:9.2f} ms   "
        f"(fastest {1e3 * a['scipy_engine_min_s']:.2f})   steps {a['scipy_steps']}"
    )
    print(
        f"    ratio scipy / fast: {a['ratio_scipy_over_fast_engine']:.1f} (engines), "
        f"{a['ratio_scipy_over_fast_simulate']:.1f} (scipy engine / whole simulate())"
    )
    print()
    print("(b)-(d) library coaches of 30 t, 250 km/h, max_time 120 s, fast engine alone")
    header = (
        f"{'n':>5} {'engine ms':>10} {'fastest':>8} {'simulate ms':>12} {'sim. s':>7} "
        f"{'stopped':>8} "
        f"{'steps':>7} {'rejected':>9} {'ms/sim s':>9} {'us/sim s/veh':>13}"
    )
    print(header)
    print("-" * len(header))
    for r in report["scaling"]:
        print(
            f"{r['vehicles']:5d} {1e3 * r['engine_median_s']:10.1f} "
            f"{1e3 * r['engine_min_s']:8.1f} "
            f"{1e3 * r['simulate_median_s']:12.1f} {r['simulated_time_s']:7.1f} "
            f"{'yes' if r['stopped'] else 'no':>8} {r['steps']:7d} {r['rejected_steps']:9d} "
            f"{1e3 * r['engine_s_per_simulated_s']:9.2f} "
            f"{r['engine_us_per_simulated_s_per_vehicle']:13.1f}"
        )
    f = report["fit"]
    print(
        f"fitted exponent: time per simulated second ∝ n^{f['time_per_simulated_s']:.2f}; "
        f"time per step ∝ n^{f['time_per_step']:.2f}; steps ∝ n^{f['steps']:.2f}"
    )
    e = report["equipment"]
    print()
    print(f"(e) brake equipment beyond the seed model, fast engine alone, {e['repeats']} runs each")
    print(
        f"    {e['case']}, seed model's kernel: {1e3 * e['seed_model_median_s']:7.2f} ms median "
        f"(fastest {1e3 * e['seed_model_min_s']:.2f})"
    )
    print(
        f"    {e['case']}, shipped kernel:      {1e3 * e['shipped_median_s']:7.2f} ms median "
        f"(fastest {1e3 * e['shipped_min_s']:.2f}); unused equipment costs "
        f"{100 * e['unused_equipment_cost_median']:+.1f} % "
        f"({100 * e['unused_equipment_cost_min']:+.1f} % fastest)"
    )
    print(
        f"    {e['case']}, shipped, on the driver with all the equipment compiled in (which a "
        f"train with any takes): {1e3 * e['full_driver_median_s']:.2f} ms median "
        f"(fastest {1e3 * e['full_driver_min_s']:.2f}), "
        f"{100 * e['equipment_compiled_in_cost_median']:+.1f} %"
    )
    for case, w in e["wsp"].items():
        print(
            f"    {case}: {1e3 * w['median_s']:7.2f} ms median (fastest {1e3 * w['min_s']:.2f}), "
            f"{w['steps']} steps over {w['simulated_time_s']:.1f} s: "
            f"{w['over_founding_median']:.2f}× the founding case "
            f"({w['over_founding_min']:.2f}× fastest; {w['over_founding_per_simulated_s']:.2f}× "
            f"per simulated second, the founding case stopping after {e['simulated_time_s']:.1f} s)"
        )
    print(
        f"machine: {report['machine']['cpu_count']} cores, {report['machine']['processor']}, "
        f"Python {report['machine']['python']}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, n ≤ 50")
    parser.add_argument("--output", type=Path, default=HERE / "results.json")
    args = parser.parse_args()
    repeats, scipy_repeats = (5, 2) if args.quick else (21, 5)
    sizes = TRAIN_SIZES[:3] if args.quick else TRAIN_SIZES
    print("warming up and timing the founding case …", flush=True)
    founding = founding_case(repeats, scipy_repeats)
    print("timing trains of", ", ".join(map(str, sizes)), "vehicles …", flush=True)
    rows = scaling(sizes, 5 if args.quick else 7)
    for r in rows:
        r["time_per_step_s"] = r["engine_median_s"] / r["steps"]
    print("timing the brake equipment (a copy of the package compiles once) …", flush=True)
    equipment = equipment_cost(repeats, 2 if args.quick else 3)
    report = {
        "machine": machine(),
        "founding_case": founding,
        "scaling": rows,
        "fit": {
            "time_per_simulated_s": fitted_exponent(rows, "engine_s_per_simulated_s"),
            "time_per_step": fitted_exponent(rows, "time_per_step_s"),
            "steps": fitted_exponent(rows, "steps"),
        },
        "equipment": equipment,
    }
    print_report(report)
    args.output.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    print(f"written: {args.output}")


if __name__ == "__main__":
    main()
