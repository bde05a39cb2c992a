"""Study statistics: percentiles, exceedance and rank sensitivities of a known table."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from brakewave.studies.analysis import exceedance, render_analysis, sensitivity, summary


@pytest.fixture
def table() -> pd.DataFrame:
    x = np.linspace(0.0, 1.0, 101)
    return pd.DataFrame(
        {
            "variant": np.arange(101),
            "sample": np.arange(101),
            "friction": x,
            "noise": np.cos(37.0 * x),
            "stopping_distance": 1000.0 - 500.0 * x,
            "max_compression": 1e5 * x**2,
            "status": "train stopped",
        }
    )


def test_exceedance_and_percentiles(table) -> None:
    assert exceedance(table, {"max_compression": 0.25e5})["max_compression"]["probability"] == (
        pytest.approx(50 / 101)
    )
    study = SimpleNamespace(name="t", file="t.toml", seed=1, output_step=0.1, limits={})
    stats = summary(table, study)["metrics"]["stopping_distance"]
    assert stats["p50"] == pytest.approx(750.0) and stats["count"] == 101


def test_rank_correlation_signs(table) -> None:
    rho = sensitivity(table, "stopping_distance")
    assert rho["friction"] == pytest.approx(-1.0)
    assert sensitivity(table, "max_compression")["friction"] == pytest.approx(1.0)


def test_figures_render(table) -> None:
    study = SimpleNamespace(name="t", file="t.toml", seed=1, output_step=0.1, limits={})
    payloads = render_analysis(table, study)
    assert {"summary.json", "histograms.png", "tornado.png", "scatter.png"} <= set(payloads)
    assert payloads["tornado.png"].startswith(b"\x89PNG")
