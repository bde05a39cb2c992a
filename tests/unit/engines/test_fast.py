"""The fast engine's output buffers: reserved for the time limit, grown when full."""

from __future__ import annotations

import numpy as np

import brakewave as bw
from brakewave.assembly import assemble
from brakewave.engines import fast


def test_capacity_is_one_row_per_output_time_and_capped_by_memory() -> None:
    assert fast.sample_capacity(0.0, 600.0, 0.02, 42) == 30_002
    assert fast.sample_capacity(5.0, 6.0, 0.5, 42) == 16  # a floor for tiny runs
    wide = 10_000  # components: the reservation stops at MAX_PREALLOCATED_BYTES
    assert fast.sample_capacity(0.0, 600.0, 0.001, wide) == fast.MAX_PREALLOCATED_BYTES // (
        8 * wide
    )


def test_outputs_do_not_depend_on_the_reserved_rows() -> None:
    """Starting from 16 rows the arrays double eight times (the founding case writes 2568
    rows): every output is the same as with the rows reserved up front."""
    problem = assemble(bw.load_scenario("coaches-10x30t"))
    reserved = fast.run(problem)
    grown = fast.run(problem, capacity=16)
    assert reserved.t.shape[0] > 16 * 2**7
    for name in ("t", "y", "stuck", "direction", "max_compression", "max_tension", "stop_time"):
        np.testing.assert_array_equal(getattr(grown, name), getattr(reserved, name), err_msg=name)
    assert grown.accepted_steps == reserved.accepted_steps


def test_outputs_hold_only_the_rows_written() -> None:
    problem = assemble(bw.load_scenario("coaches-10x30t"))
    raw = fast.run(problem)
    assert raw.t.shape[0] == raw.y.shape[0] == raw.stuck.shape[0] == raw.direction.shape[0]
    assert np.all(np.diff(raw.t) > 0.0)
    assert raw.t[0] == problem.t0 and np.isfinite(raw.y).all()
    assert raw.stuck[-1].all()  # the train stopped: its last sample is the standstill
    np.testing.assert_array_equal(raw.y[0], problem.y0)
