"""Simulation with time histories of the engineering outputs as numpy arrays."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field

import numpy as np

from . import _core, results
from .provenance import provenance

_METHODS = {"adams": _core.Method.ADAMS, "bdf": _core.Method.BDF, "rk4": _core.Method.RK4}


@dataclass
class SimulationResult:
    """Time histories, one row per output time.

    ``attitude`` is the base (pitch, roll, yaw) relative to the orbital frame in rad;
    ``tip_deflection`` and ``root_moment`` map each flexible body's name to an
    (N, 3) array: (y, z, twist) in m / rad and (bending toward y, toward z, torsion)
    in N m. Energies are in J; ``jacobi`` is conserved without damping and forces.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    kinetic: np.ndarray
    elastic: np.ndarray
    gravitational: np.ndarray
    jacobi: np.ndarray
    linear_momentum: np.ndarray
    angular_momentum: np.ndarray
    attitude: np.ndarray
    tip_deflection: dict = field(default_factory=dict)
    root_moment: dict = field(default_factory=dict)

    @property
    def dataset(self):
        """The histories as an ``xarray.Dataset`` (``postcapture.results``), named
        and in units as the CSV columns of a scenario run, with q and v as
        (t, index) variables."""
        columns = {"t": self.t, **dict(zip(("pitch", "roll", "yaw"), self.attitude.T))}
        units = {"t": "s", "pitch": "rad", "roll": "rad", "yaw": "rad"}
        for name, d in self.tip_deflection.items():
            for kind, unit, values in zip(("tip_y_", "tip_z_", "tip_twist_"), ("m", "m", "rad"), d.T):
                columns[kind + name], units[kind + name] = values, unit
        for name, d in self.root_moment.items():
            for kind, values in zip(("moment_y_", "moment_z_", "torsion_"), d.T):
                columns[kind + name], units[kind + name] = values, "N m"
        for name in ("kinetic", "elastic", "gravitational", "jacobi"):
            columns[name], units[name] = getattr(self, name), "J"
        for k, axis in enumerate("xyz"):
            columns[f"p_{axis}"], units[f"p_{axis}"] = self.linear_momentum[:, k], "kg m/s"
            columns[f"h_{axis}"], units[f"h_{axis}"] = self.angular_momentum[:, k], "kg m^2/s"
        matrices = {"q": (self.q, "m, quaternion, rad, m (see postcapture's q layout)"),
                    "v": (self.v, "m/s, rad/s, rad/s, m/s (see postcapture's v layout)")}
        return results.dataset(columns, units, provenance(), matrices)

    @classmethod
    def from_trajectory(cls, model, t, q, v) -> "SimulationResult":
        """The histories of a trajectory (t, q, v) of model, derived by the C++ core."""
        h = _core.derive_history(model, t, q, v)
        names = [model.bodies[i].name for i in h["flexible_bodies"]]
        return cls(
            t=t, q=q, v=v, kinetic=h["kinetic"], elastic=h["elastic"], gravitational=h["gravitational"],
            jacobi=h["jacobi"], linear_momentum=h["linear_momentum"], angular_momentum=h["angular_momentum"],
            attitude=h["attitude"], tip_deflection=dict(zip(names, h["tip_deflection"])),
            root_moment=dict(zip(names, h["root_moment"])),
        )


def _progress_bar(fraction: float) -> None:
    width = 40
    done = int(round(width * fraction))
    sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {100 * fraction:5.1f} %")
    if fraction >= 1.0:
        sys.stderr.write("\n")
    sys.stderr.flush()


def simulate(model, q0, v0, t_end: float | None = None, *, t=None, dt_out: float = 0.1,
             method: str = "adams", rtol: float = 1e-8, atol: float = 1e-10, step: float = 1e-3,
             max_step: float = 0.0, force=None, progress: bool = False) -> SimulationResult:
    """Integrate ``M v_dot = c + f`` from (q0, v0).

    Give either ``t_end`` (outputs every ``dt_out`` from 0) or an increasing array
    ``t`` of output times. ``method`` is "adams" or "bdf" (CVODE, tolerances
    ``rtol``/``atol``) or "rk4" (fixed ``step``). ``force(t, q, v) -> f`` adds
    generalized forces (slower: Python is called at every right-hand side).
    ``progress=True`` shows a progress bar on stderr.
    """
    if method not in _METHODS:
        raise ValueError(f"method = {method!r} is not one of {sorted(_METHODS)}")
    if t is None:
        if t_end is None or not np.isfinite(t_end) or t_end <= 0:
            raise ValueError(f"t_end = {t_end!r} must be a positive number (or pass t=...)")
        if not (dt_out > 0):
            raise ValueError(f"dt_out = {dt_out!r} must be positive")
        n = int(round(t_end / dt_out))
        t = np.linspace(0.0, n * dt_out, n + 1)
    t = np.asarray(t, dtype=float)
    options = _core.IntegratorOptions(method=_METHODS[method], rtol=rtol, atol=atol, max_step=max_step, step=step)
    q0 = np.asarray(q0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    tt, q, v = _core.simulate(model, q0, v0, t, options, force, _progress_bar if progress else None)
    return SimulationResult.from_trajectory(model, tt, q, v)
