#include "postcapture/study/beam_loads.hpp"

#include <cmath>

#include "postcapture/algorithm/dynamics.hpp"

namespace postcapture {

BeamLoadRecovery::BeamLoadRecovery(const Model& model, const std::vector<int>& flexible_bodies)
    : model_(model), loads_(flexible_bodies.size()), none_(VecX::Zero(model.nv)) {
  for (int b : flexible_bodies)
    stations_.push_back(section_stations(model, b, even_stations(model.bodies[b].beam.length, model.bodies[b].beam.load_stations)));
}

const std::vector<BeamLoads>& BeamLoadRecovery::at(Data& data, const VecX& q, const VecX& v, const VecX& f) {
  if (stations_.empty()) return loads_;
  const VecX& applied = f.size() ? f : none_;
  // The recursion's articulated quantities give the root loads as a by-product.
  const VecX& v_dot = articulated_forward_dynamics(model_, data, q, v, applied);
  const std::vector<SectionLoad> roots = root_section_loads(model_, data);
  for (size_t j = 0; j < stations_.size(); ++j) {
    const std::vector<SectionLoad> loads = beam_section_loads(model_, data, q, v, v_dot, roots, stations_[j]);
    BeamLoads& out = loads_[j];
    out.root = section_resultants(loads[0]);
    out.root_bending = std::hypot(out.root[4], out.root[5]);
    out.span_moment = -1.0;
    if (out.station.empty()) out.station = stations_[j].station;
    out.bending.resize(loads.size());
    for (size_t i = 0; i < loads.size(); ++i) {
      out.bending[i] = loads[i].moment.tail<2>();
      if (const double bending = out.bending[i].norm(); bending > out.span_moment)
        out.span_moment = bending, out.span_station = stations_[j].station[i];
    }
  }
  return loads_;
}

}  // namespace postcapture
