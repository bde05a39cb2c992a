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


def test_the_peaks_couplings_are_counted_not_averaged(table) -> None:
    """A coupling number is an index: summary.json says how often each one carries the peak
    (its mean or percentiles meant nothing)."""
    table = table.assign(max_compression_coupling=[1] * 60 + [9] * 40 + [2])
    study = SimpleNamespace(name="t", file="t.toml", seed=1, output_step=0.1, limits={})
    stats = summary(table, study)["metrics"]["max_compression_coupling"]
    assert stats == {"count": 101, "values": {"1": 60, "9": 40, "2": 1}}


def test_rank_correlation_signs(table) -> None:
    rho = sensitivity(table, "stopping_distance")
    assert rho["friction"] == pytest.approx(-1.0)
    assert sensitivity(table, "max_compression")["friction"] == pytest.approx(1.0)


def test_figures_render(table) -> None:
    study = SimpleNamespace(name="t", file="t.toml", seed=1, output_step=0.1, limits={})
    payloads = render_analysis(table, study)
    assert {"summary.json", "histograms.png", "tornado.png", "scatter.png"} <= set(payloads)
    assert payloads["tornado.png"].startswith(b"\x89PNG")


def test_histograms_show_forces_in_kilonewton(table) -> None:
    from brakewave.studies.analysis import histograms_figure

    figure = histograms_figure(table, {"max_compression": 0.5e5})
    axes = {a.get_xlabel(): a for a in figure.axes}
    # in N, the ticks of a force histogram (0 … 100000) ran into each other
    force = axes["max compression [kN]"]
    assert force.get_xlim()[1] == pytest.approx(100.0, rel=0.1)
    assert force.get_lines()[0].get_xdata()[0] == pytest.approx(50.0)  # the limit, in kN
    assert "stopping distance [m]" in axes


def test_scatter_labels_units_and_compositions(table) -> None:
    from pathlib import Path

    from brakewave.studies import parse_study
    from brakewave.studies.analysis import _units_of, parameter_units, scatter_figure

    study = parse_study(
        """
base = "coaches-10x30t"
seed = 1
samples = 2
[[random]]
field = "train.vehicles[*].mass"
distribution = "uniform"
low = "30 t"
high = "40 t"
per_item = true
""",
        file="s.toml",
        directory=Path("."),
    )
    units = _units_of(["train.vehicles[10].mass", "friction"], parameter_units(study))
    assert units == {"train.vehicles[10].mass": "kg"}
    table = table.assign(composition=np.where(table["variant"] < 50, "a", "b"))
    sensitivities = {"max_compression": {"friction": 1.0}}
    (axes,) = scatter_figure(table, sensitivities, {"friction": ""}).axes
    assert axes.get_xlabel() == "friction [-]" and axes.get_ylabel() == "max compression [kN]"
    assert [t.get_text() for t in axes.get_legend().get_texts()] == ["a", "b"]


def test_tornado_colours_match_the_report(table) -> None:
    from matplotlib.colors import to_hex

    from brakewave.studies.analysis import tornado_figure

    figure = tornado_figure({"stopping_distance": {"up": 0.5, "down": -0.8}})
    bars = {to_hex(p.get_facecolor()) for p in figure.axes[0].patches}
    # the HTML report draws positive correlations blue (tab:blue), negative red (tab:red)
    heights = {round(p.get_width(), 2): to_hex(p.get_facecolor()) for p in figure.axes[0].patches}
    assert heights == {0.5: "#1f77b4", -0.8: "#d62728"} and len(bars) == 2


def test_a_variant_still_moving_exceeds_any_stopping_distance_limit() -> None:
    """P(stopping_distance > 1000 m) was 1.0 "of 1": the variant that had not stopped at
    max_time (NaN distance) was dropped, so was the failed one. Now the moving one counts as
    exceeding; the failed one still counts nowhere."""
    import pandas as pd

    from brakewave.studies.analysis import exceedance

    table = pd.DataFrame(
        {
            "status": [
                "train stopped",
                "train stopped",
                "time limit reached",
                "step limit reached",
            ],
            "stopping_distance": [900.0, 1200.0, float("nan"), float("nan")],
            "max_compression": [1e5, 2e5, 3e5, float("nan")],
        }
    )
    out = exceedance(table, {"stopping_distance": 1000.0, "max_compression": 2.5e5})
    assert out["stopping_distance"] == {
        "limit": 1000.0,
        "probability": 2 / 3,
        "count": 3,
        "not_stopped": 1,
    }
    assert out["max_compression"]["probability"] == 1 / 3  # a peak is known while moving
    assert out["max_compression"]["not_stopped"] == 0


