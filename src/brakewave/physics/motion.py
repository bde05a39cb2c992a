"""Equations of motion of the train (seed eq. 1) as one right-hand side for the integrators.

For vehicle i (1 = front), with coupling forces P_j positive in compression (P_0 = P_n = 0)::

    (m_i + ξ_i·m_tare,i) · ẍ_i = P_i − P_(i−1) − s_i·F_f,i(t, v_i) − s_i·R_i(|v_i|) − m_i·g·i(x_i)

where ``s_i`` = ±1 is the direction of motion of vehicle i (friction and resistance oppose
the motion), i(x) the gradient at the vehicle's centre (rise/run, positive uphill) and F_f,i
the friction brake force (:mod:`brakewave.physics.brakes`, limited by the WSP,
:mod:`brakewave.physics.adhesion`) plus a track or eddy-current brake force. The inertia
includes the rotating mass ξ_i of the vehicle's tare mass (a payload does not rotate);
gravity and resistance act on m_i alone (physics.md §3.2).
A vehicle whose speed reaches zero is *stuck* (held by its brake): its speed and acceleration
are zero until the other forces on it exceed what its brake can hold. The integrator handles
the switch as an event, so the law needs no smoothing at standstill.

State vector ``y`` (n vehicles, n − 1 couplings)::

    y[0]                x_1, distance covered by the front vehicle [m]
    y[1 : n]            d_j = x_(j+1) − x_j, coupling deflections, + compression [m]
    y[n : 2n]           v_i, speeds [m/s]
    y[2n : 3n−1]        z_j, coupling hysteresis states [-]
    y[3n−1 : 4n−1]      brake work of each vehicle ∫ F_f,i · s_i v_i dt (s_i v_i = |v_i|) [J]
    y[4n−1]             resistance work, all vehicles [J]
    y[4n]               gravity work, all vehicles [J]
    y[4n+1]             work done on the couplings ∫ Σ P_j ḋ_j dt [J]
    y[4n+2 : 5n+2]      WSP force taken off δ_i (control "cycle") or force limit L_i
                        ("lag") [N]
    y[5n+2 : 6n+2]      WSP valve mode s_i [-] (−1 reapplying, +1 dumping; "cycle")
                        (both only when the track has an adhesion model and a vehicle has
                        WSP; :mod:`brakewave.physics.adhesion`)

The work integrals make the energy audit a check of the force bookkeeping (each force counted
once, with its sign); they are advanced by the same stages as the motion, so the audit does not
measure the integration's accuracy (the convergence tests do; docs/model.md).
"""

from __future__ import annotations

import numpy as np

from brakewave.components.brake import MAX_CURVE_POINTS
from brakewave.numerics.compile import kernel, specialised
from brakewave.physics.adhesion import available_adhesion, section_factor, wsp_cycle
from brakewave.physics.brakes import (
    CONSTANT,
    CURVE,
    curve_value,
    disc_brake_force,
    friction_brake_force,
    pressure_fraction,
    rail_window,
    track_brake_force,
)
from brakewave.physics.coupling import coupling_force, coupling_pass, hysteresis_rate
from brakewave.physics.resistance import GRAVITY, running_resistance

__all__ = [
    "EQUIPMENT",
    "HOT_COLUMNS",
    "N_VEHICLE_PARAMS",
    "PASSES_FROM",
    "equipped_vehicles",
    "evaluate_forces",
    "evaluate_samples",
    "force_buffers",
    "holding_margin",
    "passes_work",
    "rhs_kernel",
    "rhs_passes",
    "state_size",
    "train_rhs",
    "vehicle_positions",
    "vehicle_table",
]

EQUIPMENT = True
"""Compile the brake equipment beyond the seed model into :func:`rhs_kernel`: the high-power
stage of position R, friction laws other than constant pad friction (tread blocks, μ(v)
tables), wheel-slide protection and adhesion, track and eddy-current brakes. Always True in
the package. ``benchmarks/run_benchmarks.py`` compiles a copy of the package with it False
(the seed model's kernel, which numba prunes to eq. (1)–(2)) to measure what the equipment
costs the founding case when it is unused (budget: 10 %)."""

