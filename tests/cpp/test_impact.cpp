// Plastic and partially elastic impact between two multibody systems: conservation
// laws, constraint satisfaction, the paper's closed forms, limits and textbook cases.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "impact_fixtures.hpp"
#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/impact/impact.hpp"
#include "postcapture/algorithm/kinematics.hpp"

using namespace postcapture;

namespace {

double rel(const Vec3& a, const Vec3& b) { return (a - b).norm() / b.norm(); }

Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

// Velocity of the contact frame origin and angular velocity of one side.
Vec6 contact_twist(const ImpactBody& side, const VecX& v) {
  ImpactBody s = side;
  s.v = v;
  const FrameState f = contact_frame_state(s);
  Vec6 t;
  t << f.velocity, f.omega;
  return t;
}

struct Case {
  Model chaser_model, payload_model;
  ImpactBody chaser, payload;
  Case() = default;
  Case(const Case&) = delete;
};

// A random 3D chaser tree meeting a payload at coincident contact frames: kind 0 a
// rigid satellite, 1 a satellite with a flexible appendage, 2 another random tree.
void make_case(std::mt19937& rng, int kind, Case& c) {
  c.chaser_model = test::random_tree(rng);
  c.payload_model = kind == 0 ? test::rigid_payload(rng) : kind == 1 ? test::appendage_payload(rng) : test::random_tree(rng);
  c.chaser = test::random_chaser(rng, c.chaser_model);
  c.payload = test::random_payload(rng, c.payload_model, c.chaser);
}

// Closing normal: along the pre-impact relative contact velocity, tilted.
Vec3 closing_normal(const Case& c, std::mt19937& rng) {
  const Vec3 u = contact_twist(c.chaser, c.chaser.v).head<3>() - contact_twist(c.payload, c.payload.v).head<3>();
  return (u.normalized() + test::random_vec(rng, 0.3)).normalized();
}

ImpactOptions options_for(int model, const Vec3& normal) {
  ImpactOptions o;
  if (model == 1) o.contact = ContactModel::Point;
  if (model == 2) { o.restitution = 0.6; o.normal = normal; }
  if (model == 3) { o.flexible_chaser = false; o.flexible_payload = false; }
  return o;
}

}  // namespace

// Issue test 1 (impact part; the combined system is in test_capture.cpp).
TEST(Impact, MomentumConservedForEveryContactModel) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 6; ++trial) {
    Case c;
    make_case(rng, trial % 3, c);
    // Non-coincident contact frames too: the chaser is hit at the payload's contact point.
    if (trial >= 3) c.payload.q.head<3>() += test::random_vec(rng, 0.5);
    const Vec3 n = closing_normal(c, rng);
    const Momentum before = test::total_momentum(c.chaser, c.chaser.v, c.payload, c.payload.v);
    for (int model = 0; model < 4; ++model) {
      const ImpactResult r = solve_impact(c.chaser, c.payload, options_for(model, n));
      EXPECT_GT((r.v_chaser - c.chaser.v).norm(), 1e-6);  // a real impulse was applied
      const Momentum after = test::total_momentum(c.chaser, r.v_chaser, c.payload, r.v_payload);
      EXPECT_LT(rel(after.linear, before.linear), 1e-12) << "trial " << trial << " model " << model;
      EXPECT_LT(rel(after.angular, before.angular), 1e-12) << "trial " << trial << " model " << model;
    }
  }
}

