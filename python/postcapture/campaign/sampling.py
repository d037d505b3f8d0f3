"""Parameter distributions of a campaign, and the values of each case.

Case i's values are a pure function of (parameters, seed, i): its random numbers
come from ``numpy.random.default_rng([seed, i])``, drawn parameter by parameter in
the file's order, so any case can be computed alone, anywhere, in any order. A
grid point draws no random number: a campaign of grid parameters alone needs no
seed.

Distributions (keys of a ``[parameters."<key path>"]`` table):

- ``uniform``: ``low``, ``high``
- ``normal``: ``mean``, ``std``
- ``truncnormal``: ``mean``, ``std``, ``low``, ``high`` (the normal restricted to [low, high])
- ``loguniform``: ``low``, ``high`` (both > 0): log-uniform
- ``choice``: ``values`` (a list of one kind: numbers, booleans, strings or lists
  of numbers), optional ``weights``
- ``grid``: ``values`` (a list, as for choice), or ``low``, ``high``, ``num`` (linspace); the grid
  parameters form a full factorial, case i taking point i mod (grid size)
- ``cone``: ``axis`` (3 numbers), ``half_angle_deg``: unit vectors uniform over the
  cone's solid angle (for a direction such as ``payload.initial.spin_axis``)

``relative = true`` makes the drawn number, or the choice or grid value, a factor
of the scenario file's value (a number, or an array whose every element it
scales, e.g. ``payload.bodies[0].inertia``): normal with mean 1.0 and std 0.05 is
a 5 % dispersion, a grid of values [0.9, 1.1] two cases at -10 and +10 %. The
values recorded are those applied.

Key paths starting with ``run.`` choose run options per case: ``run.impact``
("soft"/"hard"), ``run.impact_model``, ``run.control``, ``run.geometric_stiffening``
(``choice`` or ``grid`` of their values).
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass

import numpy as np
from scipy import stats

DISTRIBUTIONS = ("uniform", "normal", "truncnormal", "loguniform", "choice", "grid", "cone")
RUN_KEYS = {"run.impact": ("soft", "hard"), "run.impact_model": ("flexible", "rigid"),
            "run.control": (False, True), "run.geometric_stiffening": (False, True)}
_PART = re.compile(r"([A-Za-z0-9_-]+)((?:\[\d+\])*)$")


@dataclass(frozen=True)
class Parameter:
    """One dispersed or swept scenario value."""

    key: str
    distribution: str
    args: tuple = ()          # (name, number) pairs of the distribution
    values: tuple = ()        # choice and grid values
    weights: tuple = ()       # choice weights, normalized
    relative: bool = False
    base: object = None       # the scenario file's value at key (None: absent)

    def arg(self, name):
        """The distribution argument called name (low, high, mean, std, ...)."""
        return dict(self.args)[name]


def base_value(doc: dict, key: str):
    """The value at a key path (``a.b[0].c``) of a parsed TOML document, or None."""
    node = doc
    for part in key.split("."):
        m = _PART.match(part)
        if not m or not isinstance(node, dict) or m.group(1) not in node:
            return None
        node = node[m.group(1)]
        for index in re.findall(r"\[(\d+)\]", m.group(2)):
            if not isinstance(node, list) or int(index) >= len(node):
                return None
            node = node[int(index)]
    return node


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _numbers(value) -> bool:
    """Whether value is a number or a non-empty list of numbers."""
    return _number(value) or isinstance(value, list) and bool(value) and all(map(_number, value))


def _kind(value):
    """The kind of a choice or grid value, which fixes its column's type: "number",
    "bool", "string" or "list" (of numbers); None for any other value."""
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, str):
        return "string"
    if _number(value):
        return "number"
    return "list" if _numbers(value) else None


def read_parameter(key: str, r, scenario_text: str) -> Parameter:
    """A parameter from its campaign table (a spec._Reader) and the scenario's text."""
    kind = r.choice("distribution", DISTRIBUTIONS)
    relative = r.get("relative", False)
    if not isinstance(relative, bool):
        r.fail("relative", "true or false", relative)
    base = None if key.startswith("run.") else base_value(tomllib.loads(scenario_text), key)
    if key.startswith("run."):
        if key not in RUN_KEYS:
            r.fail("", "a run option: " + ", ".join(RUN_KEYS), key)
        if kind not in ("choice", "grid") or relative:
            r.fail("distribution", f'"choice" or "grid" of {list(RUN_KEYS[key])} for {key}', kind)
    if relative and not _numbers(base):
        r.fail("relative", f"a key whose scenario value is a number or an array of numbers (it is {base!r})",
               relative)
    if relative and kind == "cone":
        r.fail("relative", "false for a cone (it draws unit vectors)", relative)

    def positive(name):
        value = r.number(name)
        if not value > 0:
            r.fail(name, "a positive number", value)
        return value

    args, values, weights = (), (), ()
    if kind == "uniform" or kind == "loguniform":
        low, high = (positive if kind == "loguniform" else r.number)("low"), r.number("high")
        if not high >= low:
            r.fail("high", f"a number >= low ({low})", high)
        args = (("low", low), ("high", high))
    elif kind == "normal":
        args = (("mean", r.number("mean")), ("std", positive("std")))
    elif kind == "truncnormal":
        low, high = r.number("low"), r.number("high")
        if not high > low:
            r.fail("high", f"a number > low ({low})", high)
        args = (("mean", r.number("mean")), ("std", positive("std")), ("low", low), ("high", high))
    elif kind == "cone":
        axis = r.need("axis", "3 numbers, not all zero")
        if not (isinstance(axis, list) and len(axis) == 3 and _numbers(axis) and any(axis)):
            r.fail("axis", "3 numbers, not all zero", axis)
        half = r.number("half_angle_deg")
        if not 0 <= half <= 180:
            r.fail("half_angle_deg", "a number from 0 to 180 (deg)", half)
        args = (("axis_x", axis[0]), ("axis_y", axis[1]), ("axis_z", axis[2]), ("half_angle_deg", half))
    elif kind == "grid" and "values" not in r.table:
        low, high = r.number("low"), r.number("high")
        num = r.integer("num", 1, 100_000)
        values = tuple(float(x) for x in np.linspace(low, high, num))
    else:  # choice, or grid of listed values
        values = r.need("values", "a non-empty list of values")
        if not isinstance(values, list) or not values or len(values) > 100_000:
            r.fail("values", "a non-empty list of at most 100 000 values", values)
        if key in RUN_KEYS and any(v not in RUN_KEYS[key] for v in values):
            r.fail("values", f"values from {list(RUN_KEYS[key])}", values)
        if relative and not all(map(_number, values)):
            r.fail("values", "numbers (factors of the scenario's value)", values)
        kinds = {_kind(v) for v in values}  # the values fill one column of the table
        if len(kinds) > 1 or None in kinds:
            r.fail("values", "values of one kind: numbers, true/false, strings or lists of numbers", values)
        values = tuple(values)
        if kind == "choice" and "weights" in r.table:
            w = r.get("weights")
            if not (isinstance(w, list) and len(w) == len(values) and _numbers(w) and min(w) >= 0 and sum(w) > 0):
                r.fail("weights", f"{len(values)} numbers >= 0, not all zero", w)
            weights = tuple(float(x) / sum(w) for x in w)
    return Parameter(key, kind, args, values, weights, relative, base)


