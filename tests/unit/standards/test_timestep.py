"""EN 14531-2 time-step method (brakewave.standards.timestep): friction laws, ED brake,
blending, and the integration against the mean-value method."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from brakewave.errors import IntegrationError
from brakewave.standards.en14531 import BrakeUnit, mean_value_stopping
from brakewave.standards.timestep import (
    CAST_IRON,
    FRICTION_LAWS,
    K_BLOCK,
    BlendedBrake,
    ConstantFriction,
    ElectrodynamicBrake,
    FrictionBrake,
    TimeStepUnit,
    build_up_fraction,
    time_step_stopping,
)

KMH = 1 / 3.6


@pytest.mark.parametrize(
    ("speed_kmh", "expected"), [(0.0, 0.26), (20.0, 0.16), (60.0, 0.10), (100.0, 0.087)]
)
def test_cast_iron_check_values(speed_kmh: float, expected: float) -> None:
    # physics.md §2.2 check at 30 kN per block, printed to 2 significant figures: ±half a unit
    # of the last printed digit
    half_digit = 0.0005 if expected < 0.1 else 0.005
    assert_allclose(CAST_IRON(speed_kmh * KMH, 30e3), expected, atol=half_digit)


def test_cast_iron_generic_form_is_the_karwatzki_formula() -> None:
    # 0.6·(1.6F + 100)/(8F + 100)·(V + 100)/(5V + 100), F in kN, V in km/h (algebraic rewrite)
    for f_kn in (5.0, 30.0, 80.0):
        for v_kmh in (0.0, 37.0, 120.0):
            original = (
                0.6 * (1.6 * f_kn + 100) / (8 * f_kn + 100) * (v_kmh + 100) / (5 * v_kmh + 100)
            )
            assert_allclose(CAST_IRON(v_kmh * KMH, f_kn * 1e3), original, rtol=1e-13)


def test_k_block_check_values() -> None:
    # physics.md §2.2: μ ≈ 0.32 at standstill and ≈ 0.23 at 100 km/h for 30 kN per block
    # (2 significant figures printed)
    assert_allclose(K_BLOCK(0.0, 30e3), 0.32, atol=0.005)
    assert_allclose(K_BLOCK(100 * KMH, 30e3), 0.23, atol=0.005)
    assert FRICTION_LAWS["k-block"] is K_BLOCK


def test_electrodynamic_hyperbola() -> None:
    ed = ElectrodynamicBrake(max_force=100e3, change_over_speed=20.0, fade_out_speed=2.0)
    assert ed.force(10.0, 1.0) == 100e3
    assert_allclose(ed.force(40.0, 1.0), 50e3, rtol=1e-15)  # constant power above v2
    assert_allclose(ed.force(40.0, 1.0) * 40.0, ed.force(80.0, 1.0) * 80.0, rtol=1e-15)
    assert ed.force(1.0, 1.0) == 0.0
    assert ed.force(10.0, 0.5) == 50e3


def test_blending_meets_the_demand() -> None:
    ed = ElectrodynamicBrake(max_force=60e3, change_over_speed=20.0)
    friction = FrictionBrake(element_force=25e3, count=4, friction=ConstantFriction(0.5))
    blended = BlendedBrake(demand=80e3, electrodynamic=ed, friction=friction)
    assert blended.split(10.0, 1.0) == (60e3, 20e3)  # ED first, friction tops up
    assert_allclose(blended.split(60.0, 1.0), (20e3, 50e3))  # friction capacity 50 kN
    assert blended.force(10.0, 0.5) == 40e3


def test_build_up_fraction() -> None:
    assert build_up_fraction(0.5, 1.0, 2.0) == 0.0
    assert build_up_fraction(2.0, 1.0, 2.0) == 0.5
    assert build_up_fraction(5.0, 1.0, 2.0) == 1.0
    assert build_up_fraction(1.0 + 1e-9, 1.0, 0.0) == 1.0


def _disc_unit(t_a: float = 0.3, t_ae: float = 2.0) -> TimeStepUnit:
    brake = FrictionBrake(
        element_force=10e3, count=8, friction=ConstantFriction(0.35), radius_ratio=0.6
    )
    return TimeStepUnit(brake, t_a, t_ae, static_mass=30e3, rotating_mass=1.5e3)


def test_agrees_with_mean_value_for_a_linear_rise() -> None:
    # Constant force, linear rise: the mean-value method is exact in speed and long by a·τ²/24
    # in distance (τ = t_ae). Heun's rule is exact for a force linear in time between grid
    # points; the ramp ends off the grid, so allow 1 mm.
    unit = _disc_unit(0.305, 2.0)
    force = 8 * 10e3 * 0.35 * 0.6
    ts = time_step_stopping([unit], 50.0)
    mv = mean_value_stopping([BrakeUnit(force, 0.305, 2.0, 30e3, 1.5e3)], 50.0)
    a = force / 31.5e3
    assert_allclose(ts.stopping_distance, mv.stopping_distance - a * 2.0**2 / 24, atol=1e-3)
    assert_allclose(ts.unit_brake_energy[0], 0.5 * 31.5e3 * 50.0**2, rtol=1e-6)


def test_converged_at_the_standard_time_step() -> None:
    # K blocks and an ED brake (speed-dependent): halving Δt from 0.01 s changes s by < 5 mm
    # (second order in general; the ED fade-out at 1 m/s is a jump in force, first order there)
    blocks = FrictionBrake(element_force=30e3, count=16, friction=K_BLOCK)
    ed = ElectrodynamicBrake(max_force=80e3, change_over_speed=60 * KMH, fade_out_speed=1.0)
    units = [
        TimeStepUnit(blocks, 0.6, 3.0, 60e3, 3e3),
        TimeStepUnit(ed, 0.3, 1.0, 60e3, 6e3),
    ]
    coarse = time_step_stopping(units, 120 * KMH, resistance=(3e3, 100.0, 6.0))
    fine = time_step_stopping(units, 120 * KMH, resistance=(3e3, 100.0, 6.0), time_step=0.005)
    assert abs(coarse.stopping_distance - fine.stopping_distance) < 5e-3
    assert coarse.speed[-1] == 0.0
    assert coarse.to_dict(series=True)["distance"][-1] == coarse.stopping_distance


def test_final_speed_and_failure() -> None:
    partial = time_step_stopping([_disc_unit()], 40.0, 20.0)
    assert partial.speed[-1] == 20.0
    assert partial.stopping_distance < time_step_stopping([_disc_unit()], 40.0).stopping_distance
    no_brake = TimeStepUnit(FrictionBrake(0.0, 1, ConstantFriction(0.3)), 0.0, 1.0, 1e3)
    with pytest.raises(IntegrationError, match="not stopped"):
        time_step_stopping([no_brake], 10.0, max_time=1.0)


def test_blended_energy_split() -> None:
    # the blended unit stops like the friction brake alone (the demand is met) and books the
    # ED part of the brake energy separately
    friction = FrictionBrake(element_force=20e3, count=4, friction=ConstantFriction(0.4))
    ed = ElectrodynamicBrake(max_force=32e3, change_over_speed=15.0, fade_out_speed=1.0)
    alone = time_step_stopping([TimeStepUnit(friction, 0.2, 1.0, 25e3)], 40.0)
    blended = BlendedBrake(demand=32e3, electrodynamic=ed, friction=friction)
    mixed = time_step_stopping([TimeStepUnit(blended, 0.2, 1.0, 25e3)], 40.0)
    assert_allclose(mixed.stopping_distance, alone.stopping_distance, rtol=1e-12)
    assert 0.0 < mixed.unit_electrodynamic_energy[0] < mixed.unit_brake_energy[0]
    assert alone.unit_electrodynamic_energy[0] == 0.0
