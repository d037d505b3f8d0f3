"""Joint losses (viscous damping and regularized Coulomb friction in a revolute
joint) against closed forms, and on a free-floating arm against the momentum they
must keep and the energy they must dissipate. Read from scenario files and from
a URDF's <dynamics>."""

import pickle
from pathlib import Path

import numpy as np
import pytest

import postcapture as pc

ARM = Path(__file__).resolve().parent.parent / "data" / "arm.urdf"


def rotor(losses, inertia=2.0):
    """A fixed base and a rigid rotor turning about its own axis of symmetry (z,
    through its centre of mass), in free space: J w_dot = loss torque."""
    m = pc.Model()
    m.add_root("base", pc.JointType.FIXED, pc.rigid(100.0, [10.0, 10.0, 10.0]))
    m.add_rigid_body("rotor", pc.frame(0), pc.JointType.REVOLUTE, [0.0, 0.0, 1.0],
                     pc.rigid(5.0, [1.0, 1.0, inertia]))
    m.set_joint_losses(1, losses)
    m.finalize()
    return m


def test_viscous_damping_decays_the_rate_exponentially():
    j, d, w0 = 2.0, 0.3, 0.2
    m = rotor(pc.JointLosses(damping=d), j)
    r = pc.simulate(m, np.zeros(1), np.array([w0]), 10.0, output_rate=20.0, rtol=1e-11, atol=1e-13)
    rate = r.v.values[:, 0]
    expected = w0 * np.exp(-d * r.time.values / j)
    assert np.abs(rate - expected).max() < 1e-8 * w0
    assert rate[-1] < 0.3 * w0  # it decayed: the check can fail


def test_coulomb_friction_decelerates_the_rate_uniformly():
    """Far above friction_rate (here w >= 0.05 rad/s against 1e-3) the regularized
    friction is the dry one to within exp(-100): w = w0 - F t / J."""
    j, f, w0 = 2.0, 0.04, 0.3
    m = rotor(pc.JointLosses(friction=f), j)
    t_end = (w0 - 0.05) * j / f
    r = pc.simulate(m, np.zeros(1), np.array([w0]), t_end, output_rate=10.0, rtol=1e-11, atol=1e-13)
    assert np.abs(r.v.values[:, 0] - (w0 - f * r.time.values / j)).max() < 1e-8 * w0
    assert m.bodies[1].losses.torque(w0) == pytest.approx(-f, rel=1e-12)


def arm_with_losses():
    """A free-floating base with a three-joint arm whose joints have losses."""
    m = pc.Model()
    m.add_root("base", pc.JointType.FREE, pc.rigid(200.0, [50.0, 60.0, 70.0], [0.1, -0.2, 0.05]))
    axes = ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.3])
    for i, axis in enumerate(axes):
        m.add_rigid_body(f"link{i}", pc.frame(i, offset=[0.5, 0.1 * i, 0.2]), pc.JointType.REVOLUTE, axis,
                         pc.rigid(10.0 - 2 * i, [0.2, 1.0, 1.1], [0.4, 0.0, 0.0]))
        m.set_joint_losses(i + 1, pc.JointLosses(damping=0.5 + i, friction=0.2, friction_rate=0.05))
    m.finalize()
    return m


def test_losses_keep_the_momentum_and_dissipate_the_energy_they_take():
    m = arm_with_losses()
    q0 = m.neutral_configuration()
    v0 = np.array([0.01, -0.02, 0.0, 0.02, -0.01, 0.03, 0.3, -0.2, 0.25])
    r = pc.simulate(m, q0, v0, 4.0, output_rate=2000.0, rtol=1e-11, atol=1e-13)
    p = np.column_stack([r[k].values for k in ("p_x", "p_y", "p_z")])
    h = np.column_stack([r[k].values for k in ("h_x", "h_y", "h_z")])
    scale = np.sqrt(2.0 * r.kinetic.values[0] * m.total_mass())
    assert np.abs(p - p[0]).max() < 1e-9 * scale
    assert np.abs(h - h[0]).max() < 1e-9 * scale
    # The power the losses take, -sum tau_loss(w) w, integrated (Simpson) over the run.
    bodies = [b for b in m.bodies if b.joint == pc.JointType.REVOLUTE]
    rates = r.v.values[:, [b.idx_v for b in bodies]]
    power = -sum(np.vectorize(b.losses.torque)(rates[:, k]) * rates[:, k] for k, b in enumerate(bodies))
    dt = r.time.values[1] - r.time.values[0]
    dissipated = dt / 3.0 * (power[0] + power[-1] + 4.0 * power[1:-1:2].sum() + 2.0 * power[2:-1:2].sum())
    fall = r.kinetic.values[0] - r.kinetic.values[-1]
    assert fall > 0.1 * r.kinetic.values[0]  # the losses took a good part: the check can fail
    assert dissipated == pytest.approx(fall, rel=1e-7)


