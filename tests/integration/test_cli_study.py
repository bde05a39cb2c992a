"""``brakewave study``: output files, the summary, resume, one-line errors."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

import brakewave as bw
from brakewave.cli import app

STUDY = """
name = "cli-study"
base = "coaches-10x30t"
chunk_size = 2
[[grid]]
field = "initial_speed"
values = ["160 km/h", "200 km/h", "250 km/h"]
[[composition]]
name = "ten"
train = [{ vehicle = "coach-26m-disc", count = 10 }]
[[composition]]
name = "six"
train = [{ vehicle = "coach-26m-disc", count = 6 }]
[limits]
stopping_distance = "1500 m"
"""


def test_study_writes_table_summary_and_figures(tmp_path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(out), "--workers", "1"])
    assert result.exit_code == 0, result.output
    assert "P(stopping_distance > 1500 m)" in result.output
    lines = result.output.splitlines()
    for metric in ("stopping_distance", "stopping_time", "max_compression", "max_tension"):
        # whole names in an 80-column table, nothing cut to "…"
        assert any(line.startswith(f"  {metric} ") for line in lines), metric
    assert "…" not in result.output and max(len(line) for line in lines) <= 80
    (compression,) = [line for line in lines if line.startswith("  max_compression ")]
    assert compression.rstrip().endswith("kN")  # forces in kN: "121.7", not "121,7…"
    assert "e+0" not in result.output  # forces as 45.38, not 4.538e+04
    assert "no random draws" in result.output and "seed None" not in result.output
    # the speed drives the stopping distance (ρ); the composition (a factor: η) shows too
    influences = " ".join(result.output.split())
    assert "most influential on stopping_distance: initial_speed (ρ +0.96)" in influences
    assert "composition (η 0." in influences
    # a ρ that 6 variants cannot tell from chance (1.96/√5 = 0.88) is said to be so
    assert "within chance ±0.88)" in influences
    assert "can come from chance alone" in influences
    table = pd.read_parquet(out / "results.parquet")
    assert list(table["variant"]) == list(range(6))
    assert list(table["composition"]) == ["ten"] * 3 + ["six"] * 3
    assert table["stopping_distance"].is_monotonic_increasing is False  # two compositions
    summary = json.loads((out / "summary.json").read_text())
    assert summary["variants"] == 6 and summary["exceedance"]["stopping_distance"]["limit"] == 1500
    assert {"histograms.png", "tornado.png", "scatter.png", "results.csv"} <= {
        p.name for p in out.iterdir()
    }
    again = CliRunner().invoke(app, ["study", str(path), "-o", str(out), "--workers", "1"])
    assert again.exit_code == 0 and "0 chunks computed, 3 reused" in again.output


def test_bad_study_is_one_line_exit_2(tmp_path) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(STUDY.replace('"160 km/h"', '"160 kg"'))
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "field 'grid[1].values[1]'" in result.output
    assert not (tmp_path / "o").exists()


def test_other_study_in_directory_is_refused(tmp_path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    out = tmp_path / "out"
    assert (
        CliRunner().invoke(app, ["study", str(path), "-o", str(out), "--workers", "1"]).exit_code
        == 0
    )
    path.write_text(STUDY.replace('"250 km/h"', '"240 km/h"'))
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(out), "--workers", "1"])
    assert result.exit_code == 2 and "another study" in result.output
    assert Path(out / "results.parquet").exists()


DRAW = """
base = "coaches-10x30t"
seed = 2  # sample 0 draws a negative mass (vehicle 4)
samples = 2
[[random]]
field = "train.vehicles[*].mass"
distribution = "normal"
mean = "30 t"
std = "20 t"
per_item = true
"""


def test_an_invalid_draw_leaves_nothing_and_the_corrected_study_runs(tmp_path) -> None:
    """The draw's error was right, but study.json and chunks/ stayed behind, and the
    corrected study was then refused as "another study" in that directory."""
    path, out = tmp_path / "draw.toml", tmp_path / "out"
    path.write_text(DRAW)
    args = ["study", str(path), "-o", str(out), "--workers", "1"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2
    assert "drew an invalid train.vehicles" in " ".join(result.output.split())
    assert not out.exists()
    path.write_text(DRAW + 'low = "20 t"\nhigh = "40 t"\n')
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert len(pd.read_parquet(out / "results.parquet")) == 2


def test_failed_and_moving_variants_are_counted_and_named(tmp_path) -> None:
    path = tmp_path / "fail.toml"
    path.write_text(
        'base = "coaches-10x30t"\nlimits = { stopping_distance = "1000 m" }\n'
        '[[grid]]\nfield = "solver.max_steps"\nvalues = [100, 5000000]\n'
        '[[grid]]\nfield = "solver.max_time"\nvalues = ["20 s", "600 s"]\n'
    )
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert "P(stopping_distance > 1000 m) = 1.0000 (of 2 variants, 1 not stopped)" in text
    assert "note: 1 had not stopped at solver.max_time and 2 failed (2 step limit reached)" in text
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["exceedance"]["stopping_distance"]["not_stopped"] == 1


def test_the_peaks_couplings_are_whole_numbers_and_missing_without_a_load(tmp_path) -> None:
    """They were floats (5.0), and an EP train braking at once (no load: 3e-15 N) still named
    coupling 9 for its tension."""
    path = tmp_path / "ep.toml"
    path.write_text(
        'base = "coaches-10x30t"\n[[grid]]\nfield = "brake_command.transmission"\n'
        'values = ["pneumatic", "ep"]\n'
    )
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    table = pd.read_parquet(tmp_path / "o" / "results.parquet")
    assert str(table["max_tension_coupling"].dtype) == "Int64"
    assert table["max_tension_coupling"][0] == 7 and table["max_compression_coupling"][0] == 5
    assert pd.isna(table["max_compression_coupling"][1])
    # the peaks' times, as the run of the same scenario reports them (within a step: a
    # sample of the run's finer output may fall nearer the maximum)
    run = bw.simulate(bw.load_scenario("coaches-10x30t")).summary()
    assert table["max_tension_time"][0] == pytest.approx(run["max_tension_time"], abs=0.02)
    assert table["max_compression_time"][0] == pytest.approx(run["max_compression_time"], abs=0.02)
    assert pd.isna(table["max_compression_time"][1])  # no load, no time


def test_a_scheduler_that_cannot_be_reached_is_a_user_error(tmp_path) -> None:
    """A wrong --scheduler address gave a traceback, and a timed-out connection was
    reported as "cannot write" the output directory."""
    path = tmp_path / "s.toml"
    path.write_text(STUDY)
    out = tmp_path / "out"
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(out), "--scheduler", "nowhere"])
    message = " ".join(result.output.split())
    assert result.exit_code == 2, result.output
    assert "cannot connect to the Dask scheduler at 'nowhere'" in message
    assert "tcp://host:8786" in message and "Traceback" not in message
    assert not out.exists()


@pytest.mark.parametrize("per_item", ["true", "false"])
def test_a_draw_out_of_range_is_found_before_anything_runs(tmp_path, per_item) -> None:
    """Variant 10 of 40 drew a pad friction above 1: study.json and three finished chunks
    stayed behind ("nothing written", said the docs), and the corrected study was refused
    as another study in that directory. The extreme draws are now checked first."""
    from brakewave.studies import load_study
    from brakewave.studies.variants import check_draws

    path, out = tmp_path / "unbounded.toml", tmp_path / "out"
    path.write_text(
        'base = "coaches-10x30t"\nseed = 3\nsamples = 40\nchunk_size = 4\n[[random]]\n'
        'field = "train.vehicles[*].brake.pad_friction"\ndistribution = "normal"\n'
        f"mean = 0.9\nstd = 0.2\nper_item = {per_item}\n"
    )
    with pytest.raises(bw.ScenarioError, match="drew an invalid"):
        check_draws(load_study(path))
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(out), "--workers", "1"])
    assert result.exit_code == 2 and "truncate the distribution" in " ".join(result.output.split())
    assert not out.exists()


def test_an_invalid_combination_of_draws_leaves_nothing_behind(tmp_path) -> None:
    """Two drawn fields that must keep an order (first phase shorter than the filling time)
    can fail between their extremes: found at variant 3, after three finished chunks, which
    are removed with the manifest; the corrected study then runs in the same directory."""
    from brakewave.studies import load_study
    from brakewave.studies.variants import check_draws

    path, out = tmp_path / "cross.toml", tmp_path / "out"
    # seed 115: samples 0-2 valid, sample 3 a first phase longer than its filling, and the
    # samples of both tables' extremes valid
    text = (
        'base = "coaches-10x30t"\nseed = 115\nsamples = 6\nchunk_size = 1\n[[random]]\n'
        'field = "train.vehicles[*].distributor.first_phase_time"\ndistribution = "uniform"\n'
        'low = "1 s"\nhigh = "3 s"\nper_item = false\n[[random]]\n'
        'field = "train.vehicles[*].distributor.filling_time"\ndistribution = "uniform"\n'
        'low = "2 s"\nhigh = "4 s"\nper_item = false\n'
    )
    path.write_text(text)
    check_draws(load_study(path))  # the extremes are valid: the failure comes later
    args = ["study", str(path), "-o", str(out), "--workers", "1"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2 and "variant 3 (sample 3)" in " ".join(result.output.split())
    assert not out.exists()
    path.write_text(text.replace('low = "2 s"', 'low = "3.1 s"').replace('"4 s"', '"5 s"'))
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert len(pd.read_parquet(out / "results.parquet")) == 6


def test_the_stroke_used_is_a_study_metric_with_a_limit(tmp_path) -> None:
    """How near the buffers came to going solid was no study metric: now the largest share
    of the stroke used, equal to the run's, with a limit in per cent."""
    path = tmp_path / "stroke.toml"
    path.write_text(
        'base = "coaches-10x30t"\n[[grid]]\nfield = "train.vehicles[*].mass"\n'
        'values = ["30 t", "50 t"]\n[limits]\nmax_buffer_stroke_used = "0.4 %"\n'
    )
    result = CliRunner().invoke(app, ["study", str(path), "-o", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    table = pd.read_parquet(tmp_path / "o" / "results.parquet")
    run = bw.simulate(bw.load_scenario("coaches-10x30t")).summary()
    assert table["max_buffer_stroke_used"][0] == pytest.approx(run["max_buffer_stroke_used"])
    assert table["max_buffer_stroke_used"][1] > table["max_buffer_stroke_used"][0]
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    exceeded = summary["exceedance"]["max_buffer_stroke_used"]
    assert exceeded["limit"] == pytest.approx(0.004)
    expected = float((table["max_buffer_stroke_used"] > 0.004).mean())
    assert exceeded["probability"] == pytest.approx(expected)


def test_the_study_table_shows_forces_in_kn_and_stroke_shares_in_percent() -> None:
    """The command line shows a force limit as "150 kN" (it printed 150000 N) and the shares
    of a stroke in %, as their limits are given; every value in six characters."""
    from brakewave.commands.study import _display_unit, _statistic

    assert _display_unit("max_tension", "N") == ("kN", 1e3)
    assert _display_unit("max_draw_gear_stroke_used", "-") == ("%", 0.01)
    assert _display_unit("stopping_distance", "m") == ("m", 1.0)
    for value in (121734.0 / 1e3, 0.027612, 0.0012345, 832.2, 12345.0, 0.0, 1.01):
        assert len(_statistic(value)) <= 6, value
    assert _statistic(0.027612) == "0.0276" and _statistic(12345.0) == "12,345"
