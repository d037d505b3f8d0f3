"""Pure functions of sampled time histories (numpy arrays over output times ``t``).

They know nothing of runs or models: ``measures`` extracts the histories from a
run and calls them, and the tests call them on histories with known answers.
"""

from __future__ import annotations

import numpy as np

from ..pipeline import zero_crossings

SETTLE_FRACTION = 0.02  # settling: error within 2 % of its peak


def settling_time(t, error, fraction: float = SETTLE_FRACTION) -> float:
    """Last time |error| exceeds ``fraction`` of its peak (0 if never)."""
    e = np.abs(np.asarray(error))
    above = np.nonzero(e > fraction * e.max())[0]
    return float(t[above[-1]]) if above.size else 0.0


def window(t, t0: float, t1: float):
    """Boolean mask of the times in [t0, t1]."""
    t = np.asarray(t)
    return (t >= t0) & (t <= t1)


def mean_period(t, x) -> float | None:
    """Mean oscillation period of ``x``: twice the mean spacing of its zero
    crossings, or None with fewer than three crossings."""
    crossings = zero_crossings(np.asarray(t), np.asarray(x))
    return 2.0 * float(np.mean(np.diff(crossings))) if crossings.size >= 3 else None


def energy_budget(jacobi, gravitational) -> float:
    """Upper bound of the elastic energy along an uncontrolled run: U = J - T - G
    <= J(0) - G(t), since damping only removes energy and T >= 0."""
    return float(np.max(np.asarray(jacobi)[0] - np.asarray(gravitational)))


def energy_check(jacobi) -> dict:
    """The Jacobi integral's first and last values, its largest drift relative to
    its first value, and what it loses over the first and over the last tenth of
    the samples (at least two samples)."""
    j = np.asarray(jacobi)
    n = max(2, j.size // 10)
    return {"first": j[0], "last": j[-1], "drift": np.abs(j - j[0]).max() / abs(j[0]),
            "lost_first": j[0] - j[n], "lost_last": j[-n - 1] - j[-1]}
