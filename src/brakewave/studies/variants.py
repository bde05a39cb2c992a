"""From a :class:`~brakewave.studies.spec.Study` to its variants.

Variants are numbered ``0 … n − 1``: compositions outermost, then the grid (first ``[[grid]]``
axis slowest), then the random samples. Variant ``k`` is ``(composition c, grid point g,
sample s)`` with ``k = (c · G + g) · S + s``.

Each ``[[random]]`` table ``j`` (from 1) draws sample ``s`` from its own stream,
``numpy.random.default_rng(numpy.random.SeedSequence(seed, spawn_key=(s, j)))`` (:func:`stream`):
one uniform u per draw, the k-th uniform for the k-th item a per-item path matches, the value
the distribution's quantile function at u. A draw depends on nothing else (not the worker, the
chunk, the grid point, the composition, nor how many numbers another table drew): every
composition and grid point sees the same scatter (common random numbers), item k of a sample
gets the same draw in a train of any length, and the same seed gives the same table on any
number of workers.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy import special

from brakewave.errors import ScenarioError
from brakewave.io._validation import Origin, validate
from brakewave.scenario import Scenario
from brakewave.studies.paths import Location, locations, set_values, show_location

if TYPE_CHECKING:
    from brakewave.studies.spec import Study

__all__ = [
    "DISTRIBUTIONS",
    "DRAW_SCHEME",
    "Distribution",
    "count",
    "stream",
    "variant",
    "variant_index",
]

#: Name of the scheme by which :func:`stream` and :class:`Distribution` turn a seed into the
#: draws, recorded in ``study.json``: a directory of chunks drawn by another scheme (before
#: brakewave drew each ``[[random]]`` table from its own stream) is not resumed.
DRAW_SCHEME = "seed-sequence(seed, spawn_key=(sample, table)), quantile of one uniform per item"


@dataclass(frozen=True)
class Distribution:
    """A distribution of random draws: its keys in a ``[[random]]`` table and its quantile
    function (inverse CDF).

    ``quantile(parameters, u)`` maps uniforms ``u`` in [0, 1) to draws, one to one; quantities
    are in SI units. Every draw being a function of one uniform, the k-th draw of a stream does
    not depend on how many are drawn: item k of a per-item table gets the same value in a
    train of any length.
    """

    required: tuple[str, ...]
    optional: tuple[str, ...]
    quantile: Callable[[Mapping[str, Any], np.ndarray], np.ndarray]

    def draw(self, rng: np.random.Generator, parameters: Mapping[str, Any], size: int):
        """``size`` draws from ``rng``: the quantiles of its next ``size`` uniforms."""
        return self.quantile(parameters, rng.random(size))


def _truncated_normal(u: np.ndarray, mean: float, std: float, low, high) -> np.ndarray:
    """Quantiles of the normal distribution restricted to [low, high] (inverse CDF)."""
    lo = 0.0 if low is None else special.ndtr((low - mean) / std)
    hi = 1.0 if high is None else special.ndtr((high - mean) / std)
    return mean + std * special.ndtri(lo + (hi - lo) * u)


def _normal(p, u):
    return _truncated_normal(u, p["mean"], p["std"], p.get("low"), p.get("high"))


def _lognormal(p, u):
    """ln X normal with median ``median`` and standard deviation ``sigma``."""
    log = lambda v: None if v is None else np.log(v)  # noqa: E731
    mu = np.log(p["median"])
    return np.exp(_truncated_normal(u, mu, p["sigma"], log(p.get("low")), log(p.get("high"))))


def _uniform(p, u):
    return p["low"] + (p["high"] - p["low"]) * u


def _choice(p, u):
    """Value i where the cumulative weights first exceed u (equal weights without
    ``weights``); the last cumulative weight is 1 exactly, so u < 1 always picks one, and a
    value of weight 0 never."""
    values = p["values"]
    weights = np.asarray(p["weights"] if "weights" in p else [1.0] * len(values))
    cumulative = np.cumsum(weights)
    picks = np.searchsorted(cumulative / cumulative[-1], u, side="right")
    return np.array([values[i] for i in picks], dtype=object)


#: Registry of the distributions of ``[[random]]`` tables, by ``distribution`` name.
DISTRIBUTIONS: dict[str, Distribution] = {
    "normal": Distribution(("mean", "std"), ("low", "high"), _normal),
    "lognormal": Distribution(("median", "sigma"), ("low", "high"), _lognormal),
    "uniform": Distribution(("low", "high"), (), _uniform),
    "choice": Distribution(("values",), ("weights",), _choice),
}


def stream(seed: int, sample: int, table: int) -> np.random.Generator:
    """The random stream of ``[[random]]`` table ``table`` (from 1) in sample ``sample``.

    A spawn key of :class:`numpy.random.SeedSequence` per (sample, table): streams that are
    independent of one another and of the scenario's own streams from ``default_rng([seed,
    i])`` (the adhesion's), even for a study seed equal to the scenario's.
    """
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(sample, table)))


def count(study: Study) -> int:
    """Number of variants of ``study``."""
    return len(study.compositions) * _grid_size(study) * study.samples


def _grid_size(study: Study) -> int:
    return int(np.prod([len(axis.values) for axis in study.grid], dtype=np.int64))


def variant_index(study: Study, k: int) -> tuple[int, tuple[int, ...], int]:
    """``(composition, grid value indices, sample)`` of variant ``k``."""
    rest, sample = divmod(k, study.samples)
    composition, g = divmod(rest, _grid_size(study))
    indices = []
    for axis in reversed(study.grid):
        g, i = divmod(g, len(axis.values))
        indices.append(i)
    return composition, tuple(reversed(indices)), sample


def _draws(study: Study, sample: int, data: Mapping[str, Any]):
    """Assignments, table columns and the ``[[random]]`` table (from 1) of each drawn field
    of ``sample``."""
    assignments: list[tuple[Location, Any]] = []
    columns: dict[str, Any] = {}
    sources: dict[str, int] = {}
    if not study.random:
        return assignments, columns, sources
    for k, parameter in enumerate(study.random, start=1):
        where = locations(data, parameter.path, study.file, f"random[{k}].field")
        size = len(where) if parameter.per_item else 1
        rng = stream(study.seed, sample, k)  # its own: no table shifts another's draws
        values = DISTRIBUTIONS[parameter.distribution].draw(rng, parameter.parameters, size)
        values = [_plain(v) for v in values]
        if parameter.per_item:
            assignments += list(zip(where, values, strict=True))
            columns |= {show_location(loc): v for loc, v in zip(where, values, strict=True)}
        else:
            assignments += [(loc, values[0]) for loc in where]
            columns[parameter.path.text] = values[0]
        sources |= dict.fromkeys(map(show_location, where), k)
    return assignments, columns, sources


def _plain(value: Any) -> Any:
    return value.item() if isinstance(value, np.generic) else value


def variant(study: Study, k: int) -> tuple[dict[str, Any], Scenario]:
    """The parameters (table columns) and the validated scenario of variant ``k``.

    Raises
    ------
    ScenarioError
        If a drawn value is outside its field's valid range; the message names the study
        file, the ``[[random]]`` table, the variant and the field.
    """
    c, grid_indices, sample = variant_index(study, k)
    composition = study.compositions[c]
    data = composition.scenario
    columns: dict[str, Any] = {"variant": k, "sample": sample}
    if study.has_compositions:
        columns["composition"] = composition.name
    assignments: list[tuple[Location, Any]] = []
    for j, (axis, i) in enumerate(zip(study.grid, grid_indices, strict=True), start=1):
        value = axis.values[i]
        where = locations(data, axis.path, study.file, f"grid[{j}].field")
        assignments += [(loc, value) for loc in where]
        columns[axis.path.text] = value
    drawn, drawn_columns, sources = _draws(study, sample, data)
    data = set_values(data, assignments + drawn)
    try:
        scenario = validate(Scenario, {**data, "name": f"{study.name}#{k}"}, Origin(study.file))
    except ScenarioError as exc:
        raise _draw_error(exc, study, k, sample, sources) from None
    return columns | drawn_columns, scenario


def check_draws(study: Study) -> None:
    """Validate, before anything runs, the variants that hold each ``[[random]]`` table's
    smallest and largest draw, per composition (at the first grid point): a draw outside its
    field's range is found at once, not after the chunks before it have been computed.
    Draws are cheap; only those extreme variants are validated. (A constraint between two
    drawn fields can still fail between the extremes: :func:`variant` checks every variant.)

    Raises
    ------
    ScenarioError
        As :func:`variant`, for the first extreme variant that is invalid.
    """
    if not study.random:
        return
    per_composition = _grid_size(study) * study.samples
    shared = {p.path.text: k for k, p in enumerate(study.random, start=1) if not p.per_item}
    for c, composition in enumerate(study.compositions):
        extremes: dict[int, tuple[float, int, float, int]] = {}  # table: (min, s, max, s)
        for sample in range(study.samples):
            _, columns, sources = _draws(study, sample, composition.scenario)
            for column, value in columns.items():
                table = sources.get(column, shared.get(column))  # one column per item, or one
                if table is None or not isinstance(value, int | float) or isinstance(value, bool):
                    continue  # a choice of names: validated with the study
                low, s_low, high, s_high = extremes.get(table, (value, sample, value, sample))
                if value < low:
                    low, s_low = value, sample
                if value > high:
                    high, s_high = value, sample
                extremes[table] = (low, s_low, high, s_high)
        samples = sorted({s for _, s_low, _, s_high in extremes.values() for s in (s_low, s_high)})
        for sample in samples:
            variant(study, c * per_composition + sample)


def _draw_error(
    exc: ScenarioError, study: Study, k: int, sample: int, sources: Mapping[str, int]
) -> ScenarioError:
    """The error of a variant whose random draw is invalid, naming the ``[[random]]`` table
    that drew it (a grid value or a composition was checked when the study was loaded)."""
    source = sources.get(exc.field or "")
    if source is None:
        return exc
    return ScenarioError(
        f"variant {k} (sample {sample}) drew an invalid {exc.field}: {exc.message}; "
        "truncate the distribution with 'low' and 'high' inside the valid range",
        file=study.file,
        field=f"random[{source}]",
        value=exc.value,
        valid=exc.valid,
    )
