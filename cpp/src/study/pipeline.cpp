#include "postcapture/study/pipeline.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "postcapture/control/control.hpp"
#include "postcapture/study/envelope.hpp"
#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/algorithm/outputs.hpp"
#include "spatial/spatial.hpp"

namespace postcapture {

namespace {

const Approach& approach(const Scenario& s, const std::string& impact) {
  if (impact == "soft") return s.soft;
  if (impact == "hard") return s.hard;
  throw std::invalid_argument("impact = \"" + impact + "\": expected \"soft\" or \"hard\"");
}

// Velocity (linear, angular; orbital axes) the end effector has at contact.
Vec6 end_effector_twist(const Scenario& s, const Approach& a, const FrameState& grapple) {
  Vec6 twist;
  twist.tail<3>() = grapple.omega;
  if (a.kind == ApproachKind::Matched) {
    twist.head<3>() = grapple.velocity;
    return twist;
  }
  // Tangential velocity of the grapple point: its velocity relative to the payload's base.
  const Vec3 tangential = grapple.velocity - s.payload_velocity;
  if (tangential.norm() < 1e-12)
    throw std::invalid_argument(s.source + ": the grapple point has no tangential velocity (on the spin axis?): "
                                "the approach angle is undefined");
  const Vec3 dir = Eigen::AngleAxisd(a.angle, s.payload_spin.normalized()) * tangential.normalized();
  twist.head<3>() = a.speed * dir + (a.kind == ApproachKind::Relative ? grapple.velocity : Vec3::Zero());
  return twist;
}

std::vector<int> revolute_bodies(const Model& m) {
  std::vector<int> out;
  for (size_t i = 0; i < m.bodies.size(); ++i)
    if (m.bodies[i].joint == JointType::Revolute) out.push_back(static_cast<int>(i));
  return out;
}

ControllerConfig controller_config(const Scenario& s, const CapturedSystem& sys) {
  ControllerConfig c;
  c.control_attitude = s.control.attitude;
  c.theta_desired.resize(static_cast<Eigen::Index>(s.control.joints.size()));
  for (size_t k = 0; k < s.control.joints.size(); ++k) {
    const std::string& name = s.control.joints[k];
    int idx = -1;
    for (size_t i = 0; i < sys.model.bodies.size(); ++i)
      if (sys.model.bodies[i].name == name || sys.model.bodies[i].name == "payload." + name) idx = static_cast<int>(i);
    if (idx < 0) throw std::invalid_argument(s.source + ": control.joints: no body '" + name + "' in the captured system");
    c.joints.push_back(idx);
    // The paper returns the joints to their values at capture.
    c.theta_desired[static_cast<Eigen::Index>(k)] = sys.q[sys.model.bodies[idx].idx_q];
  }
  c.attitude_desired = sys.q.segment<4>(3);
  c.frequency = s.control.frequency;
  c.damping = s.control.damping;
  c.torque_limit = s.control.torque_limit;
  return c;
}

}  // namespace

PreImpact pre_impact_state(const Scenario& s, const std::string& impact) {
  const Approach& a = approach(s, impact);
  PreImpact pre;
  pre.payload = ImpactBody{&s.payload, s.payload_q0, VecX::Zero(s.payload.nv), s.payload_contact};
  pre.chaser = ImpactBody{&s.chaser, s.chaser_q0, VecX::Zero(s.chaser.nv), s.chaser_contact};
  VecX& vp = pre.payload.v;
  vp.head<3>() = s.payload_velocity;
  vp.segment<3>(3) = base_rotation(s.payload, s.payload_q0).transpose() * s.payload_spin;

  Data pd(s.payload);
  FrameState grapple;
  grapple.resize(s.payload.nv);
  forward_kinematics(s.payload, pd, s.payload_q0, vp);
  frame_kinematics(s.payload, pd, s.payload_contact, s.payload_q0, vp, grapple);
  const Vec6 target = end_effector_twist(s, a, grapple);

  // Unknown chaser rates: the revolute joints, and the base if it floats. Rows: the
  // end-effector twist, and zero momentum (the base rows of M v are the linear
  // momentum and the angular momentum about the base origin).
  const Model& cm = s.chaser;
  std::vector<int> cols;
  const bool floating = cm.bodies[0].joint == JointType::Free && s.chaser_base == ChaserBase::ZeroMomentum;
  if (floating)
    for (int i = 0; i < 6; ++i) cols.push_back(i);
  for (int b : revolute_bodies(cm)) cols.push_back(cm.bodies[b].idx_v);
  Data cd(cm);
  const Mat6X jc = frame_jacobian(cm, cd, s.chaser_q0, s.chaser_contact);
  const int rows = 6 + (floating ? 6 : 0);
  MatX a_mat = MatX::Zero(rows, static_cast<Eigen::Index>(cols.size()));
  VecX rhs = VecX::Zero(rows);
  a_mat.topRows(6) = jc(Eigen::all, cols);
  if (cm.bodies[0].joint == JointType::Free && s.chaser_base == ChaserBase::InertiallyFixed)
    pre.chaser.v.segment<3>(3) = base_rotation(cm, s.chaser_q0).transpose() * Vec3(0.0, -cm.orbit.rate, 0.0);
  rhs.head<6>() = target - jc * pre.chaser.v;  // the joints add to the base's own motion
  if (floating) a_mat.bottomRows(6) = mass_matrix(cm, cd, s.chaser_q0).topRows(6)(Eigen::all, cols);
  const VecX x = a_mat.completeOrthogonalDecomposition().solve(rhs);
  const double residual = (a_mat * x - rhs).norm();
  if (!(residual <= 1e-8 * std::max(1.0, rhs.norm()))) {
    std::ostringstream os;
    os << s.source << ": approach." << impact << ": the chaser cannot give its end effector the velocity "
       << target.transpose() << " (linear, angular; residual " << residual
       << "): the arm is at or near a singular configuration, or its joints cannot turn the end effector that way "
          "(a planar arm cannot follow a spin out of its plane)";
    throw std::invalid_argument(os.str());
  }
  for (size_t k = 0; k < cols.size(); ++k) pre.chaser.v[cols[k]] = x[static_cast<Eigen::Index>(k)];
  return pre;
}

namespace {

// RK4's step against the captured system's fastest dynamics at capture: its
// elastic modes and, under control, the closed loop's (Eq. 32 makes each
// controlled coordinate theta_ddot + 2 zeta omega theta_dot + omega^2 theta = 0).
// Beyond the stability limit the run is refused, beyond the accuracy limit it warns.
void check_rk4_step(const Scenario& s, const RunResult& r, double h, std::vector<std::string>& warnings) {
  std::vector<Rk4Mode> modes;
  if (std::optional<Rk4Mode> elastic = fastest_elastic_mode(r.system.model, r.system.q)) modes.push_back(*elastic);
  if (r.control)
    for (size_t k = 0; k < s.control.frequency.size(); ++k) {
      std::ostringstream what;
      what.precision(4);
      what << "control loop " << k << " (" << s.control.frequency[k] << " rad/s, damping ratio " << s.control.damping[k] << ")";
      modes.push_back({what.str(), rk4_step_limits(s.control.frequency[k], s.control.damping[k])});
    }
  bool unstable = false;
  const std::string problem = rk4_step_problem(h, modes, unstable);
  if (unstable) throw std::invalid_argument(s.source + ": " + problem + "; the run would diverge");
  if (!problem.empty()) warnings.push_back(problem + ": peaks and loads may be wrong");
}

// The per-output histories of r.trajectory: energies and outputs, joint angles and
// rates, and the torques the controller (if any) applies.
void derive_outputs(const Model& m, std::optional<FeedbackLinearization>& controller, RunResult& r) {
  r.joints = revolute_bodies(m);
  const Eigen::Index nt = r.trajectory.t.size(), nj = static_cast<Eigen::Index>(r.joints.size());
  r.joint_angles.resize(nt, nj);
  r.joint_rates.resize(nt, nj);
  r.base_torque = MatX::Zero(nt, 3);
  r.joint_torque = MatX::Zero(nt, nj);
  VecX f = VecX::Zero(m.nv);
  MatX applied;  // at the outputs, for the section loads' accelerations
  if (controller) applied.resize(nt, m.nv);
  for (Eigen::Index k = 0; k < nt; ++k) {
    const VecX q = r.trajectory.q.row(k).transpose(), v = r.trajectory.v.row(k).transpose();
    for (Eigen::Index j = 0; j < nj; ++j) {
      r.joint_angles(k, j) = q[m.bodies[r.joints[j]].idx_q];
      r.joint_rates(k, j) = v[m.bodies[r.joints[j]].idx_v];
    }
    if (!controller) continue;
    // The law is a function of the state alone, so re-evaluating it logs the torques applied.
    (*controller)(r.trajectory.t[k], q, v, f);
    applied.row(k) = f.transpose();
    if (m.bodies[0].joint == JointType::Free) r.base_torque.row(k) = f.segment<3>(3).transpose();
    for (Eigen::Index j = 0; j < nj; ++j) r.joint_torque(k, j) = f[m.bodies[r.joints[j]].idx_v];
  }
  r.history = derive_history(m, r.trajectory, applied);
}

// The provenance line of a run (no machine path: the scenario's file name only).
std::string provenance(const Scenario& s, const RunResult& r, const IntegratorOptions& io) {
  std::ostringstream os;
  os << "postcapture " << POSTCAPTURE_VERSION << "; scenario " << s.name << " ("
     << std::filesystem::path(s.source).filename().string();
  for (const Override& v : s.overrides) os << ", " << v.key << " = " << v.value;
  int beams = 0, stiffened = 0;
  for (const Model* m : {&s.chaser, &s.payload})
    for (const Body& b : m->bodies)
      if (b.flexible) ++beams, stiffened += b.beam.geometric_stiffening;
  os << "); " << r.impact << " impact, " << r.impact_model << " impact model, control " << (r.control ? "on" : "off")
     << "; beams " << (beams == 0 ? "none" : stiffened == beams ? "stiffened" : stiffened == 0 ? "linear" : "mixed")
     << "; integrator " << integrator_name(io.integrator);
  if (io.integrator == Integrator::RK4) os << " step " << io.step << " s";
  else os << " rtol " << io.rtol << " atol " << io.atol << " Newton Jacobian " << newton_jacobian_name(io.newton_jacobian);
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  os << "; written " << date;
  return os.str();
}

// The whole run in one chunk (no sink), or in chunks handed to `sink`.
RunResult run(const Scenario& s, const RunOptions& o, const ChunkSink& sink) {
  RunResult r;
  r.warnings = s.warnings;
  r.impact = o.impact.value_or(s.impact);
  r.impact_model = o.impact_model.value_or(s.impact_model);
  r.control = o.control.value_or(s.control.enabled);
  const double t_end = o.t_end.value_or(s.t_end);
  const double rate = o.output_rate.value_or(s.output_rate);
  IntegratorOptions io = s.integrator_options;
  if (o.integrator) io.integrator = *o.integrator;
  if (o.step) io.step = *o.step;
  if (io.integrator == Integrator::RK4 && rate > 0.0) io.step = rk4_step_used(io.step, 1.0 / rate);
  r.rk4_step = io.integrator == Integrator::RK4 ? io.step : 0.0;
  r.provenance = provenance(s, r, io);
  const bool streamed = static_cast<bool>(sink);
  if (const std::string why = sampling_problem(t_end, rate, io.integrator == Integrator::RK4 ? io.step : 0.0, streamed);
      !why.empty())
    throw std::invalid_argument(s.source + ": " + why);
  if (streamed && o.chunk_rows < 2)
    throw std::invalid_argument("chunk_rows = " + std::to_string(o.chunk_rows) + ": expected at least 2 outputs per chunk");

  const PreImpact pre = pre_impact_state(s, r.impact);
  ImpactOptions impact_options = s.impact_options;
  impact_options.flexible_chaser = flexible_impact_model(r.impact_model);
  r.impact_result = solve_impact(pre.chaser, pre.payload, impact_options);
  for (const Body& b : s.chaser.bodies)
    if (b.joint == JointType::Revolute && std::abs(pre.chaser.v[b.idx_v]) > Envelope::joint_rate)
      r.warnings.push_back(describe("the approach asks joint '" + b.name + "' for", std::abs(pre.chaser.v[b.idx_v]),
                                    "rad/s before the impact: the arm is near a singular configuration"));
  if (r.impact_result.condition_number > Envelope::impact_condition)
    r.warnings.push_back(describe("the impact problem's condition number is", r.impact_result.condition_number,
                                  ": the contact Jacobian is nearly singular (arm near a singular configuration)"));
  r.system = capture(pre.chaser, pre.payload, r.impact_result);
  const Model& m = r.system.model;
  if (io.integrator == Integrator::RK4) check_rk4_step(s, r, io.step, r.warnings);

  // Output times k / rate, k = 0..n, with t_end as the last one.
  const long n = std::max(1L, static_cast<long>(std::ceil(t_end * rate - 1e-9)));
  auto output_time = [&](long k) { return std::min(t_end, static_cast<double>(k) / rate); };
  const long chunk = streamed ? o.chunk_rows : n + 1;

  std::optional<FeedbackLinearization> controller;
  ClosedLoopLaw closed_loop;
  if (r.control) {
    controller.emplace(m, controller_config(s, r.system));
    closed_loop = [&](double t, const VecX& q, const VecX& v, VecX& f, VecX& v_dot) {
      controller->closed_loop(t, q, v, f, v_dot);
    };
  }
  // Peaks and crossings from every point the integrator observes, with the
  // torques the controller applies there; the per-output envelope only when the
  // outputs are all kept.
  VecX all_outputs;
  if (!streamed) {
    all_outputs.resize(n + 1);
    for (long k = 0; k <= n; ++k) all_outputs[k] = output_time(k);
  }
  ExtremesTracker tracker(m, all_outputs);
  VecX applied = VecX::Zero(m.nv);
  const VecX none;
  long steps_to_poll = 0;
  const StepObserver observe = [&](double t, const VecX& q, const VecX& v) {
    if (controller) (*controller)(t, q, v, applied);
    tracker.observe(t, q, v, controller ? applied : none);
    if (o.interrupted && --steps_to_poll <= 0) {
      steps_to_poll = o.poll_steps;
      if (o.interrupted()) throw Interrupted();
    }
  };
  VecX q = r.system.q, v = r.system.v;
  double work = 0.0;  // of the controller, over the chunks so far
  for (long first = 0;;) {
    const long last = std::min(n, first + chunk - 1);
    VecX t_out(last - first + 1);
    for (long k = first; k <= last; ++k) t_out[k - first] = output_time(k);
    r.trajectory = closed_loop ? simulate_closed_loop(m, q, v, t_out, io, closed_loop, {}, observe)
                               : simulate(m, q, v, t_out, io, {}, {}, observe);
    if (const VecX& w = r.trajectory.work; w.size()) work += w[w.size() - 1];
    r.solver += r.trajectory.stats;
    r.complete = r.trajectory.complete;
    r.rows = first + r.trajectory.t.size();
    derive_outputs(m, controller, r);
    if (sink) sink(r, first == 0);
    if (!r.complete || last == n) break;
    q = r.trajectory.q.bottomRows<1>().transpose();
    v = r.trajectory.v.bottomRows<1>().transpose();
    first = last;
  }
  r.extremes = tracker.result();
  r.extremes.applied_work = work;
  for (std::string& w : envelope_warnings(m, r.extremes, r.control, r.impact_result.kinetic_after))
    r.warnings.push_back(std::move(w));
  return r;
}

// The message of an error of the run, led by the scenario's name if it lacks it.
std::string with_source(const Scenario& s, const std::exception& e) {
  const std::string what = e.what();
  return what.rfind(s.source, 0) == 0 ? what : s.source + ": " + what;
}

}  // namespace

RunResult run_scenario(const Scenario& s, const RunOptions& o) { return run_scenario(s, o, ChunkSink{}); }

RunResult run_scenario(const Scenario& s, const RunOptions& o, const ChunkSink& sink) {
  if (o.geometric_stiffening) {
    Scenario changed = s;
    set_geometric_stiffening(changed, *o.geometric_stiffening);
    RunOptions rest = o;
    rest.geometric_stiffening.reset();
    return run_scenario(changed, rest, sink);
  }
  // Every failure names the scenario; an integration failure keeps its type and time.
  try {
    return run(s, o, sink);
  } catch (const IntegrationError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(with_source(s, e));
  } catch (const std::domain_error& e) {
    throw std::domain_error(with_source(s, e));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(with_source(s, e));
  }
}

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

namespace {

// The column names, then their units and the provenance as comment lines (which
// numpy's loadtxt and pandas' comment='#' skip).
void write_header(const RunResult& r, std::ostream& out) {
  const std::vector<std::string> cols = csv_columns(r), units = csv_units(r);
  for (size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << "\n# units: ";
  for (size_t i = 0; i < units.size(); ++i) out << (i ? "," : "") << units[i];
  out << "\n# " << r.provenance << "\n";
}

// Rows of csv_table from `first` on, each number the shortest text that reads
// back to the same double (std::to_chars: several times faster than a stream's
// formatting, which took a quarter of a run), written in blocks of rows.
void write_rows(const MatX& table, Eigen::Index first, std::ostream& out) {
  constexpr size_t kNumber = 24, kBlock = 1 << 16;  // 24: "-2.2250738585072014e-308", the longest
  std::string text;
  text.reserve(kBlock + static_cast<size_t>(table.cols()) * (kNumber + 1));
  auto flush = [&] {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    text.clear();
  };
  for (Eigen::Index k = first; k < table.rows(); ++k) {
    for (Eigen::Index j = 0; j < table.cols(); ++j) {
      char number[kNumber + 1];
      char* end = std::to_chars(number, number + kNumber, table(k, j)).ptr;
      *end = j + 1 < table.cols() ? ',' : '\n';
      text.append(number, end + 1);
    }
    if (text.size() >= kBlock) flush();
  }
  flush();
}

// A comment line (numpy's loadtxt and pandas' comment='#' skip it).
void write_end(const RunResult& r, std::ostream& out) {
  if (!r.complete) out << "# incomplete: interrupted; the rows end at the last output reached\n";
}

// Writes a file under a temporary name and renames it when complete, so that a
// file of this name is never half-written (a killed or failed write leaves only
// the temporary, which is removed on failure). A device or a pipe (/dev/null)
// is written in place: a rename would replace it with a regular file.
template <class Write>
auto write_file_atomically(const std::string& path, Write&& write) {
  namespace fs = std::filesystem;
  if (fs::exists(path) && !fs::is_regular_file(path) && !fs::is_directory(path)) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::invalid_argument("cannot write file '" + path + "'");
    return write(out);
  }
  const std::string partial = path + ".partial";
  std::ofstream out(partial, std::ios::binary);
  if (!out) throw std::invalid_argument("cannot write file '" + path + "'");
  auto result = [&] {
    try {
      return write(out);
    } catch (...) {  // e.g. the run failed: no temporary is left behind
      out.close();
      std::remove(partial.c_str());
      throw;
    }
  }();
  out.close();
  if (!out) {
    std::remove(partial.c_str());
    throw std::runtime_error("writing file '" + path + "' failed");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
  }
  return result;
}

}  // namespace

void write_csv(const RunResult& r, std::ostream& out) {
  write_header(r, out);
  write_rows(csv_table(r), 0, out);
  write_end(r, out);
}

void write_csv(const RunResult& r, const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) {
    write_csv(r, out);
    return 0;
  });
}

