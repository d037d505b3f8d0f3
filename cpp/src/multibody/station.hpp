// Kinematics of a station of a beam relative to the beam's root frame.
#pragma once

#include <Eigen/Geometry>

#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture::detail {

// Per-mode temporaries of fixed capacity (at most 12 modes per direction): no heap
// allocation; products into them are lazy (a handful of modes is too few for a GEMV).
using ModeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1>;

// Pose of the deformed cross-section at a station, in the root frame, with the
// relative motion subspace (columns: the body's modes) and the bias linear and
// angular accelerations. Orientation R = Rz(w_y') Ry(-w_z') Rx(twist): an exact
// rotation, so the model stays consistent (energy conserving) at any deflection.
// Position (station + u, w_y, w_z), u the foreshortening (zero for a linear beam).
struct StationKinematics {
  static constexpr int kMaxModes = 3 * BeamProperties::kMaxModes;
  using Cols = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxModes>;
  Vec3 position;
  Mat3 rotation;
  Cols sv, sw;       // d(position)/d(eta_dot), d(omega)/d(eta_dot), root frame
  Vec3 velocity, omega, accel_bias, alpha_bias;  // root frame
};

void station_kinematics(const Model& model, int body, const StationModes& modes, const VecX& q,
                        const VecX& v, StationKinematics& out);

// Motion of a point at r (orbital axes, from the root origin) moving relative to
// the root with velocity vel_rel (bias accel_rel when the accelerations are
// zero), and of a frame there turning relative to the root with omega_rel (bias
// alpha_rel). `Out` has position, velocity, omega and bias (a FrameState or a
// mass element); without kBias the bias is left as it was.
template <bool kBias = true, class Out>
void relative_motion(const FrameState& root, const Vec3& r, const Vec3& vel_rel, const Vec3& accel_rel,
                     const Vec3& omega_rel, const Vec3& alpha_rel, Out& out) {
  out.position = root.position + r;
  out.velocity = root.velocity + root.omega.cross(r) + vel_rel;
  out.omega = root.omega + omega_rel;
  if (!kBias) return;
  out.bias.template head<3>() = root.bias.template head<3>() + root.bias.template tail<3>().cross(r) +
                                root.omega.cross(root.omega.cross(r)) + 2.0 * root.omega.cross(vel_rel) +
                                accel_rel;
  out.bias.template tail<3>() = root.bias.template tail<3>() + root.omega.cross(omega_rel) + alpha_rel;
}

// out = parent composed with a constant offset (p_rel, R_rel in the parent frame);
// without `jacobian`, out.jacobian is left as it was.
void compose_offset(const FrameState& parent, const Vec3& p_rel, const Mat3& r_rel, FrameState& out,
                    bool jacobian = true);

// out = root frame of `body` composed with a station's relative motion.
void compose_station(const Model& model, int body, const FrameState& root, const StationKinematics& s,
                     FrameState& out, bool jacobian = true);

// forward_kinematics; without `jacobians` the bodies' Jacobians are not formed
// (the articulated-body recursion needs only data.mount_modes and data.joint_axis).
void body_kinematics(const Model& model, Data& data, const VecX& q, const VecX& v, bool jacobians);

}  // namespace postcapture::detail
