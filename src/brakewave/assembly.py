"""Turn a validated :class:`~brakewave.scenario.Scenario` into the flat arrays the kernels use.

This is the only place where objects become numbers in columns; the column layouts are defined
next to the force laws that read them (:mod:`brakewave.physics.motion`,
:mod:`brakewave.physics.coupling`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np

from brakewave.components import Coupling, Vehicle
from brakewave.errors import ScenarioError
from brakewave.physics import coupling as pc
from brakewave.physics import motion as pm
from brakewave.physics.adhesion import fluctuation_table
from brakewave.physics.brakes import (
    brake_gain,
    brake_onset_times,
    cylinder_area,
    element_gain,
    filling_table,
    friction_law,
    max_pressure,
    table_columns,
)
from brakewave.physics.commands import (
    Rates,
    Target,
    pipe_reductions,
    pressure_path,
    service_target,
)
from brakewave.physics.resistance import (
    GRAVITY,
    resistance_coefficients,
    running_resistance,
    train_resistance_laws,
)
from brakewave.scenario import Scenario

__all__ = [
    "Problem",
    "assemble",
    "coasting_deflections",
    "decide_track_brakes",
    "wave_arrival_times",
]

FloatArray = np.ndarray


@dataclass(frozen=True)
class Problem:
    """A scenario as arrays (SI units). ``veh`` and ``cpl`` rows follow the column layouts of
    :mod:`brakewave.physics.motion` and :mod:`brakewave.physics.coupling`."""

    n: int
    veh: FloatArray
    fill_t: FloatArray
    fill_f: FloatArray
    fill_n: np.ndarray
    cpl: FloatArray
    profile_x: FloatArray
    profile_g: FloatArray
    adh: FloatArray
    y0: FloatArray
    atol: FloatArray
    rtol: float
    t0: float
    t_end: float
    output_step: float
    max_steps: int
    diagram_end: FloatArray
    first_phase_end: FloatArray
    corners: FloatArray
    track_activation: FloatArray
    """Per vehicle, the speed [m/s] above which its rail brake is lowered (NaN: none)."""
    track_arrivals: FloatArray
    """When each emergency application of a rail-brake window reaches the vehicle [s]
    (shape (n, MG_WINDOWS); NaN where none): its activation speed is judged then."""
    hold_until: float = 0.0
    """[s] The last instant at which the command changes a brake force (the last corner of
    the cylinder pressures and of the rail brakes). A train whose vehicles are all held is
    at rest for good only from then on: until then a release may free it, so the engines
    end the run at a standstill only after it."""

    @property
    def model(self) -> tuple:
        """The parameter arrays as the compiled force laws take them:
        ``(veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh)``."""
        return (
            self.veh,
            self.fill_t,
            self.fill_f,
            self.fill_n,
            self.cpl,
            self.profile_x,
            self.profile_g,
            self.adh,
        )

    @functools.cached_property
    def equipped(self) -> np.ndarray:
        """Indices of the vehicles with brake equipment beyond the seed model
        (:func:`brakewave.physics.motion.equipped_vehicles`)."""
        return pm.equipped_vehicles(self.veh, self.y0.size > pm.state_size(self.n))

    @property
    def plain(self) -> bool:
        """Whether no vehicle has brake equipment beyond the seed model: the fast engine then
        integrates with the right-hand side compiled without it."""
        return self.equipped.size == 0

    @functools.cached_property
    def passes_tables(self) -> tuple:
        """What the right-hand side's SIMD passes for long trains read besides :attr:`model`
        (:func:`brakewave.physics.motion.rhs_passes`), worked out once per problem:
        ``(vt, ct, equipped)``, the vehicles' hot columns and the couplings' parameters
        transposed (:func:`brakewave.physics.motion.vehicle_table`,
        :func:`brakewave.physics.coupling.coupling_table`), and :attr:`equipped`."""
        return (pm.vehicle_table(self.veh), pc.coupling_table(self.cpl), self.equipped)

    @property
    def inertia(self) -> FloatArray:
        """Inertial mass m_i + ξ_i · m_tare,i of each vehicle [kg] (the payload does not
        rotate)."""
        return self.veh[:, pm.V_INERTIA]


def vehicle_centres(vehicles: tuple[Vehicle, ...]) -> FloatArray:
    """Distance of each vehicle's centre behind the front of the train [m]."""
    lengths = np.array([v.length for v in vehicles])
    return np.cumsum(lengths) - lengths / 2


