"""Statistics and figures of a study table: summary statistics, percentiles, exceedance
probabilities, histograms, a sensitivity (tornado) chart and scatter plots.

The sensitivity of a metric to a parameter is Spearman's rank correlation coefficient ρ
between the parameter's values and the metric over all variants (Saltelli et al., *Global
Sensitivity Analysis: The Primer*, Wiley 2008, §1.2.3): ρ = +1 when the metric grows
monotonically with the parameter, 0 when it does not depend on it in rank. Per-item parameters
(one column per vehicle) are ranked column by column.

A factor without an order (a brake position, a transmission, a ``choice`` of names, the
composition, a varied scenario ``seed``, whose number names a random history and measures
nothing) has no sign of influence; its sensitivity is the correlation ratio η of the metric's
ranks over the factor's levels,

    η² = Σ_g n_g (r̄_g − r̄)² / Σ_k (r_k − r̄)²

(Pearson's correlation ratio; η² is the first-order sensitivity index V(E[Y|X])/V(Y) of the
ranks, Saltelli et al. 2008, ch. 1, and (N − 1)·η² is the Kruskal–Wallis statistic H, Kruskal
& Wallis, *J. Am. Stat. Assoc.* 47, 1952): 1 when the level alone decides the metric (it is
the same for every variant of a level), 0 when every level has the same mean rank. η² is the
largest squared correlation of the ranks with any function of the factor, so a factor with
levels in an order has η ≥ |ρ|; both lie in [0, 1] and are drawn on one chart, η without a
sign.

Figures use :class:`matplotlib.figure.Figure` (no pyplot) and are returned as PNG bytes.
"""

from __future__ import annotations

import io
import json
import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from brakewave.engines.common import STATUS
from brakewave.studies.evaluate import METRICS

__all__ = [
    "PERCENTILES",
    "exceedance",
    "factor_columns",
    "factor_sensitivity",
    "histograms_figure",
    "noise_level",
    "parameter_columns",
    "render_analysis",
    "scatter_figure",
    "sensitivity",
    "strongest",
    "summary",
    "tornado_figure",
]

#: Percentiles of every metric in ``summary.json`` [%].
PERCENTILES = (1, 5, 50, 95, 99)
_PLOTTED = ("stopping_distance", "max_compression", "max_tension", "max_deceleration", "max_jerk")
_SENSITIVITY_OF = ("stopping_distance", "max_compression")
_FIXED = {"variant", "sample", "composition", "status", "steps"}
_IDS = {"variant", "sample", "status", "steps"}
#: Numeric columns without an order: a scenario's ``seed`` names one history of its random
#: draws (the adhesion's), and seed 2 is not more of anything than seed 1. Ranked as a
#: factor (η), never as a parameter (ρ).
_UNORDERED = {"seed"}
#: Axis label and display scale of the plotted metrics (the table stays SI: N shown as kN).
_DISPLAY = {
    "stopping_distance": ("stopping distance [m]", 1.0),
    "stopping_time": ("stopping time [s]", 1.0),
    "max_compression": ("max compression [kN]", 1.0e3),
    "max_tension": ("max tension [kN]", 1.0e3),
    "max_deceleration": ("max deceleration [m/s²]", 1.0),
    "max_jerk": ("max jerk [m/s³]", 1.0),
    "max_buffer_stroke_used": ("buffer stroke used [%]", 0.01),
    "max_draw_gear_stroke_used": ("draw-gear stroke used [%]", 0.01),
}


def parameter_columns(table: pd.DataFrame) -> list[str]:
    """The varied numeric parameters of ``table`` (columns that are not metrics or ids and
    take more than one value; a ``seed`` is a factor: :func:`factor_columns`)."""
    names = [c for c in table.columns if c not in _FIXED | _UNORDERED and c not in METRICS]
    numeric = [c for c in names if pd.api.types.is_numeric_dtype(table[c])]
    return [c for c in numeric if table[c].nunique(dropna=True) > 1]


def factor_columns(table: pd.DataFrame) -> list[str]:
    """The varied factors of ``table`` without an order: non-numeric columns that take more
    than one value, the composition and a varied ``seed`` included."""
    names = [c for c in table.columns if c not in _IDS and c not in METRICS]
    factors = [c for c in names if c in _UNORDERED or not pd.api.types.is_numeric_dtype(table[c])]
    return [c for c in factors if table[c].nunique(dropna=True) > 1]


def _finite(values: pd.Series) -> np.ndarray:
    array = values.to_numpy(dtype=float, na_value=np.nan)
    return array[np.isfinite(array)]