// Issue test 2. The rigid-impact option holds the elastic rates by an implicit
// impulse that could do work if they were nonzero; from elastic rest it cannot.
TEST(Impact, KineticEnergyNeverIncreases) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 6; ++trial) {
    Case c;
    make_case(rng, trial % 3, c);
    for (ImpactBody* s : {&c.chaser, &c.payload})
      for (const Body& b : s->model->bodies)
        if (b.flexible) s->v.segment(b.idx_modes_v, b.n_modes).setZero();
    const Vec3 n = closing_normal(c, rng);
    for (int model = 0; model < 4; ++model) {
      const ImpactResult r = solve_impact(c.chaser, c.payload, options_for(model, n));
      EXPECT_LT(r.kinetic_after, r.kinetic_before * (1.0 - 1e-6)) << "trial " << trial << " model " << model;
      // The reported energies are 1/2 v^T M v of both systems.
      Data dc(*c.chaser.model), dp(*c.payload.model);
      const double ke = 0.5 * r.v_chaser.dot(mass_matrix(*c.chaser.model, dc, c.chaser.q) * r.v_chaser) +
                        0.5 * r.v_payload.dot(mass_matrix(*c.payload.model, dp, c.payload.q) * r.v_payload);
      EXPECT_NEAR(r.kinetic_after, ke, 1e-12 * ke);
    }
    // Perfectly elastic frictionless point contact: energy conserved, normal velocity reversed.
    ImpactOptions o;
    o.restitution = 1.0;
    o.normal = n;
    const ImpactResult r = solve_impact(c.chaser, c.payload, o);
    EXPECT_NEAR(r.kinetic_after, r.kinetic_before, 1e-12 * r.kinetic_before);
    const double un_before = n.dot(contact_twist(c.chaser, c.chaser.v).head<3>() - contact_twist(c.payload, c.payload.v).head<3>());
    const double un_after = n.dot(contact_twist(c.chaser, r.v_chaser).head<3>() - contact_twist(c.payload, r.v_payload).head<3>());
    EXPECT_GT(un_before, 0.0);
    EXPECT_NEAR(un_after, -un_before, 1e-12 * std::abs(un_before));
    // Frictionless: the impulse is along the normal, with no moment.
    EXPECT_LT(r.impulse_force.cross(n).norm(), 1e-12 * r.impulse_force.norm());
    EXPECT_LT(r.impulse_force.dot(n), 0.0);  // pushes the chaser back
    EXPECT_EQ(r.impulse_moment.norm(), 0.0);
  }
}

TEST(Impact, SeparatingRestitutionContactGetsNoImpulse) {
  std::mt19937 rng(13);
  Case c;
  make_case(rng, 0, c);
  ImpactOptions o;
  o.restitution = 0.5;
  o.normal = -closing_normal(c, rng);
  const ImpactResult r = solve_impact(c.chaser, c.payload, o);
  EXPECT_EQ(r.v_chaser, c.chaser.v);
  EXPECT_EQ(r.v_payload, c.payload.v);
}

// Issue test 3.
TEST(Impact, ContactPointsMoveTogetherAfterPlasticImpact) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 6; ++trial) {
    Case c;
    make_case(rng, trial % 3, c);
    for (ContactModel cm : {ContactModel::Weld, ContactModel::Point}) {
      for (bool flexible : {true, false}) {
        ImpactOptions o;
        o.contact = cm;
        o.flexible_chaser = o.flexible_payload = flexible;
        const ImpactResult r = solve_impact(c.chaser, c.payload, o);
        const Vec6 a = contact_twist(c.chaser, r.v_chaser), b = contact_twist(c.payload, r.v_payload);
        const double scale = contact_twist(c.payload, c.payload.v).norm();
        EXPECT_LT((a.head<3>() - b.head<3>()).norm(), 1e-12 * scale);
        if (cm == ContactModel::Weld) {
          EXPECT_LT((a.tail<3>() - b.tail<3>()).norm(), 1e-12 * scale);
          EXPECT_EQ(r.constraint_rows, 6);
        } else {
          EXPECT_GT((a.tail<3>() - b.tail<3>()).norm(), 1e-6);  // the point contact leaves them free
          EXPECT_EQ(r.impulse_moment.norm(), 0.0);
          EXPECT_EQ(r.constraint_rows, 3);
        }
        EXPECT_EQ(r.jacobian_rank, r.constraint_rows);
        EXPECT_TRUE(std::isfinite(r.condition_number));
        if (!flexible)  // rigid impact: elastic rates pass through unchanged
          for (const Body& bd : c.chaser_model.bodies)
            if (bd.flexible)
              EXPECT_EQ(r.v_chaser.segment(bd.idx_modes_v, bd.n_modes), c.chaser.v.segment(bd.idx_modes_v, bd.n_modes));
      }
    }
  }
}

