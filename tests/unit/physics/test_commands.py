"""The distributor's response to a schedule of commands (brakewave.physics.commands)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import brakewave as bw
from brakewave.assembly import assemble, command_delays
from brakewave.errors import ScenarioError
from brakewave.physics import motion as pm
from brakewave.physics.commands import Rates, Target, pressure_path, service_target
from brakewave.scenario import BrakeCommand, CommandStep

P_MAX = 3.8e5
RATES = Rates(  # the P diagram: 10 % in 0.5 s, then to 3.8 bar at 4 s; release in 18 s
    first_phase_level=0.1 * P_MAX,
    first_phase_rate=0.1 * P_MAX / 0.5,
    application_rate=0.9 * P_MAX / 3.5,
    release_rate=P_MAX / 18.0,
)


def _at(path, t):
    return float(np.interp(t, *path))


def test_service_target_follows_the_reduction():
    """p = p_max · ΔBP / 1.5 bar (2.53 bar per bar for 3.8 bar, physics.md §1.2), capped at
    p_max; below the 0.3 bar minimum reduction nothing happens (physics.md §1.1)."""
    assert service_target(0.2e5, P_MAX, 1.5e5, 0.3e5) == 0.0
    assert_allclose(service_target(0.5e5, P_MAX, 1.5e5, 0.3e5), 3.8e5 / 3, rtol=1e-12)
    assert_allclose(service_target(0.5e5, P_MAX, 1.5e5, 0.3e5) / 0.5, 2.533e5, rtol=2e-4)
    assert service_target(2.0e5, P_MAX, 1.5e5, 0.3e5) == P_MAX


def test_an_emergency_alone_reproduces_the_filling_diagram():
    path = pressure_path([Target(1.0, P_MAX, lowers=False)], RATES)
    assert_allclose(path[0], [1.0, 1.5, 5.0], rtol=1e-12)  # rounding only
    assert_allclose(path[1], [0.0, 0.1 * P_MAX, P_MAX], rtol=1e-12)


def test_graduated_application_and_release():
    targets = [
        Target(0.0, P_MAX / 3, lowers=False),  # 0.5 bar reduction
        Target(10.0, 2 * P_MAX / 3, lowers=False),  # graduated further: 1.0 bar
        Target(20.0, 0.2 * P_MAX, lowers=True),  # graduated release
        Target(40.0, 0.0, lowers=True),  # full release
    ]
    path = pressure_path(targets, RATES)
    assert_allclose(_at(path, 9.9), P_MAX / 3, rtol=1e-12)
    assert_allclose(_at(path, 19.9), 2 * P_MAX / 3, rtol=1e-12)
    # release at p_max / 18 s from 2/3 p_max to 0.2 p_max takes (2/3 − 0.2) · 18 s = 8.4 s
    assert_allclose(_at(path, 20.0 + 8.4), 0.2 * P_MAX, rtol=1e-12)
    assert_allclose(_at(path, 24.2), 2 * P_MAX / 3 - 4.2 * RATES.release_rate, rtol=1e-12)
    assert _at(path, 60.0) == 0.0


def test_a_command_interrupts_the_movement():
    """A release arriving during the rise starts from the pressure reached then."""
    path = pressure_path([Target(0.0, P_MAX, lowers=False), Target(2.0, 0.0, lowers=True)], RATES)
    at_2s = 0.1 * P_MAX + RATES.application_rate * 1.5
    assert_allclose(_at(path, 2.0), at_2s, rtol=1e-12)
    assert_allclose(_at(path, 2.0 + at_2s / RATES.release_rate), 0.0, atol=1e-6)
    assert np.max(path[1]) == pytest.approx(at_2s, rel=1e-12)


def test_a_service_step_never_lowers_the_pressure():
    path = pressure_path(
        [Target(0.0, P_MAX, lowers=False), Target(10.0, P_MAX / 3, lowers=False)], RATES
    )
    assert _at(path, 30.0) == P_MAX


def _coaches(command: BrakeCommand):
    scenario = bw.load_scenario("coaches-10x30t")
    return scenario.model_copy(update={"brake_command": command, "initial_speed": 120 / 3.6})


def test_a_slow_brake_pipe_drop_does_not_brake():
    """Insensitivity: 0.5 bar at 0.004 bar/s (slower than 0.3 bar in 60 s, physics.md §1.6)
    leaves the brakes off; the same reduction at 0.1 bar/s applies them."""
    slow = BrakeCommand(
        kind="schedule",
        schedule=[{"time": 0, "action": "service", "reduction": "0.5 bar", "rate": "0.004 bar/s"}],
    )
    fast = BrakeCommand(
        kind="schedule",
        schedule=[{"time": 0, "action": "service", "reduction": "0.5 bar", "rate": "0.1 bar/s"}],
    )
    problem = assemble(_coaches(slow))
    assert np.all(problem.fill_f == 0.0)
    assert np.max(assemble(_coaches(fast)).fill_f) == pytest.approx(1 / 3, rel=1e-12)


def test_service_commands_travel_slower_than_emergency():
    """Service wave 180 m/s, emergency 250 m/s (physics.md §1.5)."""
    step = {"time": 0, "action": "service", "reduction": "1 bar"}  # (a release first is refused)
    scenario = _coaches(BrakeCommand(kind="schedule", schedule=[step]))
    emergency = command_delays(scenario)
    service = command_delays(scenario, scenario.brake_command.service_propagation_speed)
    assert_allclose(service, emergency * 250.0 / 180.0, rtol=1e-12)


def test_schedule_validation():
    with pytest.raises(ValueError, match="at least one"):
        BrakeCommand(kind="schedule")
    with pytest.raises(ValueError, match="time order"):
        BrakeCommand(
            kind="schedule",
            schedule=[{"time": 5, "action": "release"}, {"time": 1, "action": "release"}],
        )
    with pytest.raises(ValueError, match="kind = 'schedule'"):
        BrakeCommand(schedule=[{"time": 0, "action": "emergency"}])


def test_schedule_steps_reject_what_they_cannot_mean():
    """A service step without its reduction, a reduction or rate where none applies, and a
    release that would raise the reduction (it would apply the brake) are errors."""
    with pytest.raises(ValueError, match="needs its brake-pipe 'reduction'"):
        CommandStep(time=0, action="service")
    with pytest.raises(ValueError, match="does not use 'reduction' or 'rate'"):
        CommandStep(time=0, action="emergency", reduction=1e5, rate=1e4)
    with pytest.raises(ValueError, match="does not use 'rate'"):
        CommandStep(time=0, action="release", rate=1e4)
    steps = [
        {"time": 0, "action": "service", "reduction": "0.5 bar"},
        {"time": 10, "action": "release", "reduction": "1.2 bar"},
    ]
    with pytest.raises(ValueError, match=r"reduced by only 0.5 bar then.*0 … 0.5 bar"):
        BrakeCommand(kind="schedule", schedule=steps)
    steps[1]["reduction"] = "0.3 bar"  # graduated release: fine
    BrakeCommand(kind="schedule", schedule=steps)
    after_emergency = [
        {"time": 0, "action": "emergency"},
        {"time": 9, "action": "release", "reduction": "1 bar"},
    ]
    BrakeCommand(kind="schedule", schedule=after_emergency)


def test_a_user_mistake_in_a_schedule_names_the_file_and_step(tmp_path):
    path = tmp_path / "release.toml"
    path.write_text(
        'initial_speed = "100 km/h"\n[brake_command]\nkind = "schedule"\n'
        '[[brake_command.schedule]]\ntime = "0 s"\naction = "service"\nreduction = "0.5 bar"\n'
        '[[brake_command.schedule]]\ntime = "10 s"\naction = "release"\nreduction = "1.2 bar"\n'
        '[[train]]\nvehicle = "coach-26m-disc"\ncount = 2\n'
    )
    with pytest.raises(ScenarioError) as error:
        bw.load_scenario(path)
    message = str(error.value)
    assert "release.toml" in message and "brake_command" in message and "1.2 bar" in message


def test_the_service_case_runs_and_balances():
    """The packaged schedule (service, graduated, releases, emergency) closes its energy
    audit like the founding cases, and both engines agree on it (0.5 % as there)."""
    scenario = bw.load_scenario("coaches-10x30t-service")
    fast, ref = bw.simulate(scenario), bw.simulate(scenario, engine="scipy")
    assert fast.metrics.stopped and abs(fast.metrics.energy["residual"]) < 1e-6
    assert_allclose(fast.metrics.stopping_distance, ref.metrics.stopping_distance, rtol=5e-3)
    scale = max(fast.metrics.max_compression.max(), fast.metrics.max_tension.max())
    assert_allclose(fast.metrics.max_tension, ref.metrics.max_tension, atol=5e-3 * scale)
    pressure = fast.brake_cylinder_pressure[:, 0]
    released = (fast.time > 42.0) & (fast.time < 45.0)
    assert np.all(pressure[released] == 0.0)  # fully released before the emergency


def test_a_gradual_application_follows_the_brake_pipe():
    """1.5 bar at 0.01 bar/s from the release position: nothing until the pipe has dropped the
    minimum 0.3 bar (30 s), then the cylinder catches up with p = 2.53·ΔBP(t) (physics.md
    §1.2) at its filling rates and follows it to p_max at 150 s."""
    k = P_MAX / 1.5e5
    target = Target(30.0, P_MAX, lowers=False, ramp=k * 1e3, start=k * 0.3e5)
    path = pressure_path([target], RATES)
    assert _at(path, 29.9) == 0.0
    for t in (40.0, 90.0, 149.0):
        assert_allclose(_at(path, t), k * 1e3 * t, rtol=1e-12)  # on the pipe's line
    assert _at(path, 150.0) == pytest.approx(P_MAX, rel=1e-12) and _at(path, 300.0) == P_MAX
    # a release during the drop starts from the pressure reached
    released = pressure_path([target, Target(80.0, 0.0, lowers=True)], RATES)
    assert_allclose(_at(released, 80.0), k * 1e3 * 80.0, rtol=1e-12)
    assert _at(released, 120.0) == 0.0


def test_nothing_brakes_before_a_gradual_drop_reaches_the_minimum_reduction():
    """A drop of 1.0 bar at 0.02 bar/s, received at 0.2 s: the pipe passes the 0.3 bar
    minimum reduction 15 s later. Until then the cylinder stays empty; it then fills at the
    diagram's rates (first phase, then the rise) to the line 2.53·ΔBP(t) and follows it. (The
    path used to rise in a straight line from 0 at 0.2 s to the line's 0.76 bar at 15.2 s.)"""
    k = P_MAX / 1.5e5
    rate, arrival = 2e3, 0.2
    onset = arrival + 0.3e5 / rate
    line = Target(arrival, k * 1e5, lowers=False, ramp=k * rate, start=0.0, onset=onset)
    path = pressure_path([line], RATES)
    for t in (0.5, 5.0, 15.0, onset - 1e-9):
        assert _at(path, t) == 0.0
    assert_allclose(_at(path, onset + 0.25), 0.5 * RATES.first_phase_level, rtol=1e-12)
    for t in (30.0, 45.0):
        assert_allclose(_at(path, t), k * rate * (t - arrival), rtol=1e-12)  # on the line
    assert_allclose(_at(path, 60.0), k * 1e5, rtol=1e-12)  # capped at the 1 bar level


