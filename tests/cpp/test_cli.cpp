// postcapture-sim writes the same CSV as the pipeline run in-process, and fails
// with a message and a non-zero exit code on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "postcapture/study/output_schema.hpp"
#include "postcapture/study/pipeline.hpp"
#include "postcapture/study/run_files.hpp"
#include "postcapture/study/run_option_specs.hpp"

namespace pc = postcapture;

namespace {

std::string scenario_path(const std::string& name) { return std::string(POSTCAPTURE_SCENARIO_DIR) + "/" + name + ".toml"; }

// The exit status of postcapture-sim with `args` (a shell command line).
int run(const std::string& args) {
  const int status = std::system((std::string(POSTCAPTURE_SIM_EXE) + " " + args).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Header and rows of a CSV file.
std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(path));
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] == '#') continue;  // units, provenance, an interruption
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The executable's CSV for `flags` equals the in-process run with options `o` of
// the scenario with `overrides`.
void expect_csv_matches_in_process_run(const std::string& flags, const pc::RunOptions& o,
                                       const std::vector<pc::Override>& overrides = {}) {
  const std::string out = temp_path("cli_scenario2.csv");
  ASSERT_EQ(run(scenario_path("scenario2") + " " + flags + " --out " + out), 0);
  const pc::RunResult r = pc::run_scenario(pc::load_scenario(scenario_path("scenario2"), overrides), o);
  const std::vector<std::string> cols = pc::csv_columns(r);
  const pc::MatX table = pc::csv_table(r);
  const auto csv = read_csv(out);
  ASSERT_EQ(csv.size(), static_cast<size_t>(table.rows()) + 1);
  EXPECT_EQ(csv[0], cols);
  for (int k = 0; k < table.rows(); ++k) {
    ASSERT_EQ(csv[k + 1].size(), cols.size());
    for (size_t j = 0; j < cols.size(); ++j) {
      const double x = std::stod(csv[k + 1][j]), y = table(k, static_cast<int>(j));
      EXPECT_LE(std::abs(x - y), 1e-9 * std::max(1.0, std::abs(y))) << cols[j] << " at row " << k;
    }
  }
  const auto tau = std::find(cols.begin(), cols.end(), "tau_link1");  // the control torques are in it
  ASSERT_NE(tau, cols.end());
  EXPECT_GT(table.col(tau - cols.begin()).cwiseAbs().maxCoeff(), 0.0);
  std::remove(out.c_str());
}

}  // namespace

TEST(Cli, CsvMatchesTheInProcessRk4Run) {
  pc::RunOptions o;
  o.integrator = pc::Integrator::RK4;
  o.step = 1e-3;
  o.t_end = 2.0;
  o.output_rate = 10.0;
  o.impact = "hard";
  o.control = true;
  const std::string flags = "--integrator rk4 --step 1e-3 --t-end 2 --output-rate 10 --impact hard --control on";
  expect_csv_matches_in_process_run(flags, o);
  o.geometric_stiffening = false;
  expect_csv_matches_in_process_run(flags + " --geometric-stiffening off", o);
  expect_csv_matches_in_process_run(flags + " --geometric-stiffening off --set approach.hard.speed=0.12 --set "
                                    "'chaser.bodies[*].beam.damping_ratio = 0.01'", o,
                                    {{"approach.hard.speed", "0.12"}, {"chaser.bodies[*].beam.damping_ratio", "0.01"}});
}

TEST(Cli, ShippedNameAndOutputFolder) {
  const std::string dir = temp_path("cli_folder");
  ASSERT_EQ(run("scenario1 --t-end 0.5 --geometric-stiffening off --out " + dir), 0);
  const std::string csv = dir + "/scenario1_hard_flexible_uncontrolled_linear.csv";  // named as postcapture run names it
  const auto rows = read_csv(csv);
  ASSERT_GT(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], "t");
  // Units and provenance follow the column names, as comment lines.
  std::istringstream text(read_text(csv));
  std::string names, units, provenance;
  std::getline(text, names), std::getline(text, units), std::getline(text, provenance);
  EXPECT_EQ(units.rfind("# units: s,rad,rad,rad,rad,", 0), 0u) << units;
  EXPECT_EQ(std::count(units.begin(), units.end(), ','), std::count(names.begin(), names.end(), ','));
  for (const char* part : {"# postcapture " POSTCAPTURE_VERSION, "scenario scenario1 (scenario1.toml)", "beams linear",
                           "integrator cvode-adams rtol 1e-08", "written 20"})
    EXPECT_NE(provenance.find(part), std::string::npos) << part << " in " << provenance;
}

