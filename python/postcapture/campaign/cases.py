"""Full histories of single cases: those a campaign retains, and any case re-run
on its own (``postcapture campaign FILE --case N``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .. import pipeline, plots
from ..files import write_atomically


def retained(campaign, rows) -> list:
    """The cases whose histories the campaign keeps ([retain] histories)."""
    if campaign.retain == "all":
        return [r["case"] for r in rows]
    if campaign.retain == "failures":
        return [r["case"] for r in rows if r["status"] != "ok" or not r["passed"]]
    if campaign.retain == "worst":
        ok = [r for r in rows if r["status"] == "ok" and np.isfinite(r[campaign.retain_by])]
        ok.sort(key=lambda r: (-r[campaign.retain_by], r["case"]))
        return [r["case"] for r in ok[:campaign.retain_count]]
    return []


def write_case(campaign, case: int, folder, figures: bool = True) -> list:
    """Re-run one case at the scenario's output rate and write its histories (CSV,
    NPZ, JSON summary), its scenario overrides and, with ``figures``, its plots
    into ``folder``. A case that fails writes its message instead. Returns the
    paths written."""
    folder = pipeline.output_folder(folder)
    values = campaign.values(case)
    stem = f"case{case}"
    spec = {"campaign": campaign.name, "case": case, "seed": campaign.seed, "values": values,
            "overrides": campaign.overrides(case, values), "run_options": campaign.run_options(case, values)}
    written = [write_atomically(folder / f"{stem}_case.json",
                                lambda p: Path(p).write_text(json.dumps(spec, indent=1) + "\n"))]
    options = {k: v for k, v in campaign.run_options(case, values).items() if k != "output_rate"}
    try:
        run = pipeline.run(campaign.scenario(case, values), **options)
    except (ValueError, RuntimeError) as error:
        message = f"{type(error).__name__}: {error}\n"
        written.append(write_atomically(folder / f"{stem}_error.txt", lambda p: Path(p).write_text(message)))
        return written
    drawn = plots.run_figures(run.dataset, f"{Path(campaign.label).stem} case {case}: {run.label}") if figures else {}
    written += list(pipeline.save(run, folder, stem, drawn).values())
    return written
