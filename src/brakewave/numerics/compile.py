"""Compilation flags shared by every numba kernel of brakewave.

``FASTMATH`` lets LLVM ignore the sign of zero (``nsz``) and nothing else. That alone almost
halves the fast engine's time on the founding case (``benchmarks/``): the many ``min``,
``max``, ``abs`` and comparisons of the force laws become branch-free instructions, which IEEE
signed-zero semantics otherwise forbid. Rounding is unchanged (no reassociation, no fused or
approximate operations), and NaN and infinity keep their meaning (no ``nnan``/``ninf``): the
engines' checks for a non-finite state still work. Reassociation, contraction and reciprocal
division (``reassoc``, ``contract``, ``arcp``) were measured to save another 10–20 % but change
results at rounding level; they are left off.

Inlining. Numba's own ``inline="always"`` copies a function's typed IR into each caller, and
every copy is typed again: on a cold cache the founding case took 63 s to compile when the
force laws and the driver's helpers were all inlined that way. It is kept only where an
ordinary call costs run time, measured on the founding case: the right-hand side
(``rhs_kernel``) and the driver's trial step, whose many array arguments
would be reference-counted on every call, and ``coupling_force``, called once per coupling
and too large for LLVM to inline on its own (calling it doubled the engine's time). Every
other helper is an ordinary call, which LLVM inlines where it pays; the driver
(:func:`brakewave.engines.fast.integrate`) evaluates the right-hand side at a single place
besides the stages, and its bookkeeping avoids array-expression and slice assignment, which
pull in numba's broadcasting and error-message machinery. A cold compile of the founding case
now takes about 20 s; results are bit for bit those of the fully inlined code.

Vectorisation. The DOPRI5 stage sums, error estimate and dense-output coefficients
(:mod:`brakewave.numerics.dopri`) are single passes over the components with the tableau's
coefficients written out, which LLVM turns into SIMD loops; a loop over the stages inside the
loop over the components stays scalar. The terms are added in the same order as before, so
this too changed no result (it cut the 200-coach train's time by about a fifth). Likewise the
right-hand side makes one pass over the couplings and one over the vehicles, forming each
vehicle's equation of motion as soon as its forces are known (a second pass over the
vehicles cost about 5 % more).
"""

from __future__ import annotations

__all__ = ["FASTMATH"]

FASTMATH = {"nsz"}
"""A set, as numba requires (it is copied into each kernel's options; do not modify it)."""