// Issue test 4.
TEST(Impact, SoftImpactChangesNothing) {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 6; ++trial) {
    Case c;
    make_case(rng, trial % 3, c);
    // Give the payload root the rigid motion of the chaser's contact frame.
    const FrameState f = contact_frame_state(c.chaser);
    const Mat3 r_root = Eigen::Quaterniond(c.payload.q[6], c.payload.q[3], c.payload.q[4], c.payload.q[5]).toRotationMatrix();
    c.payload.v.head<3>() = f.velocity + f.omega.cross(c.payload.q.head<3>() - f.position);
    c.payload.v.segment<3>(3) = r_root.transpose() * f.omega;
    for (ContactModel cm : {ContactModel::Weld, ContactModel::Point}) {
      ImpactOptions o;
      o.contact = cm;
      const ImpactResult r = solve_impact(c.chaser, c.payload, o);
      EXPECT_LT((r.v_chaser - c.chaser.v).norm(), 1e-12 * c.chaser.v.norm());
      EXPECT_LT((r.v_payload - c.payload.v).norm(), 1e-12 * c.payload.v.norm());
      EXPECT_NEAR(r.kinetic_after, r.kinetic_before, 1e-12 * r.kinetic_before);
    }
  }
}

// Issue test 5: the paper's closed forms against the KKT solve.
TEST(Impact, WeldKktMatchesPaperEq16ForRigidPayload) {
  std::mt19937 rng(16);
  for (int trial = 0; trial < 5; ++trial) {
    Case c;
    make_case(rng, 0, c);
    if (trial >= 3) c.payload.q.head<3>() += test::random_vec(rng, 0.5);  // frames apart
    const ImpactResult kkt = solve_impact(c.chaser, c.payload);
    const ImpactResult eq16 = solve_impact_paper_eq16(c.chaser, c.payload);
    EXPECT_LT((kkt.v_chaser - eq16.v_chaser).norm(), 1e-10 * kkt.v_chaser.norm());
    EXPECT_LT((kkt.v_payload - eq16.v_payload).norm(), 1e-10 * kkt.v_payload.norm());
    EXPECT_LT((kkt.impulse_force - eq16.impulse_force).norm(), 1e-10 * kkt.impulse_force.norm());
    EXPECT_LT((kkt.impulse_moment - eq16.impulse_moment).norm(), 1e-10 * kkt.impulse_moment.norm());
  }
}

TEST(Impact, PointKktMatchesPaperEq21ForRigidPayload) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    Case c;
    make_case(rng, 0, c);
    if (trial >= 3) c.payload.q.head<3>() += test::random_vec(rng, 0.5);
    ImpactOptions o;
    o.contact = ContactModel::Point;
    const ImpactResult kkt = solve_impact(c.chaser, c.payload, o);
    const ImpactResult eq21 = solve_impact_paper_eq21(c.chaser, c.payload);
    EXPECT_LT((kkt.v_chaser - eq21.v_chaser).norm(), 1e-10 * kkt.v_chaser.norm());
    EXPECT_LT((kkt.v_payload - eq21.v_payload).norm(), 1e-10 * kkt.v_payload.norm());
    EXPECT_LT((kkt.impulse_force - eq21.impulse_force).norm(), 1e-10 * kkt.impulse_force.norm());
  }
}

TEST(Impact, KktHandlesFlexiblePayloadWhereEq14CannotBeUsed) {
  std::mt19937 rng(18);
  Case c;
  make_case(rng, 1, c);
  ASSERT_GT(c.payload_model.nv, 6);
  Data d(c.payload_model);
  const Mat6X jp = frame_jacobian(c.payload_model, d, c.payload.q, c.payload.contact);
  const MatX q = jp.transpose() * jp;  // Eq. 15
  Eigen::FullPivLU<MatX> lu(q);
  EXPECT_LT(lu.rank(), c.payload_model.nv);  // Q is singular: rank <= 6
  EXPECT_THROW(solve_impact_paper_eq16(c.chaser, c.payload), std::domain_error);
  EXPECT_THROW(solve_impact_paper_eq21(c.chaser, c.payload), std::invalid_argument);
  const ImpactResult r = solve_impact(c.chaser, c.payload);
  const Vec6 a = contact_twist(c.chaser, r.v_chaser), b = contact_twist(c.payload, r.v_payload);
  EXPECT_LT((a - b).norm(), 1e-12 * contact_twist(c.payload, c.payload.v).norm());
  // The appendage takes part: its rates change.
  const Body& app = c.payload_model.bodies[1];
  EXPECT_GT((r.v_payload.segment(app.idx_modes_v, app.n_modes) - c.payload.v.segment(app.idx_modes_v, app.n_modes)).norm(), 1e-6);
}

