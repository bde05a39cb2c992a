"""brakewave: longitudinal dynamics of trains during braking.

>>> import brakewave as bw
>>> scenario = bw.load_scenario("coaches-10x30t")
>>> result = bw.simulate(scenario)
>>> round(result.summary()["stopping_distance"]) > 0
True
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("brakewave")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

from brakewave.errors import BrakewaveError, IntegrationError, ScenarioError
from brakewave.io import list_cases, list_couplings, list_vehicles, load_coupling, load_vehicle
from brakewave.results import Result
from brakewave.scenario import BrakeCommand, Scenario, SolverSettings
from brakewave.simulation import simulate
from brakewave.train import Train

__all__ = [
    "BrakeCommand",
    "BrakewaveError",
    "IntegrationError",
    "Result",
    "Scenario",
    "ScenarioError",
    "SolverSettings",
    "Train",
    "__version__",
    "list_cases",
    "list_couplings",
    "list_vehicles",
    "load_coupling",
    "load_scenario",
    "load_vehicle",
    "simulate",
]


def load_scenario(name_or_path):
    """Load a packaged case by name (``"coaches-10x30t"``) or a scenario TOML file."""
    from brakewave.io import load_scenario as _load

    return _load(name_or_path)
