#include "postcapture/study/run_option_specs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "postcapture/io/scenario.hpp"

namespace postcapture {

const std::vector<RunOptionSpec>& run_option_specs() {
  static const std::vector<RunOptionSpec> specs = {
      {"impact", {"soft", "hard"}, "", "pre-impact variant",
       [](RunOptions& o, const std::string& text, double) { o.impact = text; }},
      {"impact-model", {"flexible", "rigid"}, "", "arm model during the impact",
       [](RunOptions& o, const std::string& text, double) { o.impact_model = text; }},
      {"control", {"on", "off"}, "", "feedback-linearization control",
       [](RunOptions& o, const std::string& text, double) { o.control = text == "on"; }},
      {"geometric-stiffening", {"on", "off"}, "",
       "every beam foreshortens as it bends (on) or is the paper's linear beam (off)",
       [](RunOptions& o, const std::string& text, double) { o.geometric_stiffening = text == "on"; }},
      {"t-end", {}, "s", "simulated time after capture",
       [](RunOptions& o, const std::string&, double number) { o.t_end = number; }},
      {"output-rate", {}, "Hz", "output rows per second",
       [](RunOptions& o, const std::string&, double number) { o.output_rate = number; }},
      {"integrator", integrator_names(), "", "time integrator",
       [](RunOptions& o, const std::string& text, double) { o.integrator = parse_integrator(text); }},
      {"step", {}, "s", "fixed step of rk4", [](RunOptions& o, const std::string&, double number) { o.step = number; }},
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
  spec->set(o, value, number);
}

}  // namespace postcapture