def test_a_fast_drop_fills_at_the_diagram_rates():
    """A drop faster than the cylinder can follow gives the filling diagram itself."""
    k = P_MAX / 1.5e5
    path = pressure_path([Target(0.0, P_MAX, lowers=False, ramp=k * 1e5, start=k * 0.3e5)], RATES)
    assert_allclose(_at(path, 0.5), 0.1 * P_MAX, rtol=1e-12)
    assert_allclose(_at(path, 4.0), P_MAX, rtol=1e-12)


def test_a_scheduled_slow_drop_brakes_gradually():
    """A service step of 1.5 bar at 0.02 bar/s: vehicle 1's cylinder rises at 2.53 bar per bar
    of pipe reduction as the pipe drops (full pressure would take 75 s), never ahead of it,
    and the train stops later than with a fast full-service drop."""
    steps = [{"time": 0, "action": "service", "reduction": "1.5 bar"}]
    fast = bw.simulate(_coaches(BrakeCommand(kind="schedule", schedule=steps)))
    steps[0]["rate"] = "0.02 bar/s"
    slow = bw.simulate(_coaches(BrakeCommand(kind="schedule", schedule=steps)))
    pressure = slow.brake_cylinder_pressure[:, 0]
    a, b = np.searchsorted(slow.time, 30.0), np.searchsorted(slow.time, 50.0)
    slope = (pressure[b] - pressure[a]) / (slow.time[b] - slow.time[a])
    assert_allclose(slope, P_MAX / 1.5e5 * 2e3, rtol=1e-9)  # 2.53 bar per bar, 0.02 bar/s
    assert_allclose(pressure[a], P_MAX / 1.5e5 * 2e3 * 30.0, rtol=0.01)  # after the wave
    assert np.all(pressure <= P_MAX / 1.5e5 * 2e3 * slow.time + 1e-6)  # never ahead of the pipe
    assert slow.metrics.stopping_distance > fast.metrics.stopping_distance + 100.0


