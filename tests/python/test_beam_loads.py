"""Root bending moments of an assumed-mode beam against the mechanics of its root.

A beam on a torque-free hinge carries no bending moment at the hinge (moment
balance of the hinge), while a clamped beam does. Clamped-free modes always have
root curvature, so the moment EI w''(0) they report at a free hinge must vanish
as modes are added, while the tip motion converges; at a clamped root both converge.
"""

import numpy as np
import pytest

import postcapture as pc

LENGTH, MASS, EI = 8.13, 20.0, 881.0


def kicked_beam(joint, modes):
    m = pc.Model()
    m.add_root("base", pc.JointType.FREE, pc.rigid(1e9, [1e9, 1e9, 1e9]))
    m.add_beam("link", pc.frame(0), joint, [0, 1, 0], pc.beam(length=LENGTH, mass=MASS, ei_z=EI, modes_z=modes,
                                                                 bending_shapes="cantilever"))
    m.add_rigid_body("tip", pc.frame(1, station=LENGTH), pc.JointType.FIXED, [0, 1, 0], pc.rigid(100.0, [10.0] * 3))
    m.finalize()
    q, v = m.neutral_configuration(), np.zeros(m.nv)
    v[m.bodies[1].idx_modes_v] = 0.05           # tip moving at 5 cm/s
    if joint == pc.JointType.REVOLUTE:
        v[m.bodies[1].idx_v] = -0.05 / LENGTH   # the link turning so that its tip starts at rest
    r = pc.simulate(m, q, v, 10.0, output_rate=100, rtol=1e-10, atol=1e-12)
    return np.abs(r["moment_z_link"].values).max(), np.abs(r["tip_z_link"].values).max()


def test_moment_at_a_free_hinge_vanishes_as_modes_are_added():
    results = [kicked_beam(pc.JointType.REVOLUTE, n) for n in (1, 2, 4, 6)]
    moments = [r[0] for r in results]
    tips = [r[1] for r in results]
    assert all(a > b for a, b in zip(moments, moments[1:]))
    assert moments[-1] < 0.1 * moments[0]
    assert abs(tips[-1] / tips[-2] - 1.0) < 0.01


def test_moment_at_a_clamped_root_converges():
    (m4, t4), (m6, t6) = kicked_beam(pc.JointType.FIXED, 4), kicked_beam(pc.JointType.FIXED, 6)
    assert m6 == pytest.approx(m4, rel=0.02)
    assert t6 == pytest.approx(t4, rel=0.001)
    # A real load: the tip mass swinging at 5 cm/s bends the root by several N m.
    assert m6 > 1.0