def wave_arrival_times(scenario: Scenario, speed: float | None = None) -> FloatArray:
    """Time the command reaches each vehicle's distributor [s]: the command time plus the
    brake-pipe distance from the driver's brake valve divided by the propagation speed
    (``speed``, default the emergency ``propagation_speed``), or for an EP command the
    command time plus ``ep_delay`` for every vehicle. For a schedule, of its first step."""
    return scenario.brake_command.start_time + command_delays(scenario, speed)


def command_delays(scenario: Scenario, speed: float | None = None) -> FloatArray:
    """Delay from the driver's brake valve to each distributor [s] (see
    :func:`wave_arrival_times`)."""
    vehicles = scenario.train.vehicles
    command = scenario.brake_command
    if command.transmission == "ep":
        return np.full(len(vehicles), command.ep_delay)
    centres = vehicle_centres(vehicles)
    k = command.position - 1
    if k == 0:
        valve = 0.0
    elif k == len(vehicles) - 1:
        valve = float(scenario.train.length)
    else:
        valve = float(centres[k])
    return np.abs(centres - valve) / (speed or command.propagation_speed)


def _responses(scenario: Scenario) -> list[tuple[float, FloatArray, FloatArray]]:
    """Each distributor's response: its start time [s] and its diagram (times since the
    start [s], pressure / p_max [-])."""
    command = scenario.brake_command
    vehicles = scenario.train.vehicles
    if command.kind == "emergency":
        arrivals = wave_arrival_times(scenario)
        return [
            (arrivals[i] + v.distributor.sensitivity_delay, *filling_table(v.distributor))
            for i, v in enumerate(vehicles)
        ]
    emergency = command_delays(scenario)
    service = command_delays(scenario, command.service_propagation_speed)
    return [
        _scheduled_response(v, emergency[i], service[i], command.schedule)
        for i, v in enumerate(vehicles)
    ]


def _targets(vehicle: Vehicle, emergency: float, service: float, schedule) -> list[Target]:
    """The schedule as one distributor receives it (:mod:`brakewave.physics.commands`).

    The brake-pipe reduction is followed through the steps: a service step with a ``rate``
    drops the pipe gradually from the reduction the steps before it left, and the cylinder
    follows that drop (a gradual target); one slower than the insensitivity limit does not
    brake, though the pipe still drops.

    A command that a later one overtakes on its way down the pipe never reaches the vehicle:
    an emergency (250 m/s) given just after a release (180 m/s) vents the pipe ahead of the
    release's front, so that release arrives nowhere the emergency has already reached (it
    used to arrive after it and release the brakes for good)."""
    d = vehicle.distributor
    p_max = max_pressure(d, vehicle.mass_total)

    def level(reduction: float) -> float:
        return service_target(reduction, p_max, d.full_service_reduction, d.minimum_reduction)

    targets: list[Target] = []
    for step, now in zip(schedule, pipe_reductions(schedule), strict=True):
        delay = emergency if step.action == "emergency" else service
        arrival = step.time + delay + d.sensitivity_delay
        if step.action == "emergency":
            targets.append(Target(arrival, p_max, lowers=False))
        elif step.action == "release":
            targets.append(Target(arrival, level(step.reduction), lowers=True))
        elif step.rate is None:
            targets.append(Target(arrival, level(step.reduction), lowers=False))
        elif step.rate >= d.insensitivity_rate and level(step.reduction) > level(now):
            targets.append(
                Target(
                    arrival,
                    level(step.reduction),
                    lowers=False,
                    ramp=p_max * step.rate / d.full_service_reduction,
                    start=p_max * now / d.full_service_reduction,
                    onset=arrival + max(0.0, d.minimum_reduction - now) / step.rate,
                )
            )
    return _not_overtaken(targets)


