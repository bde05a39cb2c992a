"""Run the examples in the package's docstrings (STYLE.md rule 13: doctests are executed)."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["brakewave", "brakewave.units", "brakewave.io", "brakewave.io._validation"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    module = importlib.import_module(name)
    failures, attempted = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert attempted > 0, f"{name} has no examples to run"
    assert failures == 0
