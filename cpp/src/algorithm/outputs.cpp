#include "postcapture/algorithm/outputs.hpp"

#include <cmath>
#include <stdexcept>

#include "spatial/spatial.hpp"

namespace postcapture {

namespace {
const Body& flexible_body(const Model& model, int body) {
  if (body < 0 || body >= static_cast<int>(model.bodies.size()))
    throw std::invalid_argument("body index " + std::to_string(body) + " does not exist");
  const Body& b = model.bodies[body];
  if (!b.flexible) throw std::invalid_argument("body '" + b.name + "' is rigid: no deflection");
  return b;
}
}  // namespace

Vec3 tip_deflection(const Model& model, int body, const VecX& q) {
  const Body& b = flexible_body(model, body);
  const StationModes& tip = model.beams[body].tip;
  const auto eta = q.segment(b.idx_modes_q, b.n_modes);
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  return Vec3(tip.wy.dot(eta.head(ny)), tip.wz.dot(eta.segment(ny, nz)), tip.twist.dot(eta.tail(nt)));
}

Vec3 root_moment(const Model& model, int body, const VecX& q) {
  const Body& b = flexible_body(model, body);
  const BeamDiscretization& d = model.beams[body];
  const auto eta = q.segment(b.idx_modes_q, b.n_modes);
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  return Vec3(b.beam.ei_y * d.root_curvature_y.dot(eta.head(ny)),
              b.beam.ei_z * d.root_curvature_z.dot(eta.segment(ny, nz)),
              b.beam.gj * d.root_twist_rate.dot(eta.tail(nt)));
}

Mat3 base_rotation(const Model& model, const VecX& q) {
  if (model.bodies[0].joint != JointType::Free) return Mat3::Identity();
  return detail::base_quaternion(q).toRotationMatrix();
}

Vec3 base_pitch_roll_yaw(const Model& model, const VecX& q) {
  // R = Ry(p) Rx(r) Rz(y): R(1,2) = -sin r; R(0,2)/R(2,2) = tan p; R(1,0)/R(1,1) = tan y.
  const Mat3 r = base_rotation(model, q);
  const double roll = std::asin(std::clamp(-r(1, 2), -1.0, 1.0));
  const double pitch = std::atan2(r(0, 2), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(1, 1));
  return Vec3(pitch, roll, yaw);
}

}  // namespace postcapture
