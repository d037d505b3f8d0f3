// A run's output files: their names, and the CSV and .npy writers (streamed,
// written under a temporary name and renamed when complete).
#pragma once

#include <ostream>
#include <string>

#include "postcapture/study/pipeline.hpp"

namespace postcapture {

// The file stem of a run's outputs: <name>_<impact>_<impact model>_<controlled or
// uncontrolled>, with _linear when every beam is the paper's linear beam, and
// _set-<8 hex digits of a hash of the overrides> when the scenario has any.
std::string run_stem(const Scenario& scenario, const RunOptions& options = {});

// The run streamed into a CSV file (written under a temporary name, renamed when
// complete) or stream: memory independent of t_end. With keep_every > 0, every
// keep_every-th row (and the last) is also kept in *kept (CSV columns), for
// figures of a run too long to hold.
RunResult run_scenario_to_csv(const Scenario& scenario, const RunOptions& options, const std::string& path,
                              long keep_every = 0, MatX* kept = nullptr);
RunResult run_scenario_to_csv(const Scenario& scenario, const RunOptions& options, std::ostream& out,
                              long keep_every = 0, MatX* kept = nullptr);

// The run streamed into a NumPy .npy file (written under a temporary name, renamed
// when complete): one record per output time, of float64 fields named as the CSV
// columns below, so that numpy.load(path)["t"] is a column and
// numpy.lib.recfunctions.structured_to_unstructured(numpy.load(path)) the CSV
// table. An interrupted run's file holds the rows reached.
RunResult run_scenario_to_npy(const Scenario& scenario, const RunOptions& options, const std::string& path);

// A run's CSV (output_schema.hpp: the columns) into a stream or a file.
void write_csv(const RunResult& result, std::ostream& out);
void write_csv(const RunResult& result, const std::string& path);

}  // namespace postcapture
