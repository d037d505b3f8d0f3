// Equations of motion M(q) v_dot = c(q, v) + f (paper Eq. 1), by Kane's method over
// the mass elements of the model: rigid bodies, Gauss points of the beams, tips.
#pragma once

#include "postcapture/data.hpp"
#include "postcapture/model.hpp"

namespace postcapture {

// Generalized mass matrix into data.mass_matrix (symmetric positive definite).
const MatX& mass_matrix(const Model& model, Data& data, const VecX& q);

// c(q, v) into data.bias_force: minus Coriolis/centrifugal (relative to the orbital
// frame, including its rotation), elastic and damping forces, gravity (central
// inverse-square field with the gravity-gradient torque on each body).
const VecX& bias_force(const Model& model, Data& data, const VecX& q, const VecX& v);

// Both at once (one kinematics pass).
void mass_matrix_and_bias(const Model& model, Data& data, const VecX& q, const VecX& v);

// v_dot = M^-1 (c + f) into data.acceleration.
const VecX& forward_dynamics(const Model& model, Data& data, const VecX& q, const VecX& v,
                             const VecX& f);

}  // namespace postcapture
