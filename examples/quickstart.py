"""A flexible two-link arm on a free-floating spacecraft: 60 s after a joint kick."""
import numpy as np
import postcapture as pc

m = pc.Model()
m.add_root("spacecraft", pc.JointType.FREE, pc.rigid(10000.0, [40000.0, 40000.0, 40000.0]))
link = dict(length=8.13, mass=20.0, ei_y=881.0, ei_z=881.0, modes_z=2, damping_ratio=0.02)
m.add_beam("link1", pc.frame(0, offset=[2.0, 0, 0]), pc.JointType.REVOLUTE, [0, 1, 0], pc.beam(**link))
m.add_beam("link2", pc.frame(1, station=8.13), pc.JointType.REVOLUTE, [0, 1, 0], pc.beam(**link))
m.add_rigid_body("payload", pc.frame(2, station=8.13, offset=[1.0, 0, 0]), pc.JointType.FIXED, [0, 1, 0],
                 pc.rigid(1000.0, [500.0, 500.0, 500.0]))
m.set_orbit(pc.Orbit(rate=0.00113))            # about 400 km altitude; 0 for free space

q = m.neutral_configuration()
q[m.bodies[2].idx_q] = 1.2                      # elbow angle, rad
v = np.zeros(m.nv)
v[m.bodies[1].idx_v] = 0.01                     # shoulder rate, rad/s

ds = pc.simulate(m, q, v, 60.0, output_rate=2)    # an xarray.Dataset over time (s), units in each variable's attrs
print(f"peak tip deflection of link1: {np.abs(ds.tip_z_link1.values).max():.4f} {ds.tip_z_link1.units}")
print(f"peak root moment of link1:    {np.abs(ds.moment_z_link1.values).max():.3f} {ds.moment_z_link1.units}")
print(f"base pitch after 60 s:        {np.degrees(ds.pitch.values[-1]):.4f} deg")
print(f"Jacobi integral: {ds.jacobi.values[0]:.6f} -> {ds.jacobi.values[-1]:.6f} J (structural damping dissipates)")
