"""Controllers from Python: the built-in feedback linearization and a user-written
controller at a fixed rate (zero-order hold), each run giving a Dataset."""

import json

import numpy as np
import pytest
import xarray as xr

import postcapture as pc
from postcapture import _core
from postcapture.control import ControllerConfig, FeedbackLinearization, simulate_closed_loop, simulate_with_controller


def rigid_arm():
    """Free base and two rigid revolute links (no elastic coordinates), free space."""
    m = pc.Model()
    m.add_root("base", pc.JointType.FREE, pc.rigid(500.0, [200.0, 250.0, 300.0]))
    m.add_rigid_body("link1", pc.frame(0, offset=[1.0, 0.0, 0.5]), pc.JointType.REVOLUTE, [0, 1, 0],
                     pc.rigid(20.0, [1.0, 30.0, 30.0], com=[2.0, 0.0, 0.0]))
    m.add_rigid_body("link2", pc.frame(1, offset=[4.0, 0.0, 0.0]), pc.JointType.REVOLUTE, [0, 0.6, 0.8],
                     pc.rigid(30.0, [2.0, 20.0, 20.0], com=[1.5, 0.0, 0.2]))
    m.finalize()
    return m


def flexible_arm():
    m = pc.Model()
    m.add_root("base", pc.JointType.FREE, pc.rigid(800.0, [300.0, 400.0, 350.0]))
    link = pc.beam(length=5.0, mass=15.0, ei_y=800.0, ei_z=800.0, modes_y=1, modes_z=1, damping_ratio=0.02)
    m.add_beam("link", pc.frame(0, offset=[1.0, 0, 0]), pc.JointType.REVOLUTE, [0, 1, 0], link)
    m.add_rigid_body("tip", pc.frame(1, station=5.0), pc.JointType.FIXED, [0, 0, 1], pc.rigid(20.0, [1.0, 1.0, 1.0]))
    m.finalize()
    return m


def critically_damped(w, e0, r0, t):
    return (e0 + (r0 + w * e0) * t) * np.exp(-w * t)


def test_builtin_controller_follows_eq32_on_a_rigid_arm():
    m = rigid_arm()
    w = [0.8, 1.0, 1.2, 0.9, 1.5]
    cfg = ControllerConfig(joints=[1, 2], frequency=w, damping=[1.0] * 5, theta_desired=[0.3, -0.2])
    ctl = FeedbackLinearization(m, cfg)
    assert ctl.theta == [3, 4, 5, 6, 7]
    q0 = m.neutral_configuration()
    q0[7:9] = [-0.2, 0.4]
    v0 = np.zeros(m.nv)
    v0[6] = 0.1
    t = np.linspace(0.0, 10.0, 41)
    ds = simulate_closed_loop(m, q0, v0, t, ctl, options=pc.IntegratorOptions(rtol=1e-11, atol=1e-12))
    tt, q, v = ds["time"].values, ds["q"].values, ds["v"].values
    for j, (e0, r0) in enumerate([(-0.5, 0.1), (0.6, 0.0)]):
        np.testing.assert_allclose(q[:, 7 + j] - cfg.theta_desired[j], critically_damped(w[3 + j], e0, r0, tt), atol=1e-8)
    # The base is held at the desired (identity) attitude despite the arm's reaction.
    assert np.max(np.abs(q[:, 3:6])) < 1e-8
    tau = ctl.torques(q, v)
    assert tau.shape == (len(t), 5)
    assert np.max(np.abs(tau[:, :3])) > 1e-3  # reaction wheels work against the arm


def test_controlled_runs_are_datasets_of_the_cores_trajectory():
    m = rigid_arm()
    cfg = ControllerConfig(joints=[1, 2], frequency=[1.0] * 5, damping=[1.0] * 5, theta_desired=[0.3, -0.2])
    ctl = FeedbackLinearization(m, cfg)
    q0, v0, t = m.neutral_configuration(), np.zeros(m.nv), np.linspace(0.0, 2.0, 5)
    assert pc.simulate_closed_loop is simulate_closed_loop  # the package's, not the extension's tuple
    ds = simulate_closed_loop(m, q0, v0, t, ctl)
    tt, q, v = _core.simulate_closed_loop(m, q0, v0, t, pc.IntegratorOptions(), ctl)
    assert isinstance(ds, xr.Dataset) and set(ds.dims) == {"time", "q_index", "v_index"}
    for name, values in (("time", tt), ("q", q), ("v", v)):
        assert ds[name].values.tobytes() == values.tobytes(), name
    assert ds.attrs["controller"].startswith("feedback linearization")
    assert json.loads(ds.attrs["integrator"])["name"] == "cvode-adams" and "jacobi" in ds
    sampled = simulate_with_controller(m, q0, v0, t, ctl, 10.0)
    assert isinstance(sampled, xr.Dataset) and sampled.attrs["control_rate_hz"] == 10.0
    assert sampled["force"].shape == (20, m.nv) and sampled["force"].attrs["units"].startswith("N")


