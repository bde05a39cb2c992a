"""The kernels' disk cache follows the source of everything they compile in.

Numba alone keys a cached kernel on its own file: after an upgrade that changed only
``physics/adhesion.py``, the fast engine loaded a driver compiled with the old wheel-slide law
and computed the old physics (it happened on CI, in an environment that had run an older
version). :func:`brakewave.numerics.compile.kernel` adds the fingerprint of the file's imports.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numba
import pytest

import brakewave
from brakewave.engines import fast, peaks
from brakewave.numerics import dopri
from brakewave.numerics.compile import source_fingerprint
from brakewave.physics import adhesion, brakes, coupling, motion, resistance

KERNEL_MODULES = (fast, peaks, dopri, adhesion, brakes, coupling, motion, resistance)


def test_every_kernel_is_keyed_on_the_sources_it_imports():
    kernels = [
        (module, obj)
        for module in KERNEL_MODULES
        for obj in vars(module).values()
        if isinstance(obj, numba.core.registry.CPUDispatcher) and obj.__module__ == module.__name__
    ]
    decorated = sum(  # every kernel of the package: decorated with @kernel or made by kernel()
        line.lstrip().startswith("@kernel") or " = kernel(" in line
        for module in KERNEL_MODULES
        for line in Path(module.__file__).read_text().splitlines()
    )
    assert len(kernels) == decorated >= 50
    for module, dispatcher in kernels:
        stamp = dispatcher._cache._cache_file._source_stamp
        assert stamp[1] == source_fingerprint(Path(module.__file__))


@pytest.fixture
def package_copy(tmp_path: Path) -> Path:
    """A copy of the installed brakewave package's sources (no caches)."""
    copy = tmp_path / "brakewave"
    shutil.copytree(
        Path(brakewave.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__")
    )
    return copy


def test_the_fingerprint_changes_with_an_imported_module_only(package_copy: Path):
    driver = package_copy / "engines" / "fast.py"
    before = source_fingerprint.__wrapped__(driver)
    (package_copy / "cli.py").write_text("# the command line is not compiled in\n")
    assert source_fingerprint.__wrapped__(driver) == before
    law = package_copy / "physics" / "adhesion.py"
    law.write_text(law.read_text() + "\n# a changed law\n")
    assert source_fingerprint.__wrapped__(driver) != before
    constants = package_copy / "components" / "brake.py"  # MAX_CURVE_POINTS is frozen in
    changed = source_fingerprint.__wrapped__(driver)
    constants.write_text(constants.read_text() + "\n")
    assert source_fingerprint.__wrapped__(driver) != changed


TOY_CALLER = """
from {decorator_module} import {name}
from toy.law import law

@{decorator}
def caller():
    return law()
"""

TOY_LAW = """
from {decorator_module} import {name}

@{decorator}
def law():
    return {value}
"""


def _run_toy(tmp_path: Path) -> int:
    script = "from toy.caller import caller; print(caller())"
    out = subprocess.run(
        [sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    return int(out.stdout)


@pytest.mark.parametrize(
    ("decorator_module", "decorator", "stale"),
    [("numba", "njit(cache=True)", True), ("brakewave.numerics.compile", "kernel", False)],
    ids=["numba-alone-is-stale", "kernel"],
)
def test_a_cached_caller_sees_a_changed_callee(tmp_path, decorator_module, decorator, stale):
    """Two processes, one disk cache: the second runs after the callee's file has changed.
    With numba alone the caller's cache still holds the old callee (the hazard); with
    :func:`kernel` it is recompiled."""
    toy = tmp_path / "toy"
    toy.mkdir()
    (toy / "__init__.py").write_text("")
    names = {"decorator_module": decorator_module, "decorator": decorator}
    names["name"] = decorator.split("(")[0]
    (toy / "caller.py").write_text(textwrap.dedent(TOY_CALLER.format(**names)))
    (toy / "law.py").write_text(textwrap.dedent(TOY_LAW.format(value=1, **names)))
    assert _run_toy(tmp_path) == 1
    assert list((toy / "__pycache__").glob("caller.*.nbi"))  # the caller was cached
    (toy / "law.py").write_text(textwrap.dedent(TOY_LAW.format(value=2, **names)))
    assert _run_toy(tmp_path) == (1 if stale else 2)
