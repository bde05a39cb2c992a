"""``brakewave report DIR`` end to end: rebuilt from the files of ``brakewave run``."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from brakewave.cli import app


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """Output directory of one ``brakewave run``."""
    directory = tmp_path_factory.mktemp("run") / "out"
    result = CliRunner().invoke(app, ["run", "coaches-10x30t", "-o", str(directory)])
    assert result.exit_code == 0, result.output
    return directory


def test_report_from_run_directory(run_dir) -> None:
    result = CliRunner().invoke(app, ["report", str(run_dir)])
    assert result.exit_code == 0, result.output
    html = (run_dir / "report.html").read_text(encoding="utf-8")
    assert "brakewave run: coaches-10x30t" in html
    assert "https://" not in html and "http://" not in html
    assert not list(run_dir.glob(".report.html.*"))  # no temporary file left behind


def test_report_to_chosen_file(run_dir, tmp_path) -> None:
    target = tmp_path / "r.html"
    result = CliRunner().invoke(app, ["report", str(run_dir), "-o", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")


def test_not_a_run_directory_is_a_user_error(tmp_path) -> None:
    result = CliRunner().invoke(app, ["report", str(tmp_path)])
    assert result.exit_code == 2
    assert "not a brakewave run directory" in result.output
    assert not (tmp_path / "report.html").exists()


def test_missing_directory_is_a_user_error(tmp_path) -> None:
    result = CliRunner().invoke(app, ["report", str(tmp_path / "nope")])
    assert result.exit_code == 2
    assert "nope: not found" in result.output
    (tmp_path / "file").write_text("x")
    result = CliRunner().invoke(app, ["report", str(tmp_path / "file")])
    assert result.exit_code == 2
    assert "file: not a directory" in result.output


def test_run_and_compare_with_report(tmp_path) -> None:
    """``run --report`` and ``compare --report`` add report.html to their other outputs, and
    the run report equals the one rebuilt from the directory by ``report DIR``."""
    run_out = tmp_path / "run"
    result = CliRunner().invoke(app, ["run", "coaches-10x30t", "-o", str(run_out), "--report"])
    assert result.exit_code == 0, result.output
    fresh = (run_out / "report.html").read_text(encoding="utf-8")
    assert (run_out / "summary.json").exists() and "<svg" in fresh
    rebuilt = tmp_path / "rebuilt.html"
    assert CliRunner().invoke(app, ["report", str(run_out), "-o", str(rebuilt)]).exit_code == 0
    assert rebuilt.read_text(encoding="utf-8") == fresh
    compare_out = tmp_path / "compare"
    result = CliRunner().invoke(
        app, ["compare", "coaches-10x30t", "loco120-9x30t", "-o", str(compare_out), "--report"]
    )
    assert result.exit_code == 0, result.output
    html = (compare_out / "report.html").read_text(encoding="utf-8")
    assert "loco120-9x30t" in html and "coaches-10x30t" in html


def test_study_report_from_the_command_and_from_the_directory(tmp_path) -> None:
    """``study --report`` writes report.html; ``report DIR`` on a study directory rebuilds the
    same page from results.parquet and summary.json."""
    study_file = tmp_path / "study.toml"
    study_file.write_text(
        'name = "cli-study"\nbase = "coaches-10x30t"\nseed = 1\nsamples = 2\n'
        'output_step = "0.1 s"\n[[random]]\nfield = "train.vehicles[*].load"\n'
        'distribution = "uniform"\nlow = "0 t"\nhigh = "5 t"\nper_item = true\n',
        encoding="utf-8",
    )
    out = tmp_path / "out"
    args = ["study", str(study_file), "-o", str(out), "--workers", "1", "--report"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    fresh = (out / "report.html").read_text(encoding="utf-8")
    assert "brakewave study: cli-study" in fresh and "http" not in fresh
    rebuilt = tmp_path / "again.html"
    assert CliRunner().invoke(app, ["report", str(out), "-o", str(rebuilt)]).exit_code == 0
    assert rebuilt.read_text(encoding="utf-8") == fresh


@pytest.mark.parametrize("damaged", ["vehicles.parquet", "peaks.csv"])
def test_a_damaged_table_is_a_user_error(run_dir, tmp_path, damaged) -> None:
    """A garbled Parquet file gave pyarrow's traceback."""
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(run_dir, copy)
    (copy / "report.html").unlink(missing_ok=True)  # (another test may have written one)
    (copy / damaged).write_text("garbage" if damaged.endswith("parquet") else "a,b\n1,2\n")
    result = CliRunner().invoke(app, ["report", str(copy)])
    assert result.exit_code == 2, result.output
    text = " ".join(result.output.split())  # (rich wraps at the terminal's width)
    assert "unreadable results table" in text and "Traceback" not in text
    assert not (copy / "report.html").exists()


