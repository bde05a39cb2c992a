"""The right-hand side's SIMD passes for long trains (brakewave.physics.motion.rhs_passes)
against its single pass (rhs_kernel): the same laws, to rounding, with every kind of brake
equipment, and the same runs."""

from __future__ import annotations

import re

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.engines import fast
from brakewave.io.library import case_file
from brakewave.io.scenario_file import parse_scenario
from brakewave.physics import coupling as pc
from brakewave.physics import motion as pm

# Packaged cases covering the equipment beyond the seed model: WSP cycles and lagged limits
# on adhesion in time and along the track, position R, magnetic-track and eddy-current
# brakes, tread blocks (Karwatzki law), a μ(v) pad curve, freight in G with load control,
# and resistance with a gradient profile (the freight cases).
CASES = [
    "coaches-10x30t",
    "coaches-10x30t-wsp",
    "coaches-10x30t-wsp-lag",
    "coaches-10x30t-wsp-track",
    "coaches-10x30t-mg",
    "coaches-10x30t-ecb",
    "coaches-10x30t-pad-curve",
    "coaches-10x40t-block-R",
    "freight-loco-20x90t-G",
    "freight-loco-15-wagons-mixed-load",
]


def _long(case: str) -> bw.Scenario:
    """The case with every count of its composition multiplied until the train has at least
    PASSES_FROM vehicles (the passes' path)."""
    text = case_file(case)[0]
    counts = [int(c) for c in re.findall(r"(?m)^count = (\d+)", text)]
    factor = -(-pm.PASSES_FROM // max(sum(counts), 1)) + 1
    text = re.sub(r"(?m)^count = (\d+)", lambda m: f"count = {int(m[1]) * factor}", text)
    scenario = parse_scenario(text, file=f"<{case}, longer>")
    assert len(scenario.train.vehicles) >= pm.PASSES_FROM
    return scenario


def _states(p, rng, count):
    """States around the start: deflections across slack, every branch and the solid ends of
    both sides, speeds forwards and backwards, hysteresis states beyond ±1, and WSP states."""
    n, m = p.n, p.y0.size
    ys = np.tile(p.y0, (count, 1))
    reach = 1.1 * (p.cpl[0, pc.S_SLACK] + p.cpl[0, pc.S_STROKE])
    ys[:, 0] = rng.uniform(0.0, 3000.0, count)
    ys[:, 1:n] = rng.uniform(-reach, reach, (count, n - 1))
    ys[:, n : 2 * n] = rng.uniform(-2.0, 70.0, (count, n))
    ys[:, 2 * n : 3 * n - 1] = rng.uniform(-1.3, 1.3, (count, n - 1))
    if m > 4 * n + 2:
        ys[:, 4 * n + 2 : 5 * n + 2] = rng.uniform(0.0, 5e4, (count, n))
        ys[:, 5 * n + 2 :] = rng.uniform(-1.2, 1.2, (count, n))
    return ys


def _evaluate(passes, p, t, y, stuck, direction):
    dydt = np.zeros((2, y.size))
    out = pm.force_buffers(p.n)
    if passes:
        work = pm.passes_work(p.n)
        pm.rhs_passes(t, y, p.n, stuck, direction, *p.model, *p.passes_tables, dydt, 1, *out, work)
    else:
        pm.rhs_kernel(t, y, p.n, stuck, direction, *p.model, dydt, 1, *out)
    return dydt[1], out


@pytest.mark.parametrize("case", CASES)
def test_the_passes_compute_the_single_pass(case):
    """Every component of dy/dt and every force buffer agree, at times before, during and
    after the filling of the cylinders, with vehicles held and moving backwards. The two
    differ by the coupling law's form (clipped ramps against branches) and the order of the
    sums: rounding, 1e-12 relative plus 1e-9 of each quantity's scale."""
    p = assemble(_long(case))
    n = p.n
    rng = np.random.default_rng(11)
    for k, y in enumerate(_states(p, rng, 12)):
        t = [0.0, 0.3, 1.0, 2.5, 4.0, 7.0, 15.0, 40.0][k % 8]
        stuck = (rng.random(n) < 0.2).astype(np.int64)
        direction = np.where(rng.random(n) < 0.1, -1.0, 1.0)
        got, got_out = _evaluate(True, p, t, y, stuck, direction)
        want, want_out = _evaluate(False, p, t, y, stuck, direction)
        scale = np.maximum.reduce([np.abs(want), np.full_like(want, 1e-9)])
        assert_allclose(got, want, rtol=1e-12, atol=1e-9 * scale.max(), err_msg=case)
        for name, a, b in zip(("coupling", "brake", "pressure", "gravity", "used", "available"),
                              got_out, want_out, strict=True):  # fmt: skip
            if name == "coupling":
                a, b = a[: n - 1], b[: n - 1]
            assert_allclose(a, b, rtol=1e-12, atol=1e-9 * np.nanmax(np.abs(b), initial=1.0),
                            err_msg=f"{case}: {name}")  # fmt: skip


def test_equipped_vehicles_are_those_with_more_than_a_disc_brake():
    """The passes hand exactly the vehicles with equipment beyond the seed model to the
    vehicle-by-vehicle code: none in the founding train, all ten WSP coaches, the locomotive
    and wagons of a freight train with block brakes."""
    assert assemble(bw.load_scenario("coaches-10x30t")).passes_tables[2].size == 0
    assert assemble(bw.load_scenario("coaches-10x30t-wsp")).passes_tables[2].tolist() == list(
        range(10)
    )
    freight = assemble(bw.load_scenario("freight-loco-20x90t-G"))
    laws = freight.veh[:, pm.V_LAW]
    assert set(freight.passes_tables[2]) >= set(np.flatnonzero(laws != 0))


def test_a_long_run_is_the_same_with_either_code():
    """A 70-coach emergency stop, first 12 s (the run-in and the ringing after it), integrated
    by the fast engine with the passes and by the reference engine, which evaluates the
    single pass (scipy calls brakewave.physics.motion.train_rhs), both at 1e-8: the state at
    the end and the peak forces agree as the two engines do on the founding cases
    (tests/integration/test_engines_agree.py: 0.5 % of the train's largest force)."""
    from dataclasses import replace

    from brakewave.engines import reference

    text = case_file("coaches-10x30t")[0].replace("count = 10", "count = 70")
    p = replace(assemble(parse_scenario(text, file="<70 coaches>"), tolerance=1e-8), t_end=12.0)
    assert p.n >= pm.PASSES_FROM
    a, b = fast.run(p), reference.run(p)
    assert a.status == b.status == 1  # the time limit
    n = p.n
    assert_allclose(a.y[-1, 0], b.y[-1, 0], rtol=1e-8)  # the front's distance
    # speeds: 1e-4 m/s, as test_engines_agree (a hundred times the speed tolerance at 1e-6)
    assert_allclose(a.y[-1, n : 2 * n], b.y[-1, n : 2 * n], rtol=0, atol=1e-4)
    scale = max(b.max_compression.max(), b.max_tension.max())
    assert_allclose(a.max_compression, b.max_compression, rtol=0, atol=5e-3 * scale)
    assert_allclose(a.max_tension, b.max_tension, rtol=0, atol=5e-3 * scale)


def test_a_train_without_equipment_runs_the_seed_models_kernel_to_the_same_result():
    """The founding case, none of whose vehicles has equipment beyond the seed model, is
    integrated by the driver compiled without it (integrate_seed); the full driver gives the
    same steps, states and peaks bit for bit. Trains with any equipment, and long trains,
    take the other drivers."""
    p = assemble(bw.load_scenario("coaches-10x30t"))
    assert p.plain and fast.driver_for(p) is fast.integrate_seed
    seed, full = fast.run(p), fast.run(p, driver=fast.integrate)
    assert (seed.accepted_steps, seed.rejected_steps, seed.rhs_evaluations) == (
        full.accepted_steps, full.rejected_steps, full.rhs_evaluations
    )  # fmt: skip
    assert np.array_equal(seed.t, full.t) and np.array_equal(seed.y, full.y)
    assert np.array_equal(seed.max_compression, full.max_compression)
    assert np.array_equal(seed.max_tension, full.max_tension)
    for case in ("coaches-10x30t-wsp", "coaches-10x40t-block-R", "coaches-10x30t-mg"):
        equipped = assemble(bw.load_scenario(case))
        assert not equipped.plain and fast.driver_for(equipped) is fast.integrate
    assert fast.driver_for(assemble(_long("coaches-10x30t"))) is fast.integrate_long
