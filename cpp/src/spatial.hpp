// Small 3D helpers shared by the algorithm sources (not part of the public API).
#pragma once

#include <Eigen/Dense>

#include "postcapture/model.hpp"

namespace postcapture::detail {

inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Base quaternion stored as (x, y, z, w) at q[3:7].
inline Eigen::Quaterniond base_quaternion(const VecX& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized();
}

inline Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 rot_y(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
inline Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

}  // namespace postcapture::detail
