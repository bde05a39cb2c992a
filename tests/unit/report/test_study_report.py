"""The (provisional) study report on a synthetic results table."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from brakewave.report.charts import bar_chart
from brakewave.report.study_report import render_study_report


def _table(n: int = 500) -> pd.DataFrame:
    """A synthetic study: friction drives the stopping distance, mass the compression."""
    rng = np.random.default_rng(1)
    friction = rng.uniform(0.3, 0.4, n)
    mass = rng.uniform(28e3, 32e3, n)
    return pd.DataFrame(
        {
            "variant": np.arange(n),
            "pad_friction": friction,
            "mass": mass,
            "stopping_distance": 660.0 / friction + rng.normal(0, 5, n),
            "max_compression": 0.6 * mass + rng.normal(0, 300, n),
            "max_tension": rng.uniform(900, 1100, n),
        }
    )


def test_study_report_sections_and_charts() -> None:
    html = render_study_report(_table(), {"name": "<mc>", "seed": 3})
    for title in ("Percentiles", "Distributions and exceedance probabilities", "Sensitivity"):
        assert f"<h2>{title}</h2>" in html
    for metric in ("stopping_distance", "max_compression", "max_tension"):
        assert f'data-chart="exceed-{metric}"' in html and f'data-chart="sens-{metric}"' in html
    assert "&lt;mc&gt;" in html and "<mc>" not in html
    assert "http://" not in html and "https://" not in html


def test_sensitivity_ranks_the_driving_parameter() -> None:
    html = render_study_report(_table(), {"name": "s"})
    # stopping distance falls with friction: a strongly negative rank correlation is shown
    sens = html.split('data-chart="sens-stopping_distance"')[1].split("</svg>")[0]
    assert "pad_friction: -0.9" in sens


def _bar_widths(svg: str) -> list[float]:
    import re

    return [float(w) for w in re.findall(r'<rect x="[-0-9.]+" y="[-0-9.]+" width="([0-9.]+)"', svg)]


def test_sensitivity_bars_are_drawn_on_a_fixed_correlation_scale() -> None:
    # A weak correlation used to fill the chart as a perfect one would: the axis was
    # scaled to the largest |rho| of each chart.
    rng = np.random.default_rng(2)
    x = rng.uniform(0.0, 1.0, 400)
    table = pd.DataFrame(
        {
            "variant": np.arange(400),
            "parameter": x,
            "stopping_distance": x + rng.normal(0.0, 1.0, 400),  # rho about 0.3
            "max_compression": -x,  # rho = -1
        }
    )
    html = render_study_report(table, {"name": "s"})
    weak = html.split('data-chart="sens-stopping_distance"')[1].split("</svg>")[0]
    full = html.split('data-chart="sens-max_compression"')[1].split("</svg>")[0]
    (w_weak,), (w_full,) = _bar_widths(weak), _bar_widths(full)
    rho = table["parameter"].rank().corr(table["stopping_distance"].rank())
    assert 0.1 < rho < 0.5
    assert w_weak / w_full == pytest.approx(rho, abs=0.01)  # 0.01: the widths' rounding
    for tick in (">-1<", ">0<", ">1<"):
        assert tick in weak


def test_negative_value_label_clears_the_parameter_name() -> None:
    import re

    svg = bar_chart(["a long parameter name"], [-1.0], title="t", xlabel="x", chart_id="c", limit=1)
    name_end = float(re.search(r'<text x="([0-9.]+)"[^>]*text-anchor="end"[^>]*>a long', svg)[1])
    bar_start = float(
        re.search(r'<rect x="([0-9.]+)" y="[0-9.]+" width="[0-9.]+" height="18"', svg)[1]
    )
    assert name_end < bar_start - 40  # the value "-1.00" (about 30 px) fits between them


def test_study_cards_are_labelled_with_units() -> None:
    # The cards showed "0.1" over the raw key "output_step", without its unit.
    html = render_study_report(
        _table(50), {"study": "s", "study_file": "s.toml", "output_step": 0.1}
    )
    assert '<div class="v">0.1 s</div><div class="k">output step</div>' in html
    assert '<div class="k">study file</div>' in html


def test_a_factor_without_an_order_is_shown_with_its_correlation_ratio() -> None:
    """A brake position varied as strings was not in the sensitivity chart, and a study that
    varied only the composition said "No varied numeric parameter"."""
    table = _table(400).assign(
        composition=np.where(np.arange(400) < 200, "coaches", "loco-front"),
    )
    table["max_tension"] += np.where(table["composition"] == "loco-front", 1e4, 0.0)
    html = render_study_report(table, {"name": "s"})
    tension = html.split('data-chart="sens-max_tension"')[1].split("</svg>")[0]
    # two separated levels of 200 variants: η = √(3/4 · N²/(N² − 1)) = 0.866
    assert "composition (η): 0.866" in tension and 'fill="#7f7f7f"' in tension
    assert "correlation ratio η" in html.split('data-chart="sens-max_tension"')[1]
    only = pd.DataFrame(
        {
            "variant": np.arange(6),
            "composition": ["a", "b"] * 3,
            "stopping_distance": [1.0, 2.0] * 3,
        }
    )
    html = render_study_report(only, {"name": "s"})
    assert "No varied" not in html and "composition (η): 1.000" in html


def test_the_sensitivity_caption_gives_the_level_of_chance() -> None:
    html = render_study_report(_table(400), {"name": "s"})
    caption = html.split('data-chart="sens-stopping_distance"')[1].split("</figcaption>")[0]
    assert "over 400 variants |ρ| below 0.10 is what chance alone gives" in caption
