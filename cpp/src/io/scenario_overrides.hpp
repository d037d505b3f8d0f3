// Overrides applied to a scenario's parsed TOML document before it is read.
#pragma once

#include <string>
#include <toml++/toml.h>
#include <vector>

#include "postcapture/io/scenario.hpp"

namespace postcapture {

// The label of the values an override brings in (their nodes' source path), so
// that the reader's messages name the override rather than a line of the file.
std::string override_label(const std::string& source);

// Replaces or adds each override's value in `root`. Throws std::invalid_argument
// naming the override if its key path is malformed, a table or array on its way
// does not exist, or its value is not one TOML value.
void apply_overrides(toml::table& root, const std::vector<Override>& overrides, const std::string& source);

// Warnings for overrides that change a body's mass by more than 10 % while no
// override touches its inertia: the body's radii of gyration, sqrt(I / m), then
// shrink or grow by sqrt(m_file / m), as if it were another size, which a
// changed mass of the same body does not do. `file` is the document before the
// overrides; an override it cannot resolve is left to apply_overrides to reject.
std::vector<std::string> mass_override_warnings(const toml::table& file, const std::vector<Override>& overrides);

}  // namespace postcapture