def _not_overtaken(targets: list[Target]) -> list[Target]:
    """The commands (in the order given) that no later command reaches the vehicle before
    or with: a later one arriving first has overtaken it in the brake pipe."""
    kept: list[Target] = []
    first_later = math.inf
    for target in reversed(targets):
        if target.time < first_later:
            kept.append(target)
        first_later = min(first_later, target.time)
    return kept[::-1]


def _scheduled_response(vehicle: Vehicle, emergency: float, service: float, schedule):
    """One distributor's start time and diagram under a schedule of commands."""
    d = vehicle.distributor
    targets = _targets(vehicle, emergency, service, schedule)
    p_max = max_pressure(d, vehicle.mass_total)
    level_1 = d.first_phase_fraction * p_max
    rates = Rates(
        first_phase_level=level_1,
        first_phase_rate=level_1 / d.first_phase_time,
        application_rate=(p_max - level_1) / (d.filling_time - d.first_phase_time),
        release_rate=p_max / d.release_time,
    )
    times, pressures = pressure_path(targets, rates) if targets else (np.zeros(1), np.zeros(1))
    if times.size == 1:  # never brakes: a flat diagram of two points
        times, pressures = np.array([times[0], times[0] + 1.0]), np.zeros(2)
    return times[0], times - times[0], pressures / p_max


def _vehicle_row(vehicle: Vehicle, start: float, offset: float, resistance) -> FloatArray:
    """The vehicle's parameter row; ``start`` is its distributor's start time [s],
    ``resistance`` its running-resistance law in the train (None: resistance off)."""
    row = np.zeros(pm.N_VEHICLE_PARAMS)
    mass = vehicle.mass_total
    row[pm.V_INERTIA] = mass + vehicle.rotating_mass_fraction * vehicle.mass  # load: no ξ
    row[pm.V_MASS] = mass
    row[pm.V_START] = start
    row[pm.V_PMAX] = max_pressure(vehicle.distributor, mass)
    row[pm.V_K3] = row[pm.V_K5] = 1.0  # keeps the unused Karwatzki ratios finite
    row[pm.V_HP_FACTOR], row[pm.V_HP_SPEED] = 1.0, np.inf  # no high-power stage
    if vehicle.distributor.brake_position == "R":
        row[pm.V_HP_FACTOR] = vehicle.distributor.high_power_factor
        row[pm.V_HP_SPEED] = vehicle.distributor.high_power_speed
    brake = vehicle.brake
    if brake is not None:
        row[pm.V_AREA] = cylinder_area(brake)
        row[pm.V_OPPOSING] = brake.return_spring_force + brake.slack_adjuster_force
        row[pm.V_GAIN] = brake_gain(brake)
        row[pm.V_ELEMENT_GAIN] = element_gain(brake)
        law, k1, k2, k3, k4, k5 = friction_law(brake)
        row[pm.V_LAW], row[pm.V_FRICTION] = law, k1
        row[pm.V_K2], row[pm.V_K3], row[pm.V_K4], row[pm.V_K5] = k2, k3, k4, k5
        if brake.kind == "disc" and brake.pad_friction_curve is not None:
            curve = brake.pad_friction_curve
            _put_curve(row, pm.V_CURVE_COUNT, pm.V_CURVE, curve.speed, curve.friction)
    if resistance is not None:
        a, b, c, dv = resistance_coefficients(resistance, mass)
        row[pm.V_RES_A], row[pm.V_RES_B], row[pm.V_RES_C], row[pm.V_RES_DV] = a, b, c, dv
    row[pm.V_OFFSET] = offset
    return row


def _put_curve(row: FloatArray, count_column: int, first_column: int, speeds, values) -> None:
    """A table against speed into a vehicle row (:func:`brakewave.physics.brakes.curve_value`)."""
    row[count_column] = len(speeds)
    row[first_column : first_column + 2 * pm.CURVE_WIDTH] = table_columns(speeds, values)


