"""Campaign files: reading and validating them.

A campaign file is TOML::

    [campaign]
    description = "..."        # optional, one line
    scenario = "scenario1"     # a shipped name or a path (relative to the campaign file)
    impact = "hard"            # optional run choices, as for `postcapture run`:
                               # impact, impact_model, control, geometric_stiffening, t_end
    rtol = 1e-6                # optional integrator tolerances of every case (default:
    atol = 1e-8                # the scenario's simulation.rtol and .atol)
    cases = 1000               # optional with grid parameters (default: the grid's size)
    seed = 7

    [parameters."approach.hard.speed"]     # a scenario key path, as for overrides
    distribution = "uniform"               # see postcapture.campaign.sampling
    low = 0.05
    high = 0.15

    [metrics]
    keep = ["peak_root_moment", "attitude_excursion"]   # metric families (default: all)

    [allowables]
    peak_root_moment_link1 = { max = 250.0 }            # a metric column, or a family
    attitude_excursion = { max = 5.0 }                  # (then every column of it)

    [retain]
    histories = "worst"        # none | failures | worst | all: full histories kept
    count = 5                  # for worst: how many
    by = "peak_root_moment_link1"

Errors name the file, the line, the key, the value and what was expected, like
the scenario reader's.
"""

from __future__ import annotations

import hashlib
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .. import _core
from ..scenario import override_pairs, scenario_path
from . import metrics, sampling

RUN_OPTIONS = {  # [campaign] keys passed to the run, with what they accept
    "impact": ("soft", "hard"),
    "impact_model": ("flexible", "rigid"),
    "control": bool,
    "geometric_stiffening": bool,
    "t_end": float,
    "output_rate": float,
}
# [campaign] keys that set a scenario key of every case (a parameter of the same
# key path still sets its own value).
TOLERANCES = {"rtol": "simulation.rtol", "atol": "simulation.atol"}
RETAIN = ("none", "failures", "worst", "all")
MAX_CASES = 10_000_000


class CampaignError(ValueError):
    """A campaign file that cannot be run, with file, line, key and value."""


@dataclass(frozen=True)
class Allowable:
    """Bounds on one metric column; a case passes if every allowable holds."""

    column: str
    low: float = -math.inf
    high: float = math.inf

    def holds(self, value: float) -> bool:
        """Whether value lies within [low, high]."""
        return self.low <= value <= self.high


@dataclass(frozen=True)
class Campaign:
    """A validated campaign: everything a case needs, and nothing that depends on
    where it runs (it pickles to the workers)."""

    label: str                       # the campaign file as given (messages, provenance)
    text: str                        # its TOML text
    description: str
    scenario_name: str
    scenario_label: str              # source label of the scenario (its file name)
    scenario_text: str
    run: dict                        # run options (impact, control, t_end, ...)
    cases: int
    seed: int
    parameters: tuple                # sampling.Parameter, in file order
    metric_families: tuple
    allowables: tuple                # Allowable
    retain: str = "none"
    retain_count: int = 0
    retain_by: str = ""
    columns: tuple = field(default=())  # metrics.Column of this campaign's system, in order
    tolerances: dict = field(default_factory=dict)  # scenario overrides of every case (TOLERANCES)

    @property
    def digest(self) -> str:
        """SHA-256 of the campaign and scenario texts and the run options: a
        resumed campaign must match."""
        run = repr(sorted(self.run.items()))
        return hashlib.sha256("\0".join((self.text, self.scenario_text, run)).encode()).hexdigest()

    def values(self, case: int) -> dict:
        """The parameter values of one case, by key path (a pure function of the
        campaign, its seed and the case index)."""
        return sampling.draw(self.parameters, self.seed, case)

    def scenario(self, case: int, values: dict | None = None):
        """The case's scenario: the base scenario with the case's values applied
        (``values``: the case's, if already drawn)."""
        values = self.values(case) if values is None else values
        overrides = {**self.tolerances, **{k: v for k, v in values.items() if not k.startswith("run.")}}
        return _core.parse_scenario(self.scenario_text, self.scenario_label, override_pairs(overrides))

    def run_options(self, case: int, values: dict | None = None) -> dict:
        """Options of the case's run: the campaign's, then the case's run.* values."""
        values = self.values(case) if values is None else values
        return {**self.run, **{k[4:]: v for k, v in values.items() if k.startswith("run.")}}


