"""Time the fast engine on packaged cases with brakewave imported from a given source tree.

A helper of ``run_benchmarks.py``, which runs it in fresh processes to compare two builds of
the package (the shipped kernel against the seed model's)::

    python benchmarks/time_engine.py SOURCE CASE [CASE ...] [--repeats N]

``SOURCE`` is the directory that holds the ``brakewave`` package. A case written ``NAME@full``
is run on the driver compiled with all the equipment (``brakewave.engines.fast.integrate``)
even if it has none (then the engine would take ``integrate_seed``). After a warm-up run (numba
loads or compiles its cache) each case is run ``N`` times; one JSON line per case gives the
wall times of ``brakewave.engines.fast.run`` on the assembled problem, the steps and the
simulated time.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", type=Path, help="directory holding the brakewave package")
    parser.add_argument("cases", nargs="+", help="packaged case names")
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    source = args.source.resolve()
    sys.path.insert(0, str(source))
    import brakewave as bw
    from brakewave.assembly import assemble
    from brakewave.engines import fast

    if not Path(bw.__file__).resolve().is_relative_to(source):
        raise SystemExit(f"brakewave was imported from {bw.__file__}, not from {source}")
    for case in args.cases:
        name, _, variant = case.partition("@")
        problem = assemble(bw.load_scenario(name))
        driver = fast.integrate if variant == "full" else None
        raw = fast.run(problem, driver=driver)  # warm-up
        times = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            fast.run(problem, driver=driver)
            times.append(time.perf_counter() - start)
        record = {
            "case": case,
            "source": str(source),
            "times_s": times,
            "steps": raw.accepted_steps,
            "rejected_steps": raw.rejected_steps,
            "simulated_time_s": float(raw.t[-1]),
        }
        print(json.dumps(record), flush=True)


if __name__ == "__main__":
    main()
