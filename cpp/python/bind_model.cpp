// Model description and builder.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "postcapture/model.hpp"

namespace py = pybind11;
using namespace postcapture;

namespace {
// Pickled state of the builder's value types: their fields in declaration order.
py::tuple rigid_state(const RigidProperties& r) { return py::make_tuple(r.mass, r.com, r.inertia); }
RigidProperties rigid_from(const py::tuple& t) {
  return {t[0].cast<double>(), t[1].cast<Vec3>(), t[2].cast<Mat3>()};
}
py::tuple beam_state(const BeamProperties& b) {
  return py::make_tuple(b.length, b.mass, b.ei_y, b.ei_z, b.gj, b.polar_inertia, b.modes_y, b.modes_z,
                        b.modes_torsion, b.damping_ratio, b.tip_mass, b.tip_inertia, b.geometric_stiffening);
}
BeamProperties beam_from(const py::tuple& t) {
  BeamProperties b;
  b.length = t[0].cast<double>(), b.mass = t[1].cast<double>(), b.ei_y = t[2].cast<double>();
  b.ei_z = t[3].cast<double>(), b.gj = t[4].cast<double>(), b.polar_inertia = t[5].cast<double>();
  b.modes_y = t[6].cast<int>(), b.modes_z = t[7].cast<int>(), b.modes_torsion = t[8].cast<int>();
  b.damping_ratio = t[9].cast<double>(), b.tip_mass = t[10].cast<double>(), b.tip_inertia = t[11].cast<Mat3>();
  b.geometric_stiffening = t[12].cast<bool>();
  return b;
}
py::tuple frame_state(const FrameRef& f) { return py::make_tuple(f.body, f.station, f.offset, f.rotation); }
FrameRef frame_from(const py::tuple& t) {
  return {t[0].cast<int>(), t[1].cast<double>(), t[2].cast<Vec3>(), t[3].cast<Mat3>()};
}

// A model pickles as its orbit and bodies and is rebuilt through the builder, so
// that an unpickled model is validated and finalized like the original.
py::tuple model_state(const Model& md) {
  py::list bodies;
  for (const Body& b : md.bodies)
    bodies.append(py::make_tuple(b.name, static_cast<int>(b.joint), b.axis, frame_state(b.mount), b.flexible,
                                 rigid_state(b.rigid), beam_state(b.beam)));
  return py::make_tuple(md.orbit.rate, md.orbit.radius, bodies, md.finalized);
}
Model model_from(const py::tuple& t) {
  Model md;
  for (const py::handle h : t[2].cast<py::list>()) {
    const py::tuple b = h.cast<py::tuple>();
    const auto name = b[0].cast<std::string>();
    const auto joint = static_cast<JointType>(b[1].cast<int>());
    const FrameRef mount = frame_from(b[3].cast<py::tuple>());
    if (md.bodies.empty()) add_root(md, name, joint, rigid_from(b[5].cast<py::tuple>()));
    else if (b[4].cast<bool>()) add_beam(md, name, mount, joint, b[2].cast<Vec3>(), beam_from(b[6].cast<py::tuple>()));
    else add_rigid_body(md, name, mount, joint, b[2].cast<Vec3>(), rigid_from(b[5].cast<py::tuple>()));
  }
  set_orbit(md, {t[0].cast<double>(), t[1].cast<double>()});
  if (t[3].cast<bool>()) finalize(md);
  return md;
}
}  // namespace

