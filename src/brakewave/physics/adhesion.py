"""Available wheel–rail adhesion and the wheel-slide protection (WSP) law.

Adhesion of vehicle i at time t and track position x (physics.md §2.4)::

    μ_i(t, x) = μ_mean · f(x) · (1 + ε_i(t)),    A_i = μ_i · m_i · g

with f the factor of a degraded stretch (1 elsewhere) and ε_i a seeded Ornstein–Uhlenbeck
fluctuation (relative standard deviation σ), sampled exactly on a grid of a quarter of its
correlation scale and interpolated linearly: either in time (correlation time τ_c, one
independent stream per vehicle, ε_i(t)) or along the track (correlation distance L_c, one field
for the whole train, ε(x_i) at each vehicle's place, so every vehicle meets the same rail).

Wheel-slide protection (``[wsp]``, :class:`brakewave.components.WheelSlideProtection`), of
demand D_i (the friction brake's force without it) and available adhesion force A_i:

``control = "cycle"`` (default). When the brake asks more of the wheels than the adhesion
gives, the wheelset slides; the WSP detects it, dumps brake force, and once the wheels have
recovered reapplies it until they slide again. Its state is the force it has taken off, δ_i,
and its valves' mode s_i (−1 reapplying or idle, +1 dumping)::

    P_i = max(0, D_i − δ_i)                       force the cylinders ask of the wheels
    F_i = min(P_i, A_i)                           force delivered (A_i while sliding)
    B_i = (1 − η_low) A_i                         the band of the cycle
    x_i = (2 P_i − (1 + η_low) A_i) / B_i         −1 at η_low·A_i, +1 at A_i
    ds_i/dt = (s_i − s_i³ + u(x_i)) / t_switch
    dδ_i/dt = w(s_i) · fade(x_i) · B_i / t_dump
              − (1 − w(s_i)) · min(B_i / t_reapply, δ_i / t_switch)

with η_low = 2η − 1, w(s) a smooth step from 0 at s ≤ −0.6 to 1 at s ≥ 0.6 (and to 0 again
below 3 km/h: no dump near standstill), fade(x) one from 0 at x ≤ −1.2 to 1 at x ≥ −1, and
u(x) an odd, smoothly saturating function that is ±u_f at x ≈ ±1 and rises steeply beyond
(:data:`SWITCH_REACH`). The mode is a smooth switch with
hysteresis: s − s³ + u has two stable states (|s| ≥ 1/√3, where w is 0 or 1) until |u|
passes the fold u_f = 2/(3√3), which it does when P_i reaches A_i (a slide: dump) and when it
has fallen to η_low·A_i (recovered: reapply); the dump fades out just below η_low·A_i so that
the switch's own delay does not carry it much further. So where the demand exceeds the
adhesion the force runs in a sawtooth between about η_low·A_i and A_i, holding A_i (sliding)
for the detection time before each dump: with constant adhesion and the defaults (η = 0.85,
dump 0.2 s, reapply 1 s, switch 0.05 s) between 0.67 and 1.0 of A_i, 0.84 on average, one
cycle in about 1.7 s. Where the adhesion suffices δ_i decays to 0 and the brake delivers the
demand. Everything is continuous in the state, so the step control stays valid; at the
saturation the mode's eigenvalue is about −3.4/t_switch (−68 s⁻¹), which an explicit step of
up to about 50 ms keeps stable.

``control = "lag"``: the force limit L_i follows the usable adhesion with the lag τ_WSP,
dL_i/dt = (η · A_i − L_i) / τ_WSP, and F_i = min(D_i, L_i, A_i): the demand while the
adhesion suffices, η·A_i after adapting to a drop (briefly A_i itself, a slide). A smoothed
limit without cycles, cheaper to integrate.

Both follow the modelling advice of physics.md §2.4 (saturation at about 0.85 μ·N; EN 15595 /
UIC 541-05 WSP modulates the cylinder pressure with dump valves). With either, the brake force
of every vehicle fluctuates, as the founding paper describes.
"""

from __future__ import annotations

import numpy as np

from brakewave.numerics.compile import kernel

__all__ = ["available_adhesion", "fluctuation_table", "section_factor", "wsp_cycle"]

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
        _ornstein_uhlenbeck(scatter * noise[0], noise, decay, kick, table[i])
    if along_track:
        table[1:] = table[0]
    return step, np.maximum(1.0 + table, 0.05)  # a floor that keeps the adhesion positive


@kernel(fastmath=False)
def _ornstein_uhlenbeck(first, noise, decay, kick, out):
    """``out[0] = first``, ``out[k] = decay·out[k − 1] + kick·noise[k]``: the exact
    discretisation of the process, compiled without fused multiply–adds so that the table is
    the one the same loop gives in Python, bit for bit (in Python it took 9 ms of the 10 ms
    that assembling ``coaches-10x30t-wsp`` took)."""
    x = first
    out[0] = x
    for k in range(1, noise.shape[0]):
        x = decay * x + kick * noise[k]
        out[k] = x


