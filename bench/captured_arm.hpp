// The scenario-1 arm after the hard capture with N in-plane modes per link, its
// joint angles and the output times of the integrator benchmarks (bench_solver,
// bench_arkode), and their CPU clock.
#pragma once

#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "postcapture/impact/impact.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/study/pipeline.hpp"
#include "postcapture/io/scenario.hpp"

namespace bench {

using namespace postcapture;

constexpr double kTEnd = 60.0, kRate = 10.0;

inline double cpu_seconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Every occurrence of `from` in `text` replaced by `to`; fails if there is none.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  if (at == std::string::npos) {
    std::fprintf(stderr, "\"%s\" not in the scenario text\n", from.c_str());
    std::exit(1);
  }
  for (; at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

struct Arm {
  std::string name;
  int modes;
  CapturedSystem system;
  std::vector<int> joints;  // v indices of the revolute joints
  MatX reference;           // joint angles at the outputs, tight tolerance
};

inline Arm captured_arm(const std::string& name, std::string text, int modes) {
  text = replaced(text, "modes_z = 1", "modes_z = " + std::to_string(modes));
  const Scenario s = parse_scenario(text, name);
  const PreImpact pre = pre_impact_state(s, "hard");
  ImpactOptions io = s.impact_options;
  io.flexible_chaser = true;
  Arm arm{name, modes, capture(pre.chaser, pre.payload, solve_impact(pre.chaser, pre.payload, io)), {}, {}};
  for (const Body& b : arm.system.model.bodies)
    if (b.joint == JointType::Revolute) arm.joints.push_back(b.idx_q);
  return arm;
}

inline MatX joint_angles(const Arm& arm, const Trajectory& tr) {
  MatX out(tr.t.size(), arm.joints.size());
  for (size_t j = 0; j < arm.joints.size(); ++j) out.col(j) = tr.q.col(arm.joints[j]);
  return out;
}

inline const VecX& output_times() {
  static const VecX t = VecX::LinSpaced(static_cast<Eigen::Index>(kTEnd * kRate) + 1, 0.0, kTEnd);
  return t;
}

// The arm's reference: its joint angles by BDF at rtol 1e-12.
inline void set_reference(Arm& a) {
  IntegratorOptions tight;
  tight.integrator = Integrator::CvodeBdf;
  tight.rtol = 1e-12;
  tight.atol = 1e-14;
  a.reference = joint_angles(a, simulate(a.system.model, a.system.q, a.system.v, output_times(), tight));
}

// The command line of the integrator benchmarks, [SCENARIO_DIR] [repetitions]:
// the text of SCENARIO_DIR/scenario1.toml (exits if it cannot be read) and the
// repetitions (default 3).
struct Arguments {
  std::string scenario1;
  int repetitions;
};
inline Arguments arguments(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : POSTCAPTURE_SCENARIO_DIR;
  std::ifstream in(dir + "/scenario1.toml");
  std::stringstream text;
  text << in.rdbuf();
  if (!in) {
    std::fprintf(stderr, "cannot read %s/scenario1.toml\n", dir.c_str());
    std::exit(1);
  }
  return {text.str(), argc > 2 ? std::atoi(argv[2]) : 3};
}

}  // namespace bench