def _vehicle_one_pressure(*steps):
    scenario = _coaches(BrakeCommand(kind="schedule", schedule=list(steps)))
    problem = assemble(scenario)
    start = problem.veh[0, pm.V_START]
    times = start + problem.fill_t[0, : problem.fill_n[0]]
    return times, problem.veh[0, pm.V_PMAX] * problem.fill_f[0, : problem.fill_n[0]]


def test_a_release_before_a_gradual_drop_has_braked_keeps_the_brakes_off():
    """1.0 bar at 0.02 bar/s reaches the 0.3 bar minimum after 15 s; a release at 5 s
    comes first, so the cylinder never fills."""
    path = _vehicle_one_pressure(
        {"time": 0, "action": "service", "reduction": "1.0 bar", "rate": "0.02 bar/s"},
        {"time": 5, "action": "release"},
    )
    assert np.max(path[1]) == 0.0


def test_a_fast_step_during_a_gradual_drop_takes_over():
    """A 1.5 bar drop at 0.02 bar/s, then at 10 s (before the distributor responded) a fast
    step to 1.0 bar: the driver holds the pipe at 1.0 bar, the cylinder at 2.53 bar."""
    path = _vehicle_one_pressure(
        {"time": 0, "action": "service", "reduction": "1.5 bar", "rate": "0.02 bar/s"},
        {"time": 10, "action": "service", "reduction": "1.0 bar"},
    )
    assert_allclose(_at(path, 100.0), P_MAX / 1.5, rtol=1e-12)
    assert np.max(path[1]) == pytest.approx(P_MAX / 1.5, rel=1e-12)


