"""Worked examples of physics.md §3.5 (computed there from EN 14531-1, EN 16834 and the ETCS
conversion model as implemented by RailProfAC/RailwayBrakeCalculation and cesarBLG/ETCS).

Each tolerance is half a unit of the last digit printed in the source table, unless a comment
says otherwise.
"""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from brakewave.standards import (
    BrakeUnit,
    ConstantFriction,
    FrictionBrake,
    TimeStepUnit,
    brake_unit_force,
    braked_weight_percentage,
    etcs_stopping_distance,
    lambda_stopping_distance,
    mean_value_stopping,
    time_step_stopping,
)

KMH = 1 / 3.6

# --- A: λ → s, EN 16834 curves and the ETCS conversion model (L = 400 m, t_e = 5.02 s) -------
EXAMPLE_A = [  # λ [%], V0 [km/h], s by C/(λ + D) [m], s by the ETCS conversion model [m]
    (100, 160, 1584, 1601),
    (125, 160, 1294, 1297),
    (150, 140, 811, 825),
    (150, 160, 1093, 1095),
    (150, 200, 1780, 1785),
    (180, 160, 922, 927),
    (150, 100, 386, 461),
]


@pytest.mark.parametrize(("lam", "v0", "s_curve", "s_etcs"), EXAMPLE_A)
def test_example_a(lam: float, v0: float, s_curve: float, s_etcs: float) -> None:
    # Printed to 1 m. The curve column is not rounded consistently (C/(λ+D) = 1583.46 m is
    # printed 1584, 1093.53 m is printed 1093), so it gets ±1 m; the ETCS column ±0.5 m.
    assert_allclose(lambda_stopping_distance(lam, v0 * KMH), s_curve, atol=1.0)
    assert_allclose(etcs_stopping_distance(lam, v0 * KMH, 400.0), s_etcs, atol=0.5)


# --- B: EN 14531-1 simplified annex example, 2-car MU with 4 tread- and 4 disc-braked axles --
def _xmu_units() -> list[BrakeUnit]:
    tread = brake_unit_force(
        3.8e5,
        346e-4,
        0.28,
        0.5,
        1.00,
        cylinder_efficiency=0.95,
        cylinder_spring_force=-300.0,
        rigging_ratio=5.0,
        rigging_efficiency=0.95,
        rigging_spring_force=-500.0,
    )
    disc = brake_unit_force(
        3.0e5,
        324e-4,
        0.35,
        0.27,
        0.89,
        cylinder_efficiency=0.98,
        cylinder_spring_force=-500.0,
        rigging_ratio=5.0,
        rigging_efficiency=0.95,
    )
    tb = BrakeUnit(tread, 0.6, 3.0, 15_000.0, 1_500.0, name="1TB")
    db = BrakeUnit(disc, 0.3, 2.0, 14_500.0, 700.0, name="1DB")
    return [tb, tb, db, db, db, db, tb, tb]


XMU_RESISTANCE = (3000.0, 110.0, 7.0)  # Davis A [N], B [N·s/m], C [N·s²/m²]


def test_example_b_force_chain() -> None:
    units = _xmu_units()
    # F_B = 16.1 kN per tread axle, 9.1 kN per disc axle, ΣF_B = 100.7 kN, m_dyn = 126.8 t
    assert_allclose(units[0].brake_force, 16.1e3, atol=50.0)
    assert_allclose(units[2].brake_force, 9.1e3, atol=50.0)
    r = mean_value_stopping(units, 45.0, resistance=XMU_RESISTANCE)
    assert_allclose(r.total_brake_force, 100.7e3, atol=50.0)
    assert_allclose(r.dynamic_mass, 126.8e3, atol=50.0)
    assert_allclose(r.required_adhesion, 0.10, atol=0.005)


@pytest.mark.parametrize(
    ("v0", "t_e", "a_e", "s"),
    [
        (45.0, 1.60, 0.900, 1197.0),
        (160 * KMH, 1.60, 0.898, 1171.0),
        (120 * KMH, 1.66, 0.868, 695.0),
    ],
)
def test_example_b_stopping(v0: float, t_e: float, a_e: float, s: float) -> None:
    r = mean_value_stopping(_xmu_units(), v0, resistance=XMU_RESISTANCE)
    assert_allclose(r.equivalent_response_time, t_e, atol=0.005)
    assert_allclose(r.equivalent_deceleration, a_e, atol=0.0005)
    assert_allclose(r.stopping_distance, s, atol=0.5)


def test_example_b_time_step_method() -> None:
    # EN 14531-2 on the same train (constant μ, R(v) at the current speed) against the
    # mean-value 1197 m: they differ by the ramp residual a·t_ae²/24 (< 0.4 m) and the mean
    # resistance approximation; 0.5 % is the bridge's agreement criterion
    ts_units = [
        TimeStepUnit(
            FrictionBrake(u.brake_force, 1, ConstantFriction(1.0)),
            u.delay_time,
            u.build_up_time,
            u.static_mass,
            u.rotating_mass,
        )
        for u in _xmu_units()
    ]
    ts = time_step_stopping(ts_units, 45.0, resistance=XMU_RESISTANCE)
    assert_allclose(ts.stopping_distance, 1197.0, rtol=0.005)


# --- C: single 90 t wagon, P, a ≈ 0.63 m/s², t_e = 2.2 s (t_a 0.2 s, t_ab 4 s) ---------------
@pytest.mark.parametrize(("v0_kmh", "s"), [(80, 441.0), (100, 672.0), (120, 952.0)])
def test_example_c_wagon(v0_kmh: float, s: float) -> None:
    # a is printed to 2 significant figures (±0.005 m/s², ±0.8 % of the braking distance),
    # so the distances get rtol 1 %
    m_dyn = 90e3 + 3.6e3
    wagon = BrakeUnit(0.63 * m_dyn, 0.2, 4.0, 90e3, 3.6e3, axles=4, name="wagon")
    r = mean_value_stopping([wagon], v0_kmh * KMH)
    assert_allclose(r.equivalent_response_time, 2.2, rtol=1e-12)
    assert_allclose(r.stopping_distance, s, rtol=0.01)


@pytest.mark.parametrize(("v0_kmh", "s"), [(100, 672.0), (120, 952.0)])
def test_example_c_braked_weight(v0_kmh: float, s: float) -> None:
    # λ ≈ 69 % by the single-vehicle curves (printed to 1 %)
    lam = braked_weight_percentage(s, v0_kmh * KMH, "single-vehicle")
    assert_allclose(lam.value, 69.0, atol=0.5)
