"""Braked-weight percentage λ ↔ stopping distance, and the ETCS conversion model.

- EN 16834 / UIC 544-1 λ–s curves (P brake): ``s = C/(λ + D)``, ``λ = C/s − D`` at the
  reference speeds of the table (100–200 km/h for trains, 100–160 km/h for single vehicles).
  Coefficients from RailProfAC/RailwayBrakeCalculation, "plot according to EN 16834"
  (physics.md §3.3, [C] as code).
- ETCS conversion model (ERA SUBSET-026, cesarBLG/ETCS ``conversion_model.cpp``; physics.md
  §1.7, §3.3): λ → speed-dependent deceleration bands and equivalent brake build-up time
  ``T = a + b·(L/100) + c·(L/100)²``, hence a stopping distance.

λ is in percent throughout (λ = 150 means 150 %); speeds in [m/s], distances in [m].
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

__all__ = [
    "LAMBDA_CURVES",
    "BrakedWeight",
    "braked_weight_percentage",
    "etcs_brake_build_up_time",
    "etcs_deceleration_bands",
    "etcs_stopping_distance",
    "lambda_stopping_distance",
    "reference_speeds",
]

_KMH = 1.0 / 3.6

LAMBDA_CURVES: dict[str, dict[int, tuple[float, float]]] = {
    "train": {
        100: (61_300.0, 8.9),
        120: (91_633.0, 11.6),
        140: (130_995.0, 11.6),
        150: (152_640.0, 11.6),
        160: (176_714.0, 11.6),
        180: (228_219.0, 11.6),
        200: (287_620.0, 11.6),
    },
    "single-vehicle": {
        100: (52_840.0, 10.0),
        120: (83_634.0, 19.0),
        140: (119_179.0, 19.0),
        160: (161_280.0, 19.0),
    },
}
"""EN 16834 λ–s coefficients (C [m·%], D [%]) by curve and reference speed [km/h]
(physics.md §3.3)."""


def reference_speeds(curve: str = "train") -> tuple[float, ...]:
    """Reference speeds of a λ–s ``curve`` ("train" or "single-vehicle") [m/s]."""
    return tuple(v * _KMH for v in _curve(curve))


def _curve(curve: str) -> dict[int, tuple[float, float]]:
    try:
        return LAMBDA_CURVES[curve]
    except KeyError:
        raise ValueError(f"unknown λ curve {curve!r}; valid: {sorted(LAMBDA_CURVES)}") from None


def _coefficients(initial_speed: float, curve: str) -> tuple[float, float] | None:
    """(C, D) at a tabulated reference speed within 0.01 km/h of ``initial_speed``, else None."""
    kmh = initial_speed / _KMH
    for speed, coefficients in _curve(curve).items():
        if abs(kmh - speed) < 0.01:
            return coefficients
    return None


@dataclass(frozen=True)
class BrakedWeight:
    """λ from a stopping distance: ``value`` [%] or None with the ``reason``."""

    value: float | None
    reference_speed: float
    stopping_distance: float
    curve: str
    reason: str = ""

    def to_dict(self) -> dict:
        """Fields as a dict, for JSON."""
        return asdict(self)


def braked_weight_percentage(
    stopping_distance: float, initial_speed: float, curve: str = "train"
) -> BrakedWeight:
    """Braked-weight percentage ``λ = C/s − D`` [%] from the stopping distance ``s`` [m] from
    the reference speed ``initial_speed`` [m/s] (EN 16834 curves, physics.md §3.3).

    λ is defined only at the table's reference speeds: otherwise ``value`` is None and
    ``reason`` says why.

    >>> round(braked_weight_percentage(1093.0, 160 / 3.6).value, 1)
    150.1
    """
    coefficients = _coefficients(initial_speed, curve)
    if coefficients is None:
        listed = ", ".join(f"{v:g}" for v in _curve(curve))
        reason = (
            f"λ is not defined at {initial_speed / _KMH:g} km/h: the EN 16834 {curve} curves "
            f"are tabulated at {listed} km/h only"
        )
        return BrakedWeight(None, initial_speed, stopping_distance, curve, reason)
    c, d = coefficients
    return BrakedWeight(c / stopping_distance - d, initial_speed, stopping_distance, curve)


def lambda_stopping_distance(
    braked_weight: float, initial_speed: float, curve: str = "train"
) -> float:
    """Stopping distance ``s = C/(λ + D)`` [m] for λ ``braked_weight`` [%] from the reference
    speed ``initial_speed`` [m/s] (EN 16834 curves, physics.md §3.3).

    >>> round(lambda_stopping_distance(150.0, 160 / 3.6), 1)
    1093.5
    """
    coefficients = _coefficients(initial_speed, curve)
    if coefficients is None:
        raise ValueError(
            f"{initial_speed / _KMH:g} km/h is not a reference speed of the {curve} curves"
        )
    c, d = coefficients
    return c / (braked_weight + d)


# ETCS conversion model (physics.md §3.3): band breakpoints [km/h] and cubic coefficients.
_ETCS_BANDS = (
    (0.0, (0.0663, 4.72e-3, 6.1e-5, -6.3e-7)),
    (100.0, (0.13, 5.14e-3, -4.54e-6, 2.73e-7)),
    (120.0, (0.0479, 5.81e-3, -6.76e-6, 5.58e-8)),
    (150.0, (0.048, 5.52e-3, -3.85e-6, 3e-8)),
    (180.0, (0.0559, 5.06e-3, 1.66e-6, 3.23e-9)),
)

_ETCS_BUILD_UP = {
    # (brake position, mode): (a [s], b [s], c [s]) for T = a + b·(L/100) + c·(L/100)², L ≥ 400 m
    ("passenger", "emergency"): (2.30, 0.0, 0.17),
    ("passenger", "service"): (3.0, 1.5, 0.1),
}
"""ETCS equivalent brake build-up time, passenger trains (physics.md §1.7; the freight rows
of that table are not implemented)."""


def etcs_brake_build_up_time(
    train_length: float, position: str = "passenger", mode: str = "emergency"
) -> float:
    """Equivalent brake build-up time ``T = a + b·(L/100) + c·(L/100)²`` [s] with
    ``L = max(400 m, train_length)`` [m] (ETCS conversion model, physics.md §1.7).

    >>> round(etcs_brake_build_up_time(200.0), 2)
    5.02
    """
    a, b, c = _ETCS_BUILD_UP[(position, mode)]
    x = max(400.0, train_length) / 100.0
    return a + b * x + c * x * x


def etcs_deceleration_bands(braked_weight: float) -> list[tuple[float, float, float]]:
    """Deceleration bands of the ETCS conversion model for λ ``braked_weight`` [%]:
    ``(from speed [m/s], to speed [m/s], deceleration [m/s²])``, the last one open-ended
    (physics.md §3.3)::

        A(0 … V_lim) = 0.0075·λ + 0.076,  V_lim = 16.85·λ^0.428 km/h
        A_n(λ) = a0 + a1·λ + a2·λ² + a3·λ³ from breakpoint n (or V_lim, if higher) upward
    """
    lam = braked_weight
    v_lim = 16.85 * lam**0.428
    bands = [(0.0, v_lim, 0.0075 * lam + 0.076)]
    edges = [b for b, _ in _ETCS_BANDS[1:]] + [float("inf")]
    for (start, coeffs), end in zip(_ETCS_BANDS, edges, strict=True):
        lo = max(start, v_lim)
        if lo < end:
            a0, a1, a2, a3 = coeffs
            bands.append((lo, end, a0 + a1 * lam + a2 * lam**2 + a3 * lam**3))
    return [(lo * _KMH, hi * _KMH, a) for lo, hi, a in bands]


def etcs_stopping_distance(
    braked_weight: float, initial_speed: float, train_length: float = 400.0
) -> float:
    """Emergency stopping distance of a passenger train by the ETCS conversion model [m]:
    ``s = v0·T + Σ_bands (v_hi² − v_lo²)/(2·A)`` from ``initial_speed`` [m/s], with T from
    :func:`etcs_brake_build_up_time` for ``train_length`` [m] (physics.md §3.5 example A).
    Validity (SUBSET-026): 30 % ≤ λ ≤ 250 %, v0 ≤ 200 km/h.

    >>> round(etcs_stopping_distance(150.0, 160 / 3.6))
    1095
    """
    distance = initial_speed * etcs_brake_build_up_time(train_length)
    for lo, hi, deceleration in etcs_deceleration_bands(braked_weight):
        top = min(hi, initial_speed)
        if top > lo:
            distance += (top**2 - lo**2) / (2.0 * deceleration)
    return distance