def test_a_factor_without_an_order_gets_its_correlation_ratio() -> None:
    """A brake position or a composition (strings) was left out of the sensitivities: the
    study said nothing about the factor that mattered most. Its η of the metric's ranks is
    1 when the level decides the metric, 0 when the levels do not differ in rank, and
    (N − 1)·η² is the Kruskal–Wallis H (scipy's, with its tie correction)."""
    from scipy.stats import kruskal

    from brakewave.studies.analysis import factor_columns, factor_sensitivity

    rng = np.random.default_rng(7)
    level = np.array(["G", "P", "R"])[np.arange(90) % 3]
    noise = rng.normal(0.0, 1.0, 90)
    table = pd.DataFrame(
        {
            "variant": np.arange(90),
            "composition": np.where(np.arange(90) < 45, "a", "b"),
            "position": level,
            "same": "x",  # one value: not varied
            "stopping_distance": np.select([level == "G", level == "P"], [3.0, 1.0], 2.0),
            "max_compression": noise + (level == "R") * 1.0,
            "status": "train stopped",
        }
    )
    assert factor_columns(table) == ["composition", "position"]
    assert factor_sensitivity(table, "stopping_distance")["position"] == pytest.approx(1.0)
    eta = factor_sensitivity(table, "max_compression")["position"]
    groups = [table["max_compression"][level == g] for g in ("G", "P", "R")]
    assert (90 - 1) * eta**2 == pytest.approx(kruskal(*groups).statistic, rel=1e-12)
    assert 0.3 < eta < 0.9
    # levels with the same ranks: no influence
    balanced = table.assign(max_compression=np.tile([1.0, 2.0, 3.0, 3.0, 2.0, 1.0], 15))
    assert factor_sensitivity(balanced, "max_compression")["composition"] == pytest.approx(0.0)
    # a variant without a metric (failed) is left out, not ranked
    failed = table.assign(
        stopping_distance=np.where(np.arange(90) == 0, np.nan, 1.0 * (level == "G"))
    )
    assert factor_sensitivity(failed, "stopping_distance")["position"] == pytest.approx(1.0)


def test_a_varied_seed_is_a_factor_not_a_parameter() -> None:
    """A drawn scenario seed was ranked as a number ("most influential on max_compression:
    seed (ρ +0.33)"): seed 4 is not more of anything than seed 1. It is a factor, with the
    correlation ratio η of the metric's ranks over the seeds, as a grid axis over seeds is."""
    from brakewave.studies.analysis import (
        factor_columns,
        factor_sensitivity,
        parameter_columns,
        strongest,
    )

    n = 80
    seed = np.arange(n) % 4 + 1  # drawn or swept: integers
    x = np.linspace(0.3, 0.4, n)
    history = np.array([0.0, 3.0, 1.0, 2.0])[seed - 1]  # what each seed's history does
    table = pd.DataFrame(
        {
            "variant": np.arange(n),
            "sample": np.arange(n),
            "seed": seed,
            "friction": x,
            "stopping_distance": 2000.0 + 100.0 * seed - 1000.0 * x,  # grows with its number
            "max_compression": 1e4 * history + 1e3 * x,
            "status": "train stopped",
        }
    )
    assert parameter_columns(table) == ["friction"]
    assert factor_columns(table) == ["seed"]
    study = SimpleNamespace(name="t", file="t.toml", seed=1, output_step=0.1, limits={})
    content = summary(table, study)
    for metric in ("stopping_distance", "max_compression"):
        assert set(content["sensitivity"][metric]) == {"friction"}  # no ρ of a seed
        eta = content["factor_sensitivity"][metric]["seed"]
        assert eta == pytest.approx(factor_sensitivity(table, metric)["seed"])
    assert content["factor_sensitivity"]["max_compression"]["seed"] > 0.9
    assert strongest(content, "max_compression")[0][::2] == ("seed", True)  # shown as (η …)
    assert {"tornado.png", "scatter.png"} <= set(render_analysis(table, study))