def _statistics(values: np.ndarray) -> dict[str, Any]:
    if values.size == 0:
        return {"count": 0}
    stats: dict[str, Any] = {
        "count": int(values.size),
        "mean": float(np.mean(values)),
        "std": float(np.std(values, ddof=1)) if values.size > 1 else 0.0,
        "min": float(np.min(values)),
        "max": float(np.max(values)),
    }
    for q, v in zip(PERCENTILES, np.percentile(values, PERCENTILES), strict=True):
        stats[f"p{q}"] = float(v)
    return stats


def _counts(values: np.ndarray) -> dict[str, Any]:
    """For an index (the coupling of a peak): how often each value occurs, most frequent
    first (``{"count": 120, "values": {"1": 80, "2": 40}}``; percentiles of an index mean
    nothing)."""
    numbers, counts = np.unique(values.astype(int), return_counts=True)
    order = np.argsort(-counts, kind="stable")
    return {
        "count": int(values.size),
        "values": {str(int(numbers[k])): int(counts[k]) for k in order},
    }


_NOT_STOPPED = STATUS[1]
"""The status of a variant still moving at ``max_time``."""
_UNBOUNDED = ("stopping_distance", "stopping_time")
"""Metrics a variant that has not stopped exceeds whatever its limit."""


def exceedance(table: pd.DataFrame, limits: Mapping[str, float]) -> dict[str, dict[str, Any]]:
    """P(metric > limit) for each limit [SI], over the variants with a finite metric and, for
    the stopping distance and time, those that had not stopped at ``max_time`` (still moving,
    they exceed any limit: ``not_stopped`` of them). Failed variants are left out."""
    result = {}
    for metric, limit in limits.items():
        values = _finite(table[metric]) if metric in table else np.array([])
        moving = 0
        if metric in _UNBOUNDED and "status" in table:
            moving = int((table["status"] == _NOT_STOPPED).sum())
        count = int(values.size) + moving
        above = int(np.sum(values > limit)) + moving
        result[metric] = {
            "limit": limit,
            "probability": above / count if count else None,
            "count": count,
            "not_stopped": moving,
        }
    return result


def sensitivity(table: pd.DataFrame, metric: str) -> dict[str, float]:
    """Spearman rank correlation of ``metric`` with each varied parameter [-]."""
    ranks = {}
    target = table[metric].rank()
    for column in parameter_columns(table):
        rho = table[column].rank().corr(target)
        ranks[column] = float(rho) if rho is not None and math.isfinite(rho) else 0.0
    return ranks


def factor_sensitivity(table: pd.DataFrame, metric: str) -> dict[str, float]:
    """Correlation ratio η of the ranks of ``metric`` with each factor of
    :func:`factor_columns` [-] (module docstring), over the variants with a finite metric."""
    values = table[metric].to_numpy(dtype=float, na_value=np.nan)
    rows = table[np.isfinite(values)]
    ranks = rows[metric].rank()
    spread = float(((ranks - ranks.mean()) ** 2).sum())
    ratios = {}
    for column in factor_columns(table):
        groups = ranks.groupby(rows[column].astype(str), sort=False)
        between = float((groups.count() * (groups.mean() - ranks.mean()) ** 2).sum())
        ratios[column] = math.sqrt(between / spread) if spread > 0.0 else 0.0
    return ratios


def summary(table: pd.DataFrame, study: Any) -> dict[str, Any]:
    """Contents of ``summary.json``: counts, statistics per metric, exceedance probabilities
    and sensitivities (SI units; see :data:`~brakewave.studies.evaluate.METRICS`)."""
    statuses = table["status"].value_counts().to_dict() if "status" in table else {}
    return {
        "study": study.name,
        "study_file": study.file,
        "seed": study.seed,
        "output_step": study.output_step,
        "variants": len(table),
        "status": {str(k): int(v) for k, v in statuses.items()},
        "units": {k: v for k, v in METRICS.items() if v is not None},
        "metrics": {
            m: _statistics(_finite(table[m]))
            if METRICS[m] is not None
            else _counts(_finite(table[m]))
            for m in METRICS
            if m in table
        },
        "exceedance": exceedance(table, study.limits),
        "sensitivity": {m: sensitivity(table, m) for m in _SENSITIVITY_OF if m in table},
        "factor_sensitivity": {
            m: factor_sensitivity(table, m) for m in _SENSITIVITY_OF if m in table
        },
    }


def _png(figure: Any) -> bytes:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100)
    return buffer.getvalue()


