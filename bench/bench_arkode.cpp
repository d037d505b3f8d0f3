// SUNDIALS ARKODE against the shipped CVODE Adams on 60 s of the scenario-1 arm
// after the hard capture, with 1 and 4 in-plane modes per link: ARKStep's explicit
// Runge-Kutta methods of order 4, 5 and 8, and its IMEX additive Runge-Kutta
// method with the elastic and damping forces implicit (f_I = [0; M^-1 (-K eta -
// C eta_dot)], dense Newton with difference-quotient Jacobians), the rest
// explicit. Each at a ladder of tolerances (atol = rtol/100); CPU time (best of
// the interleaved repetitions), steps, right-hand sides and the largest
// joint-angle error against an rtol 1e-12 BDF run; then per method the cheapest
// run within 1e-6 rad and its cost with 4 modes against 1.
//
//   bench_arkode [SCENARIO_DIR] [repetitions]
#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "captured_arm.hpp"
#include "solver/dense_lu_solver.hpp"
#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "solver/sundials_kernels.hpp"

using namespace postcapture;
using namespace bench;

namespace {

constexpr double kJointTolerance = 1e-6;
constexpr double kQuaternionPull = 1.0;  // as the package's CVODE right-hand side

struct Candidate {  // an integrator compared, and its tolerances
  std::string name;
  int order;  // explicit methods; 0: IMEX (ARKStep's default, order 4)
  std::vector<double> tolerances;
};

struct Result {
  double cpu = 1e300, error = 0.0;
  long steps = 0, rhs = 0;
};

// The right-hand sides: the whole dynamics, or split into the elastic and damping
// forces (implicit) and the rest (explicit).
struct Split {
  const Model& model;
  Data data;
  VecX q, v, qdot, force;
  long calls = 0;
  explicit Split(const Model& m) : model(m), data(m), q(m.nq), v(m.nv), qdot(m.nq), force(m.nv) {}

