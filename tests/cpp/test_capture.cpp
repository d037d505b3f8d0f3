// The combined system after capture: every material point keeps its position and
// post-impact velocity, so momenta and kinetic energy carry over.
#include <gtest/gtest.h>

#include "impact_fixtures.hpp"
#include "postcapture/algorithm/energy.hpp"
#include "postcapture/impact/impact.hpp"
#include "postcapture/algorithm/kinematics.hpp"

using namespace postcapture;

namespace {

void expect_same_frame(const FrameState& a, const FrameState& b, double vscale, const std::string& what) {
  EXPECT_LT((a.position - b.position).norm(), 1e-12 * (1.0 + b.position.norm())) << what;
  EXPECT_LT((a.rotation - b.rotation).norm(), 1e-12) << what;
  EXPECT_LT((a.velocity - b.velocity).norm(), 1e-12 * vscale) << what;
  EXPECT_LT((a.omega - b.omega).norm(), 1e-12 * vscale) << what;
}

double rel(const Vec3& a, const Vec3& b) { return (a - b).norm() / b.norm(); }

}  // namespace

TEST(Capture, CombinedSystemKeepsEveryMaterialPointAndTheMomentum) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 8; ++trial) {
    Model chaser_model = test::random_tree(rng);
    Model payload_model = trial % 3 == 0   ? test::rigid_payload(rng)
                          : trial % 3 == 1 ? test::appendage_payload(rng)
                                           : test::random_tree(rng);
    ImpactBody chaser = test::random_chaser(rng, chaser_model);
    // Half the trials grasp the flexible first link at mid-span.
    if (trial % 2 == 1) chaser.contact = FrameRef{1, 1.1, test::random_vec(rng, 0.3), test::random_rotation(rng)};
    // The last two at its tip, where its fitted shapes would carry the payload
    // in the combined system: the capture keeps the chaser's.
    if (trial >= 6)
      chaser.contact = FrameRef{1, chaser_model.bodies[1].beam.length, test::random_vec(rng, 0.3), test::random_rotation(rng)};
    ImpactBody payload = test::random_payload(rng, payload_model, chaser);
    if (trial >= 4) payload.q.head<3>() += test::random_vec(rng, 0.4);  // welded where they are
    const ImpactResult r = solve_impact(chaser, payload);
    const CapturedSystem s = capture(chaser, payload, r);

    const int n0 = static_cast<int>(chaser_model.bodies.size());
    ASSERT_EQ(s.first_payload_body, n0);
    ASSERT_EQ(s.model.bodies.size(), chaser_model.bodies.size() + payload_model.bodies.size());
    EXPECT_EQ(s.model.nv, chaser_model.nv + payload_model.nv - 6);
    EXPECT_EQ(s.model.nq, chaser_model.nq + payload_model.nq - 7);
    EXPECT_EQ(s.model.bodies[n0].joint, JointType::Fixed);
    EXPECT_EQ(s.model.bodies[n0].parent, chaser.contact.body);
    if (trial % 3 == 2) EXPECT_EQ(s.model.bodies[n0].name, "payload.base");  // names kept unique

    Data dc(chaser_model), dp(payload_model), ds(s.model);
    forward_kinematics(chaser_model, dc, chaser.q, r.v_chaser);
    forward_kinematics(payload_model, dp, payload.q, r.v_payload);
    forward_kinematics(s.model, ds, s.q, s.v);
    const double vscale = 1.0 + r.v_chaser.norm() + r.v_payload.norm();
    for (int i = 0; i < n0; ++i) expect_same_frame(ds.body[i], dc.body[i], vscale, "chaser body " + std::to_string(i));
    for (size_t i = 0; i < payload_model.bodies.size(); ++i)
      expect_same_frame(ds.body[n0 + i], dp.body[i], vscale, "payload body " + std::to_string(i));
    // Points on both sides' beams (deformed) too.
    for (int i = 1; i < n0; ++i) {
      if (!chaser_model.bodies[i].flexible) continue;
      const FrameRef f{i, 0.7 * chaser_model.bodies[i].beam.length, Vec3(0.1, 0.2, -0.1), Mat3::Identity()};
      FrameState a, b;
      frame_kinematics(chaser_model, dc, f, chaser.q, r.v_chaser, a);
      frame_kinematics(s.model, ds, f, s.q, s.v, b);
      expect_same_frame(b, a, vscale, "chaser beam point");
    }
    for (size_t i = 1; i < payload_model.bodies.size(); ++i) {
      if (!payload_model.bodies[i].flexible) continue;
      const FrameRef f{static_cast<int>(i), 0.7 * payload_model.bodies[i].beam.length, Vec3(0.1, 0.2, -0.1), Mat3::Identity()};
      FrameState a, b;
      frame_kinematics(payload_model, dp, f, payload.q, r.v_payload, a);
      frame_kinematics(s.model, ds, FrameRef{n0 + f.body, f.station, f.offset, f.rotation}, s.q, s.v, b);
      expect_same_frame(b, a, vscale, "payload beam point");
    }

    // Issue test 1: the combined system carries the post-impact momentum.
    const Momentum before = test::total_momentum(chaser, chaser.v, payload, payload.v);
    const Momentum combined = test::momentum_of(s.model, s.q, s.v);
    EXPECT_LT(rel(combined.linear, before.linear), 1e-12);
    EXPECT_LT(rel(combined.angular, before.angular), 1e-12);
    const Energies e = energies(s.model, ds, s.q, s.v);
    EXPECT_NEAR(e.kinetic, r.kinetic_after, 1e-12 * r.kinetic_after);
  }
}

TEST(Capture, OrbitComesFromTheChaser) {
  std::mt19937 rng(32);
  Model chaser_model = test::random_tree(rng, JointType::Free, 0.02, 1.1e-3);
  Model payload_model = test::appendage_payload(rng);
  ImpactBody chaser = test::random_chaser(rng, chaser_model);
  ImpactBody payload = test::random_payload(rng, payload_model, chaser);
  const CapturedSystem s = capture(chaser, payload, solve_impact(chaser, payload));
  EXPECT_EQ(s.model.orbit.rate, 1.1e-3);
  EXPECT_TRUE(s.model.finalized);
  EXPECT_EQ(s.model.bodies.back().beam.damping_ratio, payload_model.bodies.back().beam.damping_ratio);
}

TEST(Capture, RejectsWhatItCannotWeld) {
  std::mt19937 rng(33);
  Model chaser_model = test::random_tree(rng);
  Model payload_model = test::appendage_payload(rng);
  ImpactBody chaser = test::random_chaser(rng, chaser_model);
  ImpactBody payload = test::random_payload(rng, payload_model, chaser);
  ImpactOptions point;
  point.contact = ContactModel::Point;
  // A point impact leaves the frames rotating relative to each other.
  EXPECT_THROW(capture(chaser, payload, solve_impact(chaser, payload, point)), std::domain_error);
  // The weld attaches the payload's root.
  ImpactBody on_appendage = payload;
  on_appendage.contact = FrameRef{1, 0.5, Vec3::Zero(), Mat3::Identity()};
  EXPECT_THROW(capture(chaser, on_appendage, solve_impact(chaser, on_appendage)), std::invalid_argument);
  // Post-impact velocities of the wrong size.
  ImpactResult r = solve_impact(chaser, payload);
  r.v_payload.resize(3);
  EXPECT_THROW(capture(chaser, payload, r), std::invalid_argument);
}