def histograms_figure(table: pd.DataFrame, limits: Mapping[str, float]) -> Any:
    """Histograms of the main metrics, the limits as vertical lines; with several
    compositions stacked by composition (each its own population)."""
    from matplotlib.figure import Figure

    metrics = [m for m in _PLOTTED if m in table]
    figure = Figure(figsize=(4 * len(metrics), 3.2), layout="constrained")
    groups = (
        list(table.groupby("composition", sort=False))
        if "composition" in table and table["composition"].nunique() > 1
        else []
    )
    for axes, metric in zip(
        figure.subplots(1, len(metrics), squeeze=False)[0], metrics, strict=True
    ):
        label, scale = _DISPLAY[metric]
        values = _finite(table[metric]) / scale
        bins = np.histogram_bin_edges(values, bins="auto") if values.size else 10
        if groups:  # stacked by composition: one population each, as in the scatter plots
            axes.hist(
                [_finite(rows[metric]) / scale for _, rows in groups],
                bins=bins,
                stacked=True,
                alpha=0.8,
                label=[str(name) for name, _ in groups],
            )
        else:
            axes.hist(values, bins=bins, color="tab:blue", alpha=0.8)
        if metric in limits:
            axes.axvline(limits[metric] / scale, color="tab:red", linestyle="--", label="limit")
        if metric in limits or groups:
            axes.legend(fontsize="small", title="composition" if groups else None)
        axes.set_xlabel(label)
        axes.set_ylabel("variants [-]")
    return figure


_FACTOR_COLOUR = "tab:grey"
"""Colour of a factor's η bar (as in the report): no sign, neither the blue nor the red of ρ."""


def _ranked(
    numeric: Mapping[str, float], factors: Mapping[str, float], top: int
) -> list[tuple[str, float, bool]]:
    """(name, value, is a factor) of the ``top`` largest |ρ| and η, smallest first."""
    items = [(k, v, False) for k, v in numeric.items()] + [(k, v, True) for k, v in factors.items()]
    return sorted(items, key=lambda item: abs(item[1]))[-top:]


def strongest(
    content: Mapping[str, Any], metric: str, top: int = 3
) -> list[tuple[str, float, bool]]:
    """The ``top`` parameters and factors with the largest |ρ| or η for ``metric`` in a
    summary (:func:`summary`), largest first: (name, value, is a factor)."""
    numeric = content.get("sensitivity", {}).get(metric, {})
    factors = content.get("factor_sensitivity", {}).get(metric, {})
    return _ranked(numeric, factors, top)[::-1]


def noise_level(count: int) -> float:
    """|ρ| below which a rank correlation over ``count`` variants cannot be told from none
    at the 95 % level: 1.96/√(count − 1) (the large-sample standard error of Spearman's ρ
    under independence, 1/√(n − 1); Kendall & Stuart, *The Advanced Theory of Statistics*,
    vol. 2, §31.19). 1 for fewer than 3 variants."""
    return 1.0 if count < 3 else min(1.0, 1.96 / math.sqrt(count - 1))


def tornado_figure(
    sensitivities: Mapping[str, Mapping[str, float]],
    top: int = 12,
    factors: Mapping[str, Mapping[str, float]] | None = None,
    counts: Mapping[str, int] | None = None,
) -> Any:
    """Horizontal bars of the rank correlations ρ (and of the factors' correlation ratios η,
    grey, labelled "(η)"), largest magnitude on top, one panel per metric titled with it.
    With ``counts`` (variants with a value of each metric) a shaded band marks the |ρ| that
    chance alone gives (:func:`noise_level`)."""
    from matplotlib.figure import Figure

    factors = factors or {}
    counts = counts or {}
    metrics = list(dict.fromkeys([*sensitivities, *factors]))
    figure = Figure(figsize=(6 * max(len(metrics), 1), 0.35 * top + 1.5), layout="constrained")
    for axes, metric in zip(
        figure.subplots(1, max(len(metrics), 1), squeeze=False)[0], metrics, strict=False
    ):
        ranked = _ranked(sensitivities.get(metric, {}), factors.get(metric, {}), top)
        names = [f"{name} (η)" if factor else name for name, _, factor in ranked]
        values = [value for _, value, _ in ranked]
        colours = [  # as in the report
            _FACTOR_COLOUR if factor else "tab:blue" if v >= 0 else "tab:red"
            for _, v, factor in ranked
        ]
        axes.barh(range(len(values)), values, color=colours)
        axes.set_yticks(range(len(values)), names, fontsize=7)
        axes.set_xlim(-1.0, 1.0)
        axes.axvline(0.0, color="black", linewidth=0.8)
        if metric in counts:
            level = noise_level(counts[metric])
            axes.axvspan(-level, level, color="#fdf0c2", zorder=0, label="|ρ| of chance (95 %)")
            axes.legend(fontsize="x-small", loc="lower right")
        axes.set_title(metric, fontsize="medium")
        axes.set_xlabel("ρ, or η (grey) of a factor [-]" if factors.get(metric) else "ρ [-]")
    return figure