def test_zero_gains_cancel_the_coupling():
    m = flexible_arm()
    cfg = ControllerConfig(joints=[1], frequency=[0.0] * 4, damping=[0.0] * 4, theta_desired=[0.0])
    ctl = FeedbackLinearization(m, cfg)
    rng = np.random.default_rng(1)
    q = m.neutral_configuration() + 0.05 * rng.standard_normal(m.nq)
    q[3:7] /= np.linalg.norm(q[3:7])
    v = 0.1 * rng.standard_normal(m.nv)
    free = pc.forward_dynamics(m, q, v)
    controlled = pc.forward_dynamics(m, q, v, ctl(0.0, q, v))
    assert np.linalg.norm(free[ctl.theta]) > 1e-3
    assert np.linalg.norm(controlled[ctl.theta]) < 1e-10 * (1 + np.linalg.norm(free))


def test_zero_order_hold_matches_the_exact_sampled_response():
    # One rigid rotor on a fixed root about its principal axis: I theta_ddot = tau, so
    # between ticks theta(s) = theta_k + w_k s + tau_k s^2 / (2 I) exactly.
    m = pc.Model()
    m.add_root("ground", pc.JointType.FIXED, pc.rigid(1.0, [1.0, 1.0, 1.0]))
    m.add_rigid_body("rotor", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1], pc.rigid(5.0, [1.0, 2.0, 3.0]))
    m.finalize()
    inertia, gain, rate_hz = 3.0, 2.0, 4.0

    def pd(t, q, v):
        return np.array([-gain * q[0] - 1.5 * v[0]])

    t_out = np.linspace(0.0, 3.0, 13)  # every third output on a tick, others in between
    ds = simulate_with_controller(m, [0.5], [0.0], t_out, pd, rate_hz,
                                  options=pc.IntegratorOptions(rtol=1e-11, atol=1e-13))
    assert ds.sizes["tick"] == 12 and ds["force"].dims == ("tick", "v_index")
    assert ds["tick"].attrs["units"] == "s" and json.loads(ds.attrs["integrator"])["rtol"] == 1e-11
    period = 1.0 / rate_hz
    th, om = 0.5, 0.0
    for k, tk in enumerate(ds["tick"].values):
        tau = -gain * th - 1.5 * om
        assert ds["force"].values[k, 0] == pytest.approx(tau, abs=1e-9)
        for i in np.nonzero((t_out >= tk - 1e-12) & (t_out <= tk + period + 1e-12))[0]:
            s = t_out[i] - tk
            assert ds["q"].values[i, 0] == pytest.approx(th + om * s + tau * s * s / (2 * inertia), abs=1e-9)
        th, om = th + om * period + tau * period**2 / (2 * inertia), om + tau * period / inertia


def test_sampled_builtin_controller_converges_to_the_continuous_one():
    m = rigid_arm()
    cfg = ControllerConfig(joints=[1, 2], frequency=[1.0] * 5, damping=[0.8] * 5, theta_desired=[0.4, 0.4])
    ctl = FeedbackLinearization(m, cfg)
    q0 = m.neutral_configuration()
    v0 = np.zeros(m.nv)
    t = np.linspace(0.0, 4.0, 9)
    qc = simulate_closed_loop(m, q0, v0, t, ctl)["q"].values
    gaps = []
    for rate in (10.0, 40.0):
        ds = simulate_with_controller(m, q0, v0, t, ctl, rate)
        assert np.array_equal(ds["time"].values, t)
        gaps.append(np.max(np.abs(ds["q"].values[:, 7:9] - qc[:, 7:9])))
    # The hold lags by about half a period: the gap shrinks in proportion to it.
    assert 0.2 * gaps[0] < gaps[1] < 0.3 * gaps[0]
    assert gaps[1] < 3e-3


def test_torque_limits_and_bad_input():
    m = rigid_arm()
    cfg = ControllerConfig(joints=[1, 2], frequency=[2.0] * 5, damping=[1.0] * 5, theta_desired=[1.0, -1.0],
                           torque_limit=[10.0, 10.0, 10.0, 2.0, 1.0])
    ctl = FeedbackLinearization(m, cfg)
    t = np.linspace(0.0, 2.0, 21)
    ds = simulate_closed_loop(m, m.neutral_configuration(), np.zeros(m.nv), t, ctl)
    tau = ctl.torques(ds["q"].values, ds["v"].values)
    assert np.all(np.abs(tau) <= np.array(cfg.torque_limit))
    assert np.isclose(np.max(np.abs(tau[:, 3])), 2.0)

    with pytest.raises(ValueError, match="frequency size"):
        FeedbackLinearization(m, ControllerConfig(joints=[1], frequency=[1.0], damping=[1.0]))
    with pytest.raises(ValueError, match="joints"):
        FeedbackLinearization(m, ControllerConfig(joints=[0], frequency=[1.0] * 4, damping=[1.0] * 4))
    with pytest.raises(ValueError, match="rate_hz"):
        simulate_with_controller(m, m.neutral_configuration(), np.zeros(m.nv), t, ctl, 0.0)
    with pytest.raises(ValueError, match="shape"):
        simulate_with_controller(m, m.neutral_configuration(), np.zeros(m.nv), t, lambda t, q, v: np.zeros(3), 5.0)
    with pytest.raises(ValueError, match="another model"):
        simulate_closed_loop(rigid_arm(), m.neutral_configuration(), np.zeros(m.nv), t, ctl)