# Column layout of one vehicle's parameter row (assembly.py fills it). What the right-hand
# side reads for every vehicle comes first: the seed model's parameters, then the switches of
# the other equipment (read even when it is unused), so that the hot path reads the first
# 17 columns of a row and no more; the tables follow. (Moving the switches here from the far
# end of the row made the 200-coach train about 3 % faster.)
V_INERTIA, V_MASS, V_START, V_PMAX, V_AREA, V_OPPOSING, V_GAIN, V_FRICTION = range(8)
V_RES_A, V_RES_B, V_RES_C, V_RES_DV, V_OFFSET = range(8, 13)
V_LAW, V_HP_SPEED, V_MG_FORCE, V_WSP_UTIL = range(13, 17)
"""Friction law (brakes.py); position R's high-power stage acts above V_HP_SPEED (∞: none);
track or eddy-current brake force (0: none); WSP utilisation η (0: no WSP limit)."""
V_FILL_END, V_FILL_LAST = 17, 18
"""The last breakpoint of the vehicle's filling diagram: its time since the distributor's
start [s] and its pressure fraction [-] (copies of the tables' last entries, which
:func:`brakewave.assembly.assemble` writes). A vehicle past it, as most are most of the time,
gets its pressure from its own row without reading the tables."""
V_HP_FACTOR, V_ELEMENT_GAIN, V_K2, V_K3, V_K4, V_K5 = range(19, 25)
"""Position R: pressure factor (1: none). V_FRICTION holds k1 (μ of a constant law); V_K2 …
V_K5 the Karwatzki terms (brakes.py)."""
CURVE_WIDTH = MAX_CURVE_POINTS
V_CURVE_COUNT = 25
V_CURVE = 26  # pad μ(v): speeds in V_CURVE … +CURVE_WIDTH, then the values
V_MG_WINDOWS, V_MG_RELEASE, V_MG_COUNT = range(
    V_CURVE + 2 * CURVE_WIDTH, V_CURVE + 2 * CURVE_WIDTH + 3
)
V_MG_CURVE = V_MG_COUNT + 1  # track-brake μ(v), same layout
V_WSP_TAU, V_ADH_MEAN, V_ADH_DT, V_ADH_SECTIONS = range(
    V_MG_CURVE + 2 * CURVE_WIDTH, V_MG_CURVE + 2 * CURVE_WIDTH + 4
)
SECTION_WIDTH = 8
V_ADH_SECTION = V_ADH_SECTIONS + 1  # section starts, ends, factors (SECTION_WIDTH each)
V_ADH_DX = V_ADH_SECTION + 3 * SECTION_WIDTH  # adhesion field along the track: grid step [m]
V_ADH_X0 = V_ADH_DX + 1  # … and the track position of its first sample [m] (0: in time)
MG_WINDOWS = 4
V_MG_STARTS = V_ADH_X0 + 1  # the track or eddy-current brake is down from these times [s] …
V_MG_ENDS = V_MG_STARTS + MG_WINDOWS  # … until these (∞: to the end); V_MG_WINDOWS of them
V_WSP_CYCLE, V_WSP_LOW, V_WSP_DUMP, V_WSP_REAPPLY, V_WSP_SWITCH = range(
    V_MG_ENDS + MG_WINDOWS, V_MG_ENDS + MG_WINDOWS + 5
)
"""WSP control: 1 dump-and-reapply cycles, 0 a lagged limit; η_low; the reciprocals of the
dump, reapply and switch times [1/s] (brakewave.physics.adhesion)."""
V_MG_RISE = V_WSP_SWITCH + 1
"""Rise time of the track or eddy-current brake's force once lowered [s] (0: at once)."""
N_VEHICLE_PARAMS = V_MG_RISE + 1
HOT_COLUMNS = V_FILL_LAST + 1
"""The columns every evaluation reads for every vehicle, in :func:`vehicle_table`."""

W_FORCE, W_FRACTION, W_PLACE, W_POWER, W_POWER_2 = range(5)
"""Rows of the scratch array ``work`` of :func:`passes_work` (n + 1 columns), for
:func:`rhs_passes`: the coupling forces with a zero ahead of the train and one behind it,
the pressure fractions, the vehicles' track positions, and two rows of powers to be
summed."""
W_ROWS = 5


@kernel
def passes_work(n):
    """The scratch rows of :func:`rhs_passes` for a train of ``n`` (rows W_FORCE …)."""
    return np.zeros((W_ROWS, n + 1))


PASSES_FROM = 64
"""Trains of this many vehicles or more take the right-hand side's SIMD passes
(:func:`rhs_passes`) in the fast engine, shorter ones its single pass (:func:`rhs_kernel`).
Measured on 2026-12-17 (whole engine, alternated in one process, against the single pass):
0.76 of the time for 200 coaches, 0.89 for 70, 1.07 for 50; the passes' fixed costs (a loop
per quantity, slices, run-time checks) pay off from about 60 vehicles."""


