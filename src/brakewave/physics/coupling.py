"""Force laws of the shock-and-traction elements (side buffers and draw gear).

Sign convention: the deflection ``d`` of coupling j is ``x_(j+1) − x_j`` (rear vehicle's
displacement minus front vehicle's), positive in compression; the coupling force is positive
in compression (buffers) and negative in tension (draw gear). A positive force pushes the front
vehicle forward and the rear vehicle backward (seed eq. 1: ``P_j`` on vehicle j, ``−P_j`` on
vehicle j + 1).

Loading curve of one side, ``s = |d| − slack`` (seed model; physics.md §5.2–5.3)::

    F_L(s) = 0                                        s ≤ 0
           = P_o · s / Δx_1                           0 < s ≤ Δx_1     (preload taken up)
           = P_o + c_1 · (s − Δx_1)                   Δx_1 < s ≤ Δx_2
           = F_L(Δx_2) + c_2 · (s − Δx_2)             Δx_2 < s ≤ stroke
           = F_L(stroke) + c_solid · (s − stroke)     s > stroke        (solid)

Hysteresis (ring springs, friction draft gear): the unloading curve is ``(1 − β_0)·F_L``, so a
load–unload cycle absorbs the share β_0 of the loading work. The force is written as

    F = sgn(d) · (1 − β_0/2) · F_L(|d|)  +  (β_0/2) · F_L(|d|) · z  +  ρ · ḋ · [|d| > slack]

(the damper acts only in contact: through the open slack of a side no force passes, so the
damping force sets in when the slack closes, as the damper of the seed model is part of
the element, not of the gap; before 2026-12-17 it acted in the gap too and a train with
20 mm of slack had a peak tension of 9.2 kN instead of 44 kN)

with the hysteresis state z ∈ [−1, 1] following the deflection (a Dahl-type law):

    ż = (ḋ − z·|ḋ|) / δ_z

z = +1 while the deflection grows in compression or shrinks in tension, −1 in the other
direction, and it moves between the two over about δ_z (``transition_stroke``) of deflection
after a reversal. Unlike a switch on the sign of ḋ, this transition is rate-independent and
behaves like a stiff spring rather than a large damper, so an explicit adaptive integrator
keeps long steps (see docs/model.md, "Numerics").

For long trains (:data:`brakewave.physics.motion.PASSES_FROM` vehicles or more) the fast
engine evaluates all couplings in one loop that LLVM turns into SIMD instructions (four
couplings at a time with AVX2), :func:`coupling_pass`. For that, the loading curve is written
without branches, as a sum of clipped ramps (the same piecewise-linear curve)::

    F_L(s) = (P_o/Δx_1)·clip(s, 0, Δx_1) + c_1·clip(s − Δx_1, 0, Δx_2 − Δx_1)
             + c_2·clip(s − Δx_2, 0, stroke − Δx_2) + c_solid·max(0, s − stroke)

and both sides are evaluated for every coupling (the side not loaded has s ≤ 0 and gives 0).
The parameters are read from :func:`coupling_table`, the rows of all couplings transposed into
one row per parameter (contiguous along the train), with the ramps' slopes and widths worked
out once. :func:`coupling_force` and :func:`side_loading_force` are the same law branch by
branch, for shorter trains (where the branches cost less than evaluating both sides), the
peak search and the rest of the package; the two forms agree to rounding
(tests/unit/physics/test_passes.py, test_coupling.py).
"""

from __future__ import annotations

import numpy as np

from brakewave.numerics.compile import kernel

__all__ = [
    "COUPLING_TABLE_ROWS",
    "C_BETA",
    "C_DAMPING",
    "C_TRANSITION",
    "N_COUPLING_PARAMS",
    "T_OFFSET",
    "coupling_force",
    "coupling_stored_energy",
    "coupling_table",
    "hysteresis_rate",
    "side_loading_force",
    "side_loading_work",
]

# Column layout of one coupling's parameter row (assembly.py fills it). The buffer side
# occupies columns 0 … 8, the draw-gear side the same layout shifted by T_OFFSET.
S_SLACK, S_PRELOAD, S_PRECOMPRESSION, S_C1, S_INFLECTION, S_C2, S_STROKE, S_SOLID, C_BETA = range(9)
T_OFFSET = 9
C_DAMPING = 18
C_TRANSITION = 19
N_COUPLING_PARAMS = 20

# Row layout of :func:`coupling_table` (one row per parameter, one column per coupling). Each
# side has SIDE_ROWS rows, the buffers' first, the draw gear's from SIDE_ROWS on.
R_SLACK, R_X1, R_SLOPE_0, R_C1, R_WIDTH_1, R_X2, R_C2, R_WIDTH_2, R_STROKE, R_SOLID = range(10)
R_ELASTIC, R_HYSTERESIS = 10, 11  # 1 − β_0/2 and β_0/2
SIDE_ROWS = 12
R_DAMPING, R_TRANSITION = 2 * SIDE_ROWS, 2 * SIDE_ROWS + 1
COUPLING_TABLE_ROWS = 2 * SIDE_ROWS + 2


