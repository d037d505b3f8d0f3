"""``postcapture reproduce``: run every case of the study, the reconstruction
campaign and the figures, and write report.md and report.html.

The steps are separate functions so that a test (or a notebook) can run fewer
cases, or re-render the report from runs it already has.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .. import pipeline
from ..campaign.metrics import PASSAGE_MARGIN
from ..files import write_atomically
from ..scenario import load_scenario
from . import render, tables
from .cases import CONVERGED_SHAPES, MODE_STUDY_SCENARIOS, all_cases, beam_view, run_key
from .comparison import comparison
from .figures import GIF_FRAMES, STIFFENED_FIGURE, figures
from .measures import PERIOD_WINDOW, history
from .paper import statements
from .reconstruction import reconstruction_summary, reconstruction_values, run_reconstruction
from .stiffening import stiffening_rows, tension_notes

QUICK_T_END = 3.0  # s, every case in --quick
QUICK_GIF_FRAMES = GIF_FRAMES // 4


def run_cases(specs, out_dir: Path, t_end=None, progress=True) -> dict:
    """Run and save (CSV, NPZ, JSON in ``out_dir``) every case; returns runs by key."""
    runs = {}
    for k, spec in enumerate(specs, 1):
        if progress:
            sys.stderr.write(f"[{k}/{len(specs)}] {spec.key}\n")
        scenario = load_scenario(spec.scenario, spec.overrides())
        runs[spec.key] = pipeline.run(scenario, impact=spec.impact, impact_model=spec.impact_model,
                                      control=spec.control, t_end=t_end, output_rate=spec.output_rate,
                                      geometric_stiffening=spec.geometric_stiffening,
                                      progress=spec.key if progress else False)
        pipeline.save(runs[spec.key], out_dir, spec.key)
    return runs


def report_context(all_runs: dict, figure_paths: dict, quick: bool, elapsed: float, reconstruction=None) -> dict:
    """Everything the report's templates print: the numbers of every section,
    computed from the runs (``all_runs`` by case key), the figures' paths as the
    report links them, and the reconstruction campaign's tables (or None)."""
    linear, stiffened = beam_view(all_runs, False), beam_view(all_runs, True)
    recon = {} if reconstruction is None else {k: reconstruction_values(t) for k, (_, t) in reconstruction.items()}
    return {
        "paper": statements(),
        "counts": {"total": len(all_runs), "linear": len(linear), "stiffened": len(stiffened)},
        "t_end": history(linear[run_key("scenario1", "hard", False)], "time")[-1],
        "elapsed": elapsed, "quick": quick, "figures": figure_paths, "stiffened_suffix": STIFFENED_FIGURE,
        "passage_margin": PASSAGE_MARGIN, "period_window": PERIOD_WINDOW,
        "linear": comparison(linear, recon.get("linear")), "stiffened": comparison(stiffened, recon.get("stiffened")),
        "rates": tables.rate_rows(linear), "energy": tables.energy_rows(linear), "impact": tables.impact_rows(linear),
        "modes": {name: tables.mode_rows(linear, name) for name in MODE_STUDY_SCENARIOS},
        "shapes": {name: tables.shape_rows(stiffened, name) for name in MODE_STUDY_SCENARIOS},
        "converged_shapes": CONVERGED_SHAPES,
        "tension_notes": tension_notes(linear, stiffened), "stiffening_rows": stiffening_rows(linear, stiffened),
        "reconstruction": None if reconstruction is None else reconstruction_summary(reconstruction),
    }


def write_report(all_runs: dict, figure_paths: dict, out: Path, quick: bool, elapsed: float,
                 reconstruction=None) -> Path:
    """report.md and report.html in ``out`` from the runs, the figures (paths by
    name, None where not made) and the reconstruction campaign's tables; returns
    report.md's path."""
    relative = {name: None if p is None else str(Path(p).relative_to(out)) for name, p in figure_paths.items()}
    doc = render.render_document(report_context(all_runs, relative, quick, elapsed, reconstruction))
    md = out / "report.md"
    write_atomically(md, lambda p: p.write_text(doc.markdown()))
    write_atomically(md.with_suffix(".html"), lambda p: p.write_text(doc.html(base=out)))
    return md


def reproduce(out, quick: bool = False, progress: bool = True) -> Path:
    """Run every case, write the figures and ``report.md`` / ``report.html`` into
    ``out``; ``quick`` shortens every horizon to a smoke test. Returns report.md."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    t_end = QUICK_T_END if quick else None
    runs = run_cases(all_cases(), out / "runs", t_end=t_end, progress=progress)
    if progress:
        sys.stderr.write("scenario 3 reconstruction campaign\n")
    reconstruction = run_reconstruction(out / "reconstruction", t_end=t_end, progress=progress)
    if progress:
        sys.stderr.write("figures and report\n")
    figure_paths = figures(runs, out / "figures", QUICK_GIF_FRAMES if quick else GIF_FRAMES)
    return write_report(runs, figure_paths, out, quick, time.monotonic() - start, reconstruction)
