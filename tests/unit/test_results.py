"""The response object (brakewave.results.Result): tables, summary, provenance."""

from __future__ import annotations

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.scenario import Scenario

SUMMARY_KEYS = {
    "stopping_distance",
    "stopping_time",
    "max_compression",
    "max_compression_coupling",
    "max_tension",
    "max_tension_coupling",
    "energy_residual",
    "provenance",
}


@pytest.fixture(scope="module")
def result(make_scenario) -> bw.Result:
    return bw.simulate(make_scenario(n=3, initial_speed=20.0), tolerance=1e-6)


@pytest.fixture(scope="module")
def single(make_scenario) -> bw.Result:
    return bw.simulate(make_scenario(n=1, initial_speed=20.0))


def test_array_shapes(result):
    nt = result.time.size
    assert result.n_vehicles == 3 and result.n_couplings == 2
    names = ("position", "speed", "acceleration", "brake_cylinder_pressure", "brake_force")
    for name in (*names, "adhesion_used", "adhesion_available"):
        assert getattr(result, name).shape == (nt, 3), name
    assert result.coupling_force.shape == (nt, 2)
    assert result.coupling_deflection.shape == (nt, 2)
    assert np.all(np.diff(result.time) > 0)


def test_vehicles_dataframe(result):
    df = result.to_dataframe()
    nt = result.time.size
    assert df.shape == (nt * 3, 10)
    assert list(df.columns) == [
        "time",
        "vehicle",
        "position",
        "speed",
        "acceleration",
        "brake_cylinder_pressure",
        "brake_pipe_pressure",
        "brake_force",
        "adhesion_used",
        "adhesion_available",
    ]
    assert list(df["vehicle"].iloc[:6]) == [1, 2, 3, 1, 2, 3]
    k = nt // 2
    rows = df[df["time"] == result.time[k]]
    assert np.array_equal(rows["speed"].to_numpy(), result.speed[k])
    assert np.array_equal(rows["brake_force"].to_numpy(), result.brake_force[k])


def test_couplings_dataframe(result):
    df = result.to_dataframe("couplings")
    nt = result.time.size
    assert df.shape == (nt * 2, 4)
    assert list(df.columns) == ["time", "coupling", "coupling_force", "coupling_deflection"]
    assert np.array_equal(df["coupling_force"].to_numpy().reshape(nt, 2), result.coupling_force)


def test_unknown_table_is_a_value_error(result):
    with pytest.raises(ValueError, match="unknown table"):
        result.to_dataframe("wheels")


def test_summary_keys_and_values(result):
    summary = result.summary()
    assert summary.keys() >= SUMMARY_KEYS
    m = result.metrics
    assert summary["stopping_distance"] == m.stopping_distance
    assert summary["stopping_time"] == m.stopping_time
    assert summary["max_compression"] == m.max_compression.max()
    assert summary["max_compression_coupling"] == int(np.argmax(m.max_compression)) + 1
    assert summary["max_tension"] == m.max_tension.max()
    assert summary["max_tension_coupling"] == int(np.argmax(m.max_tension)) + 1
    assert summary["energy_residual"] == m.energy["residual"]
    json.dumps(summary)  # JSON-serialisable


def test_summary_per_vehicle_slides_and_adhesion(result):
    # per-vehicle lists in vehicle order beside the unchanged totals; a WSP case with slides
    wsp = bw.simulate(bw.load_scenario("coaches-10x30t-wsp"))
    for run in (result, wsp):
        summary, m = run.summary(), run.metrics
        slides = summary["slide_events_per_vehicle"]
        used = summary["max_adhesion_used_per_vehicle"]
        assert slides == m.slide_events.tolist() and all(type(k) is int for k in slides)
        assert used == m.max_adhesion_used.tolist()
        assert len(slides) == len(used) == run.n_vehicles
        assert summary["slide_events"] == sum(slides)
        assert summary["max_adhesion_used"] == max(used)
        json.dumps(summary)
    assert result.summary()["slide_events_per_vehicle"] == [0, 0, 0]  # no WSP: no slides
    slides = wsp.summary()["slide_events_per_vehicle"]
    assert min(slides) > 0 and len(set(slides)) > 1  # identical coaches slide differently


