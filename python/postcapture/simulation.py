"""Simulation of a model from an initial state: its time histories as an ``xarray.Dataset``."""

from __future__ import annotations

import sys
import warnings

import numpy as np

from . import _core, results
from .provenance import provenance



# The q and v variables of a simulation's Dataset: (unit, long name).
Q_ATTRS = ("m, quaternion, rad, m (see postcapture's q layout)",
           "generalized coordinates: base position, base quaternion (x, y, z, w), joint angles, modal amplitudes")
V_ATTRS = ("m/s, rad/s, rad/s, m/s (see postcapture's v layout)",
           "generalized velocities: base velocity (orbital axes), base angular velocity (body axes), joint rates, "
           "modal rates")


def history_dataset(model, t, q, v, attrs: dict | None = None, f=None):
    """The ``xarray.Dataset`` (``postcapture.results``) of a trajectory (t, q, v)
    of ``model``: the histories the C++ core derives from it (base attitude, tip
    deflections, modal root moments, section loads by force summation, energies,
    momenta; names, units and long names from the core's table of output
    columns), q and v, the provenance and ``attrs`` in its attributes. ``f``
    (one row of nv generalized forces per output time) is what was applied at
    the outputs: the section loads' accelerations need it (None: nothing)."""
    fields, table = _core.history_table(model, t, q, v, None if f is None else np.asarray(f, dtype=float))
    return results.from_table(fields, table, {**provenance(), **(attrs or {})},
                              {"q": (q, *Q_ATTRS), "v": (v, *V_ATTRS)})


def check_joint_angles(model, q0) -> None:
    """ValueError for a joint angle of ``q0`` beyond ``_core.MAX_JOINT_TURNS``
    (ten turns), the bound a scenario file's angles meet: more is a mistyped
    value, degrees for radians most likely."""
    limit = _core.MAX_JOINT_TURNS * 2.0 * np.pi
    for body in model.bodies:
        if body.joint == _core.JointType.REVOLUTE and body.idx_q < q0.size and not abs(q0[body.idx_q]) <= limit:
            raise ValueError(f"q0[{body.idx_q}] = {q0[body.idx_q]:g} rad, the angle of joint {body.name!r}: expected "
                             f"at most {_core.MAX_JOINT_TURNS:g} turns ({limit:.4g} rad); degrees for radians?")


def _progress_bar(fraction: float) -> None:
    width = 40
    done = int(round(width * fraction))
    sys.stderr.write(f"\r[{'#' * done}{'.' * (width - done)}] {100 * fraction:5.1f} %")
    if fraction >= 1.0:
        sys.stderr.write("\n")
    sys.stderr.flush()


def simulate(model, q0, v0, t_end: float | None = None, *, t_out=None, output_rate: float = 10.0,
             integrator: str = "cvode-adams", rtol: float = 1e-8, atol: float = 1e-10, step: float = 1e-3,
             max_step: float = 0.0, force=None, progress: bool = False, newton_jacobian: str = "elastic"):
    """Integrate ``M v_dot = c + f`` from (q0, v0); returns the time histories as
    an ``xarray.Dataset`` (``postcapture.results``): dimension ``time`` (s), one
    variable per history named as a run's CSV columns (``pitch``, ``roll``,
    ``yaw``, ``tip_y_<beam>``, ``tip_z_<beam>``, ``tip_twist_<beam>``,
    ``moment_y_<beam>``, ``moment_z_<beam>``, ``torsion_<beam>``, ``kinetic``,
    ``elastic``, ``gravitational``, ``jacobi``, ``p_x`` ... ``h_z``) with
    ``units`` and ``long_name`` attributes, ``q`` and ``v`` as (time, index)
    variables, and in its attributes the provenance, the integrator and (JSON
    ``solver``) what the integration took: ``steps``, ``rhs`` (forward dynamics),
    ``jacobians``, ``newton_iterations``, ``convergence_failures``,
    ``error_test_failures`` and the rest of ``_core.SolverStats``. CVODE's
    outputs come from its dense output, so that its counts, and the states, do
    not depend on the output times within the same span (RK4 shortens its last
    step before each output time).

    Give either ``t_end`` (``output_rate`` outputs per second, Hz, from 0) or an
    increasing array ``t_out`` of output times (s). ``integrator`` is one of
    ``_core.integrator_names()``, as in a scenario's ``simulation.integrator``:
    "cvode-adams" or "cvode-bdf" (CVODE, tolerances ``rtol``/``atol``) or "rk4"
    (fixed ``step``). ``force(t, q, v) -> f`` adds
    generalized forces (slower: Python is called at every right-hand side).
    ``newton_jacobian`` is the Jacobian of CVODE's Newton iterations: "elastic" (the
    default: the beams' stiffness and damping and the derivatives of ``force``,
    through the mass matrix), "difference-quotient" (CVODE's own, of the whole
    right-hand side) or "structured".
    ``progress=True`` shows a progress bar on stderr.

    Where the motion leaves the model's validity envelope (a tip deflecting by
    more than a tenth of its beam, a joint faster than 1 rad/s, the Jacobi
    integral rising without inputs), as found over every integrator step, each
    is a ``RuntimeWarning`` and a line of ``attrs["warnings"]``, as a run's. A
    joint angle in ``q0`` beyond ten turns is refused (ValueError), as a
    scenario file refuses it.
    """
    if integrator not in _core.integrator_names():
        raise ValueError(f"integrator = {integrator!r} is not one of {_core.integrator_names()}")
    if newton_jacobian not in _core.newton_jacobian_names():
        raise ValueError(f"newton_jacobian = {newton_jacobian!r} is not one of {_core.newton_jacobian_names()}")
    if t_out is None:
        if t_end is None or not np.isfinite(t_end) or t_end <= 0:
            raise ValueError(f"t_end = {t_end!r} must be a positive number (or pass t_out=...)")
        if not (np.isfinite(output_rate) and output_rate > 0):
            raise ValueError(f"output_rate = {output_rate!r} must be a positive number of outputs per second (Hz)")
        n = int(round(t_end * output_rate))
        t_out = np.arange(n + 1) / output_rate
    t_out = np.asarray(t_out, dtype=float)
    options = _core.IntegratorOptions(integrator=_core.parse_integrator(integrator), rtol=rtol, atol=atol,
                                      max_step=max_step, step=step,
                                      newton_jacobian=_core.parse_newton_jacobian(newton_jacobian))
    q0 = np.asarray(q0, dtype=float)
    v0 = np.asarray(v0, dtype=float)
    check_joint_angles(model, q0)
    tt, q, v, stats, envelope = _core.simulate(model, q0, v0, t_out, options, force, _progress_bar if progress else None)
    for w in envelope:
        warnings.warn(w, RuntimeWarning, stacklevel=2)
    used = {"name": integrator, "rtol": rtol, "atol": atol, "step_s": step, "max_step_s": max_step,
            "newton_jacobian": newton_jacobian, "applied_force": force is not None}
    applied = None if force is None else np.array([force(tk, qk, vk) for tk, qk, vk in zip(tt, q, v)], dtype=float)
    return history_dataset(model, tt, q, v, {"integrator": used, "solver": results.solver_counts(stats),
                                             "warnings": list(envelope)}, applied)
