// Impact between two systems and the combined system after capture.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "postcapture/impact/impact.hpp"

namespace py = pybind11;
using namespace postcapture;

void bind_impact(py::module_& m) {
  py::enum_<ContactModel>(m, "ContactModel", "Constraint imposed at the contact during the impact.")
      .value("WELD", ContactModel::Weld, "6 rows: equal linear and angular velocity (rigid capture)")
      .value("POINT", ContactModel::Point, "3 rows: equal contact-point velocity, force impulse only (paper Eqs. 18-25)");

  py::class_<ImpactOptions>(m, "ImpactOptions", "Contact model, rigid/flexible impact per side, restitution.")
      .def(py::init([](ContactModel contact, bool flexible_chaser, bool flexible_payload, double restitution,
                       const Vec3& normal, double rank_tolerance) {
             return ImpactOptions{contact, flexible_chaser, flexible_payload, restitution, normal, rank_tolerance};
           }),
           py::arg("contact") = ContactModel::Weld, py::arg("flexible_chaser") = true, py::arg("flexible_payload") = true,
           py::arg("restitution") = -1.0, py::arg("normal") = Vec3::UnitX(), py::arg("rank_tolerance") = 1e-9,
           "See the attributes; the defaults are a plastic weld with both sides flexible.")
      .def_readwrite("contact", &ImpactOptions::contact, "Contact model (ContactModel) of a plastic capture.")
      .def_readwrite("flexible_chaser", &ImpactOptions::flexible_chaser,
                     "True: the chaser's elastic coordinates take part; False: held during the impact (rates unchanged).")
      .def_readwrite("flexible_payload", &ImpactOptions::flexible_payload, "As flexible_chaser, for the payload.")
      .def_readwrite("restitution", &ImpactOptions::restitution,
                     "Newton's restitution e in [0, 1] for a frictionless point contact along normal; < 0: plastic capture.")
      .def_readwrite("normal", &ImpactOptions::normal,
                     "Contact normal for restitution, orbital axes, from the chaser into the payload.")
      .def_readwrite("rank_tolerance", &ImpactOptions::rank_tolerance,
                     "Rank tolerance on the contact Jacobian's singular values, relative to the largest.");

  py::class_<ImpactBody>(m, "ImpactBody", "One side of an impact: model, state (q, v) and contact frame.")
      .def(py::init([](Model& model, const VecX& q, const VecX& v, const FrameRef& contact) {
             finalize(model);
             check_state(model, q, v);
             return ImpactBody{&model, q, v, contact};
           }),
           py::arg("model"), py::arg("q"), py::arg("v"), py::arg("contact"), py::keep_alive<1, 2>(),
           "model (finalized here; kept alive by this object), its state q (nq) and v (nv), the contact FrameRef.")
      .def_property_readonly("model", [](const ImpactBody& b) -> const Model& { return *b.model; },
                             py::return_value_policy::reference_internal, "The side's Model.")
      .def_readwrite("q", &ImpactBody::q, "Configuration (nq), both sides in the same orbital frame.")
      .def_readwrite("v", &ImpactBody::v, "Pre-impact generalized velocity (nv).")
      .def_readwrite("contact", &ImpactBody::contact, "Frame where this side is touched (FrameRef).");

  py::class_<ImpactResult>(m, "ImpactResult", "Post-impact velocities, contact impulse, energies and diagnostics.")
      .def_readonly("v_chaser", &ImpactResult::v_chaser, "Post-impact generalized velocity of the chaser (nv).")
      .def_readonly("v_payload", &ImpactResult::v_payload, "Post-impact generalized velocity of the payload (nv).")
      .def_readonly("impulse_force", &ImpactResult::impulse_force,
                    "Contact force impulse on the chaser at the contact point, orbital axes, N s.")
      .def_readonly("impulse_moment", &ImpactResult::impulse_moment,
                    "Contact moment impulse on the chaser, orbital axes, N m s (zero for point contact and restitution).")
      .def_readonly("kinetic_before", &ImpactResult::kinetic_before, "Kinetic energy of both systems before, J.")
      .def_readonly("kinetic_after", &ImpactResult::kinetic_after, "Kinetic energy of both systems after, J.")
      .def_readonly("constraint_rows", &ImpactResult::constraint_rows, "Rows of the contact constraint (weld 6, point 3).")
      .def_readonly("jacobian_rank", &ImpactResult::jacobian_rank,
                    "Rank of [J, -J_p] over the participating coordinates.")
      .def_readonly("chaser_rank", &ImpactResult::chaser_rank, "Rank of the chaser's contact Jacobian J.")
      .def_readonly("payload_rank", &ImpactResult::payload_rank, "Rank of the payload's contact Jacobian J_p.")
      .def_readonly("condition_number", &ImpactResult::condition_number,
                    "Condition number of the constraint-space (Delassus) matrix; of P (Eq. 9) or K (Eq. 23) for the paper forms.");

  py::class_<CapturedSystem>(m, "CapturedSystem", "The chaser with the payload attached, and its post-impact state.")
      .def_property_readonly("model", [](CapturedSystem& s) -> Model& { return s.model; },
                             py::return_value_policy::reference_internal,
                             "The combined Model (chaser bodies, then the payload's, its root welded to the contact body).")
      .def_readonly("q", &CapturedSystem::q, "Configuration of the combined system (nq).")
      .def_readonly("v", &CapturedSystem::v, "Post-impact generalized velocity of the combined system (nv).")
      .def_readonly("first_payload_body", &CapturedSystem::first_payload_body,
                    "Index in model.bodies of the payload's first body.");

  m.def("solve_impact", &solve_impact, py::arg("chaser"), py::arg("payload"), py::arg("options") = ImpactOptions{},
        "Plastic (or restitution) impact by one KKT solve; raises ValueError for a rank-deficient contact.");
  m.def("solve_impact_paper_eq16", &solve_impact_paper_eq16, py::arg("chaser"), py::arg("payload"),
        "The paper's Eqs. 14-17 (weld; needs exactly 6 independent payload coordinates).");
  m.def("solve_impact_paper_eq21", &solve_impact_paper_eq21, py::arg("chaser"), py::arg("payload"),
        "The paper's Eqs. 21-25 (point contact, single free rigid payload).");
  m.def("capture", &capture, py::arg("chaser"), py::arg("payload"), py::arg("impact"),
        "Combined model (payload root welded to the chaser's contact body) and its post-impact q, v.");
}
