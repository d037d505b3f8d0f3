// Small 3D helpers shared by the algorithm sources (not part of the public API).
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "postcapture/spatial/types.hpp"

namespace postcapture::detail {

inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Inertia of a point mass at d about the origin: m (|d|^2 I - d d^T).
inline Mat3 point_inertia(double mass, const Vec3& d) {
  return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

// Base quaternion stored as (x, y, z, w) at q[3:7].
inline Eigen::Quaterniond base_quaternion(const VecX& q) {
  return Eigen::Quaterniond(q[6], q[3], q[4], q[5]).normalized();
}

// The sine and cosine of an angle; a zero angle (a direction without modes)
// needs no call.
struct SinCos {
  double s = 0.0, c = 1.0;
};
inline SinCos sin_cos(double a) { return a == 0.0 ? SinCos{} : SinCos{std::sin(a), std::cos(a)}; }

// R_z R_y R_x from their angles' sines and cosines, written out: Eigen's
// AngleAxis and two products cost several times more, and a beam's station
// turns by it at every evaluation.
inline Mat3 rot_zyx(const SinCos& z, const SinCos& y, const SinCos& x) {
  Mat3 r;
  r << z.c * y.c, z.c * y.s * x.s - z.s * x.c, z.c * y.s * x.c + z.s * x.s,
       z.s * y.c, z.s * y.s * x.s + z.c * x.c, z.s * y.s * x.c - z.c * x.s,
       -y.s, y.c * x.s, y.c * x.c;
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
