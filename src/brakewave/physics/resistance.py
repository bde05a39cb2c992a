"""Running resistance and gradient force of one vehicle (physics.md §4).

All laws are reduced to ``R(v) = a + b·v + c·(v + Δv)²`` [N] for v ≥ 0 (see
:mod:`brakewave.components.resistance`):

- ``davis``: a = A, b = B, c = C, Δv = head-wind allowance (Davis 1926, physics.md §4.1);
- ``specific`` (Sauthoff/Strahl, Wende 2003, physics.md §4.2):
  ``R = m·g·[f0 + f1·v/v00 + f2·((v + Δv)/v00)²]`` → a = f0·m·g, b = f1·m·g/v00,
  c = f2·m·g/v00²;
- ``sauthoff`` (explicit form, physics.md §4.2 [C]): ``R = m·g·[f0 + f1·v/v00] +
  k_air·A·(1 + s_end)·(v + Δv)²`` → a = f0·m·g, b = f1·m·g/v00, c = k_air·A·(1 + s_end),
  with k_air = 4.8 N per m² and (10 km/h)² = 4.8 · 12.96 / 100 N·s²/m⁴ and s_end the
  vehicle's share of the train's 2.7 end coach-equivalents (:func:`train_resistance_laws`:
  1.35 each for the first and last vehicle with the law unless a vehicle gives its own);
- ``none``: all zero.

Gradient force ``G = m·g·i`` with i the gradient (rise/run, positive uphill) (physics.md §4.4).
"""

from __future__ import annotations

from brakewave.components import Davis, NoResistance, Sauthoff, Specific
from brakewave.numerics.compile import kernel

__all__ = ["GRAVITY", "resistance_coefficients", "running_resistance", "train_resistance_laws"]

GRAVITY = 9.80665
"""Standard gravity [m/s²] (CGPM 1901)."""


def _none(law: NoResistance, mass: float) -> tuple[float, float, float, float]:
    return 0.0, 0.0, 0.0, 0.0


def _davis(law: Davis, mass: float) -> tuple[float, float, float, float]:
    return law.a, law.b, law.c, law.headwind


def _specific(law: Specific, mass: float) -> tuple[float, float, float, float]:
    weight = mass * GRAVITY
    v00 = law.reference_speed
    return law.f0 * weight, law.f1 * weight / v00, law.f2 * weight / v00**2, law.headwind


SAUTHOFF_AIR = 4.8 * 3.6**2 / 100.0
"""k_air [N·s²/m⁴]: Sauthoff's 0.0048 kN per m² and (10 km/h)² (physics.md §4.2 [C]) in SI,
``F = k_air·A·(v + Δv)²`` per coach (0.622; 0.902 N·s²/m² for A = 1.45 m²)."""


def _sauthoff(law: Sauthoff, mass: float) -> tuple[float, float, float, float]:
    weight = mass * GRAVITY
    air = SAUTHOFF_AIR * law.area * (1.0 + (law.end_share or 0.0))
    return law.f0 * weight, law.f1 * weight / law.reference_speed, air, law.headwind


SAUTHOFF_ENDS = 2.7
"""Coach-equivalents of air drag for the two ends of a coach train, Sauthoff's (n + 2.7)
(physics.md §4.2 [C])."""


def train_resistance_laws(vehicles) -> list:
    """Each vehicle's resistance law in its train: a ``sauthoff`` law without its own
    ``end_share`` gets half of :data:`SAUTHOFF_ENDS` when it is the first or the last vehicle
    of the train with that law (all of it when it is both), 0 otherwise. So n coaches meet
    Sauthoff's (n + 2.7)·A of air, with or without a locomotive ahead (whose own law holds
    its front; physics.md §4.2)."""
    laws = [vehicle.resistance for vehicle in vehicles]
    sauthoff = [i for i, law in enumerate(laws) if law.law == "sauthoff"]
    for i in sauthoff:
        if laws[i].end_share is None:
            ends = (i == sauthoff[0]) + (i == sauthoff[-1])
            laws[i] = laws[i].model_copy(update={"end_share": 0.5 * SAUTHOFF_ENDS * ends})
    return laws


_LAWS = {"none": _none, "davis": _davis, "specific": _specific, "sauthoff": _sauthoff}
"""Registry: law name → function giving the kernel's coefficients (a, b, c, Δv)."""


def resistance_coefficients(law, mass: float) -> tuple[float, float, float, float]:
    """Coefficients (a [N], b [N·s/m], c [N·s²/m²], Δv [m/s]) of ``law`` for a vehicle of
    ``mass`` [kg]."""
    return _LAWS[law.law](law, mass)


@kernel(inline="always")
def running_resistance(speed, a, b, c, headwind):
    """Running resistance R [N] at ``speed`` [m/s] ≥ 0: ``a + b·v + c·(v + Δv)²``. Inlined by
    numba (scalars only): called, it kept the SIMD pass of the equations of motion
    (:func:`brakewave.physics.motion.rhs_passes`) from being vectorised."""
    w = speed + headwind
    return a + b * speed + c * w * w
