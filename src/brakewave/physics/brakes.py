"""Brake cylinder pressure and the friction brake force of one vehicle.

Filling diagram (UIC 540 / EN 15355, seed model "Brake cylinder pressure"): the distributor of
vehicle i starts at ``t_i = t_cmd + s_i / c + t_sens`` (wave arrival plus sensitivity delay);
then ``p_cf,i(t) = p_max · φ(t − t_i)`` where φ is the standard diagram: 0 before the start,
a first phase rising linearly to φ_1 ≈ 0.1 within t_1, then the rise to 1 at the filling time
t_f, then 1. The rise is linear (reaching the maximum at t_f), or
``φ_1 + (1 − φ_1)(1 − e^(−3τ/τ_f))`` with τ the time since the first phase and τ_f = t_f − t_1
(95 % of the rise at t_f, the usual UIC definition of the filling time, physics.md §1.3 [U];
the shape from physics.md §1.4), or an explicit table. Every diagram is handed to the kernel as a
table of breakpoints, interpolated linearly.

Friction brake force (seed eq. 2; EN 14531-1 force chain, physics.md §2.1):

    N   = max(0, π d_cf²/4 · p_cf − F_R − R_reg) · i · n_cf · η      normal force on all
                                                                      pads or blocks
    F_f = N · (2 r / D) · μ(v, N / n_elements)

with 2r/D = 2 r_m / D_o for a disc brake (seed eq. 2: C_d = i · n_cf · 2 r_m / D_o · η) and 1
for a tread brake (r = D/2). The friction law μ is constant (disc pads, UIC 541-3), a table
against speed (disc pads with ``pad_friction_curve``) or of the Karwatzki form
``k1 (F + k2)/(F + k3) · (v + k4)/(v + k5)`` in the force F on one element and the speed v
(brake blocks, physics.md §2.2). The brake force is effective only once the cylinder force
exceeds the return spring and the slack regulator, which is why the first phase alone gives
(almost) no retarding force. Both springs come off the piston force as in seed eq. (2); the
EN 14531-1 chain of physics.md §2.1 adds the rigging spring F_s,rig after the rigging and has a
cylinder efficiency η_C, which the tread-brake defaults fold into i (``BlockBrake``).

With position R's high-power stage, p_cf is ``high_power_factor`` · p_max · φ while the
vehicle runs faster than ``high_power_speed`` (:mod:`brakewave.physics.motion`).
"""

from __future__ import annotations

import math

import numpy as np

from brakewave.components import BlockBrake, DiscBrake, Distributor
from brakewave.components.brake import MAX_CURVE_POINTS
from brakewave.numerics.compile import kernel

__all__ = [
    "CONSTANT",
    "CURVE",
    "KARWATZKI",
    "brake_gain",
    "brake_onset_times",
    "curve_columns",
    "curve_value",
    "cylinder_area",
    "disc_brake_force",
    "element_gain",
    "filling_table",
    "friction_brake_force",
    "friction_coefficient",
    "friction_law",
    "max_pressure",
    "normal_gain",
    "pressure_fraction",
    "rail_window",
    "track_brake_force",
]

_EXPONENTIAL_POINTS = 24


def filling_table(distributor: Distributor) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints of the filling diagram: time since the distributor's start [s] and
    pressure / max_pressure [-]. Constant after the last point."""
    if distributor.table is not None:
        return (
            np.asarray(distributor.table.time, float),
            np.asarray(distributor.table.pressure_fraction, float),
        )
    t1 = distributor.first_phase_time
    tf = distributor.filling_time
    f1 = distributor.first_phase_fraction
    if distributor.shape == "linear":
        return np.array([0.0, t1, tf]), np.array([0.0, f1, 1.0])
    # τ here in units of τ_f = t_f − t_1: 1 − e^(−3τ) reaches 95 % at τ = 1 (t = filling_time)
    # and 99.99 % at τ = 3, where the table ends at the maximum.
    tau = 3.0 * np.linspace(0.0, 1.0, _EXPONENTIAL_POINTS) ** 2
    rise = 1.0 - np.exp(-3.0 * tau)
    rise[-1] = 1.0
    times = np.concatenate(([0.0], t1 + tau * (tf - t1)))
    fractions = np.concatenate(([0.0], f1 + (1.0 - f1) * rise))
    return times, fractions


@kernel
def pressure_fraction(tau, times, fractions, i, count):
    """Filling diagram φ(τ) [-] of vehicle ``i`` at time ``tau`` [s] since its distributor
    started, linear between the first ``count`` breakpoints ``times[i]``/``fractions[i]``."""
    if tau <= 0.0:
        return 0.0
    if tau >= times[i, count - 1]:
        return fractions[i, count - 1]
    k = 1
    while times[i, k] < tau:
        k += 1
    w = (tau - times[i, k - 1]) / (times[i, k] - times[i, k - 1])
    return fractions[i, k - 1] + w * (fractions[i, k] - fractions[i, k - 1])


CONSTANT, KARWATZKI, CURVE = 0, 1, 2
"""Friction laws of the kernel (``friction_law`` below); CURVE: μ against speed from a table
stored in the vehicle's parameter row (:func:`curve_value`)."""