def test_provenance(result, make_scenario):
    prov = result.summary()["provenance"]
    assert prov["version"] == bw.__version__
    assert prov["engine"] == "fast"
    assert prov["tolerance"] == 1e-6
    resolved = Scenario.model_validate(prov["scenario"])
    assert resolved == result.scenario
    assert prov["scenario"]["solver"]["tolerance"] == result.scenario.solver.tolerance


def test_provenance_records_the_requested_engine_and_tolerance(make_scenario):
    r = bw.simulate(make_scenario(n=1, initial_speed=10.0), engine="scipy", tolerance=1e-5)
    prov = r.summary()["provenance"]
    assert (prov["engine"], prov["tolerance"]) == ("scipy", 1e-5)
    assert r.engine == "scipy" and r.tolerance == 1e-5
    # ... and so does the result's scenario, which then reruns the same way (it kept the
    # scenario's own solver settings before)
    assert (r.scenario.solver.engine, r.scenario.solver.tolerance) == ("scipy", 1e-5)
    assert prov["scenario"]["solver"] | {"max_steps": 0} == r.scenario.solver.model_dump() | {
        "max_steps": 0
    }
    rerun = bw.simulate(r.scenario)
    assert rerun.engine == "scipy" and rerun.tolerance == 1e-5


def test_a_train_whose_couplings_carry_nothing_names_no_coupling():
    """An EP train of identical vehicles braking at once loads no coupling (peaks of 1e-15 N,
    rounding): summary() named coupling 1 for a compression of 0 N and coupling 8 for a
    tension of 5e-11 N, and `print(result)` said "(coupling 1)". Now there is no coupling or
    time, as in a study's table, and the words say so."""
    from brakewave.cli import _at_coupling

    result = bw.simulate("coaches-10x30t-ep")
    s = result.summary()
    assert s["max_compression"] < 1e-6 and s["max_tension"] < 1e-6
    for side in ("compression", "tension"):
        assert s[f"max_{side}_coupling"] is None and s[f"max_{side}_time"] is None
        assert _at_coupling(s, side) == "kN (no coupling loaded)"
    assert "max compression 0.0 kN (no coupling loaded)" in repr(result)
    loaded = bw.simulate("coaches-10x30t").summary()
    assert (loaded["max_compression_coupling"], loaded["max_tension_coupling"]) == (5, 7)
    assert _at_coupling(loaded, "tension") == "kN (coupling 7)"


def test_single_vehicle_summary(single):
    summary = single.summary()
    assert single.n_couplings == 0
    assert summary["max_compression"] is None and summary["max_tension_coupling"] is None
    assert summary["stopping_distance"] > 0
    assert single.to_dataframe("couplings").shape == (0, 4)
    json.dumps(summary)


def test_peaks_dataframe(result):
    df = result.peaks_dataframe()
    assert list(df["coupling"]) == [1, 2]
    assert np.array_equal(df["max_tension"].to_numpy(), result.metrics.max_tension)


def test_to_dataframe_documents_every_column_with_its_unit(result):
    # The docstring said only "Tidy table", leaving the units of the SI columns unsaid.
    import re

    doc = bw.Result.to_dataframe.__doc__
    for table in ("vehicles", "couplings"):
        for column in result.to_dataframe(table).columns:
            assert re.search(rf"``{column}``\s+\[[^\]]+\]", doc), column


def test_a_result_and_a_scenario_print_as_one_line(result):
    """The dataclass repr printed every array (85 kB for the founding case) and pydantic's
    the whole resolved scenario (37 kB): one line of key figures instead."""
    text = repr(result)
    assert "\n" not in text and len(text) < 400
    m = result.metrics
    assert f"stopped in {m.stopping_distance:.1f} m" in text
    assert f"max compression {m.max_compression.max() / 1e3:.1f} kN" in text
    scenario = bw.load_scenario("loco120-9x50t")
    for shown in (repr(scenario), str(scenario)):
        assert "\n" not in shown and len(shown) < 300
        assert "'loco-6axle-120t-disc 120 t + 9 × coach-26m-disc 50 t'" in shown
        assert "69.44 m/s (250 km/h)" in shown
    assert str(scenario.train) == "Train(loco-6axle-120t-disc 120 t + 9 × coach-26m-disc 50 t)"
    changed = scenario.updated({"train.vehicles[3].mass": "45 t"}).train  # a change shows
    assert str(changed) == (
        "Train(loco-6axle-120t-disc 120 t + coach-26m-disc 50 t + coach-26m-disc 45 t "
        "+ 7 × coach-26m-disc 50 t)"
    )


