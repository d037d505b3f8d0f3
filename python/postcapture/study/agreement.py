"""Comparing numbers: spreads over many cases, agreement within a factor, and
relative changes between two beam models."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Spread:
    """Smallest, largest and median of the finite values of a set, and how many
    there were (``count`` 0: no finite value, the others None)."""

    low: float | None
    high: float | None
    median: float | None
    count: int


def spread(values) -> Spread:
    """The spread of the finite values among ``values``."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return Spread(None, None, None, 0)
    return Spread(np.min(x), np.max(x), np.median(x), int(x.size))


def within_factor(values, target: float, factor: float):
    """Boolean mask: which ``values`` lie within a factor ``factor`` of ``target``
    (target / factor <= value <= target * factor; NaN never)."""
    x = np.asarray(values, dtype=float)
    return np.isfinite(x) & (x >= target / factor) & (x <= target * factor)


def relative_change(before, after) -> float | None:
    """(after - before) / |before|, or None when either is missing or before is 0."""
    if before is None or after is None or before == 0:
        return None
    return (after - before) / abs(before)
