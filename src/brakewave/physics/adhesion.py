"""Available wheel–rail adhesion and the wheel-slide protection (WSP) law.

Adhesion of vehicle i at time t and track position x (physics.md §2.4)::

    μ_i(t, x) = μ_mean · f(x) · (1 + ε_i(t)),    A_i = μ_i · m_i · g

with f the factor of a degraded stretch (1 elsewhere) and ε_i a seeded Ornstein–Uhlenbeck
fluctuation (relative standard deviation σ), sampled exactly on a grid of a quarter of its
correlation scale and interpolated linearly: either in time (correlation time τ_c, one
independent stream per vehicle, ε_i(t)) or along the track (correlation distance L_c, one field
for the whole train, ε(x_i) at each vehicle's place, so every vehicle meets the same rail).

Wheel-slide protection: the WSP's force limit L_i follows the usable adhesion with the lag of
its control cycle,

    dL_i/dt = (η · A_i − L_i) / τ_WSP,

and the friction brake delivers F_i = min(D_i, L_i, A_i) of the demanded D_i: the full demand
while the adhesion suffices, η·A_i after the WSP has adapted, and briefly no more than A_i
itself (a slide) while it is still adapting to a drop of adhesion. Not a perfect instantaneous
clamp: the brake force of every vehicle fluctuates with its adhesion, as the founding paper
describes. (modelling advice of physics.md §2.4: saturation at about 0.85 μ·N.)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from brakewave.numerics.compile import FASTMATH

__all__ = ["available_adhesion", "fluctuation_table", "section_factor"]

SAMPLES_PER_CORRELATION_TIME = 4


TRACK_STREAM = 1_000_003
"""Second seed word of the track field's stream (vehicle streams use 0 … n − 1)."""


def fluctuation_table(
    n: int, seed: int, scatter: float, correlation: float, extent: float, along_track=False
) -> tuple[float, np.ndarray]:
    """Grid step and the factors 1 + ε on the grid 0, step, 2·step … ≥ ``extent`` (shape
    (n, K)); ``correlation`` is the correlation time [s] or distance [m], the step a quarter
    of it (exact OU discretisation). In time, one independent stream per vehicle from
    ``numpy.random.default_rng([seed, i])``; ``along_track``, one field from
    ``default_rng([seed, TRACK_STREAM])`` in every row."""
    step = correlation / SAMPLES_PER_CORRELATION_TIME
    count = int(np.ceil(extent / step)) + 2
    decay = np.exp(-step / correlation)
    kick = scatter * np.sqrt(1.0 - decay**2)
    table = np.empty((n, count))
    for i in range(1 if along_track else n):
        rng = np.random.default_rng([seed, TRACK_STREAM if along_track else i])
        noise = rng.standard_normal(count)
        x = scatter * noise[0]
        for k in range(count):
            if k:
                x = decay * x + kick * noise[k]
            table[i, k] = x
    if along_track:
        table[1:] = table[0]
    return step, np.maximum(1.0 + table, 0.05)


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def section_factor(position, row, i, count_column, first_column, width):
    """Product of the factors of the track sections containing ``position`` [m]; the sections
    are stored as ``width`` starts, ``width`` ends and ``width`` factors from ``first_column``."""
    factor = 1.0
    for k in range(int(row[i, count_column])):
        start = row[i, first_column + k]
        end = row[i, first_column + width + k]
        if start <= position < end:
            factor *= row[i, first_column + 2 * width + k]
    return factor


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def available_adhesion(t, dt, table, i, mean):
    """μ_mean · (1 + ε_i(t)) [-], linear between the samples of ``table[i]`` (step ``dt``);
    ``t`` is the time, or the track position from the table's origin for a field along the
    track."""
    s = t / dt
    if s <= 0.0:
        return mean * table[i, 0]
    k = int(s)
    last = table.shape[1] - 1
    if k >= last:
        return mean * table[i, last]
    w = s - k
    return mean * (table[i, k] + w * (table[i, k + 1] - table[i, k]))
