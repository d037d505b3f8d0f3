// postcapture-sim: runs one capture scenario and writes its time histories as CSV
// or as a NumPy .npy file (the columns are documented in postcapture/pipeline.hpp).
#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "postcapture/study/pipeline.hpp"
#include "postcapture/study/run_files.hpp"
#include "postcapture/study/run_option_specs.hpp"
#include "postcapture/io/scenario.hpp"

namespace pc = postcapture;

namespace {
// Set by Ctrl-C (SIGINT) or SIGTERM; the run polls it and stops with what it reached.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }
// --out as a file: itself if it ends in the format's extension, or is a device
// such as /dev/null; otherwise a folder (created if missing) and the run's file
// in it. An existing file of another kind is refused, not replaced, and
// replacing an earlier output is said.
std::string output_path(const std::string& out, const std::string& stem, const std::string& extension) {
  namespace fs = std::filesystem;
  const fs::path p(out);
  fs::path file = p;
  if (fs::exists(p) && !fs::is_directory(p) && !fs::is_regular_file(p)) return out;  // a device or a pipe
  if (p.extension() != extension) {
    if (fs::exists(p) && !fs::is_directory(p))
      throw std::invalid_argument("--out " + out + ": an existing file that is not a " + extension +
                  " output; refusing to replace it (give a folder, a " + extension + " path or '-')");
    fs::create_directories(p);
    file = p / (stem + extension);
  }
  if (fs::exists(file)) std::cerr << "postcapture-sim: replacing " << file.string() << "\n";
  return file.string();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Post-capture dynamics of a spacecraft-manipulator-payload system: runs a scenario file "
               "(impact, capture, post-capture simulation) and writes the time histories as CSV or NumPy .npy.",
               "postcapture-sim"};
  app.set_version_flag("--version", std::string("postcapture-sim ") + POSTCAPTURE_VERSION);
  std::string scenario_path, out = "-";
  std::optional<std::string> format;
  std::map<std::string, std::optional<std::string>> run_options;  // by name, as given
  std::vector<std::string> assignments;
  std::string shipped;
  for (const std::string& n : pc::shipped_scenarios()) shipped += (shipped.empty() ? "" : ", ") + n;
  app.add_option("scenario", scenario_path, "Scenario TOML file, or a shipped scenario by name (" + shipped + ")")
      ->required();
  app.add_option("-o,--out", out,
                 "Output: a folder (created if missing; the file is named by the run, e.g. "
                 "scenario1_hard_flexible_uncontrolled.csv, as by `postcapture run`), a .csv or .npy file, or '-' "
                 "for standard output (the default; CSV only)");
  app.add_option("--format", format, "Output format (default: npy for an --out ending in .npy, else csv)")
      ->check(CLI::IsMember({"csv", "npy"}));
  for (const pc::RunOptionSpec& spec : pc::run_option_specs()) {
    CLI::Option* option = app.add_option("--" + spec.name, run_options[spec.name],
                                         spec.help + (spec.unit.empty() ? "" : ", " + spec.unit) + " (default: the file's)");
    if (spec.choices.empty()) option->check(CLI::PositiveNumber);
    else option->check(CLI::IsMember(spec.choices));
  }
  app.add_option("--set", assignments,
                 "key=value: a scenario value changed before the file is read, e.g. approach.hard.speed=0.15 or "
                 "chaser.bodies[*].beam.modes_z=2 (repeatable; validated as the file is)")
      ->allow_extra_args(false);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    std::vector<pc::Override> overrides;
    for (const std::string& a : assignments) overrides.push_back(pc::parse_override(a));
    const pc::Scenario s = pc::load_scenario(scenario_path, overrides);
    pc::RunOptions o;
    for (const auto& [name, value] : run_options)
      if (value) pc::set_run_option(o, name, *value);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    o.interrupted = [] { return g_stop != 0; };
    const bool npy = format ? *format == "npy" : out.size() > 4 && out.compare(out.size() - 4, 4, ".npy") == 0;
    if (npy && out == "-") throw std::invalid_argument("--format npy needs an output file (--out PATH.npy)");
    // Rows are streamed to the file as they are computed: memory does not grow with t_end.
    const std::string stem = pc::run_stem(s, o);
    const pc::RunResult r = npy          ? pc::run_scenario_to_npy(s, o, output_path(out, stem, ".npy"))
                            : out == "-" ? pc::run_scenario_to_csv(s, o, std::cout)
                                         : pc::run_scenario_to_csv(s, o, output_path(out, stem, ".csv"));
    for (const std::string& w : r.warnings) std::cerr << "postcapture-sim: warning: " << w << "\n";
    for (const pc::BrakeEvent& e : r.brake_events)
      std::cerr << "postcapture-sim: brake of joint '" << e.joint << "' " << e.what << " at t = " << e.time << " s\n";
    if (!r.complete) {
      std::cerr << "postcapture-sim: interrupted at t = " << r.trajectory.t[r.trajectory.t.size() - 1]
                << " s; the output holds the rows reached" << (npy ? "" : " and says it is incomplete") << "\n";
      return 130;
    }
  } catch (const std::exception& e) {  // exit status 2 for every error, as `postcapture run`
    std::cerr << "postcapture-sim: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
