#include "postcapture/algorithm/kinematics.hpp"

#include <cmath>
#include <stdexcept>

#include "spatial/spatial.hpp"
#include "multibody/station.hpp"

namespace postcapture {

namespace detail {

void station_kinematics(const Model& model, int body, const StationModes& modes, const VecX& q,
                        const VecX& v, StationKinematics& out) {
  const Body& b = model.bodies[body];
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  const auto eta = q.segment(b.idx_modes_q, b.n_modes);
  const auto rate = v.segment(b.idx_modes_v, b.n_modes);
  // Deflections, slopes and twist, and their rates: one pass per direction (a
  // handful of modes, where an Eigen dot of runtime size costs more than its terms).
  double wy = 0.0, sy = 0.0, wyd = 0.0, syd = 0.0, wz = 0.0, sz = 0.0, wzd = 0.0, szd = 0.0, tw = 0.0, twd = 0.0;
  for (int i = 0; i < ny; ++i) {
    wy += modes.wy[i] * eta[i], sy += modes.dwy[i] * eta[i];
    wyd += modes.wy[i] * rate[i], syd += modes.dwy[i] * rate[i];
  }
  for (int i = 0; i < nz; ++i) {
    wz += modes.wz[i] * eta[ny + i], sz += modes.dwz[i] * eta[ny + i];
    wzd += modes.wz[i] * rate[ny + i], szd += modes.dwz[i] * rate[ny + i];
  }
  for (int i = 0; i < nt; ++i) tw += modes.twist[i] * eta[ny + nz + i], twd += modes.twist[i] * rate[ny + nz + i];
  const SinCos turn_z = sin_cos(sy);
  out.rotation = rot_zyx(turn_z, sin_cos(-sz), sin_cos(tw));
  // The deflected axis R_z R_y e_x and the once-turned y axis R_z e_y.
  const Vec3 ex = out.rotation.col(0), ey(-turn_z.s, turn_z.c, 0.0);
  out.sv.setZero(3, b.n_modes);
  out.sw.setZero(3, b.n_modes);
  // Column by column: Eigen's outer products would allocate a temporary here.
  for (int i = 0; i < ny; ++i) {
    out.sv(1, i) = modes.wy[i];
    out.sw(2, i) = modes.dwy[i];
  }
  for (int i = 0; i < nz; ++i) {
    out.sv(2, ny + i) = modes.wz[i];
    out.sw.col(ny + i) = -modes.dwz[i] * ey;
  }
  for (int i = 0; i < nt; ++i) out.sw.col(ny + nz + i) = modes.twist[i] * ex;
  // Foreshortening u = -1/2 (ey^T hy ey + ez^T hz ez): du/d(eta) = -(hy ey, hz ez).
  double u = 0.0, ud = 0.0, udd = 0.0;
  if (b.beam.geometric_stiffening) {
    // Per plane (h symmetric): g = h eta, g_dot = h eta_dot; u = -eta.g/2, u_dot =
    // -eta_dot.g, u_b = -eta_dot.g_dot.
    auto plane = [&](const MatX& h, int first, int n) {
      for (int i = 0; i < n; ++i) {
        double g = 0.0, gd = 0.0;
        for (int j = 0; j < n; ++j) g += h(i, j) * eta[first + j], gd += h(i, j) * rate[first + j];
        u -= 0.5 * eta[first + i] * g;
        ud -= rate[first + i] * g;
        udd -= rate[first + i] * gd;
        out.sv(0, first + i) = -g;
      }
    };
    plane(modes.hy, 0, ny);
    plane(modes.hz, ny, nz);
  }
  out.position = Vec3(modes.station + u, wy, wz);
  out.velocity = Vec3(ud, wyd, wzd);
  out.accel_bias = Vec3(udd, 0.0, 0.0);
  const Vec3 omega_zy = syd * Vec3::UnitZ() - szd * ey;
  out.omega = omega_zy + twd * ex;
  out.alpha_bias = (syd * Vec3::UnitZ()).cross(-szd * ey) + omega_zy.cross(twd * ex);
}

namespace {
// J of a point at r from a frame with Jacobian j: same angular rows, J_v - [r]x J_w
// (a copy at r = 0, as for most joints mounted on a beam's station itself).
void shift_jacobian(const Mat6X& j, const Vec3& r, Mat6X& out) {
  out = j;
  if (r.isZero(0.0)) return;
  for (int c = 0; c < out.cols(); ++c) out.col(c).template head<3>() -= r.cross(j.col(c).template tail<3>());
}
}  // namespace

void compose_offset(const FrameState& parent, const Vec3& p_rel, const Mat3& r_rel, FrameState& out,
                    bool jacobian) {
  if (p_rel.isZero(0.0) && r_rel.isIdentity(0.0)) {  // a joint on the station itself: the same frame
    out.position = parent.position;
    out.rotation = parent.rotation;
    out.velocity = parent.velocity;
    out.omega = parent.omega;
    out.bias = parent.bias;
    if (jacobian) out.jacobian = parent.jacobian;
    return;
  }
  const Vec3 r = parent.rotation * p_rel;
  const Vec3 zero = Vec3::Zero();
  relative_motion(parent, r, zero, zero, zero, zero, out);
  out.rotation = parent.rotation * r_rel;
  if (jacobian) shift_jacobian(parent.jacobian, r, out.jacobian);
}

void compose_station(const Model& model, int body, const FrameState& root, const StationKinematics& s,
                     FrameState& out, bool jacobian) {
  const Mat3& rot = root.rotation;
  const Vec3 r = rot * s.position;
  relative_motion(root, r, rot * s.velocity, rot * s.accel_bias, rot * s.omega, rot * s.alpha_bias, out);
  out.rotation = rot * s.rotation;
  if (!jacobian) return;
  shift_jacobian(root.jacobian, r, out.jacobian);
  const Body& b = model.bodies[body];
  out.jacobian.block(0, b.idx_modes_v, 3, b.n_modes) += rot * s.sv;
  out.jacobian.block(3, b.idx_modes_v, 3, b.n_modes) += rot * s.sw;
}

void body_kinematics(const Model& model, Data& data, const VecX& q, const VecX& v, bool jacobians) {
  if (!model.finalized) throw std::logic_error("forward_kinematics: model not finalized");
  StationKinematics st;
  FrameState& joint = data.scratch;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    FrameState& out = data.body[i];
    if (b.parent < 0) {
      if (jacobians) out.jacobian.setZero();
      out.bias.setZero();
      out.position.setZero();
      out.rotation.setIdentity();
      out.velocity.setZero();
      out.omega.setZero();
      if (b.joint == JointType::Free) {
        out.position = q.segment<3>(0);
        out.rotation = base_quaternion(q).toRotationMatrix();
        out.velocity = v.segment<3>(0);
        out.omega = out.rotation * v.segment<3>(3);
        if (jacobians) {
          out.jacobian.block<3, 3>(0, 0).setIdentity();
          out.jacobian.block<3, 3>(3, 3) = out.rotation;
        }
      }
      continue;
    }
    // Joint frame: the parent's (deformed) mount point, then the constant mount offset.
    const FrameState& parent = data.body[b.parent];
    if (model.bodies[b.parent].flexible) {
      station_kinematics(model, b.parent, model.mount_modes[i], q, v, st);
      compose_station(model, b.parent, parent, st, joint, jacobians);
      compose_offset(joint, b.mount.offset, b.mount.rotation, out, jacobians);
      // The parent's modal rates move this body's root: their columns of its Jacobian.
      const Vec3 r = out.position - joint.position;
      Mat6X& map = data.mount_modes[i];
      map.bottomRows<3>() = parent.rotation * st.sw;
      map.topRows<3>() = parent.rotation * st.sv;
      for (int c = 0; c < map.cols(); ++c) map.col(c).head<3>() -= r.cross(map.col(c).tail<3>());
    } else {
      compose_offset(parent, b.mount.offset, b.mount.rotation, out, jacobians);
    }
    if (b.joint == JointType::Revolute) {
      const Vec3 axis = out.rotation * b.axis;
      const double rate = v[b.idx_v];
      out.bias.template tail<3>() += out.omega.cross(axis * rate);
      out.omega += axis * rate;
      data.joint_axis[i] = axis;
      if (jacobians) out.jacobian.block<3, 1>(3, b.idx_v) += axis;
      out.rotation = out.rotation * axis_rotation(b.axis, q[b.idx_q]);
    }
  }
}

}  // namespace detail

