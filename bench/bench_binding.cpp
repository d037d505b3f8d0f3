// The C++ side of the Python-binding comparison in bench_dynamics.py: a shared
// library, loaded with ctypes into the Python process that times
// pc.forward_dynamics, so that the windows of both are interleaved in one run.
#include <ctime>
#include <string>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/io/scenario.hpp"

using namespace postcapture;

namespace {
double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
}  // namespace

// CPU seconds of `calls` forward-dynamics calls of the scenario's chaser at its
// initial configuration, every rate 0.01 (the state bench_dynamics.py gives the
// Python call). The scenario is read once.
extern "C" double forward_dynamics_seconds(const char* scenario, long calls) {
  static const Scenario s = load_scenario(scenario);
  static Data data(s.chaser);
  static const VecX v = VecX::Constant(s.chaser.nv, 0.01), f;
  const double t0 = cpu_seconds();
  for (long i = 0; i < calls; ++i) forward_dynamics(s.chaser, data, s.chaser_q0, v, f);
  return cpu_seconds() - t0;
}
