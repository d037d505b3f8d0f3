"""Postcapture against Exudyn's ANCF cables at equal accuracy: the two-link arm.

Usage:  python bench/bench_exudyn.py [--quick] [--repeats N]
Needs the optional package exudyn (pip install exudyn) and the installed
postcapture package (make build). Under 3 minutes of CPU on the 2-core
development machine (most of it the converged reference and its refinement
check); --quick uses a coarser reference, skips the refinement check and times
fewer repeats (about 30 s; its numbers are indicative only).

The arm is the one of tests/python/test_stiffening_exudyn.py (built by its
``arm_model``, on the Exudyn side by ``exudyn_reference.two_link_arm``): two
SRMS booms (8.13 m, 20 kg, EI = 881 N m^2) on free revolute joints, a 1000 kg
payload on a free wrist, link 2 turning about the elbow at 0.0524 rad/s, no
gravity, 10 s sampled every 0.05 s.

What it measures:

1. A converged ANCF reference (Exudyn, generalized-alpha, fixed step): 32
   elements per link, step 2.5e-4 s; then the same with 48 elements and with
   half the step, and the largest change of each output, to show that the
   reference is converged well below the errors compared below.
2. postcapture with stiffened beams and 1 to 8 shape functions per link, of
   both families: the clamped-free modes and the tip-load shapes (CVODE Adams,
   the package's default integrator). Its tolerance is the
   loosest of rtol 1e-4 .. 1e-8 in steps of 1, 2, 5 a decade, as fine a
   ladder as the ANCF steps' below (atol = rtol/100), whose integration error
   (difference from an rtol 1e-10 run) is at most a tenth of its error against
   the reference in every output, so that the error is the model's.
3. A grid of ANCF models, 1 to 16 elements per link x steps 0.1 to 1e-3 s
   (a step above the output spacing is interpolated linearly by two_link_arm).
   For each of our models the cheapest ANCF model whose errors are all within
   ours is taken (and the cheapest within twice ours); the other way round, for
   each such ANCF model the cheapest of our models (either family) whose errors
   are all within its errors.
4. Errors: the largest |difference| from the reference over the 201 output
   times, of the joint angles (rad, the larger of shoulder and elbow) and of
   each link's tip deflection (in % of the reference's peak |deflection|).
   CPU time: time.process_time of a whole run (model building, integration,
   outputs), the best of --repeats runs, the runs of all the compared models
   interleaved. The target is ANCF CPU / postcapture CPU >= 10 at equal
   accuracy.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "python"))
import exudyn  # noqa: E402
import exudyn_reference as ref  # noqa: E402
import test_stiffening_exudyn as arm  # noqa: E402

KEYS = ("theta", "tip1", "tip2")
TARGET = 10.0
SHAPES = {"cantilever": "modes", "tip-load": "tip-load"}  # bending_shapes -> its label in the tables
OUR_MODES = (1, 2, 3, 4, 6, 8)
FEW_MODES = (2, 3, 4, 6)  # the rows of the table
OUR_RTOLS = (1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8)
ANCF_ELEMENTS = (1, 2, 3, 4, 6, 8, 12, 16)
ANCF_STEPS = (0.1, 0.05, 0.025, 0.01, 0.005, 0.0025, 0.001)


def ancf_run(n, h):
    return ref.two_link_arm(arm.T_ARM, n_elements=n, step=h, wrist="pinned")


def ours_run(model, rtol):
    """Our arm, model = (bending_shapes, count), at tolerance rtol (atol = rtol/100)."""
    shapes, modes = model
    return arm.arm_run(True, arm.T_ARM, modes, "pinned", shapes, rtol)


def errors(out, exact):
    """Joint angles: max |difference| (rad); tips: max |difference| in % of the exact peak."""
    e = {"theta": max(np.abs(out[k] - exact[k]).max() for k in ("theta1", "theta2"))}
    for k in ("tip1", "tip2"):
        e[k] = 100.0 * np.abs(out[k] - exact[k]).max() / np.abs(exact[k]).max()
    return e


def within(e, bound, factor=1.0):
    return all(e[k] <= factor * bound[k] for k in KEYS)


def timed(run):
    cpu = time.process_time()
    out = run()
    return out, time.process_time() - cpu


def quiet_ancf(n, h):
    """An ANCF run, or None where Exudyn's Newton iteration fails (its message muted)."""
    exudyn.config.printToConsole = False
    try:
        return timed(lambda: ancf_run(n, h))
    except RuntimeError:
        return None
    finally:
        exudyn.config.printToConsole = True


