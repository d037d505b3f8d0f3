#include "postcapture/extremes.hpp"

#include <cmath>

#include "postcapture/energy.hpp"
#include "postcapture/outputs.hpp"

namespace postcapture {

ExtremesTracker::ExtremesTracker(const Model& model, const VecX& t_out) : model_(model), t_out_(t_out), data_(model) {
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (b.flexible) e_.flexible_bodies.push_back(static_cast<int>(i));
    if (b.joint != JointType::Revolute) continue;
    e_.joints.push_back(static_cast<int>(i));
    if (e_.elbow < 0 && b.flexible && b.parent >= 0 && model.bodies[b.parent].flexible) e_.elbow = static_cast<int>(i);
  }
  e_.peak_root_moment = VecX::Zero(static_cast<Eigen::Index>(e_.flexible_bodies.size()));
  e_.peak_tip_deflection = VecX::Zero(e_.peak_root_moment.size());
  e_.joint_excursion = VecX::Zero(static_cast<Eigen::Index>(e_.joints.size()));
  e_.peak_joint_torque = VecX::Zero(e_.joint_excursion.size());
  e_.peak_joint_rate = VecX::Zero(e_.joint_excursion.size());
  e_.peak_deflection_per_length = VecX::Zero(e_.peak_root_moment.size());
  e_.root_moment_envelope = MatX::Zero(t_out.size(), e_.peak_root_moment.size());
}

void ExtremesTracker::observe(double t, const VecX& q, const VecX& v, const VecX& applied) {
  const Vec3 attitude = base_pitch_roll_yaw(model_, q);
  if (e_.samples == 0) {
    attitude0_ = attitude;
    angle0_.resize(e_.joint_excursion.size());
    for (Eigen::Index k = 0; k < angle0_.size(); ++k) angle0_[k] = q[model_.bodies[e_.joints[k]].idx_q];
  }
  while (row_ + 1 < t_out_.size() && t > t_out_[row_]) ++row_;  // t_out_ empty: no envelope
  for (Eigen::Index k = 0; k < e_.peak_root_moment.size(); ++k) {
    const int b = e_.flexible_bodies[static_cast<size_t>(k)];
    const Vec3 m = root_moment(model_, b, q), d = tip_deflection(model_, b, q);
    const double moment = std::hypot(m.x(), m.y());
    e_.peak_root_moment[k] = std::max(e_.peak_root_moment[k], moment);
    if (row_ < e_.root_moment_envelope.rows())
      e_.root_moment_envelope(row_, k) = std::max(e_.root_moment_envelope(row_, k), moment);
    e_.peak_tip_deflection[k] = std::max(e_.peak_tip_deflection[k], std::hypot(d.x(), d.y()));
    e_.peak_deflection_per_length[k] = e_.peak_tip_deflection[k] / model_.bodies[b].beam.length;
  }
  // Excursions measured along the unwrapped angle would need the history; the
  // attitude angles here are within (-pi, pi], as in the outputs.
  e_.attitude_excursion = e_.attitude_excursion.cwiseMax((attitude - attitude0_).cwiseAbs());
  for (Eigen::Index k = 0; k < e_.joint_excursion.size(); ++k) {
    const Body& b = model_.bodies[e_.joints[static_cast<size_t>(k)]];
    e_.joint_excursion[k] = std::max(e_.joint_excursion[k], std::abs(q[b.idx_q] - angle0_[k]));
    e_.peak_joint_rate[k] = std::max(e_.peak_joint_rate[k], std::abs(v[b.idx_v]));
    if (applied.size()) e_.peak_joint_torque[k] = std::max(e_.peak_joint_torque[k], std::abs(applied[b.idx_v]));
  }
  if (applied.size() && model_.bodies[0].joint == JointType::Free)
    e_.peak_base_torque = e_.peak_base_torque.cwiseMax(applied.segment<3>(3).cwiseAbs());
  const double jacobi = energies(model_, data_, q, v).jacobi;
  if (e_.samples == 0) e_.jacobi_initial = jacobi;
  if (jacobi - e_.jacobi_initial > e_.jacobi_rise) {
    e_.jacobi_rise = jacobi - e_.jacobi_initial;
    e_.t_jacobi_rise = t;
  }
  const double power = applied.size() ? applied.dot(v) : 0.0;
  if (e_.samples > 0) e_.applied_work += 0.5 * (power + power_prev_) * (t - t_prev_);
  power_prev_ = power;
  if (e_.elbow >= 0) {
    const double angle = q[model_.bodies[e_.elbow].idx_q], s = std::sin(angle);
    if (std::abs(s) < e_.min_abs_sin_elbow || e_.samples == 0) {
      e_.min_abs_sin_elbow = std::abs(s);
      e_.t_min_abs_sin_elbow = t;
    }
    if (e_.samples > 0 && std::signbit(s) != std::signbit(sin_prev_)) {
      const double tc = t_prev_ + (t - t_prev_) * sin_prev_ / (sin_prev_ - s);
      (std::cos(angle) > 0.0 ? e_.straight_times : e_.folded_times).push_back(tc);
    }
    sin_prev_ = s;
  }
  t_prev_ = t;
  ++e_.samples;
}

}  // namespace postcapture