def cylinder_area(brake: DiscBrake | BlockBrake) -> float:
    """Piston area π d_cf² / 4 [m²]."""
    return math.pi * brake.cylinder_diameter**2 / 4.0


def normal_gain(brake: DiscBrake | BlockBrake) -> float:
    """Normal force on all friction elements per newton of net piston force, i · n_cf · η."""
    return brake.rigging_ratio * brake.cylinder_count * brake.rigging_efficiency


def _elements(brake: DiscBrake | BlockBrake) -> int:
    """Number of friction elements sharing the normal force (blocks; pads count as one)."""
    return brake.block_count if brake.kind == "block" else 1


def brake_gain(brake: DiscBrake | BlockBrake) -> float:
    """Retarding force per unit friction coefficient and newton of net piston force [-]:
    C_d = i · n_cf · 2 r_m / D_o · η of seed eq. (2) for a disc brake, i · n_cf · η for a
    tread brake (evaluated in the order of seed eq. 2)."""
    if brake.kind == "disc":
        return (
            brake.rigging_ratio
            * brake.cylinder_count
            * 2.0
            * brake.mean_friction_radius
            / brake.wheel_diameter
            * brake.rigging_efficiency
        )
    return normal_gain(brake)


def element_gain(brake: DiscBrake | BlockBrake) -> float:
    """Normal force on one friction element per newton of net piston force [-]."""
    return normal_gain(brake) / _elements(brake)


def friction_law(brake: DiscBrake | BlockBrake) -> tuple[int, float, float, float, float, float]:
    """The kernel's friction law: (law, k1, k2 [N], k3 [N], k4 [m/s], k5 [m/s]); for a
    constant coefficient (law ``CONSTANT``) only k1 = μ is used."""
    if brake.kind == "disc":
        law = CONSTANT if brake.pad_friction_curve is None else CURVE
        return law, brake.pad_friction, 0.0, 1.0, 0.0, 1.0
    law = brake.friction_law
    return KARWATZKI, law.k1, law.k2, law.k3, law.k4, law.k5


@kernel
def friction_coefficient(law, k1, k2, k3, k4, k5, element_force, speed):
    """Friction coefficient μ [-] of a friction element pressed with ``element_force`` [N] at
    ``speed`` [m/s] ≥ 0: k1, or k1·(F + k2)/(F + k3)·(v + k4)/(v + k5) (Karwatzki)."""
    if law == CONSTANT:
        return k1
    return k1 * (element_force + k2) / (element_force + k3) * (speed + k4) / (speed + k5)


@kernel
def curve_value(row, i, count_column, first_column, width, x):
    """Value at ``x`` of a table stored in ``row[i]``: ``row[i, count_column]`` points, the
    abscissae (increasing) from ``first_column`` and the values ``width`` columns further;
    linear between points, constant beyond.

    The interval is found by counting the points below ``x`` over all ``width`` slots, a
    constant, rather than in a loop of varying length: LLVM unrolls it, and the vehicle pass
    that inlines this stays free of inner loops (as :func:`~brakewave.physics.adhesion.
    section_factor`; a few per cent of the founding case on an AMD EPYC host, where it is
    never called)."""
    count = int(row[i, count_column])
    if x <= row[i, first_column]:
        return row[i, first_column + width]
    last = first_column + count - 1
    if x >= row[i, last]:
        return row[i, last + width]
    k = first_column + 1
    for m in range(1, width - 1):  # a fixed count, no loop of varying length
        if m < count - 1 and row[i, first_column + m] < x:
            k += 1
    w = (x - row[i, k - 1]) / (row[i, k] - row[i, k - 1])
    return row[i, k - 1 + width] + w * (row[i, k + width] - row[i, k - 1 + width])


def curve_columns(curve) -> np.ndarray:
    """A FrictionCurve as the row entries of :func:`curve_value`: speeds then values, each
    padded to ``MAX_CURVE_POINTS``."""
    return table_columns(curve.speed, curve.friction)


def table_columns(speeds, values) -> np.ndarray:
    """A table of values against speed as the row entries of :func:`curve_value`."""
    out = np.zeros(2 * MAX_CURVE_POINTS)
    count = len(speeds)
    out[:count] = speeds
    out[MAX_CURVE_POINTS : MAX_CURVE_POINTS + count] = values
    return out


