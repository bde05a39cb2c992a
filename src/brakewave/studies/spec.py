"""Study files: a base scenario and its variations, in TOML (format: ``docs/studies.md``).

:func:`load_study` reads and checks a study file into a :class:`Study`. Every value is checked
where it enters: unknown keys get a "did you mean", and a value that no scenario could take
(a grid value, a distribution's bound) is rejected before anything runs, with one
:class:`~brakewave.errors.ScenarioError` naming the study file, the field, the value and the
valid range.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from brakewave.errors import ScenarioError
from brakewave.io._validation import Origin, check_keys, missing_file, validate
from brakewave.io.library import case_file, parse_toml
from brakewave.io.scenario_file import scenario_from_document
from brakewave.scenario import Scenario
from brakewave.studies.evaluate import METRICS
from brakewave.studies.paths import FieldPath, locations, parse_path, set_values, show_location
from brakewave.studies.variants import DISTRIBUTIONS, count
from brakewave.units import UnitParseError, to_si

__all__ = [
    "DEFAULT_CHUNK_SIZE",
    "DEFAULT_OUTPUT_STEP",
    "Composition",
    "GridAxis",
    "RandomParameter",
    "Study",
    "load_study",
    "parse_study",
]

#: Variants per task when the file sets no ``chunk_size`` [-], or fewer in a small study:
#: at most a sixteenth of its variants, so that up to 16 workers share even 9 variants
#: (one chunk of 50 ran on one worker).
DEFAULT_CHUNK_SIZE = 50
_MIN_CHUNKS = 16
#: Output sampling interval of every variant when the file sets no ``output_step`` [s]; the
#: resolution of the maximum deceleration and jerk (peak forces come from every step).
DEFAULT_OUTPUT_STEP = 0.1

_TOP_KEYS = (
    "name",
    "description",
    "base",
    "seed",
    "samples",
    "chunk_size",
    "output_step",
    "grid",
    "random",
    "composition",
    "limits",
)
_LIMIT_METRICS = tuple(name for name, unit in METRICS.items() if unit is not None)


@dataclass(frozen=True)
class GridAxis:
    """One ``[[grid]]`` axis: a field and its values (SI)."""

    path: FieldPath
    values: tuple[Any, ...]


@dataclass(frozen=True)
class RandomParameter:
    """One ``[[random]]`` field: its distribution and parameters (SI)."""

    path: FieldPath
    distribution: str
    parameters: Mapping[str, Any]
    per_item: bool


@dataclass(frozen=True)
class Composition:
    """A train composition: its name and the base scenario with it, as a plain dict."""

    name: str
    scenario: dict[str, Any]


@dataclass(frozen=True)
class Study:
    """A validated study (see ``docs/studies.md``).

    Attributes
    ----------
    name, description : str
        From the file.
    file : str
        The study file, as shown in messages.
    text : str
        The study file's content, recorded with the results.
    seed : int or None
        Seed of the random draws (None when the study draws nothing) [-].
    samples : int
        Random samples per composition and grid point (1 without ``[[random]]``) [-].
    chunk_size : int
        Variants per task [-].
    output_step : float
        Output sampling interval of each variant [s].
    compositions : tuple of Composition
        The base scenario in each composition (one, the base's own, without
        ``[[composition]]``).
    has_compositions : bool
        True if the file lists compositions (the table then has a ``composition`` column).
    grid : tuple of GridAxis
    random : tuple of RandomParameter
    limits : dict
        Metric name → limit [SI] of the exceedance probabilities.
    """

    name: str
    description: str
    file: str
    text: str
    seed: int | None
    samples: int
    chunk_size: int
    output_step: float
    compositions: tuple[Composition, ...]
    has_compositions: bool
    grid: tuple[GridAxis, ...]
    random: tuple[RandomParameter, ...]
    limits: dict[str, float]

    def fingerprint(self) -> str:
        """SHA-256 of everything that determines the results (to refuse a mismatched resume)."""
        content = {
            "text": self.text,
            "compositions": [(c.name, c.scenario) for c in self.compositions],
            "chunk_size": self.chunk_size,
        }
        encoded = json.dumps(content, sort_keys=True, default=str).encode()
        return hashlib.sha256(encoded).hexdigest()


def load_study(path: str | Path) -> Study:
    """Read and check the study file ``path``."""
    path = Path(path)
    if not path.is_file():
        raise ScenarioError(
            missing_file(path) if not path.exists() else "not a file", file=str(path)
        )
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read the file: {exc}", file=str(path)) from None
    return parse_study(text, file=str(path), directory=path.parent, default_name=path.stem)


def parse_study(text: str, *, file: str, directory: Path, default_name: str = "study") -> Study:
    """Build a :class:`Study` from the TOML ``text`` of a study file.

    ``directory`` is where a relative ``base`` path is looked up (the study file's folder).
    """
    document = parse_toml(text, file)
    top = Origin(file)
    if "base" not in document and {"train", "initial_speed"} & set(document):
        raise ScenarioError(
            "this is a scenario file, not a study: a study names its base scenario with "
            "base = (a packaged case or a scenario file) and varies it with [[grid]], "
            "[[random]] or [[composition]] tables (docs/studies.md)",
            file=file,
        )
    check_keys(document, _TOP_KEYS, top)
    base_document, base_label, base_name = _base_document(document, file, directory)
    compositions = _compositions(document, base_document, base_label, base_name, file)
    output_step = _quantity(document, "output_step", "s", file, DEFAULT_OUTPUT_STEP)
    if not 0.0 < output_step <= 10.0:
        raise _error(
            "value out of range", file, "output_step", document["output_step"], "> 0 s and ≤ 10 s"
        )
    compositions = tuple(
        Composition(c.name, set_values(c.scenario, [(("solver", "output_step"), output_step)]))
        for c in compositions
    )
    references = list(compositions)
    random = _random_parameters(document, references, file)
    grid = _grid(document, references, file)
    _varied_once(grid, random, compositions, file)
    study = Study(
        name=_string(document, "name", file, default_name),
        description=_string(document, "description", file, ""),
        file=file,
        text=text,
        seed=_seed(document, file, bool(random)),
        samples=_samples(document, file, bool(random)),
        chunk_size=_integer(document, "chunk_size", file, DEFAULT_CHUNK_SIZE, 1, 100_000),
        output_step=output_step,
        compositions=compositions,
        has_compositions="composition" in document,
        grid=grid,
        random=random,
        limits=_limits(document, file),
    )
    if "chunk_size" not in document:  # (a function of the file alone: resume finds it)
        small = max(1, -(-count(study) // _MIN_CHUNKS))
        study = replace(study, chunk_size=min(DEFAULT_CHUNK_SIZE, small))
    return study


def _error(message: str, file: str, field: str, value: object = None, valid: str | None = None):
    return ScenarioError(message, file=file, field=field, value=value, valid=valid)


def _string(document: Mapping[str, Any], key: str, file: str, default: str) -> str:
    value = document.get(key, default)  # documented default: see docs/studies.md
    if not isinstance(value, str):
        raise _error("expected a string", file, key, value)
    return value


def _integer(table, key: str, file: str, default: int | None, low: int, high: int, prefix=""):
    field = f"{prefix}{key}"
    if key not in table:
        if default is None:
            raise _error("missing required key", file, field, valid=f"an integer {low} … {high}")
        return default
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise _error("invalid value", file, field, value, f"an integer {low} … {high}")
    return value


def _quantity(table, key: str, unit: str, file: str, default: float | None, prefix="") -> float:
    if key not in table and default is not None:
        return default
    return _convert(table.get(key), unit, file, f"{prefix}{key}")


def _convert(value: object, unit: str, file: str, field: str) -> float:
    """``value`` (a number or a string with a unit) in the SI unit ``unit``."""
    if value is None:
        raise _error("missing required key", file, field, valid=f"a quantity in {unit or '1'}")
    try:
        result = to_si(value, unit)
    except UnitParseError as exc:
        valid = f"a quantity in {unit}" if unit else "a number, or a percentage ('60 %')"
        raise _error(str(exc), file, field, value, valid) from None
    if not math.isfinite(result):
        raise _error("expected a finite value", file, field, value)
    return result


def _seed(document, file: str, needed: bool) -> int | None:
    if not needed and "seed" not in document:
        return None
    return _integer(document, "seed", file, None, 0, 2**63 - 1)


def _samples(document, file: str, needed: bool) -> int:
    if not needed:
        if "samples" in document:
            raise _error("'samples' needs [[random]] tables", file, "samples", document["samples"])
        return 1
    return _integer(document, "samples", file, None, 1, 10_000_000)


def _base_document(document, file: str, directory: Path) -> tuple[dict[str, Any], str, str]:
    """The base scenario's file-level dict, the label errors name and its default name."""
    if "base" not in document:
        raise _error(
            "missing required key",
            file,
            "base",
            valid="a case name, a scenario file or a [base] table",
        )
    base = document["base"]
    if isinstance(base, dict):
        return base, file, "base"
    if not isinstance(base, str):
        raise _error("expected a case name, a path or a table", file, "base", base)
    if base.endswith(".toml") or "/" in base or "\\" in base:
        path = directory / base
        if not path.is_file():
            raise _error(
                "scenario file not found", file, "base", base, f"a file relative to {directory}"
            )
        return parse_toml(path.read_text(encoding="utf-8"), str(path)), str(path), path.stem
    try:
        text, label = case_file(base)
    except ScenarioError as exc:
        raise _error(exc.message, file, "base", base, exc.valid) from None
    return parse_toml(text, label), label, base


def _compositions(document, base: dict[str, Any], label: str, name: str, file: str):
    """The base scenario in each ``[[composition]]`` train (or its own), validated."""
    prefix = "base." if label == file else ""
    scenario = _scenario(base, label, name, file, prefix)
    if "composition" not in document:
        return [Composition(scenario.name, _plain_dump(scenario))]
    tables = document["composition"]
    if not isinstance(tables, list) or not tables or not all(isinstance(t, dict) for t in tables):
        raise _error("expected an array of tables [[composition]]", file, "composition", tables)
    result, names = [], set()
    for k, table in enumerate(tables, start=1):
        check_keys(table, ("name", "train"), Origin(file, f"composition[{k}]"))
        title = table.get("name")
        if not isinstance(title, str) or not title or title in names:
            raise _error("expected a unique, non-empty name", file, f"composition[{k}].name", title)
        names.add(title)
        variant = _scenario(
            {**base, "train": table.get("train")}, label, name, file, f"composition[{k}]."
        )
        result.append(Composition(title, _plain_dump(variant)))
    return result


def _scenario(document: dict[str, Any], label: str, name: str, file: str, prefix: str) -> Scenario:
    """Validate a scenario document with the scenario-file loader; errors in the parts the
    study wrote (``[base]``, a composition's ``train``) name the study file."""
    try:
        return scenario_from_document(document, file=label, default_name=name)
    except ScenarioError as exc:
        written = label == file or (exc.field or "").startswith(("train", "brake_command.position"))
        if not written or exc.file not in (label, None):
            raise
        field = f"{prefix}{exc.field}" if exc.field else prefix.rstrip(".") or None
        raise ScenarioError(
            exc.message, file=file, field=field, value=exc.value, valid=exc.valid
        ) from None


def _plain_dump(scenario: Scenario) -> dict[str, Any]:
    """The scenario as nested dicts and lists (tuples become lists)."""
    return json.loads(json.dumps(scenario.model_dump(), allow_nan=True))


def _tables(document, key: str, file: str) -> list[dict[str, Any]]:
    tables = document.get(key, [])  # an absent section varies nothing
    if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
        raise _error(f"expected an array of tables [[{key}]]", file, key, tables)
    return tables


def _path(table, references: list[Composition], file: str, prefix: str) -> FieldPath:
    """The table's ``field``, parsed and found in the base scenario of every composition."""
    if "field" not in table:
        raise _error(
            "missing required key",
            file,
            f"{prefix}field",
            valid="a field path, e.g. 'initial_speed'",
        )
    path = parse_path(table["field"], file, f"{prefix}field")
    for k, composition in enumerate(references):
        try:
            locations(composition.scenario, path, file, f"{prefix}field")
        except ScenarioError as exc:
            message = exc.message + _in_composition(references, k)
            raise _error(message, file, f"{prefix}field", exc.value, exc.valid) from None
    return path


def _in_composition(references: list[Composition], k: int) -> str:
    """`` in composition 'name'`` when the study has several compositions, else nothing."""
    return f" in composition {references[k].name!r}" if len(references) > 1 else ""


def _value(
    value: object, path: FieldPath, references: list[Composition], file: str, field: str
) -> Any:
    """``value`` converted to SI and checked by validating the base scenario of every
    composition with it."""
    converted = _convert(value, path.unit, file, field) if path.unit is not None else value
    for k, composition in enumerate(references):
        where = locations(composition.scenario, path, file, field)
        data = set_values(composition.scenario, [(loc, converted) for loc in where])
        try:
            validate(Scenario, data, Origin(file))
        except ScenarioError as exc:
            message = f"{exc.message} (at {exc.field})" if exc.field else exc.message
            message += _in_composition(references, k)
            raise _error(message, file, field, value, exc.valid) from None
    return converted


def _grid(document, references: list[Composition], file: str) -> tuple[GridAxis, ...]:
    axes = []
    for k, table in enumerate(_tables(document, "grid", file), start=1):
        prefix = f"grid[{k}]."
        check_keys(table, ("field", "values"), Origin(file, f"grid[{k}]"))
        path = _path(table, references, file, prefix)
        values = table.get("values")
        if not isinstance(values, list) or not values:
            raise _error("expected a non-empty list", file, f"{prefix}values", values)
        axes.append(
            GridAxis(
                path,
                tuple(
                    _value(v, path, references, file, f"{prefix}values[{j}]")
                    for j, v in enumerate(values, start=1)
                ),
            )
        )
    return tuple(axes)


def _varied_once(
    grid: Sequence[GridAxis],
    random: Sequence[RandomParameter],
    compositions: Sequence[Composition],
    file: str,
) -> None:
    """A field in two tables would take the later table's values only (a grid's axis would
    vanish, or every grid point repeat the draws), while the results table recorded the
    earlier's: an error naming both. The fields are compared where the paths lead, in every
    composition, so that ``[*]``, ``[1-6]`` and ``[5]`` that meet are found too."""
    tables = [(f"grid[{k}]", a.path) for k, a in enumerate(grid, start=1)]
    tables += [(f"random[{k}]", r.path) for k, r in enumerate(random, start=1)]
    for composition in compositions:
        seen: dict[tuple, str] = {}
        for table, path in tables:
            for where in locations(composition.scenario, path, file, f"{table}.field"):
                if where in seen and seen[where] != table:
                    raise _error(
                        f"the field {show_location(where)} is varied already by {seen[where]}; "
                        "the later table would override it",
                        file,
                        f"{table}.field",
                        path.text,
                        "each field in one [[grid]] or [[random]] table",
                    )
                seen[where] = table


def _random_parameters(document, references: list[Composition], file: str):
    return tuple(
        _random_parameter(table, references, file, f"random[{k}].")
        for k, table in enumerate(_tables(document, "random", file), start=1)
    )


def _random_parameter(
    table, references: list[Composition], file: str, prefix: str
) -> RandomParameter:
    name = table.get("distribution")
    if name not in DISTRIBUTIONS:
        raise _error(
            "unknown distribution",
            file,
            f"{prefix}distribution",
            name,
            "one of " + ", ".join(map(repr, DISTRIBUTIONS)),
        )
    law = DISTRIBUTIONS[name]
    check_keys(
        table,
        ("field", "distribution", "per_item", *law.required, *law.optional),
        Origin(file, prefix[:-1]),
    )
    path = _path(table, references, file, prefix)
    for key in law.required:
        if key not in table:
            raise _error(
                "missing required key",
                file,
                f"{prefix}{key}",
                valid=f"required by distribution {name!r}",
            )
    parameters = _distribution_parameters(table, name, path, references, file, prefix)
    return RandomParameter(path, name, parameters, _per_item(table, path, file, prefix))


def _per_item(table, path: FieldPath, file: str, prefix: str) -> bool:
    if not path.many:
        if "per_item" in table:
            raise _error(
                "'per_item' needs a path with [*] or [j-k]",
                file,
                f"{prefix}per_item",
                table["per_item"],
            )
        return False
    value = table.get("per_item")
    if not isinstance(value, bool):
        raise _error(
            "expected true (one draw per item) or false (one draw for all)",
            file,
            f"{prefix}per_item",
            value,
            "true or false",
        )
    return value


def _distribution_parameters(table, name: str, path: FieldPath, references, file: str, prefix):
    """The distribution's parameters in SI, checked (bounds against the field's range)."""
    if name == "choice":
        return _choice_parameters(table, path, references, file, prefix)
    if not path.numeric:
        raise _error(
            f"distribution {name!r} needs a numeric field", file, f"{prefix}field", path.text
        )
    unit = path.unit if path.unit is not None else ""
    p: dict[str, Any] = {}
    for key in ("mean", "std", "median", "low", "high"):
        if key in table:
            p[key] = _convert(table[key], unit, file, f"{prefix}{key}")
    if "sigma" in table:
        p["sigma"] = _convert(table["sigma"], "", file, f"{prefix}sigma")
    for key in ("std", "sigma", "median"):
        if key in p and not p[key] > 0.0:
            raise _error("value out of range", file, f"{prefix}{key}", table[key], "> 0")
    if name == "lognormal" and any(p.get(k, 1.0) <= 0.0 for k in ("low", "high")):
        raise _error("lognormal bounds must be > 0", file, f"{prefix}low", table.get("low"), "> 0")
    if "low" in p and "high" in p and not p["low"] < p["high"]:
        raise _error(
            "'low' must be less than 'high'",
            file,
            f"{prefix}high",
            table["high"],
            f"> {table['low']}",
        )
    for key in ("low", "high"):
        if key in p:
            _value(p[key], path, references, file, f"{prefix}{key}")
    return p


def _choice_parameters(table, path: FieldPath, references, file: str, prefix: str):
    values = table["values"]
    if not isinstance(values, list) or not values:
        raise _error("expected a non-empty list", file, f"{prefix}values", values)
    checked = [
        _value(v, path, references, file, f"{prefix}values[{j}]")
        for j, v in enumerate(values, start=1)
    ]
    p: dict[str, Any] = {"values": tuple(checked)}
    if "weights" in table:
        weights = table["weights"]
        good = isinstance(weights, list) and len(weights) == len(values)
        good = good and all(
            isinstance(w, int | float) and not isinstance(w, bool) and w >= 0 for w in weights
        )
        if not good or sum(weights) <= 0:
            raise _error(
                "invalid weights",
                file,
                f"{prefix}weights",
                weights,
                f"{len(values)} numbers ≥ 0, not all 0",
            )
        p["weights"] = tuple(float(w) for w in weights)
    return p


def _limits(document, file: str) -> dict[str, float]:
    table = document.get("limits", {})  # no limits: no exceedance probabilities
    if not isinstance(table, dict):
        raise _error("expected a table [limits]", file, "limits", table)
    check_keys(table, _LIMIT_METRICS, Origin(file, "limits"))
    return {
        key: _convert(value, "" if METRICS[key] == "-" else METRICS[key], file, f"limits.{key}")
        for key, value in table.items()
    }
