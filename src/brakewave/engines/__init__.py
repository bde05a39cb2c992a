"""Integration engines over the shared physics: ``fast`` (compiled DOPRI5 driver) and
``scipy`` (the reference, scipy.integrate.solve_ivp). Both return a :class:`RawSolution`."""

from brakewave.engines.common import ENGINES, RawSolution, get_engine

__all__ = ["ENGINES", "RawSolution", "get_engine"]
