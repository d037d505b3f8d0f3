// The paper's closed-form plastic impact, written as printed: the chaser receives
// +J^T f_c and the payload -J_p^T f_c (Eqs. 2-3), R_pb = [r_pb]x with the grapple
// point moving at v_p + w_p x r_pb = v_p - R_pb w_p, so Eqs. 21-25 hold with the
// printed signs.
#include <Eigen/Dense>
#include <sstream>
#include <stdexcept>

#include "impact/contact.hpp"
#include "postcapture/impact/impact.hpp"
#include "spatial/spatial.hpp"

namespace postcapture {

namespace {

double condition(const MatX& symmetric) {
  const VecX ev = Eigen::SelfAdjointEigenSolver<MatX>(symmetric, Eigen::EigenvaluesOnly).eigenvalues();
  return ev.minCoeff() > 0.0 ? ev.maxCoeff() / ev.minCoeff() : INFINITY;
}

}  // namespace

ImpactResult solve_impact_paper_eq16(const ImpactBody& chaser, const ImpactBody& payload) {
  const detail::ContactKinematics k = detail::contact_kinematics(chaser, payload);
  const MatX j = k.jc, jp = k.jp;
  const int np = static_cast<int>(jp.cols());
  const MatX p = jp * jp.transpose();  // Eq. 9
  const MatX q = jp.transpose() * jp;  // Eq. 15
  ImpactResult r;
  r.constraint_rows = 6;
  r.chaser_rank = detail::numerical_rank(j, 1e-9);
  r.payload_rank = detail::numerical_rank(jp, 1e-9);
  MatX g_stack(6, j.cols() + np);
  g_stack << j, -jp;
  r.jacobian_rank = detail::numerical_rank(g_stack, 1e-9);
  r.condition_number = condition(p);
  if (r.payload_rank < 6 || r.payload_rank < np) {
    std::ostringstream os;
    os << "solve_impact_paper_eq16: J_p (6 x " << np << ") has rank " << r.payload_rank << ": "
       << (r.payload_rank < 6 ? "P = J_p J_p^T (Eq. 9) is singular" : "Q = J_p^T J_p (Eq. 15) is singular")
       << "; Eqs. 14-17 need exactly 6 independent payload coordinates, use solve_impact";
    throw std::domain_error(os.str());
  }
  const MatX pinv_jp_mp = p.ldlt().solve(jp * k.mp);           // P^-1 J_p M_p
  const MatX qinv_jpt_j = q.ldlt().solve(jp.transpose() * j);  // Q^-1 J_p^T J (Eq. 14)
  const MatX g = j.transpose() * pinv_jp_mp * qinv_jpt_j + k.mc;        // Eq. 17
  const VecX h = j.transpose() * (pinv_jp_mp * payload.v) + k.mc * chaser.v;
  r.v_chaser = g.fullPivLu().solve(h);                         // Eq. 16
  r.v_payload = qinv_jpt_j * r.v_chaser;                       // Eq. 14
  // f_c from the payload's momentum balance M_p dv_p = -J_p^T f_c.
  const Vec6 fc = -pinv_jp_mp * (r.v_payload - payload.v);
  r.impulse_force = fc.head<3>();
  r.impulse_moment = fc.tail<3>();
  detail::fill_kinetic_energies(k, chaser, payload, r);
  return r;
}

ImpactResult solve_impact_paper_eq21(const ImpactBody& chaser, const ImpactBody& payload) {
  const detail::ContactKinematics k = detail::contact_kinematics(chaser, payload);
  const Model& pm = *payload.model;
  if (pm.bodies.size() != 1 || pm.bodies[0].joint != JointType::Free)
    throw std::invalid_argument("solve_impact_paper_eq21: the payload must be a single free rigid body (it has " +
                                std::to_string(pm.bodies.size()) + " bodies)");
  const RigidProperties& body = pm.bodies[0].rigid;
  const Mat3 rot = detail::base_quaternion(payload.q).toRotationMatrix();
  const Vec3 com = rot * body.com;  // from the base origin
  const double mp = body.mass;
  const Mat3 ip = rot * body.inertia * rot.transpose();  // centroidal, orbital axes (Eq. 19)
  const Mat3 ip_inv = ip.inverse();
  // Extended velocities w_p = (v_cm, omega) before the impact.
  const Vec3 omega_i = rot * payload.v.segment<3>(3);
  const Vec3 v_i = payload.v.head<3>() + omega_i.cross(com);
  const Mat3 rpb = detail::skew(k.payload.position - (payload.q.head<3>() + com));  // Eq. 20
  const MatX j = k.jc.topRows<3>();
  const Mat3 kk = Mat3::Identity() - mp * rpb * ip_inv * rpb;  // Eq. 23
  const Mat3 k_inv = kk.inverse();
  const Vec3 b = -mp * rpb * ip_inv * rpb * v_i + rpb * omega_i;
  const MatX g = mp * j.transpose() * k_inv * j + k.mc;                            // Eq. 21
  const VecX h = -mp * j.transpose() * (k_inv * b - v_i) + k.mc * chaser.v;       // Eq. 22
  ImpactResult r;
  r.constraint_rows = 3;
  r.chaser_rank = detail::numerical_rank(j, 1e-9);
  r.payload_rank = 3;  // a free rigid body's point can move in every direction
  r.jacobian_rank = 3;
  r.condition_number = condition(kk);
  r.v_chaser = g.fullPivLu().solve(h);                         // Eq. 16
  const Vec3 v_f = k_inv * (j * r.v_chaser + b);               // Eq. 24
  const Vec3 omega_f = mp * ip_inv * rpb * (v_f - v_i) + omega_i;  // Eq. 25
  r.v_payload = payload.v;
  r.v_payload.head<3>() = v_f - omega_f.cross(com);
  r.v_payload.segment<3>(3) = rot.transpose() * omega_f;
  r.impulse_force = -mp * (v_f - v_i);
  detail::fill_kinetic_energies(k, chaser, payload, r);
  return r;
}

}  // namespace postcapture