// Issue test 6: limits.
TEST(Impact, VanishingPayloadMassLeavesChaserUnchanged) {
  std::mt19937 rng(19);
  Model chaser_model = test::random_tree(rng);
  Model payload_model = test::rigid_payload(rng, 1e-9);
  ImpactBody chaser = test::random_chaser(rng, chaser_model);
  ImpactBody payload = test::random_payload(rng, payload_model, chaser);
  for (ContactModel cm : {ContactModel::Weld, ContactModel::Point}) {
    ImpactOptions o;
    o.contact = cm;
    const ImpactResult r = solve_impact(chaser, payload, o);
    EXPECT_LT((r.v_chaser - chaser.v).norm(), 1e-9 * chaser.v.norm());
    // ... while the payload takes the chaser's contact velocity.
    EXPECT_LT((contact_twist(payload, r.v_payload).head<3>() - contact_twist(chaser, chaser.v).head<3>()).norm(),
              1e-8 * chaser.v.norm());
  }
}

TEST(Impact, HugeChaserStopsTheGrapplePoint) {
  std::mt19937 rng(20);
  Model chaser_model;
  add_root(chaser_model, "station", JointType::Free, RigidProperties{1e14, test::random_vec(rng, 1.0), test::random_inertia(rng, 1e16)});
  finalize(chaser_model);
  ImpactBody chaser;
  chaser.model = &chaser_model;
  chaser.q = neutral_configuration(chaser_model);
  chaser.v = VecX::Zero(6);
  chaser.contact = FrameRef{0, 0.0, Vec3(3.0, -1.0, 2.0), test::random_rotation(rng)};
  Model payload_model = test::appendage_payload(rng);
  ImpactBody payload = test::random_payload(rng, payload_model, chaser);
  const double before = contact_twist(payload, payload.v).norm();
  for (ContactModel cm : {ContactModel::Weld, ContactModel::Point}) {
    ImpactOptions o;
    o.contact = cm;
    const ImpactResult r = solve_impact(chaser, payload, o);
    const Vec6 after = contact_twist(payload, r.v_payload);
    EXPECT_LT(after.head<3>().norm(), 1e-9 * before);
    if (cm == ContactModel::Weld) EXPECT_LT(after.tail<3>().norm(), 1e-9 * before);
  }
}

namespace {

struct FreeRigid {
  Model model;
  ImpactBody side;
  // Centre-of-mass velocity, angular velocity and centroidal inertia in orbital axes.
  Vec3 com, v_com, omega;
  Mat3 inertia;
  double mass;
};

void make_free_rigid(std::mt19937& rng, double mass, FreeRigid& b) {
  b.model = test::rigid_payload(rng, mass);
  b.side.model = &b.model;
  b.side.q = neutral_configuration(b.model);
  test::set_base_pose(b.side.q, test::random_vec(rng, 2.0), test::random_rotation(rng));
  b.side.v = VecX(6);
  b.side.v << test::random_vec(rng, 0.5), test::random_vec(rng, 0.2);
  const Mat3 r = Eigen::Quaterniond(b.side.q[6], b.side.q[3], b.side.q[4], b.side.q[5]).toRotationMatrix();
  const RigidProperties& p = b.model.bodies[0].rigid;
  b.mass = p.mass;
  b.com = b.side.q.head<3>() + r * p.com;
  b.omega = r * b.side.v.segment<3>(3);
  b.v_com = b.side.v.head<3>() + b.omega.cross(r * p.com);
  b.inertia = r * p.inertia * r.transpose();
}

// Centre-of-mass velocity and angular velocity of a free rigid body from its v.
std::pair<Vec3, Vec3> com_motion(const FreeRigid& b, const VecX& v) {
  const Mat3 r = Eigen::Quaterniond(b.side.q[6], b.side.q[3], b.side.q[4], b.side.q[5]).toRotationMatrix();
  const Vec3 omega = r * v.segment<3>(3);
  return {v.head<3>() + omega.cross(b.com - b.side.q.head<3>()), omega};
}

}  // namespace

