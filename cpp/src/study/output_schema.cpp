#include "postcapture/study/output_schema.hpp"

#include "postcapture/algorithm/outputs.hpp"

namespace postcapture {

namespace {
// The one table of output columns: the histories of a trajectory of model m and,
// for a run (`run` not null), its joint angles, rates and applied torques. Names
// with their units and meanings (output_fields) and their values (output_table),
// in the same order.
std::vector<OutputField> output_fields(const Model& m, const std::vector<int>& flexible, const RunResult* run) {
  std::vector<OutputField> c = {{"t", "s", "time from the start (the capture, in a run)"},
                                {"pitch", "rad", "base pitch about the orbit normal, relative to the orbital frame"},
                                {"roll", "rad", "base roll relative to the orbital frame"},
                                {"yaw", "rad", "base yaw relative to the orbital frame"}};
  const std::vector<int> none;
  const std::vector<int>& joints = run ? run->joints : none;
  for (int j : joints) c.push_back({"theta_" + m.bodies[j].name, "rad", "joint angle of " + m.bodies[j].name});
  for (int j : joints) c.push_back({"rate_" + m.bodies[j].name, "rad/s", "joint rate of " + m.bodies[j].name});
  for (int b : flexible)
    for (auto [p, unit, what] : {std::tuple{"tip_y_", "m", "tip deflection along y (root frame) of "},
                                 {"tip_z_", "m", "tip deflection along z (root frame) of "},
                                 {"tip_twist_", "rad", "tip twist of "}})
      c.push_back({p + m.bodies[b].name, unit, what + m.bodies[b].name});
  for (int b : flexible)
    for (auto [p, what] : {std::pair{"moment_y_", "root bending moment toward y of "},
                           {"moment_z_", "root bending moment toward z of "}, {"torsion_", "root torsion of "}})
      c.push_back({p + m.bodies[b].name, "N m", what + m.bodies[b].name});
  for (int b : flexible) {
    const std::string& n = m.bodies[b].name;
    const std::string how = " by force summation, of " + n;
    c.push_back({"section_axial_" + n, "N", "root section's axial force (positive in tension)" + how});
    c.push_back({"section_shear_y_" + n, "N", "root section's shear along y" + how});
    c.push_back({"section_shear_z_" + n, "N", "root section's shear along z" + how});
    c.push_back({"section_torsion_" + n, "N m", "root section's torsion" + how});
    c.push_back({"section_moment_y_" + n, "N m", "root section's bending moment toward y" + how});
    c.push_back({"section_moment_z_" + n, "N m", "root section's bending moment toward z" + how});
    c.push_back({"span_moment_" + n, "N m", "largest bending moment over the span's stations" + how});
    c.push_back({"span_station_" + n, "m", "station of the largest bending moment over the span of " + n});
  }
  c.push_back({"kinetic", "J", "kinetic energy relative to the orbital frame"});
  c.push_back({"elastic", "J", "elastic energy"});
  c.push_back({"gravitational", "J", "gravitational and centrifugal potential energy"});
  c.push_back({"jacobi", "J", "Jacobi integral (kinetic + elastic + gravitational)"});
  for (const char* a : {"x", "y", "z"})
    c.push_back({std::string("p_") + a, "kg m/s", std::string("linear momentum along orbital ") + a});
  for (const char* a : {"x", "y", "z"})
    c.push_back({std::string("h_") + a, "kg m^2/s", std::string("angular momentum about the orbital origin, ") + a});
  if (!run) return c;
  for (const char* a : {"x", "y", "z"})
    c.push_back({std::string("tau_base_") + a, "N m", std::string("torque applied to the base about its body ") + a});
  for (int j : joints) c.push_back({"tau_" + m.bodies[j].name, "N m", "torque applied at the joint of " + m.bodies[j].name});
  return c;
}

MatX output_table(const Trajectory& tr, const History& h, const RunResult* run) {
  const Eigen::Index n = tr.t.size();
  std::vector<MatX> blocks = {tr.t, h.attitude};
  if (run) blocks.insert(blocks.end(), {run->joint_angles, run->joint_rates});
  for (const MatX& d : h.tip_deflection) blocks.push_back(d);
  for (const MatX& d : h.root_moment) blocks.push_back(d);
  for (size_t j = 0; j < h.section_root.size(); ++j) blocks.insert(blocks.end(), {h.section_root[j], h.span_peak[j]});
  for (const VecX* e : {&h.kinetic, &h.elastic, &h.gravitational, &h.jacobi}) blocks.push_back(*e);
  blocks.push_back(h.linear_momentum);
  blocks.push_back(h.angular_momentum);
  if (run) blocks.insert(blocks.end(), {run->base_torque, run->joint_torque});
  Eigen::Index cols = 0;
  for (const MatX& b : blocks) cols += b.cols();
  MatX out(n, cols);
  Eigen::Index c = 0;
  for (const MatX& b : blocks) {
    out.middleCols(c, b.cols()) = b;
    c += b.cols();
  }
  return out;
}
}  // namespace

std::vector<OutputField> csv_fields(const RunResult& r) {
  return output_fields(r.system.model, r.history.flexible_bodies, &r);
}

std::vector<std::string> csv_columns(const RunResult& r) {
  std::vector<std::string> out;
  for (const OutputField& f : csv_fields(r)) out.push_back(f.name);
  return out;
}

std::vector<std::string> csv_units(const RunResult& r) {
  std::vector<std::string> out;
  for (const OutputField& f : csv_fields(r)) out.push_back(f.unit);
  return out;
}

MatX csv_table(const RunResult& r) { return output_table(r.trajectory, r.history, &r); }

std::vector<OutputField> history_fields(const Model& model, const History& history) {
  return output_fields(model, history.flexible_bodies, nullptr);
}

MatX history_table(const Trajectory& trajectory, const History& history) {
  return output_table(trajectory, history, nullptr);
}


}  // namespace postcapture