def _track_brakes(scenario: Scenario, veh: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Fill the rail-brake columns: down from each emergency application's arrival at the
    vehicle plus the lowering delay until a later release reaches it (one window each, up to
    :data:`~brakewave.physics.motion.MG_WINDOWS`), while the vehicle runs above the release
    speed. Returns each vehicle's activation speed [m/s] (NaN: no rail brake) and the times
    its emergencies arrive (shape (n, MG_WINDOWS), NaN where none): a window's brake is
    lowered only if the vehicle runs at least that fast then, which
    :func:`decide_track_brakes` checks after a first run.

    A magnetic track brake is ``n · F_attraction · μ_Mg(v)``, an eddy-current brake
    ``1 · F_ECB(v)``: the kernel's law force × curve(v) holds both (a vehicle has one or the
    other)."""
    n = len(scenario.train.vehicles)
    activation = np.full(n, np.nan)
    arrivals = np.full((n, pm.MG_WINDOWS), np.nan)
    windows = _emergency_windows(scenario)
    for i, vehicle in enumerate(scenario.train.vehicles):
        mg, ecb = vehicle.track_brake, vehicle.eddy_current_brake
        brake = mg if mg is not None else ecb
        usable = (
            [(a, a + brake.delay, e) for a, e in windows[i] if e > a + brake.delay] if brake else []
        )
        if not usable:
            continue
        activation[i] = brake.activation_speed
        veh[i, pm.V_MG_WINDOWS] = len(usable)
        for k, (arrival, start, end) in enumerate(usable):
            arrivals[i, k] = arrival
            veh[i, pm.V_MG_STARTS + k] = start
            veh[i, pm.V_MG_ENDS + k] = end
        veh[i, pm.V_MG_RELEASE] = brake.release_speed
        veh[i, pm.V_MG_RISE] = brake.rise_time
        if mg is not None:
            veh[i, pm.V_MG_FORCE] = mg.magnet_count * mg.attraction_force
            _put_curve(
                veh[i], pm.V_MG_COUNT, pm.V_MG_CURVE, mg.friction.speed, mg.friction.friction
            )
        else:
            veh[i, pm.V_MG_FORCE] = 1.0
            _put_curve(veh[i], pm.V_MG_COUNT, pm.V_MG_CURVE, ecb.speed, ecb.force)
    return activation, arrivals


def _emergency_windows(scenario: Scenario) -> list[list[tuple[float, float]]]:
    """Per vehicle, (arrival of an emergency, arrival of the release that ends it or inf) for
    each emergency application of the command: a schedule's emergency opens one unless one is
    open; its release closes it."""
    command = scenario.brake_command
    vehicles = scenario.train.vehicles
    sensitivity = np.array([v.distributor.sensitivity_delay for v in vehicles])
    if command.kind == "emergency":
        return [[(float(a), np.inf)] for a in wave_arrival_times(scenario) + sensitivity]
    emergency = command_delays(scenario) + sensitivity
    service = command_delays(scenario, command.service_propagation_speed) + sensitivity
    windows: list[list[tuple[float, float]]] = [[] for _ in vehicles]
    opened = None
    for step in command.schedule:
        if step.action == "emergency" and opened is None:
            opened = step.time
        elif step.action == "release" and opened is not None:
            for i in range(len(vehicles)):
                windows[i].append((opened + emergency[i], step.time + service[i]))
            opened = None
    if opened is not None:
        for i in range(len(vehicles)):
            windows[i].append((opened + emergency[i], np.inf))
    if len(windows[0]) > pm.MG_WINDOWS:
        raise ScenarioError(
            f"the schedule has {len(windows[0])} emergency applications, each released "
            "before the next; the rail brakes can follow at most this many",
            field="brake_command.schedule",
            value=len(windows[0]),
            valid=f"≤ {pm.MG_WINDOWS} emergency applications",
        )
    return windows


def decide_track_brakes(problem: Problem, speed_at) -> Problem | None:
    """The problem without the rail-brake applications whose vehicle ran slower than its
    activation speed when that emergency reached it (None if every one is lowered).
    ``speed_at(i, t)`` gives vehicle i's speed [m/s] at time t from a first run: the run up
    to a rail brake's start does not depend on whether it is lowered."""
    veh = problem.veh
    slow = [
        (i, k)
        for i in np.flatnonzero(veh[:, pm.V_MG_FORCE] > 0.0)
        for k in range(int(veh[i, pm.V_MG_WINDOWS]))
        if veh[i, pm.V_MG_ENDS + k] > veh[i, pm.V_MG_STARTS + k]
        and abs(speed_at(i, problem.track_arrivals[i, k])) < problem.track_activation[i]
    ]
    if not slow:
        return None
    veh = veh.copy()
    for i, k in slow:
        veh[i, pm.V_MG_ENDS + k] = veh[i, pm.V_MG_STARTS + k]  # an empty window
    return replace(
        problem,
        veh=veh,
        corners=_corners_of(problem, veh),
        hold_until=_hold_until(veh, problem.fill_t, problem.fill_f, problem.fill_n),
    )


