// Forward kinematics of bodies and material frames, with Jacobians (paper Eqs. 4-7)
// and bias accelerations, relative to the rotating orbital frame.
#pragma once

#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

// Fills data.body[i] for every body: pose, velocity, Jacobian, bias acceleration.
void forward_kinematics(const Model& model, Data& data, const VecX& q, const VecX& v);

// Kinematics of a material frame; requires forward_kinematics at the same state.
void frame_kinematics(const Model& model, const Data& data, const FrameRef& frame,
                      const VecX& q, const VecX& v, FrameState& out);

// 6 x nv Jacobian of a frame (rows: linear velocity of its origin, angular
// velocity, both in the orbital frame). Runs forward kinematics itself.
Mat6X frame_jacobian(const Model& model, Data& data, const VecX& q, const FrameRef& frame);

// q_dot from v: the base quaternion rate from its body angular velocity, all other
// coordinates one to one. `stabilization` pulls |quat| back to 1 (1/s).
void configuration_rate(const Model& model, const VecX& q, const VecX& v, VecX& qdot,
                        double stabilization = 0.0);

// q advanced by v*dt on the configuration manifold (quaternion by exponential map).
VecX integrate_configuration(const Model& model, const VecX& q, const VecX& v, double dt);

// Normalizes the base quaternion in place (no-op for a fixed root).
void normalize_configuration(const Model& model, VecX& q);

}  // namespace postcapture
