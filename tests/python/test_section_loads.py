"""Section loads by force summation in the histories: at a joint they are the
joint's torque, whatever the mode count, where the modal EI w''(0) is not. The
README's two-link arm, driven at its shoulder and free at its elbow."""

import numpy as np
import pytest

import postcapture as pc
from postcapture import pipeline

TORQUE = 3.0  # N m at the shoulder, about its axis y


def arm(modes: int, shapes: str = "fitted") -> pc.Model:
    m = pc.Model()
    m.add_root("spacecraft", pc.JointType.FREE, pc.rigid(10000.0, [40000.0, 40000.0, 40000.0]))
    link = dict(length=8.13, mass=20.0, ei_y=881.0, ei_z=881.0, modes_z=modes, damping_ratio=0.02,
                bending_shapes=shapes)
    m.add_beam("link1", pc.frame(0, offset=[2.0, 0, 0]), pc.JointType.REVOLUTE, [0, 1, 0], pc.beam(**link))
    m.add_beam("link2", pc.frame(1, station=8.13), pc.JointType.REVOLUTE, [0, 1, 0], pc.beam(**link))
    m.add_rigid_body("payload", pc.frame(2, station=8.13, offset=[1.0, 0, 0]), pc.JointType.FIXED, [0, 1, 0],
                     pc.rigid(1000.0, [500.0, 500.0, 500.0]))
    m.finalize()
    return m


def run(modes: int, shapes: str = "fitted"):
    m = arm(modes, shapes)
    q = m.neutral_configuration()
    q[m.bodies[2].idx_q] = 1.2
    shoulder = m.bodies[1].idx_v

    def force(t, q, v):
        f = np.zeros(m.nv)
        f[shoulder] = TORQUE
        return f

    return pc.simulate(m, q, np.zeros(m.nv), 20.0, output_rate=2, force=force)


@pytest.mark.parametrize("modes", [1, 3])
@pytest.mark.parametrize("shapes", ["fitted", "cantilever"])
def test_root_moment_about_a_joint_axis_is_the_joint_torque(modes, shapes):
    ds = run(modes, shapes)
    # Bending toward z is about the root frame's y, the joints' axis.
    np.testing.assert_allclose(ds.section_moment_z_link1.values, TORQUE, rtol=1e-9)
    np.testing.assert_allclose(ds.section_moment_z_link2.values, 0.0, atol=1e-9 * TORQUE)
    modal = np.abs(ds.moment_z_link2.values[1:]).max()
    if shapes == "cantilever":  # the modal moment at the free elbow reports a load that is not there
        assert modal > 1e-3 * TORQUE
    else:  # pinned at the elbow (fitted to its revolute joint): no root curvature, and no modal moment
        assert modal < 1e-12 * TORQUE
    assert ds.section_moment_z_link1.attrs["units"] == "N m"


def test_the_span_peak_lies_on_the_span_and_bounds_the_root_moment():
    ds = run(2)
    for link in ("link1", "link2"):
        peak, station = ds[f"span_moment_{link}"].values, ds[f"span_station_{link}"].values
        root = np.hypot(ds[f"section_moment_y_{link}"].values, ds[f"section_moment_z_{link}"].values)
        assert np.all(peak >= root - 1e-12) and np.all((station >= 0.0) & (station <= 8.13))
    # At the free elbow the root carries nothing about the axis: the peak is out on the span.
    assert np.all(ds.span_station_link2.values[1:] > 0.0)


def test_run_peaks_of_a_controlled_arm_are_its_joint_torques():
    """Scenario 1 under control, hard capture: the peaks the summary takes from
    the continuous solution by force summation meet the controller's torques,
    peaked independently. A joint's torque is the bending moment its link's root
    section carries (the arm is planar, so the other bending moment is zero), and
    each link's largest moment sits at its tip, where the next joint's torque
    acts on it. Both peaks are interpolated between the integrator's steps, by
    different rules: they agree to 1e-4."""
    run = pipeline.run("scenario1", impact="hard", control=True, t_end=10.0)
    s = pipeline.summary(run)
    torque, root, span = s["peak_torque_Nm"], s["peak_root_moment_Nm"], s["peak_span_moment_Nm"]
    model = run.result.system.model
    for link, next_joint in (("link1", "link2"), ("link2", "end_effector")):
        assert root[link] == pytest.approx(torque[link], rel=1e-4), link
        assert s["peak_span_station_m"][link] == pytest.approx(model.bodies[model.body_index(link)].beam.length)
        assert span[link] == pytest.approx(torque[next_joint], rel=1e-4), link


def test_more_load_stations_find_the_span_peak_between_the_coarser_ones():
    """beam.load_stations sets the stations between root and tip. Doubling 9 to 19
    keeps every station of the coarser grid (L/10 steps within L/20 steps), so the
    span's peak can only rise, and with these smooth first-mode shapes it rises
    little; with none the peak is the larger of root and tip."""
    peaks = {}
    for n in (0, 9, 19):
        key = "chaser.bodies[*].beam.load_stations"
        run = pipeline.run(pc.load_scenario("scenario1", {key: n}), impact="hard", t_end=20.0)
        peaks[n] = pipeline.summary(run)["peak_span_moment_Nm"]
        if n == 0:
            stations = pipeline.summary(run)["peak_span_station_m"]
            assert all(s in (0.0, 8.13) for s in stations.values()), stations
    for link in ("link1", "link2"):
        assert peaks[0][link] < 0.5 * peaks[9][link], (link, peaks)
        assert peaks[9][link] <= peaks[19][link] * (1 + 1e-9) < peaks[9][link] * 1.05, (link, peaks)
