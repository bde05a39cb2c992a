"""How every numba kernel of brakewave is compiled: :func:`kernel`, its flags and its cache.

``FASTMATH`` lets LLVM ignore the sign of zero (``nsz``) and fuse a multiplication and an
addition into one instruction (``contract``), and nothing else. ``nsz`` alone almost halves
the fast engine's time on the founding case (``benchmarks/``): the many ``min``, ``max``,
``abs`` and comparisons of the force laws become branch-free instructions, which IEEE
signed-zero semantics otherwise forbid. ``contract`` saves another 6–12 % (2026-12-17,
alternated runs in one process: 0.875 of the time on the 200-coach train, 0.94 on the
founding case and the WSP case). A fused multiply–add rounds once where two operations round
twice, so results differ from those without it at rounding level (the founding case's
stopping distance by 2e-12 relative, the 200-coach train's by 5e-7, where the steps follow
the rounding); they are the same bit for bit on one machine, run after run, as DESIGN.md
requires, and a processor without FMA instructions gets the unfused operations. No
reassociation and no approximate operations (``reassoc``, ``arcp``, ``afn``: no gain on top
of ``contract``), and NaN and infinity keep their meaning (no ``nnan``/``ninf``): the engines'
checks for a non-finite state still work.

Inlining. Numba's own ``inline="always"`` copies a function's typed IR into each caller, and
every copy is typed again: on a cold cache the founding case took 63 s to compile when the
force laws and the driver's helpers were all inlined that way. It is kept only where an
ordinary call costs run time, measured on the founding case: the right-hand side
(``rhs_kernel``) and the driver's trial step, whose many array arguments
would be reference-counted on every call, and ``coupling_force``, called once per coupling
and too large for LLVM to inline on its own (calling it doubled the engine's time). Every
other helper is an ordinary call, which LLVM inlines where it pays; the driver
(:func:`brakewave.engines.fast.integrate`) evaluates the right-hand side at a single place
besides the stages, and its bookkeeping avoids array-expression and slice assignment, which
pull in numba's broadcasting and error-message machinery. A cold compile of the founding case
now takes about 20 s; results are bit for bit those of the fully inlined code.

The disk cache. Numba keys a cached kernel on the source of the file that defines it and
nothing else, yet a kernel carries compiled copies of everything it calls in other files
(and the values of their module constants, frozen at compile time). Edit
``physics/adhesion.py`` and leave ``engines/fast.py`` alone, and numba loads the driver
compiled with the old wheel-slide law: on a machine that once ran an older brakewave (an
upgrade with ``pip install``, or CI reusing an environment), the fast engine silently computed
the old physics. :func:`kernel` therefore keys each kernel's cache also on
:func:`source_fingerprint`: a hash of its file and of every module of the package that file
imports, directly or through others. Any change to the physics invalidates every kernel that
could have compiled it in; a change to, say, the command line invalidates nothing.

Vectorisation. The DOPRI5 stage sums, error estimate and dense-output coefficients
(:mod:`brakewave.numerics.dopri`) are single passes over the components with the tableau's
coefficients written out, which LLVM turns into SIMD loops; a loop over the stages inside the
loop over the components stays scalar. The terms are added in the same order as before, so
this too changed no result (it cut the 200-coach train's time by about a fifth). Likewise the
right-hand side makes one pass along the train, each coupling evaluated in the turn of the
vehicle ahead of it and each vehicle's equation of motion formed as soon as its forces are
known (a second pass over the vehicles cost about 5 % more, a separate pass over the
couplings 2–5 %). For trains of 64 vehicles or more the fast engine takes SIMD passes instead
(:func:`brakewave.physics.motion.rhs_passes`, 0.76 of the time for 200 coaches), in a second
compiled copy of its driver (:mod:`brakewave.engines.fast`). Two things numba does decided
its shape (2026-12-17): a function inlined with ``inline="always"`` that takes an array
keeps the loop calling it from being vectorised, so the coupling pass reads its table in
the loop itself and is a function of its own; and a block that uses arrays under a branch
decided at run time (the choice between the two right-hand sides, or a call inlined into a
branch) makes numba count the arrays' references on every evaluation, which doubled a
10-vehicle train's right-hand side. Hence copies of the driver, each compiled with the other
branch pruned (a module constant, :func:`specialised`), rather than a choice inside it; a
third copy, compiled without the equipment beyond the seed model, runs the trains that have
none, such as the founding case (0.92 of its time).
"""

from __future__ import annotations

import ast
import functools
import hashlib
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba

__all__ = ["FASTMATH", "is_cached", "kernel", "source_fingerprint", "specialised"]

FASTMATH = {"nsz", "contract"}
"""A set, as numba requires (it is copied into each kernel's options; do not modify it)."""


def kernel(func: Callable[..., Any] | None = None, /, **options: Any) -> Any:
    """Compile ``func`` with numba as every brakewave kernel is: ``njit`` with the disk cache,
    NumPy's error model (division by zero gives inf, not an exception) and :data:`FASTMATH`;
    ``options`` go to ``njit`` as well (``@kernel(inline="always")``). The cache is keyed on
    :func:`source_fingerprint` of the kernel's file besides numba's own key (module docstring).
    ``@kernel(fastmath=False)`` compiles the arithmetic exactly as written (no fused
    multiply–adds), for a loop that must give what the same loop in Python gives.
    """
    if func is None:
        return functools.partial(kernel, **options)
    settings = {"cache": True, "error_model": "numpy", "fastmath": FASTMATH, **options}
    dispatcher = numba.njit(**settings)(func)
    _key_cache_on_sources(dispatcher, Path(func.__code__.co_filename))
    return dispatcher


