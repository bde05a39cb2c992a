"""Which state components set the step size: a diagnostic of the integration, not a test.

Run from the repository root:

    python benchmarks/step_limits.py                     # the founding case and the WSP cases
    python benchmarks/step_limits.py coaches-10x30t-wsp n50
    python benchmarks/step_limits.py coaches-10x30t-wsp --loosen wsp-modes=1e4

For every accepted step of the reference engine (scipy's RK45, whose steps follow the same
error control as the fast engine's DOPRI5: 1345 against 1370 on the founding case) it finds the
state component with the largest scaled error |err_k| / (atol_k + rtol·|y_k|), the one that
limited that step, and prints, per group of the state vector (brakewave.physics.motion), the
share of the accepted steps it limited and its share of the summed squared scaled error.
``nNNN`` is the benchmark's train of NNN coaches (run_benchmarks.long_train). ``--loosen
GROUP=FACTOR`` divides that group's scaled error by FACTOR (a FACTOR times looser tolerance
for it, in this run of the reference engine only): how many steps the rest of the state needs
when that group hardly counts. (Leaving a group out altogether lets a stiff one, such as the
WSP modes, go unstable: the run then fails.)

It hooks scipy's private ``RungeKutta._estimate_error_norm``; with a scipy that lacks it, it
says so and stops.
"""

from __future__ import annotations

import argparse
import collections
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "src"))  # run from a source tree without installing
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402
import scipy.integrate._ivp.rk as scipy_rk  # noqa: E402
from run_benchmarks import long_train  # noqa: E402

import brakewave as bw  # noqa: E402
from brakewave.assembly import assemble  # noqa: E402
from brakewave.engines import reference  # noqa: E402

GROUPS = (
    "front position",
    "deflections",
    "speeds",
    "hysteresis",
    "work integrals",
    "wsp-forces",
    "wsp-modes",
)
DEFAULT_CASES = ("coaches-10x30t", "coaches-10x30t-wsp", "coaches-10x30t-wsp-lag")


def group_of_components(n: int, size: int) -> np.ndarray:
    """The index into GROUPS of every state component (layout of brakewave.physics.motion)."""
    groups = np.empty(size, np.int64)
    groups[0] = 0
    groups[1:n] = 1
    groups[n : 2 * n] = 2
    groups[2 * n : 3 * n - 1] = 3
    groups[3 * n - 1 : 4 * n + 2] = 4
    groups[4 * n + 2 : 5 * n + 2] = 5
    groups[5 * n + 2 :] = 6
    return groups


def scenario_for(name: str):
    if name.startswith("n") and name[1:].isdigit():
        return long_train(int(name[1:]))
    return bw.load_scenario(name)


def diagnose(name: str, loosen: dict[str, float]) -> None:
    problem = assemble(scenario_for(name))
    groups = group_of_components(problem.n, problem.y0.size)
    weight = np.ones(problem.y0.size)
    for group, factor in loosen.items():
        weight[groups == GROUPS.index(group)] = 1.0 / factor
    limiting = collections.Counter()
    squared = np.zeros(len(GROUPS))
    original = scipy_rk.RungeKutta._estimate_error_norm

    def norm(self, K, h, scale):
        err = self._estimate_error(K, h) / scale * weight
        value = np.linalg.norm(err) / err.size**0.5
        if value < 1.0:  # accepted (scipy's test)
            limiting[int(groups[np.argmax(np.abs(err))])] += 1
            squared[:] += np.bincount(groups, err * err, len(GROUPS)) / max(err @ err, 1e-300)
        return value

    scipy_rk.RungeKutta._estimate_error_norm = norm
    try:
        start = time.perf_counter()
        raw = reference.run(problem)
        seconds = time.perf_counter() - start
    finally:
        scipy_rk.RungeKutta._estimate_error_norm = original
    accepted = sum(limiting.values())
    looser = "".join(f", {g} {f:g}× looser" for g, f in loosen.items())
    print(
        f"{name}: {raw.accepted_steps} accepted steps, {raw.rejected_steps} rejected, "
        f"{float(raw.t[-1]):.1f} s simulated ({seconds:.1f} s wall{looser}; status {raw.status})"
    )
    print(f"  {'group':16s} {'limits':>8s} {'error²':>8s}")
    for k, group in enumerate(GROUPS):
        if (groups == k).any():
            share = limiting[k] / max(accepted, 1)
            print(f"  {group:16s} {share:8.1%} {squared[k] / max(accepted, 1):8.1%}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cases", nargs="*", default=DEFAULT_CASES)
    parser.add_argument("--loosen", action="append", default=[], metavar="GROUP=FACTOR")
    args = parser.parse_args()
    loosen = {}
    for item in args.loosen:
        group, _, factor = item.partition("=")
        if group not in GROUPS or not factor.replace(".", "", 1).replace("e", "", 1).isdigit():
            parser.error(f"--loosen {item}: GROUP=FACTOR with GROUP one of {', '.join(GROUPS)}")
        loosen[group] = float(factor)
    if not hasattr(scipy_rk.RungeKutta, "_estimate_error_norm"):
        sys.exit("this scipy has no RungeKutta._estimate_error_norm to hook")
    for name in args.cases:
        diagnose(name, loosen)


if __name__ == "__main__":
    main()
