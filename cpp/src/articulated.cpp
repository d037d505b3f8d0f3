// Forward dynamics by the articulated-body recursion (Featherstone), with each
// flexible body's modal coordinates as coordinates of the body itself: its local
// coordinates u = (root velocity, root angular velocity, modal rates) follow from
// its parent's as u = A u_parent + E w, w its joint and modal rates, where A
// moves the parent's root twist to this root and adds the mount station's modal
// motion (data.mount_modes). The local mass matrix and bias of each body
// (body_dynamics) are the dense path's; only the solution differs, O(bodies)
// instead of O(nv^3), so the two agree to round-off.
#include <stdexcept>
#include <string>

#include "body_dynamics.hpp"
#include "cholesky.hpp"
#include "postcapture/dynamics.hpp"
#include "station.hpp"

namespace postcapture {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat6Modes = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, detail::StationKinematics::kMaxModes>;

// E of body i maps its own rates w (joint, then modal) to its local coordinates
// u: a free root's linear velocity (orbital axes) and angular velocity (body
// axes, turned by the rotation R), a revolute joint's rate about its axis, the
// modal rates one to one. Applied by its structure, never formed.
struct Motion {
  JointType joint;
  int modes;
  const Mat3& rotation;
  const Vec3& axis;
};

// (I E) from I (n x n): columns of I, turned for the root's angular velocity.
void inertia_times_motion(const Motion& e, const MatX& inertia, MatX& out) {
  const Eigen::Index n = inertia.rows();
  if (e.joint == JointType::Free) {
    out.leftCols<3>() = inertia.leftCols<3>();
    out.middleCols<3>(3).noalias() = inertia.middleCols<3>(3).lazyProduct(e.rotation);
  } else if (e.joint == JointType::Revolute) {
    out.col(0).noalias() = inertia.middleCols<3>(3).lazyProduct(e.axis);
  }
  out.rightCols(e.modes) = inertia.bottomRightCorner(n, e.modes);
}

// E^T x for x with n rows.
template <class X, class Out>
void motion_transpose_times(const Motion& e, const X& x, Out&& out) {
  if (e.joint == JointType::Free) {
    out.template topRows<3>() = x.template topRows<3>();
    out.template middleRows<3>(3).noalias() = e.rotation.transpose().lazyProduct(x.template middleRows<3>(3));
  } else if (e.joint == JointType::Revolute) {
    out.row(0).noalias() = e.axis.transpose().lazyProduct(x.template middleRows<3>(3));
  }
  out.bottomRows(e.modes) = x.bottomRows(e.modes);
}

// u += E w.
void add_motion_times(const Motion& e, const VecX& w, VecX& u) {
  if (e.joint == JointType::Free) {
    u.head<3>() += w.head<3>();
    u.segment<3>(3).noalias() += e.rotation * w.segment<3>(3);
  } else if (e.joint == JointType::Revolute) {
    u.segment<3>(3) += e.axis * w[0];
  }
  u.tail(e.modes) += w.tail(e.modes);
}

// The twist transform from the parent's root to this root at r (orbital axes),
// X = [1, -[r]x; 0, 1]: (v, w) -> (v - r x w, w), applied by its blocks.
Vec6 shift_twist(const Vec3& r, const Vec6& a) {
  Vec6 out = a;
  out.head<3>() -= r.cross(a.tail<3>());
  return out;
}

// X^T y for the columns y of a 6-row matrix: (f, n) -> (f, n + r x f).
template <class M>
void shift_wrenches(const Vec3& r, M& y) {
  for (Eigen::Index c = 0; c < y.cols(); ++c) y.col(c).template tail<3>() += r.cross(y.col(c).template head<3>());
}

// X^T I X for I = [A, B; B^T, C] (3 x 3 blocks), with R = [r]x (R^T = -R):
// [A, B - A R; B^T + R A, C + R B - B^T R - R A R].
Mat6 shift_inertia(const Vec3& r, const Mat6& inertia) {
  const Mat3 rx = detail::skew(r);
  const auto a = inertia.topLeftCorner<3, 3>(), b = inertia.topRightCorner<3, 3>();
  const Mat3 ar = a * rx;
  Mat6 out;
  out.topLeftCorner<3, 3>() = a;
  out.topRightCorner<3, 3>() = b - ar;
  out.bottomLeftCorner<3, 3>() = out.topRightCorner<3, 3>().transpose();
  const Mat3 rb = rx * b;
  out.bottomRightCorner<3, 3>() = inertia.bottomRightCorner<3, 3>() + rb + rb.transpose() - rx * ar;
  return out;
}

}  // namespace

