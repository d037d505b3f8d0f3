// One body's share of the equations of motion in its local coordinates
// u = (root velocity, root angular velocity, the body's modal rates), orbital axes
// at the root origin: M = sum_i G_i^T M_i G_i and c = sum_i G_i^T c_i over the
// bodies, u_i = G_i v. The dense assembly (dynamics.cpp) and the articulated-body
// recursion (articulated.cpp) are two ways of solving the same sums.
#pragma once

#include "multibody/elements.hpp"

namespace postcapture::detail {

// A beam's Gauss-point forces along the deflection directions and moments about
// its axis; the modal forces are their products with the shape functions.
struct PointLoads {
  PointValues x, y, z, twist;
};

// Scratch of body_dynamics, reused across bodies and calls (no allocation).
struct BodyScratch {
  BeamPoints points;
  PointLoads loads;
};

// Body i's local mass matrix into *m and bias (inertial, gravity, elastic and
// damping forces) into *c, both zeroed and sized 6 + n_modes first; either may be
// null. forward_kinematics must have run at (q, v). A welded body gives zeros.
void body_dynamics(const Model& model, const Data& data, int i, const VecX& q, const VecX& v, LocalMatrix* m,
                   LocalVector* c, BodyScratch& scratch);

// Throw std::logic_error unless finalize(model) has run; std::invalid_argument
// unless f is empty (no applied force) or has nv entries.
void require_finalized(const Model& model);
void check_force(const Model& model, const VecX& f);

}  // namespace postcapture::detail