void bind_model(py::module_& m) {
  py::enum_<JointType>(m, "JointType")
      .value("FREE", JointType::Free)
      .value("REVOLUTE", JointType::Revolute)
      .value("FIXED", JointType::Fixed);

  py::class_<RigidProperties>(m, "RigidProperties", "Mass, centre of mass and inertia (about the centre of mass) in the body frame.")
      .def(py::init([](double mass, const Vec3& com, const Mat3& inertia) { return RigidProperties{mass, com, inertia}; }),
           py::arg("mass"), py::arg("com") = Vec3::Zero(), py::arg("inertia"))
      .def_readwrite("mass", &RigidProperties::mass)
      .def_readwrite("com", &RigidProperties::com)
      .def_readwrite("inertia", &RigidProperties::inertia)
      .def(py::pickle(&rigid_state, &rigid_from));

  py::class_<BeamProperties>(m, "BeamProperties",
                             "Uniform Euler-Bernoulli beam along local +x, clamped at the body frame origin.")
      .def(py::init<>())
      .def_readwrite("length", &BeamProperties::length)
      .def_readwrite("mass", &BeamProperties::mass)
      .def_readwrite("ei_y", &BeamProperties::ei_y)
      .def_readwrite("ei_z", &BeamProperties::ei_z)
      .def_readwrite("gj", &BeamProperties::gj)
      .def_readwrite("polar_inertia", &BeamProperties::polar_inertia)
      .def_readwrite("modes_y", &BeamProperties::modes_y)
      .def_readwrite("modes_z", &BeamProperties::modes_z)
      .def_readwrite("modes_torsion", &BeamProperties::modes_torsion)
      .def_readwrite("damping_ratio", &BeamProperties::damping_ratio)
      .def_readwrite("tip_mass", &BeamProperties::tip_mass)
      .def_readwrite("tip_inertia", &BeamProperties::tip_inertia)
      .def_readwrite("geometric_stiffening", &BeamProperties::geometric_stiffening,
                     "Foreshortening in the kinematics (tension and spin stiffen the beam); False: the paper's linear beam.")
      .def(py::pickle(&beam_state, &beam_from));

  py::class_<FrameRef>(m, "FrameRef", "A frame on a body: at `station` along a beam (deformed), then offset/rotation.")
      .def(py::init([](int body, double station, const Vec3& offset, const Mat3& rotation) {
             return FrameRef{body, station, offset, rotation};
           }),
           py::arg("body"), py::arg("station") = 0.0, py::arg("offset") = Vec3::Zero(),
           py::arg("rotation") = Mat3::Identity())
      .def_readwrite("body", &FrameRef::body)
      .def_readwrite("station", &FrameRef::station)
      .def_readwrite("offset", &FrameRef::offset)
      .def_readwrite("rotation", &FrameRef::rotation)
      .def(py::pickle(&frame_state, &frame_from));

  py::class_<Orbit>(m, "Orbit", "Circular reference orbit: rate (rad/s, 0 = free space) and radius (m).")
      .def(py::init([](double rate, double radius) { return Orbit{rate, radius}; }), py::arg("rate") = 0.0,
           py::arg("radius") = 6.778e6)
      .def_readwrite("rate", &Orbit::rate)
      .def_readwrite("radius", &Orbit::radius)
      .def_property_readonly("mu", &Orbit::mu)
      .def(py::pickle([](const Orbit& o) { return py::make_tuple(o.rate, o.radius); },
                      [](const py::tuple& t) { return Orbit{t[0].cast<double>(), t[1].cast<double>()}; }));

  py::class_<Body>(m, "Body")
      .def_readonly("name", &Body::name)
      .def_readonly("parent", &Body::parent)
      .def_readonly("joint", &Body::joint)
      .def_readonly("axis", &Body::axis)
      .def_readonly("mount", &Body::mount)
      .def_readonly("flexible", &Body::flexible)
      .def_readonly("rigid", &Body::rigid)
      .def_readonly("beam", &Body::beam)
      .def_readonly("idx_q", &Body::idx_q)
      .def_readonly("idx_v", &Body::idx_v)
      .def_readonly("idx_modes_q", &Body::idx_modes_q)
      .def_readonly("idx_modes_v", &Body::idx_modes_v)
      .def_readonly("n_modes", &Body::n_modes);

  py::class_<Model>(m, "Model", "Constant description of the multibody system. Pickles as its orbit and bodies.")
      .def(py::init<>())
      .def_property_readonly("bodies", [](const Model& md) { return md.bodies; })
      .def_readonly("orbit", &Model::orbit)
      .def_property_readonly("nq", [](Model& md) { finalize(md); return md.nq; })
      .def_property_readonly("nv", [](Model& md) { finalize(md); return md.nv; })
      .def("body_index", &Model::body_index, py::arg("name"))
      .def("finalize", [](Model& md) { finalize(md); })
      .def("neutral_configuration", [](Model& md) { finalize(md); return neutral_configuration(md); })
      .def("total_mass", [](const Model& md) { return total_mass(md); })
      .def("add_root", &add_root, py::arg("name"), py::arg("joint"), py::arg("rigid"))
      .def("add_rigid_body", &add_rigid_body, py::arg("name"), py::arg("mount"), py::arg("joint"), py::arg("axis"),
           py::arg("rigid"))
      .def("add_beam", &add_beam, py::arg("name"), py::arg("mount"), py::arg("joint"), py::arg("axis"), py::arg("beam"))
      .def("set_orbit", &set_orbit, py::arg("orbit"))
      .def(py::pickle(&model_state, &model_from));
}