def _line_of(text: str, table: tuple, key: str | None = None) -> int:
    """The line where `key` is set in `table` (a tuple of keys) -- as `key = ...`
    or as a [table.key] header --, else the table's header line, else 1: for
    messages only, so a plain scan of the text serves."""
    header_line, current = 1, ()
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if stripped.startswith("["):
            try:  # the header alone parses to nested tables along its key path
                doc = tomllib.loads(stripped)
            except tomllib.TOMLDecodeError:
                continue
            path = []
            while isinstance(doc, dict) and len(doc) == 1:
                k, doc = next(iter(doc.items()))
                path.append(k)
                doc = doc[-1] if isinstance(doc, list) and doc else doc
            current = tuple(path)
            if key is not None and current == table + (key,):
                return number
            if current == table:
                header_line = number
            continue
        if key is not None and current == table and re.match(r'\s*("?)' + re.escape(key) + r'\1\s*=', line):
            return number
    return header_line


class _Reader:
    """One table of the campaign file; errors say file:line: key = value: expected."""

    def __init__(self, label, text, table: dict, path: tuple):
        self.label, self.text, self.table, self.path = label, text, table, path
        self.used = set()

    def fail(self, key, expected, value=None):
        parts = self.path + ((key,) if key else ())
        name = ".".join(f'"{k}"' if re.search(r"[^A-Za-z0-9_-]", k) else k for k in parts)
        line = _line_of(self.text, self.path, key)
        shown = f" = {value!r}" if value is not None else (" is missing" if key and key not in self.table else "")
        raise CampaignError(f"{self.label}:{line}: {name}{shown}: expected {expected}")

    def get(self, key, default=None):
        self.used.add(key)
        return self.table.get(key, default)

    def need(self, key, expected):
        if key not in self.table:
            self.fail(key, expected)
        return self.get(key)

    def number(self, key, expected="a finite number", default=None):
        value = self.get(key) if key in self.table else default
        if value is None:
            self.fail(key, expected)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self.fail(key, expected, value)
        return float(value)

    def integer(self, key, low, high, default=None):
        value = self.get(key, default)
        expected = f"an integer from {low} to {high}"
        if value is None:
            self.fail(key, expected)
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            self.fail(key, expected, value)
        return value

    def choice(self, key, options, default=None):
        value = self.get(key, default)
        if value not in options:
            self.fail(key, "one of " + ", ".join(f'"{o}"' for o in options), value)
        return value

    def sub(self, key):
        value = self.get(key, {})
        if not isinstance(value, dict):
            self.fail(key, "a table", value)
        return _Reader(self.label, self.text, value, self.path + (key,))

    def finish(self):
        for key in self.table:
            if key not in self.used:
                self.fail(key, "no such key here (misspelt or misplaced?)", self.table[key])


def load_campaign(path) -> Campaign:
    """Read and validate a campaign file; CampaignError (a ValueError) names the
    file, line, key, value and expectation."""
    path = Path(path)
    if not path.is_file():
        raise CampaignError(f"campaign file {str(path)!r}: no such file")
    return parse_campaign(path.read_text(), str(path), base=path.parent)


