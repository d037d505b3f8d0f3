"""Control: the built-in feedback linearization (paper Eqs. 26-32) and user-written
controllers sampled at a fixed rate.

The built-in controller runs in C++ inside the integrator (continuous feedback,
no Python in the loop)::

    config = ControllerConfig(joints=[1, 2], frequency=[...], damping=[...])
    ctl = FeedbackLinearization(model, config)
    ds = simulate_closed_loop(model, q0, v0, t_out, ctl)   # an xarray.Dataset, as simulate returns
    tau = ctl.torques(ds.q.values, ds.v.values)          # applied torques along the trajectory

A controller written in Python is called by :func:`simulate_with_controller` once
per control period and its output is held in between (zero-order hold, as a
digital controller would). That is much slower than the built-in controller:
the integrator restarts at every tick and calls back into Python at every
right-hand side evaluation.

Both return the one result type of time histories, an ``xarray.Dataset``
(``postcapture.results``), with the controller and the integrator in its attrs.
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._core import ControllerConfig, FeedbackLinearization  # noqa: F401
from .simulation import check_joint_angles, history_dataset


def _integrator_attrs(options) -> dict:
    """The integrator options, as a result's ``integrator`` attribute records them."""
    return {"name": _core.integrator_name(options.integrator), "rtol": options.rtol, "atol": options.atol,
            "step_s": options.step}


def simulate_closed_loop(model, q0, v0, t_out, controller, *, options=None, progress=None):
    """Integrate from (q0, v0) under the built-in :class:`FeedbackLinearization`
    ``controller``, evaluated in C++ at every right-hand side (continuous
    feedback); returns the time histories at the output times ``t_out`` as an
    ``xarray.Dataset``, as ``simulate`` does (``q`` and ``v`` among its
    variables). ``options`` is an ``IntegratorOptions`` (default CVODE Adams);
    ``progress(fraction)`` is called after each output. The torques it applied
    are ``controller.torques(ds.q.values, ds.v.values)``."""
    options = _core.IntegratorOptions() if options is None else options
    check_joint_angles(model, np.asarray(q0, dtype=float))
    t, q, v = _core.simulate_closed_loop(model, q0, v0, t_out, options, controller, progress)
    applied = np.array([controller(tk, qk, vk) for tk, qk, vk in zip(t, q, v)], dtype=float)
    return history_dataset(model, t, q, v, {"controller": "feedback linearization (continuous)",
                                            "integrator": _integrator_attrs(options)}, applied)


def simulate_with_controller(model, q0, v0, t_out, controller, rate_hz: float, *, options=None, progress=None):
    """Integrate ``M v_dot = c + f`` with ``f = controller(t_k, q(t_k), v(t_k))``
    evaluated at the ticks ``t_k = t_out[0] + k / rate_hz`` and held constant until
    the next tick.

    ``controller(t, q, v)`` returns the generalized force (size nv; joint torques
    at their joint rates, base torque in body axes at v[3:6]); the built-in
    :class:`FeedbackLinearization` qualifies too. ``options`` is an
    ``IntegratorOptions`` (default CVODE Adams); ``progress(fraction)`` is called
    after each tick. Slower than the built-in controller (see the module notes).

    Returns the time histories at the output times ``t_out`` as an
    ``xarray.Dataset``, as ``simulate`` does, and beside them the control ticks
    as the coordinate ``tick`` (s) and the force held from each one as the
    variable ``force`` (tick, v_index): row k applies on [tick[k], tick[k] + 1 /
    rate_hz).
    """
    model.finalize()
    t_out = np.asarray(t_out, dtype=float)
    if t_out.ndim != 1 or t_out.size < 1 or not np.all(np.isfinite(t_out)):
        raise ValueError("t_out must be a non-empty 1-D array of finite times")
    if np.any(np.diff(t_out) <= 0):
        raise ValueError("t_out must be strictly increasing")
    if not (np.isfinite(rate_hz) and rate_hz > 0):
        raise ValueError(f"rate_hz = {rate_hz!r} must be a positive number (control ticks per second)")
    options = _core.IntegratorOptions() if options is None else options
    q = np.array(q0, dtype=float)
    check_joint_angles(model, q)
    v = np.array(v0, dtype=float)
    nv = model.nv
    sampled = {"control_rate_hz": float(rate_hz), "integrator": _integrator_attrs(options)}

    t0, t_end = t_out[0], t_out[-1]
    period = 1.0 / rate_hz
    tol = 1e-9 * period  # an output this close to a tick is taken at the tick
    n_ticks = int(np.ceil((t_end - t0) / period - 1e-9)) if t_end > t0 else 0
    ticks = t0 + period * np.arange(n_ticks)
    bounds = np.append(ticks, t_end)
    forces = np.zeros((n_ticks, nv))
    q_out = np.empty((t_out.size, model.nq))
    v_out = np.empty((t_out.size, nv))
    if n_ticks == 0:
        # Nothing to integrate: the state at the single output time (quaternion normalized).
        _, qs, vs, _, _ = _core.simulate(model, q, v, t_out, options)
        return _with_ticks(history_dataset(model, t_out, qs, vs, sampled), ticks, forces)

    held = np.empty((t_out.size, nv))  # the force applied at each output time
    for k in range(n_ticks):
        a, b = bounds[k], bounds[k + 1]
        f = np.asarray(controller(a, q.copy(), v.copy()), dtype=float)
        if f.shape != (nv,):
            raise ValueError(f"controller returned shape {f.shape} at t = {a}, expected ({nv},)")
        if not np.all(np.isfinite(f)):
            raise ValueError(f"controller returned a non-finite force at t = {a}")
        forces[k] = f
        last = k == n_ticks - 1
        mine = np.nonzero((t_out >= a - tol) & ((t_out < b - tol) | last))[0]
        inner = [i for i in mine if a + tol < t_out[i] < b - tol]
        seg = np.concatenate(([a], t_out[inner], [b]))
        _, qs, vs, _, _ = _core.simulate(model, q, v, seg, options, lambda t, q_, v_, f=f: f)
        for i in mine:
            row = 0 if t_out[i] <= a + tol else (len(seg) - 1 if t_out[i] >= b - tol else 1 + inner.index(i))
            q_out[i], v_out[i], held[i] = qs[row], vs[row], f
        q, v = qs[-1].copy(), vs[-1].copy()
        if progress is not None:
            progress((b - t0) / (t_end - t0))
    return _with_ticks(history_dataset(model, t_out, q_out, v_out, sampled, held), ticks, forces)


def _with_ticks(ds, ticks, forces):
    """``ds`` with the control ticks (coordinate ``tick``) and the force held from each (``force``)."""
    ds = ds.assign_coords(tick=("tick", ticks, {"units": "s", "long_name": "control tick"}))
    # Laid out as v, so it shares v's index: forces at translations, torques at rotations.
    ds["force"] = (("tick", "v_index"), forces,
                   {"units": "N, N m, N m, N (see postcapture's v layout)",
                    "long_name": "generalized force held from each control tick to the next (zero-order hold)"})
    return ds
