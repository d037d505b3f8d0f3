// A capture scenario read from a TOML file: the chaser (spacecraft + manipulator)
// and payload models, their pre-impact states, the impact and controller options,
// and the simulation settings. The file format is documented in the shipped
// scenario files (python/postcapture/scenarios/*.toml), which use every key.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "postcapture/control/control.hpp"
#include "postcapture/impact/impact.hpp"
#include "postcapture/io/urdf.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/solver/integrator_names.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

// How the end effector moves just before contact, relative to the payload's
// grapple point (whose velocity follows from the payload's motion).
enum class ApproachKind {
  Matched,   // same linear and angular velocity as the grapple point: no impulse
  Absolute,  // end-effector speed and angle from the grapple point's tangential velocity
  Relative,  // grapple-point velocity plus a relative velocity (speed, angle)
};

struct Approach {
  ApproachKind kind = ApproachKind::Matched;
  double speed = 0.0;  // m/s
  double angle = 0.0;  // rad, about the payload spin axis from the tangential velocity
};

// The chaser's pre-impact motion apart from its end effector.
enum class ChaserBase {
  ZeroMomentum,     // free floating with zero momentum relative to the orbital frame
  AtRest,           // base at rest in the orbital frame (turning with it, at the orbital rate)
  InertiallyFixed,  // base not turning in inertial space: -orbital rate about the orbit normal
};

// The feedback-linearization controller, with joints named by body; resolved
// against the captured system by the pipeline. Desired values are the states
// just after capture (the paper returns the joints to their initial values).
struct ControlSpec {
  bool enabled = false;
  bool attitude = true;
  std::vector<std::string> joints;
  std::vector<double> frequency, damping, torque_limit, rate_limit;  // one per theta entry
};

// A change to a scenario before it is read: `key` is a key path as the reader's
// messages spell it (approach.hard.speed, payload.bodies[0].mass; [*] for every
// element of an array that has the rest of the path, e.g.
// chaser.bodies[*].beam.modes_z), `value` the text of one TOML value (0.15,
// "soft", [1.0, 0.0, 0.0]; a bare word such as soft is taken as a string). The
// value is validated as if it stood in the file; a key that does not exist in the
// scenario's format is an error naming it.
struct Override {
  std::string key, value;
};

// "key=value" as given to --set; std::invalid_argument if there is no '='.
Override parse_override(const std::string& assignment);

struct Scenario {
  std::string name, description;
  std::string source;                 // file path or the label given to parse_scenario
  std::string text;                   // the TOML text read (before the overrides)
  std::vector<Override> overrides;    // applied to it, in order
  std::vector<std::string> warnings;  // what the overrides make implausible (a run reports them)
  // The other files read (URDFs): each as opened (a shipped scenario's shipped
  // URDF by its file name) and the text parsed, which provenance hashes.
  std::vector<std::string> files, file_texts;

  Model chaser, payload;              // finalized, same orbit
  VecX chaser_q0, payload_q0;         // the payload placed so the contact frames coincide
  FrameRef chaser_contact, payload_contact;

  // Pre-impact velocities.
  Vec3 payload_velocity = Vec3::Zero();  // payload base origin, orbital axes, m/s
  Vec3 payload_spin = Vec3::Zero();      // payload angular velocity, orbital axes, rad/s
  ChaserBase chaser_base = ChaserBase::ZeroMomentum;
  Approach soft, hard;

  // Impact: the variant run by default and the contact options.
  std::string impact = "hard";        // "soft" or "hard"
  std::string impact_model = "flexible";  // "flexible" or "rigid": the arm during the impact
  ImpactOptions impact_options;

  ControlSpec control;
  // The joints' actuator limits a URDF gives (<limit effort velocity>), by the
  // link each joint moves, both sides' (as control.joints names them).
  std::map<std::string, UrdfJointLimits> joint_limits;

  double t_end = 0.0;                 // s
  double output_rate = 0.0;           // Hz
  IntegratorOptions integrator_options;
};

// Reads and validates a scenario -- a file, or else a shipped scenario by name
// (scenario1, ...: their texts are built into the library) --, with the overrides
// applied to its parsed text. Throws std::invalid_argument naming the file and
// line (or the override), the key path (e.g. chaser.bodies[2].beam.ei_z), the
// value and what was expected.
Scenario load_scenario(const std::string& path_or_name, const std::vector<Override>& overrides = {});

// Names of the shipped scenarios (python/postcapture/scenarios/*.toml when built),
// and the text of one (std::invalid_argument naming the shipped ones if unknown).
std::vector<std::string> shipped_scenarios();
const std::string& shipped_scenario_text(const std::string& name);
// The file names of the URDFs shipped beside them (python/postcapture/scenarios/*.urdf,
// e.g. ssrms.urdf), and the text of one: what a shipped scenario's relative
// urdf.file names.
std::vector<std::string> shipped_urdfs();
const std::string& shipped_urdf_text(const std::string& file_name);

// Sets every beam's geometric_stiffening in both systems (and refinalizes them).
void set_geometric_stiffening(Scenario& scenario, bool on);
// The texts of the other files a scenario reads, by their paths as the reader
// resolves them (Scenario::files): given to parse_scenario, they are read instead
// of the files, so that a scenario sent elsewhere (a worker process or machine)
// is the scenario that was read here.
using FileTexts = std::map<std::string, std::string>;
Scenario parse_scenario(const std::string& text, const std::string& source = "<string>",
                        const std::vector<Override>& overrides = {}, const FileTexts& files = {});

// One key of the scenario-file format: its path as the reader's messages spell it
// (array elements as [*], e.g. chaser.bodies[*].beam.ei_z), the kind of TOML value,
// its unit ("" if none), its default ("required", or the value taken when it is
// omitted), what it means, and the values the reader accepts: a number's or an
// integer's bounds (NaN: none beyond the kind's; low_open: low itself excluded)
// or a string's choices.
struct ScenarioKey {
  ScenarioKey(std::string path, std::string type, std::string unit, std::string default_value, std::string meaning)
      : path(std::move(path)), type(std::move(type)), unit(std::move(unit)), default_value(std::move(default_value)),
        meaning(std::move(meaning)) {}
  std::string path, type, unit, default_value, meaning;
  double low = std::numeric_limits<double>::quiet_NaN(), high = std::numeric_limits<double>::quiet_NaN();
  bool low_open = false;
  std::vector<std::string> choices;
  std::string since = "0.1.0";  // the version that introduced the key

  // What the reader accepts, set where the key is described.
  ScenarioKey& within(double lo, double hi) { return low = lo, high = hi, *this; }
  ScenarioKey& positive() { return low = 0.0, low_open = true, *this; }
  ScenarioKey& nonnegative() { return low = 0.0, low_open = false, *this; }
  ScenarioKey& one_of(std::vector<std::string> names) { return choices = std::move(names), *this; }
};

// Every key the reader asks for, in the order of a scenario file: the scenario-file
// reference (the docs site's is generated from it), and the bounds and choices
// the reader validates with.
const std::vector<ScenarioKey>& scenario_keys();

// The key of `pattern` (a path with array indices as [*]); std::logic_error if
// the schema has none, so that nothing is read that the schema does not describe.
const ScenarioKey& scenario_key(const std::string& pattern);

// The key paths (array indices as [*]) the reader asks for while it reads `text`
// (from `source`, as parse_scenario), whether present or not; throws as
// parse_scenario. What scenario_keys() must list (tests/python/test_scenario_keys.py).
std::vector<std::string> scenario_keys_read(const std::string& text, const std::string& source = "<string>");

}  // namespace postcapture
