#include "algorithm/gravity.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace postcapture::detail {

namespace {
struct Geometry {
  Vec3 rho;        // from the Earth's centre
  double r0, n, d;  // reference radius, |rho|, |rho| - r0
};
Geometry geometry(const Orbit& orbit, const Vec3& r) {
  Geometry g;
  g.r0 = orbit.radius;
  g.rho = r + Vec3(0, 0, g.r0);
  g.n = g.rho.norm();
  g.d = (2.0 * g.r0 * r.z() + r.squaredNorm()) / (g.n + g.r0);
  return g;
}
}  // namespace

Vec3 tidal_acceleration(const Orbit& orbit, const Vec3& r) {
  if (orbit.rate == 0.0) return Vec3::Zero();
  const Geometry g = geometry(orbit, r);
  const double w2 = orbit.rate * orbit.rate, k = orbit.mu() / (g.n * g.n * g.n);
  Vec3 a = -k * r + w2 * Vec3(r.x(), 0.0, r.z());
  a.z() += k * g.d * (g.n * g.n + g.n * g.r0 + g.r0 * g.r0) / (g.r0 * g.r0);
  return a;
}

TidalField tidal_field(const Orbit& orbit, const Vec3& r) {
  TidalField f{tidal_acceleration(orbit, r), Mat3::Zero()};
  if (orbit.rate == 0.0) return f;
  const Geometry g = geometry(orbit, r);
  const Vec3 u = g.rho / g.n;
  const double w2 = orbit.rate * orbit.rate, k = orbit.mu() / (g.n * g.n * g.n);
  // d/dr of -mu rho / |rho|^3 and of the centrifugal W^2 (x, 0, z).
  f.gradient = k * (3.0 * u * u.transpose() - Mat3::Identity());
  f.gradient(0, 0) += w2;
  f.gradient(2, 2) += w2;
  return f;
}

double tidal_potential(const Orbit& orbit, const Vec3& r) {
  if (orbit.rate == 0.0) return 0.0;
  const Geometry g = geometry(orbit, r);
  const double w2 = orbit.rate * orbit.rate, mu = orbit.mu(), z = r.z();
  const double d_minus_z = (r.squaredNorm() - z * g.d) / (g.n + g.r0);
  const double second_order = (g.r0 * d_minus_z - z * g.d) / (g.r0 * g.r0 * g.n);
  return mu * second_order - 0.5 * w2 * (r.x() * r.x() + z * z);
}

GravityGradient gravity_gradient(const Orbit& orbit, const Vec3& r, const Mat3& inertia) {
  GravityGradient out{Vec3::Zero(), Vec3::Zero(), 0.0};
  if (orbit.rate == 0.0) return out;
  const Geometry g = geometry(orbit, r);
  const double mu = orbit.mu(), n2 = g.n * g.n, n5 = n2 * n2 * g.n;
  const Vec3 i_rho = inertia * g.rho;
  const double tr = inertia.trace(), rir = g.rho.dot(i_rho);
  out.potential = -0.5 * mu * tr / (n2 * g.n) + 1.5 * mu * rir / n5;
  out.force = -(1.5 * mu * tr / n5 * g.rho + 3.0 * mu / n5 * i_rho - 7.5 * mu * rir / (n5 * n2) * g.rho);
  out.torque = 3.0 * mu / n5 * g.rho.cross(i_rho);
  return out;
}

}  // namespace postcapture::detail
