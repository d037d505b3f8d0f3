"""Joint brakes from Python: the builder refuses what a brake cannot hold, a
model pickles with its brakes, a URDF joint is braked by link, and a run's
summary lists the brakes' changes and their friction's work. The physics
(a held brake is the fixed joint bit for bit, the closed-form holding torque,
momentum kept and the energy lost the friction's work) is in tests/cpp/test_brake.cpp."""

import json
import math
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import postcapture as pc
from postcapture import _core, pipeline
from postcapture.campaign import metrics

ARM = Path(__file__).resolve().parent.parent / "data" / "arm.urdf"


def arm_scenario(brakes: str) -> str:
    """The test arm (tests/data/arm.urdf) with `brakes` (the urdf.brakes table's entries)."""
    return (f'name = "braked-arm"\n[orbit]\nfree_space = true\n[chaser.urdf]\nfile = "{ARM.as_posix()}"\n'
            f'angles_deg = {{ upper = 30.0, hand = -20.0 }}\nbrakes = {{ {brakes} }}\n'
            '[chaser.contact]\nbody = "tool"\noffset = [0.0, 0.2, 0.0]\n'
            '[[payload.bodies]]\nname = "satellite"\nmass = 100.0\ninertia = [10.0, 12.0, 14.0]\n'
            '[payload.contact]\nbody = "satellite"\noffset = [-0.5, 0.0, 0.0]\n[payload.initial]\nspin_rate_rpm = 0.0\n'
            '[approach]\n[approach.soft]\nkind = "matched"\n[approach.hard]\nkind = "matched"\n'
            '[impact]\n[simulation]\nt_end = 1.0\noutput_rate = 10.0\n')


def braked_scenario2(brake: str) -> str:
    """Scenario 2 in free space, the beams undamped, with a brake (its table's
    keys) on the payload's appendage hinge."""
    text = (pc.scenario.SCENARIO_DIR / "scenario2.toml").read_text()
    text = text.replace("altitude_km = 400.0", "free_space = true").replace("damping_ratio = 0.02", "damping_ratio = 0.0")
    return text.replace("[payload.contact]", f"[payload.bodies.brake]\n{brake}\n[payload.contact]")


def test_the_builder_refuses_a_brake_it_cannot_model():
    m = _core.Model()
    m.add_root("base", _core.JointType.FREE, _core.RigidProperties(10.0, [0, 0, 0], np.eye(3)))
    fixed = m.add_rigid_body("plate", _core.FrameRef(0), _core.JointType.FIXED, [0, 0, 1],
                             _core.RigidProperties(1.0, [0, 0, 0], np.eye(3)))
    hinge = m.add_rigid_body("door", _core.FrameRef(0), _core.JointType.REVOLUTE, [0, 0, 1],
                             _core.RigidProperties(1.0, [0, 0, 0], np.eye(3)))
    driven = m.add_rigid_body("arm", _core.FrameRef(0), _core.JointType.REVOLUTE, [0, 1, 0],
                              _core.RigidProperties(1.0, [0, 0, 0], np.eye(3)))
    m.add_joint_drive(driven, _core.JointDrive(100.0, 1e-4, 1e4))
    with pytest.raises(ValueError, match="body 'plate' brake: its joint is not revolute"):
        m.set_joint_brake(fixed, _core.JointBrake(1.0))
    with pytest.raises(ValueError, match="body 'arm' brake: the joint is flexible"):
        m.set_joint_brake(driven, _core.JointBrake())
    with pytest.raises(ValueError, match="release_time = -1 must be >= 0"):
        m.set_joint_brake(hinge, _core.JointBrake(release_time=-1.0))
    with pytest.raises(ValueError, match="slip_torque = nan must be positive"):
        m.set_joint_brake(hinge, _core.JointBrake(slip_torque=math.nan))
    m.set_joint_brake(hinge, _core.JointBrake(release_time=2.5, slip_torque=7.0))
    again = pickle.loads(pickle.dumps(m))
    assert again.bodies[hinge].brake.release_time == 2.5 and again.bodies[hinge].brake.slip_torque == 7.0
    assert again.bodies[fixed].brake is None and again.bodies[driven].brake is None