def test_a_release_is_judged_against_where_a_gradual_drop_has_got():
    """1.0 bar at 0.05 bar/s: at 10 s the pipe is down 0.5 bar, so a release to 0.8 bar
    would apply the brake: an error; a release to 0.4 bar is fine."""
    steps = [
        {"time": 0, "action": "service", "reduction": "1.0 bar", "rate": "0.05 bar/s"},
        {"time": 10, "action": "release", "reduction": "0.8 bar"},
    ]
    with pytest.raises(ValueError, match=r"reduced by only 0.5 bar then"):
        BrakeCommand(kind="schedule", schedule=steps)
    steps[1]["reduction"] = "0.4 bar"
    BrakeCommand(kind="schedule", schedule=steps)


@pytest.mark.parametrize("gap", [0.0, 0.001, 0.1, 0.3])
def test_an_emergency_just_after_a_release_brakes_every_vehicle(gap):
    """The emergency (250 m/s) overtakes a release (180 m/s) given just before it; the
    release used to arrive after it at the rear vehicles and release them for good, so the
    train never stopped (cylinders at 0.70 bar, "had not stopped at 300 s"). Now no vehicle
    the emergency reaches first is released, and every cylinder ends at its maximum."""
    steps = [
        CommandStep(time=0.0, action="service", reduction=0.5e5),
        CommandStep(time=5.0, action="release"),
        CommandStep(time=5.0 + gap, action="emergency"),
    ]
    scenario = bw.load_scenario("coaches-10x30t").updated(
        brake_command={"kind": "schedule", "schedule": [s.model_dump() for s in steps]},
        solver={"max_time": "300 s"},
        initial_speed="160 km/h",
    )
    result = bw.simulate(scenario)
    assert result.metrics.stopped
    p_max = result.brake_cylinder_pressure[-1].max()
    assert_allclose(result.brake_cylinder_pressure[-1], p_max, rtol=1e-12)
    assert 880.0 < result.metrics.stopping_distance < 1000.0


