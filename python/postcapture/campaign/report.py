"""The campaign report: one self-contained HTML file (figures embedded as PNG
data), written beside the results table.

It shows the provenance and the campaign file, counts of passed and failed
cases, a histogram of each metric with its allowables, each metric against each
scalar parameter, contour maps over two-parameter grids with the allowable's
level drawn (over the points that ran, if the campaign stopped early), the
worst cases with the command that re-runs each, and the failures with their
messages.
"""

from __future__ import annotations

import base64
import io
import math
import shlex
from pathlib import Path

import jinja2
import matplotlib.pyplot as plt
import numpy as np

from ..files import write_atomically
from . import sampling
from .spec import command_path

WORST = 5
PAGE = jinja2.Template("""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{{ title }}</title>
<style>
body { font-family: sans-serif; max-width: 1200px; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; } td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; }
th { background: #f0f0f0; } pre { background: #f7f7f7; padding: 1em; overflow-x: auto; }
img { max-width: 100%; } .fail { color: #b00; } code { font-size: 0.9em; }
</style></head><body>
<h1>{{ title }}</h1>
<p>{{ counts }}</p>
{% if notes %}<p>Not drawn:</p><ul>{% for n in notes %}<li>{{ n }}</li>{% endfor %}</ul>{% endif %}
<h2>Provenance</h2>
<table>{% for k, v in provenance %}<tr><th>{{ k }}</th><td>{{ v }}</td></tr>{% endfor %}</table>
<details><summary>Campaign file</summary><pre>{{ campaign_text }}</pre></details>
{% if allowables %}<h2>Allowables</h2>
<table><tr><th>metric</th><th>min</th><th>max</th><th>cases outside</th></tr>
{% for a in allowables %}<tr><td>{{ a[0] }}</td><td>{{ a[1] }}</td><td>{{ a[2] }}</td><td>{{ a[3] }}</td></tr>{% endfor %}
</table>{% endif %}
{% for section, figures in sections %}<h2>{{ section }}</h2>
{% for caption, png in figures %}<figure><img alt="{{ caption }}" src="data:image/png;base64,{{ png }}">
<figcaption>{{ caption }}</figcaption></figure>{% endfor %}{% endfor %}
{% for caption, header, rows in tables %}<h2>{{ caption }}</h2>
<table><tr>{% for h in header %}<th>{{ h }}</th>{% endfor %}</tr>
{% for row in rows %}<tr>{% for c in row %}<td>{{ c }}</td>{% endfor %}</tr>{% endfor %}</table>{% endfor %}
</body></html>
""", autoescape=True)


def _png(fig) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return base64.b64encode(buffer.getvalue()).decode()


def _grid(n: int):
    """A figure of n >= 1 small axes, four to a row."""
    cols = min(4, max(1, n))
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.8 * rows), squeeze=False, constrained_layout=True)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:n])


def _unit(field) -> str:
    return (field.metadata or {}).get(b"unit", b"").decode()


def _label(field) -> str:
    unit = _unit(field)
    return f"{field.name} ({unit})" if unit and unit != "1" else field.name


def _scalar_parameters(table):
    out = []
    for f in table.schema:
        if (f.metadata or {}).get(b"role") == b"parameter" and str(f.type) == "double":
            out.append(f)
    return out


def _values(table, name) -> np.ndarray:
    return np.asarray(table.column(name).to_numpy(zero_copy_only=False), dtype=float)


def _metrics(table):
    """The metric fields that vary over the cases that ran (the figures show these)."""
    return [f for f in table.schema if (f.metadata or {}).get(b"role") == b"metric" and _note(table, f) is None]


def _note(table, field):
    """Why a metric is not drawn: the same in every case that ran (round-off is
    written as 0: e.g. roll and yaw of a planar motion); None if it varies."""
    x = _values(table, field.name)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return f"{field.name}: no finite value"
    if np.ptp(x) == 0.0:
        return f"{field.name}: {x[0]:.6g} in every case"
    return None


def _bounds(campaign, column):
    return [(a.low, a.high) for a in campaign.allowables if a.column == column]


