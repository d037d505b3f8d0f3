#include "impact/contact.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "spatial/spatial.hpp"

namespace postcapture {

namespace {

void check_side(const ImpactBody& side, const std::string& name) {
  if (side.model == nullptr) throw std::invalid_argument(name + ".model is null");
  const Model& m = *side.model;
  if (!m.finalized) throw std::invalid_argument(name + ".model is not finalized: call finalize(model) first");
  try {
    check_state(m, side.q, side.v);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
  const FrameRef& c = side.contact;
  if (c.body < 0 || c.body >= static_cast<int>(m.bodies.size()))
    throw std::invalid_argument(name + ".contact.body = " + std::to_string(c.body) + " does not name a body");
  const Body& b = m.bodies[c.body];
  if (b.flexible && !(c.station >= 0.0 && c.station <= b.beam.length))
    throw std::invalid_argument(name + ".contact.station = " + std::to_string(c.station) + " must lie on beam '" +
                                b.name + "' [0, " + std::to_string(b.beam.length) + "]");
  if (!c.offset.allFinite() || !c.rotation.allFinite() ||
      (c.rotation.transpose() * c.rotation - Mat3::Identity()).norm() > 1e-9 || c.rotation.determinant() < 0.0)
    throw std::invalid_argument(name + ".contact: offset must be finite and rotation a proper rotation matrix");
}

}  // namespace

FrameState contact_frame_state(const ImpactBody& side) {
  check_side(side, "contact side");
  Data data(*side.model);
  forward_kinematics(*side.model, data, side.q, side.v);
  FrameState out;
  frame_kinematics(*side.model, data, side.contact, side.q, side.v, out);
  return out;
}

namespace detail {

ContactKinematics contact_kinematics(const ImpactBody& chaser, const ImpactBody& payload) {
  check_side(chaser, "chaser");
  check_side(payload, "payload");
  ContactKinematics k;
  auto side = [](const ImpactBody& s, FrameState& frame, MatX& mass) {
    Data data(*s.model);
    mass = mass_matrix(*s.model, data, s.q);
    forward_kinematics(*s.model, data, s.q, s.v);
    frame_kinematics(*s.model, data, s.contact, s.q, s.v, frame);
  };
  side(chaser, k.chaser, k.mc);
  side(payload, k.payload, k.mp);
  // The chaser point at the payload contact origin: v + w x d, i.e. J_v - [d]x J_w.
  const Vec3 d = k.payload.position - k.chaser.position;
  k.jc = k.chaser.jacobian;
  k.jc.topRows<3>() -= skew(d) * k.chaser.jacobian.bottomRows<3>();
  k.jp = k.payload.jacobian;
  return k;
}

void fill_kinetic_energies(const ContactKinematics& k, const ImpactBody& chaser, const ImpactBody& payload,
                           ImpactResult& r) {
  r.kinetic_before = 0.5 * (chaser.v.dot(k.mc * chaser.v) + payload.v.dot(k.mp * payload.v));
  r.kinetic_after = 0.5 * (r.v_chaser.dot(k.mc * r.v_chaser) + r.v_payload.dot(k.mp * r.v_payload));
}

int numerical_rank(const MatX& a, double relative_tolerance) {
  if (a.size() == 0) return 0;
  const VecX s = Eigen::JacobiSVD<MatX>(a).singularValues();
  if (s.size() == 0 || s[0] == 0.0) return 0;
  int r = 0;
  for (int i = 0; i < s.size(); ++i)
    if (s[i] > relative_tolerance * s[0]) ++r;
  return r;
}

}  // namespace detail
}  // namespace postcapture