def test_the_brake_pipe_pressure_at_each_vehicle_follows_the_wave():
    """The brake-pipe pressure each vehicle's distributor sees (no output gave it): 5 bar
    until the wave arrives (distance / speed: the emergency 250 m/s, service and release
    180 m/s), then the driver's reduction as it left the valve: a 1.0 bar drop at
    0.02 bar/s as a ramp, a release back to 0.5 bar, an emergency to 0; and a release that
    an emergency overtakes on its way never arrives."""
    from brakewave.physics.commands import RUNNING_PRESSURE, brake_pipe_pressure
    from brakewave.scenario import CommandStep

    steps = [
        CommandStep(time=0.0, action="service", reduction=1e5, rate=2e3),
        CommandStep(time=60.0, action="release", reduction=0.5e5),
        CommandStep(time=80.0, action="emergency"),
    ]
    emergency, service = np.array([0.0, 1.0]), np.array([0.0, 1.4])
    t = np.array([0.0, 1.0, 1.4, 11.4, 30.0, 61.0, 61.5, 79.0, 80.5, 81.0])
    p = brake_pipe_pressure(t, steps, emergency, service) / 1e5
    assert RUNNING_PRESSURE == 5e5
    assert_allclose(p[:, 0], [5.0, 4.98, 4.972, 4.772, 4.4, 4.5, 4.5, 4.5, 0.0, 0.0])
    assert_allclose(p[:, 1], [5.0, 5.0, 5.0, 4.8, 4.428, 4.0, 4.5, 4.5, 4.5, 0.0])
    overtaken = [
        CommandStep(time=0.0, action="service", reduction=1e5),
        CommandStep(time=10.0, action="release"),
        CommandStep(time=10.2, action="emergency"),
    ]
    far = brake_pipe_pressure(np.array([5.0, 10.5, 11.0, 20.0]), overtaken, [2.0], [2.8])
    assert_allclose(far[:, 0] / 1e5, [4.0, 4.0, 4.0, 0.0])  # the release never arrives


def test_a_run_reports_the_brake_pipe_pressure_its_distributors_respond_to():
    """In a run, vehicle k's pipe has dropped the minimum reduction (0.3 bar) just when its
    cylinder starts filling, less the sensitivity delay: the output and the distributor
    agree. An emergency vents every vehicle's pipe at the wave's arrival."""
    from brakewave.assembly import wave_arrival_times

    schedule = [{"time": 0, "action": "service", "reduction": "1.0 bar", "rate": "0.02 bar/s"}]
    result = bw.simulate(_coaches(BrakeCommand(kind="schedule", schedule=schedule)))
    problem = assemble(result.scenario)
    for k in (0, 2):
        fills = problem.fill_f[k, : problem.fill_n[k]] > 0.0
        onset = problem.veh[k, pm.V_START] + problem.fill_t[k, np.argmax(fills) - 1]
        pipe = np.interp(onset - 0.2, result.time, result.brake_pipe_pressure[:, k])
        assert_allclose(pipe, 5e5 - 0.3e5, rtol=1e-6)  # 0.2 s: the sensitivity delay
    assert result.to_dataframe()["brake_pipe_pressure"].min() == pytest.approx(4e5)
    emergency = bw.simulate("coaches-10x30t")
    for k, arrival in enumerate(wave_arrival_times(emergency.scenario)):
        pipe = emergency.brake_pipe_pressure[:, k]
        assert np.all(pipe[emergency.time < arrival] == 5e5)
        assert np.all(pipe[emergency.time >= arrival] == 0.0)
