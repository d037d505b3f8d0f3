// The CSV writers' numbers read back to exactly the doubles of the table they
// were written from, in the in-memory writer and in the streamed one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "postcapture/study/output_schema.hpp"
#include "postcapture/study/pipeline.hpp"
#include "postcapture/study/run_files.hpp"

namespace pc = postcapture;

namespace {

std::string scenario_path(const std::string& name) { return std::string(POSTCAPTURE_SCENARIO_DIR) + "/" + name + ".toml"; }

// The rows of a CSV text after its header, each number read by strtod (comment lines skipped).
std::vector<std::vector<double>> read_numbers(const std::string& text, std::vector<std::string>& header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<double> row;
    const char* p = line.c_str();
    for (char* end = nullptr;; p = end + 1) {
      row.push_back(std::strtod(p, &end));
      EXPECT_TRUE(*end == ',' || *end == '\0') << line;
      if (*end != ',') break;
    }
    rows.push_back(row);
  }
  return rows;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_exact(const std::string& text, const pc::MatX& table, const std::vector<std::string>& columns) {
  std::vector<std::string> header;
  const auto rows = read_numbers(text, header);
  EXPECT_EQ(header, columns);
  ASSERT_EQ(rows.size(), static_cast<size_t>(table.rows()));
  for (Eigen::Index k = 0; k < table.rows(); ++k) {
    ASSERT_EQ(rows[k].size(), static_cast<size_t>(table.cols()));
    for (Eigen::Index j = 0; j < table.cols(); ++j)
      ASSERT_TRUE(same_bits(rows[k][j], table(k, j)))
          << columns[j] << " row " << k << ": wrote " << table(k, j) << ", read " << rows[k][j];
  }
}

pc::RunOptions short_run() {
  pc::RunOptions o;
  o.t_end = 2.0;
  o.output_rate = 20.0;
  return o;
}

}  // namespace

// Numbers of every magnitude a run can hold, and the edges of the double range.
TEST(OutputFiles, CsvNumbersReadBackToTheSameDoubles) {
  pc::RunResult r = pc::run_scenario(pc::load_scenario(scenario_path("scenario1")), short_run());
  const double edges[] = {0.1, 1.0 / 3.0, -0.0, 5e-324, 2.2250738585072014e-308, -2.2250738585072014e-308,
                          std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(), 1e21, 1e-7,
                          123456789012345678.0, 9007199254740993.0, 3.141592653589793e-300};
  const Eigen::Index n = r.history.kinetic.size();
  for (Eigen::Index k = 0; k < n; ++k) r.history.elastic[k] = edges[k % (sizeof edges / sizeof *edges)];
  std::ostringstream csv;
  pc::write_csv(r, csv);
  expect_exact(csv.str(), pc::csv_table(r), pc::csv_columns(r));
}

// The streamed writer, in chunks, against the rows it kept in memory.
TEST(OutputFiles, StreamedCsvReadsBackToTheSameDoubles) {
  pc::RunOptions o = short_run();
  o.chunk_rows = 9;
  std::ostringstream csv;
  pc::MatX kept;
  const pc::RunResult r = pc::run_scenario_to_csv(pc::load_scenario(scenario_path("scenario3")), o, csv, 1, &kept);
  EXPECT_EQ(kept.rows(), 41);
  expect_exact(csv.str(), kept, pc::csv_columns(r));
}

// One table of columns: a run's fields name its CSV columns and units, and a
// trajectory's history table is the run's table without the joint and torque
// columns, value for value.
TEST(OutputFiles, HistoryTableIsTheRunTableWithoutJointsAndTorques) {
  const pc::RunResult r = pc::run_scenario(pc::load_scenario(scenario_path("scenario2")), short_run());
  const auto fields = pc::csv_fields(r);
  const auto columns = pc::csv_columns(r), units = pc::csv_units(r);
  ASSERT_EQ(fields.size(), columns.size());
  for (size_t j = 0; j < fields.size(); ++j) {
    EXPECT_EQ(fields[j].name, columns[j]);
    EXPECT_EQ(fields[j].unit, units[j]);
    EXPECT_FALSE(fields[j].meaning.empty()) << columns[j];
  }
  const auto history = pc::history_fields(r.system.model, r.history);
  const pc::MatX table = pc::csv_table(r), part = pc::history_table(r.trajectory, r.history);
  ASSERT_EQ(static_cast<Eigen::Index>(history.size()), part.cols());
  size_t j = 0;  // the history columns appear in the run's columns in the same order
  for (size_t k = 0; k < history.size(); ++k) {
    while (j < fields.size() && fields[j].name != history[k].name) {
      const std::string& n = fields[j].name;
      EXPECT_TRUE(n.rfind("theta_", 0) == 0 || n.rfind("rate_", 0) == 0 || n.rfind("tau_", 0) == 0) << n;
      ++j;
    }
    ASSERT_LT(j, fields.size()) << history[k].name;
    EXPECT_EQ(history[k].unit, fields[j].unit);
    for (Eigen::Index i = 0; i < table.rows(); ++i) ASSERT_TRUE(same_bits(part(i, k), table(i, j))) << history[k].name;
    ++j;
  }
}