def vehicle_positions(states: np.ndarray, n: int) -> np.ndarray:
    """Distance covered by every vehicle [m], shape (k, n), from states of shape (k, m):
    ``x_i = x_1 + Σ_(j<i) d_j``."""
    deflections = np.cumsum(states[:, 1:n], axis=1)
    return states[:, :1] + np.concatenate([np.zeros((states.shape[0], 1)), deflections], axis=1)


@kernel
def state_size(n, wsp=False):
    """Length of the state vector of a train of ``n`` vehicles (2n more with WSP: the force
    limits or deficits, and the valves' modes)."""
    return 6 * n + 2 if wsp else 4 * n + 2


@kernel
def _gradient_at(position, profile_x, profile_g):
    """Gradient [-] at ``position`` [m] of a step profile (first section extends backwards)."""
    k = 0
    while k + 1 < profile_x.shape[0] and profile_x[k + 1] <= position:
        k += 1
    return profile_g[k]


@kernel
def _sum(values, count):
    """Σ values[:count], in four partial sums (so the additions need not wait on each other;
    the order is fixed, so the result is the same run after run)."""
    s0 = s1 = s2 = s3 = 0.0
    k = 0
    while k + 4 <= count:
        s0 += values[k]
        s1 += values[k + 1]
        s2 += values[k + 2]
        s3 += values[k + 3]
        k += 4
    while k < count:
        s0 += values[k]
        k += 1
    return (s0 + s1) + (s2 + s3)


@kernel(inline="always")
def rhs_passes(
    t, y, n, stuck, direction, veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh, vt,
    ct, equipped, dydt, stage, coupling_out, brake_out, pressure_out, gravity_out, used_out,
    available_out, work,
):  # fmt: skip
    """:func:`rhs_kernel` for trains of :data:`PASSES_FROM` vehicles or more, with the same
    arguments (``cpl`` unread) and ``vt``, ``ct``, ``equipped``
    (:attr:`brakewave.assembly.Problem.passes_tables`) and ``work`` (:func:`passes_work`),
    in passes along the train, each a loop simple
    enough for LLVM to run it four vehicles or couplings at a time in SIMD instructions: the
    couplings (:func:`brakewave.physics.coupling.coupling_pass`, branch-free, from the
    coupling table ``ct``), the seed model's disc brakes, and the equations of motion, which
    read the vehicles' parameters from ``vt``, the hot columns of ``veh`` transposed (one row
    per parameter, contiguous along the train). Only the filling diagrams and, for the
    vehicles listed in ``equipped``, the brake equipment beyond the seed model
    (:func:`_equipped_brake`, the same code as :func:`rhs_kernel`'s, which has it inline:
    called there, inlined into a branch, it made numba count the references of its arrays
    on every evaluation, 1.4 times the founding case's time) are evaluated vehicle by
    vehicle. The loops address their arrays through slices, one array per stream, so that
    LLVM can prove them independent with few run-time checks (writing two streams into one
    row of ``dydt`` it cannot)."""
    m = n - 1
    n2 = 2 * n
    force = work[W_FORCE]  # force[1 + j] = P_j, and 0 ahead of the train and behind it
    force[0] = 0.0
    force[n] = 0.0
    # the couplings (module docstring of brakewave.physics.coupling)
    deflection = y[1:n]
    speed_ahead = y[n : n2 - 1]
    speed_behind = y[n + 1 : n2]
    hysteresis = y[n2 : n2 + m]
    deflection_rate = dydt[stage, 1:n]
    hysteresis_change = dydt[stage, n2 : n2 + m]
    forces = force[1:n]
    coupling_pass(
        deflection, speed_ahead, speed_behind, hysteresis, ct, forces, deflection_rate,
        hysteresis_change
    )  # fmt: skip
    power = work[W_POWER]
    for j in range(m):
        coupling_out[j] = forces[j]
    for j in range(m):  # (reading forces here, a row of work as power is, is not vectorised)
        power[j] = coupling_out[j] * deflection_rate[j]
    dydt[stage, 4 * n + 1] = _sum(power, m)
    dydt[stage, 0] = y[n]
    # the cylinder pressures along the filling diagrams
    fraction = work[W_FRACTION]
    for i in range(n):
        tau = t - vt[V_START, i]
        if tau <= 0.0:
            fraction[i] = 0.0
        elif tau >= vt[V_FILL_END, i]:
            fraction[i] = vt[V_FILL_LAST, i]
        else:
            fraction[i] = pressure_fraction(tau, fill_t, fill_f, i, fill_n[i])
    # gravity, and where needed the track position of each vehicle's centre
    wsp = y.shape[0] > 4 * n + 2  # the WSP has states
    place = work[W_PLACE]
    if profile_x.shape[0] > 1 or (EQUIPMENT and wsp):
        position = y[0]
        for i in range(n):
            if i > 0:
                position += y[i]
            place[i] = position - vt[V_OFFSET, i]
    if profile_x.shape[0] == 1:
        grade = profile_g[0]
        for i in range(n):
            gravity_out[i] = vt[V_MASS, i] * GRAVITY * grade
    else:
        for i in range(n):
            grade = _gradient_at(place[i], profile_x, profile_g)
            gravity_out[i] = vt[V_MASS, i] * GRAVITY * grade
    # the seed model's disc brakes, eq. (2), constant pad friction
    for i in range(n):
        p = vt[V_PMAX, i] * fraction[i]
        pressure_out[i] = p
        brake_out[i] = disc_brake_force(
            p, vt[V_AREA, i], vt[V_OPPOSING, i], vt[V_GAIN, i], vt[V_FRICTION, i]
        )
    if EQUIPMENT:
        for i in range(n):
            used_out[i] = brake_out[i]
        for e in range(equipped.shape[0]):
            _equipped_brake(
                equipped[e], t, y, n, wsp, veh, adh, fraction[equipped[e]],
                place[equipped[e]], dydt, stage, brake_out, pressure_out, used_out, available_out
            )  # fmt: skip
    # the equation of motion of each vehicle (module docstring); the work integrands use the
    # signed speed along the motion, direction·v (= |v| while the vehicle moves, and smooth
    # where a trial stage runs past a stop: |v| has a kink there, which made the stopping
    # step's work integrals, and so the energy audit, wrong by 1e-4)
    speed = y[n:n2]
    acceleration = dydt[stage, n:n2]
    brake_work = dydt[stage, 3 * n - 1 : 4 * n - 1]
    resistance_power = work[W_POWER]
    gravity_power = work[W_POWER_2]
    for i in range(n):
        v = speed[i]
        brake = brake_out[i]
        gravity = gravity_out[i]
        along = direction[i] * v
        resistance = running_resistance(
            abs(v), vt[V_RES_A, i], vt[V_RES_B, i], vt[V_RES_C, i], vt[V_RES_DV, i]
        )
        net = -direction[i] * (brake + resistance) - gravity + force[i + 1] - force[i]
        held = stuck[i] != 0
        acceleration[i] = 0.0 if held else net / vt[V_INERTIA, i]
        brake_work[i] = 0.0 if held else brake * along
        resistance_power[i] = 0.0 if held else resistance * along
        gravity_power[i] = 0.0 if held else gravity * v
    dydt[stage, 4 * n - 1] = _sum(resistance_power, n)
    dydt[stage, 4 * n] = _sum(gravity_power, n)
    _lagged_wsp(y, n, wsp, veh, available_out, dydt, stage)


