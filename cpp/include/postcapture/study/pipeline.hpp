// The capture study of one scenario: pre-impact states -> impact map -> combined
// system -> post-capture simulation -> time histories, and their CSV form.
#pragma once

#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "postcapture/study/extremes.hpp"
#include "postcapture/study/history.hpp"
#include "postcapture/impact/impact.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/io/scenario.hpp"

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

// The two systems just before contact, with the velocities the scenario asks for:
// the payload spinning, the end effector moving as the approach variant says,
// the chaser's other rates from its base condition (zero momentum or base at
// rest), elastic rates zero. Throws std::invalid_argument if the end-effector
// motion cannot be produced by the chaser's joints (singular arm).
struct PreImpact {
  ImpactBody chaser, payload;
};
PreImpact pre_impact_state(const Scenario& scenario, const std::string& impact);

struct RunResult {
  std::string impact, impact_model;         // the variant run
  bool control = false;
  ImpactResult impact_result;
  CapturedSystem system;                    // combined model and its post-impact state
  Trajectory trajectory;                    // of system.model, t from 0 at capture
  SolverStats solver;                       // what the integration took, over all chunks
  double rk4_step = 0.0;                    // the RK4 step taken (the output interval in whole steps), s; 0: CVODE
  History history;                          // attitude, energies, momenta, tips, root moments
  Extremes extremes;                        // peaks and crossings of the continuous solution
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

// The file stem of a run's outputs: <name>_<impact>_<impact model>_<controlled or
// uncontrolled>, with _linear when every beam is the paper's linear beam, and
// _set-<8 hex digits of a hash of the overrides> when the scenario has any.
std::string run_stem(const Scenario& scenario, const RunOptions& options = {});

// A streamed run: the outputs come chunk by chunk (RunOptions::chunk_rows outputs;
// the integrator restarts from the state at each chunk's first output, which
// repeats the previous chunk's last), each as a RunResult with that chunk's
// trajectory and histories, so that memory does not grow with t_end; `first`
// marks the first chunk. The returned result holds the whole run's impact,
// extremes and warnings, and the last chunk's histories.
using ChunkSink = std::function<void(const RunResult& chunk, bool first)>;
RunResult run_scenario(const Scenario& scenario, const RunOptions& options, const ChunkSink& sink);

// The run streamed into a CSV file (written under a temporary name, renamed when
// complete) or stream: memory independent of t_end. With keep_every > 0, every
// keep_every-th row (and the last) is also kept in *kept (CSV columns), for
// figures of a run too long to hold.
RunResult run_scenario_to_csv(const Scenario& scenario, const RunOptions& options, const std::string& path,
                              long keep_every = 0, MatX* kept = nullptr);
RunResult run_scenario_to_csv(const Scenario& scenario, const RunOptions& options, std::ostream& out,
                              long keep_every = 0, MatX* kept = nullptr);

// The run streamed into a NumPy .npy file (written under a temporary name, renamed
// when complete): one record per output time, of float64 fields named as the CSV
// columns below, so that numpy.load(path)["t"] is a column and
// numpy.lib.recfunctions.structured_to_unstructured(numpy.load(path)) the CSV
// table. An interrupted run's file holds the rows reached.
RunResult run_scenario_to_npy(const Scenario& scenario, const RunOptions& options, const std::string& path);

// CSV of a run: the column names, then two comment lines -- "# units: s,rad,..."
// (one per column) and "# " + the run's provenance --, then one row per output
// time (SI units, angles in rad; numbers read back to the same doubles). Columns:
//   t                                   s, from capture
//   pitch, roll, yaw                    base attitude relative to the orbital frame
//   theta_<body>, rate_<body>           each revolute joint: angle, rate
//   tip_y_<body>, tip_z_<body>, tip_twist_<body>     each flexible body: tip deflection
//   moment_y_<body>, moment_z_<body>, torsion_<body> modal root moments EI w''(0), GJ phi'(0)
//   section_axial_<body>, section_shear_y_<body>, section_shear_z_<body>,
//   section_torsion_<body>, section_moment_y_<body>, section_moment_z_<body>
//                                       root section loads by force summation (history.hpp)
//   span_moment_<body>, span_station_<body>          the largest bending moment over the
//                                       span's stations (both ends and 9 between), its station
//   kinetic, elastic, gravitational, jacobi           energies, J
//   p_x, p_y, p_z, h_x, h_y, h_z        linear momentum, angular momentum about the orbital origin
//   tau_base_x, tau_base_y, tau_base_z  applied base torque, body axes
//   tau_<body>                          applied joint torque
// The columns are defined once, with their units and meanings: csv_fields (the
// Python package's result Datasets take their names, units and long names from it).
struct OutputField {
  std::string name, unit, meaning;
};
std::vector<OutputField> csv_fields(const RunResult& result);
std::vector<std::string> csv_columns(const RunResult& result);
std::vector<std::string> csv_units(const RunResult& result);  // of each column: s, rad, rad/s, m, N m, J, ...
MatX csv_table(const RunResult& result);
// The histories of a trajectory of `model` (derive_history) as the same kind of
// table: a run's columns without its joint-angle, joint-rate and torque columns
// (t, pitch, roll, yaw, tip_*, moment_*, torsion_*, energies, p_*, h_*).
std::vector<OutputField> history_fields(const Model& model, const History& history);
MatX history_table(const Trajectory& trajectory, const History& history);
void write_csv(const RunResult& result, std::ostream& out);
void write_csv(const RunResult& result, const std::string& path);

}  // namespace postcapture
