"""The closed loop the paper's controller (its Eq. 32) makes of each controlled
coordinate: e'' + 2 zeta omega e' + omega^2 e = 0, a second-order system with
natural frequency ``omega`` (rad/s) and damping ratio ``zeta`` (> 0)."""

from __future__ import annotations

import math

from .signals import SETTLE_FRACTION


def step_error(t: float, omega: float, zeta: float) -> float:
    """Error at time ``t`` of the step response: the loop starts at rest one unit
    away from its target."""
    x = omega * t
    if zeta < 1.0:
        wd = math.sqrt(1.0 - zeta ** 2)
        return math.exp(-zeta * x) * (math.cos(wd * x) + zeta / wd * math.sin(wd * x))
    if zeta == 1.0:
        return (1.0 + x) * math.exp(-x)
    r = math.sqrt(zeta ** 2 - 1.0)
    slow, fast = -zeta + r, -zeta - r  # the two real poles, over omega
    return (fast * math.exp(slow * x) - slow * math.exp(fast * x)) / (fast - slow)


def step_settling_time(omega: float, zeta: float, fraction: float = SETTLE_FRACTION, samples: int = 20000) -> float:
    """Last time (s) the step response's |error| exceeds ``fraction`` (5.83/omega
    for a critically damped loop at 2 %)."""
    # The error decays as exp(-decay t) times a factor below 1/fraction, so it
    # stays under the fraction after -2 ln(fraction)/decay.
    decay = omega * (zeta - math.sqrt(zeta ** 2 - 1.0) if zeta > 1.0 else zeta)
    dt = -2.0 * math.log(fraction) / decay / samples
    above = [k for k in range(samples + 1) if abs(step_error(k * dt, omega, zeta)) > fraction]
    if not above:
        return 0.0
    # |error| falls through the fraction between the last sample above it and the next: bisect there.
    lo, hi = above[-1] * dt, (above[-1] + 1) * dt
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if abs(step_error(mid, omega, zeta)) > fraction else (lo, mid)
    return 0.5 * (lo + hi)
