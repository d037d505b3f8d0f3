"""Command line: ``postcapture run`` (one scenario), ``reproduce`` (the paper's
study with a report), ``campaign`` (sweeps and Monte Carlo), ``scenarios`` and
``show`` (the shipped files) and ``sim`` (the C++ executable). Argument parsing
only; the work is done by ``pipeline``, ``plots``, ``report`` and ``campaign``."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from . import _core
from .extras import MissingExtra
from .files import CAMPAIGN_DIR, shipped_names
from .scenario import shipped_scenarios


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0.0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} must be a positive, finite number")
    return value


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="postcapture",
        description="Post-capture dynamics of a spacecraft, its flexible manipulator and a captured payload "
                    "(Cyril & Misra, JGCD 2000).")
    parser.add_argument("--version", action="version", version=f"postcapture {_core.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="{run,reproduce,campaign,scenarios,show,sim}")

    run = sub.add_parser("run", help="run one scenario: CSV, NPZ, JSON summary and figures",
                         description="Impact, capture and post-capture simulation of one scenario.")
    run.add_argument("scenario", help=f"a shipped scenario ({', '.join(shipped_scenarios())}) or a TOML file")
    for spec in _core.run_option_specs():  # shared with postcapture-sim
        unit = f", {spec['unit']}" if spec["unit"] else ""
        run.add_argument(f"--{spec['name']}", choices=spec["choices"] or None,
                         type=None if spec["choices"] else _positive, help=f"{spec['help']}{unit} (default: the file's)")
    run.add_argument("--out", default="out", help="output folder (default: out)")
    run.add_argument("--view", action="store_true",
                     help="also draw the motion in 3D: snapshots (_snapshots.png) and an interactive view "
                          "(_view.html, self-contained; needs the 'view' extra, plotly)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="change a scenario value before the file is read, e.g. approach.hard.speed=0.15 or "
                          "chaser.bodies[*].beam.modes_z=2 (repeatable; the value is TOML, a bare word a string)")

    rep = sub.add_parser("reproduce", help="run every case of the paper and write report.md and report.html",
                         description="Reproduce the paper's study: all scenarios and variants, figures, "
                                     "mode-count convergence, comparison with the paper.")
    rep.add_argument("--out", default="out", help="output folder (default: out)")
    rep.add_argument("--quick", action="store_true", help="short horizons (a smoke test; the comparison with the "
                                                          "paper needs the full run)")
    camp = sub.add_parser("campaign", help="run a sweep or Monte-Carlo campaign: results.parquet and report.html",
                          description="Run every case of a campaign file (a shipped name such as envelope, or a "
                                      "TOML path) on all local cores or a Dask cluster.")
    camp.add_argument("campaign", help=f"a shipped campaign ({', '.join(shipped_names(CAMPAIGN_DIR))}) or a TOML file")
    camp.add_argument("--out", help="output folder (default: out/<campaign name>)")
    camp.add_argument("--workers", type=_count, help="local worker processes (default: every core; 1: this process)")
    camp.add_argument("--scheduler", metavar="ADDRESS",
                      help="run on the dask.distributed cluster of this scheduler (e.g. tcp://host:8786)")
    camp.add_argument("--resume", action="store_true", help="continue an interrupted campaign in --out")
    camp.add_argument("--limit", type=_count, help="stop after this many more cases (--resume continues)")
    camp.add_argument("--case", type=_index, help="re-run one case: its full histories and figures into --out")
    camp.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                      help="hold a scenario value in every case, as for run --set (repeatable; replaces the "
                           "campaign file's [set] value of the same key)")
    sub.add_parser("scenarios", help="list the shipped scenarios and campaigns",
                   description="The shipped scenario and campaign files, by the names the commands take.")
    show = sub.add_parser("show", help="print a shipped scenario, URDF or campaign file (to copy and edit)",
                          description="Print a shipped scenario, URDF or campaign file, e.g. postcapture show scenario1 > "
                                      "mine.toml; a copy of scenario4 needs postcapture show ssrms.urdf > ssrms.urdf "
                                      "beside it.")
    show.add_argument("name", help="a shipped scenario or campaign name, or a shipped URDF's file name")
    sub.add_parser("sim", add_help=False, help="the standalone C++ executable postcapture-sim (same options as it)",
                   description="Runs postcapture-sim with the arguments given (postcapture sim --help lists them).")
    return parser


def _count(text: str) -> int:
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a positive integer")
    return int(text)


def _index(text: str) -> int:
    if not text.isdigit():
        raise argparse.ArgumentTypeError(f"{text!r}: expected a case index (0, 1, ...)")
    return int(text)


def _campaign(args) -> int:
    from . import campaign

    c = campaign.load_campaign(args.campaign, args.set)
    out = Path(args.out) if args.out else Path("out") / Path(c.label).stem
    if args.case is not None:
        if args.case >= c.cases:
            raise ValueError(f"--case {args.case}: the campaign has cases 0 to {c.cases - 1}")
        for p in campaign.write_case(c, args.case, out):
            print(p)
        return 0
    outcome = campaign.run_campaign(c, out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                                    limit=args.limit)
    table = campaign.read_results(outcome.results)
    kept = campaign.retained(c, table.to_pylist()) if outcome.complete else []
    for case in kept:
        campaign.write_case(c, case, out / "cases" / f"case{case}", figures=False)
    report = campaign.write_report(c, table, out, outcome.elapsed)
    print(f"postcapture campaign: {outcome.cases} of {c.cases} cases, {outcome.passed} passed, "
          f"{outcome.failed} failed to run, {outcome.elapsed:.1f} s" +
          (f"; histories of {len(kept)} cases in {out / 'cases'}" if kept else ""), file=sys.stderr)
    for name, unit, lo, mid, hi in campaign.metric_ranges(table):
        print(f"  {name:32s} {lo:11.4g} {mid:11.4g} {hi:11.4g}  {unit}  (min, median, max)", file=sys.stderr)
    print(outcome.results)
    print(report)
    if not outcome.complete:
        print("postcapture campaign: stopped after --limit; --resume continues", file=sys.stderr)
    return 0


def _scenarios(args) -> int:
    from . import scenario

    print("scenarios:")
    for name in scenario.shipped_scenarios():
        print(f"  {name:16s} {scenario.load_scenario(name).description}")
    try:
        from . import campaign
    except MissingExtra as missing:  # the scenarios are listed all the same
        print(f"campaigns: {missing}")
        return 0
    print("campaigns:")
    for name in campaign.shipped_campaigns():
        print(f"  {name:16s} {campaign.load_campaign(campaign.campaign_path(name)).description}")
    return 0


def _show(args) -> int:
    from . import scenario

    if args.name in scenario.shipped_scenarios():
        sys.stdout.write(scenario.scenario_path(args.name).read_text())
        return 0
    if args.name in scenario.shipped_urdfs():
        sys.stdout.write((scenario.SCENARIO_DIR / args.name).read_text())
        return 0
    from . import campaign  # only now: a scenario shows without the campaign extra

    if args.name in campaign.shipped_campaigns():
        sys.stdout.write(campaign.campaign_path(args.name).read_text())
    else:
        raise ValueError(f"{args.name!r} is neither a shipped scenario ({', '.join(scenario.shipped_scenarios())}), "
                         f"a shipped URDF ({', '.join(scenario.shipped_urdfs())}) "
                         f"nor a shipped campaign ({', '.join(campaign.shipped_campaigns())})")
    return 0


def sim_executable() -> str:
    """The postcapture-sim installed with this package (beside the Python scripts)."""
    import shutil
    import sysconfig

    for folder in (sysconfig.get_path("scripts"), str(Path(sys.executable).parent)):
        candidate = Path(folder) / "postcapture-sim"
        if candidate.is_file():
            return str(candidate)
    found = shutil.which("postcapture-sim")
    if found is None:
        raise FileNotFoundError("postcapture-sim is not installed beside this Python (pip install builds it)")
    return found


def _run(args) -> int:
    from . import pipeline, plots
    from .extras import require
    from .scenario import load_with_assignments

    if args.view:  # before the run, not after it
        require("view", "interactive 3D views", "plotly")
    scenario = load_with_assignments(args.scenario, args.set)
    options = pipeline.run_options(vars(args))
    out = pipeline.output_folder(args.out)  # a bad --out fails before the run, not after it
    stem = pipeline.run_stem(scenario, options.get("impact"), options.get("impact_model"), options.get("control"),
                             options.get("geometric_stiffening"))
    # A run too long to hold in memory streams its rows to the CSV.
    stream_to = out / f"{stem}.csv" if pipeline.output_rows(scenario, args.t_end, args.output_rate) > pipeline.MEMORY_ROWS else None
    interrupted = None
    try:
        result = pipeline.run(scenario, **options, stream_to=stream_to, progress=True)
    except pipeline.Interrupted as stop:  # keep what was reached, marked incomplete
        result, interrupted = stop.run, stop
    r = result.result
    label = result.label + (f" (every {result.keep_every}th output)" if result.keep_every > 1 else "")
    paths = pipeline.save(result, out, stem, plots.run_figures(result.dataset, label))
    if args.view:
        paths.update(_views(result, out, stem, label))
    if result.streamed is not None:
        print(f"postcapture run: {r.rows} rows streamed to {result.streamed}; no NPZ (it would hold them all); "
              f"figures show every {result.keep_every}th output", file=sys.stderr)
    s = pipeline.summary(result)
    print(json.dumps({"peak_span_moment_Nm": s["peak_span_moment_Nm"], "peak_span_station_m": s["peak_span_station_m"],
                      "peak_root_moment_Nm": s["peak_root_moment_Nm"],
                      "attitude_drift_deg": s["attitude_drift_deg"],
                      "singular_crossings": {"times_s": s["singular_crossings"]["times_s"]}}, indent=1))
    for p in paths.values():
        print(p)
    for w in r.warnings:
        print(f"postcapture run: warning: {w}", file=sys.stderr)
    for e in r.brake_events:  # the same lines as postcapture-sim's
        print(f"postcapture run: brake of joint '{e.joint}' {e.what} at t = {e.time:g} s", file=sys.stderr)
    if interrupted is not None:
        print(f"postcapture run: {interrupted}; the files hold what was reached (summary: complete = false)",
              file=sys.stderr)
        return 130
    return 0


def _views(result, out, stem, label) -> dict:
    """The 3D snapshots and the interactive view of a run's captured motion."""
    from . import view3d
    from .files import save_figure

    r = result.result
    model, first = r.system.model, r.system.first_payload_body
    parts = {"chaser": range(first), "payload": range(first, len(model.bodies))}
    view = view3d.view_figure(model, r.t, r.q, f"{label}: the motion in 3D", parts=parts)
    return {"snapshots": save_figure(view3d.snapshot_figure(model, r.t, r.q, f"{label}: configurations", parts=parts),
                                     out / f"{stem}_snapshots.png"),
            "view": view3d.write_view(view, out / f"{stem}_view.html")}


def _reproduce(args) -> int:
    from .study import reproduce

    path = reproduce(Path(args.out), quick=args.quick, progress=True)
    print(path)
    print(path.with_suffix(".html"))
    return 0


def main(argv=None) -> int:
    """Entry point of the ``postcapture`` command; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["sim"]:  # everything after it is postcapture-sim's: this process becomes it
        exe = sim_executable()
        os.execv(exe, [exe, *argv[1:]])
    args = _parser().parse_args(argv)
    try:
        return {"run": _run, "reproduce": _reproduce, "campaign": _campaign, "scenarios": _scenarios,
                "show": _show}[args.command](args)
    except (ValueError, FileNotFoundError, RuntimeError, MissingExtra) as error:
        print(f"postcapture {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as stop:
        # An interrupted run (pipeline.Interrupted) says where it stopped; Ctrl-C
        # anywhere else raises a KeyboardInterrupt without text.
        print(f"postcapture {args.command}: {str(stop) or 'interrupted by Ctrl-C'}", file=sys.stderr)
        return 130

