// Cost of 60 s of the scenario-1 arm after the hard capture with 1 to 4 bending
// modes per link, per integrator and tolerance: CPU time (best of interleaved
// repetitions, getrusage), steps, right-hand sides, Jacobians, and the largest
// joint-angle error against a tight-tolerance reference of the same model. Three
// arms: the shipped scenario (orbit, 2 % modal damping), the same with tip-load
// bending shapes, and the shipped arm undamped in free space. The target: at a
// tolerance that keeps the joint angles within 1e-6 rad, 4 modes cost at most 2x
// the 1-mode run and take at most 1.5x its right-hand sides.
//
//   bench_solver [SCENARIO_DIR] [repetitions]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "captured_arm.hpp"

using namespace postcapture;
using namespace bench;

namespace {

constexpr double kJointTolerance = 1e-6;
// CVODE's own first: the others' errors are compared with its.
constexpr NewtonJacobian kJacobians[] = {NewtonJacobian::DifferenceQuotient, NewtonJacobian::Structured,
                                         NewtonJacobian::Elastic};
constexpr int kPaths = 3;

struct Config {
  std::string integrator;
  NewtonJacobian jacobian;
  double rtol;
  std::string label() const {
    switch (jacobian) {
      case NewtonJacobian::DifferenceQuotient: return integrator + " dq";
      case NewtonJacobian::Structured: return integrator + " structured";
      default: return integrator;  // the elastic Jacobian, the default
    }
  }
};

struct Result {
  double cpu = 1e300, error = 0.0;
  SolverStats stats;
};

Result run(const Arm& arm, const Config& c) {
  IntegratorOptions o;
  o.integrator = parse_integrator(c.integrator);
  o.newton_jacobian = c.jacobian;
  o.rtol = c.rtol;
  o.atol = 1e-2 * c.rtol;  // the shipped scenarios' ratio
  const double t0 = cpu_seconds();
  const Trajectory tr = simulate(arm.system.model, arm.system.q, arm.system.v, output_times(), o);
  Result r;
  r.cpu = cpu_seconds() - t0;
  r.stats = tr.stats;
  r.error = (joint_angles(arm, tr) - arm.reference).cwiseAbs().maxCoeff();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = arguments(argc, argv);
  const int repetitions = args.repetitions;
  const std::string& shipped = args.scenario1;
  std::string free_space = replaced(shipped, "altitude_km = 400.0", "free_space = true");
  free_space = replaced(free_space, "damping_ratio = 0.02", "damping_ratio = 0.0");

  // Its links bend in the tip-load shapes: their highest frequency with 4 is that
  // of the second clamped-clamped mode, below the fourth clamped-free mode's.
  const std::string tip_load = replaced(shipped, "modes_z = 1", "bending_shapes = \"tip-load\"\nmodes_z = 1");

  std::vector<Arm> arms;
  for (int modes = 1; modes <= 4; ++modes) arms.push_back(captured_arm("scenario 1", shipped, modes));
  for (int modes = 1; modes <= 4; ++modes) arms.push_back(captured_arm("scenario 1, tip-load", tip_load, modes));
  for (int modes = 1; modes <= 4; ++modes) arms.push_back(captured_arm("undamped, free space", free_space, modes));
  for (Arm& a : arms) set_reference(a);

  std::vector<Config> configs;
  const std::vector<double> tolerances{1e-7, 1e-8};
  for (double rtol : tolerances)
    for (const char* integrator : {"cvode-adams", "cvode-bdf"})
      for (NewtonJacobian j : kJacobians)
        configs.push_back({integrator, j, rtol});

  // results[c][a]: best CPU time of the repetitions, interleaved over everything.
  std::vector<std::vector<Result>> results(configs.size(), std::vector<Result>(arms.size()));
  for (int rep = 0; rep < repetitions; ++rep)
    for (size_t c = 0; c < configs.size(); ++c)
      for (size_t a = 0; a < arms.size(); ++a) {
        const Result r = run(arms[a], configs[c]);
        if (r.cpu < results[c][a].cpu) results[c][a] = r;
      }

  std::printf("60 s after the hard capture, joint-angle error against rtol 1e-12 (BDF), atol = rtol/100,\n"
              "CPU time best of %d interleaved runs; x1: against 1 mode, same integrator and tolerance;\n"
              "Newton Jacobian: dq CVODE's difference quotients, structured the StateJacobian's,\n"
              "else the elastic one (the default);\n"
              "evals: all dynamics evaluations (right-hand sides, difference quotients, Jacobian passes)\n\n",
              repetitions);
  std::printf("%-21s %-22s %6s %5s %9s %6s %7s %7s %5s %7s %5s %9s\n", "arm", "integrator", "rtol", "modes",
              "cpu ms", "x1", "steps", "rhs", "jac", "evals", "x1", "error rad");
  auto evals = [](const Result& r) { return r.stats.rhs + r.stats.rhs_jacobian + r.stats.jacobian_passes; };
  for (size_t c = 0; c < configs.size(); ++c)
    for (size_t a = 0; a < arms.size(); ++a) {
      const Result& r = results[c][a];
      const Result& one = results[c][a - (arms[a].modes - 1)];
      std::printf("%-21s %-22s %6.0e %5d %9.2f %6.2f %7ld %7ld %5ld %7ld %5.2f %9.1e%s\n", arms[a].name.c_str(),
                  configs[c].label().c_str(), configs[c].rtol, arms[a].modes, 1e3 * r.cpu, r.cpu / one.cpu,
                  r.stats.steps, r.stats.rhs, r.stats.jacobians, evals(r),
                  static_cast<double>(evals(r)) / evals(one), r.error, r.error > kJointTolerance ? "  *" : "");
    }
  std::printf("\n* joint-angle error above %.0e rad\n", kJointTolerance);

  // Targets: at the loosest tolerance keeping every mode count within 1e-6 rad,
  // 4 modes cost <= 2x and evaluate <= 1.5x the dynamics of 1 mode. Honest error
  // control: the other Jacobians' errors beside CVODE's own.
  std::printf("\ntargets at the loosest tolerance within %.0e rad (4 modes against 1: cpu <= 2, evals <= 1.5)\n",
              kJointTolerance);
  const size_t per_tolerance = configs.size() / tolerances.size();
  for (size_t a0 = 0; a0 < arms.size(); a0 += 4)
    for (size_t path = 0; path < per_tolerance; ++path) {
      int chosen = -1;
      for (size_t k = 0; k < tolerances.size() && chosen < 0; ++k) {
        bool within = true;
        for (size_t a = a0; a < a0 + 4; ++a) within = within && results[k * per_tolerance + path][a].error <= kJointTolerance;
        if (within) chosen = static_cast<int>(k * per_tolerance + path);
      }
      if (chosen < 0) {
        std::printf("%-21s %-22s no tolerance of the ladder within %.0e rad\n", arms[a0].name.c_str(),
                    configs[path].label().c_str(), kJointTolerance);
        continue;
      }
      const Result &one = results[chosen][a0], &four = results[chosen][a0 + 3];
      const double cpu = four.cpu / one.cpu, ev = static_cast<double>(evals(four)) / evals(one);
      std::printf("%-21s %-22s rtol %.0e: cpu x%.2f (%s), evals x%.2f (%s), 4 modes %.2f ms\n", arms[a0].name.c_str(),
                  configs[chosen].label().c_str(), configs[chosen].rtol, cpu, cpu <= 2.0 ? "met" : "not met", ev,
                  ev <= 1.5 ? "met" : "not met", 1e3 * four.cpu);
    }
  // The step sequences differ, so single runs scatter both ways: the median and
  // the count say whether the error control moved, the largest ratio how far one run can.
  for (int path = 1; path < kPaths; ++path) {
    std::vector<double> ratios;
    for (size_t c = path; c < configs.size(); c += kPaths)
      for (size_t a = 0; a < arms.size(); ++a) ratios.push_back(results[c][a].error / results[c - path][a].error);
    std::sort(ratios.begin(), ratios.end());
    const size_t n = ratios.size();
    const double median = n % 2 ? ratios[n / 2] : std::sqrt(ratios[n / 2 - 1] * ratios[n / 2]);
    const auto below = std::count_if(ratios.begin(), ratios.end(), [](double r) { return r < 1.0; });
    std::printf("joint-angle error of %s against CVODE's Jacobian at the same tolerance: median x%.2f, "
                "largest x%.2f, smaller in %td of %zu runs\n",
                path == 1 ? "the structured Jacobian" : "the elastic Jacobian", median, ratios.back(), below, n);
  }
  return 0;
}