def coupling_table(cpl: np.ndarray) -> np.ndarray:
    """The parameters of all couplings ``cpl`` (rows in the layout above) as the compiled
    coupling pass reads them: shape (COUPLING_TABLE_ROWS, number of couplings), C-contiguous,
    the slopes and widths of the ramps of the module docstring worked out."""
    table = np.empty((COUPLING_TABLE_ROWS, cpl.shape[0]))
    for o, k in ((0, 0), (SIDE_ROWS, T_OFFSET)):
        x1 = cpl[:, k + S_PRECOMPRESSION]
        x2 = cpl[:, k + S_INFLECTION]
        stroke = cpl[:, k + S_STROKE]
        beta = cpl[:, k + C_BETA]
        table[o + R_SLACK] = cpl[:, k + S_SLACK]
        table[o + R_X1] = x1
        table[o + R_SLOPE_0] = cpl[:, k + S_PRELOAD] / x1  # Δx_1 > 0 (components.coupling)
        table[o + R_C1] = cpl[:, k + S_C1]
        table[o + R_WIDTH_1] = x2 - x1
        table[o + R_X2] = x2
        table[o + R_C2] = cpl[:, k + S_C2]
        table[o + R_WIDTH_2] = stroke - x2
        table[o + R_STROKE] = stroke
        table[o + R_SOLID] = cpl[:, k + S_SOLID]
        table[o + R_ELASTIC] = 1.0 - 0.5 * beta
        table[o + R_HYSTERESIS] = 0.5 * beta
    table[R_DAMPING] = cpl[:, C_DAMPING]
    table[R_TRANSITION] = cpl[:, C_TRANSITION]
    return table


@kernel
def side_loading_force(s, cpl, j, k):
    """Loading force F_L [N] of one side at deflection magnitude ``s`` [m] (≥ 0).

    ``cpl[j]`` is the coupling's parameter row, ``k`` the side's column offset (0 buffers,
    ``T_OFFSET`` draw gear). Rows are addressed by index, not sliced, to keep the compiled
    inner loop free of array views.
    """
    s = s - cpl[j, k + S_SLACK]
    if s <= 0.0:
        return 0.0
    x1 = cpl[j, k + S_PRECOMPRESSION]
    preload = cpl[j, k + S_PRELOAD]
    if s <= x1:
        return preload * s / x1
    x2 = cpl[j, k + S_INFLECTION]
    c1 = cpl[j, k + S_C1]
    if s <= x2:
        return preload + c1 * (s - x1)
    f2 = preload + c1 * (x2 - x1)
    stroke = cpl[j, k + S_STROKE]
    c2 = cpl[j, k + S_C2]
    if s <= stroke:
        return f2 + c2 * (s - x2)
    return f2 + c2 * (stroke - x2) + cpl[j, k + S_SOLID] * (s - stroke)


@kernel
def side_loading_work(s, cpl, j, k):
    """Work ∫ F_L ds [J] along the loading curve from 0 to deflection magnitude ``s`` [m]."""
    s = s - cpl[j, k + S_SLACK]
    if s <= 0.0:
        return 0.0
    x1 = cpl[j, k + S_PRECOMPRESSION]
    preload = cpl[j, k + S_PRELOAD]
    if s <= x1:
        return 0.5 * preload * s * s / x1
    work = 0.5 * preload * x1
    x2 = cpl[j, k + S_INFLECTION]
    c1 = cpl[j, k + S_C1]
    if s <= x2:
        u = s - x1
        return work + preload * u + 0.5 * c1 * u * u
    u = x2 - x1
    work += preload * u + 0.5 * c1 * u * u
    f2 = preload + c1 * u
    stroke = cpl[j, k + S_STROKE]
    c2 = cpl[j, k + S_C2]
    if s <= stroke:
        u = s - x2
        return work + f2 * u + 0.5 * c2 * u * u
    u = stroke - x2
    work += f2 * u + 0.5 * c2 * u * u
    f3 = f2 + c2 * u
    u = s - stroke
    return work + f3 * u + 0.5 * cpl[j, k + S_SOLID] * u * u


@kernel
def _ramps(s, x1, slope_0, c1, width_1, x2, c2, width_2, stroke, solid):
    """F_L(s) of one side as the sum of clipped ramps (module docstring); 0 for s ≤ 0."""
    return (
        slope_0 * min(max(s, 0.0), x1)
        + c1 * min(max(s - x1, 0.0), width_1)
        + c2 * min(max(s - x2, 0.0), width_2)
        + solid * max(s - stroke, 0.0)
    )


