"""Tests of brakewave.plotting on a small synthetic result (no simulation needed)."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from brakewave import plotting

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@dataclass
class FakeResult:
    """The attributes of brakewave.results.Result that plotting reads, synthetic values."""

    n_vehicles: int = 4
    time: np.ndarray = field(default_factory=lambda: np.linspace(0.0, 10.0, 51))
    scenario: SimpleNamespace = field(init=False)
    speed: np.ndarray = field(init=False)
    brake_cylinder_pressure: np.ndarray = field(init=False)
    coupling_force: np.ndarray = field(init=False)
    metrics: SimpleNamespace = field(init=False)

    def __post_init__(self) -> None:
        n, t = self.n_vehicles, self.time[:, None]
        vehicles = [SimpleNamespace(name=f"coach{i}") for i in range(1, n + 1)]
        self.scenario = SimpleNamespace(name="fake-4", train=SimpleNamespace(vehicles=vehicles))
        self.speed = np.maximum(50.0 - 5.0 * t, 0.0) * np.ones(n)  # [m/s]
        self.brake_cylinder_pressure = 3.8e5 * np.clip(t - 0.1 * np.arange(n), 0, 1)  # [Pa]
        self.coupling_force = 1.0e5 * np.sin(t + np.arange(n - 1))  # [N]
        self.metrics = SimpleNamespace(
            max_compression=np.array([1.0e5, 2.0e5, 1.5e5]),
            max_tension=np.array([0.5e5, 0.0, 0.8e5]),
        )


def test_coupling_forces_in_kilonewton_compression_up() -> None:
    result = FakeResult()
    ax = plotting.plot_coupling_forces(result)
    lines = [line for line in ax.get_lines() if line.get_label().startswith("coupling")]
    assert [line.get_label() for line in lines] == ["coupling 1", "coupling 2", "coupling 3"]
    # exact unit conversion N -> kN, sign kept (compression positive)
    assert_allclose(lines[1].get_ydata(), result.coupling_force[:, 1] / 1e3, rtol=0, atol=0)
    assert "fake-4" in ax.get_title()
    assert "[kN]" in ax.get_ylabel()
    assert "[s]" in ax.get_xlabel()


def test_coupling_forces_selection_and_given_axes() -> None:
    from matplotlib.figure import Figure

    ax = Figure().add_subplot()
    assert plotting.plot_coupling_forces(FakeResult(), ax=ax, couplings=[3]) is ax
    labels = [line.get_label() for line in ax.get_lines()]
    assert "coupling 3" in labels
    assert "coupling 1" not in labels
    ax = Figure().add_subplot()  # one number alone (a TypeError before)
    plotting.plot_coupling_forces(FakeResult(), ax=ax, couplings=2)
    assert [line.get_label() for line in ax.get_lines()][:1] == ["coupling 2"]
    assert "coupling 1" not in [line.get_label() for line in ax.get_lines()]


def test_coupling_outside_train_rejected() -> None:
    with pytest.raises(ValueError, match="coupling 4"):
        plotting.plot_coupling_forces(FakeResult(), couplings=[4])


def test_all_couplings_by_name_and_a_wrong_kind_of_selection() -> None:
    """couplings="all" raised a bare TypeError (it was read as the letters a, l, l): it now
    draws every coupling, and a selection that is not coupling numbers gets a ValueError
    saying what is valid."""
    from matplotlib.figure import Figure

    every = [line.get_label() for line in plotting.plot_coupling_forces(FakeResult()).lines]
    ax = plotting.plot_coupling_forces(FakeResult(), ax=Figure().add_subplot(), couplings="all")
    assert [line.get_label() for line in ax.get_lines()] == every
    for wrong in ("first", [1.5], [True]):
        with pytest.raises(ValueError, match=r"not a coupling number .* valid: integers 1 … 3"):
            plotting.plot_coupling_forces(FakeResult(), couplings=wrong)


def test_peak_forces_tension_drawn_below_zero() -> None:
    result = FakeResult()
    ax = plotting.plot_peak_forces(result)
    by_label = {line.get_label(): line for line in ax.get_lines()}
    compression = by_label["fake-4: compression"]
    tension = by_label["fake-4: tension"]
    assert_allclose(compression.get_xdata(), [1, 2, 3])
    assert_allclose(compression.get_ydata(), [100.0, 200.0, 150.0], rtol=0, atol=0)
    assert_allclose(tension.get_ydata(), [-50.0, 0.0, -80.0], rtol=0, atol=0)


def test_peak_forces_comparison_with_labels() -> None:
    ax = plotting.plot_peak_forces([FakeResult(), FakeResult()], labels=["30 t", "50 t"])
    labels = {line.get_label() for line in ax.get_lines()}
    assert {"30 t: compression", "50 t: tension"} <= labels
    with pytest.raises(ValueError, match="labels"):
        plotting.plot_peak_forces([FakeResult()], labels=["a", "b"])


def test_speed_in_km_per_hour_and_pressure_in_bar() -> None:
    result = FakeResult()
    speed = plotting.plot_speed(result).get_lines()
    assert len(speed) == result.n_vehicles
    assert speed[0].get_label() == "1: coach1"
    assert_allclose(speed[0].get_ydata()[0], 180.0)  # 50 m/s = 180 km/h
    pressure = plotting.plot_brake_cylinder_pressure(result)
    assert_allclose(pressure.get_lines()[0].get_ydata().max(), 3.8)  # 3.8e5 Pa = 3.8 bar
    assert "[bar]" in pressure.get_ylabel()


def test_save_run_figures_writes_pngs(tmp_path) -> None:
    paths = plotting.save_run_figures(FakeResult(), tmp_path / "out")
    names = sorted(p.name for p in paths)
    assert names == [
        "brake_cylinder_pressure.png",
        "coupling_forces.png",
        "coupling_forces_onset.png",
        "peak_forces.png",
        "speed.png",
    ]
    for path in paths:
        assert path.read_bytes().startswith(PNG_SIGNATURE)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == names  # no temporaries


def test_brake_force_and_adhesion_figures_of_a_wsp_run() -> None:
    """The brake force in kN per vehicle; used (solid) and available (dashed) adhesion of the
    first, middle and last vehicle, exactly the result's values."""
    import brakewave

    result = brakewave.simulate(brakewave.load_scenario("coaches-6x30t-wsp-cycle"))
    figures = plotting.render_run_figures(result)
    assert {"brake_forces.png", "adhesion.png"} <= set(figures)
    ax = plotting.plot_brake_forces(result)
    assert_allclose(ax.get_lines()[2].get_ydata(), result.brake_force[:, 2] / 1e3, rtol=0)
    ax = plotting.plot_adhesion(result)
    labels = [line.get_label() for line in ax.get_lines()]
    assert len(labels) == 6 and labels[0].endswith(": used") and labels[1].endswith(": available")
    assert_allclose(ax.get_lines()[1].get_ydata(), result.adhesion_available[:, 0], rtol=0)
    assert_allclose(ax.get_lines()[-2].get_ydata(), result.adhesion_used[:, -1], rtol=0)
    assert ax.get_lines()[1].get_linestyle() == "--"