@kernel(inline="always")
def sliding_now(i, n, y, force, available, veh):
    """Whether vehicle i's wheels slide at the state ``y`` (of a train with WSP states), with
    ``force`` its friction brake's force F [N] and ``available`` its μ_i [-] there: with the
    dump-and-reapply WSP while its valves dump (mode s_i > 0; the mode of any other vehicle
    stays at its initial −1), with the lagged one while its brake is held at the available
    adhesion itself, F ≥ μ_i m_i g (the WSP still adapting to a drop). False for a vehicle
    without WSP. The engines count a slide where this turns true at an accepted step
    (:attr:`brakewave.engines.common.RawSolution.slides`); the dumps are tested first, with
    one comparison, as the fast engine does this at every step."""
    if y[5 * n + 2 + i] > 0.0:
        return True
    if veh[i, V_WSP_CYCLE] > 0.0 or veh[i, V_WSP_UTIL] <= 0.0:
        return False
    return force > 0.0 and force >= available * veh[i, V_MASS] * GRAVITY * (1.0 - 1e-9)


@kernel
def sliding_rows(y_rows, used, available, n, veh):
    """:func:`sliding_now` of every vehicle (columns) at every state of ``y_rows`` (rows),
    with the adhesion ``used`` [-] and ``available`` there (arrays of
    :func:`evaluate_samples`)."""
    now = np.zeros(used.shape, np.bool_)
    for k in range(used.shape[0]):
        for i in range(n):
            force = used[k, i] * (veh[i, V_MASS] * GRAVITY)
            now[k, i] = sliding_now(i, n, y_rows[k], force, available[k, i], veh)
    return now