def test_losses_pickle_and_are_refused_where_they_cannot_act():
    m = arm_with_losses()
    again = pickle.loads(pickle.dumps(m))
    assert [b.losses.damping for b in again.bodies] == [b.losses.damping for b in m.bodies]
    assert again.bodies[3].losses.friction_rate == 0.05
    with pytest.raises(ValueError, match=r"body 'base' joint losses: its joint is not revolute"):
        m.set_joint_losses(0, pc.JointLosses(damping=1.0))
    with pytest.raises(ValueError, match=r"body 'link0' joint losses: damping = -1 must be >= 0"):
        m.set_joint_losses(1, pc.JointLosses(damping=-1.0))
    with pytest.raises(ValueError, match=r"friction_rate = 0 must be positive"):
        m.set_joint_losses(1, pc.JointLosses(friction=1.0, friction_rate=0.0))


def test_a_urdf_joints_dynamics_are_its_losses(tmp_path):
    with pytest.warns(UserWarning, match="position limits"):
        arm = pc.load_urdf(ARM)
    shoulder = arm.bodies[arm.body_index("upper")]
    assert (shoulder.losses.damping, shoulder.losses.friction) == (0.7, 0.1)  # <dynamics damping="0.7" friction="0.1"/>
    text = ARM.read_text().replace('<joint name="tool_mount" type="fixed">',
                                   '<joint name="tool_mount" type="fixed"><dynamics damping="0.2"/>')
    (tmp_path / "bad.urdf").write_text(text)
    with pytest.raises(ValueError, match=r"bad.urdf: joint 'tool_mount' <dynamics>: damping and friction on a fixed "
                                         r"joint"):
        pc.load_urdf(tmp_path / "bad.urdf")


def test_scenario_losses_are_read_and_refused_on_a_fixed_joint():
    text = pc.load_scenario("scenario1").text
    marker = '[[chaser.bodies]]\nname = "link1"'
    assert marker in text
    with_losses = text.replace(marker, marker + "\nlosses = { damping = 2.0, friction = 0.5 }")
    s = pc.parse_scenario(with_losses, "losses.toml")
    link1 = s.chaser.bodies[s.chaser.body_index("link1")]
    assert (link1.losses.damping, link1.losses.friction, link1.losses.friction_rate) == (2.0, 0.5, 1e-3)
    # link1 welded on instead: a fixed joint has no rate for losses to act on.
    on_fixed = with_losses.replace('joint = "revolute"', 'joint = "fixed"', 1)
    with pytest.raises(ValueError, match=r"chaser.bodies\[1\].losses = .*: expected no losses on a fixed joint"):
        pc.parse_scenario(on_fixed, "losses.toml")


def test_a_capture_keeps_the_joint_losses_of_both_systems():
    text = pc.load_scenario("scenario1").text
    text = text.replace('[[chaser.bodies]]\nname = "link1"', '[[chaser.bodies]]\nname = "link1"\nlosses = { damping = 2.0 }')
    appendage = ('[[payload.bodies]]\nname = "antenna"\nparent = "satellite"\njoint = "revolute"\naxis = [0.0, 0.0, 1.0]\n'
                 'mass = 5.0\ninertia = [0.5, 0.5, 0.5]\nlosses = { damping = 0.3, friction = 0.05 }\n\n[payload.contact]')
    text = text.replace("[payload.contact]", appendage, 1)
    run = pc.run(pc.parse_scenario(text, "losses.toml"), t_end=1.0)
    captured = {b.name: b.losses for b in run.result.system.model.bodies}
    assert captured["link1"].damping == 2.0
    assert (captured["antenna"].damping, captured["antenna"].friction) == (0.3, 0.05)