def test_a_run_that_did_not_stop_prints_so(make_scenario):
    r = bw.simulate(make_scenario(n=2, initial_speed=30.0, solver={"max_time": 5.0}))
    assert "not stopped" in repr(r)


def test_the_frames_carry_their_units(result, tmp_path):
    """Units in ``attrs["units"]``, kept by Parquet (they were nowhere in the data)."""
    import pandas as pd

    for frame in (result.to_dataframe(), result.to_dataframe("couplings")):
        assert set(frame.attrs["units"]) == set(frame.columns)
    assert result.to_dataframe().attrs["units"]["speed"] == "m/s"
    peaks = result.peaks_dataframe()
    assert peaks.attrs["units"] == {
        "coupling": "-",
        "max_compression": "N",
        "max_compression_time": "s",
        "max_tension": "N",
        "max_tension_time": "s",
        "max_compression_deflection": "m",
        "max_tension_deflection": "m",
        "buffer_stroke_used": "-",
        "draw_gear_stroke_used": "-",
    }
    result.save(tmp_path, figures=False)
    assert pd.read_parquet(tmp_path / "couplings.parquet").attrs["units"]["coupling_force"] == "N"


def test_save_without_figures_writes_the_tables_only(result, tmp_path):
    written = {p.name for p in result.save(tmp_path, figures=False)}
    assert written == {
        "vehicles.csv",
        "vehicles.parquet",
        "couplings.csv",
        "couplings.parquet",
        "summary.json",
        "peaks.csv",
    }
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(written)


def test_vehicle_stopping_distance_is_nan_for_a_vehicle_still_moving(make_scenario):
    """It gave the distance at the time limit while the stopping time was NaN."""
    r = bw.simulate(make_scenario(n=2, initial_speed=30.0, solver={"max_time": 5.0}))
    assert not r.metrics.stopped
    assert np.isnan(r.metrics.vehicle_stopping_distance).all()
    assert np.isnan(r.metrics.vehicle_stopping_time).all()


def test_notes_say_what_to_know_before_trusting_the_numbers() -> None:
    """``Result.notes()``: nothing for the founding case; the empty wagons' adhesion demand
    for the mixed freight train; none for a vehicle that WSP limits to the adhesion."""
    assert bw.simulate(bw.load_scenario("coaches-10x30t")).notes() == []
    notes = bw.simulate(bw.load_scenario("freight-loco-15-wagons-mixed-load")).notes()
    assert len(notes) == 1 and notes[0].startswith("the friction brakes of vehicles 2–6 need")
    assert bw.simulate(bw.load_scenario("coaches-10x30t-wsp")).notes() == []


@pytest.mark.parametrize(
    ("change", "tolerance", "start"),
    [
        ({}, 1e-2, "the tolerance 0.01 is looser than 1e-05"),
        ({"initial_speed": "1 km/h", "track": {"gradient": 0.1}}, None, "the stopping distance "
         "is negative"),
        ({"initial_speed": "1e-6 m/s"}, None, "the energy audit does not close"),
    ],
)  # fmt: skip
def test_notes_on_numbers_that_cannot_be_trusted_as_they_stand(change, tolerance, start):
    """A valid but loose tolerance (peaks doubled at 1e-2), a train that rolled back (−9.1 m)
    and a barely moving train (energy residual −3.9) gave their numbers without a word."""
    scenario = bw.load_scenario("coaches-10x30t")
    result = bw.simulate(scenario.updated(**change) if change else scenario, tolerance=tolerance)
    notes = result.notes()
    assert len(notes) == 1 and notes[0].startswith(start), notes


def test_notes_say_why_a_train_has_no_stopping_distance() -> None:
    """The command line said why (an unbraked coach rocking on its couplings with nothing to
    hold it), ``Result.notes()`` returned nothing."""
    scenario = bw.load_scenario("coaches-10x30t")
    vehicles = list(scenario.train.vehicles)
    vehicles[4] = vehicles[4].model_copy(update={"brake": None})
    train = scenario.train.model_copy(update={"vehicles": tuple(vehicles)})
    result = bw.simulate(
        scenario.updated(solver={"max_time": "80 s"}).model_copy(update={"train": train})
    )
    assert not result.metrics.stopped
    (note,) = result.notes()
    assert note.startswith("coaches-10x30t was moving again at solver.max_time = 80 s")
    assert "Vehicle 5 has neither a brake nor running resistance" in note
    assert "the couplings keep it rocking" in note