def fmt_err(e):
    return f"{e['theta']:>10.2e} {e['tip1']:>8.3f} {e['tip2']:>8.3f}"


def reference(quick):
    n, h = (16, 5e-4) if quick else (32, 2.5e-4)
    exact, cpu = timed(lambda: ancf_run(n, h))
    print(f"ANCF reference: {n} elements per link, step {h:g} s ({cpu:.1f} s CPU)")
    change = None
    if not quick:
        print("refinement check, max |change| from the reference (rad; % of its peaks):")
        print(f"{'elements':>10} {'step s':>10} {'angle':>10} {'tip1 %':>8} {'tip2 %':>8} {'CPU s':>7}")
        change = dict.fromkeys(KEYS, 0.0)
        for n_i, h_i in ((48, h), (n, h / 2)):
            out, cpu = timed(lambda: ancf_run(n_i, h_i))
            e = errors(out, exact)
            change = {k: max(change[k], e[k]) for k in KEYS}
            print(f"{n_i:>10} {h_i:>10.4g} {fmt_err(e)} {cpu:>7.1f}")
    return exact, change


def our_models(exact):
    """Per (bending_shapes, count): {"rtol", "e" (errors against the reference), "cpu" (of the search)}."""
    models = {}
    for key in [(shapes, modes) for shapes in SHAPES for modes in OUR_MODES]:
        tight = ours_run(key, 1e-10)
        e = errors(tight, exact)
        for rtol in OUR_RTOLS:
            out, cpu = timed(lambda: ours_run(key, rtol))
            integration = errors(out, tight)
            if all(integration[k] <= 0.1 * e[k] for k in KEYS):
                models[key] = {"rtol": rtol, "e": errors(out, exact), "cpu": cpu}
                break
        else:
            raise RuntimeError(f"{key}: no tolerance of the ladder is accurate enough")
    return models


def ancf_models(exact):
    """Per (elements, step) that ran: {"e" (errors against the reference), "cpu" (best of two)}."""
    models = {}
    for n in ANCF_ELEMENTS:
        for h in ANCF_STEPS:
            runs = [quiet_ancf(n, h) for _ in range(2)]
            if runs[0] is not None and runs[1] is not None:
                models[(n, h)] = {"e": errors(runs[0][0], exact), "cpu": min(r[1] for r in runs)}
    return models


def cheapest(models, bound, factor=1.0):
    """The key of the cheapest model (by its search CPU) with errors within factor * bound."""
    ok = [(m["cpu"], key) for key, m in models.items() if within(m["e"], bound, factor)]
    return min(ok)[1] if ok else None