@kernel(inline="always")
def _lagged_wsp(y, n, wsp, veh, available_out, dydt, stage):
    """The rates of the lagged WSP limits, dL/dt = (η A − L)/τ (cycles: the WSP valve's
    rates, written with the brake force)."""
    if EQUIPMENT and wsp:
        for i in range(n):
            if veh[i, V_WSP_UTIL] > 0.0 and veh[i, V_WSP_CYCLE] > 0.0:
                continue
            rate = 0.0
            if veh[i, V_WSP_UTIL] > 0.0:
                usable = veh[i, V_WSP_UTIL] * available_out[i] * veh[i, V_MASS] * GRAVITY
                rate = (usable - y[4 * n + 2 + i]) / veh[i, V_WSP_TAU]
            dydt[stage, 4 * n + 2 + i] = rate
            dydt[stage, 5 * n + 2 + i] = 0.0


@kernel(inline="always")
def rhs_kernel(
    t,
    y,
    n,
    stuck,
    direction,
    veh,
    fill_t,
    fill_f,
    fill_n,
    cpl,
    profile_x,
    profile_g,
    adh,
    dydt,
    stage,
    coupling_out,
    brake_out,
    pressure_out,
    gravity_out,
    used_out,
    available_out,
):
    """Right-hand side dy/dt of the train (layout in the module docstring), written into row
    ``stage`` of the 2-D array ``dydt``, and the forces behind it in the buffers.

    ``stuck[i]`` is 1 for a vehicle held at standstill, ``direction[i]`` = ±1 the sign of its
    motion otherwise. The buffers receive the coupling forces (n − 1) [N], brake forces (n)
    [N, magnitude], cylinder pressures (n) [Pa], gravity forces (n) [N, positive =
    retarding], the adhesion used by the friction brake as its force F [N]
    (:func:`evaluate_samples` divides by m g) and the available adhesion μ_i [-] (not
    written without WSP: NaN from the buffers) (:mod:`brakewave.physics.adhesion`).

    One pass along the train: the coupling behind vehicle i is evaluated in vehicle i's turn,
    and the vehicle's equation of motion is formed as soon as its forces are known (the two
    couplings' forces stay in registers; a pass over the couplings before the one over the
    vehicles was 2–5 % slower in the whole engine). Parameter rows are addressed by index (no array
    views in the compiled inner loop). The parameter arrays are those of
    :attr:`brakewave.assembly.Problem.model`; :func:`train_rhs` is the same with them (and the
    buffers) as tuples. The arrays are passed one by one on the integrator's hot path because
    numba's code is about 10 % faster that way. In the fast engine, trains of
    :data:`PASSES_FROM` vehicles or more take :func:`rhs_passes` instead (the same laws in
    SIMD passes; the two agree to rounding, tests/unit/physics/test_passes.py), and shorter
    trains without equipment beyond the seed model :func:`rhs_kernel_seed`.
    """
    dydt[stage, 0] = y[n]
    coupling_power = 0.0
    ahead = behind = 0.0  # the forces of the couplings ahead of and behind vehicle i
    resistance_power = 0.0
    gravity_power = 0.0
    position = y[0]
    constant_grade = profile_x.shape[0] == 1
    wsp = y.shape[0] > 4 * n + 2  # the WSP has states
    for i in range(n):
        if i > 0:
            position += y[i]
            ahead = behind
        if i < n - 1:  # coupling i, between vehicles i and i + 1
            d_rate = y[n + i + 1] - y[n + i]
            behind = coupling_force(y[1 + i], d_rate, y[2 * n + i], cpl, i)
            coupling_out[i] = behind
            dydt[stage, 1 + i] = d_rate
            dydt[stage, 2 * n + i] = hysteresis_rate(d_rate, y[2 * n + i], cpl, i)
            coupling_power += behind * d_rate
        tau = t - veh[i, V_START]
        if tau <= 0.0:
            fraction = 0.0
        elif tau >= veh[i, V_FILL_END]:
            fraction = veh[i, V_FILL_LAST]
        else:
            fraction = pressure_fraction(tau, fill_t, fill_f, i, fill_n[i])
        p = veh[i, V_PMAX] * fraction
        v = y[n + i]
        speed = abs(v)
        if EQUIPMENT and speed > veh[i, V_HP_SPEED]:  # position R, high-power stage
            p *= veh[i, V_HP_FACTOR]
        pressure_out[i] = p
        law = int(veh[i, V_LAW]) if EQUIPMENT else CONSTANT
        if law == CONSTANT:  # the seed model's disc brake, eq. (2), constant pad friction
            demand = disc_brake_force(
                p, veh[i, V_AREA], veh[i, V_OPPOSING], veh[i, V_GAIN], veh[i, V_FRICTION]
            )
        else:
            k1 = veh[i, V_FRICTION]
            if law == CURVE:
                k1 = curve_value(veh, i, V_CURVE_COUNT, V_CURVE, CURVE_WIDTH, speed)
                law = CONSTANT
            k = (k1, veh[i, V_K2], veh[i, V_K3], veh[i, V_K4], veh[i, V_K5])
            demand = friction_brake_force(
                p,
                speed,
                veh[i, V_AREA],
                veh[i, V_OPPOSING],
                veh[i, V_GAIN],
                veh[i, V_ELEMENT_GAIN],
                law,
                k,
            )
        if EQUIPMENT and wsp and veh[i, V_WSP_UTIL] > 0.0:
            place = position - veh[i, V_OFFSET]  # track position of the vehicle's centre
            if veh[i, V_ADH_DX] > 0.0:  # a field along the track
                mu = available_adhesion(
                    place - veh[i, V_ADH_X0], veh[i, V_ADH_DX], adh, i, veh[i, V_ADH_MEAN]
                )
            else:
                mu = available_adhesion(t, veh[i, V_ADH_DT], adh, i, veh[i, V_ADH_MEAN])
            mu *= section_factor(place, veh, i, V_ADH_SECTION, SECTION_WIDTH)
            grip = mu * veh[i, V_MASS] * GRAVITY
            if veh[i, V_WSP_CYCLE] > 0.0:  # dump and reapply: states δ_i and s_i
                demand, deficit_rate, mode_rate = wsp_cycle(
                    demand,
                    y[4 * n + 2 + i],
                    y[5 * n + 2 + i],
                    grip,
                    veh[i, V_WSP_LOW],
                    veh[i, V_WSP_DUMP],
                    veh[i, V_WSP_REAPPLY],
                    veh[i, V_WSP_SWITCH],
                    speed,
                )
                dydt[stage, 4 * n + 2 + i] = deficit_rate
                dydt[stage, 5 * n + 2 + i] = mode_rate
            else:
                demand = min(demand, y[4 * n + 2 + i], grip)
            available_out[i] = mu  # (left at NaN, its initial value, without WSP)
        brake = demand
        if EQUIPMENT:
            used_out[i] = demand
        if EQUIPMENT and veh[i, V_MG_FORCE] > 0.0:
            mu = curve_value(veh, i, V_MG_COUNT, V_MG_CURVE, CURVE_WIDTH, speed)
            start, end = rail_window(t, veh, i, V_MG_STARTS, V_MG_ENDS)
            brake += track_brake_force(
                t,
                speed,
                start,
                end,
                veh[i, V_MG_FORCE],
                veh[i, V_MG_RELEASE],
                mu,
                veh[i, V_MG_RISE],
            )
        brake_out[i] = brake
        if constant_grade:
            grade = profile_g[0]
        else:
            grade = _gradient_at(position - veh[i, V_OFFSET], profile_x, profile_g)
        gravity = veh[i, V_MASS] * GRAVITY * grade
        gravity_out[i] = gravity
        # the equation of motion of vehicle i (module docstring); the work integrands use
        # the signed speed along the motion, direction·v (= |v| while the vehicle moves, and
        # smooth where a trial stage runs past a stop: |v| has a kink there, which made the
        # stopping step's work integrals, and so the energy audit, wrong by 1e-4)
        if stuck[i]:
            dydt[stage, 3 * n - 1 + i] = 0.0
            dydt[stage, n + i] = 0.0
            continue
        along = direction[i] * v
        dydt[stage, 3 * n - 1 + i] = brake * along
        resistance = running_resistance(
            speed, veh[i, V_RES_A], veh[i, V_RES_B], veh[i, V_RES_C], veh[i, V_RES_DV]
        )
        net = -direction[i] * (brake + resistance) - gravity
        if i < n - 1:
            net += behind
        if i > 0:
            net -= ahead
        dydt[stage, n + i] = net / veh[i, V_INERTIA]
        resistance_power += resistance * along
        gravity_power += gravity * v
    dydt[stage, 4 * n - 1] = resistance_power
    dydt[stage, 4 * n] = gravity_power
    dydt[stage, 4 * n + 1] = coupling_power
    _lagged_wsp(y, n, wsp, veh, available_out, dydt, stage)


