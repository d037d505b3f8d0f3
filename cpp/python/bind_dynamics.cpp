// Per-state algorithms: kinematics, M, c, forward dynamics, energies, outputs.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "postcapture/dynamics.hpp"
#include "postcapture/energy.hpp"
#include "postcapture/kinematics.hpp"
#include "postcapture/outputs.hpp"

namespace py = pybind11;
using namespace postcapture;

namespace {

// Python callers may pass a model still being built: finalize it, check the state,
// and give each call its own workspace (the C++ API reuses one across calls).
void checked(Model& m, const VecX& q, const VecX& v) {
  finalize(m);
  check_state(m, q, v);
}

Data prepared(Model& m, const VecX& q, const VecX& v) {
  checked(m, q, v);
  return Data(m);
}

VecX zero_v(Model& m) {
  finalize(m);
  return VecX::Zero(m.nv);
}

py::dict frame_dict(const FrameState& f) {
  py::dict d;
  d["rotation"] = f.rotation;
  d["position"] = f.position;
  d["velocity"] = f.velocity;
  d["omega"] = f.omega;
  d["jacobian"] = MatX(f.jacobian);
  d["bias"] = VecX(f.bias);
  return d;
}

}  // namespace

void bind_dynamics(py::module_& m) {
  m.def("mass_matrix", [](Model& md, const VecX& q) {
          Data d = prepared(md, q, zero_v(md));
          return MatX(mass_matrix(md, d, q));
        },
        py::arg("model"), py::arg("q"), "Generalized mass matrix M(q) (nv x nv; SI units of each coordinate pair: kg, kg m, kg m^2).");
  m.def("bias_force", [](Model& md, const VecX& q, const VecX& v) {
          Data d = prepared(md, q, v);
          return VecX(bias_force(md, d, q, v));
        },
        py::arg("model"), py::arg("q"), py::arg("v"),
        "c(q, v) of M v_dot = c + f: Coriolis, centrifugal, elastic, damping, orbital and gravity terms.");
  m.def("forward_dynamics",
        [](Model& md, const VecX& q, const VecX& v, std::optional<VecX> f) {
          Data d = prepared(md, q, v);
          const VecX force = f ? *f : VecX::Zero(md.nv);
          if (force.size() != md.nv)
            throw std::invalid_argument("f has size " + std::to_string(force.size()) + ", expected nv = " + std::to_string(md.nv));
          if (!force.allFinite()) throw std::invalid_argument("f has a non-finite entry");
          return VecX(forward_dynamics(md, d, q, v, force));
        },
        py::arg("model"), py::arg("q"), py::arg("v"), py::arg("f") = py::none(), "v_dot = M^-1 (c + f); f is the applied generalized force (size nv: N, N m; default zero).");
  m.def("frame_state",
        [](Model& md, const VecX& q, const VecX& v, const FrameRef& frame) {
          Data d = prepared(md, q, v);
          forward_kinematics(md, d, q, v);
          FrameState fs;
          frame_kinematics(md, d, frame, q, v, fs);
          return frame_dict(fs);
        },
        py::arg("model"), py::arg("q"), py::arg("v"), py::arg("frame"),
        "Dict of a frame's rotation (3 x 3), position (m), velocity (m/s), omega (rad/s), 6 x nv Jacobian\n"
        "(rows: linear, angular; orbital axes) and bias acceleration (m/s^2, rad/s^2).");
  m.def("frame_jacobian",
        [](Model& md, const VecX& q, const FrameRef& frame) {
          Data d = prepared(md, q, zero_v(md));
          return MatX(frame_jacobian(md, d, q, frame));
        },
        py::arg("model"), py::arg("q"), py::arg("frame"), "6 x nv Jacobian of a frame (paper Eqs. 4-7).");
  m.def("body_states",
        [](Model& md, const VecX& q, const VecX& v) {
          Data d = prepared(md, q, v);
          forward_kinematics(md, d, q, v);
          py::list out;
          for (const FrameState& f : d.body) out.append(frame_dict(f));
          return out;
        },
        py::arg("model"), py::arg("q"), py::arg("v"), "Kinematics of every body frame (after its joint).");
  m.def("energies",
        [](Model& md, const VecX& q, const VecX& v) {
          Data d = prepared(md, q, v);
          const Energies e = energies(md, d, q, v);
          py::dict out;
          out["kinetic"] = e.kinetic;
          out["elastic"] = e.elastic;
          out["gravitational"] = e.gravitational;
          out["jacobi"] = e.jacobi;
          return out;
        },
        py::arg("model"), py::arg("q"), py::arg("v"),
        "Kinetic (relative to the orbital frame), elastic and gravitational energy and the Jacobi integral, J.");
  m.def("momentum",
        [](Model& md, const VecX& q, const VecX& v) {
          Data d = prepared(md, q, v);
          const Momentum h = momentum(md, d, q, v);
          return py::make_tuple(h.linear, h.angular);
        },
        py::arg("model"), py::arg("q"), py::arg("v"),
        "(linear kg m/s, angular about the orbital frame origin kg m^2/s) momentum of the motion relative to the orbital frame.");
  m.def("tip_deflection", [](Model& md, int body, const VecX& q) { checked(md, q, zero_v(md)); return tip_deflection(md, body, q); },
        py::arg("model"), py::arg("body"), py::arg("q"), "Tip deflection y, z (m) and twist (rad) of a flexible body in its root frame.");
  m.def("root_moment", [](Model& md, int body, const VecX& q) { checked(md, q, zero_v(md)); return root_moment(md, body, q); },
        py::arg("model"), py::arg("body"), py::arg("q"), "Root bending moments EI w''(0) (y, z) and torsion GJ phi'(0), N m.");
  m.def("base_pitch_roll_yaw", [](Model& md, const VecX& q) { checked(md, q, zero_v(md)); return base_pitch_roll_yaw(md, q); },
        py::arg("model"), py::arg("q"), "Base attitude relative to the orbital frame, R = Ry(pitch) Rx(roll) Rz(yaw), rad.");
  m.def("configuration_rate",
        [](Model& md, const VecX& q, const VecX& v) {
          checked(md, q, v);
          VecX qd;
          configuration_rate(md, q, v, qd);
          return qd;
        },
        py::arg("model"), py::arg("q"), py::arg("v"), "q_dot from v (quaternion rate from the body angular velocity).");
  m.def("integrate_configuration",
        [](Model& md, const VecX& q, const VecX& v, double dt) {
          checked(md, q, v);
          return integrate_configuration(md, q, v, dt);
        },
        py::arg("model"), py::arg("q"), py::arg("v"), py::arg("dt"), "q advanced by v dt (s) on the configuration manifold (the quaternion stays unit).");
}
