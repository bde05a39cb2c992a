"""``simulate(scenario) -> Result``: assemble, integrate, post-process. Each step is a named
function; the physics lives in :mod:`brakewave.physics`, the numerics in the engines."""

from __future__ import annotations

import logging
import time as _time
from numbers import Real
from os import PathLike

import numpy as np

from brakewave.assembly import Problem, assemble, command_delays, decide_track_brakes
from brakewave.engines import RawSolution, get_engine
from brakewave.engines.common import STATUS
from brakewave.errors import IntegrationError, ScenarioError
from brakewave.io import load_scenario
from brakewave.metrics import compute_metrics
from brakewave.numerics.compile import announce_compiling
from brakewave.physics.commands import brake_pipe_pressure
from brakewave.physics.motion import evaluate_samples, vehicle_positions
from brakewave.results import Result, SolverStats, provenance
from brakewave.scenario import CommandStep, Scenario

__all__ = ["integrate", "kernels_for", "simulate"]

_log = logging.getLogger("brakewave")


def simulate(
    scenario: Scenario, engine: str | None = None, tolerance: float | None = None
) -> Result:
    """Simulate one scenario.

    Parameters
    ----------
    scenario : Scenario, str or Path
        A validated scenario (:func:`brakewave.load_scenario`), or a packaged case's name or
        a scenario file's path, loaded with it.
    engine : {"fast", "scipy"}, optional
        Integration engine; default the scenario's ``solver.engine``.
    tolerance : float, optional
        Relative tolerance [-]; default the scenario's ``solver.tolerance``. Either given,
        the result's ``scenario`` (and its provenance) has it in its ``solver``, so that it
        reruns the same way.

    Returns
    -------
    Result
        Time series, metrics and provenance.

    Raises
    ------
    ScenarioError
        For an unknown engine, a tolerance out of range, or a case or file that does not load.
    TypeError
        If ``scenario`` is none of the above.
    IntegrationError
        If the integration fails (non-finite state, step-size collapse, step limit).
    """
    if isinstance(scenario, str | PathLike):
        scenario = load_scenario(scenario)
    if not isinstance(scenario, Scenario):
        raise TypeError(
            "simulate() takes a Scenario (brakewave.load_scenario(name_or_path)), a packaged "
            f"case name or a scenario file path; got {type(scenario).__name__}"
        )
    name = scenario.solver.engine if engine is None else engine
    try:
        run = get_engine(name)
    except ValueError as exc:
        raise ScenarioError(str(exc), field="engine", value=name) from None
    if tolerance is not None:
        valid = "a number above 1e-12 and at most 1e-2"
        if isinstance(tolerance, bool | np.bool_) or not isinstance(tolerance, Real):
            raise ScenarioError(
                "tolerance is not a number", field="tolerance", value=tolerance, valid=valid
            )
        tolerance = float(tolerance)  # numpy's floats too
        if not 1e-12 < tolerance <= 1e-2:
            raise ScenarioError(
                "tolerance out of range", field="tolerance", value=tolerance, valid=valid
            )
    if engine is not None or tolerance is not None:  # the result's scenario says what ran
        solver = {"engine": name, "tolerance": scenario.solver.tolerance}
        if tolerance is not None:
            solver["tolerance"] = float(tolerance)
        scenario = scenario.model_copy(update={"solver": scenario.solver.model_copy(update=solver)})
    problem = assemble(scenario, tolerance)
    announce_compiling(kernels_for(name, problem), _log.warning)
    start = _time.perf_counter()
    problem, raw = integrate(run, problem)
    wall = _time.perf_counter() - start
    _check(raw, problem)
    return _build_result(scenario, problem, raw, name, wall)


def kernels_for(engine: str, problem: Problem) -> list:
    """The compiled kernels a run of ``problem`` on ``engine`` calls first: the driver the fast
    engine takes for it (:func:`brakewave.engines.fast.driver_for`), or the right-hand side
    and forces the reference engine calls from Python, and the output samples' kernel."""
    from brakewave.physics.motion import evaluate_forces, train_rhs

    if engine == "fast":
        from brakewave.engines.fast import driver_for

        return [evaluate_samples, driver_for(problem)]
    return [evaluate_samples, train_rhs, evaluate_forces]


