// Impact between two systems and the combined system after capture.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "postcapture/impact.hpp"

namespace py = pybind11;
using namespace postcapture;

void bind_impact(py::module_& m) {
  py::enum_<ContactModel>(m, "ContactModel")
      .value("WELD", ContactModel::Weld, "6 rows: equal linear and angular velocity (rigid capture)")
      .value("POINT", ContactModel::Point, "3 rows: equal contact-point velocity, force impulse only (paper Eqs. 18-25)");

  py::class_<ImpactOptions>(m, "ImpactOptions", "Contact model, rigid/flexible impact per side, restitution.")
      .def(py::init([](ContactModel contact, bool flexible_chaser, bool flexible_payload, double restitution,
                       const Vec3& normal, double rank_tolerance) {
             return ImpactOptions{contact, flexible_chaser, flexible_payload, restitution, normal, rank_tolerance};
           }),
           py::arg("contact") = ContactModel::Weld, py::arg("flexible_chaser") = true, py::arg("flexible_payload") = true,
           py::arg("restitution") = -1.0, py::arg("normal") = Vec3::UnitX(), py::arg("rank_tolerance") = 1e-9)
      .def_readwrite("contact", &ImpactOptions::contact)
      .def_readwrite("flexible_chaser", &ImpactOptions::flexible_chaser)
      .def_readwrite("flexible_payload", &ImpactOptions::flexible_payload)
      .def_readwrite("restitution", &ImpactOptions::restitution)
      .def_readwrite("normal", &ImpactOptions::normal)
      .def_readwrite("rank_tolerance", &ImpactOptions::rank_tolerance);

  py::class_<ImpactBody>(m, "ImpactBody", "One side of an impact: model, state (q, v) and contact frame.")
      .def(py::init([](Model& model, const VecX& q, const VecX& v, const FrameRef& contact) {
             finalize(model);
             check_state(model, q, v);
             return ImpactBody{&model, q, v, contact};
           }),
           py::arg("model"), py::arg("q"), py::arg("v"), py::arg("contact"), py::keep_alive<1, 2>())
      .def_property_readonly("model", [](const ImpactBody& b) -> const Model& { return *b.model; },
                             py::return_value_policy::reference)
      .def_readwrite("q", &ImpactBody::q)
      .def_readwrite("v", &ImpactBody::v)
      .def_readwrite("contact", &ImpactBody::contact);

  py::class_<ImpactResult>(m, "ImpactResult", "Post-impact velocities, contact impulse, energies and diagnostics.")
      .def_readonly("v_chaser", &ImpactResult::v_chaser)
      .def_readonly("v_payload", &ImpactResult::v_payload)
      .def_readonly("impulse_force", &ImpactResult::impulse_force)
      .def_readonly("impulse_moment", &ImpactResult::impulse_moment)
      .def_readonly("kinetic_before", &ImpactResult::kinetic_before)
      .def_readonly("kinetic_after", &ImpactResult::kinetic_after)
      .def_readonly("constraint_rows", &ImpactResult::constraint_rows)
      .def_readonly("jacobian_rank", &ImpactResult::jacobian_rank)
      .def_readonly("chaser_rank", &ImpactResult::chaser_rank)
      .def_readonly("payload_rank", &ImpactResult::payload_rank)
      .def_readonly("condition_number", &ImpactResult::condition_number);

  py::class_<CapturedSystem>(m, "CapturedSystem", "The chaser with the payload attached, and its post-impact state.")
      .def_property_readonly("model", [](CapturedSystem& s) -> Model& { return s.model; },
                             py::return_value_policy::reference_internal)
      .def_readonly("q", &CapturedSystem::q)
      .def_readonly("v", &CapturedSystem::v)
      .def_readonly("first_payload_body", &CapturedSystem::first_payload_body);

  m.def("solve_impact", &solve_impact, py::arg("chaser"), py::arg("payload"), py::arg("options") = ImpactOptions{},
        "Plastic (or restitution) impact by one KKT solve; raises ValueError for a rank-deficient contact.");
  m.def("solve_impact_paper_eq16", &solve_impact_paper_eq16, py::arg("chaser"), py::arg("payload"),
        "The paper's Eqs. 14-17 (weld; needs exactly 6 independent payload coordinates).");
  m.def("solve_impact_paper_eq21", &solve_impact_paper_eq21, py::arg("chaser"), py::arg("payload"),
        "The paper's Eqs. 21-25 (point contact, single free rigid payload).");
  m.def("capture", &capture, py::arg("chaser"), py::arg("payload"), py::arg("impact"),
        "Combined model (payload root welded to the chaser's contact body) and its post-impact q, v.");
}
