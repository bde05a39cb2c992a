"""The reports in a real browser: headless Debian Chromium driven by Playwright.

Each report is opened from a file:// URL; every chart must have rendered with a non-zero size,
the per-coupling toggles must hide and show their traces, and the console must show no error.
A full-page screenshot is saved in the test's temporary directory.

Needs Debian's ``chromium`` (``/usr/bin/chromium``) and ``pip install playwright``; Playwright's
own browser download is never used. Without them the tests are skipped locally, but fail when
``BRAKEWAVE_REQUIRE_BROWSER=1`` (set by ``.ci/run``) so CI cannot skip them silently.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from brakewave.report import render_comparison_report, render_run_report

CHROMIUM = Path("/usr/bin/chromium")
#: Flags known to work on this machine: headless, root, closed network (python.md).
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def _missing() -> str | None:
    """Why the browser tests cannot run here (None when they can)."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed (pip install playwright)"
    if not CHROMIUM.exists():
        return f"{CHROMIUM} not found (apt-get install chromium)"
    return None


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    """A headless Chromium (one per module)."""
    reason = _missing()
    if reason:
        if os.environ.get("BRAKEWAVE_REQUIRE_BROWSER") == "1":
            pytest.fail(reason)
        pytest.skip(reason)
    from playwright.sync_api import sync_playwright

    profile = tmp_path_factory.mktemp("chromium-profile")
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile),
            executable_path=str(CHROMIUM),
            args=FLAGS,
            headless=True,
            viewport={"width": 1280, "height": 900},
        )
        yield context
        context.close()


def _open(browser, path: Path):
    """Open ``path``; returns the page and the list of console errors / page errors."""
    page = browser.new_page()
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type in ("error", "warning") else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(path.as_uri())
    page.wait_for_selector("html[data-report-ready='true']", timeout=10_000)
    return page, errors


def _assert_charts_rendered(page, expected: int) -> None:
    """Every chart SVG has a non-zero box and drawn children of non-zero size."""
    charts = page.query_selector_all("svg[data-chart]")
    assert len(charts) == expected
    for chart in charts:
        box = chart.bounding_box()
        assert box and box["width"] > 100 and box["height"] > 50, chart.get_attribute("data-chart")
        drawn = chart.evaluate(
            "svg => Array.from(svg.querySelectorAll('polyline, rect, circle'))"
            ".filter(e => { const b = e.getBBox(); return b.width > 0 || b.height > 0; }).length"
        )
        assert drawn > 0, chart.get_attribute("data-chart")


def _visible_traces(page, key: str) -> int:
    """How many traces of series ``key`` are displayed."""
    return page.evaluate(
        "k => Array.from(document.querySelectorAll(`svg [data-series='${k}']`))"
        ".filter(g => getComputedStyle(g).display !== 'none').length",
        key,
    )


def _toggle(page, scope: str, key: str) -> None:
    page.click(f"{scope} button[data-toggle='{key}']")


def test_run_report_in_chromium(browser, founding_fast, tmp_path) -> None:
    path = tmp_path / "report.html"
    path.write_text(render_run_report(founding_fast["coaches-10x30t"]), encoding="utf-8")
    page, errors = _open(browser, path)
    _assert_charts_rendered(
        page, expected=9
    )  # with the brake forces (no adhesion model) and the stroke used
    assert _visible_traces(page, "c3") == 2
    _toggle(page, "#coupling-forces", "c3")
    assert _visible_traces(page, "c3") == 0
    assert _visible_traces(page, "c4") == 2  # the others stay
    assert (
        page.get_attribute("#coupling-forces button[data-toggle='c3']", "aria-pressed") == "false"
    )
    _toggle(page, "#coupling-forces", "c3")
    assert _visible_traces(page, "c3") == 2
    page.click("#coupling-forces button[data-toggle-all='off']")
    assert sum(_visible_traces(page, f"c{j}") for j in range(1, 10)) == 0
    page.click("#coupling-forces button[data-toggle-all='on']")
    page.screenshot(path=str(tmp_path / "run_report.png"), full_page=True)
    assert (tmp_path / "run_report.png").stat().st_size > 10_000
    assert errors == []


def test_comparison_report_in_chromium(browser, founding_fast, tmp_path) -> None:
    names = ["coaches-10x30t", "loco120-9x30t"]
    html = render_comparison_report([founding_fast[n] for n in names], names)
    path = tmp_path / "comparison.html"
    path.write_text(html, encoding="utf-8")
    page, errors = _open(browser, path)
    # 2 compositions, peaks, speed, distance, 2 coupling-force charts
    _assert_charts_rendered(page, expected=7)
    assert _visible_traces(page, "s1") == 4  # peaks (2 lines), speed, distance
    page.click("section:has(svg[data-chart='speed']) button[data-toggle='s1']")
    assert _visible_traces(page, "s1") == 2  # only the peaks chart's lines remain
    page.screenshot(path=str(tmp_path / "comparison_report.png"), full_page=True)
    assert errors == []


STUDY = """
name = "browser-study"
base = "coaches-10x30t"
seed = 3
samples = 4
chunk_size = 2
output_step = "0.1 s"

[[random]]
field = "train.vehicles[*].brake.pad_friction"
distribution = "uniform"
low = 0.30
high = 0.40
per_item = false

[limits]
max_compression = "18 kN"
"""


def test_study_report_in_chromium(browser, tmp_path) -> None:
    """A real (small) study: every histogram, exceedance and sensitivity chart renders, the
    limit's exceedance probability is shown, and the console stays clean."""
    from brakewave.report import render_study_report
    from brakewave.studies import load_study, run_study, summary

    study_file = tmp_path / "study.toml"
    study_file.write_text(STUDY, encoding="utf-8")
    study = load_study(study_file)
    run = run_study(study, tmp_path / "out", workers=1)
    path = tmp_path / "study.html"
    path.write_text(render_study_report(run.table, summary(run.table, study)), encoding="utf-8")
    page, errors = _open(browser, path)
    # 8 metrics × (histogram + exceedance) + 8 sensitivity charts
    _assert_charts_rendered(page, expected=24)
    assert "P(metric &gt; limit)" in path.read_text(encoding="utf-8")
    page.screenshot(path=str(tmp_path / "study_report.png"), full_page=True)
    assert errors == []