def _coupling_row(coupling: Coupling) -> FloatArray:
    row = np.zeros(pc.N_COUPLING_PARAMS)
    for offset, side in ((0, coupling.buffers), (pc.T_OFFSET, coupling.draw_gear)):
        row[offset + pc.S_SLACK] = side.slack
        row[offset + pc.S_PRELOAD] = side.preload
        row[offset + pc.S_PRECOMPRESSION] = side.precompression
        row[offset + pc.S_C1] = side.stiffness_1
        row[offset + pc.S_INFLECTION] = side.inflection_stroke
        row[offset + pc.S_C2] = side.stiffness_2
        row[offset + pc.S_STROKE] = side.stroke
        row[offset + pc.S_SOLID] = side.solid_stiffness
        row[offset + pc.C_BETA] = side.energy_absorption
    row[pc.C_DAMPING] = coupling.damping
    row[pc.C_TRANSITION] = coupling.transition_stroke
    return row


def _filling_tables(tables: list[tuple[FloatArray, FloatArray]]):
    """The diagrams padded into arrays: times, fractions and the count of each row."""
    width = max(len(t) for t, _ in tables)
    fill_t = np.zeros((len(tables), width))
    fill_f = np.zeros((len(tables), width))
    fill_n = np.zeros(len(tables), dtype=np.int64)
    for i, (times, fractions) in enumerate(tables):
        fill_t[i, : len(times)] = times
        fill_f[i, : len(times)] = fractions
        fill_n[i] = len(times)
    return fill_t, fill_f, fill_n


def coasting_deflections(
    veh: FloatArray, cpl: FloatArray, profile_x: FloatArray, profile_g: FloatArray, v0: float
) -> FloatArray:
    """Deflections [m] of the couplings of a train coasting at ``v0`` [m/s] before its brake
    command, in quasi-static equilibrium: every vehicle decelerates alike, at
    a = −Σ(R_i + G_i) / Σ(m_i + ξ_i·m_tare,i) under its running resistance R_i(v0) and gravity
    G_i, so coupling j carries P_j = Σ_(i≤j) ((m_i + ξ_i·m_tare,i)·a + R_i + G_i) (seed eq. 1
    with equal accelerations), on the middle of its hysteresis band (z = 0,
    P = (1 − β_0/2)·F_L). Without resistance on level track every P_j is zero and so are the
    deflections; otherwise a train started undeflected rang with forces up to twice these
    (8.5 kN in the couplings of 10 coaches at 250 km/h) before any brake acted."""
    n = veh.shape[0]
    speed = abs(v0)
    resistance = np.array(
        [
            running_resistance(
                speed, row[pm.V_RES_A], row[pm.V_RES_B], row[pm.V_RES_C], row[pm.V_RES_DV]
            )
            for row in veh
        ]
    )
    places = -veh[:, pm.V_OFFSET]  # each centre's place on the track at the start
    sections = np.searchsorted(profile_x, places, side="right") - 1
    grade = profile_g[np.clip(sections, 0, profile_g.size - 1)]
    retarding = np.sign(v0) * resistance + veh[:, pm.V_MASS] * GRAVITY * grade
    inertia = veh[:, pm.V_INERTIA]
    deceleration = retarding.sum() / inertia.sum()
    forces = np.cumsum(retarding - inertia * deceleration)[: n - 1]
    return np.array([_deflection_carrying(forces[j], cpl, j) for j in range(n - 1)])


