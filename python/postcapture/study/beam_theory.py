"""Closed-form results of Euler-Bernoulli beam theory the report checks the runs
against, computed here independently of the core.

All beams are uniform cantilevers of length ``length`` (m) and bending stiffness
``ei`` (N m^2).
"""

from __future__ import annotations

import math

import numpy as np

# beta L of the first clamped-free bending mode: the smallest root of
# cos(x) cosh(x) = -1.
FIRST_CLAMPED_FREE_ROOT = 1.8751040687119611


def clamped_free_mode(length: float, points: int = 96) -> tuple[float, float]:
    """First clamped-free bending mode scaled to a unit tip value: returns
    (phi''(0), integral over the beam of phi''^2)."""
    beta = FIRST_CLAMPED_FREE_ROOT / length
    bl = beta * length
    sigma = (math.cosh(bl) + math.cos(bl)) / (math.sinh(bl) + math.sin(bl))

    def shape(x):
        return np.cosh(beta * x) - np.cos(beta * x) - sigma * (np.sinh(beta * x) - np.sin(beta * x))

    def curvature(x):
        return beta ** 2 * (np.cosh(beta * x) + np.cos(beta * x) - sigma * (np.sinh(beta * x) + np.sin(beta * x)))

    tip = shape(length)
    nodes, weights = np.polynomial.legendre.leggauss(points)
    x = 0.5 * length * (nodes + 1.0)
    integral = 0.5 * length * np.sum(weights * (curvature(x) / tip) ** 2)
    return float(curvature(0.0) / tip), float(integral)


def elastic_energy_of_moment(moment: float, length: float, ei: float) -> float:
    """Elastic energy (J) a one-mode beam stores when its root moment is ``moment``:
    U = M^2 int(phi''^2) / (2 EI phi''(0)^2)."""
    c0, integral = clamped_free_mode(length)
    return moment ** 2 * integral / (2.0 * ei * c0 ** 2)


def moment_bound(energy: float, length: float, ei: float) -> float:
    """Largest root moment (N m) a one-mode beam can reach with elastic energy
    ``energy``: the inverse of ``elastic_energy_of_moment``."""
    return math.sqrt(max(energy, 0.0) / elastic_energy_of_moment(1.0, length, ei))


def beam_column_ratio(kl: float) -> float:
    """Tip deflection of a cantilever under tip tension P and a transverse tip load,
    over the same without tension: 3 (kL - tanh kL) / (kL)^3, kL = L sqrt(P / EI)."""
    # Below 1e-6 the formula loses every digit to cancellation; its limit is 1.
    return 3.0 * (kl - math.tanh(kl)) / kl ** 3 if kl > 1e-6 else 1.0


def tension_parameter(tension: float, length: float, ei: float) -> float:
    """kL = L sqrt(P / EI) of a beam under axial tension ``tension`` (N)."""
    return length * math.sqrt(tension / ei)


def euler_load_clamped_free(length: float, ei: float) -> float:
    """Buckling load (N) of a clamped-free column: pi^2 EI / (4 L^2)."""
    return math.pi ** 2 * ei / (4.0 * length ** 2)
