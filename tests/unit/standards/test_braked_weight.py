"""λ–s curves (EN 16834) and the ETCS conversion model (brakewave.standards.braked_weight)."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from brakewave.standards.braked_weight import (
    LAMBDA_CURVES,
    braked_weight_percentage,
    etcs_brake_build_up_time,
    etcs_deceleration_bands,
    lambda_stopping_distance,
    reference_speeds,
)

KMH = 1 / 3.6


@pytest.mark.parametrize("curve", sorted(LAMBDA_CURVES))
def test_round_trip_at_every_reference_speed(curve: str) -> None:
    for v0 in reference_speeds(curve):
        s = lambda_stopping_distance(137.0, v0, curve)
        assert_allclose(braked_weight_percentage(s, v0, curve).value, 137.0, rtol=1e-13)


def test_not_defined_off_the_table() -> None:
    lam = braked_weight_percentage(1800.0, 250 * KMH)
    assert lam.value is None
    assert "250 km/h" in lam.reason and "100, 120" in lam.reason
    assert braked_weight_percentage(900.0, 180 * KMH, "single-vehicle").value is None
    with pytest.raises(ValueError, match="not a reference speed"):
        lambda_stopping_distance(100.0, 130 * KMH)
    with pytest.raises(ValueError, match="unknown λ curve"):
        braked_weight_percentage(900.0, 100 * KMH, "freight")


def test_etcs_bands_for_150_percent() -> None:
    # physics.md §3.5 A: 1.201 m/s² below 143.9 km/h, 0.956 to 150, 0.891 to 180, 0.863 above
    # (printed to 3 decimals and 0.1 km/h: ± half the last digit)
    bands = etcs_deceleration_bands(150.0)
    assert_allclose([b[2] for b in bands], [1.201, 0.956, 0.891, 0.863], atol=5e-4)
    assert_allclose(bands[0][1] / KMH, 143.9, atol=0.05)
    assert_allclose([b[0] / KMH for b in bands[2:]], [150.0, 180.0], rtol=1e-12)


def test_etcs_low_speed_band_starts_at_v_lim() -> None:
    # λ = 40 %: V_lim = 16.85·40^0.428 ≈ 81 km/h < 100 km/h, so band n1 runs from V_lim to 100
    bands = etcs_deceleration_bands(40.0)
    assert_allclose(bands[1][0] / KMH, 16.85 * 40.0**0.428, rtol=1e-12)
    assert_allclose(bands[1][1] / KMH, 100.0, rtol=1e-12)


def test_etcs_build_up_time() -> None:
    # physics.md §1.7: 2.30 + 0.17·4² = 5.02 s at L = max(400 m, L)
    assert_allclose(etcs_brake_build_up_time(100.0), 5.02, rtol=1e-12)
    assert_allclose(etcs_brake_build_up_time(600.0), 2.30 + 0.17 * 36, rtol=1e-12)