@kernel(inline="always")
def _equipped_brake(
    i, t, y, n, wsp, veh, adh, fraction, place, dydt, stage, brake_out, pressure_out, used_out,
    available_out,
):  # fmt: skip
    """The brake force of vehicle i with the equipment beyond the seed model: position R's
    high-power stage, the friction laws other than constant pad friction, the WSP on the
    available adhesion, and a track or eddy-current brake (:func:`rhs_kernel` calls it for
    the vehicles of :func:`equipped_vehicles`; it overwrites their pressure, brake force and
    adhesion used, and writes the WSP valve's rates)."""
    p = veh[i, V_PMAX] * fraction
    speed = abs(y[n + i])
    if speed > veh[i, V_HP_SPEED]:  # position R, high-power stage
        p *= veh[i, V_HP_FACTOR]
    pressure_out[i] = p
    law = int(veh[i, V_LAW])
    if law == CONSTANT:
        demand = disc_brake_force(
            p, veh[i, V_AREA], veh[i, V_OPPOSING], veh[i, V_GAIN], veh[i, V_FRICTION]
        )
    else:
        k1 = veh[i, V_FRICTION]
        if law == CURVE:
            k1 = curve_value(veh, i, V_CURVE_COUNT, V_CURVE, CURVE_WIDTH, speed)
            law = CONSTANT
        k = (k1, veh[i, V_K2], veh[i, V_K3], veh[i, V_K4], veh[i, V_K5])
        demand = friction_brake_force(
            p,
            speed,
            veh[i, V_AREA],
            veh[i, V_OPPOSING],
            veh[i, V_GAIN],
            veh[i, V_ELEMENT_GAIN],
            law,
            k,
        )
    if wsp and veh[i, V_WSP_UTIL] > 0.0:
        where = place  # track position of the vehicle's centre
        if veh[i, V_ADH_DX] > 0.0:  # a field along the track
            mu = available_adhesion(
                where - veh[i, V_ADH_X0], veh[i, V_ADH_DX], adh, i, veh[i, V_ADH_MEAN]
            )
        else:
            mu = available_adhesion(t, veh[i, V_ADH_DT], adh, i, veh[i, V_ADH_MEAN])
        mu *= section_factor(where, veh, i, V_ADH_SECTION, SECTION_WIDTH)
        grip = mu * veh[i, V_MASS] * GRAVITY
        if veh[i, V_WSP_CYCLE] > 0.0:  # dump and reapply: states δ_i and s_i
            demand, deficit_rate, mode_rate = wsp_cycle(
                demand,
                y[4 * n + 2 + i],
                y[5 * n + 2 + i],
                grip,
                veh[i, V_WSP_LOW],
                veh[i, V_WSP_DUMP],
                veh[i, V_WSP_REAPPLY],
                veh[i, V_WSP_SWITCH],
                speed,
            )
            dydt[stage, 4 * n + 2 + i] = deficit_rate
            dydt[stage, 5 * n + 2 + i] = mode_rate
        else:
            demand = min(demand, y[4 * n + 2 + i], grip)
        available_out[i] = mu  # (left at NaN, its initial value, without WSP)
    used_out[i] = demand
    brake = demand
    if veh[i, V_MG_FORCE] > 0.0:
        mu = curve_value(veh, i, V_MG_COUNT, V_MG_CURVE, CURVE_WIDTH, speed)
        start, end = rail_window(t, veh, i, V_MG_STARTS, V_MG_ENDS)
        brake += track_brake_force(
            t,
            speed,
            start,
            end,
            veh[i, V_MG_FORCE],
            veh[i, V_MG_RELEASE],
            mu,
            veh[i, V_MG_RISE],
        )
    brake_out[i] = brake


