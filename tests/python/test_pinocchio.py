"""M and the bias forces of a rigid free-flyer with a 6-joint revolute chain and a
welded tool against Pinocchio (an independent rigid-body implementation)."""

import numpy as np
import pytest

import postcapture as pc

pin = pytest.importorskip("pinocchio")
pytestmark = pytest.mark.slow  # a peer comparison: make check


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return pin.Quaternion(q[3], q[0], q[1], q[2]).toRotationMatrix()


def random_inertia(rng, scale):
    r = random_rotation(rng)
    return scale * r @ np.diag(rng.uniform(0.8, 1.2, 3)) @ r.T


def build_pair(rng):
    ours = pc.Model()
    theirs = pin.Model()
    theirs.gravity.linear[:] = 0.0
    mass, com, inertia = 800.0, rng.uniform(-0.3, 0.3, 3), random_inertia(rng, 500.0)
    ours.add_root("base", pc.JointType.FREE, pc.rigid(mass, inertia, com))
    parent = theirs.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    theirs.appendBodyToJoint(parent, pin.Inertia(mass, com, inertia), pin.SE3.Identity())
    for i in range(6):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        rot, offset = random_rotation(rng), rng.uniform(-1.0, 1.0, 3)
        mass, com, inertia = rng.uniform(5, 20), rng.uniform(-0.5, 0.5, 3), random_inertia(rng, 3.0)
        ours.add_rigid_body(f"link{i}", pc.frame(i, offset=offset, rotation=rot), pc.JointType.REVOLUTE, axis,
                            pc.rigid(mass, inertia, com))
        parent = theirs.addJoint(parent, pin.JointModelRevoluteUnaligned(axis), pin.SE3(rot, offset), f"j{i}")
        theirs.appendBodyToJoint(parent, pin.Inertia(mass, com, inertia), pin.SE3.Identity())
    # A tool welded to the last link (a fixed joint; Pinocchio appends it to the joint's body).
    rot, offset = random_rotation(rng), rng.uniform(-0.5, 0.5, 3)
    mass, com, inertia = 30.0, rng.uniform(-0.3, 0.3, 3), random_inertia(rng, 2.0)
    ours.add_rigid_body("tool", pc.frame(6, offset=offset, rotation=rot), pc.JointType.FIXED, [0, 0, 1],
                        pc.rigid(mass, inertia, com))
    theirs.appendBodyToJoint(parent, pin.Inertia(mass, com, inertia), pin.SE3(rot, offset))
    ours.finalize()
    return ours, theirs


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_mass_matrix_and_bias_match_pinocchio(seed):
    rng = np.random.default_rng(seed)
    ours, theirs = build_pair(rng)
    data = theirs.createData()
    q = np.concatenate([rng.uniform(-1, 1, 3), np.zeros(4), rng.uniform(-2, 2, 6)])
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    v_ours = rng.uniform(-1, 1, ours.nv)
    # Pinocchio's free-flyer velocity is in body axes; ours has the linear part in
    # orbital (world) axes: v_pin = T v_ours with T = diag(R^T, I).
    rot = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
    t = np.eye(ours.nv)
    t[:3, :3] = rot.T
    v_pin = t @ v_ours
    m_pin = pin.crba(theirs, data, q)
    m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
    m_ours = pc.mass_matrix(ours, q)
    assert np.abs(m_ours - t.T @ m_pin @ t).max() <= 1e-9 * np.abs(m_pin).max()
    # M_ours v_dot - c_ours = T^T (M_pin (T v_dot + T_dot v) + nle): c = -T^T (M_pin T_dot v + nle),
    # with T_dot v = (-w_b x (R^T v_lin), 0).
    nle = pin.nonLinearEffects(theirs, data, q, v_pin)
    tdot_v = np.zeros(ours.nv)
    tdot_v[:3] = -np.cross(v_ours[3:6], rot.T @ v_ours[:3])
    expected = -t.T @ (m_pin @ tdot_v + nle)
    c_ours = pc.bias_force(ours, q, v_ours)
    assert np.abs(c_ours - expected).max() <= 1e-9 * max(1.0, np.abs(expected).max())