def test_save_comparison_figure(tmp_path) -> None:
    path = plotting.save_comparison_figure(
        [FakeResult(), FakeResult(3)], ["a", "b"], tmp_path / "cmp.png"
    )
    assert path.read_bytes().startswith(PNG_SIGNATURE)


@pytest.fixture(scope="module")
def real_result():
    """The founding case, simulated once for this module."""
    import brakewave

    return brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))


def test_real_result_figures(real_result) -> None:
    figures = plotting.render_run_figures(real_result)
    assert all(data.startswith(PNG_SIGNATURE) for data in figures.values())
    ax = plotting.plot_peak_forces(real_result)
    line = ax.get_lines()[0]
    # the plotted peaks are exactly the metrics in kN
    assert_allclose(line.get_ydata(), real_result.metrics.max_compression / 1e3, rtol=0, atol=0)
    assert line.get_xdata().tolist() == list(range(1, real_result.n_couplings + 1))
    assert "coaches-10x30t" in ax.get_title()


def test_notebook_users_get_a_pyplot_figure() -> None:
    """Once the caller has imported pyplot (a notebook, an interactive session), a plot made
    without ``ax`` lands on a pyplot figure, which the session displays; files never do."""
    import sys

    import matplotlib

    imported_before = "matplotlib.pyplot" in sys.modules
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        ax = plotting.plot_coupling_forces(FakeResult())
        assert plt.fignum_exists(ax.get_figure().number)
        plt.close("all")
        plotting.render_run_figures(FakeResult())
        assert plt.get_fignums() == []
    finally:
        plt.close("all")
        if not imported_before:  # leave the other tests in a pyplot-free process
            del sys.modules["matplotlib.pyplot"]


