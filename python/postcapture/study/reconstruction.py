"""Scenario 3 over the unknowns of its reconstruction: the shipped campaign
``reconstruction`` run with each beam model, and which of its cases agree with
the paper's two statements on scenario 3 (station pitch, root moment)."""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np

from .. import campaign
from .agreement import spread, within_factor
from .paper import statements

# Agreement in magnitude, as the paper's numbers are read off its figures: the
# pitch within a factor 1.5, the root moment away from the passages within 3.
PITCH_FACTOR, MOMENT_FACTOR = 1.5, 3.0
BEAM_MODELS = (("linear", False), ("stiffened", True))  # name, geometric stiffening


def run_reconstruction(out: Path, t_end=None, progress=True) -> dict:
    """The shipped scenario-3 reconstruction campaign with each beam model:
    (campaign, results table) by "linear" and "stiffened", each with its campaign
    report in ``out``/<name>."""
    c = campaign.load_campaign(campaign.campaign_path("reconstruction"))
    tables = {}
    for name, stiffening in BEAM_MODELS:
        run = {**c.run, "geometric_stiffening": stiffening, **({} if t_end is None else {"t_end": t_end})}
        variant = replace(c, run=run)
        folder = out / name
        shutil.rmtree(folder, ignore_errors=True)
        outcome = campaign.run_campaign(variant, folder, progress=progress)
        tables[name] = (variant, campaign.read_results(outcome.results))
        campaign.write_report(variant, tables[name][1], folder, outcome.elapsed)
    return tables


def reconstruction_values(table) -> dict:
    """Per case that ran: station pitch after the run (deg), peak and calm span
    moments (N m, every link, by force summation), straight-arm passages."""
    rows = [r for r in table.to_pylist() if r["status"] == "ok"]
    peak = [max(v for k, v in r.items() if k.startswith("peak_span_moment_")) for r in rows]
    return {"rows": rows, "pitch": np.array([r["attitude_drift_pitch"] for r in rows]),
            "peak": np.array(peak), "calm": np.array([r["calm_span_moment"] for r in rows]),
            "passages": np.array([r["straight_arm_passages"] for r in rows])}


def consistent(values: dict) -> dict:
    """Which reconstructions agree with each of the paper's scenario-3 statements
    (boolean masks over ``values``' cases), and with both at once."""
    paper = statements()
    pitch_ok = within_factor(np.abs(values["pitch"]), paper["scenario3_pitch"].value, PITCH_FACTOR)
    moment_ok = within_factor(values["calm"], paper["scenario3_root_moment"].value, MOMENT_FACTOR)
    return {"pitch": pitch_ok, "moment": moment_ok, "both": pitch_ok & moment_ok}


def _level(value) -> str:
    """A swept value as the report prints it, the same for a parameter's value
    and for a results row's (a list and an array alike)."""
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(f"{float(x):g}" for x in value) + "]"
    return f"{value:g}" if isinstance(value, float) else str(value)


def main_effects(parameters, values: dict) -> list[dict]:
    """Per unknown and per level of it: the cases at that level, the band of the
    station pitch and of the moment away from the passages over them, and how many
    agree with each of the paper's statements (``consistent``) and with both. A
    statement's levels with no agreeing case rule that value out."""
    ok = consistent(values)
    effects = []
    for p in parameters:
        at = np.array([_level(r[p.key]) for r in values["rows"]])
        levels = []
        for level in (_level(v) for v in p.values):
            mask = at == level
            levels.append({"level": level, "cases": int(mask.sum()), "pitch": spread(values["pitch"][mask]),
                           "calm": spread(values["calm"][mask]),
                           "agreeing": {k: int((m & mask).sum()) for k, m in ok.items()}})
        effects.append({"key": p.key, "levels": levels})
    return effects


def reconstruction_summary(tables: dict) -> dict:
    """What the report says of the campaign: the swept parameters, the number of
    cases, per beam model the spreads of each metric, how many cases agree with
    the paper, the main effects of each unknown (``main_effects``) and the first
    ten cases consistent with both statements."""
    variant, _ = tables["linear"]
    keys = [p.key for p in variant.parameters]
    models = {}
    for name, (_, table) in tables.items():
        values = reconstruction_values(table)
        ok = consistent(values)
        both = [r for r, good in zip(values["rows"], ok["both"]) if good][:10]
        models[name] = {"spread": {k: spread(values[k]) for k in ("pitch", "peak", "calm", "passages")},
                        "agreeing": {k: int(mask.sum()) for k, mask in ok.items()},
                        "effects": main_effects(variant.parameters, values),
                        "both": [{"case": r["case"], "swept": [r[k] for k in keys], "pitch": r["attitude_drift_pitch"],
                                  "calm": r["calm_span_moment"]} for r in both]}
    return {"parameters": variant.parameters, "swept_keys": keys, "cases": variant.cases, "models": models,
            "pitch_factor": PITCH_FACTOR, "moment_factor": MOMENT_FACTOR}
