"""Compilation flags shared by every numba kernel of brakewave.

``FASTMATH`` lets LLVM ignore the sign of zero (``nsz``) and nothing else. That alone almost
halves the fast engine's time on the founding case (``benchmarks/``): the many ``min``,
``max``, ``abs`` and comparisons of the force laws become branch-free instructions, which IEEE
signed-zero semantics otherwise forbid. Rounding is unchanged (no reassociation, no fused or
approximate operations), and NaN and infinity keep their meaning (no ``nnan``/``ninf``): the
engines' checks for a non-finite state still work. Reassociation, contraction and reciprocal
division (``reassoc``, ``contract``, ``arcp``) were measured to save another 10–20 % but change
results at rounding level; they are left off.
"""

from __future__ import annotations

__all__ = ["FASTMATH"]

FASTMATH = {"nsz"}
"""A set, as numba requires (it is copied into each kernel's options; do not modify it)."""
