"""Convergence study of the Exudyn ANCF reference solutions.

Runs ``spinup_beam`` (t in [0, 30] s) and ``two_link_arm`` (t in [0, 10] s)
from tests/python/exudyn_reference.py at their default element count n and
step h, then with 2n elements, with h/2, and with both, and prints for each
refined run the maximum difference from the default run, as a percentage of the
default run's peak |value| of each output, plus the CPU time of every run.
Finally it prints the default run's peak and sample values.

Usage:  python validation/exudyn_convergence.py
Needs the optional package exudyn (pip install exudyn).
"""

from __future__ import annotations

import functools
import inspect
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "tests", "python"))
import exudyn_reference as ref  # noqa: E402


def _defaults(func):
    params = inspect.signature(func).parameters
    return params["n_elements"].default, params["step"].default


def _run(func, t, n, h):
    cpu = time.process_time()
    out = func(t, n_elements=n, step=h)
    return out, time.process_time() - cpu


def study(title, func, t, columns, samples):
    """Print one convergence table.

    columns: list of (label, key, t_min); the difference of output `key` is
    taken over t >= t_min and scaled by the default run's peak |key| there.
    samples: times at which the default run's outputs are listed.
    """
    n, h = _defaults(func)
    print(f"\n{title}: default n_elements = {n}, step = {h:g} s, "
          f"t in [0, {t[-1]:g}] s, {t.size} output points")
    base, cpu = _run(func, t, n, h)
    header = f"{'elements':>8} {'step [s]':>10} " + " ".join(
        f"{label:>16}" for label, _, _ in columns) + f" {'CPU [s]':>8}"
    print("max |difference from default run| in % of the default run's peak:")
    print(header)
    print(f"{n:>8} {h:>10.4g} " + " ".join(f"{'(default)':>16}" for _ in columns)
          + f" {cpu:>8.2f}")
    for n_i, h_i in ((2 * n, h), (n, h / 2), (2 * n, h / 2)):
        out, cpu_i = _run(func, t, n_i, h_i)
        cells = []
        for _, key, t_min in columns:
            mask = t >= t_min
            peak = np.abs(base[key][mask]).max()
            diff = np.abs(out[key][mask] - base[key][mask]).max()
            cells.append(f"{100.0 * diff / peak:>15.3g}%")
        print(f"{n_i:>8} {h_i:>10.4g} " + " ".join(cells) + f" {cpu_i:>8.2f}")

    print("default run:")
    for label, key, t_min in columns:
        mask = t >= t_min
        print(f"  {label:<16} peak |value| = {np.abs(base[key][mask]).max():.6g}")
    keys = list(dict.fromkeys(key for _, key, _ in columns))
    for ts in samples:
        i = int(np.argmin(np.abs(t - ts)))
        vals = ", ".join(f"{k} = {base[k][i]:.6g}" for k in keys)
        print(f"  t = {t[i]:g} s: {vals}")


def main():
    t_spin = inspect.signature(ref.spinup_beam).parameters["t_spin"].default
    study("spinup_beam (tip in m)", ref.spinup_beam,
          np.linspace(0.0, 30.0, 3001),
          [("tip", "tip", 0.0), (f"tip, t>={t_spin:g}s", "tip", t_spin)],
          samples=(7.0, 15.0, 20.0, 30.0))
    for wrist in ("pinned", "clamped"):
        study(f"two_link_arm, {wrist} wrist (tip in m, theta in rad)", functools.partial(ref.two_link_arm, wrist=wrist),
              np.linspace(0.0, 10.0, 1001),
              [("tip1", "tip1", 0.0), ("tip2", "tip2", 0.0),
               ("theta1", "theta1", 0.0), ("theta2", "theta2", 0.0)],
              samples=(2.0, 5.0, 10.0))


if __name__ == "__main__":
    main()