def test_a_long_train_is_coloured_along_the_train_with_a_colour_bar() -> None:
    # Beyond ten lines matplotlib's colour cycle repeats: coupling 1 and coupling 11 were
    # drawn in the same colour, with a legend up to 30 entries and none beyond.
    result = FakeResult(n_vehicles=50)
    ax = plotting.plot_coupling_forces(result)
    colours = {tuple(line.get_color()) for line in ax.get_lines()[:49]}
    assert len(colours) == 49
    assert ax.get_legend() is None
    (bar,) = [a for a in ax.get_figure().axes if a is not ax]
    assert bar.get_ylabel() == "coupling number from the front [-]"
    speed = plotting.plot_speed(result)
    (bar,) = [a for a in speed.get_figure().axes if a is not speed]
    assert bar.get_ylabel() == "vehicle number from the front [-]"


def test_a_short_train_keeps_a_legend_beside_the_axes() -> None:
    # Inside the axes, the legend of ten vehicles hid the dense WSP time series under it.
    ax = plotting.plot_speed(FakeResult(n_vehicles=10))
    assert len(ax.get_legend().get_texts()) == 10
    assert len(ax.get_figure().axes) == 1  # no colour bar
    ax.get_figure().draw_without_rendering()
    assert ax.get_legend().get_window_extent().x0 >= ax.get_window_extent().x1


def test_a_single_vehicle_says_it_has_no_couplings() -> None:
    result = FakeResult(n_vehicles=1)
    result.metrics = SimpleNamespace(max_compression=np.array([]), max_tension=np.array([]))
    for plot in (plotting.plot_coupling_forces, plotting.plot_peak_forces):
        ax = plot(result)
        assert [t.get_text() for t in ax.texts] == ["no couplings: a single vehicle"]
        assert list(ax.get_xticks()) == []  # not a coupling axis running from -0.04 to 0.04


def test_adhesion_vehicle_outside_train_rejected() -> None:
    # vehicles=[0] used to draw the last vehicle (index -1) silently.
    result = FakeResult()
    result.adhesion_used = np.zeros((result.time.size, 4))
    result.adhesion_available = np.full((result.time.size, 4), 0.1)
    for vehicles in ([0], [5]):
        with pytest.raises(ValueError, match="outside the train"):
            plotting.plot_adhesion(result, vehicles=vehicles)


def test_adhesion_without_a_model_says_so() -> None:
    result = FakeResult()
    result.adhesion_used = np.zeros((result.time.size, 4))
    result.adhesion_available = np.full((result.time.size, 4), np.nan)
    ax = plotting.plot_adhesion(result)
    assert "no adhesion model" in ax.texts[0].get_text()


def test_coupling_forces_over_a_time_range_and_the_onset() -> None:
    """The whole run squeezes the run-in of the train into its first tenth; the onset figure
    draws the samples up to twice the all-forces-equal time (at least 5 s), its force axis
    fitted to them."""
    import brakewave
    from brakewave.metrics import onset_end

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))
    end = onset_end(float(result.time[-1]), result.metrics.all_forces_equal_time)
    assert end == pytest.approx(2.0 * result.metrics.all_forces_equal_time)
    assert 5.0 < end < 0.5 * result.time[-1]
    ax = plotting.plot_coupling_forces_onset(result)
    assert ax.get_xlim() == pytest.approx((0.0, end))
    assert "onset of braking" in ax.get_title()
    line = ax.get_lines()[0]
    inside = result.time <= end
    assert_array_equal(line.get_xdata(), result.time[inside])
    assert_array_equal(line.get_ydata(), result.coupling_force[inside, 0] / 1e3)
    ax = result.plot_coupling_forces(couplings=5, time_range=(2.0, 4.0))
    assert ax.get_lines()[0].get_xdata().min() >= 2.0
    with pytest.raises(ValueError, match="run forward"):
        plotting.plot_coupling_forces(result, time_range=(4.0, 2.0))
    assert onset_end(3.0, None) == 3.0 and onset_end(60.0, 1.0) == 5.0


