// Root section loads by force summation against what they must equal: the joint
// torque about a joint's axis (zero at a free joint), the applied wrench on the
// whole system at its base, and the centrifugal tension of a spinning beam.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/section_loads.hpp"
#include "test_support.hpp"

using namespace postcapture;

namespace {

// The largest section moment, the scale of a round-off tolerance.
double moment_scale(const std::vector<SectionLoad>& loads) {
  double s = 1.0;
  for (const SectionLoad& l : loads) s = std::max(s, l.moment.norm());
  return s;
}

}  // namespace

// About each revolute joint's axis the section moment is the torque applied
// there, to round-off; on a free base the whole system's section load is the
// wrench applied to the base (its torque in body axes). Random trees, states and
// torques, in free space and in orbit, with damping and both beam models.
TEST(SectionLoads, JointAxisMomentIsTheJointTorque) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (double orbit : {0.0, 0.0011})
    for (bool stiffening : {false, true})
      for (int trial = 0; trial < 3; ++trial) {
        const Model m = test::random_tree(rng, JointType::Free, 0.02, orbit, true, stiffening);
        Data d(m);
        VecX q, v;
        test::random_state(m, rng, q, v);
        VecX f = VecX::Zero(m.nv);
        for (int k = 3; k < 6; ++k) f[k] = u(rng);  // a torque on the base
        for (const Body& b : m.bodies)
          if (b.joint == JointType::Revolute) f[b.idx_v] = u(rng);
        const VecX v_dot = forward_dynamics(m, d, q, v, f);
        const std::vector<SectionLoad> loads = root_section_loads(m, d, q, v, v_dot);
        const double tol = 1e-10 * moment_scale(loads);
        for (size_t i = 0; i < m.bodies.size(); ++i) {
          const Body& b = m.bodies[i];
          if (b.joint == JointType::Revolute)
            EXPECT_NEAR(loads[i].moment.dot(b.axis), f[b.idx_v], tol) << b.name << " orbit " << orbit;
          if (b.joint == JointType::Fixed) {
            if (m.welded[i]) EXPECT_TRUE(std::isnan(loads[i].force.x())) << b.name;
            else EXPECT_TRUE(loads[i].moment.allFinite()) << b.name;
          }
        }
        EXPECT_LT((loads[0].moment - f.segment<3>(3)).norm(), tol) << loads[0].moment.transpose();
        // The check can fail: without the accelerations' inertial forces it does.
        const std::vector<SectionLoad> at_rest = root_section_loads(m, d, q, v, VecX::Zero(m.nv));
        EXPECT_GT(std::abs(at_rest[1].moment.dot(m.bodies[1].axis) - f[m.bodies[1].idx_v]), 1e3 * tol);
        EXPECT_LT(loads[0].force.norm(), 1e-10 * std::max(1.0, loads[1].force.norm()));
      }
}

// A uniform beam (and a tip mass) spun about a joint axis normal to it at a steady
// rate: the parent pulls it inward by the centrifugal force m W^2 L / 2 + m_tip W^2 L,
// and nothing else.
TEST(SectionLoads, SpinningBeamCarriesItsCentrifugalTension) {
  for (bool stiffening : {false, true}) {
    Model m;
    add_root(m, "hub", JointType::Fixed, RigidProperties{100.0, Vec3::Zero(), Mat3::Identity() * 10.0});
    BeamProperties b;
    b.length = 3.0;
    b.mass = 6.0;
    b.ei_y = b.ei_z = 500.0;
    b.modes_y = 3;
    b.modes_z = 2;
    b.tip_mass = 1.5;
    b.geometric_stiffening = stiffening;
    const int beam = add_beam(m, "blade", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(), b);
    finalize(m);
    Data d(m);
    const double rate = 2.0;
    const VecX q = neutral_configuration(m);
    VecX v = VecX::Zero(m.nv);
    v[m.bodies[beam].idx_v] = rate;
    const VecX v_dot = forward_dynamics(m, d, q, v, VecX());
    const SectionLoad root = root_section_loads(m, d, q, v, v_dot)[beam];
    const double tension = rate * rate * (b.mass * b.length / 2.0 + b.tip_mass * b.length);
    EXPECT_NEAR(root.force.x(), -tension, 1e-9 * tension) << stiffening;
    EXPECT_LT(root.force.tail<2>().norm() + root.moment.norm(), 1e-9 * tension) << root.moment.transpose();
  }
}