TEST(Impact, TwoFreeRigidBodiesTextbookPlasticCollision) {
  std::mt19937 rng(21);
  FreeRigid a, b;
  make_free_rigid(rng, 300.0, a);
  make_free_rigid(rng, 120.0, b);
  // Contact point between them; each contact frame placed there.
  const Vec3 point = 0.5 * (a.com + b.com) + test::random_vec(rng, 0.3);
  for (FreeRigid* s : {&a, &b}) {
    const Mat3 r = Eigen::Quaterniond(s->side.q[6], s->side.q[3], s->side.q[4], s->side.q[5]).toRotationMatrix();
    s->side.contact = FrameRef{0, 0.0, r.transpose() * (point - s->side.q.head<3>()), Mat3::Identity()};
  }
  const Vec3 ra = point - a.com, rb = point - b.com;

  // Point contact: impulse P on a (and -P on b) from the collision matrix
  // K = (1/ma + 1/mb) I - [ra] Ia^-1 [ra] - [rb] Ib^-1 [rb], P = -K^-1 (u_a - u_b).
  {
    const Mat3 k = (1.0 / a.mass + 1.0 / b.mass) * Mat3::Identity() - skew(ra) * a.inertia.inverse() * skew(ra) -
                   skew(rb) * b.inertia.inverse() * skew(rb);
    const Vec3 u = (a.v_com + a.omega.cross(ra)) - (b.v_com + b.omega.cross(rb));
    const Vec3 p = -k.inverse() * u;
    ImpactOptions o;
    o.contact = ContactModel::Point;
    const ImpactResult r = solve_impact(a.side, b.side, o);
    EXPECT_LT((r.impulse_force - p).norm(), 1e-10 * p.norm());
    const auto [va, wa] = com_motion(a, r.v_chaser);
    const auto [vb, wb] = com_motion(b, r.v_payload);
    EXPECT_LT((va - (a.v_com + p / a.mass)).norm(), 1e-10 * va.norm());
    EXPECT_LT((wa - (a.omega + a.inertia.inverse() * ra.cross(p))).norm(), 1e-10 * wa.norm());
    EXPECT_LT((vb - (b.v_com - p / b.mass)).norm(), 1e-10 * vb.norm());
    EXPECT_LT((wb - (b.omega - b.inertia.inverse() * rb.cross(p))).norm(), 1e-10 * wb.norm());
  }
  // Weld: afterwards one rigid body with the total momentum, moving with the
  // combined centre of mass and I_total^-1 H_com.
  {
    const double m = a.mass + b.mass;
    const Vec3 c = (a.mass * a.com + b.mass * b.com) / m;
    const Vec3 v = (a.mass * a.v_com + b.mass * b.v_com) / m;
    auto parallel = [](double mass, const Vec3& d) { return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
    const Mat3 i_total = a.inertia + parallel(a.mass, a.com - c) + b.inertia + parallel(b.mass, b.com - c);
    const Vec3 h = a.inertia * a.omega + a.mass * (a.com - c).cross(a.v_com) + b.inertia * b.omega +
                   b.mass * (b.com - c).cross(b.v_com);
    const Vec3 w = i_total.inverse() * h;
    const ImpactResult r = solve_impact(a.side, b.side);
    const auto [va, wa] = com_motion(a, r.v_chaser);
    const auto [vb, wb] = com_motion(b, r.v_payload);
    EXPECT_LT((wa - w).norm(), 1e-10 * w.norm());
    EXPECT_LT((wb - w).norm(), 1e-10 * w.norm());
    EXPECT_LT((va - (v + w.cross(a.com - c))).norm(), 1e-10 * va.norm());
    EXPECT_LT((vb - (v + w.cross(b.com - c))).norm(), 1e-10 * vb.norm());
    // Energy lost = energy of the motion relative to the final rigid motion.
    const double lost = 0.5 * a.mass * (a.v_com - (v + w.cross(a.com - c))).squaredNorm() +
                        0.5 * (a.omega - w).dot(a.inertia * (a.omega - w)) +
                        0.5 * b.mass * (b.v_com - (v + w.cross(b.com - c))).squaredNorm() +
                        0.5 * (b.omega - w).dot(b.inertia * (b.omega - w));
    EXPECT_NEAR(r.kinetic_before - r.kinetic_after, lost, 1e-10 * r.kinetic_before);
  }
}

namespace {

// The paper's scenario 1 (Table 1), planar in the orbital x-z plane (revolute axes
// along y, in-plane bending = modes_z). Body 1 spacecraft, bodies 2-3 the SRMS
// booms, a small rigid end-effector link (not in Table 1: 10 kg, 1 m, assumed).
Model scenario1_chaser(bool flexible) {
  Model m;
  add_root(m, "spacecraft", JointType::Free, RigidProperties{10000.0, Vec3::Zero(), 40000.0 * Mat3::Identity()});
  BeamProperties boom;
  boom.length = 8.13;
  boom.mass = 20.0;
  boom.ei_z = 881.0;
  boom.modes_z = 1;
  boom.damping_ratio = 0.02;
  auto link = [&](const std::string& name, const FrameRef& mount) {
    if (flexible) return add_beam(m, name, mount, JointType::Revolute, Vec3::UnitY(), boom);
    const double l = boom.length;  // the same uniform rod, rigid
    Mat3 inertia = Mat3::Zero();
    inertia(1, 1) = inertia(2, 2) = boom.mass * l * l / 12.0;
    inertia(0, 0) = 1e-6;
    return add_rigid_body(m, name, mount, JointType::Revolute, Vec3::UnitY(),
                          RigidProperties{boom.mass, Vec3(l / 2, 0, 0), inertia});
  };
  const int l1 = link("link1", FrameRef{0, 0.0, Vec3(1.0, 0.0, 1.5), Mat3::Identity()});
  const int l2 = link("link2", FrameRef{l1, 8.13, Vec3(8.13 * !flexible, 0, 0), Mat3::Identity()});
  add_rigid_body(m, "end_effector", FrameRef{l2, 8.13, Vec3(8.13 * !flexible, 0, 0), Mat3::Identity()},
                 JointType::Revolute, Vec3::UnitY(),
                 RigidProperties{10.0, Vec3(0.5, 0, 0), Vec3(0.01, 10.0 / 12.0, 10.0 / 12.0).asDiagonal()});
  finalize(m);
  return m;
}

// Hard impact: the payload (1000 kg, J 500, grapple 1 m from its centre of mass)
// spins at 0.5 rpm; the end effector moves at 0.1 m/s at 112.7 deg to the grapple
// point's tangential velocity, driven by the joint rates alone (min-norm).
void scenario1_hard(const Model& chaser_model, const Model& payload_model, ImpactBody& chaser, ImpactBody& payload) {
  chaser.model = &chaser_model;
  chaser.q = neutral_configuration(chaser_model);
  chaser.q.segment<3>(7) << 0.6, -1.9, 1.0;
  chaser.v = VecX::Zero(chaser_model.nv);
  chaser.contact = FrameRef{3, 0.0, Vec3(1.0, 0, 0), Mat3::Identity()};
  payload.model = &payload_model;
  payload.q = neutral_configuration(payload_model);
  payload.v = VecX::Zero(6);
  payload.contact = FrameRef{0, 0.0, Vec3(-1.0, 0, 0), Mat3::Identity()};
  test::place_payload(chaser, payload);
  const double spin = 0.5 * 2.0 * M_PI / 60.0;
  payload.v[4] = spin;  // body y = orbital y (planar placement)
  const Vec3 tangential = contact_twist(payload, payload.v).head<3>();
  EXPECT_NEAR(tangential.norm(), 0.0524, 1e-4);
  const double angle = 112.7 * M_PI / 180.0;
  const Vec3 t = tangential.normalized();
  const Vec3 v_ee = 0.1 * (std::cos(angle) * t + std::sin(angle) * Vec3::UnitY().cross(t));
  Data d(chaser_model);
  const Mat6X j = frame_jacobian(chaser_model, d, chaser.q, chaser.contact);
  const MatX jj = j.block(0, 6, 3, 3);
  chaser.v.segment<3>(6) = jj.completeOrthogonalDecomposition().solve(v_ee);
  EXPECT_LT((contact_twist(chaser, chaser.v).head<3>() - v_ee).norm(), 1e-12);
}

}  // namespace

// Issue test 7.
TEST(Impact, RigidAndFlexibleImpactDifferForFlexibleArmOnly) {
  Model payload_model;
  add_root(payload_model, "satellite", JointType::Free, RigidProperties{1000.0, Vec3::Zero(), 500.0 * Mat3::Identity()});
  finalize(payload_model);
  for (bool flexible_arm : {true, false}) {
    const Model chaser_model = scenario1_chaser(flexible_arm);
    ImpactBody chaser, payload;
    scenario1_hard(chaser_model, payload_model, chaser, payload);
    ImpactOptions rigid;
    rigid.flexible_chaser = false;
    const ImpactResult f = solve_impact(chaser, payload), r = solve_impact(chaser, payload, rigid);
    const double diff = (f.v_chaser - r.v_chaser).norm() + (f.v_payload - r.v_payload).norm();
    if (flexible_arm) {
      EXPECT_GT(diff, 1e-2 * f.v_chaser.norm());
      const Body& link1 = chaser_model.bodies[1];
      EXPECT_GT(std::abs(f.v_chaser[link1.idx_modes_v]), 1e-3);  // the impact excites the boom
      EXPECT_EQ(r.v_chaser[link1.idx_modes_v], 0.0);
    } else {
      EXPECT_LT(diff, 1e-14 * f.v_chaser.norm());
    }
  }
}

TEST(Impact, SingularContactJacobianIsReported) {
  // A fixed-base two-link planar arm stretched out along x (its tip can move along z
  // only) pressing on a fixed-base pendulum whose tip also moves along z only: the
  // x and y components of a point-contact impulse are undetermined.
  Model arm;
  add_root(arm, "ground", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  const RigidProperties rod{5.0, Vec3(0.5, 0, 0), Vec3(0.01, 0.4, 0.4).asDiagonal()};
  add_rigid_body(arm, "a1", FrameRef{0, 0.0, Vec3::Zero(), Mat3::Identity()}, JointType::Revolute, Vec3::UnitY(), rod);
  add_rigid_body(arm, "a2", FrameRef{1, 0.0, Vec3(1, 0, 0), Mat3::Identity()}, JointType::Revolute, Vec3::UnitY(), rod);
  finalize(arm);
  Model pendulum;
  add_root(pendulum, "post", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  add_rigid_body(pendulum, "bob", FrameRef{0, 0.0, Vec3(3, 0, 0), Mat3::Identity()}, JointType::Revolute, Vec3::UnitY(), rod);
  finalize(pendulum);
  ImpactBody c{&arm, VecX::Zero(2), VecX::Ones(2), FrameRef{2, 0.0, Vec3(1, 0, 0), Mat3::Identity()}};
  ImpactBody p{&pendulum, VecX::Zero(1), VecX::Zero(1), FrameRef{1, 0.0, Vec3(-1, 0, 0), Mat3::Identity()}};
  ImpactOptions o;
  o.contact = ContactModel::Point;
  try {
    solve_impact(c, p, o);
    FAIL() << "expected std::domain_error";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 < 3"), std::string::npos) << e.what();
  }
  // A frictionless normal along z alone is one well-posed row.
  o.restitution = 0.0;
  o.normal = Vec3::UnitZ();
  const ImpactResult r = solve_impact(c, p, o);
  EXPECT_EQ(r.jacobian_rank, 1);
}

TEST(Impact, BadInputIsRejected) {
  std::mt19937 rng(22);
  Case c;
  make_case(rng, 0, c);
  ImpactOptions o;
  o.restitution = 1.5;
  EXPECT_THROW(solve_impact(c.chaser, c.payload, o), std::invalid_argument);
  o.restitution = 0.5;
  o.normal = Vec3::Zero();
  EXPECT_THROW(solve_impact(c.chaser, c.payload, o), std::invalid_argument);
  ImpactBody bad = c.payload;
  bad.v = VecX::Zero(5);
  EXPECT_THROW(solve_impact(c.chaser, bad), std::invalid_argument);
  bad = c.payload;
  bad.contact.body = 3;
  EXPECT_THROW(solve_impact(c.chaser, bad), std::invalid_argument);
  bad.model = nullptr;
  EXPECT_THROW(solve_impact(c.chaser, bad), std::invalid_argument);
}