def best_cpu(runs, repeats):
    """Best process time of each run, the runs interleaved, repeats rounds."""
    best = dict.fromkeys(runs, np.inf)
    for _ in range(repeats):
        for key, run in runs.items():
            best[key] = min(best[key], timed(run)[1])
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="coarser reference, no refinement check, 3 repeats")
    parser.add_argument("--repeats", type=int, default=None, help="timing repeats (default 7, quick 3)")
    args = parser.parse_args()
    repeats = args.repeats or (3 if args.quick else 7)

    exact, change = reference(args.quick)
    ours = our_models(exact)
    ancf = ancf_models(exact)
    failed = len(ANCF_ELEMENTS) * len(ANCF_STEPS) - len(ancf)
    print(f"ANCF grid: {len(ancf)} models ran, {failed} failed (Newton iteration)")

    rows = [(shapes, modes) for shapes in SHAPES for modes in FEW_MODES]
    matches = {}  # our model -> (ANCF within ours, ANCF within 2x ours)
    for key in rows:
        bound = ours[key]["e"]
        matches[key] = (cheapest(ancf, bound), cheapest(ancf, bound, 2.0))
    back = {}  # ANCF model -> cheapest of ours within its errors
    for key in sorted({k for pair in matches.values() for k in pair if k is not None}):
        back[key] = cheapest(ours, ancf[key]["e"])

    runs = {("ours", m): (lambda m=m: ours_run(m, ours[m]["rtol"]))
            for m in set(rows) | {m for m in back.values() if m is not None}}
    runs.update({("ancf", k): (lambda k=k: ancf_run(*k)) for k in back})
    cpu = best_cpu(runs, repeats)

    def ours_row(label, m):
        c = cpu[("ours", m)]
        size = f"{m[1]} {SHAPES[m[0]]}"
        print(f"{label:<22} {size:>9} {'rtol ' + format(ours[m]['rtol'], 'g'):>12} {fmt_err(ours[m]['e'])} {c:>8.4f}")
        return c

    def ancf_row(label, key, c_ours):
        if key is None:
            print(f"{label:<22} {'none in the grid':>46}")
            return None
        c = cpu[("ancf", key)]
        print(f"{label:<22} {key[0]:>3} elem. {'step ' + format(key[1], 'g'):>12} {fmt_err(ancf[key]['e'])} "
              f"{c:>8.4f}  ANCF/ours {c / c_ours:.2f}")
        return c / c_ours

    print(f"\nErrors against the reference; CPU s: best of {repeats}, interleaved. "
          "Ours: stiffened beams, CVODE Adams, atol = rtol/100.")
    print(f"{'model':<22} {'size':>9} {'step/tol':>12} {'angle rad':>10} {'tip1 %':>8} {'tip2 %':>8} {'CPU s':>8}")
    ratios = {}
    for key in rows:
        c_ours = ours_row("postcapture", key)
        ratios[key] = ancf_row("  ANCF within ours", matches[key][0], c_ours)
        ancf_row("  ANCF within 2x ours", matches[key][1], c_ours)
    print("\nThe other way: the cheapest of ours (1 to 8 functions, either family) within each ANCF model's errors:")
    for key, m in back.items():
        c_ancf = cpu[("ancf", key)]
        print(f"{'ANCF':<22} {key[0]:>3} elem. {'step ' + format(key[1], 'g'):>12} {fmt_err(ancf[key]['e'])} {c_ancf:>8.4f}")
        if m is None:
            print(f"{'  postcapture':<22} {'none up to 8 functions':>46}")
        else:
            c_ours = ours_row("  postcapture", m)
            print(f"{'':<22} ANCF/ours {c_ancf / c_ours:.2f}")

    if change is not None:
        print(f"\nreference: refinement changes it by {change['theta']:.1e} rad, {change['tip1']:.3f} % and "
              f"{change['tip2']:.3f} %; our errors are at least this many times that change:")
        for m in rows:
            margin, key = min((ours[m]["e"][k] / change[k], k) for k in KEYS)
            print(f"  {m[1]} {SHAPES[m[0]]}: {margin:.1f}x ({key})")
    label = {m: f"{m[1]} {SHAPES[m[0]]}" for m in rows}
    met = [label[m] for m, r in ratios.items() if r is not None and r >= TARGET]
    shown = ", ".join(f"{label[m]} {r:.2f}" if r is not None else f"{label[m]} (no ANCF match)"
                      for m, r in ratios.items())
    print(f"CPU ANCF/ours at equal accuracy: {shown}; target >= {TARGET:g}x "
          + (f"met for {', '.join(met)}" if met else "not met"))


if __name__ == "__main__":
    main()
