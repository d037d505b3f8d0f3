"""Capture impact: the paper's pre-impact conditions, over the core's impact solver.

The solver itself is ``solve_impact`` (one KKT solve; weld or point contact,
rigid or flexible impact, optional restitution) and ``capture`` builds the
combined system. The functions below set up the states the paper describes: a
payload spinning at a given rate, and an end effector that moves either with
the payload's grapple point ("soft" impact, no impulse) or at a given speed and
angle to the grapple point's tangential velocity ("hard" impact: 0.1 m/s at
112.7 deg to 0.052 m/s in scenario 1).

Angles are in radians, right-handed about ``axis`` (the orbit normal, orbital
y, for the paper's planar scenarios).
"""

import math

import numpy as np

from ._core import (  # noqa: F401
    CapturedSystem,
    ContactModel,
    ImpactBody,
    ImpactOptions,
    ImpactResult,
    JointType,
    body_states,
    capture,
    frame_jacobian,
    frame_state,
    solve_impact,
    solve_impact_paper_eq16,
    solve_impact_paper_eq21,
)

ORBIT_NORMAL = (0.0, 1.0, 0.0)
HARD_IMPACT_SPEED = 0.1  # m/s, the paper's hard impact
HARD_IMPACT_ANGLE = math.radians(112.7)


def rpm(rate):
    """Convert a rate in revolutions per minute to rad/s."""
    return rate * 2.0 * math.pi / 60.0


def _unit(vector, name):
    a = np.asarray(vector, dtype=float)
    n = np.linalg.norm(a)
    if a.shape != (3,) or not np.isfinite(n) or n == 0.0:
        raise ValueError(f"{name} = {vector!r} must be a finite nonzero 3-vector")
    return a / n


def spin_velocity(model, q, rate, axis=ORBIT_NORMAL):
    """Generalized velocity of a payload spinning rigidly at ``rate`` (rad/s) about
    ``axis`` (orbital axes) through its root body's centre of mass, which stays at
    rest; all joint and modal rates are zero."""
    if model.bodies[0].joint != JointType.FREE:
        raise ValueError("spin_velocity: the payload root must have a free joint")
    omega = rate * _unit(axis, "axis")
    v = np.zeros(model.nv)
    rotation = np.asarray(body_states(model, q, v)[0]["rotation"])
    com = rotation @ np.asarray(model.bodies[0].rigid.com)
    v[0:3] = -np.cross(omega, com)
    v[3:6] = rotation.T @ omega
    return v


def grapple_velocity(model, q, v, contact):
    """Linear velocity (orbital axes) of the origin of frame ``contact``."""
    return np.asarray(frame_state(model, q, v, contact)["velocity"])


def grapple_angular_velocity(model, q, v, contact):
    """Angular velocity (orbital axes) of frame ``contact``."""
    return np.asarray(frame_state(model, q, v, contact)["omega"])


def end_effector_velocity(tangential, speed, angle, axis=ORBIT_NORMAL):
    """A velocity of magnitude ``speed`` at ``angle`` from the direction of
    ``tangential`` (the grapple point's velocity), turned about ``axis``."""
    t = _unit(tangential, "tangential velocity")
    n = _unit(axis, "axis")
    return speed * (math.cos(angle) * t + math.sin(angle) * np.cross(n, t))


def drive_end_effector(model, q, contact, velocity, coordinates=None, angular_velocity=None):
    """Generalized velocity that moves frame ``contact`` at linear ``velocity`` and,
    if given, turns it at ``angular_velocity`` (orbital axes), using only the
    velocity ``coordinates`` given (default: every revolute joint rate; the base
    and the elastic coordinates at rest), by the minimum-norm least-squares solve.
    Raises ValueError if those coordinates cannot produce it."""
    if coordinates is None:
        coordinates = [b.idx_v for b in model.bodies if b.joint == JointType.REVOLUTE]
    coordinates = list(coordinates)
    target = np.asarray(velocity, dtype=float)
    rows = 3
    if angular_velocity is not None:
        target = np.concatenate([target, np.asarray(angular_velocity, dtype=float)])
        rows = 6
    jacobian = np.asarray(frame_jacobian(model, q, contact))[:rows, coordinates]
    rates, *_ = np.linalg.lstsq(jacobian, target, rcond=None)
    residual = np.linalg.norm(jacobian @ rates - target)
    if residual > 1e-9 * max(1.0, np.linalg.norm(target)):
        raise ValueError(f"drive_end_effector: velocity {target} is out of reach of coordinates {coordinates} "
                         f"(residual {residual:.3g} m/s; singular arm configuration?)")
    v = np.zeros(model.nv)
    v[coordinates] = rates
    return v


def pre_impact(chaser_model, chaser_q, chaser_contact, payload_model, payload_q, payload_contact,
               spin_rate, speed=None, angle=0.0, axis=ORBIT_NORMAL, coordinates=None):
    """The two sides of the impact, ready for ``solve_impact``: the payload spins at
    ``spin_rate`` (rad/s) about ``axis`` (see ``spin_velocity``); the chaser's end
    effector turns with the grapple frame and moves with the grapple point if
    ``speed`` is None (soft impact: no impulse for a weld or a point contact), else
    at ``speed`` and ``angle`` to the grapple point's velocity (hard impact), driven
    by ``coordinates`` (see ``drive_end_effector``). Returns (chaser, payload)
    ImpactBody."""
    v_payload = spin_velocity(payload_model, payload_q, spin_rate, axis)
    grapple = grapple_velocity(payload_model, payload_q, v_payload, payload_contact)
    spin = grapple_angular_velocity(payload_model, payload_q, v_payload, payload_contact)
    target = grapple if speed is None else end_effector_velocity(grapple, speed, angle, axis)
    v_chaser = drive_end_effector(chaser_model, chaser_q, chaser_contact, target, coordinates, angular_velocity=spin)
    return (ImpactBody(chaser_model, chaser_q, v_chaser, chaser_contact),
            ImpactBody(payload_model, payload_q, v_payload, payload_contact))


def soft_impact(chaser_model, chaser_q, chaser_contact, payload_model, payload_q, payload_contact, spin_rate, **kw):
    """``pre_impact`` with zero relative velocity at the grapple point (no impulse)."""
    return pre_impact(chaser_model, chaser_q, chaser_contact, payload_model, payload_q, payload_contact,
                      spin_rate, speed=None, **kw)


def hard_impact(chaser_model, chaser_q, chaser_contact, payload_model, payload_q, payload_contact, spin_rate,
                speed=HARD_IMPACT_SPEED, angle=HARD_IMPACT_ANGLE, **kw):
    """``pre_impact`` with the paper's hard impact: 0.1 m/s at 112.7 deg to the grapple
    point's tangential velocity unless told otherwise."""
    return pre_impact(chaser_model, chaser_q, chaser_contact, payload_model, payload_q, payload_contact,
                      spin_rate, speed=speed, angle=angle, **kw)
