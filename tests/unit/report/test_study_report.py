"""The (provisional) study report on a synthetic results table."""

from __future__ import annotations

import numpy as np
import pandas as pd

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