namespace {

// A run streamed chunk by chunk into `rows(chunk, table, from, first)`: the CSV
// table of each chunk, written from row `from` (a later chunk's first row is the
// previous one's last). With keep_every > 0, every keep_every-th row (and the
// last) is also kept in *kept.
template <class Rows>
RunResult stream_table(const Scenario& s, const RunOptions& o, Rows&& rows, long keep_every, MatX* kept) {
  std::vector<VecX> held;
  VecX last;
  long row = 0;  // index of the next row written
  RunResult r = run_scenario(s, o, [&](const RunResult& chunk, bool first) {
    const Eigen::Index from = first ? 0 : 1;
    const MatX table = csv_table(chunk);
    rows(chunk, table, from, first);
    if (!kept || keep_every <= 0) return;
    for (Eigen::Index k = from; k < table.rows(); ++k, ++row) {
      last = table.row(k).transpose();
      if (row % keep_every == 0) held.push_back(last);
    }
  });
  if (kept && keep_every > 0) {
    if ((row - 1) % keep_every != 0 && last.size()) held.push_back(last);
    kept->resize(static_cast<Eigen::Index>(held.size()), last.size());
    for (size_t k = 0; k < held.size(); ++k) kept->row(static_cast<Eigen::Index>(k)) = held[k].transpose();
  }
  return r;
}

// A Python string literal of a column name (the .npy header is a Python dict).
std::string python_literal(const std::string& name) {
  std::string out = "'";
  for (const char c : name) {
    if (c == '\\' || c == '\'') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out += c;
    }
  }
  return out + "'";
}

