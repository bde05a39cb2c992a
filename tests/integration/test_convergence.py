"""Convergence as the tolerance tightens: stopping distance and peak coupling forces at 1e-5,
1e-6 and 1e-7 approach the 1e-9 result, the error shrinking with the tolerance."""

from __future__ import annotations

import numpy as np
import pytest

import brakewave as bw

TOLERANCES = (1e-5, 1e-6, 1e-7)


@pytest.fixture(scope="module", params=["coaches-10x30t", "loco120-9x30t"])
def study(request, founding_scenarios):
    s = founding_scenarios[request.param]
    ref = bw.simulate(s, tolerance=1e-9)
    return ref, [bw.simulate(s, tolerance=t) for t in TOLERANCES]


def _peak_scale(r):
    return max(r.metrics.max_compression.max(), r.metrics.max_tension.max())


def test_stopping_distance_converges(study):
    ref, runs = study
    errors = [abs(r.metrics.stopping_distance / ref.metrics.stopping_distance - 1) for r in runs]
    assert errors[0] > errors[-1]
    assert errors == sorted(errors, reverse=True), errors
    # Relative error of a global quantity: below the relative tolerance used.
    assert all(e < t for e, t in zip(errors, TOLERANCES, strict=True)), errors


def test_peak_forces_converge(study):
    ref, runs = study
    scale = _peak_scale(ref)
    errors = [
        max(
            np.abs(r.metrics.max_compression - ref.metrics.max_compression).max(),
            np.abs(r.metrics.max_tension - ref.metrics.max_tension).max(),
        )
        / scale
        for r in runs
    ]
    assert errors == sorted(errors, reverse=True), errors
    # Peaks normalised by the largest peak of the train. They are taken at step ends, whose
    # spacing changes with the tolerance, so the error falls slower than the tolerance
    # (observed ×3–×10 per decade): ask for 0.5 % (the engines' agreement level) at 1e-5 and
    # a reduction by at least 5 over the two decades.
    assert errors[0] < 5e-3 and errors[-1] < errors[0] / 5, errors


def test_coupling_force_histories_converge(study):
    ref, runs = study
    scale = _peak_scale(ref)
    errors = []
    for r in runs:
        k = min(r.time.size, ref.time.size) - 1  # common output grid before the last stop
        assert np.array_equal(r.time[:k], ref.time[:k])
        errors.append(np.abs(r.coupling_force[:k] - ref.coupling_force[:k]).max() / scale)
    assert errors == sorted(errors, reverse=True), errors
    # Normalised by the largest peak. The force is a stiff function of the deflections
    # (absolute tolerance 0.1 m × tolerance, slope up to 3e7 N/m), so the error falls slower
    # than the tolerance (observed ×3–×10 per decade): 0.5 % at 1e-5, and a reduction by at
    # least 5 over the two decades.
    assert errors[0] < 5e-3 and errors[-1] < errors[0] / 5, errors