def test_factors_appear_in_the_summary_and_the_figures() -> None:
    from matplotlib.colors import to_hex

    n = 60
    level = np.where(np.arange(n) % 2 == 0, "G", "P")
    x = np.linspace(0.3, 0.4, n)
    table = pd.DataFrame(
        {
            "variant": np.arange(n),
            "sample": np.arange(n),
            "brake_position": level,
            "friction": x,
            "stopping_distance": 2000.0 + 500.0 * (level == "G") - 1000.0 * x,
            "max_compression": 1e4 * (level == "P") + 1e3 * x,
            "status": "train stopped",
        }
    )
    study = SimpleNamespace(name="t", file="t.toml", seed=1, output_step=0.1, limits={})
    content = summary(table, study)
    assert content["factor_sensitivity"]["max_compression"]["brake_position"] == pytest.approx(
        0.866, abs=1e-3
    )  # two separated levels of 30 ranks each: η² = 3/4 · N²/(N² − 1)
    payloads = render_analysis(table, study)
    assert {"tornado.png", "scatter.png"} <= set(payloads)

    from brakewave.studies.analysis import scatter_figure, tornado_figure

    figure = tornado_figure(content["sensitivity"], factors=content["factor_sensitivity"])
    axes = figure.axes[1]  # max_compression
    labels = [t.get_text() for t in axes.get_yticklabels()]
    assert labels[-1] == "brake_position (η)"  # the largest on top
    grey = [p for p in axes.patches if to_hex(p.get_facecolor()) == "#7f7f7f"]
    assert len(grey) == 1 and grey[0].get_width() == pytest.approx(0.866, abs=1e-3)
    # the scatter plots the metric against its most influential factor, one column per level
    (_, compression) = scatter_figure(
        table, content["sensitivity"], {}, content["factor_sensitivity"]
    ).axes
    assert [t.get_text() for t in compression.get_xticklabels()] == ["G", "P"]
    assert compression.get_xlabel() == "brake_position"
    offsets = compression.collections[0].get_offsets()
    assert np.all(np.abs(offsets[:, 0] - np.round(offsets[:, 0])) <= 0.3)


def test_the_tornado_shades_what_chance_alone_gives() -> None:
    """With 40 variants |ρ| up to 0.31 is noise: the bars inside the band were read as
    influences. The band is 1.96/√(N − 1); each panel is titled with its metric (the long
    axis label was cut off)."""
    from brakewave.studies.analysis import noise_level, tornado_figure

    assert noise_level(40) == pytest.approx(1.96 / np.sqrt(39))
    assert noise_level(2) == 1.0
    figure = tornado_figure(
        {"stopping_distance": {"a": 0.2, "b": -0.6}, "max_compression": {"a": 0.1}},
        counts={"stopping_distance": 40, "max_compression": 40},
    )
    first = figure.axes[0]
    band = [p for p in first.patches if p.get_label() == "|ρ| of chance (95 %)"]
    assert len(band) == 1
    left, width = band[0].get_x(), band[0].get_width()
    assert (left, left + width) == pytest.approx((-noise_level(40), noise_level(40)))
    assert [a.get_title() for a in figure.axes] == ["stopping_distance", "max_compression"]


def test_histograms_stack_the_compositions(table) -> None:
    """Two compositions pooled into one histogram looked bimodal with nothing to say why."""
    from brakewave.studies.analysis import histograms_figure

    mixed = table.assign(composition=np.where(table["variant"] < 50, "coaches", "loco-front"))
    axes = {a.get_xlabel(): a for a in histograms_figure(mixed, {}).axes}
    distance = axes["stopping distance [m]"]
    legend = [t.get_text() for t in distance.get_legend().get_texts()]
    assert legend == ["coaches", "loco-front"]
    heights = sum(p.get_height() for p in distance.patches)
    assert heights == pytest.approx(101)  # every variant counted once, stacked
    plain = {a.get_xlabel(): a for a in histograms_figure(table, {}).axes}
    assert plain["stopping distance [m]"].get_legend() is None
