// The choices a run takes beside its scenario file, as both command lines
// (postcapture-sim, postcapture run) and a campaign's [run] table give them: one
// list from which each front end builds its options, so that they share names,
// accepted values and help.
#pragma once

#include <string>
#include <vector>

#include "postcapture/study/pipeline.hpp"

namespace postcapture {

struct RunOptionSpec {
  std::string name;                  // --name on a command line; with '_' for '-', the RunOptions field
  std::vector<std::string> choices;  // the values accepted ({"on", "off"}: a switch); empty: a positive number
  std::string unit;                  // of a number
  std::string help;                  // what it sets; the file's value is the default
  // Sets the RunOptions field from a value the spec accepts (its text; a number's value).
  void (*set)(RunOptions& o, const std::string& text, double number);
};

const std::vector<RunOptionSpec>& run_option_specs();

// Sets the option `name` (a spec's name, '-' or '_') of `o` from its text: a
// choice, "on"/"off" or a positive number. std::invalid_argument, naming the
// option and what it accepts, otherwise.
void set_run_option(RunOptions& o, const std::string& name, const std::string& value);

}  // namespace postcapture
