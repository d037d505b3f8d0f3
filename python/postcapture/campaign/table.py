"""The results table of a campaign: one row per case, as Parquet (pyarrow), with
the units of every column in its field metadata and the provenance (package
version, commit, campaign and scenario text, the values held in every case,
seed -- "none" for a pure grid --, platform) in the schema's.

Columns: ``case`` (0-based), ``status`` ("ok" or "failed"), ``error`` (the
failure's message), ``passed`` (status ok and every allowable met),
``warnings`` (where the run left the model's validity envelope), one column per
parameter named by its key path (the value applied), then one per metric.
"""

from __future__ import annotations

import functools
import json
import math
import re

import pyarrow as pa
import pyarrow.parquet as pq

from .. import _core
from ..files import write_atomically
from ..provenance import provenance

def parameter_unit(key: str) -> str:
    """The unit of a scenario key as the scenario schema gives it ("" for run
    options and unitless keys); array indices may be numbers or [*], and an
    element of an array value has the array's unit."""
    if key.startswith("run."):
        return ""
    pattern = re.sub(r"\[\d+\]", "[*]", key)
    units = _schema_units()
    return units.get(pattern, units.get(re.sub(r"\[\*\]$", "", pattern), ""))


@functools.lru_cache(maxsize=1)
def _schema_units() -> dict:
    return {k.path: k.unit for k in _core.scenario_keys()}


def _parameter_type(p):
    """The Arrow type of the values a parameter applies."""
    if p.distribution == "cone":
        return pa.list_(pa.float64())
    if p.relative:  # a factor of the file's value, shaped like it
        return pa.list_(pa.float64()) if isinstance(p.base, list) else pa.float64()
    kind = {bool: pa.bool_(), str: pa.string(), list: pa.list_(pa.float64())}
    # Choice and grid values are of one kind (sampling.read_parameter); the others draw numbers.
    return kind.get(type(p.values[0]), pa.float64()) if p.values else pa.float64()


def schema(campaign) -> pa.Schema:
    """The table's schema, fixed by the campaign alone (so every part agrees)."""
    def field(name, kind, unit, **extra):
        return pa.field(name, kind, metadata={"unit": unit, **extra})

    fields = [field("case", pa.int64(), "1"), field("status", pa.string(), ""), field("error", pa.string(), ""),
              field("passed", pa.bool_(), ""), field("warnings", pa.string(), "")]
    fields += [field(p.key, _parameter_type(p), parameter_unit(p.key), role="parameter", distribution=p.distribution)
               for p in campaign.parameters]
    fields += [field(c.name, pa.float64(), c.unit, role="metric", family=c.family) for c in campaign.columns]
    meta = {**provenance(), "campaign": campaign.name, "campaign_text": campaign.text,
            "scenario": campaign.scenario_name, "scenario_text": campaign.scenario_text,
            "held": json.dumps([list(pair) for pair in campaign.held]),
            "seed": "none" if campaign.seed is None else str(campaign.seed), "cases": str(campaign.cases),
            "digest": campaign.digest,
            "allowables": json.dumps([[a.column, a.low, a.high] for a in campaign.allowables])}
    return pa.schema(fields, metadata=meta)


def to_table(campaign, rows, schema_=None) -> pa.Table:
    """Rows (dicts from execute.run_case) as a table in case order (``schema_``:
    the campaign's schema, if formed already)."""
    s = schema(campaign) if schema_ is None else schema_
    rows = sorted(rows, key=lambda r: r["case"])
    columns = {f.name: [r.get(f.name, math.nan if f.type == pa.float64() else None) for r in rows] for f in s}
    return pa.Table.from_pydict(columns, schema=s)


def write(table: pa.Table, path) -> None:
    """Write a table as Parquet, atomically (complete or absent)."""
    write_atomically(path, lambda tmp: pq.write_table(table, tmp))


def read(path) -> pa.Table:
    """A results.parquet as a pyarrow Table (units and provenance in its metadata)."""
    return pq.read_table(path)
