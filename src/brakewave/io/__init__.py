"""Input and output at the edges: scenario files and the packaged library.

>>> from brakewave.io import load_scenario
>>> scenario = load_scenario("coaches-10x30t")
>>> scenario.train.n_vehicles
10
"""

from brakewave.io.library import (
    list_cases,
    list_couplings,
    list_vehicles,
    load_coupling,
    load_vehicle,
)
from brakewave.io.scenario_file import load_scenario, parse_scenario

__all__ = [
    "list_cases",
    "list_couplings",
    "list_vehicles",
    "load_coupling",
    "load_scenario",
    "load_vehicle",
    "parse_scenario",
]
