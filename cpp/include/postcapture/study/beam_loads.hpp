// The loads a study reads from each beam at a state, by force summation
// (algorithm/section_loads.hpp): its root section's resultants, and the largest
// bending moment over its stations (both ends and its beam's load_stations
// between) with the station where it acts.
#pragma once

#include <array>
#include <vector>

#include "postcapture/algorithm/section_loads.hpp"
#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

struct BeamLoads {
  // Axial force (positive in tension), shear along y and along z, N; torsion,
  // bending moment toward y and toward z, N m (section_resultants).
  std::array<double, 6> root{};
  double root_bending = 0.0;  // hypot of the root's two bending moments, N m
  double span_moment = 0.0;   // the largest such hypot over the stations, N m
  double span_station = 0.0;  // where it acts, m from the root
  std::vector<double> station;             // the stations, m from the root (the root first)
  std::vector<Eigen::Vector2d> bending;    // per station: its bending moments about y and z, N m
};

// Recovers BeamLoads of the given flexible bodies, with their stations made once.
class BeamLoadRecovery {
 public:
  BeamLoadRecovery(const Model& model, const std::vector<int>& flexible_bodies);
  // At (q, v) under the generalized forces f (empty: none), which the
  // accelerations need; `data` is scratch. One entry per flexible body.
  const std::vector<BeamLoads>& at(Data& data, const VecX& q, const VecX& v, const VecX& f);

 private:
  const Model& model_;
  std::vector<SectionStations> stations_;
  std::vector<BeamLoads> loads_;
  VecX none_;
};

}  // namespace postcapture
