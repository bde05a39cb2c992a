"""The report of a study (Monte Carlo or parameter sweep): distributions, percentiles,
exceedance probabilities and a sensitivity chart.

The input is the tidy results table of :mod:`brakewave.studies` (one row per variant:
``variant``, the varied parameters, the metrics of
:data:`brakewave.studies.evaluate.METRICS` and ``status``) and its ``summary.json`` contents
(:func:`brakewave.studies.summary`), whose exceedance probabilities are shown as given.

Sensitivity is Spearman's rank correlation between each numeric parameter and each metric
(robust to monotonic non-linearity; no extra dependency), and for a factor without an order
(a brake position, the composition) the correlation ratio η of the metric's ranks over its
levels, drawn grey: both as in :mod:`brakewave.studies.analysis`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from brakewave.report.charts import Series, bar_chart, figure, line_chart, palette
from brakewave.report.html import card, cards, esc, fmt, page, section
from brakewave.report.html import table as html_table

__all__ = ["METRICS", "render_study_report"]

#: Metric columns known to the report: name → (display label, display scale, unit).
METRICS = {
    "stopping_distance": ("stopping distance", 1.0, "m"),
    "stopping_time": ("stopping time", 1.0, "s"),
    "max_compression": ("max compression", 1.0e3, "kN"),
    "max_tension": ("max tension", 1.0e3, "kN"),
    "max_deceleration": ("max deceleration", 1.0, "m/s²"),
    "max_jerk": ("max jerk", 1.0, "m/s³"),
    "max_buffer_stroke_used": ("buffer stroke used", 0.01, "%"),
    "max_draw_gear_stroke_used": ("draw-gear stroke used", 0.01, "%"),
}
PERCENTILES = (1, 5, 10, 50, 90, 95, 99)  # [%]
_FACTOR = "#7f7f7f"  # matplotlib's tab:grey, the factors' bars in tornado.png
#: Card labels and units of the key figures of ``summary.json`` (others shown by their key).
_CARDS = {"study_file": ("study file", ""), "output_step": ("output step", " s")}


def _split(frame: pd.DataFrame) -> tuple[list[str], list[str]]:
    """(metric columns, numeric parameter columns) of a study table (factors without an
    order: :func:`brakewave.studies.analysis.factor_columns`)."""
    from brakewave.studies.evaluate import METRICS as STUDY_METRICS

    metrics = [c for c in METRICS if c in frame.columns]
    params = [
        c
        for c in frame.columns
        if c not in METRICS
        and c not in STUDY_METRICS
        and pd.api.types.is_numeric_dtype(frame[c])
        and frame[c].nunique() > 1
        and c not in ("variant", "seed", "sample", "steps")
    ]
    return metrics, params


def percentile_table(frame: pd.DataFrame, metrics: list[str]) -> str:
    """Mean, standard deviation and percentiles of every metric (display units)."""
    header = ["metric", "mean", "std", *(f"P{p}" for p in PERCENTILES)]
    rows = []
    for m in metrics:
        label, scale, unit = METRICS[m]
        v = frame[m].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        q = np.percentile(v, PERCENTILES) if v.size else [np.nan] * len(PERCENTILES)
        rows.append(
            [f"{label} [{unit}]", *(fmt(x, ",.2f", scale) for x in (v.mean(), v.std(), *q))]
        )
    return html_table(header, rows, [False] + [True] * (len(header) - 1))


def exceedance_chart(frame: pd.DataFrame, metric: str) -> str:
    """P(metric > x) against x, the empirical complementary distribution."""
    label, scale, unit = METRICS[metric]
    v = np.sort(
        frame[metric].to_numpy(dtype=float)[np.isfinite(frame[metric].to_numpy(dtype=float))]
    )
    p = 1.0 - np.arange(1, v.size + 1) / v.size
    series = [Series(metric, label, v / scale, p * 100.0, palette(1)[0])]
    svg = line_chart(
        series,
        title=f"Exceedance: {label}",
        chart_id=f"exceed-{metric}",
        xlabel=f"{label} [{unit}]",
        ylabel="probability of exceeding [%]",
        zero=True,
    )
    return figure(svg, f"Share of the variants whose {label} exceeds the value on the x axis.")


def histogram_chart(frame: pd.DataFrame, metric: str, bins: int = 30) -> str:
    """Distribution of ``metric`` as a step histogram (share of variants per bin)."""
    label, scale, unit = METRICS[metric]
    v = frame[metric].to_numpy(dtype=float) / scale
    counts, edges = np.histogram(v[np.isfinite(v)], bins=bins)
    x = np.repeat(edges, 2)[1:-1]
    y = np.repeat(100.0 * counts / max(counts.sum(), 1), 2)
    series = [Series(metric, label, x, y, palette(2)[1])]
    svg = line_chart(
        series,
        title=f"Distribution: {label}",
        chart_id=f"hist-{metric}",
        xlabel=f"{label} [{unit}]",
        ylabel="share of variants [%]",
        zero=True,
    )
    return figure(svg, f"Histogram of the {label} over {v.size} variants.")


def sensitivity_chart(frame: pd.DataFrame, metric: str, params: list[str]) -> str:
    """Spearman rank correlation of each numeric parameter ``params`` with ``metric``, and
    the correlation ratio η of each factor without an order (grey, labelled "(η)")."""
    from brakewave.studies.analysis import factor_sensitivity, noise_level

    ranks = frame[[*params, metric]].rank()
    rho = [float(ranks[p].corr(ranks[metric])) for p in params]
    eta = factor_sensitivity(frame, metric)
    svg = bar_chart(
        [*params, *(f"{name} (η)" for name in eta)],
        [*rho, *eta.values()],
        title=f"Sensitivity: {METRICS[metric][0]}",
        chart_id=f"sens-{metric}",
        xlabel="Spearman rank correlation ρ; correlation ratio η [-]"
        if eta
        else ("Spearman rank correlation [-]"),
        limit=1.0,
        colours=[None] * len(params) + [_FACTOR] * len(eta),
    )
    count = int(np.isfinite(frame[metric].to_numpy(dtype=float, na_value=np.nan)).sum())
    caption = (
        f"Rank correlation of every varied parameter with the {METRICS[metric][0]}; over "
        f"{count:,} variants |ρ| below {noise_level(count):.2f} is what chance alone gives "
        "(95 %)."
    )
    if eta:
        caption += (
            " Grey: the correlation ratio η of a factor without an order (0: no influence on"
            " the metric's rank, 1: its level alone decides it)."
        )
    return figure(svg, caption)


def exceedance_table(summary: dict[str, Any]) -> str:
    """P(metric > limit) for the limits of the study file (``summary["exceedance"]``)."""
    rows = []
    for metric, item in summary.get("exceedance", {}).items():
        label, scale, unit = METRICS.get(metric, (metric, 1.0, ""))
        probability = item.get("probability")
        shown = "n/a" if probability is None else f"{probability:.4f}"
        rows.append([label, fmt(item["limit"], ",.4g", scale, unit), shown])
    if not rows:
        return "<p>The study file sets no limits.</p>"
    return html_table(["metric", "limit", "P(metric > limit)"], rows, [False, True, True])


def render_study_report(table: pd.DataFrame, summary: dict[str, Any]) -> str:
    """The HTML report of a study from its tidy results table (one row per variant) and its
    summary (``name`` and any other key figures; shown as given)."""
    metrics, params = _split(table)
    name = str(summary.get("name", summary.get("study", "study")))
    figures = "".join(
        f'<h3>{esc(METRICS[m][0])}</h3><div class="grid2">{histogram_chart(table, m)}'
        f"{exceedance_chart(table, m)}</div>"
        for m in metrics
    )
    from brakewave.studies.analysis import factor_columns

    varied = len(params) + len(factor_columns(table))
    sens = (
        "".join(sensitivity_chart(table, m, params) for m in metrics)
        if varied
        else ("<p>No varied parameter.</p>")
    )
    items = [card("variants", f"{len(table):,d}"), card("varied parameters", str(varied))]
    items += [
        card(_CARDS.get(k, (k, ""))[0], f"{v}{_CARDS.get(k, (k, ''))[1]}")
        for k, v in summary.items()
        if k not in ("name", "variants") and np.isscalar(v)
    ]
    sections = [
        section("Study", cards(items)),
        section("Percentiles", percentile_table(table, metrics)),
        section("Exceedance of the study's limits", exceedance_table(summary)),
        section("Distributions and exceedance probabilities", figures),
        section("Sensitivity", sens),
    ]
    return page(
        f"brakewave study: {name}",
        "Distributions of the metrics over all variants.",
        sections,
        footer="brakewave study report",
    )