def scatter_figure(
    table: pd.DataFrame,
    sensitivities: Mapping[str, Mapping[str, float]],
    units: Mapping[str, str] | None = None,
    factors: Mapping[str, Mapping[str, float]] | None = None,
) -> Any:
    """Each metric of the sensitivity chart against its most influential parameter, one
    colour per composition; ``units`` gives the SI unit of a parameter column (``""`` for a
    fraction), shown in its axis label. A factor (``factors``: its η) is drawn as one column
    of points per level, spread sideways by a fixed jitter."""
    from matplotlib.figure import Figure

    units = units or {}
    factors = factors or {}
    metrics = [
        m
        for m in dict.fromkeys([*sensitivities, *factors])
        if _influences(m, sensitivities, factors)
    ]
    figure = Figure(figsize=(5 * max(len(metrics), 1), 4), layout="constrained")
    groups = list(table.groupby("composition", sort=False)) if "composition" in table else []
    for axes, metric in zip(
        figure.subplots(1, max(len(metrics), 1), squeeze=False)[0], metrics, strict=False
    ):
        parameter, _, factor = _ranked(sensitivities.get(metric, {}), factors.get(metric, {}), 1)[
            -1
        ]
        label, scale = _DISPLAY.get(metric, (f"{metric} [{METRICS.get(metric)}]", 1.0))
        levels = list(dict.fromkeys(table[parameter].astype(str))) if factor else []
        for name, rows in groups or [(None, table)]:
            x = rows[parameter]
            if factor:
                jitter = (
                    (rows["variant"].to_numpy() * 0.618034) % 1.0 - 0.5
                    if "variant" in rows
                    else 0.0
                )
                x = x.astype(str).map(levels.index).to_numpy() + 0.6 * jitter
            axes.scatter(x, rows[metric] / scale, s=6, alpha=0.5, label=name)
        if groups:
            axes.legend(title="composition", fontsize="small")
        if factor:
            axes.set_xticks(range(len(levels)), levels, fontsize=7)
            axes.set_xlabel(parameter)
        else:
            unit = units.get(parameter)
            axes.set_xlabel(parameter if unit is None else f"{parameter} [{unit or '-'}]")
        axes.set_ylabel(label)
    return figure


def _influences(
    metric: str,
    sensitivities: Mapping[str, Mapping[str, float]],
    factors: Mapping[str, Mapping[str, float]],
) -> bool:
    return bool(sensitivities.get(metric)) or bool(factors.get(metric))


def parameter_units(study: Any) -> dict[str, str]:
    """SI unit of each varied column of ``study``'s table (``""`` for a fraction; none for a
    field without a unit), per-item columns (``train.vehicles[3].mass``) included."""
    paths = [axis.path for axis in getattr(study, "grid", ())]
    paths += [parameter.path for parameter in getattr(study, "random", ())]
    return {
        re.escape(path.text).replace(r"\[\*\]", r"\[[0-9]+\]"): path.unit
        for path in paths
        if path.unit is not None
    }


def _units_of(columns: Sequence[str], patterns: Mapping[str, str]) -> dict[str, str]:
    return {
        column: unit
        for column in columns
        for pattern, unit in patterns.items()
        if re.fullmatch(pattern, column)
    }


def render_analysis(table: pd.DataFrame, study: Any) -> dict[str, bytes]:
    """``summary.json`` and the figures, in memory (file name → content)."""
    content = summary(table, study)
    payloads = {"summary.json": json.dumps(_jsonable(content), indent=2).encode()}
    payloads["histograms.png"] = _png(histograms_figure(table, study.limits))
    numeric, factors = content["sensitivity"], content["factor_sensitivity"]
    if any(numeric.values()) or any(factors.values()):
        counts = {
            m: content["metrics"][m].get("count", 0) for m in numeric if m in content["metrics"]
        }
        payloads["tornado.png"] = _png(tornado_figure(numeric, factors=factors, counts=counts))
        units = _units_of(list(table.columns), parameter_units(study))
        payloads["scatter.png"] = _png(scatter_figure(table, numeric, units, factors))
    return payloads


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, Sequence) and not isinstance(value, str):
        return [_jsonable(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
