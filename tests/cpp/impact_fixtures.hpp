// Payloads, contact placement and momentum sums for the impact and capture tests.
#pragma once

#include <Eigen/Dense>
#include <random>

#include "postcapture/algorithm/energy.hpp"
#include "postcapture/impact/impact.hpp"
#include "test_support.hpp"

namespace postcapture::test {

// A free rigid satellite.
inline Model rigid_payload(std::mt19937& rng, double mass = 800.0) {
  Model m;
  add_root(m, "satellite", JointType::Free, RigidProperties{mass, random_vec(rng, 0.5), random_inertia(rng, 0.5 * mass)});
  finalize(m);
  return m;
}

// A rigid satellite with a hinged flexible appendage (the paper's scenario 2): 1 + 1 + 4 modes > 6 DoF.
inline Model appendage_payload(std::mt19937& rng) {
  Model m;
  add_root(m, "satellite", JointType::Free, RigidProperties{1000.0, random_vec(rng, 0.2), random_inertia(rng, 500.0)});
  add_beam(m, "appendage", FrameRef{0, 0.0, Vec3(0.8, 0.1, -0.2), random_rotation(rng)}, JointType::Revolute,
           random_vec(rng, 1.0).normalized(), random_beam(rng, 1, 2, 1));
  finalize(m);
  return m;
}

inline void set_base_pose(VecX& q, const Vec3& position, const Mat3& rotation) {
  const Eigen::Quaterniond r(rotation);
  q.head<3>() = position;
  q.segment<4>(3) << r.x(), r.y(), r.z(), r.w();
}

// Moves the payload's root so that its contact frame (on the root) coincides with the chaser's.
inline void place_payload(const ImpactBody& chaser, ImpactBody& payload) {
  const FrameState c = contact_frame_state(chaser);
  const Mat3 r = c.rotation * payload.contact.rotation.transpose();
  set_base_pose(payload.q, c.position - r * payload.contact.offset, r);
}

// Random chaser (random_tree, contact on its end body "payload") with random state.
inline ImpactBody random_chaser(std::mt19937& rng, const Model& m) {
  ImpactBody c;
  c.model = &m;
  random_state(m, rng, c.q, c.v);
  c.contact = FrameRef{m.body_index("payload"), 0.0, random_vec(rng, 0.4), random_rotation(rng)};
  return c;
}

// Payload with a random state, its contact on the root, placed at the chaser's contact.
inline ImpactBody random_payload(std::mt19937& rng, const Model& m, const ImpactBody& chaser) {
  ImpactBody p;
  p.model = &m;
  random_state(m, rng, p.q, p.v);
  p.contact = FrameRef{0, 0.0, random_vec(rng, 1.0), random_rotation(rng)};
  place_payload(chaser, p);
  return p;
}

inline Momentum momentum_of(const Model& m, const VecX& q, const VecX& v) {
  Data d(m);
  return momentum(m, d, q, v);
}

// Sum of both systems' momenta (free space: the orbital frame is inertial).
inline Momentum total_momentum(const ImpactBody& c, const VecX& vc, const ImpactBody& p, const VecX& vp) {
  const Momentum a = momentum_of(*c.model, c.q, vc), b = momentum_of(*p.model, p.q, vp);
  return Momentum{a.linear + b.linear, a.angular + b.angular};
}

}  // namespace postcapture::test