const VecX& articulated_forward_dynamics(const Model& model, Data& data, const VecX& q, const VecX& v,
                                         const VecX& f) {
  detail::require_finalized(model);
  detail::check_force(model, f);
  detail::body_kinematics(model, data, q, v, false);
  const int nb = static_cast<int>(model.bodies.size());
  for (ArticulatedBody& a : data.articulated) {
    a.inertia.setZero();
    a.bias.setZero();
  }
  detail::LocalMatrix ml;
  detail::LocalVector cl;
  detail::BodyScratch scratch;
  detail::LocalVector bias_w(detail::kMaxLocal);
  // Children before parents: each body's articulated inertia and bias, projected
  // past its own coordinates onto its parent.
  for (int i = nb - 1; i >= 0; --i) {
    const Body& b = model.bodies[i];
    ArticulatedBody& a = data.articulated[i];
    if (!model.welded[i]) {
      detail::body_dynamics(model, data, i, q, v, &ml, &cl, scratch);
      a.inertia += ml;
      a.bias -= cl;
    }
    const int nw = b.nv_joint + b.n_modes;
    const Motion e{b.joint, b.n_modes, data.body[i].rotation, data.joint_axis[i]};
    if (nw > 0) {
      inertia_times_motion(e, a.inertia, a.inertia_motion);
      motion_transpose_times(e, a.inertia_motion, a.factor);
      if (!detail::factor_spd(a.factor, a.factor))
        throw std::runtime_error("forward_dynamics: the articulated inertia of body '" + b.name +
                                 "' is not positive definite");
      for (int k = 0; k < b.nv_joint; ++k) a.joint_force[k] = f.size() ? f[b.idx_v + k] : 0.0;
      for (int k = 0; k < b.n_modes; ++k) a.joint_force[b.nv_joint + k] = f.size() ? f[b.idx_modes_v + k] : 0.0;
      motion_transpose_times(e, a.bias, bias_w.head(nw));
      a.joint_force -= bias_w.head(nw);
      detail::forward_substitute(a.factor, a.joint_force);
      a.projection = a.inertia_motion.topRows<6>().transpose();
      for (int c = 0; c < 6; ++c) detail::forward_substitute(a.factor, a.projection.col(c));
    }
    if (b.parent < 0) continue;
    Mat6 inertia = a.inertia.topLeftCorner<6, 6>();
    Vec6 bias = a.bias.head<6>();
    if (nw > 0) {
      inertia.noalias() -= a.projection.transpose() * a.projection;
      bias.noalias() += a.projection.transpose() * a.joint_force;
    }
    ArticulatedBody& p = data.articulated[b.parent];
    const Vec3 r = data.body[i].position - data.body[b.parent].position;
    p.inertia.topLeftCorner<6, 6>() += shift_inertia(r, inertia);
    const Mat6X& modes = data.mount_modes[i];
    const int np = static_cast<int>(modes.cols());
    if (np > 0) {
      Mat6Modes im = inertia * modes;
      p.inertia.block(6, 6, np, np).noalias() += modes.transpose() * im;
      shift_wrenches(r, im);
      p.inertia.block(0, 6, 6, np) += im;
      p.inertia.block(6, 0, np, 6) += im.transpose();
      p.bias.tail(np).noalias() += modes.transpose() * bias;
    }
    shift_wrenches(r, bias);
    p.bias.head<6>() += bias;
  }
  // Parents before children: accelerations.
  for (int i = 0; i < nb; ++i) {
    const Body& b = model.bodies[i];
    ArticulatedBody& a = data.articulated[i];
    Vec6 from_parent = Vec6::Zero();
    if (b.parent >= 0) {
      const VecX& ap = data.articulated[b.parent].acceleration;
      from_parent = shift_twist(data.body[i].position - data.body[b.parent].position, ap.head<6>());
      const Mat6X& modes = data.mount_modes[i];
      if (modes.cols() > 0) from_parent.noalias() += modes * ap.tail(modes.cols());
    }
    a.acceleration.setZero();
    a.acceleration.head<6>() = from_parent;
    const int nw = b.nv_joint + b.n_modes;
    if (nw == 0) continue;
    a.joint_force.noalias() -= a.projection * from_parent;
    detail::backward_substitute(a.factor, a.joint_force);
    add_motion_times(Motion{b.joint, b.n_modes, data.body[i].rotation, data.joint_axis[i]},
                     a.joint_force, a.acceleration);
    if (b.nv_joint > 0) data.acceleration.segment(b.idx_v, b.nv_joint) = a.joint_force.head(b.nv_joint);
    if (b.n_modes > 0) data.acceleration.segment(b.idx_modes_v, b.n_modes) = a.joint_force.tail(b.n_modes);
  }
  return data.acceleration;
}

}  // namespace postcapture