@pytest.mark.parametrize("case", ["coaches-10x30t-service", "coaches-10x30t-wsp-track"])
def test_report_of_a_run_with_a_schedule_or_a_track_field(tmp_path, case) -> None:
    """The saved scenario of these runs was refused on reading back ("no valid scenario in
    provenance"), so their directories could not be reported."""
    out = tmp_path / "run"
    assert CliRunner().invoke(app, ["run", case, "-o", str(out)]).exit_code == 0
    result = CliRunner().invoke(app, ["report", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "report.html").is_file()


def test_a_run_in_which_no_brake_acted_is_reported_without_a_warning(tmp_path) -> None:
    """``RuntimeWarning: All-NaN slice encountered`` was printed for the phase markers of a
    run whose brakes never acted (a pipe drop below the insensitivity limit)."""
    import warnings

    out = tmp_path / "run"
    case = "coaches-10x30t-service-insensitive"
    assert CliRunner().invoke(app, ["run", case, "-o", str(out)]).exit_code == 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = CliRunner().invoke(app, ["report", str(out)])
    assert result.exit_code == 0, result.output
    assert "Warning" not in result.output


def test_the_report_opens_with_the_notes_the_command_line_prints(tmp_path) -> None:
    """The command line warned that the empty wagons need 0.40 of adhesion, while the
    report said "No adhesion model: no vehicle is adhesion-limited". The notes now head the
    report (also when rebuilt from the directory), with each vehicle's adhesion demand."""
    out = tmp_path / "run"
    case = "freight-loco-15-wagons-mixed-load"
    done = CliRunner().invoke(app, ["run", case, "-o", str(out), "--report"])
    assert done.exit_code == 0, done.output
    for html in (
        (out / "report.html").read_text(),
        _rebuilt(out, tmp_path / "again.html"),
    ):
        notes = html.split('<section class="notes" id="notes">')[1].split("</section>")[0]
        assert "The friction brakes of vehicles 2–6 need up to 0.40 of wheel–rail" in notes
        assert "no vehicle is adhesion-limited" not in html
        assert "<td >more than a wet rail gives</td>" in html
    founding = tmp_path / "founding"
    CliRunner().invoke(app, ["run", "coaches-10x30t", "-o", str(founding), "--report"])
    assert 'class="notes"' not in (founding / "report.html").read_text()


def _rebuilt(directory, target) -> str:
    result = CliRunner().invoke(app, ["report", str(directory), "-o", str(target)])
    assert result.exit_code == 0, result.output
    return target.read_text()


def test_a_report_into_a_new_directory_is_written_and_below_a_file_refused(
    run_dir, tmp_path
) -> None:
    """`-o new/dir/r.html` failed with exit code 1 (an OS error) where run and study make
    their directories; below a file it is a user mistake: exit 2, one line."""
    target = tmp_path / "new" / "dir" / "r.html"
    result = CliRunner().invoke(app, ["report", str(run_dir), "-o", str(target)])
    assert result.exit_code == 0, result.output
    assert target.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    (tmp_path / "a-file").write_text("x")
    result = CliRunner().invoke(
        app, ["report", str(run_dir), "-o", str(tmp_path / "a-file" / "r.html")]
    )
    assert result.exit_code == 2
    assert "a-file: output path exists and is not a directory" in " ".join(result.output.split())


def test_a_comparison_directory_says_where_its_report_comes_from(tmp_path) -> None:
    """It said "not a brakewave run directory (missing summary.json, ...)"."""
    out = tmp_path / "cmp"
    done = CliRunner().invoke(app, ["compare", "coaches-10x30t", "coaches-10x50t", "-o", str(out)])
    assert done.exit_code == 0, done.output
    result = CliRunner().invoke(app, ["report", str(out)])
    assert result.exit_code == 2
    text = " ".join(result.output.split())
    assert "holds a comparison (comparison.csv)" in text and "--report" in text
