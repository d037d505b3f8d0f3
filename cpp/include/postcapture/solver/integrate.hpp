// Time integration of M v_dot = c + f with CVODE (Adams or BDF) or fixed-step RK4.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

// Generalized applied forces f(t, q, v) (size nv): base force in orbital axes,
// base torque in body axes, joint torques, modal forces. Must not throw across
// CVODE: exceptions are caught and reported as an integration failure.
using ForceLaw = std::function<void(double t, const VecX& q, const VecX& v, VecX& f)>;

// A force law that also gives the accelerations it causes: f as a ForceLaw gives
// it, and v_dot solving M v_dot = c + f. A law that forms M and c for f anyway
// (FeedbackLinearization::closed_loop) so spares the right-hand side a forward
// dynamics of its own.
using ClosedLoopLaw = std::function<void(double t, const VecX& q, const VecX& v, VecX& f, VecX& v_dot)>;

enum class Integrator { CvodeAdams, CvodeBdf, RK4 };

// The Jacobian of CVODE's Newton iterations: CVODE's difference quotients of the
// whole right-hand side, StateJacobian's structured differences
// (state_jacobian.hpp), or its stiff part alone (the default): M^-1 (-K, -C) in
// the modal and drive columns and an applied force law's M^-1 df/d(q, v), by differences
// of the law alone. Newton's matrix I - gamma J needs only the stiff part: with
// it the scenario-1 arm takes the same steps and Newton iterations as with the
// whole Jacobian, at the cost of one mass matrix instead of a right-hand side per
// state (bench/bench_solver.cpp).
enum class NewtonJacobian { DifferenceQuotient, Structured, Elastic };

// Bounds of the integrator options and of a run's sampling: tolerances CVODE can
// meet in double precision, RK4 steps and output rows that fit in time and memory.
struct IntegratorLimits {
  static constexpr double rtol_min = 1e-14, atol_min = 1e-16, tol_max = 0.1;
  static constexpr double step_min = 1e-7, step_max = 1.0;  // RK4 step, s
  static constexpr double t_end_max = 1e7;                  // s
  static constexpr double rows_max = 1e6;                   // output times of a run held in memory
  static constexpr double streamed_rows_max = 1e9;          // output times of a run streamed to a file
  static constexpr double rk4_steps_max = 1e9;              // RK4 steps of a run
};

// Why a run of t_end seconds written at output_rate Hz (and, for RK4, stepped at
// rk4_step seconds; its rows held in memory or streamed) is out of bounds, or ""
// if it is not.
std::string sampling_problem(double t_end, double output_rate, double rk4_step = 0.0, bool streamed = false);

// RK4's step limits for a mode of frequency omega and damping ratio zeta, whose
// eigenvalue is s = omega (-zeta + i sqrt(1 - zeta^2)) (for zeta >= 1, the faster
// of its real pair): `stability`, the largest h with |R(h s)| <= 1 for RK4's
// amplification R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 (2 sqrt 2 / omega
// undamped), beyond which the integration diverges; `accuracy`, 0.3 / |s|,
// about 21 steps a period, where RK4's amplitude and phase errors are about 1e-4
// and 4e-4 a period ((omega h)^5 2 pi / 144 and / 120).
struct Rk4StepLimits {
  double stability = 0.0, accuracy = 0.0;  // s
};
Rk4StepLimits rk4_step_limits(double frequency, double damping_ratio);

// A mode an RK4 step must resolve: what it is, for messages, and its limits.
struct Rk4Mode {
  std::string what;
  Rk4StepLimits limits;
};
// The fastest elastic mode of a finalized model at q (natural_frequencies.hpp);
// none without beams.
std::optional<Rk4Mode> fastest_elastic_mode(const Model& model, const VecX& q);
// An RK4 step h against the mode of the smallest stability limit: "" within its
// accuracy limit, else which limit h passes and both limits; `unstable` is set
// when it passes the stability limit.
std::string rk4_step_problem(double h, const std::vector<Rk4Mode>& modes, bool& unstable);

// The step RK4 takes between outputs `interval` seconds apart when asked for
// `step`: the interval in equal whole steps, none longer than asked.
double rk4_step_used(double step, double interval);