def test_one_runs_peaks_say_where_and_when_and_mark_solid_couplings() -> None:
    """The peak figure gave no clue when a peak came (the freight train's at the stop) nor
    that buffers had gone solid; tension was blue here and red in the report."""
    from matplotlib.colors import to_hex

    import brakewave
    from brakewave.io.scenario_file import parse_scenario

    freight = brakewave.simulate(brakewave.load_scenario("freight-loco-15-wagons-mixed-load"))
    ax = plotting.plot_peak_forces(freight)
    texts = [t.get_text() for t in ax.texts]
    m = freight.metrics
    assert f"coupling 1 at {m.max_tension_time[0]:.2f} s" in texts[1]
    assert "max tension 162.2 kN" in texts[1] and "as the vehicles come to rest" in texts[1]
    compression, tension = ax.get_lines()[:2]
    assert to_hex(compression.get_color()) == "#1f77b4" and to_hex(tension.get_color()) == "#d62728"
    text = (
        'name = "c60"\ninitial_speed = "250 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
        'count = 60\n[solver]\nmax_time = "120 s"\n'
    )
    long = brakewave.simulate(parse_scenario(text, file="c60.toml"))
    ax = plotting.plot_peak_forces(long)
    rings = {line.get_label(): line for line in ax.get_lines()}
    solid = long.summary()["couplings_solid_in_compression"]
    assert solid and list(rings["buffers solid"].get_xdata()) == solid
    # several runs keep one colour per scenario
    ax = plotting.plot_peak_forces([freight, long])
    assert not any("coupling" in t.get_text() for t in ax.texts)


def test_the_peak_figure_of_a_long_train_keeps_its_labels_inside() -> None:
    """A loco and 79 coaches: the label of the peak at coupling 76 ran off the figure's right
    edge, the axis label off its left one ("−4000"), and the rings of solid buffers and of
    solid draw gear were the same open circle. Now a late peak's label sits left of it, the
    left margin fits the tick labels, and the draw gear's rings are squares."""
    import brakewave
    from brakewave.io.scenario_file import parse_scenario

    text = (
        'name = "l80"\ninitial_speed = "160 km/h"\n[[train]]\nvehicle = "loco-6axle-120t-disc"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 79\n'
    )
    run = brakewave.simulate(parse_scenario(text, file="l80.toml"))
    ax = plotting.plot_peak_forces(run, ax=plotting._file_axes())  # as `brakewave run` draws
    figure = ax.get_figure()
    figure.draw_without_rendering()  # lays the figure out as saving it does
    width = figure.bbox.width
    for label in ax.texts:
        box = label.get_window_extent()
        assert box.x0 >= 0.0 and box.x1 <= width, label.get_text()
    assert ax.yaxis.label.get_window_extent().x0 >= 0.0
    rings = {line.get_label(): line.get_marker() for line in ax.get_lines()}
    assert rings["buffers solid"] == "o" and rings["draw gear solid"] == "s"


def test_force_histories_mark_the_commands_and_the_phases() -> None:
    """A schedule's steps (service, release, emergency) were marked nowhere; the time all
    forces are equal and the standstill neither. A run whose onset of braking covers most of
    it (the schedule's) gets no separate onset figure."""
    import brakewave

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t-service"))
    ax = plotting.plot_coupling_forces(result)
    labels = [t.get_text().strip() for t in ax.texts]
    steps = [step.action for step in result.scenario.brake_command.schedule]
    assert labels[: len(steps)] == steps and labels[-2:] == ["forces equal", "standstill"]
    lines = {
        round(line.get_xdata()[0], 6) for line in ax.get_lines() if line.get_linestyle() == ":"
    }
    assert {float(step.time) for step in result.scenario.brake_command.schedule} <= lines
    assert "coupling_forces_onset.png" not in plotting.render_run_figures(result)
    founding = brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))
    assert "coupling_forces_onset.png" in plotting.render_run_figures(
        founding, ["coupling_forces_onset.png"]
    )


