"""Further ``brakewave`` sub-commands, one module each.

Every module of this package defines ``register(app)``, which adds its command(s) to the typer
``app`` of :mod:`brakewave.cli`; :func:`register_all` calls them all. A module imports its
heavy dependencies inside the command so that ``brakewave --help`` stays fast, and reports user
mistakes by raising :class:`brakewave.cli.UserError` (exit code 2, one line).
"""

from __future__ import annotations

import importlib
import pkgutil
from pathlib import Path

import typer

__all__ = ["output_path", "register_all"]


def output_path(value: str | Path) -> Path:
    """Parser of every ``-o``/``--output`` option: an empty path (an unset shell variable in
    ``-o "$OUT"``) would write into the current directory, so it is refused (exit code 2).
    A default (a :class:`~pathlib.Path`) passes through."""
    if isinstance(value, Path):
        return value
    if not value.strip():
        raise typer.BadParameter(
            "empty path; give a directory (-o results), or -o . for the current one"
        )
    return Path(value)


def register_all(app) -> None:
    """Add the commands of every module of this package to ``app``."""
    for module in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        importlib.import_module(f"{__name__}.{module.name}").register(app)
