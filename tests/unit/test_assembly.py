"""From a scenario to the kernels' arrays (brakewave.assembly)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from brakewave.assembly import assemble, vehicle_centres, wave_arrival_times
from brakewave.components import Davis, Distributor, FillingTable, GradientProfile, Track
from brakewave.physics import coupling as pc
from brakewave.physics import motion as pm
from brakewave.scenario import BrakeCommand, SolverSettings

C_WAVE = 250.0  # m/s, the packaged propagation speed


def _with_command(scenario, **kwargs):
    return scenario.model_copy(update={"brake_command": BrakeCommand(**kwargs)})


def test_vehicle_centres(make_scenario, coach):
    short = coach.model_copy(update={"length": 20.0})
    s = make_scenario(vehicles=(coach, short, coach))
    # Sums of lengths: exact in doubles for these values.
    assert_allclose(vehicle_centres(s.train.vehicles), [13.0, 36.0, 59.0], rtol=0)


def test_wave_arrival_valve_at_front(make_scenario):
    s = _with_command(make_scenario(n=10), time=1.0, position=1)
    centres = 13.0 + 26.0 * np.arange(10)
    # distance / 250 m/s plus the command time: rounding only.
    assert_allclose(wave_arrival_times(s), 1.0 + centres / C_WAVE, rtol=1e-14)


def test_wave_arrival_valve_at_rear(make_scenario):
    s = _with_command(make_scenario(n=10), position=10)
    centres = 13.0 + 26.0 * np.arange(10)
    # The valve at the rear end of the last vehicle (260 m): rounding only.
    assert_allclose(wave_arrival_times(s), (260.0 - centres) / C_WAVE, rtol=1e-14)


def test_wave_arrival_valve_in_the_middle(make_scenario):
    s = _with_command(make_scenario(n=10), position=4, propagation_speed=200.0)
    centres = 13.0 + 26.0 * np.arange(10)
    # The valve at the centre of vehicle 4: rounding only.
    assert_allclose(wave_arrival_times(s), np.abs(centres - centres[3]) / 200.0, atol=1e-15)
    assert wave_arrival_times(s)[3] == 0.0


def test_vehicle_rows(make_scenario, coach):
    heavy = coach.model_copy(update={"mass": 40e3, "load": 10e3})
    s = make_scenario(vehicles=(coach, heavy))
    p = assemble(s)
    arrivals = wave_arrival_times(s)
    assert p.n == 2 and p.veh.shape == (2, pm.N_VEHICLE_PARAMS)
    # Products and sums of the component values: rounding only.
    assert_allclose(p.veh[:, pm.V_MASS], [30e3, 50e3], rtol=1e-15)
    # the rotating mass is ξ of the vehicle's own mass: the 10 t load adds no rotating mass
    assert_allclose(p.inertia, [30e3 * 1.048, 40e3 * 1.048 + 10e3], rtol=1e-15)
    assert_allclose(p.veh[:, pm.V_START], arrivals + 0.2, rtol=1e-15)
    assert_allclose(p.veh[:, pm.V_PMAX], 3.8e5, rtol=1e-15)
    assert_allclose(p.veh[:, pm.V_AREA], np.pi * 0.245**2 / 4, rtol=1e-14)
    assert_allclose(p.veh[:, pm.V_OPPOSING], 2200.0, rtol=1e-15)
    assert_allclose(p.veh[:, pm.V_GAIN], 2.1 * 8 * 0.5 / 0.92 * 0.9, rtol=1e-14)
    assert_allclose(p.veh[:, pm.V_FRICTION], 0.35, rtol=1e-15)
    assert_allclose(p.veh[:, pm.V_OFFSET], [13.0, 39.0], rtol=1e-15)
    # Resistance is off in make_scenario.
    assert np.all(p.veh[:, pm.V_RES_A : pm.V_RES_DV + 1] == 0.0)


def test_resistance_switch(make_scenario, coach):
    v = coach.model_copy(update={"resistance": Davis(a=500.0, b=2.0, c=3.0, headwind=1.0)})
    on = assemble(make_scenario(vehicles=(v,), running_resistance=True))
    off = assemble(make_scenario(vehicles=(v,), running_resistance=False))
    assert list(on.veh[0, pm.V_RES_A : pm.V_RES_DV + 1]) == [500.0, 2.0, 3.0, 1.0]
    assert np.all(off.veh[0, pm.V_RES_A : pm.V_RES_DV + 1] == 0.0)


def test_unbraked_vehicle_has_no_brake_force(make_scenario, coach):
    p = assemble(make_scenario(vehicles=(coach, coach.model_copy(update={"brake": None}))))
    for col in (pm.V_AREA, pm.V_OPPOSING, pm.V_GAIN, pm.V_FRICTION):
        assert p.veh[1, col] == 0.0


def test_coupling_rows(make_scenario, uic_coupling):
    p = assemble(make_scenario(n=3))
    assert p.cpl.shape == (2, pc.N_COUPLING_PARAMS)
    for offset, side in ((0, uic_coupling.buffers), (pc.T_OFFSET, uic_coupling.draw_gear)):
        row = p.cpl[1]
        assert row[offset + pc.S_SLACK] == side.slack
        assert row[offset + pc.S_PRELOAD] == side.preload
        assert row[offset + pc.S_PRECOMPRESSION] == side.precompression
        assert row[offset + pc.S_C1] == side.stiffness_1
        assert row[offset + pc.S_INFLECTION] == side.inflection_stroke
        assert row[offset + pc.S_C2] == side.stiffness_2
        assert row[offset + pc.S_STROKE] == side.stroke
        assert row[offset + pc.S_SOLID] == side.solid_stiffness
        assert row[offset + pc.C_BETA] == side.energy_absorption
    assert p.cpl[0, pc.C_DAMPING] == uic_coupling.damping
    assert p.cpl[0, pc.C_TRANSITION] == uic_coupling.transition_stroke


def test_single_vehicle_keeps_a_dummy_coupling_row(make_scenario):
    p = assemble(make_scenario(n=1))
    assert p.cpl.shape == (1, pc.N_COUPLING_PARAMS)
    assert p.y0.size == pm.state_size(1)


def test_filling_tables_are_padded(make_scenario, coach):
    table = Distributor(
        table=FillingTable(time=[0, 1, 2, 3, 4], pressure_fraction=[0, 0.2, 0.4, 0.8, 1])
    )
    v2 = coach.model_copy(update={"distributor": table})
    p = assemble(make_scenario(vehicles=(coach, v2)))
    assert list(p.fill_n) == [3, 5]
    assert p.fill_t.shape == (2, 5)
    assert list(p.fill_t[0, :3]) == [0.0, 0.5, 4.0]
    assert list(p.fill_f[1]) == [0, 0.2, 0.4, 0.8, 1.0]


def test_initial_state_and_tolerances(make_scenario):
    s = make_scenario(n=3, initial_speed=50.0)
    p = assemble(s, tolerance=1e-7)
    n = 3
    assert np.all(p.y0[n : 2 * n] == 50.0)
    assert np.all(np.delete(p.y0, np.arange(n, 2 * n)) == 0.0)
    assert p.rtol == 1e-7
    kinetic = 0.5 * p.inertia.sum() * 50.0**2
    # Documented scales: 1 m, 0.1 m, 1 m/s, 1, KE0; rounding only.
    assert_allclose(p.atol[0], 1e-7, rtol=1e-15)
    assert_allclose(p.atol[1:n], 1e-8, rtol=1e-15)
    assert_allclose(p.atol[n : 2 * n], 1e-7, rtol=1e-15)
    assert_allclose(p.atol[2 * n : 3 * n - 1], 1e-7, rtol=1e-15)
    assert_allclose(p.atol[3 * n - 1 :], 1e-7 * kinetic, rtol=1e-15)
    assert assemble(s).rtol == s.solver.tolerance


def test_solver_settings_are_copied(make_scenario):
    s = make_scenario(n=2, solver=SolverSettings(max_time=123.0, output_step=0.05, max_steps=1000))
    p = assemble(s)
    assert (p.t0, p.t_end, p.output_step, p.max_steps) == (0.0, 123.0, 0.05, 1000)


def test_braking_phase_times(make_scenario):
    s = make_scenario(n=3)
    p = assemble(s)
    start = wave_arrival_times(s) + 0.2
    # Sums of the distributor's times: rounding only.
    assert_allclose(p.first_phase_end, start + 0.5, rtol=1e-14)
    assert_allclose(p.diagram_end, start + 4.0, rtol=1e-14)


def test_gradient_profile(make_scenario):
    profile = GradientProfile(position=[0.0, 500.0], gradient=[0.001, -0.002])
    p = assemble(make_scenario(n=1, track=Track(profile=profile)))
    assert list(p.profile_x) == [0.0, 500.0]
    assert list(p.profile_g) == [0.001, -0.002]
    q = assemble(make_scenario(n=1, track=Track(gradient=0.004)))
    assert list(q.profile_g) == [0.004]


@pytest.mark.parametrize("position", [1, 2, 3])
def test_start_times_follow_the_wave(make_scenario, position):
    s = _with_command(make_scenario(n=3), position=position, time=0.5)
    p = assemble(s)
    # Arrival plus the 0.2 s sensitivity delay of the packaged distributor: rounding only.
    assert_allclose(p.veh[:, pm.V_START], wave_arrival_times(s) + 0.2, rtol=1e-15)


def test_ep_command_reaches_every_distributor_at_once(make_scenario):
    """EP transmission: no wave; the command reaches every distributor ep_delay after it,
    and each cylinder starts after the distributor's own sensitivity delay on top (the EP
    valves act on the pipe at each vehicle; docs/brake-equipment.md)."""
    from brakewave.assembly import wave_arrival_times
    from brakewave.scenario import BrakeCommand

    scenario = make_scenario(n=5)
    ep = scenario.model_copy(
        update={"brake_command": BrakeCommand(time=1.5, transmission="ep", ep_delay=0.3)}
    )
    assert np.array_equal(wave_arrival_times(ep), np.full(5, 1.8))
    sensitivity = scenario.train.vehicles[0].distributor.sensitivity_delay
    assert sensitivity == 0.2
    assert_allclose(assemble(ep).veh[:, pm.V_START], 1.8 + sensitivity, rtol=1e-15)
    pneumatic = wave_arrival_times(scenario)
    assert np.all(np.diff(pneumatic) > 0)  # the wave, front to rear


@pytest.mark.parametrize(
    "force", [0.0, 1e3, 59e3, 60e3, 2e5, 1.2e6, 3e6, -1e3, -49e3, -1e5, -6e5, -2e6]
)
def test_the_coasting_deflection_carries_its_force_on_every_branch(make_scenario, force):
    """The inverse of the loading curve (preload, both stiffnesses, solid; compression and
    tension) on the middle of the hysteresis band: coupling_force(d, 0, z=0) = P."""
    from brakewave.assembly import _deflection_carrying

    p = assemble(make_scenario(n=2))
    d = _deflection_carrying(force, p.cpl, 0)
    assert_allclose(pc.coupling_force(d, 0.0, 0.0, p.cpl, 0), force, rtol=1e-12, atol=1e-6)
    assert np.sign(d) == np.sign(force)
