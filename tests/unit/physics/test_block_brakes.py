"""Tread brakes: Karwatzki block friction, the block force chain, brake positions and the
empty/loaded control of the maximum cylinder pressure (physics.md §1.2, §1.3, §2.1, §2.2)."""

from __future__ import annotations

import math

import pytest
from numpy.testing import assert_allclose

from brakewave.components import BLOCK_MATERIALS, BlockBrake, Distributor
from brakewave.physics.brakes import (
    CONSTANT,
    KARWATZKI,
    brake_gain,
    cylinder_area,
    element_gain,
    friction_brake_force,
    friction_coefficient,
    friction_law,
    max_pressure,
)

KMH = 1 / 3.6


def _mu(material: str, force_kn: float, speed_kmh: float) -> float:
    law = BLOCK_MATERIALS[material]
    return friction_coefficient(
        KARWATZKI, law.k1, law.k2, law.k3, law.k4, law.k5, force_kn * 1e3, speed_kmh * KMH
    )


@pytest.mark.parametrize(
    ("speed", "expected"), [(0.0, 0.26), (20.0, 0.16), (60.0, 0.10), (100.0, 0.087)]
)
def test_cast_iron_matches_the_check_values(speed, expected):
    """physics.md §2.2 check: cast iron, 30 kN per block; printed to two significant digits,
    hence the tolerance of half a unit in the last digit."""
    assert abs(_mu("cast-iron", 30.0, speed) - expected) <= 0.5 * 10 ** math.floor(
        math.log10(expected) - 1
    )


def test_cast_iron_generic_form_equals_the_maszyna_form():
    """The generic (k1 … k5) parameters are an algebraic rewrite of
    μ = 0.6 (1.6F + 100)/(8F + 100) · (V + 100)/(5V + 100), F in kN, V in km/h."""
    for force in (5.0, 30.0, 80.0):
        for speed in (0.0, 35.0, 120.0):
            direct = (
                0.6 * (1.6 * force + 100) / (8 * force + 100) * (speed + 100) / (5 * speed + 100)
            )
            assert_allclose(_mu("cast-iron", force, speed), direct, rtol=1e-12)  # rounding


@pytest.mark.parametrize(("speed", "expected"), [(0.0, 0.32), (100.0, 0.23)])
def test_k_block_matches_the_check_values(speed, expected):
    """physics.md §2.2: K block at 30 kN per block, ≈ 0.32 at standstill, ≈ 0.23 at 100 km/h
    (two digits printed)."""
    assert abs(_mu("K", 30.0, speed) - expected) <= 0.005


def test_friction_rises_as_the_train_slows_and_falls_with_block_force():
    assert _mu("cast-iron", 30.0, 10.0) > _mu("cast-iron", 30.0, 80.0)
    assert _mu("cast-iron", 10.0, 60.0) > _mu("cast-iron", 50.0, 60.0)


def test_wagon_block_force_chain_reproduces_the_en14531_example():
    """RailProfAC EN 14531-1 wagon (physics.md §2.1): total block force 478 kN at 3.8 bar
    (printed to 3 digits: ±0.5 kN); i = 12.6 was chosen for it, so this checks the chain
    N = (p A − F_R − R_reg) · i · n_cf · η and the 0.1295 m² cylinder."""
    brake = BlockBrake()
    assert_allclose(cylinder_area(brake), 0.1295, atol=5e-5)  # printed to 4 digits
    piston = cylinder_area(brake) * 3.8e5 - 1500.0 - 2000.0
    total = piston * brake.rigging_ratio * brake.cylinder_count * brake.rigging_efficiency
    assert abs(total - 478e3) <= 0.5e3
    assert_allclose(element_gain(brake) * piston, total / 16, rtol=1e-12)


def test_block_brake_force_at_the_rail_is_block_force_times_mu():
    brake = BlockBrake(material="K")
    law = friction_law(brake)
    assert law[0] == KARWATZKI
    area = cylinder_area(brake)
    opposing = brake.return_spring_force + brake.slack_adjuster_force
    speed = 50 * KMH
    force = friction_brake_force(
        3.8e5, speed, area, opposing, brake_gain(brake), element_gain(brake), law[0], law[1:]
    )
    total = (area * 3.8e5 - opposing) * brake_gain(brake)
    mu = _mu("K", total / 16 / 1e3, 50.0)
    assert_allclose(force, total * mu, rtol=1e-12)  # rounding only


def test_disc_brake_keeps_a_constant_coefficient():
    from brakewave.components import DiscBrake

    law = friction_law(DiscBrake(pad_friction=0.38))
    assert law[0] == CONSTANT and law[1] == 0.38


def test_custom_material_needs_its_parameters():
    with pytest.raises(ValueError, match="custom"):
        BlockBrake(material="custom")
    custom = BlockBrake(
        material="custom",
        friction={"k1": 0.05, "k2": "100 kN", "k3": "40 kN", "k4": "120 km/h", "k5": "60 km/h"},
    )
    assert_allclose(custom.friction_law.k4, 120 * KMH, rtol=1e-12)


def test_brake_positions_set_the_filling_time():
    """Position P fills in 4 s, G in 24 s (physics.md §1.3); given times win."""
    assert Distributor().filling_time == 4.0
    assert Distributor(brake_position="G").filling_time == 24.0
    assert Distributor(brake_position="G", filling_time="20 s").filling_time == 20.0


def test_two_stage_and_continuous_load_control():
    """physics.md §1.2: 2.2 bar empty below the 48 t change-over, 3.8 bar loaded."""
    two = Distributor(load_control="two-stage")
    assert max_pressure(two, 22e3) == 2.2e5 and max_pressure(two, 90e3) == 3.8e5
    cont = Distributor(load_control="continuous", empty_mass="20 t", loaded_mass="80 t")
    assert_allclose(max_pressure(cont, 50e3), 3.0e5, rtol=1e-12)  # half way: 3.0 bar
    assert max_pressure(cont, 10e3) == 2.2e5 and max_pressure(cont, 99e3) == 3.8e5
    assert max_pressure(Distributor(), 1.0) == 3.8e5
    with pytest.raises(ValueError, match="empty_mass < loaded_mass"):
        Distributor(load_control="continuous")
