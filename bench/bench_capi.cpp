// Steps per second of the fixed-step C API (pc_step, 1 ms RK4) for scenarios 1
// and 3, and the real-time factor; the goal is >= 100x real time for scenario 1.
//
//   bench_capi [SCENARIO_DIR] [steps]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "postcapture/postcapture.h"

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : POSTCAPTURE_SCENARIO_DIR;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
  const double dt = 1e-3;
  std::printf("%-10s %6s %6s %12s %12s %12s\n", "scenario", "nq", "nv", "us/step", "steps/s", "x real time");
  for (const char* name : {"scenario1", "scenario3"}) {
    pc_sim* sim = nullptr;
    if (pc_create_from_file((dir + "/" + name + ".toml").c_str(), &sim) != PC_OK ||
        pc_capture(sim, "hard", nullptr) != PC_OK) {
      std::fprintf(stderr, "%s: %s\n", name, pc_last_error());
      return 1;
    }
    pc_sizes n;
    pc_get_sizes(sim, &n);
    std::vector<double> tau(static_cast<size_t>(n.n_joints), 0.0);
    for (int k = 0; k < 100; ++k) pc_step(sim, dt, tau.data(), tau.size(), nullptr);  // warm caches
    // Best of a hundred short batches of `steps` steps: the least disturbed by the
    // rest of the machine (short, so that some fall between disturbances).
    double s = 1e300;
    for (int batch = 0; batch < 100; ++batch) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < steps; ++k)
        if (pc_step(sim, dt, tau.data(), tau.size(), nullptr) != PC_OK) {
          std::fprintf(stderr, "%s: %s\n", name, pc_last_error());
          return 1;
        }
      s = std::min(s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("%-10s %6d %6d %12.2f %12.0f %12.1f\n", name, n.nq, n.nv, 1e6 * s / steps, steps / s, steps * dt / s);
    pc_destroy(sim);
  }
  return 0;
}