  void load(N_Vector y) {
    q = Eigen::Map<const VecX>(N_VGetArrayPointer(y), model.nq);
    v = Eigen::Map<const VecX>(N_VGetArrayPointer(y) + model.nq, model.nv);
  }
  // The modal elastic and damping forces at (q, v) into `force`, zero elsewhere.
  void elastic_force() {
    force.setZero();
    for (size_t i = 0; i < model.bodies.size(); ++i) {
      const Body& b = model.bodies[i];
      if (!b.flexible || model.welded[i]) continue;
      const BeamDiscretization& d = model.beams[i];
      force.segment(b.idx_modes_v, b.n_modes) = -d.stiffness * q.segment(b.idx_modes_q, b.n_modes) -
                                                d.damping * v.segment(b.idx_modes_v, b.n_modes);
    }
  }
  // q_dot and v_dot of the whole dynamics, or (without_elastic) of all but the
  // elastic and damping forces.
  void dynamics(N_Vector y, N_Vector ydot, bool without_elastic) {
    ++calls;
    load(y);
    configuration_rate(model, q, v, qdot, kQuaternionPull);
    normalize_configuration(model, q);
    if (without_elastic) {
      elastic_force();
      force = -force;
    } else {
      force.setZero();
    }
    Eigen::Map<VecX>(N_VGetArrayPointer(ydot), model.nq) = qdot;
    Eigen::Map<VecX>(N_VGetArrayPointer(ydot) + model.nq, model.nv) = forward_dynamics(model, data, q, v, force);
  }
  void elastic(N_Vector y, N_Vector ydot) {
    ++calls;
    load(y);
    normalize_configuration(model, q);
    elastic_force();
    Eigen::Map<VecX>(N_VGetArrayPointer(ydot), model.nq).setZero();
    Eigen::Map<VecX>(N_VGetArrayPointer(ydot) + model.nq, model.nv) = mass_matrix(model, data, q).llt().solve(force);
  }
};

int whole(double, N_Vector y, N_Vector ydot, void* s) {
  static_cast<Split*>(s)->dynamics(y, ydot, false);
  return 0;
}
int explicit_part(double, N_Vector y, N_Vector ydot, void* s) {
  static_cast<Split*>(s)->dynamics(y, ydot, true);
  return 0;
}
int implicit_part(double, N_Vector y, N_Vector ydot, void* s) {
  static_cast<Split*>(s)->elastic(y, ydot);
  return 0;
}

Result run_cvode(const Arm& arm, double rtol) {
  IntegratorOptions o;
  o.rtol = rtol;
  o.atol = 1e-2 * rtol;
  const double t0 = cpu_seconds();
  const Trajectory tr = simulate(arm.system.model, arm.system.q, arm.system.v, output_times(), o);
  Result r;
  r.cpu = cpu_seconds() - t0;
  r.error = (joint_angles(arm, tr) - arm.reference).cwiseAbs().maxCoeff();
  r.steps = tr.stats.steps;
  r.rhs = tr.stats.rhs + tr.stats.rhs_jacobian;
  return r;
}

Result run_arkode(const Arm& arm, const Candidate& m, double rtol) {
  const Model& model = arm.system.model;
  const VecX& t = output_times();
  const int n = model.nq + model.nv;
  const bool imex = m.order == 0;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(n, ctx);
  postcapture::detail::use_compiled_kernels(y);  // as simulate() gives CVODE
  Eigen::Map<VecX>(N_VGetArrayPointer(y), model.nq) = arm.system.q;
  Eigen::Map<VecX>(N_VGetArrayPointer(y) + model.nq, model.nv) = arm.system.v;
  Split split(model);
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  const double t0 = cpu_seconds();
  void* mem = imex ? ARKStepCreate(explicit_part, implicit_part, t[0], y, ctx) : ARKStepCreate(whole, nullptr, t[0], y, ctx);
  ARKStepSetUserData(mem, &split);
  ARKStepSStolerances(mem, rtol, 1e-2 * rtol);
  ARKStepSetMaxNumSteps(mem, 1000000);
  if (imex) {
    a = SUNDenseMatrix(n, n, ctx);
    postcapture::detail::use_compiled_kernels(a);
    ls = postcapture::detail::dense_lu_solver(n, ctx);
    ARKStepSetLinearSolver(mem, ls, a);
  } else {
    ARKStepSetOrder(mem, m.order);
  }
  Result r;
  MatX angles(t.size(), arm.joints.size());
  for (size_t j = 0; j < arm.joints.size(); ++j) angles(0, j) = arm.system.q[arm.joints[j]];
  double reached = t[0];
  for (int k = 1; k < t.size(); ++k) {
    if (ARKStepEvolve(mem, t[k], y, &reached, ARK_NORMAL) < 0) {
      std::fprintf(stderr, "%s failed at t = %g s\n", m.name.c_str(), reached);
      std::exit(1);
    }
    for (size_t j = 0; j < arm.joints.size(); ++j) angles(k, j) = N_VGetArrayPointer(y)[arm.joints[j]];
  }
  r.cpu = cpu_seconds() - t0;
  r.error = (angles - arm.reference).cwiseAbs().maxCoeff();
  ARKStepGetNumSteps(mem, &r.steps);
  r.rhs = split.calls;
  ARKStepFree(&mem);
  if (ls) SUNLinSolFree(ls);
  if (a) SUNMatDestroy(a);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = arguments(argc, argv);
  std::vector<Arm> arms{captured_arm("scenario 1", args.scenario1, 1), captured_arm("scenario 1", args.scenario1, 4)};
  for (Arm& a : arms) set_reference(a);
  // ARKODE's error estimates are the more cautious: the same joint-angle error
  // comes at looser tolerances than CVODE's.
  const std::vector<double> ladder{1e-4, 1e-5, 1e-6, 1e-7};
  const std::vector<Candidate> candidates{{"cvode-adams", -1, {1e-6, 1e-7, 1e-8}},
                                        {"arkode-erk4", 4, ladder},
                                        {"arkode-erk5", 5, ladder},
                                        {"arkode-erk8", 8, ladder},
                                        {"arkode-imex", 0, ladder}};
  // results[m][k][a]: best CPU time of the repetitions, interleaved over everything.
  std::vector<std::vector<std::vector<Result>>> results;
  for (const Candidate& m : candidates)
    results.emplace_back(m.tolerances.size(), std::vector<Result>(arms.size()));
  for (int rep = 0; rep < args.repetitions; ++rep)
    for (size_t m = 0; m < candidates.size(); ++m)
      for (size_t k = 0; k < candidates[m].tolerances.size(); ++k)
        for (size_t a = 0; a < arms.size(); ++a) {
          const double rtol = candidates[m].tolerances[k];
          const Result r = candidates[m].order < 0 ? run_cvode(arms[a], rtol) : run_arkode(arms[a], candidates[m], rtol);
          if (r.cpu < results[m][k][a].cpu) results[m][k][a] = r;
        }
  std::printf("60 s of the scenario-1 arm after the hard capture; joint-angle error against rtol 1e-12 (BDF),\n"
              "atol = rtol/100, CPU time best of %d interleaved runs; imex: elastic and damping forces implicit\n\n",
              args.repetitions);
  std::printf("%-12s %6s %5s %9s %7s %7s %9s\n", "integrator", "rtol", "modes", "cpu ms", "steps", "rhs", "error rad");
  for (size_t m = 0; m < candidates.size(); ++m)
    for (size_t k = 0; k < candidates[m].tolerances.size(); ++k)
      for (size_t a = 0; a < arms.size(); ++a) {
        const Result& r = results[m][k][a];
        std::printf("%-12s %6.0e %5d %9.2f %7ld %7ld %9.1e%s\n", candidates[m].name.c_str(), candidates[m].tolerances[k],
                    arms[a].modes, 1e3 * r.cpu, r.steps, r.rhs, r.error, r.error > kJointTolerance ? "  *" : "");
      }
  std::printf("\n* joint-angle error above %.0e rad\n\n", kJointTolerance);
  std::printf("cheapest run within %.0e rad per mode count, and 4 modes against 1:\n", kJointTolerance);
  const double adams_4 = [&] {
    double best = 1e300;
    for (const auto& k : results[0])
      if (k[1].error <= kJointTolerance) best = std::min(best, k[1].cpu);
    return best;
  }();
  for (size_t m = 0; m < candidates.size(); ++m) {
    Result best[2];
    for (const auto& k : results[m])
      for (size_t a = 0; a < arms.size(); ++a)
        if (k[a].error <= kJointTolerance && k[a].cpu < best[a].cpu) best[a] = k[a];
    if (best[0].cpu == 1e300 || best[1].cpu == 1e300) {
      std::printf("%-12s no tolerance of the ladder within %.0e rad\n", candidates[m].name.c_str(), kJointTolerance);
      continue;
    }
    std::printf("%-12s 1 mode %8.2f ms, 4 modes %8.2f ms: x%.2f; 4 modes against cvode-adams x%.2f\n",
                candidates[m].name.c_str(), 1e3 * best[0].cpu, 1e3 * best[1].cpu, best[1].cpu / best[0].cpu,
                best[1].cpu / adams_4);
  }
  return 0;
}
