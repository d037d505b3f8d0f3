"""The per-model workspace of the bound algorithms: results stay right when a
model grows, when models come and go, and when threads and a running simulation
share a model."""

import threading

import numpy as np

import postcapture as pc


def chain(links):
    m = pc.Model()
    m.add_root("base", pc.JointType.FREE, pc.rigid(1000.0, [400.0, 500.0, 300.0]))
    for i in range(links):
        link = pc.beam(length=4.0, mass=10.0, ei_y=500.0, ei_z=500.0, modes_z=1 + i % 2, damping_ratio=0.01)
        m.add_beam(f"link{i}", pc.frame(i, station=4.0 if i else 0.0, offset=[0.0 if i else 1.0, 0, 0]),
                   pc.JointType.REVOLUTE, [0, 1, 0], link)
    return m


def state(m, seed):
    rng = np.random.default_rng(seed)
    q = m.neutral_configuration()
    q[7:] = rng.uniform(-0.3, 0.3, m.nq - 7)
    return q, rng.uniform(-0.1, 0.1, m.nv)


def equation_of_motion_residual(m, q, v, f=None):
    """|M a - (c + f)| / |c + f| for a = forward_dynamics (M a = c + f, paper Eq. 1)."""
    a = pc.forward_dynamics(m, q, v, f)
    rhs = pc.bias_force(m, q, v) + (0.0 if f is None else f)
    assert a.shape == (m.nv,)
    return np.linalg.norm(pc.mass_matrix(m, q) @ a - rhs) / np.linalg.norm(rhs)


def test_a_model_that_grows_between_calls():
    m = chain(1)
    q, v = state(m, 1)
    assert equation_of_motion_residual(m, q, v) < 1e-9
    m.add_beam("extra", pc.frame(1, station=4.0), pc.JointType.REVOLUTE, [0, 0, 1],
               pc.beam(length=2.0, mass=3.0, ei_y=100.0, ei_z=100.0, modes_y=2))
    q, v = state(m, 2)
    assert m.nv == 11
    assert equation_of_motion_residual(m, q, v, np.linspace(-1.0, 1.0, m.nv)) < 1e-9
    assert np.isclose(pc.energies(m, q, v)["kinetic"], 0.5 * v @ pc.mass_matrix(m, q) @ v, rtol=1e-10)


def test_models_of_every_shape_created_and_dropped():
    # Freed models' addresses are reused by models of other shapes.
    for k in range(60):
        m = chain(1 + k % 4)
        q, v = state(m, k)
        assert equation_of_motion_residual(m, q, v) < 1e-9
        del m


def test_threads_and_a_simulation_share_a_model():
    m = chain(3)
    q0, v0 = state(m, 7)
    # A force that cancels c(q, v) leaves every velocity constant (M v_dot = 0);
    # it is computed by the binding while the simulation has released the GIL.
    held = {}

    def run():
        r = pc.simulate(m, q0, v0, 0.5, output_rate=10, integrator="rk4", step=0.01,
                        force=lambda t, q, v: -pc.bias_force(m, q, v))
        held["v"] = r["v"].values

    residuals = []

    def evaluate(seed):
        for k in range(200):
            residuals.append(equation_of_motion_residual(m, *state(m, seed + k)))

    threads = [threading.Thread(target=run)] + [threading.Thread(target=evaluate, args=(100 * s,)) for s in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(residuals) == 400 and max(residuals) < 1e-9
    assert np.abs(held["v"] - v0).max() < 1e-9