void forward_kinematics(const Model& model, Data& data, const VecX& q, const VecX& v) {
  detail::body_kinematics(model, data, q, v, true);
}

void frame_kinematics(const Model& model, const Data& data, const FrameRef& frame, const VecX& q,
                      const VecX& v, FrameState& out) {
  using namespace detail;
  if (frame.body < 0 || frame.body >= static_cast<int>(model.bodies.size()))
    throw std::invalid_argument("frame body index " + std::to_string(frame.body) + " does not exist");
  out.resize(model.nv);
  const FrameState& root = data.body[frame.body];
  if (model.bodies[frame.body].flexible) {
    StationKinematics st;
    FrameState tmp;
    tmp.resize(model.nv);
    station_kinematics(model, frame.body, station_modes(model.bodies[frame.body], frame.station), q, v, st);
    compose_station(model, frame.body, root, st, tmp);
    compose_offset(tmp, frame.offset, frame.rotation, out);
  } else {
    compose_offset(root, frame.offset, frame.rotation, out);
  }
}

Mat6X frame_jacobian(const Model& model, Data& data, const VecX& q, const FrameRef& frame) {
  const VecX v = VecX::Zero(model.nv);
  forward_kinematics(model, data, q, v);
  FrameState fs;
  frame_kinematics(model, data, frame, q, v, fs);
  return fs.jacobian;
}