def equipped_vehicles(veh: np.ndarray, wsp: bool) -> np.ndarray:
    """Indices of the vehicles whose brake force needs more than the seed model's disc brake
    with constant pad friction (:func:`_equipped_brake`): a high-power stage, another
    friction law, a WSP limit (when the WSP has states, ``wsp``), or a track or eddy-current
    brake. Empty when the package is compiled without the equipment (:data:`EQUIPMENT`)."""
    if not EQUIPMENT:
        return np.zeros(0, np.int64)
    needs = (
        np.isfinite(veh[:, V_HP_SPEED])
        | (veh[:, V_LAW] != CONSTANT)
        | (veh[:, V_MG_FORCE] > 0.0)
        | ((veh[:, V_WSP_UTIL] > 0.0) & wsp)
    )
    return np.flatnonzero(needs).astype(np.int64)


def vehicle_table(veh: np.ndarray) -> np.ndarray:
    """The columns of ``veh`` that every evaluation reads for every vehicle (the first
    HOT_COLUMNS), transposed: row k holds column k of all vehicles, C-contiguous."""
    return np.ascontiguousarray(veh[:, :HOT_COLUMNS].T)


@kernel(inline="always")
def evaluate_forces(t, y, n, model, out):
    """The forces of :func:`rhs_kernel` at (t, y) in the tuple of buffers ``out`` =
    ``(coupling, brake, pressure, gravity, used, available)`` (:func:`force_buffers`), with
    the parameter arrays as the tuple ``model`` =
    ``(veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh)``
    (:attr:`brakewave.assembly.Problem.model`). The forces do not depend on which vehicles
    are held; the derivatives computed alongside are discarded."""
    veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh = model
    cf, bf, pf, gf, uf, af = out
    dydt = np.empty((1, y.shape[0]))
    stuck = np.zeros(n, np.int64)
    direction = np.ones(n)
    rhs_kernel(
        t, y, n, stuck, direction, veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh,
        dydt, 0, cf, bf, pf, gf, uf, af
    )  # fmt: skip