// The header of a .npy file of `rows` records of float64 fields named `columns`,
// padded to `size` bytes (0: the smallest multiple of 64 with room for any row
// count, so that the header can be rewritten in place once the rows are known).
// Format 1.0; 2.0 if the header outgrows its 16-bit length; 3.0 (UTF-8) for
// names that are not ASCII.
std::string npy_header(const std::vector<std::string>& columns, long rows, size_t size) {
  const uint16_t probe = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  std::string dict = "{'descr': [";
  bool ascii = true;
  for (const std::string& c : columns) {
    for (const char ch : c) ascii = ascii && static_cast<unsigned char>(ch) < 0x80;
    dict += "(" + python_literal(c) + (little ? ", '<f8'), " : ", '>f8'), ");
  }
  dict += "], 'fortran_order': False, 'shape': (" + std::to_string(rows) + ",), }";
  constexpr size_t kRoom = 20;  // digits of any row count
  const bool wide = !ascii || 10 + dict.size() + kRoom + 64 > 0xffff;
  const size_t prefix = wide ? 12 : 10;
  if (size == 0) size = (prefix + dict.size() + kRoom + 1 + 63) / 64 * 64;
  std::string h = "\x93NUMPY";
  h += static_cast<char>(!ascii ? 3 : wide ? 2 : 1);
  h += '\0';
  const size_t length = size - prefix;
  for (size_t byte = 0; byte < prefix - 8; ++byte) h += static_cast<char>((length >> (8 * byte)) & 0xff);
  h += dict;
  h.append(size - h.size() - 1, ' ');
  return h + '\n';
}

}  // namespace

