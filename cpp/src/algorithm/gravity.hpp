// Central inverse-square gravity seen from the rotating orbital frame (origin on a
// circular reference orbit, x along-track, y orbit normal, z radial outward),
// written without the cancellation of the large reference-orbit terms.
#pragma once

#include "postcapture/multibody/model.hpp"

namespace postcapture::detail {

// Gravity plus centrifugal acceleration at r, zero at the frame origin (Hill's
// tidal field to first order: (0, -W^2 y, 3 W^2 z)).
Vec3 tidal_acceleration(const Orbit& orbit, const Vec3& r);

// Its potential per unit mass, zero at the origin.
double tidal_potential(const Orbit& orbit, const Vec3& r);

// The field about r to first order, a(r + s) = acceleration + gradient s (the
// gradient is symmetric): what a beam's distributed mass feels, summed through its
// mass moments as the rigid bodies' gravity gradient is (MacCullagh's terms are the
// same order). The next term is |s| / (orbit radius) of the field's scale
// |gradient| |s|: 1e-6 over the shipped 7.5 m booms. The energies keep each
// point's exact potential, which differs from this field's by that term.
struct TidalField {
  Vec3 acceleration;
  Mat3 gradient;
};
TidalField tidal_field(const Orbit& orbit, const Vec3& r);

// Gravity-gradient (MacCullagh) terms of a body with inertia `inertia` (about its
// centre of mass, orbital axes) at r: force, torque about the centre of mass, and
// the potential whose gradient they are.
struct GravityGradient {
  Vec3 force, torque;
  double potential;
};
GravityGradient gravity_gradient(const Orbit& orbit, const Vec3& r, const Mat3& inertia);

}  // namespace postcapture::detail
