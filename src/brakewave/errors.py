"""Exceptions raised by brakewave.

Every package exception subclasses a built-in one, so callers can catch either:

- :class:`ScenarioError` (a :class:`ValueError`) for bad user input. It names the file, the
  field, the offending value and the valid range, so the command line can print one clear line.
- :class:`IntegrationError` (a :class:`RuntimeError`) for a numerical failure: it names the
  time, the vehicle or coupling concerned and the last state.
"""

from __future__ import annotations

__all__ = ["BrakewaveError", "IntegrationError", "ScenarioError"]


class BrakewaveError(Exception):
    """Base class of all brakewave errors."""


class ScenarioError(BrakewaveError, ValueError):
    """A scenario, library or study file (or object) holds an invalid value.

    Parameters
    ----------
    message : str
        What is wrong, in words.
    file : str, optional
        The file the value came from; for objects built in Python, the call
        (``"Vehicle(...)"``, ``"scenario 'x', updated()"``) or ``None``.
    field : str, optional
        Dotted path of the offending field, e.g. ``train[2].mass``.
    value : object, optional
        The offending value as the user wrote it.
    valid : str, optional
        The valid range or choices, in words, e.g. ``"> 0 kg"``.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        field: str | None = None,
        value: object = None,
        valid: str | None = None,
    ) -> None:
        self.message = message
        self.file = file
        self.field = field
        self.value = value
        self.valid = valid
        super().__init__(self._format())

    def _format(self) -> str:
        where = []
        if self.file:
            where.append(str(self.file))
        if self.field:
            where.append(f"field '{self.field}'")
        text = ": ".join([", ".join(where), self.message]) if where else self.message
        if isinstance(self.value, bool):  # as a file writes it
            text += f" (got {str(self.value).lower()})"
        elif self.value is not None:
            text += f" (got {self.value!r})"
        if self.valid:
            text += f"; valid: {self.valid}"
        return text


class IntegrationError(BrakewaveError, RuntimeError):
    """The time integration failed (non-finite state, step-size collapse, step limit).

    Parameters
    ----------
    message : str
        What went wrong.
    time : float
        Simulated time of the failure [s].
    location : str
        The vehicle or coupling concerned, e.g. ``"vehicle 3"`` or ``"coupling 2"``.
    state : dict, optional
        The last accepted state, by quantity name.
    setting : str, optional
        The setting that bounded the run, with its value (``"solver.max_steps = 100"``), when
        one did: the message says how to raise it.
    """

    def __init__(
        self,
        message: str,
        *,
        time: float,
        location: str = "",
        state: dict | None = None,
        setting: str = "",
    ) -> None:
        self.time = time
        self.location = location
        self.state = state or {}
        self.setting = setting
        where = f" at {location}" if location else ""
        self.where = f"{message} at t = {time:.6g} s{where}"
        """What failed, when and where, without the setting."""
        raise_it = (
            f" ({setting}: raise it, in Python with scenario.updated(solver={{'max_steps': ...}}))"
            if setting
            else ""
        )
        super().__init__(self.where + raise_it)