RunResult run_scenario_to_csv(const Scenario& s, const RunOptions& o, std::ostream& out, long keep_every,
                              MatX* kept) {
  auto rows = [&](const RunResult& chunk, const MatX& table, Eigen::Index from, bool first) {
    if (first) write_header(chunk, out);
    write_rows(table, from, out);
  };
  RunResult r = stream_table(s, o, rows, keep_every, kept);
  write_end(r, out);
  return r;
}

RunResult run_scenario_to_csv(const Scenario& s, const RunOptions& o, const std::string& path, long keep_every,
                              MatX* kept) {
  return write_file_atomically(path, [&](std::ostream& out) { return run_scenario_to_csv(s, o, out, keep_every, kept); });
}

std::string run_stem(const Scenario& scenario, const RunOptions& options) {
  const bool control = options.control.value_or(scenario.control.enabled);
  bool linear = false;
  if (options.geometric_stiffening) {
    linear = !*options.geometric_stiffening;
  } else {
    int beams = 0, stiffened = 0;
    for (const Model* m : {&scenario.chaser, &scenario.payload})
      for (const Body& b : m->bodies)
        if (b.flexible) ++beams, stiffened += b.beam.geometric_stiffening;
    linear = beams > 0 && stiffened == 0;
  }
  std::string stem = scenario.name + "_" + options.impact.value_or(scenario.impact) + "_" +
                     options.impact_model.value_or(scenario.impact_model) + "_" +
                     (control ? "controlled" : "uncontrolled") + (linear ? "_linear" : "");
  if (scenario.overrides.empty()) return stem;
  // Studies of one scenario with different overrides keep their own files in one
  // folder: 32 bits of the overrides' FNV-1a hash (each output's provenance lists them).
  std::uint64_t hash = 14695981039346656037ull;
  for (const Override& v : scenario.overrides)
    for (const char c : v.key + "=" + v.value + "\n") hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(hash >> 32));
  return stem + "_set-" + hex;
}

RunResult run_scenario_to_npy(const Scenario& s, const RunOptions& o, const std::string& path) {
  return write_file_atomically(path, [&](std::ostream& out) {
    std::vector<std::string> columns;
    size_t header = 0;
    long count = 0;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    auto rows = [&](const RunResult& chunk, const MatX& table, Eigen::Index from, bool first) {
      if (first) {
        columns = csv_columns(chunk);
        for (size_t i = 0; i < columns.size(); ++i)
          for (size_t j = 0; j < i; ++j)
            if (columns[i] == columns[j])
              throw std::invalid_argument("column '" + columns[i] + "' appears twice (a body's name makes another's column): a .npy file needs distinct names");
        const std::string h = npy_header(columns, 0, 0);
        header = h.size();
        out.write(h.data(), static_cast<std::streamsize>(h.size()));
      }
      const RowMajor part = table.bottomRows(table.rows() - from);
      out.write(reinterpret_cast<const char*>(part.data()), static_cast<std::streamsize>(part.size() * sizeof(double)));
      count += part.rows();
    };
    RunResult r = stream_table(s, o, rows, 0, nullptr);
    const std::string h = npy_header(columns, count, header);  // the row count, now known
    out.seekp(0);
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    return r;
  });
}

}  // namespace postcapture