def test_a_urdf_joint_is_braked_by_the_link_it_moves():
    s = _core.parse_scenario(arm_scenario("hand = { release_time = 0.75, slip_torque = 3.0 }"), "arm.toml")
    for scenario in (s, pickle.loads(pickle.dumps(s))):
        brake = scenario.chaser.bodies[scenario.chaser.body_index("hand")].brake
        assert (brake.release_time, brake.slip_torque) == (0.75, 3.0)
    assert s.chaser.bodies[s.chaser.body_index("upper")].brake is None


def test_a_run_summary_lists_the_brakes_changes_and_their_work_as_a_loss():
    held = pipeline.run(_core.parse_scenario(braked_scenario2(""), "braked.toml"), t_end=8.0)
    column = list(held.result.joints).index(held.result.system.model.body_index("appendage"))
    peak = float(np.abs(np.asarray(held.result.joint_torque)[:, column]).max())
    assert peak > 1e-3
    assert pipeline.summary(held)["brake_events"] == []
    run = pipeline.run(_core.parse_scenario(braked_scenario2(f"slip_torque = {0.5 * peak!r}"), "braked.toml"), t_end=8.0)
    summary = pipeline.summary(run)
    json.dumps(summary)  # writable as it is
    assert [e["what"] for e in summary["brake_events"][:2]] == ["slipped", "held"]
    assert all(e["joint"] == "appendage" for e in summary["brake_events"])
    energy = summary["energy_J"]
    assert energy["brake_work"] < 0.0 and energy["control_work"] == pytest.approx(0.0, abs=1e-9)
    # A campaign keeps the slips and their work.
    values = metrics.evaluate(run.result, atol=1e-10)
    assert {c.name for c in metrics.columns(run.result) if c.family == "brakes"} == {"brake_slips_appendage", "brake_work"}
    assert values["brake_slips_appendage"] == sum(e["what"] == "slipped" for e in summary["brake_events"]) >= 1
    assert values["brake_work"] == energy["brake_work"]
    assert not [c for c in metrics.columns(held.result) if c.family == "brakes" and c.name != "brake_slips_appendage"
                and c.name != "brake_work"]
    # In free space, with no other loss, the energy lost is the slip's friction work
    # (to the integration's drift: the held run's is about 1e-8 of the energy).
    assert energy["dissipated"] == pytest.approx(-energy["brake_work"], abs=1e-7 * energy["initial"])


@pytest.mark.parametrize("brakes, message", [
    ("hand = { release_time = -1.0 }", r"brakes\.hand\.release_time = -1(\.0)?: expected a number >= 0 \(s\)"),
    ("hand = { slip_torque = 0.0 }", r"brakes\.hand\.slip_torque = 0(\.0)?: expected a positive number \(N m\)"),
    ("tool = { release_time = 1.0 }", r"brakes: .*tool.*a brake keyed by the link its joint moves|brakes\.tool"),
    ("hand = { release = 1.0 }", r"release"),
])
def test_a_bad_brake_table_is_refused_naming_the_key(brakes, message):
    with pytest.raises(ValueError, match=message):
        _core.parse_scenario(arm_scenario(brakes), "arm.toml")


def test_postcapture_run_says_what_the_brakes_did(tmp_path):
    scenario = tmp_path / "braked.toml"
    scenario.write_text(braked_scenario2("release_time = 2.5"))
    done = subprocess.run([sys.executable, "-m", "postcapture", "run", str(scenario), "--t-end", "4",
                           "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "postcapture run: brake of joint 'appendage' released at t = 2.5 s" in done.stderr
    summary = json.loads(next((tmp_path / "out").glob("*.json")).read_text())
    assert summary["brake_events"] == [{"time_s": 2.5, "joint": "appendage", "what": "released"}]
