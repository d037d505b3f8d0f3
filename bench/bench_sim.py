"""CPU time of whole postcapture-sim runs of scenario 1 (impact, capture, 100 s
after it), written as CSV and as .npy, at the file's 10 Hz and at 1 kHz output,
and of the three scenarios under the feedback-linearization controller
(--control on, .npy at the files' rates); with --reference, the same runs of
another build of postcapture-sim (e.g. an earlier commit's) beside them. Runs
interleaved, best of seven.

Usage: python bench/bench_sim.py [--sim EXE] [--reference EXE]   (after `make build`)
"""

import argparse
import os
import pathlib
import subprocess
import tempfile

root = pathlib.Path(__file__).resolve().parent.parent
parser = argparse.ArgumentParser()
parser.add_argument("--sim", default=str(root / "build" / "py" / "postcapture-sim"))
parser.add_argument("--reference", help="another postcapture-sim to time beside it")
parser.add_argument("--repeat", type=int, default=7)
args = parser.parse_args()
scenarios = root / "python" / "postcapture" / "scenarios"
scenario = scenarios / "scenario1.toml"
controlled = ("scenario1", "scenario2", "scenario3")


def cpu_seconds(command):
    """User + system CPU time of a child process (from its rusage: microseconds, not clock ticks).
    Its warnings (scenario 3's deflections beyond the small-deflection model) are not shown."""
    child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(child.pid, 0)
    child.returncode = os.waitstatus_to_exitcode(status)
    if child.returncode:
        raise subprocess.CalledProcessError(child.returncode, command)
    return usage.ru_utime + usage.ru_stime


with tempfile.TemporaryDirectory() as tmp:
    cases = []  # (label, command)
    for rate in ("10", "1000"):
        builds = [("", args.sim)] + ([("reference ", args.reference)] if args.reference else [])
        for label, exe in builds:
            for ext in ("csv", "npy") if not label else ("csv",):
                out = pathlib.Path(tmp) / f"run.{ext}"
                cases.append((f"{label}{ext}, {rate} Hz", [exe, str(scenario), "--output-rate", rate, "--out", str(out)]))
    for name in controlled:
        for label, exe in builds:
            out = pathlib.Path(tmp) / "controlled.npy"
            cases.append((f"{label}{name} controlled", [exe, str(scenarios / f"{name}.toml"), "--control", "on",
                                                        "--out", str(out)]))
    best = {label: float("inf") for label, _ in cases}
    for _ in range(args.repeat):
        for label, command in cases:
            best[label] = min(best[label], cpu_seconds(command))

print(f"postcapture-sim {scenario.name}, 100 s after the capture (CPU s, best of {args.repeat})")
for rate in ("10", "1000"):
    csv, npy = best[f"csv, {rate} Hz"], best[f"npy, {rate} Hz"]
    print(f"{rate:>5} Hz  csv {csv:8.3f}   npy {npy:8.3f}   csv / npy {csv / npy:5.2f}", end="")
    if args.reference:
        ref = best[f"reference csv, {rate} Hz"]
        print(f"   reference csv {ref:8.3f}   reference / csv {ref / csv:5.2f}", end="")
    print()
print(f"postcapture-sim --control on, .npy at the files' rates (CPU s, best of {args.repeat})")
for name in controlled:
    this = best[f"{name} controlled"]
    print(f"{name:>10}  {this:8.3f}", end="")
    if args.reference:
        ref = best[f"reference {name} controlled"]
        print(f"   reference {ref:8.3f}   reference / this {ref / this:5.2f}", end="")
    print()
