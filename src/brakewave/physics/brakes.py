"""Brake cylinder pressure and the friction brake force of one vehicle.

Filling diagram (UIC 540 / EN 15355, seed model "Brake cylinder pressure"): the distributor of
vehicle i starts at ``t_i = t_cmd + s_i / c + t_sens`` (wave arrival plus sensitivity delay);
then ``p_cf,i(t) = p_max · φ(t − t_i)`` where φ is the standard diagram: 0 before the start,
a first phase rising linearly to φ_1 ≈ 0.1 within t_1, then the rise to 1 at the filling time
t_f, then 1. The rise is linear (reaching the maximum at t_f), or
``φ_1 + (1 − φ_1)(1 − e^(−3τ/τ_f))`` with τ the time since the first phase and τ_f = t_f − t_1
(95 % of the rise at t_f, the UIC definition of the filling time, physics.md §1.3–1.4), or an
explicit table. Every diagram is handed to the kernel as a
table of breakpoints, interpolated linearly.

Disc brake force, seed eq. (2):

    F_f = max(0, π d_cf²/4 · p_cf − F_R − R_reg) · C_d · μ_g,
    C_d = i · n_cf · 2 r_m / D_o · η

The brake force is effective only once the cylinder force exceeds the return spring and the
slack regulator, which is why the first phase alone gives (almost) no retarding force.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from brakewave.components import DiscBrake, Distributor

__all__ = [
    "brake_gain",
    "brake_onset_times",
    "cylinder_area",
    "disc_brake_force",
    "filling_table",
    "pressure_fraction",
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
    # 1 − e^(−3τ) reaches 95 % at τ = 1 (t = filling_time) and 99.99 % at τ = 3, where the
    # table ends at the maximum.
    tau = 3.0 * np.linspace(0.0, 1.0, _EXPONENTIAL_POINTS) ** 2
    rise = 1.0 - np.exp(-3.0 * tau)
    rise[-1] = 1.0
    times = np.concatenate(([0.0], t1 + tau * (tf - t1)))
    fractions = np.concatenate(([0.0], f1 + (1.0 - f1) * rise))
    return times, fractions


@njit(cache=True, inline="always", error_model="numpy")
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


def cylinder_area(brake: DiscBrake) -> float:
    """Piston area π d_cf² / 4 [m²]."""
    return math.pi * brake.cylinder_diameter**2 / 4.0


def brake_gain(brake: DiscBrake) -> float:
    """Rigging and disc factor C_d = i · n_cf · 2 r_m / D_o · η [-] of seed eq. (2)."""
    return (
        brake.rigging_ratio
        * brake.cylinder_count
        * 2.0
        * brake.mean_friction_radius
        / brake.wheel_diameter
        * brake.rigging_efficiency
    )


@njit(cache=True, inline="always", error_model="numpy")
def disc_brake_force(pressure, area, opposing_force, gain, friction):
    """Retarding force F_f [N] of one vehicle's disc brakes, seed eq. (2).

    Parameters
    ----------
    pressure : float
        Brake cylinder pressure p_cf (relative) [Pa].
    area : float
        Piston area π d_cf²/4 [m²].
    opposing_force : float
        Return spring plus slack regulator, F_R + R_reg [N].
    gain : float
        C_d = i · n_cf · 2 r_m / D_o · η [-].
    friction : float
        Pad friction coefficient μ_g [-].
    """
    piston = area * pressure - opposing_force
    if piston <= 0.0:
        return 0.0
    return piston * gain * friction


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
