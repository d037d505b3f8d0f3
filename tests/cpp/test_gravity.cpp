// The tidal field to first order about a point (what a beam's distributed mass
// feels) against the exact inverse-square field: its gradient against central
// differences, and its error across the largest structure of the shipped
// scenarios against the bound its comment states.
#include <gtest/gtest.h>

#include "algorithm/gravity.hpp"

using namespace postcapture;

namespace {

TEST(TidalField, GradientIsTheFieldsDerivative) {
  Orbit orbit;
  orbit.rate = 1.13e-3;
  for (const Vec3& r : {Vec3(0.0, 0.0, 0.0), Vec3(12.0, -3.0, 7.0), Vec3(-40.0, 25.0, -18.0)}) {
    const detail::TidalField f = detail::tidal_field(orbit, r);
    Mat3 numeric;
    const double h = 1e-2;  // m: the field is smooth on the scale of the orbit radius
    for (int j = 0; j < 3; ++j)
      numeric.col(j) = (detail::tidal_acceleration(orbit, r + h * Vec3::Unit(j)) -
                        detail::tidal_acceleration(orbit, r - h * Vec3::Unit(j))) / (2.0 * h);
    EXPECT_LT((f.gradient - numeric).norm(), 1e-7 * f.gradient.norm()) << r.transpose();
    EXPECT_LT((f.gradient - f.gradient.transpose()).norm(), 1e-15 * f.gradient.norm());
  }
  orbit.rate = 0.0;
  EXPECT_EQ(detail::tidal_field(orbit, Vec3(1.0, 2.0, 3.0)).gradient, Mat3::Zero());
}

TEST(TidalField, FirstOrderErrorIsBelowItsBound) {
  Orbit orbit;  // 400 km
  orbit.rate = 1.13e-3;
  const Vec3 root(5.0, 1.0, -8.0);
  const detail::TidalField f = detail::tidal_field(orbit, root);
  // Points up to 20 m from the root (the longest shipped beams, the SSRMS booms, are 7.5 m).
  for (const Vec3& s : {Vec3(20.0, 0.0, 0.0), Vec3(0.0, 0.0, 20.0), Vec3(11.5, 11.5, -11.5)}) {
    const Vec3 exact = detail::tidal_acceleration(orbit, root + s) - f.acceleration;
    // Against the field's scale |G| |s| (along the track the first-order term itself vanishes).
    EXPECT_LT((exact - f.gradient * s).norm(), 1e-5 * f.gradient.norm() * s.norm()) << s.transpose();
  }
}

}  // namespace
