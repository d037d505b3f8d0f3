#include "postcapture/study/limits.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace postcapture {

LimitTracker::LimitTracker(const FeedbackLinearization& controller) : controller_(&controller) {
  const ControllerConfig& c = controller.config();
  const Model& m = controller.model();
  if (c.control_attitude) counts_.coordinates = {"base_x", "base_y", "base_z"};
  for (int j : c.joints) counts_.coordinates.push_back(m.bodies[static_cast<size_t>(j)].name);
  const Eigen::Index n = controller.size();
  auto limits = [n](const std::vector<double>& given) {
    VecX out = VecX::Constant(n, std::numeric_limits<double>::infinity());
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(given.size()) && k < n; ++k) out[k] = given[k];
    return out;
  };
  counts_.torque_limit = limits(c.torque_limit);
  counts_.rate_limit = limits(c.rate_limit);
  counts_.peak_demand = VecX::Zero(n);
  counts_.torque_limited_time = VecX::Zero(n);
  counts_.rate_limited_time = VecX::Zero(n);
  counts_.torque_limited_entries.assign(static_cast<size_t>(n), 0);
  counts_.rate_limited_entries.assign(static_cast<size_t>(n), 0);
}

void LimitTracker::follow(const FeedbackLinearization& controller) {
  // (The controller followed so far may be gone: only the counts are read.)
  if (controller.size() != static_cast<Eigen::Index>(counts_.coordinates.size()))
    throw std::logic_error("LimitTracker::follow: a controller of other coordinates");
  controller_ = &controller;
}

void LimitTracker::track(double t0, double t1, double g0, double g1, bool first, double& time, int& entries) {
  if (first) {
    if (g1 > 0.0) ++entries;  // limited from the start
    return;
  }
  if (g0 > 0.0 && g1 > 0.0) {
    time += t1 - t0;
  } else if (g0 > 0.0 || g1 > 0.0) {
    const double crossing = t0 + (t1 - t0) * g0 / (g0 - g1);  // where the line through both is zero
    if (g1 > 0.0) {
      ++entries;
      time += t1 - crossing;
    } else {
      time += crossing - t0;
    }
  }
}

void LimitTracker::observe(double t) {
  if (started_ && !(t > t_)) return;
  const VecX& torque = controller_->torque_margin();
  const VecX& rate = controller_->rate_margin();
  counts_.peak_demand = counts_.peak_demand.cwiseMax(controller_->demand().cwiseAbs());
  for (Eigen::Index k = 0; k < controller_->size(); ++k) {
    const size_t i = static_cast<size_t>(k);
    // A margin of -inf (no limit) never changes sign.
    if (std::isfinite(counts_.torque_limit[k]))
      track(t_, t, started_ ? torque_margin_[k] : 0.0, torque[k], !started_, counts_.torque_limited_time[k],
            counts_.torque_limited_entries[i]);
    if (std::isfinite(counts_.rate_limit[k]))
      track(t_, t, started_ ? rate_margin_[k] : 0.0, rate[k], !started_, counts_.rate_limited_time[k],
            counts_.rate_limited_entries[i]);
  }
  torque_margin_ = torque;
  rate_margin_ = rate;
  t_ = t;
  started_ = true;
}

std::vector<std::string> limit_warnings(const LimitCounts& c) {
  std::vector<std::string> out;
  for (size_t k = 0; k < c.coordinates.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    auto line = [&](const char* what, double limit, const char* unit, double time, int entries) {
      if (entries == 0) return;
      std::ostringstream os;
      os.precision(4);
      os << "the control " << what << " of '" << c.coordinates[k] << "' was limited to " << limit << " " << unit
         << " for " << time << " s (" << entries << (entries == 1 ? " time" : " times")
         << "); the torque demanded peaked at " << c.peak_demand[i] << " N m";
      out.push_back(os.str());
    };
    line("torque", c.torque_limit[i], "N m", c.torque_limited_time[i], c.torque_limited_entries[k]);
    line("rate", c.rate_limit[i], "rad/s", c.rate_limited_time[i], c.rate_limited_entries[k]);
  }
  return out;
}

}  // namespace postcapture