def test_an_unbraked_vehicle_on_a_gradient_rolls_away() -> None:
    """A coach without a brake on a falling gradient is not rocking on its couplings, as the
    note said: gravity rolls the train away."""
    scenario = bw.load_scenario("coaches-10x30t")
    vehicles = list(scenario.train.vehicles)
    vehicles[4] = vehicles[4].model_copy(update={"brake": None})
    train = scenario.train.model_copy(update={"vehicles": tuple(vehicles)})
    scenario = scenario.updated({"solver.max_time": "80 s", "track.gradient": "-2 permille"})
    result = bw.simulate(scenario.model_copy(update={"train": train}))
    (note,) = result.notes()
    assert "nothing holds it at standstill and the gradient rolls the train away" in note


def test_the_peaks_say_how_much_of_the_stroke_each_coupling_used(result, tmp_path):
    """peaks.csv and summary.json gave the forces but not how far the buffers and draw gear
    travelled: the largest deflections, the shares of the strokes (d − slack) / stroke, and
    the train's largest share."""
    import pandas as pd

    m = result.metrics
    peaks = result.peaks_dataframe()
    assert_allclose(peaks["max_compression_deflection"], m.max_compression_deflection, rtol=0)
    stroke = result.scenario.train.couplings[0].buffers.stroke
    assert_allclose(peaks["buffer_stroke_used"], m.max_compression_deflection / stroke, rtol=1e-12)
    result.save(tmp_path, figures=False)
    written = pd.read_csv(tmp_path / "peaks.csv")
    assert_allclose(written["draw_gear_stroke_used"], m.draw_gear_stroke_used, rtol=1e-12)
    summary = result.summary()
    assert summary["max_buffer_stroke_used"] == float(np.max(m.buffer_stroke_used)) > 0.0
    assert summary["max_draw_gear_stroke_used"] == float(np.max(m.draw_gear_stroke_used)) > 0.0


def test_wsp_without_an_adhesion_model_is_pointed_out():
    """`[wsp]` on a track without `[track.adhesion]` did nothing, silently, while the run's
    table still showed slide rows: a note now says the WSP never acts."""
    scenario = bw.load_scenario("coaches-10x30t-wsp").updated(track={"adhesion": None})
    notes = bw.simulate(scenario).notes()
    assert notes == [
        "vehicles 1–10 have wheel-slide protection ([wsp]), but the track has no adhesion "
        "model ([track.adhesion]): nothing limits the brakes to the adhesion, so the WSP "
        "never acts and no wheel slides (docs/brake-equipment.md)"
    ]


def test_a_magnet_force_without_its_unit_is_pointed_out():
    """`attraction_force = 70` (meant as kN) gave magnets of 70 N without a word."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import implausible_values

    text = (
        'name = "m"\ninitial_speed = "160 km/h"\n[vehicles.c]\nextends = "coach-26m-disc"\n'
        "[vehicles.c.track_brake]\nattraction_force = 70\n"
        '[[train]]\nvehicle = "c"\ncount = 2\n[[train]]\nvehicle = "coach-26m-disc"\n'
    )
    assert implausible_values(parse_scenario(text, file="m.toml")) == [
        "the track brake magnets' attraction_force of vehicles 1–2 is as low as 70 N (35 to "
        'over 70 kN is usual): a force written without a unit is read in N (write "70 kN")'
    ]


def test_a_command_time_given_with_a_schedule_is_pointed_out():
    """`brake_command.time` is ignored with a schedule (documented): a user who wrote it got
    no word of it."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import run_notes

    text = (
        'name = "s"\ninitial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
        'count = 3\n[brake_command]\nkind = "schedule"\ntime = "5 s"\n'
        '[[brake_command.schedule]]\ntime = "2 s"\naction = "emergency"\n'
    )
    scenario = parse_scenario(text, file="s.toml")
    assert run_notes({}, scenario) == [
        "brake_command.time = 5 s is not used with a schedule: the steps give their own times "
        "(the first at 2 s)"
    ]
    without = parse_scenario(text.replace('time = "5 s"\n', ""), file="s.toml")
    assert run_notes({}, without) == []