def specialised(func: Callable[..., Any], name: str, **constants: Any) -> Callable[..., Any]:
    """A copy of the Python function ``func`` named ``name`` whose module globals
    ``constants`` are replaced, to be compiled with :func:`kernel` beside the original.

    Numba prunes a branch on a module constant before it compiles, so a copy with
    ``EQUIPMENT=False`` or ``LONG_TRAIN=True`` compiles only its own side of the branch; a
    copy with another function in place of one it calls calls that one. A branch decided at
    run time instead cost the founding case 8 % (numba counts the references of the arrays
    inlined into either side on every trial step). Each copy has its own name, and so its
    own entry in numba's disk cache."""
    namespace = dict(func.__globals__)
    namespace.update(constants)
    copy = types.FunctionType(func.__code__, namespace, name, func.__defaults__)
    copy.__qualname__ = name
    copy.__doc__ = func.__doc__
    return copy


def _key_cache_on_sources(dispatcher: Any, source: Path) -> None:
    """Add the fingerprint of ``source``'s imports to the stamp numba checks before it loads a
    cached kernel (numba's cache classes have kept this attribute since 0.49; the test suite
    checks every kernel carries the fingerprint, so a numba that moves it is noticed)."""
    index = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    if index is None or not hasattr(index, "_source_stamp") or not source.is_file():
        return
    index._source_stamp = (index._source_stamp, source_fingerprint(source))


COMPILING_NOTICE = (
    "compiling brakewave's kernels: the first run on a machine (or after an upgrade) takes "
    "20–60 s; later runs load them from the disk cache"
)
_announced = False
_known: set[int] = set()
"""The kernels checked already (their ``id``): cached, or compiled by the run that followed
the check, so a study's thousands of runs read numba's index files once."""


def announce_compiling(kernels: Any, say: Callable[[str], Any]) -> None:
    """``say(COMPILING_NOTICE)``, once per process, when numba's disk cache holds any of
    ``kernels`` for the current sources no more (:func:`is_cached` False): a first run is
    otherwise silent for up to a minute. The command line says it on its standard error,
    :func:`brakewave.simulate` as a warning of the ``brakewave`` logger; whichever comes
    first says it."""
    global _announced
    unknown = [k for k in kernels if id(k) not in _known]
    if not _announced and any(is_cached(k) is False for k in unknown):
        say(COMPILING_NOTICE)
        _announced = True
    _known.update(id(k) for k in unknown)


def is_cached(dispatcher: Any) -> bool | None:
    """Whether numba's disk cache holds a compiled ``dispatcher`` for the current sources
    (its index is there and carries this :func:`source_fingerprint`), so that the first call
    loads it instead of compiling for tens of seconds; None where numba's cache does not
    tell (the command line then says nothing)."""
    index = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    try:
        return bool(index._load_index())
    except Exception:  # a numba without this (private) index: unknown
        return None


@functools.cache
def source_fingerprint(source: Path) -> str:
    """SHA-256 of ``source`` and of every module of its top-level package that it imports,
    directly or through those modules (read from their ``import`` statements, not executed).

    >>> from brakewave.numerics import compile
    >>> len(source_fingerprint(Path(compile.__file__)))
    64
    """
    source = source.resolve()
    root = source.parent
    while (root.parent / "__init__.py").is_file():
        root = root.parent  # the top-level package's directory
    digest = hashlib.sha256()
    for path in sorted(_imported_sources(source, root)):
        digest.update(path.relative_to(root.parent).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def _imported_sources(source: Path, root: Path) -> set[Path]:
    """``source`` and the files of the modules under ``root`` it imports, transitively."""
    found: set[Path] = set()
    pending = [source]
    while pending:
        path = pending.pop()
        if path not in found:
            found.add(path)
            pending.extend(_direct_imports(path, root))
    return found


@functools.cache
def _direct_imports(path: Path, root: Path) -> tuple[Path, ...]:
    """The files of the modules under ``root`` that ``path`` imports itself (each file is
    parsed once per process: the kernels' files share most of their imports)."""
    package = path.parent.relative_to(root.parent).parts
    files: list[Path] = []
    for node in ast.walk(ast.parse(path.read_bytes(), filename=str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name.split(".") for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = list(package[: len(package) - node.level + 1]) if node.level else []
            base += node.module.split(".") if node.module else []
            names = [base] + [[*base, alias.name] for alias in node.names]
        else:
            continue
        for parts in names:
            if parts and parts[0] == root.name:
                files.extend(_module_file(root.parent, parts))
    return tuple(files)


def _module_file(top: Path, parts: list[str]) -> list[Path]:
    """The file of module ``parts`` under ``top`` (none if ``parts`` names no module)."""
    module = top.joinpath(*parts)
    for path in (module.with_suffix(".py"), module / "__init__.py"):
        if path.is_file():
            return [path]
    return []
