"""The comparison report: scenarios side by side, one toggle per scenario, escaping."""

from __future__ import annotations

import pytest

from brakewave.report import render_comparison_report


@pytest.fixture(scope="module")
def pair(founding_fast):
    """Two founding cases and their labels."""
    names = ["coaches-10x30t", "loco120-9x30t"]
    return [founding_fast[n] for n in names], names


def test_side_by_side_columns_and_sections(pair) -> None:
    results, labels = pair
    html = render_comparison_report(results, labels)
    for label in labels:
        assert f'<th class="num">{label}</th>' in html
    for title in (
        "Key figures side by side",
        "Scenarios",
        "Peak forces along the train",
        "Speed and distance of the front vehicle",
        "Coupling forces",
        "Provenance",
    ):
        assert f"<h2>{title}</h2>" in html
    assert html.count('data-chart="composition"') == 2
    assert html.count('data-chart="forces-') == 2
    assert "http://" not in html and "https://" not in html


def test_labels_are_escaped(pair) -> None:
    results, _ = pair
    html = render_comparison_report(results, ["<a>", "b&c"])
    assert "<a>" not in html and "&lt;a&gt;" in html and "b&amp;c" in html


def test_label_count_must_match(pair) -> None:
    results, labels = pair
    with pytest.raises(ValueError, match="labels"):
        render_comparison_report(results, labels[:1])