def test_values_a_forgotten_unit_gives_are_pointed_out():
    """Numbers without units are SI: `reduction = 1.0` (meant as bar) is 1 Pa and applied no
    brake, `mass = 60` made 60 kg coaches, `max_pressure = 3.8` a brake of 3.8 Pa, all
    without a word. The notes name the value and the unit it was read in."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import implausible_values

    text = (
        'name = "bare"\ninitial_speed = 100\n[[train]]\nvehicle = "coach-26m-disc"\ncount = 3\n'
        'mass = 60\n[vehicles.weak]\nextends = "coach-26m-disc"\n[vehicles.weak.distributor]\n'
        'max_pressure = 3.8\n[[train]]\nvehicle = "weak"\n[brake_command]\nkind = "schedule"\n'
        '[[brake_command.schedule]]\ntime = 0\naction = "service"\nreduction = 1.0\n'
        '[[brake_command.schedule]]\ntime = 5\naction = "service"\nreduction = "0.2 bar"\n'
    )
    notes = implausible_values(parse_scenario(text, file="bare.toml"))
    assert notes == [
        "vehicles 1–3 weigh as little as 60 kg, where rail vehicles weigh tonnes: a mass "
        'written without a unit is read in kg (write "60 t")',
        "the maximum cylinder pressure of vehicle 4 is 3.8 Pa (3.8e-05 bar; 3.8 bar is usual): "
        'a pressure written without a unit is read in Pa (write "3.8 bar")',
        "the initial speed is 360 km/h, above the fastest trains' 350 km/h: a speed written "
        'without a unit is read in m/s (write "100 km/h")',
        "step 1 (service at 0 s) reduces the brake pipe by 1e-05 bar, less than the "
        "distributors' minimum_reduction of 0.3 bar: it applies no brake (a pressure written "
        'without a unit is read in Pa: write "1 bar")',
        "step 2 (service at 5 s) reduces the brake pipe by 0.2 bar, less than the distributors' "
        "minimum_reduction of 0.3 bar: it applies no brake",
    ]
    for case, _ in bw.list_cases():
        assert implausible_values(bw.load_scenario(case)) == [], case


def test_an_empty_stage_pressure_without_its_unit_is_pointed_out():
    """`max_pressure_empty = 2.2` (meant as bar) gave the empty wagons a brake of 2.2 Pa, and
    a run of 600 s that braked nothing, with no note saying why (the note looked at
    max_pressure only)."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import implausible_values

    text = (
        'name = "bare"\ninitial_speed = "80 km/h"\n[vehicles.w]\nextends = "wagon-4axle-block"\n'
        "[vehicles.w.distributor]\nmax_pressure_empty = 2.2\n"
        '[[train]]\nvehicle = "w"\ncount = 3\nload = "0 t"\n'
    )
    assert implausible_values(parse_scenario(text, file="bare.toml")) == [
        "the empty stage's maximum cylinder pressure (max_pressure_empty) of vehicles 1–3 is "
        "as low as 2.2 Pa (2.2e-05 bar; 3.8 bar is usual, 2.2 bar empty): a pressure written "
        'without a unit is read in Pa (write "2.2 bar")'
    ]