@kernel(inline="always")
def train_rhs(t, y, n, stuck, direction, model, dydt, stage, out):
    """:func:`rhs_kernel` with the tuples of :func:`evaluate_forces` (the single pass for
    trains of any length: the reference engine, the samples and the events use it)."""
    veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh = model
    cf, bf, pf, gf, uf, af = out
    rhs_kernel(
        t, y, n, stuck, direction, veh, fill_t, fill_f, fill_n, cpl, profile_x, profile_g, adh,
        dydt, stage, cf, bf, pf, gf, uf, af
    )  # fmt: skip


rhs_kernel_seed = kernel(inline="always")(
    specialised(rhs_kernel.py_func, "rhs_kernel_seed", EQUIPMENT=False)
)
""":func:`rhs_kernel` compiled without the brake equipment beyond the seed model (numba prunes
it, as in the benchmark's seed-model kernel): the same derivatives for a train none of whose
vehicles has any (:func:`equipped_vehicles` empty; the adhesion used, ``used_out``, is not
written). The fast engine integrates such trains with it."""
train_rhs_seed = kernel(inline="always")(
    specialised(train_rhs.py_func, "train_rhs_seed", rhs_kernel=rhs_kernel_seed)
)
""":func:`train_rhs` with :func:`rhs_kernel_seed`."""


@kernel
def holding_margin(i, n, out, veh):
    """Net force on vehicle i at standstill other than its brake and running resistance [N]
    (positive forward), and whether these can hold it: returns (net force, F_f + R(0) −
    |net force|). The vehicle is held while the margin is ≥ 0; once released its
    acceleration (|net| − F_f − R(0))/(m + ξ·m_tare) in the direction of the net force is then
    positive, consistent with :func:`train_rhs`. ``out`` holds the forces of
    :func:`evaluate_forces` at the current state; ``veh`` the vehicle rows."""
    coupling_out, brake_out, _, gravity_out, _, _ = out
    net = -gravity_out[i]
    if i < n - 1:
        net += coupling_out[i]
    if i > 0:
        net -= coupling_out[i - 1]
    at_rest = running_resistance(
        0.0, veh[i, V_RES_A], veh[i, V_RES_B], veh[i, V_RES_C], veh[i, V_RES_DV]
    )
    return net, brake_out[i] + at_rest - abs(net)


@kernel
def force_buffers(n):
    """Empty force buffers ``(coupling, brake, pressure, gravity, used, available)`` for a
    train of ``n`` (``available`` starts at NaN: it is written only for vehicles with WSP)."""
    return (
        np.zeros(max(n - 1, 1)),
        np.zeros(n),
        np.zeros(n),
        np.zeros(n),
        np.zeros(n),
        np.full(n, np.nan),
    )


@kernel
def evaluate_samples(t, y, stuck, direction, n, model):
    """Accelerations, coupling forces, brake forces, cylinder pressures, gravity forces, and
    the adhesion used and available at each output sample (rows of ``y``), from the same
    right-hand side the engines integrate."""
    nt = t.shape[0]
    used = np.empty((nt, n))  # every element is written below (no zero-fill pass)
    available = np.empty((nt, n))
    acceleration = np.empty((nt, n))
    coupling = np.empty((nt, max(n - 1, 1)))
    brake = np.empty((nt, n))
    pressure = np.empty((nt, n))
    gravity = np.empty((nt, n))
    dydt = np.zeros((1, y.shape[1]))
    out = force_buffers(n)
    veh = model[0]
    for k in range(nt):  # explicit loops: row assignments cost seconds of compilation
        train_rhs(t[k], y[k], n, stuck[k], direction[k], model, dydt, 0, out)
        for i in range(n):
            acceleration[k, i] = dydt[0, n + i]
            brake[k, i] = out[1][i]
            pressure[k, i] = out[2][i]
            gravity[k, i] = out[3][i]
            used[k, i] = out[4][i] / (veh[i, V_MASS] * GRAVITY)
            available[k, i] = out[5][i]
        for j in range(n - 1):
            coupling[k, j] = out[0][j]
    return acceleration, coupling[:, : n - 1], brake, pressure, gravity, used, available
