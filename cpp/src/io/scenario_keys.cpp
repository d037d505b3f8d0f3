// The scenario-file reference: every key the reader of scenario.cpp asks for, with
// its type, unit, default and meaning. tests/python/test_scenario_keys.py checks
// that this table and the reader agree; the docs site's reference is generated
// from it.
#include <map>
#include <sstream>
#include <stdexcept>

#include "postcapture/io/scenario.hpp"

namespace postcapture {

namespace {

std::string number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

const char* kRequired = "required";

// The keys of a frame on a body (a mount or a contact), below `at`.
void frame_keys(std::vector<ScenarioKey>& out, const std::string& at, const std::string& what) {
  out.push_back({at + ".station", "number", "m", "0",
                 "Where along the beam of a flexible " + what + " the frame sits (0 to the beam's length); the frame "
                 "follows the deflected beam there (ignored on a rigid body)."});
  out.push_back({at + ".offset", "array of 3 numbers", "m", "[0, 0, 0]",
                 "Constant offset of the frame from that point, in the body's (deformed) frame there."});
  out.push_back({at + ".rotation", "table", "", "no rotation",
                 "Constant rotation of the frame after the offset: an axis and an angle."});
  out.push_back({at + ".rotation.axis", "array of 3 numbers", "", kRequired,
                 "Axis of the rotation, in the frame before it (any nonzero length; normalized)."});
  out.push_back({at + ".rotation.angle_deg", "number", "deg", kRequired,
                 "Angle of the rotation about its axis (right-handed)."});
}

// The keys of one system, chaser or payload (`side`); only the chaser's root has a pose.
void system_keys(std::vector<ScenarioKey>& out, const std::string& side) {
  const std::string sys = side == "chaser" ? "The spacecraft and its manipulator" : "The captured payload";
  out.push_back({side, "table", "", kRequired, sys + ": its bodies and where it is touched."});
  const std::string b = side + ".bodies[*]";
  out.push_back({side + ".bodies", "array of tables", "", kRequired,
                 "The bodies of the " + side + ", parents before children; the first is the root (rigid)."});
  out.push_back({b + ".name", "string", "", kRequired, "Name of the body, unique within the system."});
  out.push_back({b + ".parent", "string", "", "required (not on the root)",
                 "Name of an earlier body this one is jointed to; the root has none."});
  out.push_back({b + ".joint", "string", "", "root: \"free\"; other bodies: required",
                 "Root: \"free\" (6 DoF, floating) or \"fixed\"" +
                     std::string(side == "payload" ? " (the payload's root must be \"free\")" : "") +
                     "; other bodies: \"revolute\" or \"fixed\" to the parent."});
  out.push_back({b + ".axis", "array of 3 numbers", "", "required (revolute joints)",
                 "Revolute joint axis in the joint (mount) frame (any nonzero length; normalized)."});
  out.push_back({b + ".angle_deg", "number", "deg", "0",
                 "Initial angle of a revolute joint, right-handed about its axis, from the mount frame."});
  out.push_back({b + ".mount", "table", "", "the parent's frame origin",
                 "Where on the parent the joint frame sits (station, offset, rotation)."});
  frame_keys(out, b + ".mount", "parent");
  out.push_back({b + ".mass", "number", "kg", "required (rigid bodies)", "Mass of a rigid body (> 0)."});
  out.push_back({b + ".com", "array of 3 numbers", "m", "[0, 0, 0]", "Centre of mass of a rigid body, body frame."});
  out.push_back({b + ".inertia", "array of 3 numbers or 3 x 3 array", "kg m^2", "required (rigid bodies)",
                 "Inertia of a rigid body about its centre of mass, body axes: [Ixx, Iyy, Izz] or the full matrix."});
  if (side == "chaser") {
    out.push_back({b + ".position", "array of 3 numbers", "m", "[0, 0, 0]",
                   "Root only: initial position of the base origin in the orbital frame."});
    out.push_back({b + ".attitude_deg", "array of 3 numbers", "deg", "[0, 0, 0]",
                   "Root only: initial (pitch, roll, yaw) of the base relative to the orbital frame, "
                   "R = Ry(pitch) Rx(roll) Rz(yaw)."});
  }
  const std::string beam = b + ".beam";
  out.push_back({beam, "table", "", "none (a rigid body)",
                 "Makes the body a uniform Euler-Bernoulli beam along its local +x, clamped at its joint frame."});
  out.push_back({beam + ".length", "number", "m", kRequired, "Length of the beam (> 0)."});
  out.push_back({beam + ".mass", "number", "kg", kRequired, "Total mass of the beam (uniform line density)."});
  for (const char* dir : {"y", "z"}) {
    const std::string d = dir;
    out.push_back({beam + ".modes_" + d, "integer", "", "0",
                   "Bending shape functions (bending_shapes) of deflection along local " + d +
                       " (at least one mode in modes_y, modes_z or modes_torsion)."});
    out.push_back({beam + ".ei_" + d, "number", "N m^2", "required if modes_" + d + " > 0, else 0",
                   "Bending stiffness of deflection along local " + d + "."});
  }
  out.push_back({beam + ".modes_torsion", "integer", "", "0",
                 "Clamped-free torsion modes about local x."});
  out.push_back({beam + ".gj", "number", "N m^2", "required if modes_torsion > 0, else 0", "Torsional stiffness."});
  out.push_back({beam + ".polar_inertia", "number", "kg m", "required if modes_torsion > 0, else 0",
                 "Polar mass moment of inertia per unit length."});
  out.push_back({beam + ".damping_ratio", "number", "fraction of critical", "0", "Modal (structural) damping ratio."});
  out.push_back({beam + ".tip_mass", "number", "kg", "0", "Rigid point mass at the beam's tip."});
  out.push_back({beam + ".tip_inertia", "array of 3 numbers or 3 x 3 array", "kg m^2", "zero",
                 "Inertia of the tip body about the tip point, tip frame."});
  out.push_back({beam + ".geometric_stiffening", "boolean", "", "true",
                 "Foreshortening in the kinematics (tension and spin stiffen the beam, compression softens it); "
                 "false: the paper's linear modal beam."});
  out.push_back({beam + ".bending_shapes", "string", "", "\"cantilever\"",
                 "Shape functions of both bending planes. cantilever: the clamped-free eigenfunctions (the paper's; "
                 "unit tip value). tip-load: the static deflections under a tip force (unit tip value) and under a tip "
                 "moment with the tip held (unit peak), then clamped-clamped eigenfunctions; a link loaded at its tip "
                 "by a joint or a payload needs far fewer of them. pinned, clamped: the eigenfunctions of the beam "
                 "pinned (a free joint: no root moment) or clamped at its root and carrying its tip_mass and "
                 "tip_inertia (unit mean square; tip body up to 1e4 times the beam's mass, and mass x length^2)."});
  out.push_back({side + ".contact", "table", "", kRequired, "The frame where the " + side + " is touched at capture."});
  out.push_back({side + ".contact.body", "string", "", kRequired, "Name of the body that carries the contact frame."});
  frame_keys(out, side + ".contact", "body");
}

std::vector<ScenarioKey> make_keys() {
  const IntegratorOptions integrator;
  const ImpactOptions impact;
  using lim = IntegratorLimits;
  std::vector<ScenarioKey> k = {
      {"name", "string", "", kRequired, "Name of the scenario (names its runs' outputs)."},
      {"description", "string", "", "\"\"", "One line saying what the scenario is."},
      {"orbit", "table", "", kRequired, "The circular reference orbit, or free space."},
      {"orbit.free_space", "boolean", "", "false",
       "true: no orbit and no gravity (orbital rate 0); altitude_km must then be absent."},
      {"orbit.altitude_km", "number", "km", "required unless free_space",
       "Altitude of the circular orbit above the equatorial radius 6378.137 km; the orbital rate is "
       "sqrt(mu / r^3)."},
  };
  system_keys(k, "chaser");
  system_keys(k, "payload");
  const std::vector<ScenarioKey> rest = {
      {"payload.initial", "table", "", kRequired, "The payload's motion before the capture."},
      {"payload.initial.velocity", "array of 3 numbers", "m/s", "[0, 0, 0]",
       "Velocity of the payload's base origin, orbital axes (components at most 1e4)."},
      {"payload.initial.spin_rate_rpm", "number", "rpm", kRequired, "Spin rate of the payload."},
      {"payload.initial.spin_axis", "array of 3 numbers", "", "[0, 1, 0]",
       "Spin axis, orbital axes (any nonzero length; normalized); [0, 1, 0] is the orbit normal."},
      {"approach", "table", "", kRequired, "How the chaser moves just before contact."},
      {"approach.chaser_base", "string", "", "\"zero-momentum\"",
       "\"zero-momentum\": the base floats with zero momentum relative to the orbital frame (its rates follow from "
       "the arm's); \"at-rest\": the base is at rest in the orbital frame (turning with it at the orbital rate); "
       "\"inertially-fixed\": the base does not turn in inertial space (-orbital rate about the orbit normal)."},
  };
  k.insert(k.end(), rest.begin(), rest.end());
  for (const char* variant : {"soft", "hard"}) {
    const std::string a = std::string("approach.") + variant;
    k.push_back({a, "table", "", kRequired, std::string("The end effector's motion before the ") + variant + " impact."});
    k.push_back({a + ".kind", "string", "", kRequired,
                 "\"matched\": the end effector moves with the grapple point (no impulse); \"absolute\": it moves "
                 "at speed and angle_deg; \"relative\": the grapple point's velocity plus speed at angle_deg. Not "
                 "\"matched\" needs a spinning payload."});
    k.push_back({a + ".speed", "number", "m/s", "required unless kind = \"matched\"",
                 "End-effector speed (absolute) or speed relative to the grapple point (relative)."});
    k.push_back({a + ".angle_deg", "number", "deg", "required unless kind = \"matched\"",
                 "Direction of that velocity: the grapple point's tangential velocity turned by this angle about "
                 "the payload's spin axis."});
  }
  const std::vector<ScenarioKey> tail = {
      {"impact", "table", "", kRequired,
       "The capture: a plastic weld of the payload to the end effector (restitution and normal are refused)."},
      {"impact.default", "string", "", "\"hard\"", "The approach run by default: \"soft\" or \"hard\"."},
      {"impact.model", "string", "", "\"flexible\"",
       "\"flexible\": the beams' elastic coordinates take part in the impact; \"rigid\": they are held during it."},
      {"impact.contact", "string", "", "\"weld\"",
       "\"weld\" (6 rows: equal linear and angular velocity); \"point\" is refused, a capture being a weld."},
      {"impact.rank_tolerance", "number", "", number(impact.rank_tolerance),
       "Rank tolerance on the singular values of the contact Jacobian, relative to the largest."},
      {"control", "table", "", "no controller", "The feedback-linearization controller (paper Eqs. 26-32)."},
      {"control.enabled", "boolean", "", "false", "Whether runs are controlled by default (--control on|off)."},
      {"control.attitude", "boolean", "", "true", "Control the base attitude (the first three controlled coordinates)."},
      {"control.joints", "array of strings", "", "[]",
       "Names of the bodies whose revolute joints are controlled, each once."},
      {"control.frequency", "number or array of numbers", "rad/s", "required if enabled",
       "Natural frequency of each controlled coordinate (attitude x, y, z, then the joints): 1 number for all or "
       "one per coordinate, >= 0."},
      {"control.damping", "number or array of numbers", "", "required if enabled",
       "Damping ratio of each controlled coordinate, as frequency."},
      {"control.torque_limit", "number or array of numbers", "N m", "no limit",
       "Saturation of each controlled coordinate's torque, as frequency, > 0."},
      {"simulation", "table", "", kRequired, "The time integration after the capture."},
      {"simulation.t_end", "number", "s", kRequired,
       "Duration simulated after the capture (> 0, at most " + number(lim::t_end_max) + ")."},
      {"simulation.output_rate", "number", "Hz", kRequired,
       "Output rows per second (t_end x output_rate at most " + number(lim::rows_max) + " rows held in memory)."},
      {"simulation.integrator", "string", "", "\"" + integrator_name(integrator.integrator) + "\"",
       "\"cvode-adams\", \"cvode-bdf\" (SUNDIALS CVODE, variable step) or \"rk4\" (fixed step)."},
      {"simulation.newton_jacobian", "string", "", "\"" + newton_jacobian_name(integrator.newton_jacobian) + "\"",
       "Jacobian of CVODE's Newton iterations: \"elastic\" (the beams' stiffness and damping and the applied "
       "torques' derivatives, through the mass matrix: one mass matrix per Jacobian), \"difference-quotient\" "
       "(CVODE's, of the whole right-hand side) or \"structured\"."},
      {"simulation.rtol", "number", "", number(integrator.rtol),
       "CVODE relative tolerance."},
      {"simulation.atol", "number", "", number(integrator.atol),
       "CVODE absolute tolerance."},
      {"simulation.step", "number", "s", number(integrator.step),
       "RK4 step."},
      {"simulation.max_step", "number", "s", number(integrator.max_step),
       "Largest CVODE step; 0: no limit."},
      {"simulation.max_steps", "integer", "", number(static_cast<double>(integrator.max_steps)),
       "Most CVODE steps between two outputs."},
  };
  k.insert(k.end(), tail.begin(), tail.end());

  // The values the reader accepts: it validates with these bounds and choices.
  auto key = [&](const std::string& path) -> ScenarioKey& {
    for (ScenarioKey& e : k)
      if (e.path == path) return e;
    throw std::logic_error("scenario_keys: no key " + path);
  };
  auto bounds = [&](const std::string& path, double low, double high) { key(path).low = low, key(path).high = high; };
  // Bounded below by 0 only: > 0 (open) or >= 0.
  auto at_least_zero = [&](const std::string& path, bool open) { key(path).low = 0.0, key(path).low_open = open; };
  const double turns = 360.0 * kMaxJointTurns;
  for (ScenarioKey& e : k)
    if (e.unit == "deg") e.low = -turns, e.high = turns;  // ten turns at most
  bounds("orbit.altitude_km", 1e-3, 1e6);
  for (const char* side : {"chaser", "payload"}) {
    const std::string beam = std::string(side) + ".bodies[*].beam.";
    for (const char* modes : {"modes_y", "modes_z", "modes_torsion"}) bounds(beam + modes, 0, BeamProperties::kMaxModes);
    key(beam + "bending_shapes").choices = bending_shapes_names();
    for (const char* positive : {"length", "mass"}) at_least_zero(beam + positive, true);
    // ei_y ... polar_inertia: > 0 where the beam has modes of theirs (the reader's rule).
    for (const char* nonnegative : {"ei_y", "ei_z", "gj", "polar_inertia", "damping_ratio", "tip_mass"})
      at_least_zero(beam + nonnegative, false);
    at_least_zero(std::string(side) + ".bodies[*].mass", true);
    at_least_zero(std::string(side) + ".bodies[*].mount.station", false);
    at_least_zero(std::string(side) + ".contact.station", false);
    key(std::string(side) + ".bodies[*].joint").choices = {"free", "fixed", "revolute"};
  }
  bounds("payload.initial.spin_rate_rpm", -1e4, 1e4);
  key("approach.chaser_base").choices = {"zero-momentum", "at-rest", "inertially-fixed"};
  for (const char* variant : {"soft", "hard"}) {
    const std::string a = std::string("approach.") + variant;
    key(a + ".kind").choices = {"matched", "absolute", "relative"};
    bounds(a + ".speed", 0.0, 1e4);
  }
  key("impact.default").choices = {"soft", "hard"};
  key("impact.model").choices = {"flexible", "rigid"};
  key("impact.contact").choices = {"weld", "point"};
  bounds("impact.rank_tolerance", 1e-15, 0.1);
  key("simulation.integrator").choices = integrator_names();
  key("simulation.newton_jacobian").choices = newton_jacobian_names();
  at_least_zero("simulation.t_end", true);
  at_least_zero("simulation.output_rate", true);
  bounds("simulation.rtol", lim::rtol_min, lim::tol_max);
  bounds("simulation.atol", lim::atol_min, lim::tol_max);
  bounds("simulation.step", lim::step_min, lim::step_max);
  bounds("simulation.max_step", 0.0, 1e6);
  bounds("simulation.max_steps", 1, 1e8);
  return k;
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = make_keys();
  return keys;
}

const ScenarioKey& scenario_key(const std::string& pattern) {
  static const std::map<std::string, const ScenarioKey*> by_path = [] {
    std::map<std::string, const ScenarioKey*> out;
    for (const ScenarioKey& k : scenario_keys()) out[k.path] = &k;
    return out;
  }();
  const auto found = by_path.find(pattern);
  if (found == by_path.end()) throw std::logic_error("the scenario reader asks for " + pattern + ", which the schema lacks");
  return *found->second;
}

}  // namespace postcapture