@kernel
def _combined(d_rate, z, s_buffers, s_draw, f_buffers, f_draw, ct, j):
    """The coupling force from its sides' loading forces (module docstring)."""
    elastic = ct[R_ELASTIC, j] * f_buffers - ct[SIDE_ROWS + R_ELASTIC, j] * f_draw
    hysteresis = ct[R_HYSTERESIS, j] * f_buffers + ct[SIDE_ROWS + R_HYSTERESIS, j] * f_draw
    contact = (s_buffers > 0.0) | (s_draw > 0.0)
    damping = ct[R_DAMPING, j] * d_rate if contact else 0.0  # no force through open slack
    return elastic + hysteresis * min(max(z, -1.0), 1.0) + damping


@kernel
def coupling_pass(deflection, speed_ahead, speed_behind, hysteresis, ct, forces, rates, changes):
    """All couplings at once, from the slices of the state (deflections, the speeds of the
    vehicles ahead of and behind each coupling, hysteresis states): their forces, deflection
    rates and hysteresis rates into ``forces``, ``rates`` and ``changes``, in a loop that
    LLVM runs four couplings at a time. The law is :func:`coupling_force`'s, in the
    branch-free form of the module docstring, with the table's reads written into the loop
    (a loop that calls a function taking the table, inlined by numba, is not vectorised).
    A function of its own, called once per evaluation: inlined into the right-hand side,
    its loop was not vectorised either."""
    b, t = 0, SIDE_ROWS
    for j in range(deflection.shape[0]):
        d = deflection[j]
        d_rate = speed_behind[j] - speed_ahead[j]
        z = hysteresis[j]
        s_buffers = d - ct[b + R_SLACK, j]
        s_draw = -d - ct[t + R_SLACK, j]
        f_buffers = _ramps(
            s_buffers, ct[b + R_X1, j], ct[b + R_SLOPE_0, j], ct[b + R_C1, j],
            ct[b + R_WIDTH_1, j], ct[b + R_X2, j], ct[b + R_C2, j], ct[b + R_WIDTH_2, j],
            ct[b + R_STROKE, j], ct[b + R_SOLID, j],
        )  # fmt: skip
        f_draw = _ramps(
            s_draw, ct[t + R_X1, j], ct[t + R_SLOPE_0, j], ct[t + R_C1, j],
            ct[t + R_WIDTH_1, j], ct[t + R_X2, j], ct[t + R_C2, j], ct[t + R_WIDTH_2, j],
            ct[t + R_STROKE, j], ct[t + R_SOLID, j],
        )  # fmt: skip
        forces[j] = _combined(d_rate, z, s_buffers, s_draw, f_buffers, f_draw, ct, j)
        rates[j] = d_rate
        changes[j] = (d_rate - z * abs(d_rate)) / ct[R_TRANSITION, j]


@kernel(inline="always")
def coupling_force(d, d_rate, z, cpl, j):
    """Force in a coupling [N], positive in compression.

    Parameters
    ----------
    d : float
        Deflection, positive in compression [m].
    d_rate : float
        Deflection rate ḋ [m/s].
    z : float
        Hysteresis state [-], clipped to [−1, 1].
    cpl : ndarray
        Parameter rows of all couplings (layout above).
    j : int
        Index of the coupling (0 = coupling 1).
    """
    if z > 1.0:
        z = 1.0
    elif z < -1.0:
        z = -1.0
    if d >= 0.0:
        f_load = side_loading_force(d, cpl, j, 0)
        beta = cpl[j, C_BETA]
        elastic = (1.0 - 0.5 * beta) * f_load
        contact = d > cpl[j, S_SLACK]
    else:
        f_load = side_loading_force(-d, cpl, j, T_OFFSET)
        beta = cpl[j, T_OFFSET + C_BETA]
        elastic = -(1.0 - 0.5 * beta) * f_load
        contact = -d > cpl[j, T_OFFSET + S_SLACK]
    damping = cpl[j, C_DAMPING] * d_rate if contact else 0.0  # no force through open slack
    return elastic + 0.5 * beta * f_load * z + damping


@kernel
def hysteresis_rate(d_rate, z, cpl, j):
    """Rate ż [1/s] of the hysteresis state (Dahl-type law in the module docstring)."""
    return (d_rate - z * abs(d_rate)) / cpl[j, C_TRANSITION]


@kernel
def coupling_stored_energy(d, cpl, j):
    """Energy stored elastically in a coupling at deflection ``d`` [J]: the work along the
    mid curve ``(1 − β_0/2)·F_L`` (the hysteretic part counts as dissipated)."""
    if d >= 0.0:
        return (1.0 - 0.5 * cpl[j, C_BETA]) * side_loading_work(d, cpl, j, 0)
    return (1.0 - 0.5 * cpl[j, T_OFFSET + C_BETA]) * side_loading_work(-d, cpl, j, T_OFFSET)
