// The one table of a run's output columns: names, units and meanings, and the
// values, from which the CSV and .npy writers and the Python Datasets all take them.
#pragma once

#include <string>
#include <vector>

#include "postcapture/study/pipeline.hpp"

namespace postcapture {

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

}  // namespace postcapture
