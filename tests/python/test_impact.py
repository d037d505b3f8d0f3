"""The impact surface: the paper's soft and hard capture of a spinning rigid
satellite by a planar flexible arm (scenario 1's pre-impact states, from the
core), then the combined system."""

import math

import numpy as np
import pytest

import postcapture as pc
from postcapture import impact


def pre_impact(variant):
    """Scenario 1's two sides just before its soft or hard capture, from the core
    (the state runs start from): a rigid satellite spinning at 0.5 rpm, grappled
    1 m from its centre of mass, by a planar two-boom arm."""
    return pc.load_scenario("scenario1").pre_impact(variant)


def contact_velocity(side):
    """Linear velocity (orbital axes) of a side's contact frame."""
    return np.asarray(pc.frame_state(side.model, side.q, side.v, side.contact)["velocity"])


def total_momentum(side_c, vc, side_p, vp):
    lc, ac = pc.momentum(side_c.model, side_c.q, vc)
    lp, ap = pc.momentum(side_p.model, side_p.q, vp)
    return np.asarray(lc) + lp, np.asarray(ac) + ap


@pytest.mark.parametrize("contact", [impact.ContactModel.POINT, impact.ContactModel.WELD])
def test_soft_impact_has_no_impulse(contact):
    """Matched twist (the end effector moves and turns with the grapple frame): no
    impulse, no moment, no energy lost, for a point contact and for a weld."""
    sc, sp = pre_impact("soft")
    r = impact.solve_impact(sc, sp, impact.ImpactOptions(contact=contact))
    assert np.allclose(r.v_chaser, sc.v, rtol=0, atol=1e-12)
    assert np.allclose(r.v_payload, sp.v, rtol=0, atol=1e-12)
    assert np.linalg.norm(r.impulse_force) < 1e-9
    assert np.linalg.norm(r.impulse_moment) < 1e-9
    assert r.kinetic_after == pytest.approx(r.kinetic_before, rel=1e-12)


def test_hard_impact_then_capture():
    sc, sp = pre_impact("hard")
    tangential = contact_velocity(sp)
    v_ee = contact_velocity(sc)
    assert np.linalg.norm(tangential) == pytest.approx(0.0524, abs=1e-4)
    assert np.linalg.norm(v_ee) == pytest.approx(0.1, rel=1e-9)
    cos = v_ee @ tangential / (np.linalg.norm(v_ee) * np.linalg.norm(tangential))
    assert math.degrees(math.acos(cos)) == pytest.approx(112.7, abs=1e-9)

    r = impact.solve_impact(sc, sp)
    assert r.kinetic_after < r.kinetic_before
    assert r.jacobian_rank == r.constraint_rows == 6
    before = total_momentum(sc, sc.v, sp, sp.v)
    after = total_momentum(sc, r.v_chaser, sp, r.v_payload)
    # The chaser floats with zero momentum and the payload spins about its centre
    # of mass, so the totals are near zero: compared on the scale of what the
    # impulse moves between the sides (the chaser's momenta after it).
    scale = [np.linalg.norm(h) for h in pc.momentum(sc.model, sc.q, r.v_chaser)]
    for a, b, h in zip(after, before, scale):
        assert np.linalg.norm(a - b) <= 1e-12 * h

    rigid = impact.solve_impact(sc, sp, impact.ImpactOptions(flexible_chaser=False))
    assert np.linalg.norm(rigid.v_chaser - r.v_chaser) > 1e-3 * np.linalg.norm(r.v_chaser)

    s = impact.capture(sc, sp, r)
    assert s.model.nv == sc.model.nv and s.first_payload_body == len(sc.model.bodies)
    combined = pc.momentum(s.model, s.q, s.v)
    for a, b, h in zip(combined, before, scale):
        assert np.linalg.norm(np.asarray(a) - b) <= 1e-12 * h
    assert pc.energies(s.model, s.q, s.v)["kinetic"] == pytest.approx(r.kinetic_after, rel=1e-12)


def test_paper_closed_forms_and_errors():
    sc, sp = pre_impact("hard")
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
