"""The Python surface of the core: validation, simulation results, releasing the GIL."""

import json
import threading

import numpy as np
import pytest

import postcapture as pc


def arm(modes=1, damping=0.0):
    m = pc.Model()
    m.add_root("base", pc.JointType.FREE, pc.rigid(1000.0, [400.0, 500.0, 300.0]))
    link = pc.beam(length=5.0, mass=10.0, ei_y=500.0, ei_z=500.0, modes_z=modes, damping_ratio=damping)
    m.add_beam("link", pc.frame(0, offset=[1.0, 0, 0]), pc.JointType.REVOLUTE, [0, 1, 0], link)
    m.add_rigid_body("tip", pc.frame(1, station=5.0), pc.JointType.FIXED, [0, 0, 1], pc.rigid(20.0, [1.0, 1.0, 1.0]))
    m.finalize()
    return m


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda m: m.add_rigid_body("x", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1], pc.rigid(-1.0, [1, 1, 1])), "mass"),
        (lambda m: m.add_rigid_body("x", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1], pc.rigid(1.0, [1, -1, 1])), "inertia"),
        (lambda m: m.add_beam("x", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1], pc.beam(length=0.0, mass=1.0, ei_z=1.0, modes_z=1)), "length"),
        (lambda m: m.add_beam("x", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1], pc.beam(length=1.0, mass=1.0, ei_z=0.0, modes_z=1)), "ei_z"),
        (lambda m: m.add_beam("x", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1], pc.beam(length=1.0, mass=1.0, ei_z=1.0)), "modes"),
        (lambda m: pc.beam(length=1.0, mass=1.0, ei_z=1.0, modes_z=1, bending_shapes="free-free"), "bending_shapes"),
        (lambda m: m.add_rigid_body("x", pc.frame(7), pc.JointType.REVOLUTE, [0, 0, 1], pc.rigid(1.0, [1, 1, 1])), "mount body"),
        (lambda m: m.add_rigid_body("x", pc.frame(0), pc.JointType.REVOLUTE, [np.nan, 0, 1], pc.rigid(1.0, [1, 1, 1])), "axis"),
        (lambda m: m.add_rigid_body("x", pc.frame(1, station=9.0), pc.JointType.FIXED, [0, 0, 1], pc.rigid(1.0, [1, 1, 1])), "station"),
    ],
)
def test_bad_input_names_the_field(call, field):
    m = arm()
    with pytest.raises(ValueError, match=field):
        call(m)


def test_bad_state_is_a_value_error():
    m = arm()
    q = m.neutral_configuration()
    v = np.zeros(m.nv)
    with pytest.raises(ValueError, match="size"):
        pc.mass_matrix(m, q[:-1])
    q_nan = q.copy()
    q_nan[8] = np.nan
    with pytest.raises(ValueError, match=r"q\[8\]"):
        pc.bias_force(m, q_nan, v)
    with pytest.raises(ValueError, match="t_end"):
        pc.simulate(m, q, v, -1.0)
    with pytest.raises(ValueError, match="integrator = 'euler'"):
        pc.simulate(m, q, v, 1.0, integrator="euler")
    with pytest.raises(ValueError, match="newton_jacobian = 'exact'"):
        pc.simulate(m, q, v, 1.0, newton_jacobian="exact")


def test_simulate_refuses_a_joint_angle_beyond_ten_turns_and_warns_outside_the_envelope():
    """A 70 rad joint angle (4011 deg) is refused as a scenario file refuses it;
    a joint turning at 3 rad/s, beyond the envelope's 1 rad/s, warns as a run
    does, and a calm motion says nothing."""
    import warnings

    m = arm()
    q = m.neutral_configuration()
    v = np.zeros(m.nv)
    joint = m.bodies[1]
    q_bad = q.copy()
    q_bad[joint.idx_q] = 70.0
    with pytest.raises(ValueError, match=rf"q0\[{joint.idx_q}\] = 70 rad, the angle of joint 'link': expected at most "
                                         r"10 turns \(62.83 rad\)"):
        pc.simulate(m, q_bad, v, 1.0)
    q_ok = q.copy()
    q_ok[joint.idx_q] = 62.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        calm = pc.simulate(m, q_ok, v, 1.0)
    assert json.loads(calm.attrs["warnings"]) == []
    fast = v.copy()
    fast[joint.idx_v] = 3.0
    with pytest.warns(RuntimeWarning, match=r"joint 'link' turns at up to 3 rad/s"):
        r = pc.simulate(m, q, fast, 1.0, output_rate=2)
    assert len(json.loads(r.attrs["warnings"])) == 1