def _deflection_carrying(force: float, cpl: FloatArray, j: int) -> float:
    """Deflection [m] at which coupling j carries ``force`` [N] (+ compression) on the middle
    of its hysteresis band at rest, ``(1 − β_0/2)·F_L(|d|)``: the loading curve of
    :func:`brakewave.physics.coupling.side_loading_force` inverted branch by branch (a
    force within the slack's zero stays at the slack's edge: 0 for no force)."""
    if force == 0.0:
        return 0.0
    k = 0 if force > 0.0 else pc.T_OFFSET
    row = cpl[j]
    target = abs(force) / (1.0 - 0.5 * row[k + pc.C_BETA])
    slack, preload, x1 = row[k + pc.S_SLACK], row[k + pc.S_PRELOAD], row[k + pc.S_PRECOMPRESSION]
    c1, x2, c2 = row[k + pc.S_C1], row[k + pc.S_INFLECTION], row[k + pc.S_C2]
    stroke, solid = row[k + pc.S_STROKE], row[k + pc.S_SOLID]
    f2 = preload + c1 * (x2 - x1)
    f3 = f2 + c2 * (stroke - x2)
    if target <= preload:
        s = target / preload * x1
    elif target <= f2:
        s = x1 + (target - preload) / c1
    elif target <= f3:
        s = x2 + (target - f2) / c2
    else:
        s = stroke + (target - f3) / solid
    return float(np.copysign(slack + s, force))


def _profile(scenario: Scenario) -> tuple[FloatArray, FloatArray]:
    profile = scenario.track.profile
    if profile is None:
        return np.zeros(1), np.array([scenario.track.gradient])
    return np.asarray(profile.position, float), np.asarray(profile.gradient, float)


def _tolerances(n: int, v0: float, kinetic: float, tol: float, size: int) -> FloatArray:
    """Absolute tolerances per state component: the relative tolerance times a scale of each
    quantity (1 m for the front position, 0.1 m for deflections, 1 m/s for speeds, 1 for the
    hysteresis states, the initial kinetic energy for the work integrals, 1 kN for the WSP
    forces and 1 for the WSP modes: docs/model.md, "Numerics")."""
    atol = np.empty(size)
    atol[0] = tol * 1.0
    atol[1:n] = tol * 0.1
    atol[n : 2 * n] = tol * 1.0
    atol[2 * n : 3 * n - 1] = tol * 1.0
    atol[3 * n - 1 : 4 * n + 2] = tol * max(kinetic, 1.0)
    atol[4 * n + 2 : 5 * n + 2] = tol * 1.0e3
    atol[5 * n + 2 :] = tol * 1.0
    return atol