def parse_campaign(text: str, label: str = "<campaign>", base: Path | None = None) -> Campaign:
    """A campaign from TOML text; scenario paths are relative to ``base``."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CampaignError(f"{label}: TOML syntax error: {error}") from None
    top = _Reader(label, text, doc, ())
    c = top.sub("campaign")
    if "campaign" not in doc:
        top.fail("campaign", "a [campaign] table")
    name = c.need("scenario", "a shipped scenario name or a scenario file path")
    if not isinstance(name, str):
        c.fail("scenario", "a shipped scenario name or a scenario file path", name)
    try:
        spath = scenario_path(name)
    except ValueError:
        spath = None
        if base is not None and (base / name).is_file():
            spath = base / name
        if spath is None:
            c.fail("scenario", "a shipped scenario name or an existing scenario file", name)
    scenario_text = spath.read_text()
    tolerances = {}
    for key, path in TOLERANCES.items():
        if key in c.table:
            tolerances[path] = c.number(key, "a positive number (integrator tolerance)")
            try:
                _core.parse_scenario(scenario_text, spath.name, override_pairs({path: tolerances[path]}))
            except ValueError as error:
                c.fail(key, f"a tolerance the scenario reader accepts ({error})", tolerances[path])
    try:
        base_scenario = _core.parse_scenario(scenario_text, spath.name, override_pairs(tolerances))
    except ValueError as error:
        raise CampaignError(f"{label}: scenario {name!r}: {error}") from None

    run = {}
    for key, accepted in RUN_OPTIONS.items():
        if key not in c.table:
            continue
        if accepted is bool:
            value = c.get(key)
            if not isinstance(value, bool):
                c.fail(key, "true or false", value)
        elif accepted is float:
            value = c.number(key, "a positive number (s)" if key == "t_end" else "a positive number (Hz)")
            if not value > 0:
                c.fail(key, "a positive number", value)
        else:
            value = c.choice(key, accepted)
        run[key] = value
    run.setdefault("output_rate", 1.0)  # metrics come from the continuous solution
    description = c.get("description", "")
    if not isinstance(description, str):
        c.fail("description", "a string", description)
    seed = c.integer("seed", 0, 2**63 - 1)

    parameters = []
    ptable = top.sub("parameters")
    for key in ptable.table:
        ptable.used.add(key)
        reader = ptable.sub(key)
        parameters.append(sampling.read_parameter(key, reader, base_scenario, scenario_text))
        reader.finish()
    ptable.finish()
    parameters = tuple(parameters)
    grid = sampling.grid_size(parameters)
    if "cases" in c.table:
        cases = c.integer("cases", 1, MAX_CASES)
        if grid > 1 and cases % grid:
            c.fail("cases", f"a multiple of the grid's {grid} points (or no 'cases': one case per point)", cases)
    elif grid > 1:
        cases = grid
    else:
        c.fail("cases", f"an integer from 1 to {MAX_CASES} (the number of cases)")
    c.finish()

    columns = _metric_columns(base_scenario, run, label)
    families = metrics.FAMILIES
    m = top.sub("metrics")
    if "keep" in m.table:
        keep = m.get("keep")
        if not isinstance(keep, list) or not keep or any(k not in families for k in keep):
            m.fail("keep", "a non-empty list of metric families from: " + ", ".join(families), keep)
        families = tuple(f for f in families if f in keep)
    m.finish()
    columns = tuple(col for col in columns if col.family in families)
    names = [col.name for col in columns]

    allowables = []
    a = top.sub("allowables")
    for key, bound in a.table.items():
        a.used.add(key)
        targets = [col.name for col in columns if key in (col.name, col.family)]
        if not targets:
            a.fail(key, "a kept metric column or family (" + ", ".join(names) + ")", bound)
        b = a.sub(key)
        low = b.number("min", default=-math.inf) if "min" in b.table else -math.inf
        high = b.number("max", default=math.inf) if "max" in b.table else math.inf
        if low == -math.inf and high == math.inf:
            a.fail(key, "a table with min and/or max, e.g. { max = 250.0 }", bound)
        b.finish()
        allowables += [Allowable(col, low, high) for col in targets]
    a.finish()

    r = top.sub("retain")
    retain = r.choice("histories", RETAIN, "none")
    count, by = 0, ""
    if retain == "worst":
        count = r.integer("count", 1, 10_000, default=5)
        by = r.get("by", allowables[0].column if allowables else names[0])
        if by not in names:
            r.fail("by", "a kept metric column (" + ", ".join(names) + ")", by)
    r.finish()
    top.finish()

    campaign = Campaign(label=label, text=text, description=description, scenario_name=str(name), scenario_label=spath.name,
                        scenario_text=scenario_text, run=run, cases=cases, seed=seed, parameters=parameters,
                        metric_families=families, allowables=tuple(allowables), retain=retain,
                        retain_count=count, retain_by=by, columns=columns, tolerances=tolerances)
    _check_keys(campaign, text, label)
    return campaign


def _metric_columns(base_scenario, run: dict, label: str) -> tuple:
    """The metric columns of the captured system, from a capture of the base
    scenario followed by one output step."""
    options = {**run, "t_end": 1.0 / run["output_rate"]}
    try:
        return metrics.columns(_core.run_scenario(base_scenario, **options))
    except (ValueError, RuntimeError) as error:
        raise CampaignError(f"{label}: the base scenario does not run with the campaign's choices: {error}") from None


def _check_keys(campaign: Campaign, text: str, label: str) -> None:
    """Every parameter's key path must be one the scenario reader accepts. It is
    read with the file's own value (always valid), or where the file has none with
    case 0's; a refusal is reported at the parameter's line. (A dispersed value the
    reader refuses in some case is that case's failure, not the campaign's.)"""
    values = campaign.values(0)
    for p in campaign.parameters:
        if p.key.startswith("run."):
            continue
        value = values[p.key] if p.base is None else p.base
        try:
            _core.parse_scenario(campaign.scenario_text, campaign.scenario_label, override_pairs({p.key: value}))
        except ValueError as error:
            line = _line_of(text, ("parameters", p.key))
            raise CampaignError(f"{label}:{line}: parameters.\"{p.key}\": the scenario reader refuses this key "
                                f"path with the value {value!r}: {error}") from None
