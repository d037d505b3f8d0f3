// Engineering outputs derived from a state.
#pragma once

#include "postcapture/multibody/model.hpp"

namespace postcapture {

// Tip deflection of a flexible body in its root (undeformed) frame, m: (y, z, twist).
Vec3 tip_deflection(const Model& model, int body, const VecX& q);

// Root loads EI w''(0) for both bending planes and GJ phi'(0), N m:
// (moment bending toward y, moment bending toward z, torsion).
Vec3 root_moment(const Model& model, int body, const VecX& q);

// Base attitude relative to the orbital frame, rad: R = Ry(pitch) Rx(roll) Rz(yaw),
// pitch about the orbit normal y.
Vec3 base_pitch_roll_yaw(const Model& model, const VecX& q);

// Rotation matrix of the base relative to the orbital frame.
Mat3 base_rotation(const Model& model, const VecX& q);

}  // namespace postcapture
