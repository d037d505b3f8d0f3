#include "postcapture/solver/integrate.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <exception>
#include <memory>
#include <sstream>
#include <type_traits>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/algorithm/natural_frequencies.hpp"
#include "postcapture/solver/state_jacobian.hpp"
#include "solver/dense_lu_solver.hpp"
#include "solver/sundials_kernels.hpp"

namespace postcapture {

namespace {

std::string describe(double t, const std::string& reason) {
  std::ostringstream os;
  os.precision(10);
  os << "integration failed at t = " << t << " s: " << reason;
  return os.str();
}

// Drift of |quat| is pulled back at this rate (1/s) inside CVODE's right-hand side;
// outputs are renormalized exactly. The pull-back adds an eigenvalue of -2 x this
// rate to the system (the dynamics read the normalized quaternion, so nothing else
// depends on |quat|): at 10/s that -20 was the fastest eigenvalue of the scenario-1
// arm (its bending modes sit near 4-5 rad/s) and bounded the Adams steps; at 1/s
// the drift, at the level of the tolerances, is still pulled back within seconds,
// and a 100 s scenario-1 run takes about a fifth fewer steps.
constexpr double kQuaternionStabilization = 1.0;

// With a force law, its work W is a state of CVODE's beside q and v (W' = f . v,
// zero Newton row and column: nothing depends on W), left out of the error test
// as CVODES leaves quadratures, so that it follows the steps the motion takes:
// its absolute tolerance makes its weight nil, and the motion's tolerances are
// scaled by sqrt(n / (n + 1)) so that CVODE's RMS norm over n + 1 components is
// the motion's own over n.
constexpr double kWorkAtol = 1e100;

// The applied forces at (t, q, v) into f and the accelerations they cause: both
// from the closed-loop law if there is one, else the force law's f (if any) and
// a forward dynamics.
const VecX& applied_dynamics(const Model& model, Data& data, const ForceLaw& force, const ClosedLoopLaw* closed_loop,
                             double t, const VecX& q, const VecX& v, VecX& f, VecX& v_dot) {
  f.setZero();
  if (closed_loop) {
    (*closed_loop)(t, q, v, f, v_dot);
    return v_dot;
  }
  if (force) force(t, q, v, f);
  return forward_dynamics(model, data, q, v, f);
}

struct Rhs {
  const Model& model;
  const ForceLaw& force;
  const ClosedLoopLaw* closed_loop;  // if set, the accelerations come with `force`'s f from it
  const int n_motion;  // nq + nv; the work, with a force law, follows
  const int n_state;   // CVODE's state: the motion, and the work with a force law
  const StopEvents& stop;
  VecX g;              // the stop events' values
  Data data;
  VecX q, v, f, qdot, v_dot;
  StateJacobian jacobian;
  bool elastic = false;  // NewtonJacobian::Elastic, else Structured (when CVODE asks)
  std::exception_ptr error;
  std::string cvode_message;
  Rhs(const Model& m, const ForceLaw& fl, const ClosedLoopLaw* cl, const StopEvents& se)
      : model(m), force(fl), closed_loop(cl), n_motion(m.nq + m.nv), n_state(n_motion + (fl ? 1 : 0)), stop(se),
        g(se.count), data(m),
        q(m.nq), v(m.nv), f(m.nv), qdot(m.nq), v_dot(m.nv), jacobian(m) {}

  int jacobian_at(double t, const double* y, double* jac) {
    try {
      q = Eigen::Map<const VecX>(y, model.nq);
      v = Eigen::Map<const VecX>(y + model.nq, model.nv);
      Eigen::Map<MatX> full(jac, n_state, n_state);
      auto motion = full.topLeftCorner(n_motion, n_motion);
      if (elastic) jacobian.evaluate_elastic(model, t, q, v, force, kQuaternionStabilization, motion);
      else jacobian.evaluate(model, t, q, v, force, kQuaternionStabilization, motion);
      if (force) full.row(n_motion).setZero(), full.col(n_motion).setZero();
      return 0;
    } catch (...) {
      error = std::current_exception();
      return -1;
    }
  }

