// Time integration and time histories; the GIL is released while C++ integrates.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "postcapture/algorithm/energy.hpp"
#include "postcapture/study/envelope.hpp"
#include "postcapture/study/extremes.hpp"
#include "postcapture/study/history.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/study/output_schema.hpp"
#include "postcapture/study/pipeline.hpp"
#include "postcapture/study/run_files.hpp"

namespace py = pybind11;
using namespace postcapture;

// (name, unit, meaning) of each output column (bind_scenario.cpp).
std::vector<std::tuple<std::string, std::string, std::string>> field_tuples(const std::vector<OutputField>& fields);

namespace {
// A trajectory of md from the binding's arrays, md finalized; ValueError on mismatched shapes.
Trajectory checked_trajectory(const char* who, Model& md, const VecX& t, const MatX& q, const MatX& v) {
  finalize(md);
  if (q.rows() != t.size() || v.rows() != t.size() || q.cols() != md.nq || v.cols() != md.nv)
    throw std::invalid_argument(std::string(who) + ": expected q (len(t) x nq) and v (len(t) x nv)");
  return Trajectory{t, q, v};
}

}  // namespace

void bind_integrate(py::module_& m) {
  py::enum_<Integrator>(m, "Integrator", "Time integrator (integrator_name gives its command-line name).")
      .value("CVODE_ADAMS", Integrator::CvodeAdams, "SUNDIALS CVODE, variable-order Adams-Moulton, variable step (cvode-adams)")
      .value("CVODE_BDF", Integrator::CvodeBdf, "SUNDIALS CVODE, backward differentiation formulas, variable step (cvode-bdf)")
      .value("RK4", Integrator::RK4, "classical fourth-order Runge-Kutta, fixed step (rk4)");

  py::enum_<NewtonJacobian>(m, "NewtonJacobian",
                            "Jacobian of CVODE's Newton iterations (simulation.newton_jacobian in a scenario file).")
      .value("ELASTIC", NewtonJacobian::Elastic,
             "the beams' stiffness and damping and an applied force law's derivatives through the mass matrix, "
             "M^-1 (-K + df/dq, -C + df/dv) in the v_dot rows (the default)")
      .value("DIFFERENCE_QUOTIENT", NewtonJacobian::DifferenceQuotient,
             "CVODE's difference quotients of the whole right-hand side")
      .value("STRUCTURED", NewtonJacobian::Structured,
             "central differences using the structure of M v_dot = c + f");

  py::class_<IntegratorOptions>(m, "IntegratorOptions", "Integrator and its tolerances or step.")
      .def(py::init([](Integrator integrator, double rtol, double atol, double max_step, double step, long max_steps,
                       NewtonJacobian newton_jacobian) {
             return IntegratorOptions{integrator, rtol, atol, max_step, step, max_steps, newton_jacobian};
           }),
           py::arg("integrator") = Integrator::CvodeAdams, py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10,
           py::arg("max_step") = 0.0, py::arg("step") = 1e-3, py::arg("max_steps") = 500000,
           py::arg("newton_jacobian") = NewtonJacobian::Elastic, "See the attributes.")
      .def_readwrite("integrator", &IntegratorOptions::integrator, "The integrator (Integrator).")
      .def_readwrite("rtol", &IntegratorOptions::rtol, "CVODE relative tolerance.")
      .def_readwrite("atol", &IntegratorOptions::atol, "CVODE absolute tolerance (in the units of each coordinate of q and v).")
      .def_readwrite("max_step", &IntegratorOptions::max_step, "Largest CVODE step, s; 0: no limit.")
      .def_readwrite("step", &IntegratorOptions::step, "RK4 step, s.")
      .def_readwrite("max_steps", &IntegratorOptions::max_steps, "Most CVODE steps between two output times.")
      .def_readwrite("newton_jacobian", &IntegratorOptions::newton_jacobian, "CVODE's Newton Jacobian (NewtonJacobian).");

  py::class_<SolverStats>(m, "SolverStats", "What an integration took: CVODE's counters, or RK4's steps.")
      .def_readonly("steps", &SolverStats::steps, "Steps taken.")
      .def_readonly("rhs", &SolverStats::rhs, "Right-hand sides (forward dynamics) asked by the method (RK4: 4 a step).")
      .def_readonly("rhs_jacobian", &SolverStats::rhs_jacobian,
                    "Right-hand sides of CVODE's difference-quotient Jacobians.")
      .def_readonly("jacobians", &SolverStats::jacobians, "Newton Jacobian evaluations.")
      .def_readonly("jacobian_passes", &SolverStats::jacobian_passes,
                    "Mass-matrix and bias evaluations of the elastic and structured Jacobians.")
      .def_readonly("newton_iterations", &SolverStats::newton_iterations, "Newton iterations.")
      .def_readonly("convergence_failures", &SolverStats::convergence_failures, "Newton convergence failures.")
      .def_readonly("error_test_failures", &SolverStats::error_test_failures, "Local error test failures.");

  static py::exception<IntegrationError> integration_error(m, "IntegrationError", PyExc_RuntimeError);
  integration_error.doc() = "The integrator failed (CVODE error, step limit, non-finite state); a RuntimeError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IntegrationError& e) {
      py::set_error(integration_error, e.what());
    }
  });

  m.attr("MAX_JOINT_TURNS") = kMaxJointTurns;
  m.attr("ROWS_MAX") = static_cast<long>(IntegratorLimits::rows_max);

  m.def("simulate",
        [](Model& md, const VecX& q0, const VecX& v0, const VecX& t_out, const IntegratorOptions& options,
           std::optional<py::function> force, std::optional<py::function> progress) {
          finalize(md);
          ForceLaw law;
          if (force) {
            // A Python force law runs with the GIL; its result is checked for size and finiteness.
            law = [fn = *force, &md](double t, const VecX& q, const VecX& v, VecX& f) {
              py::gil_scoped_acquire gil;
              const VecX out = fn(t, q, v).cast<VecX>();
              if (out.size() != md.nv)
                throw std::invalid_argument("force law returned size " + std::to_string(out.size()) + ", expected nv = " + std::to_string(md.nv));
              if (!out.allFinite()) throw std::invalid_argument("force law returned a non-finite value at t = " + std::to_string(t));
              f = out;
            };
          }
          std::function<void(double)> report;
          if (progress) report = [fn = *progress](double x) { py::gil_scoped_acquire gil; fn(x); };
          // The envelope's warnings from every step the integrator takes, as a run's.
          ExtremesTracker tracker(md, VecX());
          const VecX none;
          Trajectory tr;
          {
            py::gil_scoped_release release;
            tr = simulate(md, q0, v0, t_out, options, law, report,
                          [&](double t, const VecX& q, const VecX& v) { tracker.observe(t, q, v, none); });
          }
          Data data(md);
          const double kinetic0 = energies(md, data, q0, v0).kinetic;
          return py::make_tuple(tr.t, tr.q, tr.v, tr.stats,
                                envelope_warnings(md, tracker.result(), static_cast<bool>(law), kinetic0));
        },
        py::arg("model"), py::arg("q0"), py::arg("v0"), py::arg("t_out"), py::arg("options") = IntegratorOptions{},
        py::arg("force") = py::none(), py::arg("progress") = py::none(),
        "Integrate from (t_out[0], q0, v0); returns (t, q, v, stats, warnings): one row per output time,\n"
        "the SolverStats of the integration and where the motion left the model's validity envelope.\n"

        "force(t, q, v) -> f (size nv) is optional; progress(fraction) is called after each output.");

  m.def("derive_history",
        [](Model& md, const VecX& t, const MatX& q, const MatX& v, const std::optional<MatX>& f) {
          const History h = derive_history(md, checked_trajectory("derive_history", md, t, q, v), f.value_or(MatX()));
          py::dict d;
          d["kinetic"] = h.kinetic;
          d["elastic"] = h.elastic;
          d["gravitational"] = h.gravitational;
          d["jacobi"] = h.jacobi;
          d["linear_momentum"] = h.linear_momentum;
          d["angular_momentum"] = h.angular_momentum;
          d["attitude"] = h.attitude;
          d["flexible_bodies"] = h.flexible_bodies;
          d["tip_deflection"] = h.tip_deflection;
          d["root_moment"] = h.root_moment;
          d["section_root"] = h.section_root;
          d["span_peak"] = h.span_peak;
          return d;
        },
        py::arg("model"), py::arg("t"), py::arg("q"), py::arg("v"), py::arg("f") = py::none(),
        "Energies, momenta, base attitude, tip deflections, modal root moments and section loads along a\n"
        "trajectory; f (N x nv) holds the generalized forces applied at the output times, which the section\n"
        "loads' accelerations need (None: no applied forces).");
  m.def("history_table",
        [](Model& md, const VecX& t, const MatX& q, const MatX& v, const std::optional<MatX>& f) {
          const Trajectory tr = checked_trajectory("history_table", md, t, q, v);
          const History h = derive_history(md, tr, f.value_or(MatX()));
          return py::make_tuple(field_tuples(history_fields(md, h)), history_table(tr, h));
        },
        py::arg("model"), py::arg("t"), py::arg("q"), py::arg("v"), py::arg("f") = py::none(),
        "The histories of a trajectory as (fields, table): (name, unit, meaning) of each column and the values, one "
        "row per output time. The columns of a run's CSV without its joint and torque columns (same names, units "
        "and order: t, pitch, roll, yaw, tip_*, moment_*, torsion_*, section_*, span_*, energies, p_*, h_*); f as "
        "for derive_history.");
}