struct IntegratorOptions {
  Integrator integrator = Integrator::CvodeAdams;
  double rtol = 1e-8;
  double atol = 1e-10;
  double max_step = 0.0;       // 0: no limit (CVODE)
  double step = 1e-3;          // RK4 step, s
  long max_steps = 500000;     // CVODE steps between two outputs
  NewtonJacobian newton_jacobian = NewtonJacobian::Elastic;
};

// What an integration cost: CVODE's counters (zero for RK4 but rhs, its stages).
struct SolverStats {
  long steps = 0;
  long rhs = 0;                // right-hand sides asked by the method
  long rhs_jacobian = 0;       // right-hand sides of difference-quotient Jacobians
  long jacobians = 0;          // Jacobian evaluations
  long jacobian_passes = 0;    // mass-matrix and bias evaluations of the elastic and structured Jacobians
  long newton_iterations = 0;
  long convergence_failures = 0, error_test_failures = 0;
  SolverStats& operator+=(const SolverStats& o);
};

// Values whose sign changes stop an integration, by CVODE's root finding (not
// RK4's): `values` writes `count` of them at (t, q, v); the integration stops
// where one goes from > 0 to <= 0 (one that starts at zero counts once it has
// left it).
struct StopEvents {
  int count = 0;
  std::function<void(double t, const VecX& q, const VecX& v, VecX& g)> values;
};

struct Trajectory {
  VecX t;                      // output times
  MatX q, v;                   // rows: times
  // With a force law: its work f . v integrated from t_out[0] to each output time,
  // J (by the integrator, along the motion's steps); empty without one.
  VecX work{};
  bool complete = true;        // false: stopped by an Interrupted, rows up to the last output reached
  SolverStats stats{};
  // Stopped by a StopEvents: the events met (their indices) and the state where
  // (t_stop, and the work to there); the rows end at the last output before it.
  std::vector<int> events{};
  double t_stop = 0.0;
  VecX q_stop{}, v_stop{};
  double work_stop = 0.0;
};

// Failure with the time reached and the integrator's reason.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(double t, const std::string& reason);
  double time;
};

// Thrown by a progress callback or an observer to stop an integration early
// (e.g. on Ctrl-C): simulate then returns the outputs reached, complete = false.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// Sees the continuous solution between outputs: called in increasing time at
// t_out[0] and at the end of every internal CVODE or RK4 step (ExtremesTracker
// interpolates between the points with the rates the states give). Peaks,
// crossings and counts taken from it do not depend on the output rate.
using StepObserver = std::function<void(double t, const VecX& q, const VecX& v)>;

// Integrates from (t_out[0], q0, v0) and records the state at every t_out
// (increasing). `force` may be empty (no applied forces). `progress`, if set, is
// called after each output with the fraction done; `observer`, if set, as above;
// `stop`, if it has events, ends the integration at the first met.
Trajectory simulate(const Model& model, const VecX& q0, const VecX& v0, const VecX& t_out,
                    const IntegratorOptions& options, const ForceLaw& force = {},
                    const std::function<void(double)>& progress = {}, const StepObserver& observer = {},
                    const StopEvents& stop = {});

// simulate() under a closed-loop law: CVODE's right-hand sides and RK4's stages
// take its v_dot; the Newton Jacobian's differences of the applied forces see it
// as the ForceLaw of its f.
Trajectory simulate_closed_loop(const Model& model, const VecX& q0, const VecX& v0, const VecX& t_out,
                                const IntegratorOptions& options, const ClosedLoopLaw& law,
                                const std::function<void(double)>& progress = {},
                                const StepObserver& observer = {}, const StopEvents& stop = {});

// One classical RK4 step of size dt in place (no allocation after the first call
// with a given workspace). The quaternion is renormalized after the step. If
// `work` is given, the force's work over the step (RK4's weights on the stages'
// powers f . v) is added to it.
struct Rk4Workspace {
  explicit Rk4Workspace(const Model& model);
  Data data;
  VecX f, q1, k1q, k1v, k2q, k2v, k3q, k3v, k4q, k4v, qt, vt;
};
void rk4_step(const Model& model, Rk4Workspace& ws, double t, VecX& q, VecX& v, double dt,
              const ForceLaw& force, double* work = nullptr);

}  // namespace postcapture