def test_braking_curve_and_force_map() -> None:
    """The braking curve is the front vehicle's speed against the distance from the command,
    ending at the stopping distance; a long train gets the force map (one line per coupling
    cannot be told apart), the founding train does not."""
    import brakewave
    from brakewave.io.scenario_file import parse_scenario

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))
    ax = plotting.plot_braking_curve(result)
    curve = ax.get_lines()[0]
    assert curve.get_xdata()[0] == pytest.approx(0.0)
    assert curve.get_xdata()[-1] == pytest.approx(result.metrics.stopping_distance, rel=1e-9)
    assert curve.get_ydata()[0] == pytest.approx(250.0) and curve.get_ydata()[-1] == 0.0
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["coaches-10x30t: 1,885.9 m"]
    assert result.plot_braking_curve().get_lines()[0].get_xdata()[-1] == curve.get_xdata()[-1]
    assert "coupling_force_map.png" not in plotting.render_run_figures(result)
    text = (
        'name = "c12"\ninitial_speed = "160 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
        "count = 12\n"
    )
    long = brakewave.simulate(parse_scenario(text, file="c12.toml"))
    ax = plotting.plot_coupling_force_map(long)
    (image,) = ax.get_images()
    assert image.get_array().shape == (11, long.time.size)
    bound = np.abs(long.coupling_force).max() / 1e3
    assert image.get_clim() == pytest.approx((-bound, bound))
    assert "coupling_force_map.png" in plotting.render_run_figures(long, ["coupling_force_map.png"])


def test_the_wsp_cylinder_pressure_says_the_wsp_acts_on_the_force() -> None:
    import brakewave

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t-wsp"))
    title = plotting.plot_brake_cylinder_pressure(result).get_title()
    assert "WSP acts on the force" in title


def test_compare_overlays_the_braking_curves(tmp_path) -> None:
    import brakewave

    runs = [
        brakewave.simulate(brakewave.load_scenario(c)) for c in ("coaches-10x30t", "loco120-9x30t")
    ]
    ax = plotting.plot_braking_curve(runs, labels=["a", "b"])
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend == [
        f"{k}: {r.metrics.stopping_distance:,.1f} m" for k, r in zip("ab", runs, strict=True)
    ]
    assert plotting.render_comparison_braking_curves(runs, None).startswith(PNG_SIGNATURE)


def test_acceleration_figure_marks_the_largest_deceleration() -> None:
    import brakewave

    result = brakewave.simulate(brakewave.load_scenario("loco120-9x30t"))
    ax = plotting.plot_acceleration(result)
    i = int(np.argmax(result.metrics.max_deceleration))
    assert ax.texts[0].get_text() == (
        f"max deceleration {result.metrics.max_deceleration[i]:.2f} m/s² (vehicle {i + 1})"
    )
    assert_array_equal(ax.get_lines()[0].get_ydata(), result.acceleration[:, 0])
    assert result.plot_acceleration().get_title() == "Acceleration: loco120-9x30t"