TEST(Cli, ErrorsGoToStderrWithExitStatus2) {
  const std::string err = temp_path("cli_err.txt");
  EXPECT_EQ(run("no/such/file.toml --out " + temp_path("x.csv") + " 2> " + err), 2);
  EXPECT_NE(read_text(err).find("no/such/file.toml"), std::string::npos) << read_text(err);
  EXPECT_EQ(run(scenario_path("scenario1") + " --integrator euler 2> " + err), 2);
  EXPECT_NE(read_text(err).find("euler"), std::string::npos) << read_text(err);
  EXPECT_EQ(run(scenario_path("scenario1") + " --t-end -3 2> " + err), 2);
  EXPECT_EQ(run("--version > " + err), 0);
  EXPECT_NE(read_text(err).find(POSTCAPTURE_VERSION), std::string::npos);
  EXPECT_EQ(run("--help > " + err), 0);
  EXPECT_NE(read_text(err).find("--impact-model"), std::string::npos);
  std::remove(err.c_str());
}

// --out never replaces a file of another kind, and says when it replaces an
// earlier output.
TEST(Cli, RefusesToReplaceAFileOfAnotherKindAndAnnouncesReplacements) {
  const std::string notes = temp_path("notes.txt"), err = temp_path("cli_replace_err.txt");
  std::ofstream(notes) << "my notes\n";
  EXPECT_EQ(run("scenario1 --t-end 0.5 --out " + notes + " 2> " + err), 2);
  EXPECT_EQ(read_text(notes), "my notes\n");
  EXPECT_NE(read_text(err).find("refusing to replace it"), std::string::npos) << read_text(err);
  const std::string csv = temp_path("replaced.csv");
  std::remove(csv.c_str());
  ASSERT_EQ(run("scenario1 --t-end 0.5 --out " + csv + " 2> " + err), 0);
  EXPECT_EQ(read_text(err).find("replacing"), std::string::npos) << read_text(err);
  ASSERT_EQ(run("scenario1 --t-end 0.5 --out " + csv + " 2> " + err), 0);
  EXPECT_NE(read_text(err).find("replacing " + csv), std::string::npos) << read_text(err);
  // A device is written in place, not replaced by a regular file.
  EXPECT_EQ(run("scenario1 --t-end 0.5 --out /dev/null 2> " + err), 0) << read_text(err);
  EXPECT_EQ(run("scenario1 --t-end 0.5 --out /dev/null --format npy 2> " + err), 0) << read_text(err);
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
  for (const std::string& p : {notes, err, csv}) std::remove(p.c_str());
}

// An RK4 step beyond the stability limit of the captured arm's fastest mode is
// refused before the run, naming the mode; one beyond the accuracy limit warns.
TEST(Cli, Rk4StepsAreCheckedAgainstTheFastestMode) {
  const std::string err = temp_path("cli_rk4_err.txt");
  EXPECT_EQ(run("scenario1 --integrator rk4 --step 1 --output-rate 0.5 --t-end 20 --out /dev/null 2> " + err), 2);
  for (const char* part : {"stability limit", "rad/s", "'link2'", "would diverge"})
    EXPECT_NE(read_text(err).find(part), std::string::npos) << part << " in " << read_text(err);
  EXPECT_EQ(run("scenario1 --integrator rk4 --step 0.9 --output-rate 1 --t-end 20 --out /dev/null 2> " + err), 0);
  EXPECT_NE(read_text(err).find("warning: the RK4 step of 0.5 s is beyond RK4's accuracy limit"), std::string::npos)
      << read_text(err);
  EXPECT_EQ(run("scenario1 --integrator rk4 --step 0.01 --output-rate 10 --t-end 20 --out /dev/null 2> " + err), 0);
  EXPECT_EQ(read_text(err).find("RK4"), std::string::npos) << read_text(err);
  std::remove(err.c_str());
}