def metric_ranges(table) -> list:
    """(metric, unit, min, median, max) over the cases that ran, for the metrics
    that vary."""
    ok = np.array([s == "ok" for s in table.column("status").to_pylist()], dtype=bool)
    out = []
    for f in _metrics(table):
        x = _values(table, f.name)[ok]
        x = x[np.isfinite(x)]
        if x.size:
            out.append((f.name, _unit(f), float(np.min(x)), float(np.median(x)), float(np.max(x))))
    return out


def _histograms(table, campaign, ok):
    fields = _metrics(table)
    if not fields:
        return []
    fig, axes = _grid(len(fields))
    for ax, f in zip(axes, fields):
        x = _values(table, f.name)[ok]
        x = x[np.isfinite(x)]
        if x.size:
            ax.hist(x, bins=min(40, max(5, int(np.sqrt(x.size)))), color="tab:blue")
        for low, high in _bounds(campaign, f.name):
            for b in (low, high):
                if math.isfinite(b):
                    ax.axvline(b, color="tab:red", ls="--", label="allowable")
        ax.set_xlabel(_label(f), fontsize=8)
        ax.tick_params(labelsize=7)
    return [("Each metric over the cases that ran (dashed: allowables)", _png(fig))]


def _scatters(table, campaign, ok, passed):
    figures = []
    fields = _metrics(table)
    for p in _scalar_parameters(table) if fields else ():
        x = _values(table, p.name)
        fig, axes = _grid(len(fields))
        for ax, f in zip(axes, fields):
            y = _values(table, f.name)
            ax.scatter(x[ok & passed], y[ok & passed], s=6, color="tab:blue", label="passed")
            ax.scatter(x[ok & ~passed], y[ok & ~passed], s=6, color="tab:red", label="outside an allowable")
            for low, high in _bounds(campaign, f.name):
                for b in (low, high):
                    if math.isfinite(b):
                        ax.axhline(b, color="tab:red", ls="--")
            ax.set_xlabel(_label(p), fontsize=7)
            ax.set_ylabel(_label(f), fontsize=7)
            ax.tick_params(labelsize=7)
        figures.append((f"Each metric against {p.name} (red: cases outside an allowable)", _png(fig)))
    return figures


def _map_axes(campaign):
    """The two grid parameters a map is drawn over -- numbers, not relative, each
    of two values or more, one case per point --, or None."""
    grid = [p for p in campaign.parameters if p.distribution == "grid" and not p.relative]
    if len(grid) != 2 or campaign.cases != sampling.grid_size(campaign.parameters):
        return None
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for p in grid for v in p.values):
        return None
    if min(len(p.values) for p in grid) < 2:
        return None
    return tuple(grid)


def grid_map(campaign, table, column: str) -> np.ndarray:
    """A metric over a two-parameter grid: element [i, j] is that of the case at
    the first grid parameter's i-th value and the second's j-th, NaN where no case
    ran (a campaign stopped by --limit or Ctrl-C). ValueError if the campaign
    draws no map (see the report's "Maps over the grid")."""
    axes = _map_axes(campaign)
    if axes is None:
        raise ValueError(f"{campaign.label}: no map: it needs exactly two numeric grid parameters, one case a point")
    a, b = axes
    z = np.full((len(a.values), len(b.values)), np.nan)
    for case, value in zip(table.column("case").to_pylist(), _values(table, column)):
        point = sampling.grid_point(campaign.parameters, case)
        z[point[a.key], point[b.key]] = value
    return z


def _contours(table, campaign):
    axes = _map_axes(campaign)
    fields = _metrics(table)
    if axes is None or not fields:
        return []
    a, b = axes
    fig, axes = _grid(len(fields))
    for ax, f in zip(axes, fields):
        z = np.ma.masked_invalid(grid_map(campaign, table, f.name))
        if z.count() and z.max() > z.min():
            cs = ax.contourf(b.values, a.values, z, levels=12, cmap="viridis")
            fig.colorbar(cs, ax=ax, shrink=0.8).ax.tick_params(labelsize=6)
            for low, high in _bounds(campaign, f.name):
                levels = [v for v in (low, high) if math.isfinite(v) and z.min() < v < z.max()]
                if levels:
                    ax.contour(b.values, a.values, z, levels=levels, colors="red", linewidths=1.5)
        ax.set_title(_label(f), fontsize=7)
        ax.set_xlabel(b.key, fontsize=7)
        ax.set_ylabel(a.key, fontsize=7)
        ax.tick_params(labelsize=7)
    ran = "" if table.num_rows == campaign.cases else f"; {table.num_rows} of the grid's {campaign.cases} points ran"
    return [(f"Each metric over the grid of {a.key} and {b.key} (red line: an allowable{ran})", _png(fig))]