def test_coupling_travel_shows_the_share_of_the_stroke_used() -> None:
    """Nothing showed how far the buffers and draw gear travelled, nor how near their end of
    stroke: the shares per coupling (buffers up, draw gear down), their largest with the
    deflection in the legend, and the end of stroke drawn where the shares come near it."""
    import brakewave
    from brakewave.io.scenario_file import parse_scenario

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))
    m = result.metrics
    ax = plotting.plot_coupling_travel(result)
    buffers, draw_gear = ax.get_lines()[:2]
    assert_allclose(buffers.get_ydata(), 100.0 * m.buffer_stroke_used, rtol=1e-12)
    assert_allclose(draw_gear.get_ydata(), -100.0 * m.draw_gear_stroke_used, rtol=1e-12)
    j = int(np.argmax(m.buffer_stroke_used))
    assert buffers.get_label() == (
        f"buffers (compression): at most {100 * m.buffer_stroke_used[j]:.3g} % "
        f"(coupling {j + 1}, deflection {1e3 * m.max_compression_deflection[j]:.3g} mm)"
    )
    assert not any(line.get_ydata()[0] == 100.0 for line in ax.get_lines()[2:])
    assert "off the scale" in " ".join(t.get_text() for t in ax.texts)
    text = (
        'name = "c60"\ninitial_speed = "250 km/h"\n[[train]]\nvehicle = "coach-26m-disc"\n'
        'count = 60\n[solver]\nmax_time = "120 s"\n'
    )
    long = brakewave.simulate(parse_scenario(text, file="c60.toml"))
    ax = long.plot_coupling_travel()
    levels = {float(line.get_ydata()[0]) for line in ax.get_lines()[2:]}
    assert {100.0, -100.0} <= levels
    solid = long.summary()["couplings_solid_in_compression"]
    shares = ax.get_lines()[0].get_ydata()
    assert solid and [j + 1 for j in np.flatnonzero(shares > 100.0)] == solid


def test_the_onset_figure_marks_the_braking_phases() -> None:
    """The report marked the last brake applying and the first phases ending; the onset
    figure did not. Labels closer than a line's width share one text."""
    import brakewave

    result = brakewave.simulate(brakewave.load_scenario("coaches-10x30t"))
    m = result.metrics
    ax = plotting.plot_coupling_forces_onset(result)
    lines = {round(float(line.get_xdata()[0]), 9) for line in ax.get_lines()[9:]}
    for when in (np.max(m.brake_effective_time), np.max(m.first_phase_end_time)):
        assert round(float(when), 9) in lines
    labels = [t.get_text().strip() for t in ax.texts]
    assert "first phases over, last brake applies" in labels  # 1.67 and 1.75 s: one label
    whole = [t.get_text().strip() for t in plotting.plot_coupling_forces(result).texts]
    assert not any("first phases" in label for label in whole)


def test_a_callers_axes_keep_the_legend_inside() -> None:
    """On a caller's axes (subplots side by side) the legend went right of the axes, over
    the neighbour's, or off the figure's edge; the axes made here keep it outside."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(12, 4))
    left, right = figure.subplots(1, 2)
    result = FakeResult()
    plotting.plot_speed(result, ax=left)
    plotting.plot_coupling_forces(result, ax=right)
    figure.draw_without_rendering()
    for ax in (left, right):
        legend, frame = ax.get_legend().get_window_extent(), ax.get_window_extent()
        assert frame.x0 <= legend.x0 and legend.x1 <= frame.x1
    own = plotting.plot_speed(result)
    own.get_figure().draw_without_rendering()
    assert own.get_legend().get_window_extent().x0 >= own.get_window_extent().x1


def test_a_time_range_without_samples_says_what_the_run_has() -> None:
    """It failed with an IndexError."""
    with pytest.raises(
        ValueError,
        match=r"holds no output sample: the run has samples from 0 to 10 s, every 0\.2 s",
    ):
        plotting.plot_coupling_forces(FakeResult(), time_range=(100.0, 200.0))


def test_a_schedule_run_draws_the_brake_pipe_pressure() -> None:
    """The brake-pipe pressure figure, one line per vehicle in bar, for a schedule of
    commands (the founding case's emergency, a step to 0, gets none)."""
    import brakewave

    result = brakewave.simulate("coaches-10x30t-service")
    assert "brake_pipe_pressure.png" in plotting.render_run_figures(result)
    ax = plotting.plot_brake_pipe_pressure(result)
    lines = ax.get_lines()[: result.n_vehicles]
    assert np.array_equal(lines[9].get_ydata(), result.brake_pipe_pressure[:, 9] / 1e5)
    assert ax.get_ylabel() == "brake-pipe pressure [bar]"
    founding = brakewave.simulate("coaches-10x30t")
    assert "brake_pipe_pressure.png" not in plotting.render_run_figures(founding)
