"""The ``brakewave`` command end to end: exit codes, output files, one-line errors.

Kept few: each simulation costs about a second (plus the numba compile on the first one).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

import brakewave
from brakewave.cli import app
from brakewave.errors import IntegrationError

RUN_FILES = {
    "vehicles.csv",
    "couplings.csv",
    "vehicles.parquet",
    "couplings.parquet",
    "summary.json",
    "peaks.csv",
    "coupling_forces.png",
    "coupling_forces_onset.png",
    "peak_forces.png",
    "coupling_travel.png",
    "speed.png",
    "brake_cylinder_pressure.png",
    "brake_forces.png",
    "braking_curve.png",
    "acceleration.png",
}
CASES = ("coaches-10x30t", "coaches-10x50t", "loco120-9x30t", "loco120-9x50t")


@pytest.fixture
def runner(tmp_path, monkeypatch) -> CliRunner:
    """A runner working in an empty temporary directory (so default outputs land there)."""
    monkeypatch.chdir(tmp_path)
    return CliRunner()


def _bad_scenario(tmp_path: Path) -> Path:
    """The founding case with a negative vehicle mass."""
    source = Path(brakewave.__file__).parent / "library" / "cases" / "coaches-10x30t.toml"
    text = source.read_text().replace('mass = "30 t"', 'mass = "-30 t"')
    assert '"-30 t"' in text
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


def test_version_and_light_import() -> None:
    # --version through the console-script entry point; the CLI module must not pull in
    # matplotlib or pandas at import time (so `brakewave --help` starts fast)
    code = (
        "import sys; import brakewave.cli as c; "
        "print(sorted(m for m in ('matplotlib', 'pandas') if m in sys.modules)); "
        "sys.argv = ['brakewave', '--version']; c.main()"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "[]"
    assert lines[1].startswith("brakewave ")


def test_run_default_case_writes_everything(runner) -> None:
    outcome = runner.invoke(app, ["run"])
    assert outcome.exit_code == 0, outcome.output
    directory = Path("brakewave-output") / "coaches-10x30t"
    assert {p.name for p in directory.iterdir()} == RUN_FILES
    assert "stopping distance" in outcome.stdout
    assert "train mass" in outcome.stdout and "300.0" in outcome.stdout  # 10 × 30 t
    assert "mean deceleration" in outcome.stdout
    assert str(directory) in outcome.stdout
    summary = json.loads((directory / "summary.json").read_text())
    assert summary["stopping_distance"] > 0
    assert summary["provenance"]["engine"] == "fast"
    peaks = pd.read_csv(directory / "peaks.csv")
    assert peaks["coupling"].tolist() == list(range(1, 10))
    vehicles = pd.read_parquet(directory / "vehicles.parquet")
    assert set(vehicles["vehicle"]) == set(range(1, 11))
    assert "slide events" not in outcome.stdout  # no WSP, no adhesion: no adhesion rows
    assert summary["slide_events_per_vehicle"] == [0] * 10
    shown = " ".join(outcome.stdout.split())
    share = 100.0 * summary["max_buffer_stroke_used"]
    assert f"buffer stroke used │ {share:.3g} │ % (max)" in shown


def test_run_wsp_case_reports_slides_and_adhesion_per_vehicle(runner) -> None:
    outcome = runner.invoke(app, ["run", "coaches-10x30t-wsp", "-o", "wsp"])
    assert outcome.exit_code == 0, outcome.output
    summary = json.loads(Path("wsp", "summary.json").read_text())
    slides = summary["slide_events_per_vehicle"]
    used = summary["max_adhesion_used_per_vehicle"]
    assert len(slides) == len(used) == 10
    assert summary["slide_events"] == sum(slides) > 0
    assert summary["max_adhesion_used"] == max(used)
    most = slides.index(max(slides)) + 1
    largest = used.index(max(used)) + 1
    lines = {
        line.split("│")[1].strip(): line for line in outcome.stdout.splitlines() if "│" in line
    }
    assert f"{sum(slides)}" in lines["slide events"]
    assert f"most in vehicle {most}: {max(slides)}" in lines["slide events"]
    assert f"{max(used):.3f}" in lines["max adhesion used"]
    assert f"(vehicle {largest})" in lines["max adhesion used"]


def test_compare_two_cases(runner, tmp_path) -> None:
    outcome = runner.invoke(app, ["compare", "coaches-10x30t", "loco120-9x30t", "-o", "cmp"])
    assert outcome.exit_code == 0, outcome.output
    table = pd.read_csv(tmp_path / "cmp" / "comparison.csv")
    assert table.groupby("scenario").size().to_dict() == {"coaches-10x30t": 9, "loco120-9x30t": 9}
    assert (tmp_path / "cmp" / "comparison_peaks.png").stat().st_size > 0
    assert (tmp_path / "cmp" / "comparison_braking_curves.png").stat().st_size > 0
    assert "loco120-9x30t" in outcome.stdout


def test_cases_lists_the_packaged_cases(runner) -> None:
    outcome = runner.invoke(app, ["cases"])
    assert outcome.exit_code == 0, outcome.output
    for name in CASES:
        assert name in outcome.stdout


@pytest.mark.parametrize(
    "arguments",
    [
        ["run", "BAD"],
        ["run", "no-such-file.toml"],
        ["run", "--engine", "warp"],
        ["run", "--tolerance", "-1"],
        ["run", "--tolerance", "2"],
        ["compare", "coaches-10x30t"],
    ],
    ids=[
        "bad-scenario",
        "missing-file",
        "bad-engine",
        "bad-tolerance",
        "tolerance-too-loose",
        "compare-one",
    ],
)
def test_user_mistake_one_line_exit_2_nothing_created(runner, tmp_path, arguments) -> None:
    bad = _bad_scenario(tmp_path)
    arguments = [str(bad) if a == "BAD" else a for a in arguments]
    outcome = runner.invoke(app, arguments)
    assert outcome.exit_code == 2, outcome.output
    lines = outcome.stderr.splitlines()
    assert len(lines) == 1, outcome.stderr
    assert lines[0].startswith("error: ")
    assert "Traceback" not in outcome.output
    assert outcome.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]  # nothing created
    if arguments[1] == str(bad):
        assert "bad.toml" in lines[0]
        assert "mass" in lines[0]
    if (
        arguments[1] == "--tolerance"
    ):  # the range, as solver.tolerance's ("2 ... field 'tolerance'")
        assert "'--tolerance'" in lines[0] and "valid: above 1e-12 and at most 1e-2" in lines[0]


def test_integration_error_exit_1(runner, tmp_path, monkeypatch) -> None:
    def failing(*args, **kwargs):
        raise IntegrationError("step size collapsed", time=1.25, location="coupling 3")

    monkeypatch.setattr(brakewave, "simulate", failing)
    outcome = runner.invoke(app, ["run"])
    assert outcome.exit_code == 1, outcome.output
    assert outcome.stderr.strip() == (
        "error: coaches-10x30t: step size collapsed at t = 1.25 s at coupling 3"
    )
    assert list(tmp_path.iterdir()) == []


def test_an_output_place_that_cannot_be_written_is_found_before_the_run(
    runner, tmp_path, monkeypatch
) -> None:
    """Exit 2 with one line, nothing simulated or printed: a file among the parents, or a
    directory the process may not write into (read-only file system, permissions)."""
    (tmp_path / "afile").write_text("x")
    simulated = []
    monkeypatch.setattr(brakewave, "simulate", lambda *a, **k: simulated.append(1))
    outcome = runner.invoke(app, ["run", "-o", "afile/sub"])
    assert outcome.exit_code == 2 and outcome.stdout == ""
    assert (
        outcome.stderr.strip() == "error: afile/sub: output path lies below afile, which is a file"
    )
    (tmp_path / "locked").mkdir()
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, m: Path(p).name != "locked" and real_access(p, m))
    outcome = runner.invoke(app, ["run", "-o", "locked/out"])
    assert outcome.exit_code == 2 and outcome.stdout == ""
    assert "cannot write into locked (no permission or read-only)" in outcome.stderr
    assert simulated == []


def test_an_unwritable_place_that_permissions_allow_is_found_before_the_run(
    runner, monkeypatch
) -> None:
    """/proc grants root every permission bit but takes no new file: a trial file finds it,
    so the run does not start (it failed after the run with exit 1 before)."""
    if not Path("/proc/self").is_dir() or not os.access("/proc", os.W_OK):
        pytest.skip("needs Linux /proc and a process that permission bits let write there (root)")
    simulated = []
    monkeypatch.setattr(brakewave, "simulate", lambda *a, **k: simulated.append(1))
    outcome = runner.invoke(app, ["run", "-o", "/proc/brakewave-out"])
    assert outcome.exit_code == 2 and outcome.stdout == ""
    assert "cannot write into /proc (no permission or read-only)" in outcome.stderr
    assert simulated == []


def test_a_report_of_an_earlier_run_is_pointed_out(runner, tmp_path) -> None:
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "report.html").write_text("<html>older run</html>")
    outcome = runner.invoke(app, ["run", "-o", "out"])
    assert outcome.exit_code == 0, outcome.output
    assert "out/report.html is from an earlier run" in " ".join(outcome.stderr.split())


def test_a_single_vehicle_has_no_couplings_in_the_table(runner, tmp_path) -> None:
    single = tmp_path / "one.toml"
    single.write_text('initial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n')
    outcome = runner.invoke(app, ["run", str(single), "-o", "out"])
    assert outcome.exit_code == 0, outcome.output
    assert "kN (no couplings)" in outcome.stdout and "None" not in outcome.stdout


def test_report_of_a_missing_directory_says_not_found(runner) -> None:
    outcome = runner.invoke(app, ["report", "no-such-run"])
    assert outcome.exit_code == 2
    assert outcome.stderr.strip() == "error: no-such-run: not found"


@pytest.mark.parametrize(
    ("command", "default"),
    [
        ("run", "brakewave-output/NAME"),
        ("study", "brakewave-output/NAME"),
        ("study", "all cores"),
        ("report", "DIRECTORY/report.html"),
    ],
)
def test_help_shows_the_defaults_of_the_output_options(runner, command, default) -> None:
    # a "[default: ...]" written into the help text is eaten as rich markup
    outcome = runner.invoke(app, [command, "--help"])
    assert outcome.exit_code == 0, outcome.output
    assert default in " ".join(outcome.stdout.split())


def test_a_train_still_moving_at_max_time_is_pointed_out(runner, tmp_path) -> None:
    short = tmp_path / "short.toml"
    short.write_text(
        'initial_speed = "250 km/h"\n[solver]\nmax_time = "5 s"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 2\n'
    )
    outcome = runner.invoke(app, ["run", str(short), "-o", "out"])
    assert outcome.exit_code == 0, outcome.output
    note = " ".join(outcome.stderr.split())
    assert "note: short had not stopped at solver.max_time = 5 s" in note
    assert "raise max_time: in the [solver] table of the scenario file" in note
    done = runner.invoke(app, ["run", "-o", "founding"])
    assert done.exit_code == 0 and "had not stopped" not in done.stderr


def test_the_step_limit_names_the_setting_to_raise(runner, tmp_path) -> None:
    few = tmp_path / "few.toml"
    few.write_text(
        'initial_speed = "250 km/h"\n[solver]\nmax_steps = 100\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 10\n'
    )
    outcome = runner.invoke(app, ["run", str(few), "-o", "out"])
    assert outcome.exit_code == 1, outcome.output
    lines = outcome.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {few}: step limit reached at t = ")
    assert "(solver.max_steps = 100: raise max_steps in the [solver] table" in lines[0]
    assert not (tmp_path / "out").exists()


def test_couplings_gone_solid_are_named(monkeypatch) -> None:
    """The 5.2 km train of 200 coaches braked from the front runs in until its buffers go
    solid (peaks of about 9 MN): the run says where, as ranges of couplings (the note of
    ``brakewave run`` and ``compare``, called here on the result: the whole command would
    spend most of its time drawing 200 vehicles)."""
    import io

    from rich.console import Console

    from brakewave import cli
    from brakewave.io.scenario_file import parse_scenario

    text = (
        'name = "coaches-200"\ninitial_speed = "250 km/h"\nrunning_resistance = false\n'
        '[brake_command]\nkind = "emergency"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 200\nmass = "30 t"\n'
        '[solver]\nmax_time = "120 s"\n'
    )
    result = brakewave.simulate(parse_scenario(text, file="long.toml"))
    summary = result.summary()
    assert summary["couplings_solid_in_compression"] == list(range(21, 200))
    assert summary["couplings_solid_in_tension"] == list(range(21, 175))
    buffer = io.StringIO()
    monkeypatch.setattr(cli, "stderr", Console(file=buffer, width=200))
    cli._note_run(result)
    note = buffer.getvalue()
    assert "the buffers went solid (beyond their stroke) at couplings 21–199" in note
    assert "the draw gear went solid (beyond their stroke) at couplings 21–174" in note
    buffer.truncate(0)
    cli._note_run(brakewave.simulate("coaches-10x30t"))
    assert buffer.getvalue().strip("\x00") == ""
    from brakewave.results import ranges  # what names the couplings (the CLI's copy is gone)

    assert ranges([1, 2, 3, 7, 9, 10]) == "1–3, 7, 9–10"


def test_a_train_freed_after_its_standstill_is_pointed_out(runner, tmp_path) -> None:
    """Stopped on +30 ‰ and released at 40 s, the train rolls away: raising max_time would
    not help, and the note says what happened instead."""
    (tmp_path / "roll.toml").write_text(
        'initial_speed = "40 km/h"\nrunning_resistance = true\n'
        "[track]\ngradient = 0.03\n"
        '[brake_command]\nkind = "schedule"\n'
        '[[brake_command.schedule]]\ntime = "0 s"\naction = "service"\nreduction = "1.5 bar"\n'
        '[[brake_command.schedule]]\ntime = "40 s"\naction = "release"\n'
        '[solver]\nmax_time = "80 s"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 3\n'
    )
    outcome = runner.invoke(app, ["run", "roll.toml", "-o", "out"])
    assert outcome.exit_code == 0, outcome.output
    note = " ".join(outcome.stderr.split())
    assert "was moving again at solver.max_time = 80 s (vehicles 1–3) after each" in note
    assert "A later command released the brakes." in note
    assert "raise max_time" not in note


def test_an_unbraked_vehicle_without_resistance_is_named_as_the_one_nothing_holds(
    runner, tmp_path
) -> None:
    """An unbraked locomotive with running resistance off (the founding cases' setting) has
    nothing to hold it at standstill; the note names it and says what would, instead of
    blaming a later command the scenario does not have."""
    (tmp_path / "free.toml").write_text(
        'initial_speed = "60 km/h"\nrunning_resistance = false\n'
        '[solver]\nmax_time = "60 s"\n'
        '[vehicles.loco-nobrake]\nextends = "loco-6axle-120t-disc"\nbrake = "none"\n'
        '[[train]]\nvehicle = "loco-nobrake"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 3\n'
    )
    outcome = runner.invoke(app, ["run", "free.toml", "-o", "out"])
    assert outcome.exit_code == 0, outcome.output
    note = " ".join(outcome.stderr.split())
    assert "(vehicle 1) after each of its vehicles had stopped" in note
    assert "Vehicle 1 has neither a brake nor running resistance" in note
    assert "later command" not in note


def test_figures_drawn_in_forked_processes_are_those_drawn_here() -> None:
    """``brakewave run`` draws its figures in two forked processes while it writes the tables
    (the 5 s budget of a run from a fresh shell); every file is the same, byte for byte, as
    when everything is drawn in one process. Run in a fresh interpreter, where no other
    thread runs (the test session may have some, and then the command draws in order)."""
    code = """
import sys
import brakewave
from brakewave import cli
result = brakewave.simulate("coaches-10x30t")
serial = cli._render(result)
with cli._figure_processes() as pool:
    assert pool is not None or sys.platform != "linux", "no fork pool"
    forked = cli._render(result, pool)
assert list(forked) == list(serial), (list(forked), list(serial))
assert forked == serial, [name for name in serial if forked[name] != serial[name]]
with cli._figure_processes() as pool:  # a figure that fails is raised here, with its cause
    pool.start(object())
    try:
        pool.collect()
    except RuntimeError as error:
        assert "drawing the figures failed" in str(error) and "Traceback" in str(error)
    else:
        raise AssertionError("no error")
print("same", len(serial))
"""
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["same", "15"]


def test_a_single_vehicle_has_no_coupling_numbers_in_compare(runner, tmp_path) -> None:
    (tmp_path / "one.toml").write_text(
        'name = "one"\ninitial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
    )
    outcome = runner.invoke(app, ["compare", "one.toml", "coaches-10x30t", "-o", "cmp"])
    assert outcome.exit_code == 0, outcome.output
    row = next(line for line in outcome.stdout.splitlines() if "│ one" in line)
    assert "None" not in row and row.count("n/a") == 4


def test_one_command_s_output_directory_is_refused_to_another(runner, tmp_path) -> None:
    """A run into a study's directory overwrote its summary.json (and the other way round),
    and ``brakewave report`` then mixed the two."""
    study_dir = tmp_path / "study"
    study_dir.mkdir()
    (study_dir / "study.json").write_text("{}")
    outcome = runner.invoke(app, ["run", "-o", str(study_dir)])
    assert outcome.exit_code == 2
    assert "holds the results of brakewave study (study.json)" in " ".join(outcome.stderr.split())
    assert sorted(p.name for p in study_dir.iterdir()) == ["study.json"]
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "vehicles.parquet").write_text("")
    spec = tmp_path / "s.toml"
    spec.write_text('base = "coaches-10x30t"\n')
    outcome = runner.invoke(app, ["study", str(spec), "-o", str(run_dir)])
    assert outcome.exit_code == 2
    assert "holds the results of brakewave run" in " ".join(outcome.stderr.split())


def test_figures_of_an_earlier_run_are_pointed_out(runner, tmp_path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "adhesion.png").write_bytes(b"old")  # as a WSP case writes; the founding case not
    outcome = runner.invoke(app, ["run", "-o", str(out)])
    assert outcome.exit_code == 0, outcome.output
    text = " ".join(outcome.stderr.split())  # (rich wraps at the terminal's width)
    assert "note: adhesion.png in" in text and "is from an earlier run" in text


@pytest.mark.parametrize(
    "args",
    [
        ["run"],
        ["compare", "coaches-10x30t", "coaches-10x50t"],
        ["study", "STUDY"],
        ["report", "DIR"],
    ],
)
def test_an_empty_output_path_is_refused(runner, tmp_path, monkeypatch, args) -> None:
    """``-o ""`` (an unset variable in ``-o "$OUT"``) wrote every file into the current
    directory; the default directory, and ``-o .``, still work."""
    monkeypatch.chdir(tmp_path)
    Path("s.toml").write_text('base = "coaches-10x30t"\n')
    Path("DIR").mkdir()
    args = [{"STUDY": "s.toml"}.get(a, a) for a in args]
    outcome = runner.invoke(app, [*args, "-o", ""])
    assert outcome.exit_code == 2
    message = " ".join(outcome.stderr.split())
    assert "empty path; give a directory" in message and "Traceback" not in message
    assert sorted(p.name for p in tmp_path.iterdir()) == ["DIR", "s.toml"]


def test_compare_without_an_output_option_writes_its_default_directory(
    runner, tmp_path, monkeypatch
) -> None:
    """Named after the scenarios: a second comparison overwrote the first's directory."""
    monkeypatch.chdir(tmp_path)
    outcome = runner.invoke(app, ["compare", "coaches-10x30t", "loco120-9x30t"])
    assert outcome.exit_code == 0, outcome.output
    first = tmp_path / "brakewave-output" / "compare-coaches-10x30t-vs-loco120-9x30t"
    assert (first / "comparison.csv").is_file()
    outcome = runner.invoke(
        app, ["compare", "coaches-10x30t", "coaches-10x50t", "loco120-9x30t", "loco120-9x50t"]
    )
    assert outcome.exit_code == 0, outcome.output
    name = "compare-coaches-10x30t-vs-coaches-10x50t-vs-loco120-9x30t-vs-loco120-9x50t"
    assert (tmp_path / "brakewave-output" / name / "comparison.csv").is_file()
    from brakewave.cli import _comparison_name

    many = [f"a-scenario-with-a-long-name-{k}" for k in range(6)]
    other = [*many[:5], "a-scenario-with-a-long-name-x"]
    assert _comparison_name(many).startswith("compare-a-scenario-with-a-long-name-0-vs-")
    assert "-and-3-more-" in _comparison_name(many)
    assert _comparison_name(many) != _comparison_name(other) and len(_comparison_name(many)) < 150
    assert (first / "comparison.csv").is_file()


def test_a_brake_that_needs_more_adhesion_than_a_wet_rail_is_pointed_out(runner) -> None:
    """The K-block coaches brake at up to 3 m/s² and the empty freight wagons at 2.8 m/s²
    (adhesion 0.34 and 0.40) with nothing to limit them, and the run said nothing: their stops
    looked as good as the rail could give. The founding case (0.15) and a WSP case (limited
    to its adhesion) get no note."""
    outcome = runner.invoke(app, ["run", "coaches-10x40t-block-K", "-o", "k"])
    assert outcome.exit_code == 0, outcome.output
    summary = json.loads(Path("k", "summary.json").read_text())
    message = " ".join(outcome.stderr.split())
    assert (
        "the friction brakes of vehicles 1–10 need up to "
        f"{summary['max_adhesion_used']:.2f} of wheel–rail adhesion, more than a wet rail"
    ) in message
    assert summary["max_adhesion_used"] > 0.3
    outcome = runner.invoke(app, ["run", "freight-loco-15-wagons-mixed-load", "-o", "f"])
    used = json.loads(Path("f", "summary.json").read_text())["max_adhesion_used_per_vehicle"]
    high = [k + 1 for k, a in enumerate(used) if a > 0.2]
    assert high == [2, 3, 4, 5, 6]  # the empty wagons
    assert "of vehicles 2–6 need up to" in " ".join(outcome.stderr.split())
    for case in ("coaches-10x30t", "coaches-10x30t-wsp"):
        outcome = runner.invoke(app, ["run", case, "-o", case])
        assert outcome.exit_code == 0 and "adhesion, more than" not in outcome.stderr


def test_a_first_run_says_it_is_compiling(runner, monkeypatch) -> None:
    """A machine's first run was silent for up to a minute while numba compiled; it now says
    so, once, when the disk cache holds no kernels for the current sources. (A first run
    comes before the check, so that the test does not depend on the tests before it having
    compiled the kernels.)"""
    from brakewave.numerics import compile as compiling
    from brakewave.physics.motion import evaluate_samples

    assert runner.invoke(app, ["run", "-o", "first"]).exit_code == 0  # compiles what is missing
    assert compiling.is_cached(evaluate_samples) is True
    monkeypatch.setattr(compiling, "_announced", False)
    monkeypatch.setattr(compiling, "_known", set())
    outcome = runner.invoke(app, ["run", "-o", "warm"])
    assert outcome.exit_code == 0 and "compiling" not in outcome.stderr
    monkeypatch.setattr(compiling, "is_cached", lambda dispatcher: False)
    monkeypatch.setattr(compiling, "_known", set())  # as in a fresh process
    outcome = runner.invoke(app, ["run", "-o", "cold"])
    assert outcome.exit_code == 0
    assert "compiling brakewave's kernels: the first run on a machine" in " ".join(
        outcome.stderr.split()
    )
    assert " ".join(outcome.stderr.split()).count("compiling brakewave's kernels") == 1


def test_a_first_simulate_from_python_says_it_is_compiling(monkeypatch, caplog) -> None:
    """From Python a first run sat silent for 15–25 s while numba compiled: simulate() now
    logs the notice as a warning of the "brakewave" logger (shown on stderr without any
    logging set up), once per process, and nothing when the kernels are cached; a kernel
    once checked is not checked again (a study's runs would read the index files each)."""
    import logging

    from brakewave.numerics import compile as compiling

    scenario = brakewave.load_scenario("coaches-10x30t")
    brakewave.simulate(scenario)  # compiles what is missing (and may say so)
    monkeypatch.setattr(compiling, "_announced", False)
    monkeypatch.setattr(compiling, "_known", set())
    with caplog.at_level(logging.WARNING, logger="brakewave"):
        brakewave.simulate(scenario)  # cached: nothing to say
        assert caplog.records == []
        monkeypatch.setattr(compiling, "is_cached", lambda dispatcher: False)
        monkeypatch.setattr(compiling, "_known", set())  # as in a fresh process
        brakewave.simulate(scenario)
        brakewave.simulate(scenario, engine="scipy")
    assert [r.getMessage() for r in caplog.records] == [compiling.COMPILING_NOTICE]
    checked = []
    monkeypatch.setattr(compiling, "is_cached", lambda dispatcher: checked.append(1) or True)
    monkeypatch.setattr(compiling, "_announced", False)
    brakewave.simulate(scenario)
    assert checked == []
    assert caplog.records[0].name == "brakewave" and caplog.records[0].levelname == "WARNING"


def test_small_mistakes_get_pointed_messages(runner, tmp_path) -> None:
    """A file name in the wrong case got no "did you mean", a scenario given to `study` was
    told of an unknown key 'initial_speed', a study's quantity of the wrong dimension named
    no valid range, and a boolean was echoed as Python's True."""
    (tmp_path / "freight-G.toml").write_text(
        'name = "f"\ninitial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
    )
    for name in ("freight-g.toml", "fraight-G.toml"):
        outcome = runner.invoke(app, ["run", name])
        assert outcome.exit_code == 2
        assert "file not found; did you mean 'freight-G.toml'?" in outcome.output
    outcome = runner.invoke(app, ["study", "freight-G.toml"])
    assert outcome.exit_code == 2
    assert "this is a scenario file, not a study: a study names its base scenario" in " ".join(
        outcome.output.split()
    )
    (tmp_path / "st.toml").write_text(
        'base = "coaches-10x30t"\n[[random]]\nfield = "initial_speed"\n'
        'distribution = "normal"\nmean = "250 km"\nstd = 3\n'
    )
    outcome = runner.invoke(app, ["study", "st.toml"])
    assert outcome.exit_code == 2 and "valid: a quantity in m/s" in outcome.output
    (tmp_path / "b.toml").write_text(
        'name = "b"\ninitial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
        "mass = true\n"
    )
    outcome = runner.invoke(app, ["run", "b.toml"])
    assert outcome.exit_code == 2 and "(got true)" in outcome.output


def test_an_inherited_value_clashing_with_the_users_names_the_users_field(runner, tmp_path) -> None:
    """A wagon extending the library's with ``max_pressure = 3.8`` (3.8 Pa) was told of an
    error in the packaged vehicles.toml (its max_pressure_empty, 2.2 bar)."""
    (tmp_path / "w.toml").write_text(
        'name = "t"\ninitial_speed = "100 km/h"\n[vehicles.w]\nextends = "wagon-4axle-block"\n'
        '[vehicles.w.distributor]\nmax_pressure = 3.8\n[[train]]\nvehicle = "w"\ncount = 3\n'
    )
    outcome = runner.invoke(app, ["run", "w.toml"])
    assert outcome.exit_code == 2, outcome.output
    assert outcome.stdout == "" and "Traceback" not in outcome.output
    assert outcome.stderr.splitlines() == [
        "error: w.toml, field 'vehicles.w.distributor.max_pressure': max_pressure_empty "
        "(220000 Pa = 2.2 bar) must not exceed max_pressure (3.8 Pa = 3.8e-05 bar): a pressure "
        'written without a unit is read in Pa (write "3.8 bar") (got 3.8); valid: ≥ 220000 Pa '
        "= 2.2 bar (max_pressure_empty) and ≤ 1e+06 Pa = 10 bar"
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.toml"]  # nothing written


def test_a_release_before_any_application_is_a_user_mistake(runner, tmp_path) -> None:
    """It was accepted: the run braked nothing for 600 s and wrote its results."""
    (tmp_path / "r.toml").write_text(
        'name = "r"\ninitial_speed = "100 km/h"\n[brake_command]\nkind = "schedule"\n'
        '[[brake_command.schedule]]\ntime = 0\naction = "release"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 3\n'
    )
    outcome = runner.invoke(app, ["run", "r.toml"])
    assert outcome.exit_code == 2, outcome.output
    assert outcome.stdout == "" and "Traceback" not in outcome.output
    assert outcome.stderr.splitlines() == [
        "error: r.toml, field 'brake_command.schedule[1].action': step 1 (release at 0 s) comes "
        "before any application, and a release before any application releases nothing (got "
        "'release'); valid: 'emergency' or 'service' (a release follows an application)"
    ]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.toml"]  # nothing written
