"""The default bending shapes (fitted: pinned on a revolute joint, clamped on a
fixed one, carrying what each beam holds at its tip and, in a scenario, the
payload the capture welds on) converge with few shapes where the paper's
clamped-free modes do not.

Scenario 1's hard capture, stiffened beams: the peak span moments and tip
deflections with 4 shapes per link against 8, and against 12 clamped-free modes
(a basis of its own, converging to the same motion)."""

import pytest

import postcapture as pc
from postcapture import pipeline
from postcapture.scenario import every_beam


def peaks(scenario: str, shapes: str, modes: int, impact_model: str) -> dict:
    overrides = {**every_beam(scenario, "modes_z", modes), **every_beam(scenario, "bending_shapes", shapes)}
    s = pipeline.summary(pipeline.run(pc.load_scenario(scenario, overrides), impact="hard",
                                      impact_model=impact_model, geometric_stiffening=True))
    return {"moment": s["peak_span_moment_Nm"], "tip": s["peak_tip_deflection_m"]}


def assert_within(ours: dict, reference: dict, moment: float, tip: float):
    for link, m in reference["moment"].items():
        assert ours["moment"][link] == pytest.approx(m, rel=moment), (link, ours, reference)
        assert ours["tip"][link] == pytest.approx(reference["tip"][link], rel=tip), (link, ours, reference)


def test_a_scenario_fits_the_chaser_to_the_payload_it_will_carry():
    s = pc.load_scenario("scenario1", every_beam("scenario1", "bending_shapes", "fitted"))
    link1, link2 = (s.chaser.bodies[s.chaser.body_index(n)] for n in ("link1", "link2"))
    # Beyond link 2's free wrist: the end effector (10 kg) and the satellite (1000 kg);
    # beyond link 1's free elbow, link 2 (20 kg) as well.
    assert link2.shapes == link1.shapes == pc.BendingShapes.PINNED
    assert link2.shape_tip_mass == pytest.approx(1010.0, rel=1e-12)
    assert link1.shape_tip_mass == pytest.approx(1030.0, rel=1e-12)
    assert link1.beam.bending_shapes == pc.BendingShapes.FITTED


@pytest.mark.parametrize("impact_model", ["rigid", "flexible"])
def test_four_fitted_shapes_meet_eight(impact_model):
    """Measured: rigid impact within 0.1 % in both; flexible (the arm's modes take
    the impulse, which no mode count resolves fully) span moments 1.6 % and 0.9 %,
    tips 0.4 % and 0.3 %."""
    assert_within(peaks("scenario1", "fitted", 4, impact_model), peaks("scenario1", "fitted", 8, impact_model),
                  moment=0.02, tip=0.01)


def test_four_fitted_shapes_meet_twelve_clamped_free_modes():
    """Rigid impact (the impulse passes through the held arm): measured 0.03 % in
    the span moments and 0.1 % in the tips."""
    assert_within(peaks("scenario1", "fitted", 4, "rigid"), peaks("scenario1", "cantilever", 12, "rigid"),
                  moment=0.02, tip=0.01)


@pytest.mark.slow
def test_scenario3_four_fitted_shapes_meet_eight_of_either_family():
    """Scenario 3's hard capture (the space-station arm holding a 60 t payload):
    measured 0.13 % and 0.08 % in the span moments and 0.1 % in the tips against
    8 fitted shapes, 0.23 % and 0.1 % against 8 clamped-free modes."""
    four = peaks("scenario3", "fitted", 4, "flexible")
    for shapes in ("fitted", "cantilever"):
        assert_within(four, peaks("scenario3", shapes, 8, "flexible"), moment=0.02, tip=0.01)