def _adhesion(scenario: Scenario, veh: FloatArray) -> tuple[FloatArray, bool]:
    """Fill the WSP and adhesion columns; returns the fluctuation table and whether any
    vehicle is adhesion-limited (then the WSP limits are states)."""
    adhesion = scenario.track.adhesion
    n = len(scenario.train.vehicles)
    if adhesion is None or all(v.wsp is None for v in scenario.train.vehicles):
        return np.ones((n, 2)), False
    along_track = adhesion.correlation_distance is not None
    if along_track:  # from behind the last vehicle to the farthest the front can run
        origin = -float(veh[:, pm.V_OFFSET].max()) - adhesion.correlation_distance
        extent = scenario.initial_speed * scenario.solver.max_time - origin
        correlation = adhesion.correlation_distance
    else:
        origin, extent, correlation = 0.0, scenario.solver.max_time, adhesion.correlation_time
    step, table = fluctuation_table(
        n, scenario.seed, adhesion.scatter, correlation, extent, along_track=along_track
    )
    sections = adhesion.sections
    for i, vehicle in enumerate(scenario.train.vehicles):
        if vehicle.wsp is None:
            continue
        wsp = vehicle.wsp
        veh[i, pm.V_WSP_UTIL] = wsp.utilisation
        veh[i, pm.V_WSP_TAU] = wsp.response_time
        veh[i, pm.V_WSP_CYCLE] = 1.0 if wsp.control == "cycle" else 0.0
        veh[i, pm.V_WSP_LOW] = 2.0 * wsp.utilisation - 1.0
        veh[i, pm.V_WSP_DUMP] = 1.0 / wsp.dump_time
        veh[i, pm.V_WSP_REAPPLY] = 1.0 / wsp.reapply_time
        veh[i, pm.V_WSP_SWITCH] = 1.0 / wsp.switch_time
        veh[i, pm.V_ADH_MEAN] = adhesion.mean
        if along_track:
            veh[i, pm.V_ADH_DT] = 0.0
            veh[i, pm.V_ADH_DX] = step
            veh[i, pm.V_ADH_X0] = origin
        else:
            veh[i, pm.V_ADH_DT] = step
        veh[i, pm.V_ADH_SECTIONS] = len(sections)
        for k, section in enumerate(sections):
            veh[i, pm.V_ADH_SECTION + k] = section.start
            veh[i, pm.V_ADH_SECTION + pm.SECTION_WIDTH + k] = section.end
            veh[i, pm.V_ADH_SECTION + 2 * pm.SECTION_WIDTH + k] = section.factor
    return table, True


def assemble(scenario: Scenario, tolerance: float | None = None) -> Problem:
    """Flatten ``scenario`` into a :class:`Problem`; ``tolerance`` overrides the scenario's."""
    vehicles = scenario.train.vehicles
    n = len(vehicles)
    responses = _responses(scenario)
    centres = vehicle_centres(vehicles)
    laws = train_resistance_laws(vehicles) if scenario.running_resistance else [None] * n
    veh = np.array(
        [_vehicle_row(v, responses[i][0], centres[i], laws[i]) for i, v in enumerate(vehicles)]
    )
    track_activation, track_arrivals = _track_brakes(scenario, veh)
    adh, wsp = _adhesion(scenario, veh)
    cpl = np.array([_coupling_row(c) for c in scenario.train.couplings]).reshape(
        max(n - 1, 0), pc.N_COUPLING_PARAMS
    )
    if n == 1:  # keep a dummy row so the kernels' array types stay fixed
        cpl = np.zeros((1, pc.N_COUPLING_PARAMS)) + 1.0
    fill_t, fill_f, fill_n = _filling_tables([(t, f) for _, t, f in responses])
    last = fill_n - 1
    veh[:, pm.V_FILL_END] = fill_t[np.arange(n), last]  # read by the kernel for speed
    veh[:, pm.V_FILL_LAST] = fill_f[np.arange(n), last]
    profile_x, profile_g = _profile(scenario)
    v0 = scenario.initial_speed
    y0 = np.zeros(pm.state_size(n, wsp))
    y0[n : 2 * n] = v0
    if n > 1:  # the couplings as a train coasting at v0 has them (zero without resistance)
        y0[1:n] = coasting_deflections(veh, cpl, profile_x, profile_g, v0)
    if wsp:  # a lagged limit starts at the usable adhesion of the start, a cycle idle
        start = veh[:, pm.V_WSP_UTIL] * veh[:, pm.V_ADH_MEAN] * adh[:, 0] * veh[:, pm.V_MASS]
        lagged = veh[:, pm.V_WSP_CYCLE] == 0.0
        y0[4 * n + 2 : 5 * n + 2] = np.where(lagged, start * GRAVITY, 0.0)
        y0[5 * n + 2 :] = -1.0
    tol = scenario.solver.tolerance if tolerance is None else tolerance
    kinetic = 0.5 * float(veh[:, pm.V_INERTIA].sum()) * v0**2
    diagram_end = veh[:, pm.V_START] + fill_t[np.arange(n), fill_n - 1]
    first_phase_end = veh[:, pm.V_START] + np.array(
        [_first_phase_duration(v, fill_t[i], fill_n[i]) for i, v in enumerate(vehicles)]
    )
    return Problem(
        n=n,
        veh=veh,
        fill_t=fill_t,
        fill_f=fill_f,
        fill_n=fill_n,
        cpl=cpl,
        profile_x=profile_x,
        profile_g=profile_g,
        adh=adh,
        y0=y0,
        atol=_tolerances(n, v0, kinetic, tol, y0.size),
        rtol=tol,
        t0=0.0,
        t_end=scenario.solver.max_time,
        output_step=scenario.solver.output_step,
        max_steps=scenario.solver.max_steps,
        diagram_end=diagram_end,
        first_phase_end=first_phase_end,
        corners=_corners(veh, fill_t, fill_f, fill_n, adh if wsp else None),
        track_activation=track_activation,
        track_arrivals=track_arrivals,
        hold_until=_hold_until(veh, fill_t, fill_f, fill_n),
    )


