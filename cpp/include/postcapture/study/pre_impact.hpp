// The state a run starts from: both sides just before contact.
#pragma once

#include <string>

#include "postcapture/impact/impact.hpp"
#include "postcapture/io/scenario.hpp"

namespace postcapture {

// The two systems just before contact, with the velocities the scenario asks for:
// the payload spinning, the end effector moving as the approach variant says,
// the chaser's other rates from its base condition (zero momentum or base at
// rest), elastic rates zero. Throws std::invalid_argument if the end-effector
// motion cannot be produced by the chaser's joints (singular arm).
struct PreImpact {
  ImpactBody chaser, payload;
};
PreImpact pre_impact_state(const Scenario& scenario, const std::string& impact);

}  // namespace postcapture
