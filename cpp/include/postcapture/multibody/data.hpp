// Per-evaluation workspace for a Model: sized once, reused by every algorithm so
// that evaluations do not allocate.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "postcapture/multibody/model.hpp"

namespace postcapture {

using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// Kinematics of one frame relative to the orbital frame, all expressed in the
// orbital frame: pose, velocity of the origin and angular velocity, the 6 x nv
// Jacobian (rows: linear, angular) and the bias acceleration (the acceleration
// when the generalized accelerations are zero).
struct FrameState {
  Mat3 rotation = Mat3::Identity();
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 omega = Vec3::Zero();
  Mat6X jacobian;
  Vec6 bias = Vec6::Zero();
  void resize(int nv) { jacobian.setZero(6, nv); }
};

// One body's share of the articulated-body recursion (articulated_forward_dynamics),
// in its local coordinates u = (root velocity, root angular velocity, modal rates)
// and its own coordinates w (joint rates, then modal rates): u = A u_parent + E w.
struct ArticulatedBody {
  MatX inertia;                         // articulated inertia I, (6 + modes)^2: its top six rows and
                                        // the lower triangle of its modal block (all that is read)
  VecX bias;                            // articulated bias force p
  MatX factor;                          // Cholesky factor L of D = E^T I E
  Mat6X projection;                     // (I E) L^-T, rows of u's first 6 entries
  VecX joint_force;                     // L^-1 (f_w - E^T p), then w_dot
  VecX acceleration;                    // u_dot
};

struct Data {
  explicit Data(const Model& model);

  std::vector<FrameState> body;         // body frame (after the joint) of each body
  // By forward kinematics, per body: the columns of its root's Jacobian at its
  // flexible parent's modal rates (6 x the parent's modes), and its revolute
  // joint's axis (orbital axes).
  std::vector<Mat6X> mount_modes;
  std::vector<Vec3> joint_axis;
  std::vector<ArticulatedBody> articulated;
  FrameState scratch;                   // joint frame on a flexible parent, during kinematics
  MatX mass_matrix;                     // nv x nv
  VecX bias_force;                      // c(q, v)
  VecX acceleration;                    // forward dynamics result
  MatX cholesky;                        // lower Cholesky factor L of mass_matrix, 1/L_jj on the diagonal
  VecX generalized_force;               // c + f, scratch of forward dynamics
  VecX zero_velocity;                   // v = 0, for evaluations that do not depend on v
};

}  // namespace postcapture
