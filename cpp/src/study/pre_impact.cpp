#include "postcapture/study/pre_impact.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/algorithm/outputs.hpp"
#include "spatial/spatial.hpp"

namespace postcapture {

namespace {

const Approach& approach(const Scenario& s, const std::string& impact) {
  if (impact == "soft") return s.soft;
  if (impact == "hard") return s.hard;
  throw std::invalid_argument("impact = \"" + impact + "\": expected \"soft\" or \"hard\"");
}

// Velocity (linear, angular; orbital axes) the end effector has at contact.
Vec6 end_effector_twist(const Scenario& s, const Approach& a, const FrameState& grapple) {
  Vec6 twist;
  twist.tail<3>() = grapple.omega;
  if (a.kind == ApproachKind::Matched) {
    twist.head<3>() = grapple.velocity;
    return twist;
  }
  // Tangential velocity of the grapple point: its velocity relative to the payload's base.
  const Vec3 tangential = grapple.velocity - s.payload_velocity;
  if (tangential.norm() < 1e-12)
    throw std::invalid_argument(s.source + ": the grapple point has no tangential velocity (on the spin axis?): "
                                "the approach angle is undefined");
  const Vec3 dir = Eigen::AngleAxisd(a.angle, s.payload_spin.normalized()) * tangential.normalized();
  twist.head<3>() = a.speed * dir + (a.kind == ApproachKind::Relative ? grapple.velocity : Vec3::Zero());
  return twist;
}

}  // namespace

PreImpact pre_impact_state(const Scenario& s, const std::string& impact) {
  const Approach& a = approach(s, impact);
  PreImpact pre;
  pre.payload = ImpactBody{&s.payload, s.payload_q0, VecX::Zero(s.payload.nv), s.payload_contact};
  pre.chaser = ImpactBody{&s.chaser, s.chaser_q0, VecX::Zero(s.chaser.nv), s.chaser_contact};
  VecX& vp = pre.payload.v;
  vp.head<3>() = s.payload_velocity;
  vp.segment<3>(3) = base_rotation(s.payload, s.payload_q0).transpose() * s.payload_spin;

  Data pd(s.payload);
  FrameState grapple;
  grapple.resize(s.payload.nv);
  forward_kinematics(s.payload, pd, s.payload_q0, vp);
  frame_kinematics(s.payload, pd, s.payload_contact, s.payload_q0, vp, grapple);
  const Vec6 target = end_effector_twist(s, a, grapple);

  // Unknown chaser rates: the revolute joints, and the base if it floats. Rows: the
  // end-effector twist, and zero momentum (the base rows of M v are the linear
  // momentum and the angular momentum about the base origin).
  const Model& cm = s.chaser;
  std::vector<int> cols;
  const bool floating = cm.bodies[0].joint == JointType::Free && s.chaser_base == ChaserBase::ZeroMomentum;
  if (floating)
    for (int i = 0; i < 6; ++i) cols.push_back(i);
  for (int b : revolute_bodies(cm)) cols.push_back(cm.bodies[b].idx_v);
  Data cd(cm);
  const Mat6X jc = frame_jacobian(cm, cd, s.chaser_q0, s.chaser_contact);
  const int rows = 6 + (floating ? 6 : 0);
  MatX a_mat = MatX::Zero(rows, static_cast<Eigen::Index>(cols.size()));
  VecX rhs = VecX::Zero(rows);
  a_mat.topRows(6) = jc(Eigen::all, cols);
  if (cm.bodies[0].joint == JointType::Free && s.chaser_base == ChaserBase::InertiallyFixed)
    pre.chaser.v.segment<3>(3) = base_rotation(cm, s.chaser_q0).transpose() * Vec3(0.0, -cm.orbit.rate, 0.0);
  rhs.head<6>() = target - jc * pre.chaser.v;  // the joints add to the base's own motion
  if (floating) a_mat.bottomRows(6) = mass_matrix(cm, cd, s.chaser_q0).topRows(6)(Eigen::all, cols);
  const VecX x = a_mat.completeOrthogonalDecomposition().solve(rhs);
  const double residual = (a_mat * x - rhs).norm();
  if (!(residual <= 1e-8 * std::max(1.0, rhs.norm()))) {
    std::ostringstream os;
    os << s.source << ": approach." << impact << ": the chaser cannot give its end effector the velocity "
       << target.transpose() << " (linear, angular; residual " << residual
       << "): the arm is at or near a singular configuration, or its joints cannot turn the end effector that way "
          "(a planar arm cannot follow a spin out of its plane)";
    throw std::invalid_argument(os.str());
  }
  for (size_t k = 0; k < cols.size(); ++k) pre.chaser.v[cols[k]] = x[static_cast<Eigen::Index>(k)];
  return pre;
}


}  // namespace postcapture