void configuration_rate(const Model& model, const VecX& q, const VecX& v, VecX& qdot, double stabilization) {
  qdot.resize(model.nq);
  if (model.bodies[0].joint == JointType::Free) {
    qdot.segment<3>(0) = v.segment<3>(0);
    // q_dot = 1/2 q (x) (0, w_body), quaternion stored (x, y, z, w).
    const Vec3 qv = q.segment<3>(3), w = v.segment<3>(3);
    const double qw = q[6];
    const double err = 1.0 - q.segment<4>(3).squaredNorm();
    qdot.segment<3>(3) = 0.5 * (qw * w + qv.cross(w)) + stabilization * err * qv;
    qdot[6] = -0.5 * qv.dot(w) + stabilization * err * qw;
    qdot.tail(model.nq - 7) = v.tail(model.nv - 6);
  } else {
    qdot = v;
  }
}

VecX integrate_configuration(const Model& model, const VecX& q, const VecX& v, double dt) {
  VecX out = q;
  if (model.bodies[0].joint == JointType::Free) {
    out.segment<3>(0) += dt * v.segment<3>(0);
    const Vec3 w = v.segment<3>(3) * dt;
    const Eigen::Quaterniond dq(Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Vec3::UnitX()));
    const Eigen::Quaterniond qn = (detail::base_quaternion(q) * dq).normalized();
    out.segment<4>(3) << qn.x(), qn.y(), qn.z(), qn.w();
    out.tail(model.nq - 7) += dt * v.tail(model.nv - 6);
  } else {
    out += dt * v;
  }
  return out;
}

void normalize_configuration(const Model& model, VecX& q) {
  if (model.bodies[0].joint == JointType::Free) q.segment<4>(3).normalize();
}

}  // namespace postcapture
