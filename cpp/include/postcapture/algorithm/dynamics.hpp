// Equations of motion M(q) v_dot = c(q, v) + f (paper Eq. 1), by Kane's method over
// the mass elements of the model: rigid bodies, Gauss points of the beams, tips.
#pragma once

#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

// Generalized mass matrix into data.mass_matrix (symmetric positive definite).
const MatX& mass_matrix(const Model& model, Data& data, const VecX& q);

// c(q, v) into data.bias_force: minus Coriolis/centrifugal (relative to the orbital
// frame, including its rotation), elastic and damping forces, gravity (central
// inverse-square field with the gravity-gradient torque on each rigid element; on a
// beam's distributed mass, the field to first order about the beam's root).
const VecX& bias_force(const Model& model, Data& data, const VecX& q, const VecX& v);

// Both at once (one kinematics pass).
void mass_matrix_and_bias(const Model& model, Data& data, const VecX& q, const VecX& v);

// v_dot = M^-1 (c + f) into data.acceleration (f empty: no applied force), by
// the faster of the two algorithms below for this model: the dense one up to
// nv = 9, the recursion above.
const VecX& forward_dynamics(const Model& model, Data& data, const VecX& q, const VecX& v,
                             const VecX& f);

// M and c assembled (data.mass_matrix, data.bias_force), then a Cholesky solve:
// O(nv^3).
const VecX& dense_forward_dynamics(const Model& model, Data& data, const VecX& q, const VecX& v,
                                   const VecX& f);

// The articulated-body recursion over the tree, a flexible body's modes taken as
// coordinates of the body: O(bodies), data.mass_matrix and data.bias_force not
// formed. The same v_dot as the dense path to round-off.
const VecX& articulated_forward_dynamics(const Model& model, Data& data, const VecX& q, const VecX& v,
                                         const VecX& f);

}  // namespace postcapture
