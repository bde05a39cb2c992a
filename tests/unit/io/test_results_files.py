"""Tests of brakewave.io.results_files on a small synthetic result (no simulation needed)."""

from __future__ import annotations

import json
import os
import stat
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from numpy.testing import assert_allclose

from brakewave.io import results_files as rf

RUN_FILES = {
    "vehicles.csv",
    "couplings.csv",
    "vehicles.parquet",
    "couplings.parquet",
    "summary.json",
    "peaks.csv",
}


@dataclass
class FakeResult:
    """What results_files reads from brakewave.results.Result, with synthetic values."""

    name: str = "fake-3"
    peak: float = 2.0e5  # [N]
    metrics: SimpleNamespace = field(init=False)

    def __post_init__(self) -> None:
        self.metrics = SimpleNamespace(
            max_compression=np.array([self.peak, 0.5 * self.peak]),
            max_compression_time=np.array([1.0, 1.5]),
            max_tension=np.array([1.0e4, 3.0e4]),
            max_tension_time=np.array([4.0, 4.5]),
            max_compression_deflection=np.array([0.01, 0.005]),
            max_tension_deflection=np.array([0.002, 0.004]),
            buffer_stroke_used=np.array([0.01, 0.005]) / 0.22,
            draw_gear_stroke_used=np.array([0.002, 0.004]) / 0.15,
        )

    def to_dataframe(self, table: str = "vehicles") -> pd.DataFrame:
        time = np.repeat([0.0, 0.5], 3 if table == "vehicles" else 2)
        if table == "vehicles":
            return pd.DataFrame(
                {"time": time, "vehicle": [1, 2, 3] * 2, "speed": np.linspace(50, 40, 6)}
            )
        return pd.DataFrame(
            {"time": time, "coupling": [1, 2] * 2, "coupling_force": [0.0, 0.0, 1e5, -2e4]}
        )

    def summary(self) -> dict:
        return {
            "stopping_distance": np.float64(1234.5),
            "max_compression": self.peak,
            "max_compression_coupling": np.int64(1),
            "max_tension_time": float("nan"),
            "provenance": {"engine": "fast", "scenario": {"name": self.name}},
        }


def test_atomic_write_replaces_and_leaves_no_temporary(tmp_path) -> None:
    target = tmp_path / "a.txt"
    target.write_text("old")
    rf.atomic_write(target, lambda f: f.write(b"new"))
    assert target.read_text() == "new"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_atomic_write_failure_keeps_old_content(tmp_path) -> None:
    target = tmp_path / "a.txt"
    target.write_text("old")

    def broken(file) -> None:
        file.write(b"half")
        raise RuntimeError("disk on fire")

    with pytest.raises(RuntimeError, match="disk on fire"):
        rf.atomic_write(target, broken)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_write_run_outputs_files_parse(tmp_path) -> None:
    paths = rf.write_run_outputs(FakeResult(), tmp_path / "run")
    assert {p.name for p in paths} == RUN_FILES
    assert {p.name for p in (tmp_path / "run").iterdir()} == RUN_FILES
    vehicles = pd.read_csv(tmp_path / "run" / "vehicles.csv")
    pd.testing.assert_frame_equal(vehicles, FakeResult().to_dataframe("vehicles"))
    couplings = pd.read_parquet(tmp_path / "run" / "couplings.parquet")
    pd.testing.assert_frame_equal(couplings, FakeResult().to_dataframe("couplings"))
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["stopping_distance"] == 1234.5
    assert summary["max_compression_coupling"] == 1
    assert summary["max_tension_time"] is None  # strict JSON: NaN -> null


def test_peaks_csv(tmp_path) -> None:
    rf.write_run_outputs(FakeResult(), tmp_path)
    peaks = pd.read_csv(tmp_path / "peaks.csv")
    assert tuple(peaks.columns) == rf.PEAK_COLUMNS
    assert peaks["coupling"].tolist() == [1, 2]
    assert_allclose(peaks["max_compression"], [2.0e5, 1.0e5], rtol=0, atol=0)
    assert_allclose(peaks["max_tension_time"], [4.0, 4.5], rtol=0, atol=0)


def test_nothing_written_when_rendering_fails(tmp_path) -> None:
    class Broken(FakeResult):
        def summary(self) -> dict:
            raise RuntimeError("no summary")

    with pytest.raises(RuntimeError):
        rf.write_run_outputs(Broken(), tmp_path / "run")
    assert not (tmp_path / "run").exists()


def test_write_comparison_one_row_per_scenario_and_coupling(tmp_path) -> None:
    results = [FakeResult("a", 1.0e5), FakeResult("b", 3.0e5)]
    [path] = rf.write_comparison(results, ["uniform", "loco"], tmp_path)
    table = pd.read_csv(path)
    assert path.name == "comparison.csv"
    assert list(table.columns) == ["scenario", *rf.PEAK_COLUMNS]
    assert table["scenario"].tolist() == ["uniform", "uniform", "loco", "loco"]
    assert_allclose(table["max_compression"], [1e5, 5e4, 3e5, 1.5e5], rtol=0, atol=0)
    with pytest.raises(ValueError, match="labels"):
        rf.write_comparison(results, ["one"], tmp_path)


def test_real_result_round_trip(tmp_path) -> None:
    import brakewave

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))
    rf.write_run_outputs(result, tmp_path)
    for table in ("vehicles", "couplings"):
        expected = result.to_dataframe(table=table)
        parquet = pd.read_parquet(tmp_path / f"{table}.parquet")
        pd.testing.assert_frame_equal(parquet, expected, check_exact=True)
        # CSV is written at full precision (shortest repr) and reads back exactly
        csv = pd.read_csv(tmp_path / f"{table}.csv")
        pd.testing.assert_frame_equal(csv, expected, check_exact=True)
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "peaks.csv"), result.peaks_dataframe())
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["provenance"]["engine"] == result.engine
    assert_allclose(summary["stopping_distance"], result.metrics.stopping_distance, rtol=0)


def test_atomic_write_gives_the_files_the_usual_permissions(tmp_path) -> None:
    """Files are readable as ``open()`` would create them under the umask, not private like the
    temporary file they are written through."""
    mask = os.umask(0o022)
    os.umask(mask)
    target = tmp_path / "summary.json"
    rf.atomic_write(target, lambda f: f.write(b"{}"))
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~mask != 0o600


def test_write_payloads_into_a_file_says_so(tmp_path) -> None:
    existing = tmp_path / "results"
    existing.write_text("not a directory")
    for target in (existing, existing / "sub"):
        with pytest.raises(NotADirectoryError, match="results is a file, not a directory"):
            rf.write_payloads(target, {"a.txt": b"x"})
    assert existing.read_text() == "not a directory"
