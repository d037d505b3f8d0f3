"""Smoke test of the impact surface: the paper's soft and hard capture of a spinning
rigid satellite by a planar flexible arm, then the combined system."""

import math

import numpy as np
import pytest

import postcapture as pc
from postcapture import impact


def chaser():
    m = pc.Model()
    m.add_root("spacecraft", pc.JointType.FREE, pc.rigid(10000.0, [40000.0] * 3))
    boom = pc.beam(length=8.13, mass=20.0, ei_z=881.0, modes_z=1, damping_ratio=0.02)
    y = [0.0, 1.0, 0.0]
    m.add_beam("link1", pc.frame(0, offset=[1.0, 0.0, 1.5]), pc.JointType.REVOLUTE, y, boom)
    m.add_beam("link2", pc.frame(1, station=8.13), pc.JointType.REVOLUTE, y, boom)
    m.add_rigid_body("end_effector", pc.frame(2, station=8.13), pc.JointType.REVOLUTE, y,
                     pc.rigid(10.0, [0.01, 0.83, 0.83], com=[0.5, 0.0, 0.0]))
    m.finalize()
    return m


def satellite():
    m = pc.Model()
    m.add_root("satellite", pc.JointType.FREE, pc.rigid(1000.0, [500.0] * 3))
    m.finalize()
    return m


def setup():
    c, p = chaser(), satellite()
    qc = c.neutral_configuration()
    qc[7:10] = [0.6, -1.9, 1.0]
    ee = pc.frame(3, offset=[1.0, 0.0, 0.0])
    grapple = pc.frame(0, offset=[-1.0, 0.0, 0.0])  # 1 m from the satellite's centre of mass
    # Satellite placed with its grapple frame on the end-effector frame (planar: a pitch about y).
    f = pc.frame_state(c, qc, np.zeros(c.nv), ee)
    rot = np.asarray(f["rotation"])
    pitch = math.atan2(rot[0, 2], rot[0, 0])
    qp = p.neutral_configuration()
    qp[0:3] = np.asarray(f["position"]) - rot @ np.array([-1.0, 0.0, 0.0])
    qp[3:7] = [0.0, math.sin(pitch / 2), 0.0, math.cos(pitch / 2)]
    return c, qc, ee, p, qp, grapple


def total_momentum(side_c, vc, side_p, vp):
    lc, ac = pc.momentum(side_c.model, side_c.q, vc)
    lp, ap = pc.momentum(side_p.model, side_p.q, vp)
    return np.asarray(lc) + lp, np.asarray(ac) + ap


@pytest.mark.parametrize("contact", [impact.ContactModel.POINT, impact.ContactModel.WELD])
def test_soft_impact_has_no_impulse(contact):
    """Matched twist (the end effector moves and turns with the grapple frame): no
    impulse, no moment, no energy lost, for a point contact and for a weld."""
    c, qc, ee, p, qp, grapple = setup()
    sc, sp = impact.soft_impact(c, qc, ee, p, qp, grapple, impact.rpm(0.5))
    r = impact.solve_impact(sc, sp, impact.ImpactOptions(contact=contact))
    assert np.allclose(r.v_chaser, sc.v, rtol=0, atol=1e-12)
    assert np.allclose(r.v_payload, sp.v, rtol=0, atol=1e-12)
    assert np.linalg.norm(r.impulse_force) < 1e-9
    assert np.linalg.norm(r.impulse_moment) < 1e-9
    assert r.kinetic_after == pytest.approx(r.kinetic_before, rel=1e-12)


def test_hard_impact_then_capture():
    c, qc, ee, p, qp, grapple = setup()
    sc, sp = impact.hard_impact(c, qc, ee, p, qp, grapple, impact.rpm(0.5))
    tangential = impact.grapple_velocity(p, qp, sp.v, grapple)
    v_ee = impact.grapple_velocity(c, qc, sc.v, ee)
    assert np.linalg.norm(tangential) == pytest.approx(0.0524, abs=1e-4)
    assert np.linalg.norm(v_ee) == pytest.approx(0.1, rel=1e-9)
    cos = v_ee @ tangential / (np.linalg.norm(v_ee) * np.linalg.norm(tangential))
    assert math.degrees(math.acos(cos)) == pytest.approx(112.7, abs=1e-9)

    r = impact.solve_impact(sc, sp)
    assert r.kinetic_after < r.kinetic_before
    assert r.jacobian_rank == r.constraint_rows == 6
    before = total_momentum(sc, sc.v, sp, sp.v)
    after = total_momentum(sc, r.v_chaser, sp, r.v_payload)
    for a, b in zip(after, before):
        assert np.linalg.norm(a - b) <= 1e-12 * np.linalg.norm(b)

    rigid = impact.solve_impact(sc, sp, impact.ImpactOptions(flexible_chaser=False))
    assert np.linalg.norm(rigid.v_chaser - r.v_chaser) > 1e-3 * np.linalg.norm(r.v_chaser)

    s = impact.capture(sc, sp, r)
    assert s.model.nv == c.nv and s.first_payload_body == 4
    combined = pc.momentum(s.model, s.q, s.v)
    for a, b in zip(combined, before):
        assert np.linalg.norm(np.asarray(a) - b) <= 1e-12 * np.linalg.norm(b)
    assert pc.energies(s.model, s.q, s.v)["kinetic"] == pytest.approx(r.kinetic_after, rel=1e-12)


def test_paper_closed_forms_and_errors():
    c, qc, ee, p, qp, grapple = setup()
    sc, sp = impact.hard_impact(c, qc, ee, p, qp, grapple, impact.rpm(0.5))
    point = impact.solve_impact(sc, sp, impact.ImpactOptions(contact=impact.ContactModel.POINT))
    eq21 = impact.solve_impact_paper_eq21(sc, sp)
    assert np.allclose(point.v_chaser, eq21.v_chaser, rtol=1e-10, atol=1e-14)
    weld = impact.solve_impact(sc, sp)
    eq16 = impact.solve_impact_paper_eq16(sc, sp)
    assert np.allclose(weld.v_payload, eq16.v_payload, rtol=1e-10, atol=1e-14)
    with pytest.raises(ValueError, match="restitution"):
        impact.solve_impact(sc, sp, impact.ImpactOptions(restitution=2.0))
    with pytest.raises(ValueError, match="weld"):
        impact.capture(sc, sp, point)
    with pytest.raises(ValueError, match="axis"):
        impact.spin_velocity(p, qp, 0.1, axis=[0.0, 0.0, 0.0])