// A streamed run writes the same rows as the in-memory run (to the integrator's
// tolerance: it restarts at every chunk) while holding only one chunk.
TEST(Cli, StreamedRunMatchesTheInMemoryRun) {
  const pc::Scenario s = pc::load_scenario(scenario_path("scenario1"));
  pc::RunOptions o;
  o.t_end = 5.0;
  o.output_rate = 10.0;
  o.chunk_rows = 7;
  const pc::RunResult whole = pc::run_scenario(s, o);
  std::ostringstream csv;
  const pc::RunResult streamed = pc::run_scenario_to_csv(s, o, csv);
  EXPECT_LE(streamed.trajectory.t.size(), 7);
  const std::string path = temp_path("streamed.csv");
  std::ofstream(path) << csv.str();
  const auto rows = read_csv(path);
  const pc::MatX table = pc::csv_table(whole);
  ASSERT_EQ(rows.size(), static_cast<size_t>(table.rows()) + 1);
  EXPECT_EQ(rows[0], pc::csv_columns(whole));
  const auto cols = pc::csv_columns(whole);
  for (int k = 0; k < table.rows(); ++k)
    for (size_t j = 0; j < cols.size(); ++j) {
      const double x = std::stod(rows[k + 1][j]), y = table(k, static_cast<int>(j));
      // rtol 1e-8 and atol 1e-10 on the state; momenta carry the 1.1e4 kg of the system.
      EXPECT_NEAR(x, y, 1e-5 + 1e-6 * table.col(static_cast<int>(j)).cwiseAbs().maxCoeff()) << cols[j] << " row " << k;
    }
  EXPECT_NEAR(streamed.extremes.peak_span_moment.maxCoeff(), whole.extremes.peak_span_moment.maxCoeff(),
              1e-6 * whole.extremes.peak_span_moment.maxCoeff());
  std::remove(path.c_str());
}

// The run options both command lines build from run_option_specs() set the
// RunOptions fields they name, and a value outside the spec names the option
// and what it accepts.
TEST(RunOptionSpecs, SetTheFieldsTheyNameAndRefuseWhatTheSpecRefuses) {
  pc::RunOptions o;
  pc::set_run_option(o, "impact-model", "rigid");
  pc::set_run_option(o, "geometric_stiffening", "off");
  pc::set_run_option(o, "control", "on");
  pc::set_run_option(o, "t-end", "12.5");
  pc::set_run_option(o, "integrator", "rk4");
  EXPECT_EQ(o.impact_model, std::optional<std::string>("rigid"));
  EXPECT_EQ(o.geometric_stiffening, std::optional<bool>(false));
  EXPECT_EQ(o.control, std::optional<bool>(true));
  EXPECT_EQ(o.t_end, std::optional<double>(12.5));
  EXPECT_EQ(o.integrator, std::optional<pc::Integrator>(pc::Integrator::RK4));
  EXPECT_FALSE(o.impact || o.output_rate || o.step);
  // Every spec sets something.
  for (const pc::RunOptionSpec& spec : pc::run_option_specs())
    EXPECT_NO_THROW(pc::set_run_option(o, spec.name, spec.choices.empty() ? "1" : spec.choices.front())) << spec.name;
  auto error = [&](const std::string& name, const std::string& value) {
    try {
      pc::set_run_option(o, name, value);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("output-rate", "-2"), "output-rate = -2: expected a positive number (Hz)");
  EXPECT_EQ(error("step", "1ms"), "step = 1ms: expected a positive number (s)");
  EXPECT_EQ(error("impact", "medium"), "impact = medium: expected one of soft, hard");
  EXPECT_EQ(error("speed", "1"), "run option 'speed': no such option");
}

// The brakes' changes go to stderr, one line each, as the run found them.
TEST(Cli, SaysWhatTheBrakesDid) {
  std::string text = read_text(scenario_path("scenario2"));
  text.replace(text.find("[payload.contact]"), 17, "[payload.bodies.brake]\nrelease_time = 2.5\n[payload.contact]");
  const std::string toml = temp_path("braked.toml"), err = temp_path("braked_err.txt");
  std::ofstream(toml) << text;
  EXPECT_EQ(run(toml + " --t-end 4 --out " + temp_path("braked.csv") + " 2> " + err), 0) << read_text(err);
  EXPECT_NE(read_text(err).find("postcapture-sim: brake of joint 'appendage' released at t = 2.5 s"), std::string::npos)
      << read_text(err);
  for (const std::string& f : {toml, err, temp_path("braked.csv")}) std::remove(f.c_str());
}