def rerun_command(campaign, case: int, out) -> str:
    """The command that re-runs one case of the campaign with its histories and
    figures into ``out``/case<N>: the campaign by its shipped name or its path,
    with the campaign's --set assignments; paths relative to the working folder
    where they lie inside it."""
    held = [word for a in campaign.assignments for word in ("--set", a)]
    return shlex.join(["postcapture", "campaign", campaign.name, *held, "--case", str(case),
                       "--out", command_path(Path(out) / f"case{case}")])


def write_report(campaign, table, out, elapsed: float | None = None) -> Path:
    """Write ``out/report.html`` for a campaign's results table; returns its path."""
    out = Path(out)
    rows = table.to_pylist()
    ok = np.array([r["status"] == "ok" for r in rows], dtype=bool)
    passed = np.array([bool(r["passed"]) for r in rows], dtype=bool)
    meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
    counts = (f"{len(rows)} of {campaign.cases} cases: {int(passed.sum())} passed, "
              f"{int((ok & ~passed).sum())} outside an allowable, {int((~ok).sum())} failed to run"
              + (f"; {elapsed:.1f} s" if elapsed is not None else "") + ".")
    provenance = [(k, meta[k]) for k in ("postcapture_version", "commit", "date", "python", "platform", "campaign",
                                         "scenario", "held", "seed", "cases", "digest") if k in meta]
    allowables = [(a.column, a.low, a.high, sum(1 for r in rows if r["status"] == "ok" and not a.holds(r[a.column])))
                  for a in campaign.allowables]
    sections = [("Distributions", _histograms(table, campaign, ok)),
                ("Metrics against parameters", _scatters(table, campaign, ok, passed)),
                ("Maps over the grid", _contours(table, campaign))]
    sections = [(s, f) for s, f in sections if f]
    tables = [("Metric ranges over the cases that ran", ["metric", "unit", "min", "median", "max"],
               [[name, unit, f"{lo:.4g}", f"{mid:.4g}", f"{hi:.4g}"] for name, unit, lo, mid, hi in metric_ranges(table)])]
    keys = [p.key for p in campaign.parameters]
    for column in dict.fromkeys([a.column for a in campaign.allowables] + ([campaign.retain_by] if campaign.retain_by else [])):
        worst = sorted((r for r in rows if r["status"] == "ok"), key=lambda r: (-r[column], r["case"]))[:WORST]
        tables.append((f"Worst cases by {column}", ["case", column, *keys, "re-run"],
                       [[r["case"], f"{r[column]:.6g}", *[_fmt(r[k]) for k in keys],
                         rerun_command(campaign, r["case"], out)] for r in worst]))
    failed = [r for r in rows if r["status"] != "ok"]
    if failed:
        tables.append(("Cases that failed to run", ["case", "error", *keys, "re-run"],
                       [[r["case"], r["error"], *[_fmt(r[k]) for k in keys],
                         rerun_command(campaign, r["case"], out)] for r in failed[:50]]))
    notes = [n for f in table.schema if (f.metadata or {}).get(b"role") == b"metric" for n in [_note(table, f)] if n]
    page = PAGE.render(title=f"Campaign {Path(campaign.label).name}: {campaign.scenario_name}", counts=counts, notes=notes,
                       provenance=provenance, campaign_text=campaign.text, allowables=allowables,
                       sections=sections, tables=tables)
    path = out / "report.html"
    write_atomically(path, lambda p: Path(p).write_text(page))
    return path


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "[" + ", ".join(f"{v:.4g}" for v in value) + "]"
    return str(value)