def grid_size(parameters) -> int:
    """Points of the full-factorial grid of the grid parameters (1 if none)."""
    return math.prod(len(p.values) for p in parameters if p.distribution == "grid")


def grid_point(parameters, case: int) -> dict:
    """Case ``case``'s point of the grid: the index into each grid parameter's
    values, by key path. Case i takes point i mod the grid's size, the first grid
    parameter of the file varying slowest."""
    grid = [p for p in parameters if p.distribution == "grid"]
    if not grid:
        return {}
    point = np.unravel_index(case % grid_size(parameters), [len(p.values) for p in grid])
    return {p.key: int(i) for p, i in zip(grid, point)}


def _cone(p: Parameter, rng) -> list:
    axis = np.array([p.arg("axis_x"), p.arg("axis_y"), p.arg("axis_z")], dtype=float)
    axis /= np.linalg.norm(axis)
    cos_half = math.cos(math.radians(p.arg("half_angle_deg")))
    cos_t = 1.0 - rng.random() * (1.0 - cos_half)  # uniform in solid angle
    phi = 2.0 * math.pi * rng.random()
    helper = np.eye(3)[np.argmin(np.abs(axis))]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    sin_t = math.sqrt(max(0.0, 1.0 - cos_t * cos_t))
    return [float(x) for x in cos_t * axis + sin_t * (math.cos(phi) * e1 + math.sin(phi) * e2)]


def _sample(p: Parameter, rng):
    kind = p.distribution
    if kind == "uniform":
        return p.arg("low") + (p.arg("high") - p.arg("low")) * rng.random()
    if kind == "loguniform":
        return math.exp(math.log(p.arg("low")) + math.log(p.arg("high") / p.arg("low")) * rng.random())
    if kind == "normal":
        return p.arg("mean") + p.arg("std") * rng.standard_normal()
    if kind == "truncnormal":
        mean, std = p.arg("mean"), p.arg("std")
        a, b = (p.arg("low") - mean) / std, (p.arg("high") - mean) / std
        return float(stats.truncnorm.ppf(rng.random(), a, b, loc=mean, scale=std))
    if kind == "cone":
        return _cone(p, rng)
    # choice: one uniform number, so that every choice draws the same amount
    u = rng.random()
    cumulative = np.cumsum(p.weights) if p.weights else (np.arange(len(p.values)) + 1.0) / len(p.values)
    return p.values[min(int(np.searchsorted(cumulative, u, side="right")), len(p.values) - 1)]


def _scaled(base, factor):
    if isinstance(base, list):
        return [_scaled(b, factor) for b in base]
    return float(base) * float(factor)


def draw(parameters, seed: int | None, case: int) -> dict:
    """The values of case ``case``, by key path, as plain Python values (``seed``
    may be None if every parameter is a grid's)."""
    index = grid_point(parameters, case)
    # Only the random distributions draw (a grid point takes none, so a pure grid needs no generator).
    rng = np.random.default_rng([seed, case]) if len(index) < len(parameters) else None
    out = {}
    for p in parameters:
        value = p.values[index[p.key]] if p.distribution == "grid" else _sample(p, rng)
        if isinstance(value, np.generic):
            value = value.item()
        out[p.key] = _scaled(p.base, value) if p.relative else value
    return out