def moving_arm():
    """The two-mode arm with its joint and base turning."""
    m = arm(modes=2)
    q = m.neutral_configuration()
    v = np.zeros(m.nv)
    v[5] = 0.01
    v[6] = -0.05
    return m, q, v


def test_newton_jacobians_give_the_same_motion_and_are_recorded():
    # The Newton Jacobian changes how CVODE solves each step, not what it solves.
    m, q, v = moving_arm()
    runs = {j: pc.simulate(m, q, v, 5.0, output_rate=2, rtol=1e-10, atol=1e-12, newton_jacobian=j)
            for j in ("elastic", "difference-quotient", "structured")}
    for j, r in runs.items():
        assert np.abs(r["q"].values - runs["elastic"]["q"].values).max() < 1e-8, j
        assert json.loads(r.attrs["integrator"])["newton_jacobian"] == j


def test_simulation_dataset_conserves_energy_and_momentum():
    m, q, v = moving_arm()
    r = pc.simulate(m, q, v, 20.0, output_rate=1, rtol=1e-11, atol=1e-13)
    assert r["q"].shape == (21, m.nq) and r["jacobi"].shape == (21,) and r.sizes["time"] == 21
    jacobi = r["jacobi"].values
    assert np.ptp(jacobi) < 1e-8 * jacobi[0]
    h = np.column_stack([r[f"h_{a}"].values for a in "xyz"])
    assert np.abs(h - h[0]).max() < 1e-8 * np.linalg.norm(h[0])
    assert [n for n in r.data_vars if n.startswith("tip_")] == ["tip_y_link", "tip_z_link", "tip_twist_link"]
    # The joint rate excites the in-plane (z) mode; its root moment is EI w''(0).
    assert np.abs(r["moment_z_link"].values).max() > 0.0


def test_solver_counts_are_recorded_and_do_not_depend_on_the_output_times():
    # The outputs come from CVODE's dense output between its own steps: writing
    # ten times as often changes neither the steps nor the state at the end.
    m, q, v = moving_arm()
    sparse, dense = (pc.simulate(m, q, v, 5.0, output_rate=rate, rtol=1e-9, atol=1e-11) for rate in (2.0, 20.0))
    counts = json.loads(sparse.attrs["solver"])
    assert counts == json.loads(dense.attrs["solver"])
    assert np.array_equal(sparse["q"].values[-1], dense["q"].values[-1])
    # Adams with Newton: at least one iteration a step, a right-hand side each.
    assert 0 < counts["steps"] <= counts["newton_iterations"] <= counts["rhs"]
    assert counts["jacobians"] > 0
    # RK4: 4 right-hand sides a step, 1 ms steps over 0.5 s.
    rk4 = json.loads(pc.simulate(m, q, v, 0.5, output_rate=10, integrator="rk4", step=1e-3).attrs["solver"])
    assert (rk4["steps"], rk4["rhs"], rk4["jacobians"]) == (500, 2000, 0)


def test_python_force_law_and_errors_from_it():
    m = arm()
    q, v = m.neutral_configuration(), np.zeros(m.nv)

    def torque(t, q, v):
        f = np.zeros(m.nv)
        f[6] = 1.0
        return f

    r = pc.simulate(m, q, v, 1.0, output_rate=2, force=torque)
    assert r["v"].values[-1, 6] > 0.0
    with pytest.raises(RuntimeError, match="size"):
        pc.simulate(m, q, v, 1.0, force=lambda t, q, v: np.zeros(3))


def test_gil_is_released_while_integrating():
    m = arm(modes=3)
    q, v = m.neutral_configuration(), np.zeros(m.nv)
    v[6] = 0.1
    # Another thread counts only while simulate runs. Holding the GIL, the call
    # would let it run at most at the interpreter's switch points (every 5 ms of
    # Python bytecode, and the call runs none); released, it counts freely, so
    # the bound holds whatever the machine's speed, idle or loaded.
    ticks = 0
    inside = threading.Event()
    stop = threading.Event()

    def counter():
        nonlocal ticks
        while not stop.is_set():
            if inside.is_set():
                ticks += 1

    thread = threading.Thread(target=counter)
    thread.start()
    inside.set()
    pc.simulate(m, q, v, 200.0, output_rate=0.02, rtol=1e-12, atol=1e-14)
    inside.clear()
    stop.set()
    thread.join()
    assert ticks > 100


def test_nan_in_an_unused_beam_field_is_still_an_error():
    m = arm()
    with pytest.raises(ValueError, match="ei_y"):
        m.add_beam("x", pc.frame(0), pc.JointType.REVOLUTE, [0, 0, 1],
                   pc.beam(length=1.0, mass=1.0, ei_z=1.0, modes_z=1, ei_y=float("nan")))
