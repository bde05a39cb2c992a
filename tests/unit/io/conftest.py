"""Fixtures of the scenario-file tests: write a scenario file and load it."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

from brakewave.io import load_scenario
from brakewave.scenario import Scenario

MINIMAL = """
initial_speed = "250 km/h"
[[train]]
vehicle = "coach-26m-disc"
count = 3
"""


@pytest.fixture
def write(tmp_path: Path) -> Callable[[str], Path]:
    """Write dedented TOML text to ``case.toml`` in a temporary directory; return the path."""

    def _write(text: str, name: str = "case.toml") -> Path:
        path = tmp_path / name
        path.write_text(textwrap.dedent(text), encoding="utf-8")
        return path

    return _write


@pytest.fixture
def load(write: Callable[[str], Path]) -> Callable[[str], Scenario]:
    """Write TOML text to a file and load it as a scenario."""

    def _load(text: str) -> Scenario:
        return load_scenario(write(text))

    return _load
