"""Run the examples in the docstrings of brakewave.standards (STYLE.md rule 13)."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ["brakewave.standards", "brakewave.standards.braked_weight"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name: str) -> None:
    module = importlib.import_module(name)
    failures, attempted = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert attempted > 0, f"{name} has no examples to run"
    assert failures == 0
