// Small 3D helpers shared by the algorithm sources (not part of the public API).
#pragma once

#include <Eigen/Dense>
#include <cmath>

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

// R_z(z) R_y(y) R_x(x), written out: Eigen's AngleAxis and two products cost
// several times more, and a beam's station turns by it at every evaluation.
inline Mat3 rot_zyx(double z, double y, double x) {
  // A zero angle (a direction without modes) needs no sine.
  auto sin_cos = [](double a, double& s, double& c) {
    s = a == 0.0 ? 0.0 : std::sin(a);
    c = a == 0.0 ? 1.0 : std::cos(a);
  };
  double sz, cz, sy, cy, sx, cx;
  sin_cos(z, sz, cz);
  sin_cos(y, sy, cy);
  sin_cos(x, sx, cx);
  Mat3 r;
  r << cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,
       sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,
       -sy, cy * sx, cy * cx;
  return r;
}

// Rotation by `angle` about the unit vector `axis` (Rodrigues' formula), rounded
// as Eigen's AngleAxis::toRotationMatrix, at a fraction of its cost.
inline Mat3 axis_rotation(const Vec3& axis, double angle) {
  const double c = std::cos(angle);
  const Vec3 sa = std::sin(angle) * axis, ca = (1.0 - c) * axis;
  Mat3 r;
  r << ca.x() * axis.x() + c, ca.x() * axis.y() - sa.z(), ca.x() * axis.z() + sa.y(),
       ca.x() * axis.y() + sa.z(), ca.y() * axis.y() + c, ca.y() * axis.z() - sa.x(),
       ca.x() * axis.z() - sa.y(), ca.y() * axis.z() + sa.x(), ca.z() * axis.z() + c;
  return r;
}

}  // namespace postcapture::detail