def _corners_of(problem: Problem, veh: FloatArray) -> FloatArray:
    """:func:`_corners` of ``problem`` with the vehicle rows ``veh``."""
    wsp = problem.y0.size > pm.state_size(problem.n)
    adh = problem.adh if wsp else None
    return _corners(veh, problem.fill_t, problem.fill_f, problem.fill_n, adh)


def _corners(veh, fill_t, fill_f, fill_n, adh=None) -> FloatArray:
    """Times at which a brake force has a corner (sorted): those of the command
    (:func:`_command_corners`) and the sample times of the adhesion. The engines end a step
    on each, so that no step straddles a kink of the right-hand side."""
    grid = np.zeros(0)
    if adh is not None:  # the adhesion samples in time, linear between them
        dt = veh[veh[:, pm.V_WSP_UTIL] > 0.0, pm.V_ADH_DT][0]
        if dt > 0.0:  # (a field along the track has its kinks at places, not times)
            grid = dt * np.arange(adh.shape[1])
    return np.unique(np.concatenate([_command_corners(veh, fill_t, fill_f, fill_n), grid]))


def _command_corners(veh, fill_t, fill_f, fill_n) -> FloatArray:
    """The corners the command gives the brake forces: the breakpoints of every filling
    diagram, the instant each brake force starts, the instants the track brakes drop, have
    risen to their full force, and lift."""
    times = [veh[i, pm.V_START] + fill_t[i, : fill_n[i]] for i in range(veh.shape[0])]
    onset = brake_onset_times(veh, fill_t, fill_f, fill_n)
    rail = veh[:, pm.V_MG_FORCE] > 0.0
    w = pm.MG_WINDOWS
    starts = veh[rail, pm.V_MG_STARTS : pm.V_MG_STARTS + w]
    risen = starts + veh[rail, pm.V_MG_RISE][:, None]  # the end of the force's rise
    track = np.concatenate(
        [starts.ravel(), risen.ravel(), veh[rail, pm.V_MG_ENDS : pm.V_MG_ENDS + w].ravel()]
    )
    track = track[np.isfinite(track) & (track > 0.0)]
    return np.concatenate([*times, onset[np.isfinite(onset)], track])


def _hold_until(veh, fill_t, fill_f, fill_n) -> float:
    """:attr:`Problem.hold_until`: the latest of the command's corners (not the adhesion's
    samples: they go on to the time limit)."""
    corners = _command_corners(veh, fill_t, fill_f, fill_n)
    corners = corners[np.isfinite(corners)]
    return float(corners.max()) if corners.size else 0.0


def _first_phase_duration(vehicle: Vehicle, times: FloatArray, count: int) -> float:
    """Duration of the first phase [s]: the parameter, or for a table the time at which the
    diagram first reaches 10 % of the maximum."""
    distributor = vehicle.distributor
    if distributor.table is None:
        return distributor.first_phase_time
    fractions = np.asarray(distributor.table.pressure_fraction)
    return float(np.interp(0.1, np.maximum.accumulate(fractions), times[:count]))
