// The capture study of one scenario: pre-impact states -> impact map -> combined
// system -> post-capture simulation -> time histories, and their CSV form.
#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "postcapture/control/brake.hpp"
#include "postcapture/study/extremes.hpp"
#include "postcapture/study/history.hpp"
#include "postcapture/study/limits.hpp"
#include "postcapture/impact/impact.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/io/scenario.hpp"
#include "postcapture/study/pre_impact.hpp"

namespace postcapture {

// Choices that override the scenario file (unset: the file's value).
struct RunOptions {
  std::optional<std::string> impact;        // "soft" or "hard"
  std::optional<std::string> impact_model;  // "flexible" or "rigid"
  std::optional<bool> control;
  std::optional<double> t_end;              // s
  std::optional<double> output_rate;        // Hz
  std::optional<Integrator> integrator;
  std::optional<double> step;               // RK4 step, s
  std::optional<bool> geometric_stiffening; // every beam of both systems (false: the paper's linear beams)
  // Polled every poll_steps steps of the integrator (a count, not a clock, so
  // that where a run stops depends on the run alone); true stops it and the
  // result holds the outputs reached (complete = false).
  std::function<bool()> interrupted;
  long poll_steps = 100;
  long chunk_rows = 10000;                  // outputs per chunk of a streamed run
};

struct RunResult {
  std::string impact, impact_model;         // the variant run
  bool control = false;
  ImpactResult impact_result;
  CapturedSystem system;                    // combined model and its post-impact state
  Trajectory trajectory;                    // of system.model, t from 0 at capture
  SolverStats solver;                       // what the integration took, over all chunks
  IntegratorOptions integrator_options;     // as the run used them: the options' over the file's, RK4's step as taken
  double rk4_step = 0.0;                    // the RK4 step taken (the output interval in whole steps), s; 0: CVODE
  History history;                          // attitude, energies, momenta, tips, root moments
  Extremes extremes;                        // peaks and crossings of the continuous solution
  LimitCounts limits;                       // the controller's limits met (no coordinates without control)
  std::vector<BrakeEvent> brake_events;     // the brakes' changes (released, slipped, held), in time order
  std::vector<int> joints;                  // revolute bodies of system.model
  MatX joint_angles, joint_rates;           // N x joints, rad, rad/s
  MatX base_torque;                         // N x 3, applied to the base, body axes, N m
  MatX joint_torque;                        // N x joints, N m (zero on passive joints)
  bool complete = true;                     // false: interrupted, the histories end at the last output reached
  long rows = 0;                            // output rows of the whole run (all chunks of a streamed one)
  std::vector<std::string> warnings;        // where the run left the model's validity envelope
  // Where the run came from: version, scenario (file name, overrides), variant,
  // beams, integrator and tolerances, UTC date; a comment line of the CSV.
  std::string provenance;
};

RunResult run_scenario(const Scenario& scenario, const RunOptions& options = {});

// A streamed run: the outputs come chunk by chunk (RunOptions::chunk_rows outputs;
// the integrator restarts from the state at each chunk's first output, which
// repeats the previous chunk's last), each as a RunResult with that chunk's
// trajectory and histories, so that memory does not grow with t_end; `first`
// marks the first chunk. The returned result holds the whole run's impact,
// extremes and warnings, and the last chunk's histories.
using ChunkSink = std::function<void(const RunResult& chunk, bool first)>;
RunResult run_scenario(const Scenario& scenario, const RunOptions& options, const ChunkSink& sink);

}  // namespace postcapture