@kernel(inline="always")
def rail_window(t, row, i, starts_column, ends_column):
    """The interval [start, end) of vehicle i's rail brake that contains ``t`` (one per
    emergency application, from ``starts_column`` and ``ends_column``), or (inf, inf) if none
    does. All the slots between the two columns are
    searched, a constant number (the unused ones hold [0, 0), which contains no time), so
    that LLVM unrolls the loop (as :func:`curve_value`)."""
    for k in range(ends_column - starts_column):  # every slot (unused ones: [0, 0), empty)
        if row[i, starts_column + k] <= t < row[i, ends_column + k]:
            return row[i, starts_column + k], row[i, ends_column + k]
    return np.inf, np.inf


@kernel
def track_brake_force(t, speed, start, end, force, release_speed, mu, rise):
    """Retarding force of a magnetic track brake [N]: ``force`` = n_magnets · F_attraction
    times the shoe friction ``mu`` from ``start`` [s] until ``end`` [s] (the release of the
    brake; ∞ if none), while ``speed`` ≥ ``release_speed`` (physics.md §2.3; independent of
    wheel–rail adhesion). Over the first ``rise`` [s] after ``start`` (0: none) the force
    rises linearly from 0::

        F = force · mu · min(1, (t − start) / rise)

    An eddy-current brake is the same law with ``force`` = 1 and ``mu`` its force curve."""
    if force <= 0.0 or t < start or t >= end or speed < release_speed:
        return 0.0
    if rise > 0.0 and t - start < rise:
        return force * mu * ((t - start) / rise)
    return force * mu


@kernel
def friction_brake_force(pressure, speed, area, opposing_force, gain, elem_gain, law, k):
    """Retarding force F_f [N] of one vehicle's friction brake (module docstring).

    Parameters
    ----------
    pressure : float
        Brake cylinder pressure p_cf (relative) [Pa].
    speed : float
        Speed of the vehicle, |v| [m/s].
    area : float
        Piston area π d_cf²/4 [m²].
    opposing_force : float
        Return spring plus slack regulator, F_R + R_reg [N].
    gain : float
        :func:`brake_gain` [-].
    elem_gain : float
        :func:`element_gain` [-].
    law : int
        ``CONSTANT`` or ``KARWATZKI``.
    k : tuple of float
        (k1, k2, k3, k4, k5) of :func:`friction_law`.
    """
    piston = area * pressure - opposing_force
    if piston <= 0.0:
        return 0.0
    mu = friction_coefficient(law, k[0], k[1], k[2], k[3], k[4], piston * elem_gain, speed)
    return piston * gain * mu


@kernel(inline="always")
def disc_brake_force(pressure, area, opposing_force, gain, friction):
    """Retarding force F_f [N] of one vehicle's disc brakes with constant pad friction, seed
    eq. (2): ``max(0, A p − F_R − R_reg) · C_d · μ_g`` (``gain`` = C_d). Inlined by numba (it
    takes scalars only, so there are no references to count): called, LLVM did not inline it
    into the right-hand side's SIMD pass of the disc brakes, and the pass was not vectorised."""
    piston = area * pressure - opposing_force
    if piston <= 0.0:
        return 0.0
    return piston * gain * friction


def max_pressure(distributor: Distributor, mass: float) -> float:
    """Maximum cylinder pressure [Pa] of a vehicle of total ``mass`` [kg] under the
    distributor's load control (physics.md §1.2)."""
    d = distributor
    if d.load_control == "two-stage":
        return d.max_pressure_empty if mass < d.changeover_mass else d.max_pressure
    if d.load_control == "continuous":
        w = min(1.0, max(0.0, (mass - d.empty_mass) / (d.loaded_mass - d.empty_mass)))
        return d.max_pressure_empty + w * (d.max_pressure - d.max_pressure_empty)
    return d.max_pressure


def brake_onset_times(veh, fill_t, fill_f, fill_n) -> np.ndarray:
    """Time at which each vehicle's brake force becomes positive [s] (NaN if never): when the
    cylinder force ``A·p`` first exceeds the return spring and slack regulator, on the
    vehicle's filling diagram. Arguments are the assembled arrays (:mod:`brakewave.assembly`).
    """
    from brakewave.physics import motion as pm

    out = np.full(veh.shape[0], np.nan)
    for i, row in enumerate(veh):
        if row[pm.V_AREA] <= 0.0 or row[pm.V_GAIN] <= 0.0 or row[pm.V_FRICTION] <= 0.0:
            continue
        threshold = row[pm.V_OPPOSING] / (row[pm.V_AREA] * row[pm.V_PMAX])
        times, fractions = fill_t[i, : fill_n[i]], fill_f[i, : fill_n[i]]
        above = np.nonzero(fractions > threshold)[0]
        if above.size == 0:
            continue
        k = above[0]
        if k == 0:
            out[i] = row[pm.V_START]
            continue
        w = (threshold - fractions[k - 1]) / (fractions[k] - fractions[k - 1])
        out[i] = row[pm.V_START] + times[k - 1] + w * (times[k] - times[k - 1])
    return out