def test_a_tare_load_or_changeover_mass_without_its_unit_is_pointed_out():
    """`mass = 24` with `load = "56 t"` made a 56.024 t wagon braking 19 % short without a
    note (the total passed the 1 t check), `load = 56` an empty wagon, and
    `changeover_mass = 48` empty wagons braking at their loaded pressure."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import implausible_values

    def notes(wagon: str) -> list[str]:
        text = (
            'name = "wagons"\ninitial_speed = "100 km/h"\n[vehicles.w]\n'
            f'extends = "wagon-4axle-block"\n{wagon}\n[[train]]\nvehicle = "w"\ncount = 2\n'
        )
        return implausible_values(parse_scenario(text, file="wagons.toml"))

    assert notes('mass = 24\nload = "56 t"') == [
        "the tare of vehicles 1–2 is as little as 24 kg: a mass written without a unit is read "
        'in kg (write "24 t")'
    ]
    assert notes('mass = "24 t"\nload = 56') == [
        "the load of vehicles 1–2 is as little as 56 kg: a mass written without a unit is read "
        'in kg (write "56 t")'
    ]
    assert notes("[vehicles.w.distributor]\nchangeover_mass = 48") == [
        "the distributor's changeover_mass of vehicles 1–2 is as little as 48 kg, so its load "
        "control always sees a loaded vehicle: a mass written without a unit is read in kg "
        '(write "48 t")'
    ]
    assert notes('mass = "24 t"\nload = "56 t"') == []


def test_a_train_that_never_braked_is_not_told_to_raise_max_time():
    s = bw.load_scenario("coaches-10x30t").updated(
        brake_command={
            "kind": "schedule",
            "schedule": [{"time": 0.0, "action": "service", "reduction": 0.2e5}],
        },
        running_resistance=False,
        solver={"max_time": 20.0},
    )
    r = bw.simulate(s)
    note = r.notes()[-1]
    assert "no brake applied at all" in note and "raise max_time" not in note
    assert any("it applies no brake" in n for n in r.notes())


def test_a_stop_freed_by_a_later_release_says_where_the_train_first_stood():
    """Released at standstill, the couplings relaxing let the front creep 0.13 m back, and
    the run reported the final stop (57.6 s) where an engineer reads one at 23.7 s, without
    a word."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import restarted_note

    text = (
        'name = "rel"\ninitial_speed = "80 km/h"\n[[train]]\nvehicle = "loco-6axle-120t-disc"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 9\n[brake_command]\nkind = "schedule"\n'
        '[[brake_command.schedule]]\ntime = "0 s"\naction = "emergency"\n'
        '[[brake_command.schedule]]\ntime = "40 s"\naction = "release"\n'
        '[[brake_command.schedule]]\ntime = "90 s"\naction = "emergency"\n'
    )
    r = bw.simulate(parse_scenario(text, file="rel.toml"))
    resting = np.all(r.speed == 0.0, axis=1)
    first = float(r.time[np.argmax(resting)])
    assert first < 40.0 < r.metrics.stopping_time
    note = restarted_note(r)
    assert note.startswith(f"the train first came to rest {first:.2f} s after the command")
    assert "the release at 40 s set it moving again" in note
    assert f"for good {r.metrics.stopping_time:.2f} s after the command" in note
    assert note in r.notes()
    assert restarted_note(bw.simulate("coaches-10x30t-service")) is None  # released while moving


def test_notes_quote_the_extreme_value_and_a_command_after_the_end():
    """With vehicles of 900, 60 and 30 kg the note said "as little as 900 kg"; a command after
    max_time was blamed on the minimum reduction."""
    from brakewave.io.scenario_file import parse_scenario
    from brakewave.results import implausible_values

    text = (
        'name = "x"\ninitial_speed = "100 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
        'mass = 900\n[[train]]\nvehicle = "coach-26m-disc"\nmass = 30\n'
    )
    assert "as little as 30 kg" in implausible_values(parse_scenario(text, file="x.toml"))[0]
    late = bw.load_scenario("coaches-10x30t").updated(
        brake_command={"time": "130 s"}, solver={"max_time": "120 s"}
    )
    note = bw.simulate(late).notes()[-1]
    assert "the brake command comes at 130 s, after the run's end" in note
    assert "raise max_time beyond the command" in note


def test_the_summary_gives_the_train_mass_and_its_mean_deceleration(result) -> None:
    """What a freight engineer checks first was missing from the run's figures: the train's
    mass and its mean deceleration v² / 2s."""
    s = result.summary()
    assert s["train_mass"] == pytest.approx(3 * 30e3, rel=1e-12)
    assert s["mean_deceleration"] == pytest.approx(
        20.0**2 / (2.0 * s["stopping_distance"]), rel=1e-12
    )
    founding = bw.simulate("coaches-10x30t")
    assert founding.summary()["mean_deceleration"] == pytest.approx(
        (250 / 3.6) ** 2 / (2.0 * founding.metrics.stopping_distance), rel=1e-12
    )
    never = bw.simulate(bw.load_scenario("coaches-10x30t").updated(solver={"max_time": "5 s"}))
    assert never.summary()["mean_deceleration"] is None