@kernel
def section_factor(position, row, i, first_column, width):
    """Product of the factors of the track sections containing ``position`` [m]; the sections
    are stored as ``width`` starts, ``width`` ends and ``width`` factors from ``first_column``,
    the unused slots as zeros (a section from 0 to 0 contains no position).

    The loop runs over all ``width`` slots, a constant, not over the sections given: LLVM then
    unrolls it, and the vehicle pass that inlines it has no inner loop of a varying length.
    With one it was 25-30 % slower on the founding case, which has no WSP and never calls
    this (measured on an AMD EPYC host, 2026-12-17; benchmarks/README.md)."""
    factor = 1.0
    for k in range(width):
        start = row[i, first_column + k]
        end = row[i, first_column + width + k]
        if start <= position < end:
            factor *= row[i, first_column + 2 * width + k]
    return factor


@kernel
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


SWITCH_FOLD = 2.0 / (3.0 * np.sqrt(3.0))
"""u_f: the cubic switch s − s³ + u loses its second stable state when |u| passes this."""
SWITCH_CLIP = 1.5
"""|u| saturates at this many u_f: a decisive switch that keeps the mode's eigenvalue small."""
SWITCH_STEEP = 4.0
SWITCH_REACH = 2.1
"""u(x) = u_f·clip·S(g(x)/2.1) with g = x(1 + 4x⁴)/5 and S(y) = (3y − y³)/2 on |y| ≤ 1
(±1 beyond: a continuous slope). u = ±u_f at |x| ≈ 1 and ±u_f·clip at |x| ≈ 1.17: steep past
the thresholds, so that the switch is decisive and its timing is set by where P crosses them,
not by the slow passage through the fold (which made the slide times, and so the coupling
peaks, sensitive to the tolerance: 1.2 % at 1e-6 with a linear u)."""
DUMP_FLOOR = 1.2
"""The dump fades out between x = −1 and −DUMP_FLOOR (x: P's place in the band, −1 at η_low·A),
so the switch's own delay does not carry the dump far below η_low·A."""
WSP_STOP_SPEED = 0.5 / 3.6
WSP_RUN_SPEED = 3.0 / 3.6
"""[m/s] Below 3 km/h the WSP dumps less and below 0.5 km/h not at all, so that it reapplies
and the brake holds a stopped vehicle (choice: its wheel-speed signals vanish at standstill,
where nothing slides; a dump there let a held train roll)."""
_STOP_SCALE = 1.0 / (WSP_RUN_SPEED - WSP_STOP_SPEED)
_G_SCALE = 1.0 / ((1.0 + SWITCH_STEEP) * SWITCH_REACH)
_U_SCALE = SWITCH_FOLD * SWITCH_CLIP
_FADE_SCALE = 1.0 / (DUMP_FLOOR - 1.0)


@kernel(inline="always")
def _step(y):
    """Smoothstep: 0 for y ≤ 0, 3y² − 2y³ between, 1 for y ≥ 1 (continuous slope; a few
    multiplications, much cheaper than tanh in the inner loop)."""
    y = min(1.0, max(0.0, y))
    return y * y * (3.0 - 2.0 * y)


@kernel(inline="always")
def wsp_cycle(demand, deficit, mode, grip, low, dump_rate, reapply_rate, switch_rate, speed):
    """The dump-and-reapply WSP (module docstring): (delivered force F [N], dδ/dt [N/s],
    ds/dt [1/s]) for the demand D, the force taken off δ, the mode s and the available
    adhesion force A = ``grip`` [N]; ``low`` is η_low, the rates are 1/t_dump, 1/t_reapply
    and 1/t_switch [1/s] (reciprocals: no division but one in the inner loop); ``speed``
    [m/s] ≥ 0 is the vehicle's (below :data:`WSP_STOP_SPEED` it no longer dumps)."""
    applied = max(0.0, demand - deficit)
    band = max((1.0 - low) * grip, 1e-9 * grip + 1e-9)
    x = (2.0 * applied - (1.0 + low) * grip) / band
    x2 = x * x
    g = x * (1.0 + SWITCH_STEEP * x2 * x2)  # steep beyond |x| = 1
    y = min(1.0, max(-1.0, g * _G_SCALE))
    u = _U_SCALE * y * (1.5 - 0.5 * y * y)  # saturating smoothly at u_f·clip
    mode_rate = (mode - mode * mode * mode + u) * switch_rate
    w = _step((mode + 0.6) * (1.0 / 1.2))  # 0 on the reapply branch (s ≤ −1/√3), 1 dumping
    w *= _step((speed - WSP_STOP_SPEED) * _STOP_SCALE)  # and not near standstill
    reapply = min(band * reapply_rate, max(deficit, 0.0) * switch_rate)
    fade = _step((x + DUMP_FLOOR) * _FADE_SCALE)
    deficit_rate = w * fade * band * dump_rate - (1.0 - w) * reapply
    return min(applied, grip), deficit_rate, mode_rate
