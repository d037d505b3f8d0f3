#include "postcapture/study/history.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "postcapture/algorithm/energy.hpp"
#include "postcapture/algorithm/outputs.hpp"

namespace postcapture {

History derive_history(const Model& model, const Trajectory& tr, const MatX& applied) {
  const int n = static_cast<int>(tr.t.size());
  if (applied.size() != 0 && (applied.rows() != n || applied.cols() != model.nv))
    throw std::invalid_argument("derive_history: applied forces of " + std::to_string(applied.rows()) + " x " +
                                std::to_string(applied.cols()) + ", expected " + std::to_string(n) + " x nv = " +
                                std::to_string(model.nv));
  History h;
  h.kinetic.resize(n);
  h.elastic.resize(n);
  h.gravitational.resize(n);
  h.jacobi.resize(n);
  h.linear_momentum.resize(n, 3);
  h.angular_momentum.resize(n, 3);
  h.attitude.resize(n, 3);
  for (size_t i = 0; i < model.bodies.size(); ++i)
    if (model.bodies[i].flexible) h.flexible_bodies.push_back(static_cast<int>(i));
  h.tip_deflection.assign(h.flexible_bodies.size(), MatX(n, 3));
  h.root_moment.assign(h.flexible_bodies.size(), MatX(n, 3));
  h.section_root.assign(h.flexible_bodies.size(), MatX(n, 6));
  h.span_peak.assign(h.flexible_bodies.size(), MatX(n, 2));
  BeamLoadRecovery recovery(model, h.flexible_bodies);
  Data data(model);
  VecX f;
  for (int k = 0; k < n; ++k) {
    const VecX q = tr.q.row(k).transpose(), v = tr.v.row(k).transpose();
    Energies e;
    Momentum p;
    energies_and_momentum(model, data, q, v, e, p);
    h.kinetic[k] = e.kinetic;
    h.elastic[k] = e.elastic;
    h.gravitational[k] = e.gravitational;
    h.jacobi[k] = e.jacobi;
    h.linear_momentum.row(k) = p.linear.transpose();
    h.angular_momentum.row(k) = p.angular.transpose();
    h.attitude.row(k) = base_pitch_roll_yaw(model, q).transpose();
    for (size_t j = 0; j < h.flexible_bodies.size(); ++j) {
      h.tip_deflection[j].row(k) = tip_deflection(model, h.flexible_bodies[j], q).transpose();
      h.root_moment[j].row(k) = root_moment(model, h.flexible_bodies[j], q).transpose();
    }
    if (h.flexible_bodies.empty()) continue;
    if (applied.size() != 0) f = applied.row(k).transpose();
    const std::vector<BeamLoads>& loads = recovery.at(data, q, v, f);
    for (size_t j = 0; j < h.flexible_bodies.size(); ++j) {
      h.section_root[j].row(k) = Eigen::Map<const Eigen::Matrix<double, 1, 6>>(loads[j].root.data());
      h.span_peak[j].row(k) << loads[j].span_moment, loads[j].span_station;
    }
  }
  return h;
}

}  // namespace postcapture
