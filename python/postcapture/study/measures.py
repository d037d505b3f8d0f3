"""Quantities of one run (a ``pipeline.Run``) that the report discusses: its time
histories, the straight-arm passages, rates just after capture, the tension in
the arm, and names of the model's velocity coordinates."""

from __future__ import annotations

import math

import numpy as np

from .. import _core, pipeline
from ..campaign.metrics import PASSAGE_MARGIN, calm_span_moment
from . import signals

PERIOD_WINDOW = 20.0  # s, where the impact-excited vibration is measured
ARM_JOINTS = ("link1", "link2", "end_effector")  # the motor-driven joints, shoulder to wrist


def history(run_, name: str) -> np.ndarray:
    """One time history of a run as a numpy array: a variable of its Dataset
    (``Run.dataset``), or its output times for ``"time"``."""
    return run_.dataset[name].values


def body(model, name: str):
    """The body called ``name`` (or ``payload.<name>``) of a model."""
    for b in model.bodies:
        if b.name in (name, f"payload.{name}"):
            return b
    raise KeyError(name)


def straight_passages(run_) -> list[float]:
    """Times (s) of the elbow's passages through the straight (singular) arm."""
    s = pipeline.singular_crossings(run_)
    return [t for t, k in zip(s["times_s"], s["kinds"]) if k == "straight"]


def first_straight(run_) -> float | None:
    """Time of the first passage through the straight (singular) arm, or None."""
    times = straight_passages(run_)
    return times[0] if times else None


def peak_span_moment(run_) -> float:
    """Largest bending moment (N m) along any beam over the run, by force summation."""
    return max(pipeline.summary(run_)["peak_span_moment_Nm"].values())


def peak_modal_root_moment(run_) -> float:
    """Largest modal root moment EI w''(0) (N m) of any beam over the run."""
    return max(pipeline.summary(run_)["peak_modal_root_moment_Nm"].values())


def peak_torque(summary: dict, joints=ARM_JOINTS) -> float:
    """Largest control torque (N m) of ``joints`` in a run's summary."""
    return max(summary["peak_torque_Nm"][j] for j in joints)


def peak_moment_away_from_singular(run_, margin: float | None = None) -> float | None:
    """Peak span bending moment of the continuous solution over the output
    intervals lying wholly more than ``margin`` s from any passage of the elbow
    through 0 or 180 deg (None if there is none)."""
    value = calm_span_moment(run_.result, PASSAGE_MARGIN if margin is None else margin)
    return None if math.isnan(value) else value


def tip_period(run_, window_s: float = PERIOD_WINDOW) -> float | None:
    """Mean oscillation period of link 1's tip deflection in the first
    ``window_s`` seconds, or None."""
    t = history(run_, "time")
    mask = t <= window_s
    return signals.mean_period(t[mask], history(run_, "tip_z_link1")[mask])


def bending_period(run_) -> float | None:
    """Mean period of link 1's tip deflection about its mean over the whole run, or None."""
    tip = history(run_, "tip_z_link1")
    return signals.mean_period(history(run_, "time"), tip - np.mean(tip))


def initial_joint_rate(run_) -> float:
    """Norm of the joint rates just after capture, deg/s."""
    return float(np.degrees(np.linalg.norm([history(run_, f"rate_{j}")[0] for j in pipeline.joint_names(run_)])))


def joint_errors(run_, joints=ARM_JOINTS) -> list[np.ndarray]:
    """Each joint's angle minus its value at capture (rad), over the run."""
    return [history(run_, f"theta_{j}") - history(run_, f"theta_{j}")[0] for j in joints]


def arm_tension(run_) -> dict:
    """Order-of-magnitude tension in link 2 just after capture: the centripetal pull
    m omega^2 r of everything beyond the elbow (mass m, centre of mass at r from the
    elbow) turning at the elbow rate omega; with link 2's length and EI."""
    model, q, v = run_.model, np.asarray(run_.result.q)[0], np.asarray(run_.result.v)[0]
    states = _core.forward_kinematics(model, q, v)
    elbow = model.body_index("link2")
    beyond = [i for i, b in enumerate(model.bodies) if i > elbow and not b.flexible]
    masses = np.array([model.bodies[i].rigid.mass for i in beyond])
    centres = np.array([np.asarray(states[i]["position"]) + np.asarray(states[i]["rotation"]) @ np.asarray(
        model.bodies[i].rigid.com) for i in beyond])
    r = float(np.linalg.norm(masses @ centres / masses.sum() - np.asarray(states[elbow]["position"])))
    omega = abs(float(v[model.bodies[elbow].idx_v]))
    b = model.bodies[elbow].beam
    return {"mass": float(masses.sum()), "r": r, "omega": omega, "tension": float(masses.sum()) * omega ** 2 * r,
            "ei": b.ei_z, "length": b.length}


def modal_indices(model) -> list[int]:
    """Velocity indices of all modal coordinates of a model."""
    return [b.idx_modes_v + k for b in model.bodies if b.n_modes for k in range(b.n_modes)]


def velocity_names(model) -> list[str]:
    """A name for each velocity coordinate: base v_x.. w_z, joint rates, modal rates."""
    names = [""] * model.nv
    for b in model.bodies:
        if b.joint == _core.JointType.FREE:
            for k, n in enumerate(["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]):
                names[b.idx_v + k] = f"{b.name} {n}"
        elif b.joint == _core.JointType.REVOLUTE:
            names[b.idx_v] = f"{b.name} joint rate"
        for k in range(b.n_modes):
            names[b.idx_modes_v + k] = f"{b.name} mode {k + 1} rate"
    return names