  int eval(double t, const double* y, double* ydot) {
    try {
      q = Eigen::Map<const VecX>(y, model.nq);
      v = Eigen::Map<const VecX>(y + model.nq, model.nv);
      configuration_rate(model, q, v, qdot, kQuaternionStabilization);
      normalize_configuration(model, q);
      const VecX& a = applied_dynamics(model, data, force, closed_loop, t, q, v, f, v_dot);
      for (int i = 0; i < model.nv; ++i)
        if (!std::isfinite(a[i])) throw std::runtime_error("non-finite acceleration v_dot[" + std::to_string(i) + "]");
      Eigen::Map<VecX>(ydot, model.nq) = qdot;
      Eigen::Map<VecX>(ydot + model.nq, model.nv) = a;
      if (force) ydot[n_motion] = f.dot(v);
      return 0;
    } catch (...) {
      error = std::current_exception();
      return -1;  // unrecoverable
    }
  }

  int events(double t, const double* y, double* gout) {
    try {
      q = Eigen::Map<const VecX>(y, model.nq);
      v = Eigen::Map<const VecX>(y + model.nq, model.nv);
      normalize_configuration(model, q);
      stop.values(t, q, v, g);
      Eigen::Map<VecX>(gout, stop.count) = g;
      return 0;
    } catch (...) {
      error = std::current_exception();
      return -1;
    }
  }
};

int cvode_events(sunrealtype t, N_Vector y, sunrealtype* gout, void* user) {
  return static_cast<Rhs*>(user)->events(t, N_VGetArrayPointer(y), gout);
}

int cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  return static_cast<Rhs*>(user)->eval(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int cvode_jacobian(sunrealtype t, N_Vector y, N_Vector, SUNMatrix jac, void* user, N_Vector, N_Vector, N_Vector) {
  return static_cast<Rhs*>(user)->jacobian_at(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(jac));
}

void cvode_error(int, const char*, const char* function, char* msg, void* user) {
  static_cast<Rhs*>(user)->cvode_message = std::string(function) + ": " + msg;
}

// Owns an N_Vector made beside those of Cvode.
using VectorOwner = std::unique_ptr<std::remove_pointer_t<N_Vector>, void (*)(N_Vector)>;

// Owns the SUNDIALS objects of one integration.
struct Cvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNMatrix a = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~Cvode() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (a) SUNMatDestroy(a);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// CVODE's name of a return flag (it returns a malloc'd string, freed here).
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  const std::string out = name ? name : "unknown CVODE flag " + std::to_string(flag);
  std::free(name);
  return out;
}

void check_flag(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE set-up failed in ") + call + ": " + flag_name(flag));
}

void check_options(const IntegratorOptions& o) {
  auto bad = [](const std::string& field, double value, const std::string& why) {
    std::ostringstream os;
    os << "integrator option " << field << " = " << value << " " << why;
    throw std::invalid_argument(os.str());
  };
  using L = IntegratorLimits;
  auto in = [&](const char* field, double x, double low, double high) {
    if (!(x >= low && x <= high)) {
      std::ostringstream why;
      why << "must be from " << low << " to " << high;
      bad(field, x, why.str());
    }
  };
  in("rtol", o.rtol, L::rtol_min, L::tol_max);
  in("atol", o.atol, L::atol_min, L::tol_max);
  if (!(o.max_step >= 0.0) || !std::isfinite(o.max_step)) bad("max_step", o.max_step, "must be >= 0 and finite");
  if (o.integrator == Integrator::RK4) in("step", o.step, L::step_min, L::step_max);
  if (o.max_steps <= 0) bad("max_steps", static_cast<double>(o.max_steps), "must be positive");
}

SolverStats cvode_stats(void* mem) {
  SolverStats s;
  CVodeGetNumSteps(mem, &s.steps);
  CVodeGetNumRhsEvals(mem, &s.rhs);
  CVodeGetNumLinRhsEvals(mem, &s.rhs_jacobian);
  CVodeGetNumJacEvals(mem, &s.jacobians);
  CVodeGetNumNonlinSolvIters(mem, &s.newton_iterations);
  CVodeGetNumNonlinSolvConvFails(mem, &s.convergence_failures);
  CVodeGetNumErrTestFails(mem, &s.error_test_failures);
  return s;
}

// Sets output row k of `tr` (rows before `filled` are set; the work if tr has a
// column of it), then reports progress, which may throw an Interrupted.
void record(Trajectory& tr, int k, const VecX& q, const VecX& v, double work, int& filled,
            const std::function<void(double)>& progress) {
  tr.q.row(k) = q.transpose();
  tr.v.row(k) = v.transpose();
  if (tr.work.size()) tr.work[k] = work;
  filled = k + 1;
  if (progress) progress(static_cast<double>(k) / (tr.t.size() - 1));
}

// The outputs of `tr` before row `reached`, marked incomplete (an Interrupted stopped them).
Trajectory truncated(const Trajectory& tr, int reached) {
  return Trajectory{tr.t.head(reached), tr.q.topRows(reached), tr.v.topRows(reached),
                    tr.work.head(std::min<Eigen::Index>(reached, tr.work.size())), false, tr.stats};
}

// rk4_step(), its stages' accelerations from `closed_loop` if given (the same law
// as `force`, with the accelerations it causes).
void rk4_advance(const Model& model, Rk4Workspace& ws, double t, VecX& q, VecX& v, double dt, const ForceLaw& force,
                 const ClosedLoopLaw* closed_loop, double* work) {
  double power[4] = {0.0, 0.0, 0.0, 0.0};
  auto stage = [&](int i, double ts, const VecX& qs, const VecX& vs, VecX& kq, VecX& kv) {
    configuration_rate(model, qs, vs, kq);
    const VecX& a = applied_dynamics(model, ws.data, force, closed_loop, ts, qs, vs, ws.f, kv);
    kv = a;  // under a closed loop, a is kv itself
    if (work) power[i] = ws.f.dot(vs);
  };
  stage(0, t, q, v, ws.k1q, ws.k1v);
  ws.qt = q + 0.5 * dt * ws.k1q;
  ws.vt = v + 0.5 * dt * ws.k1v;
  stage(1, t + 0.5 * dt, ws.qt, ws.vt, ws.k2q, ws.k2v);
  ws.qt = q + 0.5 * dt * ws.k2q;
  ws.vt = v + 0.5 * dt * ws.k2v;
  stage(2, t + 0.5 * dt, ws.qt, ws.vt, ws.k3q, ws.k3v);
  ws.qt = q + dt * ws.k3q;
  ws.vt = v + dt * ws.k3v;
  stage(3, t + dt, ws.qt, ws.vt, ws.k4q, ws.k4v);
  if (work) *work += dt / 6.0 * (power[0] + 2.0 * power[1] + 2.0 * power[2] + power[3]);
  q += dt / 6.0 * (ws.k1q + 2.0 * ws.k2q + 2.0 * ws.k3q + ws.k4q);
  v += dt / 6.0 * (ws.k1v + 2.0 * ws.k2v + 2.0 * ws.k3v + ws.k4v);
  normalize_configuration(model, q);
}

Trajectory simulate_rk4(const Model& model, const VecX& q0, const VecX& v0, const VecX& t_out,
                        const IntegratorOptions& o, const ForceLaw& force, const ClosedLoopLaw* closed_loop,
                        const std::function<void(double)>& progress, const StepObserver& observer) {
  Trajectory tr{t_out, MatX(t_out.size(), model.nq), MatX(t_out.size(), model.nv)};
  if (force) tr.work = VecX::Zero(t_out.size());
  Rk4Workspace ws(model);
  VecX q = q0, v = v0;
  normalize_configuration(model, q);
  double t = t_out[0], work = 0.0;
  tr.q.row(0) = q.transpose();
  tr.v.row(0) = v.transpose();
  int filled = 1;  // output rows set
  try {
    if (observer) observer(t, q, v);
    for (int k = 1; k < t_out.size(); ++k) {
      const double h = rk4_step_used(o.step, t_out[k] - t);
      const long n = std::lround((t_out[k] - t) / h);
      for (long i = 0; i < n; ++i) {
        rk4_advance(model, ws, t, q, v, h, force, closed_loop, &work);
        ++tr.stats.steps;
        tr.stats.rhs += 4;
        t = i + 1 == n ? t_out[k] : t + h;
        if (!v.allFinite()) throw IntegrationError(t, "RK4 diverged: the state became non-finite (step too large?)");
        if (observer) observer(t, q, v);
      }
      record(tr, k, q, v, work, filled, progress);
    }
  } catch (const Interrupted&) {
    return truncated(tr, filled);
  } catch (const IntegrationError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // A model failure mid-run (a mass matrix no longer positive definite) after a
    // valid start is the state running away.
    throw IntegrationError(t, std::string("RK4 diverged (") + e.what() + "; step too large?)");
  }
  return tr;
}

// Refuses an RK4 step beyond the stability limit of the system's fastest elastic
// mode at q0 (a closed-loop law's own dynamics are the caller's to check): such a
// run diverges, and before it does its numbers are wrong.
void check_rk4_step(const Model& model, const VecX& q0, const VecX& t_out, double step) {
  const std::optional<Rk4Mode> fastest = fastest_elastic_mode(model, q0);
  if (!fastest) return;
  double h = 0.0;
  for (int k = 1; k < t_out.size(); ++k) h = std::max(h, rk4_step_used(step, t_out[k] - t_out[k - 1]));
  bool unstable = false;
  const std::string problem = rk4_step_problem(h, {*fastest}, unstable);
  if (unstable) throw std::invalid_argument("simulate: " + problem + "; the integration would diverge");
}

// simulate() and simulate_closed_loop(): `force` is the applied law, and
// `closed_loop` (or null) the same law with the accelerations it causes.
Trajectory integrate(const Model& model, const VecX& q0, const VecX& v0, const VecX& t_out,
                     const IntegratorOptions& o, const ForceLaw& force, const ClosedLoopLaw* closed_loop,
                     const std::function<void(double)>& progress, const StepObserver& observer,
                     const StopEvents& stop) {
  if (!model.finalized) throw std::logic_error("simulate: model not finalized");
  check_state(model, q0, v0);
  check_options(o);
  if (t_out.size() < 1) throw std::invalid_argument("t_out must hold at least one time");
  for (int k = 0; k < t_out.size(); ++k) {
    if (!std::isfinite(t_out[k])) throw std::invalid_argument("t_out[" + std::to_string(k) + "] is not finite");
    if (k > 0 && !(t_out[k] > t_out[k - 1]))
      throw std::invalid_argument("t_out must be strictly increasing (t_out[" + std::to_string(k) + "])");
  }
  const double span = t_out[t_out.size() - 1] - t_out[0];
  if (o.integrator == Integrator::RK4 && span / o.step > IntegratorLimits::rk4_steps_max) {
    std::ostringstream os;
    os << "simulate: " << span << " s at an RK4 step of " << o.step << " s is " << span / o.step
       << " steps: expected at most " << IntegratorLimits::rk4_steps_max;
    throw std::invalid_argument(os.str());
  }
  if (stop.count < 0 || (stop.count > 0 && !stop.values))
    throw std::invalid_argument("simulate: stop events need a count >= 0 and, if any, their values");
  if (o.integrator == Integrator::RK4 && stop.count > 0)
    throw std::invalid_argument("simulate: stop events need CVODE's root finding (cvode_adams or cvode_bdf), not RK4");
  if (o.integrator == Integrator::RK4) {
    check_rk4_step(model, q0, t_out, o.step);
    return simulate_rk4(model, q0, v0, t_out, o, force, closed_loop, progress, observer);
  }

  Rhs rhs(model, force, closed_loop, stop);
  Cvode cv;
  const int n = rhs.n_state;
  check_flag(SUNContext_Create(nullptr, &cv.ctx), "SUNContext_Create");
  cv.y = N_VNew_Serial(n, cv.ctx);
  detail::use_compiled_kernels(cv.y);  // before CVodeInit, which clones it
  Eigen::Map<VecX> y(N_VGetArrayPointer(cv.y), n);
  y.head(model.nq) = q0;
  y.segment(model.nq, model.nv) = v0;
  if (force) y[rhs.n_motion] = 0.0;
  cv.mem = CVodeCreate(o.integrator == Integrator::CvodeAdams ? CV_ADAMS : CV_BDF, cv.ctx);
  check_flag(CVodeInit(cv.mem, cvode_rhs, t_out[0], cv.y), "CVodeInit");
  check_flag(CVodeSetUserData(cv.mem, &rhs), "CVodeSetUserData");
  check_flag(CVodeSetErrHandlerFn(cv.mem, cvode_error, &rhs), "CVodeSetErrHandlerFn");
  if (force) {
    N_Vector atol = N_VNew_Serial(n, cv.ctx);
    const VectorOwner atol_owner(atol, N_VDestroy);
    const double scale = std::sqrt(static_cast<double>(rhs.n_motion) / n);
    Eigen::Map<VecX> a(N_VGetArrayPointer(atol), n);
    a.setConstant(scale * o.atol);
    a[rhs.n_motion] = kWorkAtol;
    check_flag(CVodeSVtolerances(cv.mem, scale * o.rtol, atol), "CVodeSVtolerances");  // CVODE keeps a copy
  } else {
    check_flag(CVodeSStolerances(cv.mem, o.rtol, o.atol), "CVodeSStolerances");
  }

  if (o.max_step > 0.0) check_flag(CVodeSetMaxStep(cv.mem, o.max_step), "CVodeSetMaxStep");
  std::vector<int> root_direction(static_cast<size_t>(stop.count), -1), roots(static_cast<size_t>(stop.count));
  if (stop.count > 0) {
    check_flag(CVodeRootInit(cv.mem, stop.count, cvode_events), "CVodeRootInit");
    check_flag(CVodeSetRootDirection(cv.mem, root_direction.data()), "CVodeSetRootDirection");
  }
  // Newton iterations with a dense Jacobian for both methods: on these systems
  // they take far fewer right-hand sides than fixed-point iteration, whose rate
  // of convergence the modal frequencies limit.
  cv.a = SUNDenseMatrix(n, n, cv.ctx);
  detail::use_compiled_kernels(cv.a);
  cv.ls = detail::dense_lu_solver(n, cv.ctx, model.nq);
  check_flag(CVodeSetLinearSolver(cv.mem, cv.ls, cv.a), "CVodeSetLinearSolver");
  rhs.elastic = o.newton_jacobian == NewtonJacobian::Elastic;
  if (o.newton_jacobian != NewtonJacobian::DifferenceQuotient) check_flag(CVodeSetJacFn(cv.mem, cvode_jacobian), "CVodeSetJacFn");

  Trajectory tr{t_out, MatX(t_out.size(), model.nq), MatX(t_out.size(), model.nv)};
  if (force) tr.work = VecX::Zero(t_out.size());
  VecX q = q0, v = v0;
  double work = 0.0;
  normalize_configuration(model, q);
  tr.q.row(0) = q.transpose();
  tr.v.row(0) = v0.transpose();
  // The state at t from CVODE's dense output (t within the last step).
  N_Vector dense = N_VNew_Serial(n, cv.ctx);
  detail::use_compiled_kernels(dense);
  const VectorOwner dense_owner(dense, N_VDestroy);
  auto load = [&](N_Vector state) {
    const Eigen::Map<const VecX> yd(N_VGetArrayPointer(state), n);
    q = yd.head(model.nq);
    normalize_configuration(model, q);
    v = yd.segment(model.nq, model.nv);
    if (force) work = yd[rhs.n_motion];
  };
  auto state_at = [&](double t) {
    check_flag(CVodeGetDky(cv.mem, t, 0, dense), "CVodeGetDky");
    load(dense);
  };
  // One internal step at a time, so that the observer sees each of them (none
  // beyond the last output); the outputs come from the dense output, as
  // CV_NORMAL would give them. Every call is given the last output time, which
  // CVODE's first step size is estimated from: the steps, and so the solution,
  // do not depend on the output times between.
  const double t_last = t_out[t_out.size() - 1];
  check_flag(CVodeSetStopTime(cv.mem, t_last), "CVodeSetStopTime");
  double t = t_out[0];
  int filled = 1;  // output rows set
  try {
    if (observer) observer(t_out[0], q, v);
    for (int k = 1; k < t_out.size(); ++k) {
      for (long steps = 0; t < t_out[k]; ++steps) {
        if (steps >= o.max_steps)
          throw IntegrationError(t, "more than max_steps = " + std::to_string(o.max_steps) +
                                        " steps before the next output (a stiff or diverging system?)");
        const int flag = CVode(cv.mem, t_last, cv.y, &t, CV_ONE_STEP);
        if (flag < 0) {
          if (rhs.error) {
            try {
              std::rethrow_exception(rhs.error);
            } catch (const std::exception& e) {
              throw IntegrationError(t, std::string("right-hand side raised: ") + e.what());
            }
          }
          throw IntegrationError(t, flag_name(flag) +
                                        (rhs.cvode_message.empty() ? "" : " (" + rhs.cvode_message + ")"));
        }
        if (observer || flag == CV_ROOT_RETURN) load(cv.y);  // the step's end (or the root): CVODE's solution itself
        if (observer) observer(t, q, v);
        if (flag == CV_ROOT_RETURN) {
          check_flag(CVodeGetRootInfo(cv.mem, roots.data()), "CVodeGetRootInfo");
          for (int i = 0; i < stop.count; ++i)
            if (roots[static_cast<size_t>(i)] != 0) tr.events.push_back(i);
          tr.t_stop = t;
          tr.q_stop = q;
          tr.v_stop = v;
          tr.work_stop = work;
          break;
        }
      }
      if (!tr.events.empty()) {  // the rows reached, the stop's state kept
        Trajectory stopped = truncated(tr, filled);
        stopped.complete = true;
        stopped.events = std::move(tr.events);
        stopped.t_stop = tr.t_stop, stopped.q_stop = std::move(tr.q_stop), stopped.v_stop = std::move(tr.v_stop);
        stopped.work_stop = tr.work_stop;
        tr = std::move(stopped);
        break;
      }
      state_at(t_out[k]);
      record(tr, k, q, v, work, filled, progress);
    }
  } catch (const Interrupted&) {
    tr = truncated(tr, filled);
  }
  tr.stats = cvode_stats(cv.mem);
  tr.stats.jacobian_passes = rhs.jacobian.dynamics_passes;
  return tr;
}

}  // namespace

std::string sampling_problem(double t_end, double output_rate, double rk4_step, bool streamed) {
  using L = IntegratorLimits;
  std::ostringstream os;
  if (!(t_end > 0.0 && t_end <= L::t_end_max)) os << "t_end = " << t_end << " s: expected (0, " << L::t_end_max << "] s";
  else if (!(output_rate > 0.0 && std::isfinite(output_rate))) os << "output rate = " << output_rate << " Hz: expected a positive rate";
  else if (t_end * output_rate > (streamed ? L::streamed_rows_max : L::rows_max))
    os << "t_end x output rate = " << t_end * output_rate << " output rows: expected at most "
       << (streamed ? L::streamed_rows_max : L::rows_max)
       << (streamed ? "" : " held in memory (postcapture-sim streams up to 1e9 to its CSV)")
       << "; lower the output rate or t_end";
  else if (rk4_step > 0.0 && t_end / rk4_step > L::rk4_steps_max)
    os << "t_end / step = " << t_end / rk4_step << " RK4 steps: expected at most " << L::rk4_steps_max;
  return os.str();
}

SolverStats& SolverStats::operator+=(const SolverStats& o) {
  steps += o.steps;
  rhs += o.rhs;
  rhs_jacobian += o.rhs_jacobian;
  jacobians += o.jacobians;
  jacobian_passes += o.jacobian_passes;
  newton_iterations += o.newton_iterations;
  convergence_failures += o.convergence_failures;
  error_test_failures += o.error_test_failures;
  return *this;
}

IntegrationError::IntegrationError(double t, const std::string& reason)
    : std::runtime_error(describe(t, reason)), time(t) {}

Trajectory simulate(const Model& model, const VecX& q0, const VecX& v0, const VecX& t_out,
                    const IntegratorOptions& o, const ForceLaw& force,
                    const std::function<void(double)>& progress, const StepObserver& observer,
                    const StopEvents& stop) {
  return integrate(model, q0, v0, t_out, o, force, nullptr, progress, observer, stop);
}

Trajectory simulate_closed_loop(const Model& model, const VecX& q0, const VecX& v0, const VecX& t_out,
                                const IntegratorOptions& o, const ClosedLoopLaw& law,
                                const std::function<void(double)>& progress, const StepObserver& observer,
                                const StopEvents& stop) {
  if (!law) throw std::invalid_argument("simulate_closed_loop: the closed-loop law is empty");
  VecX v_dot(model.nv);
  const ForceLaw force = [&](double t, const VecX& q, const VecX& v, VecX& f) { law(t, q, v, f, v_dot); };
  return integrate(model, q0, v0, t_out, o, force, &law, progress, observer, stop);
}

Rk4Workspace::Rk4Workspace(const Model& model)
    : data(model), f(VecX::Zero(model.nv)), q1(model.nq), k1q(model.nq), k1v(model.nv), k2q(model.nq),
      k2v(model.nv), k3q(model.nq), k3v(model.nv), k4q(model.nq), k4v(model.nv), qt(model.nq), vt(model.nv) {}

void rk4_step(const Model& model, Rk4Workspace& ws, double t, VecX& q, VecX& v, double dt, const ForceLaw& force,
              double* work) {
  rk4_advance(model, ws, t, q, v, dt, force, nullptr, work);
}

Rk4StepLimits rk4_step_limits(double frequency, double damping_ratio) {
  if (!(frequency > 0.0)) return {INFINITY, INFINITY};
  const double z = damping_ratio;
  const std::complex<double> s =
      z < 1.0 ? frequency * std::complex<double>(-z, std::sqrt(1.0 - z * z)) : -frequency * (z + std::sqrt(z * z - 1.0));
  auto grows = [&](double h) {
    const std::complex<double> w = h * s;
    return std::abs(1.0 + w * (1.0 + w * (0.5 + w * (1.0 / 6.0 + w / 24.0)))) > 1.0;
  };
  // |R| <= 1 from h = 0 up to the region's boundary, which lies within |h s| <= 2.83
  // (the region's extent along the imaginary axis; 2.79 along the real one).
  double lo = 0.0, hi = 3.0 / std::abs(s);
  for (double h = hi / 300.0; h <= hi; h += hi / 300.0)
    if (grows(h)) {
      hi = h;
      break;
    } else {
      lo = h;
    }
  for (int i = 0; i < 60; ++i) (grows(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
  return {lo, 0.3 / std::abs(s)};
}

std::optional<Rk4Mode> fastest_elastic_mode(const Model& model, const VecX& q) {
  const std::vector<ElasticMode> modes = elastic_modes(model, q);
  if (modes.empty()) return std::nullopt;
  const ElasticMode& m = modes.back();
  std::ostringstream what;
  what.precision(4);
  what << "the fastest elastic mode (" << m.frequency << " rad/s, mostly beam '" << model.bodies[m.body].name << "')";
  return Rk4Mode{what.str(), rk4_step_limits(m.frequency, m.damping_ratio)};
}

std::string rk4_step_problem(double h, const std::vector<Rk4Mode>& modes, bool& unstable) {
  unstable = false;
  if (modes.empty()) return "";
  const Rk4Mode& fastest = *std::min_element(modes.begin(), modes.end(), [](const Rk4Mode& a, const Rk4Mode& b) {
    return a.limits.stability < b.limits.stability;
  });
  if (h <= fastest.limits.accuracy) return "";
  unstable = h > fastest.limits.stability;
  std::ostringstream os;
  os.precision(4);
  os << "the RK4 step of " << h << " s is beyond RK4's " << (unstable ? "stability" : "accuracy") << " limit for "
     << fastest.what << ": the stability limit is " << fastest.limits.stability
     << " s, the accuracy limit (0.3 / omega) " << fastest.limits.accuracy << " s";
  return os.str();
}

double rk4_step_used(double step, double interval) {
  return interval / std::max(1.0, std::ceil(interval / step - 1e-9));
}

}  // namespace postcapture