def integrate(run, problem: Problem) -> tuple[Problem, RawSolution]:
    """Run the engine ``run`` on ``problem``. A rail brake is lowered only if its vehicle
    runs at or above the activation speed when the emergency reaches it, which is known only
    once the run has got there: if a first run finds a vehicle slower, the problem without
    that brake is run again (the run up to the brake's start is the same either way).
    Returns the problem that was run last and its solution."""
    raw = run(problem)
    n = problem.n

    def speed_at(i: int, t: float) -> float:
        return float(np.interp(t, raw.t, raw.y[:, n + i]))

    decided = decide_track_brakes(problem, speed_at)
    if decided is None:
        return problem, raw
    return decided, run(decided)


def _check(raw: RawSolution, problem: Problem) -> None:
    """Raise IntegrationError for a failed run, naming the time, the place and the state."""
    if raw.status < 2:
        return
    n = problem.n
    last = raw.y[-1]
    state = {
        "speed": last[n : 2 * n].tolist(),
        "coupling_deflection": last[1:n].tolist(),
    }
    raise IntegrationError(
        STATUS[raw.status],
        time=raw.failure_time,
        location=_component_name(raw.failure_component, n),
        state=state,
        setting=f"solver.max_steps = {problem.max_steps:,}" if raw.status == 2 else "",
    )


def _component_name(index: int, n: int) -> str:
    """Which vehicle or coupling a state component belongs to."""
    if index < 0:
        return ""
    if index == 0:
        return "vehicle 1 (position)"
    if index < n:
        return f"coupling {index} (deflection)"
    if index < 2 * n:
        return f"vehicle {index - n + 1} (speed)"
    if index < 3 * n - 1:
        return f"coupling {index - 2 * n + 1} (hysteresis state)"
    if index < 4 * n + 2:
        return "work integrals"
    if index < 5 * n + 2:
        return f"vehicle {index - 4 * n - 1} (WSP force)"
    return f"vehicle {index - 5 * n - 1} (WSP valve mode)"


def _pipe_pressure(scenario: Scenario, times: np.ndarray) -> np.ndarray:
    """The brake-pipe pressure at every vehicle and output time
    (:func:`brakewave.physics.commands.brake_pipe_pressure`)."""
    command = scenario.brake_command
    steps = command.schedule
    if command.kind == "emergency":
        steps = [CommandStep(time=command.start_time, action="emergency")]
    emergency = command_delays(scenario)
    service = command_delays(scenario, command.service_propagation_speed)
    return brake_pipe_pressure(times, steps, emergency, service)


def _build_result(
    scenario: Scenario, problem: Problem, raw: RawSolution, engine: str, wall: float
) -> Result:
    n = problem.n
    stuck = raw.stuck.astype(np.int64)
    samples = evaluate_samples(raw.t, raw.y, stuck, raw.direction, n, problem.model)
    acceleration, coupling, brake, pressure, _, used, available = samples
    deflection = raw.y[:, 1:n]
    position = vehicle_positions(raw.y, n)
    metrics = compute_metrics(
        problem, raw, acceleration, coupling, scenario.brake_command.start_time, used, available
    )
    stats = SolverStats(
        accepted_steps=raw.accepted_steps,
        rejected_steps=raw.rejected_steps,
        rhs_evaluations=raw.rhs_evaluations,
        wall_time=wall,
        status=STATUS[raw.status],
    )
    return Result(
        scenario=scenario,
        engine=engine,
        tolerance=problem.rtol,
        time=raw.t,
        position=position,
        speed=raw.y[:, n : 2 * n],
        acceleration=acceleration,
        brake_cylinder_pressure=pressure,
        brake_pipe_pressure=_pipe_pressure(scenario, raw.t),
        brake_force=brake,
        coupling_force=coupling,
        coupling_deflection=deflection,
        adhesion_used=used,
        adhesion_available=available,
        metrics=metrics,
        stats=stats,
        provenance=provenance(scenario, engine, problem.rtol),
    )
