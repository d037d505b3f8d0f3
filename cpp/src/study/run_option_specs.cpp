#include "postcapture/study/run_option_specs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "postcapture/io/scenario.hpp"

namespace postcapture {

const std::vector<RunOptionSpec>& run_option_specs() {
  static const std::vector<RunOptionSpec> specs = {
      {"impact", {"soft", "hard"}, "", "pre-impact variant"},
      {"impact-model", {"flexible", "rigid"}, "", "arm model during the impact"},
      {"control", {"on", "off"}, "", "feedback-linearization control"},
      {"geometric-stiffening", {"on", "off"}, "",
       "every beam foreshortens as it bends (on) or is the paper's linear beam (off)"},
      {"t-end", {}, "s", "simulated time after capture"},
      {"output-rate", {}, "Hz", "output rows per second"},
      {"integrator", integrator_names(), "", "time integrator"},
      {"step", {}, "s", "fixed step of rk4"},
  };
  return specs;
}

void set_run_option(RunOptions& o, const std::string& name, const std::string& value) {
  std::string key = name;
  std::replace(key.begin(), key.end(), '_', '-');
  const auto& specs = run_option_specs();
  const auto spec = std::find_if(specs.begin(), specs.end(), [&](const RunOptionSpec& s) { return s.name == key; });
  if (spec == specs.end()) throw std::invalid_argument("run option '" + name + "': no such option");
  double number = 0.0;
  if (spec->choices.empty()) {
    size_t used = 0;
    try {
      number = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(number) || !(number > 0.0))
      throw std::invalid_argument(key + " = " + value + ": expected a positive number (" + spec->unit + ")");
  } else if (std::find(spec->choices.begin(), spec->choices.end(), value) == spec->choices.end()) {
    std::string accepted;
    for (const std::string& c : spec->choices) accepted += (accepted.empty() ? "" : ", ") + c;
    throw std::invalid_argument(key + " = " + value + ": expected one of " + accepted);
  }
  if (key == "impact") o.impact = value;
  else if (key == "impact-model") o.impact_model = value;
  else if (key == "control") o.control = value == "on";
  else if (key == "geometric-stiffening") o.geometric_stiffening = value == "on";
  else if (key == "t-end") o.t_end = number;
  else if (key == "output-rate") o.output_rate = number;
  else if (key == "integrator") o.integrator = parse_integrator(value);
  else if (key == "step") o.step = number;
  else throw std::logic_error("set_run_option: the spec '" + key + "' sets nothing");
}

}  // namespace postcapture
