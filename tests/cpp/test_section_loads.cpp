// Root section loads by force summation against what they must equal: the joint
// torque about a joint's axis (zero at a free joint), the applied wrench on the
// whole system at its base, and the centrifugal tension of a spinning beam.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

#include <Eigen/Geometry>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/section_loads.hpp"
#include "postcapture/study/beam_loads.hpp"
#include "test_support.hpp"

using namespace postcapture;

namespace {

// The largest section moment, the scale of a round-off tolerance.
double moment_scale(const std::vector<SectionLoad>& loads) {
  double s = 1.0;
  for (const SectionLoad& l : loads) s = std::max(s, l.moment.norm());
  return s;
}

// Random generalized forces: base entries from `first_base` to 5 (6: none) and
// every revolute joint's torque, uniform in +-50.
VecX random_forces(const Model& m, std::mt19937& rng, int first_base) {
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  VecX f = VecX::Zero(m.nv);
  for (int k = first_base; k < 6; ++k) f[k] = u(rng);
  for (const Body& b : m.bodies)
    if (b.joint == JointType::Revolute) f[b.idx_v] = u(rng);
  return f;
}

}  // namespace

// About each revolute joint's axis the section moment is the torque applied
// there, to round-off; on a free base the whole system's section load is the
// wrench applied to the base (its torque in body axes). Random trees, states and
// torques, in free space and in orbit, with damping and both beam models.
TEST(SectionLoads, JointAxisMomentIsTheJointTorque) {
  std::mt19937 rng(11);
  for (double orbit : {0.0, 0.0011})
    for (bool stiffening : {false, true})
      for (int trial = 0; trial < 3; ++trial) {
        const Model m = test::random_tree(rng, JointType::Free, 0.02, orbit, true, stiffening);
        Data d(m);
        VecX q, v;
        test::random_state(m, rng, q, v);
        const VecX f = random_forces(m, rng, 3);  // joint torques and a torque on the base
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

// The articulated-body route (I^A u_dot + p^A after the recursion) gives the
// loads the summation over the bodies gives, to round-off: random trees with
// welded bodies, in free space and in orbit, both beam models, under torques.
TEST(SectionLoads, ArticulatedRootLoadsAreTheSummedOnes) {
  std::mt19937 rng(23);
  int welded = 0;
  for (double orbit : {0.0, 0.0011})
    for (bool stiffening : {false, true})
      for (int trial = 0; trial < 4; ++trial) {
        const Model m = test::random_tree(rng, JointType::Free, 0.02, orbit, true, stiffening);
        Data d(m);
        VecX q, v;
        test::random_state(m, rng, q, v);
        const VecX f = random_forces(m, rng, 0);
        const VecX v_dot = articulated_forward_dynamics(m, d, q, v, f);
        const std::vector<SectionLoad> articulated = root_section_loads(m, d);
        const std::vector<SectionLoad> summed = root_section_loads(m, d, q, v, v_dot);
        const double tol = 1e-10 * moment_scale(summed);
        for (size_t i = 0; i < m.bodies.size(); ++i) {
          if (m.welded[i]) {
            ++welded;
            EXPECT_TRUE(std::isnan(articulated[i].moment.x())) << m.bodies[i].name;
            continue;
          }
          EXPECT_LT((articulated[i].moment - summed[i].moment).norm(), tol) << m.bodies[i].name;
          EXPECT_LT((articulated[i].force - summed[i].force).norm(), tol) << m.bodies[i].name;
        }
        // The check can fail: summed at other accelerations, the loads differ.
        const std::vector<SectionLoad> at_rest = root_section_loads(m, d, q, v, VecX::Zero(m.nv));
        EXPECT_GT((articulated[1].moment - at_rest[1].moment).norm(), 1e3 * tol);
      }
  EXPECT_GT(welded, 0);
}

// What a study reads (BeamLoadRecovery: the recursion's root loads, then the
// stretches) is what the free functions give at the same state and torques:
// each station's bending moments, the root's resultants and the span's peak.
TEST(SectionLoads, RecoveryForAStudyIsTheFreeFunctions) {
  std::mt19937 rng(29);
  for (double orbit : {0.0, 0.0011})
    for (int trial = 0; trial < 3; ++trial) {
      const Model m = test::random_tree(rng, JointType::Free, 0.02, orbit, true, true);
      std::vector<int> beams;
      for (size_t i = 0; i < m.bodies.size(); ++i)
        if (m.bodies[i].flexible) beams.push_back(static_cast<int>(i));
      ASSERT_FALSE(beams.empty());
      Data d(m), e(m);
      VecX q, v;
      test::random_state(m, rng, q, v);
      const VecX f = random_forces(m, rng, 6);
      BeamLoadRecovery recovery(m, beams);
      const std::vector<BeamLoads>& loads = recovery.at(d, q, v, f);
      const VecX v_dot = forward_dynamics(m, e, q, v, f);
      for (size_t j = 0; j < beams.size(); ++j) {
        const Body& b = m.bodies[beams[j]];
        const std::vector<SectionLoad> expected = beam_section_loads(
            m, e, q, v, v_dot, section_stations(m, beams[j], even_stations(b.beam.length, b.beam.load_stations)));
        ASSERT_EQ(loads[j].bending.size(), expected.size());
        const double tol = 1e-10 * moment_scale(expected);
        double peak = 0.0;
        for (size_t k = 0; k < expected.size(); ++k) {
          EXPECT_LT((loads[j].bending[k] - expected[k].moment.tail<2>()).norm(), tol) << b.name << " station " << k;
          peak = std::max(peak, expected[k].moment.tail<2>().norm());
        }
        EXPECT_NEAR(loads[j].span_moment, peak, tol) << b.name;
        const std::array<double, 6> root = section_resultants(expected[0]);
        for (int k = 0; k < 6; ++k) EXPECT_NEAR(loads[j].root[k], root[k], tol) << b.name << " resultant " << k;
        EXPECT_GT(peak, 1e3 * tol);  // loads to compare, not zeros
      }
    }
}

// A uniform beam (and a tip mass) spun about a joint axis normal to it at a steady
// rate: the parent pulls it inward by the centrifugal force m W^2 L / 2 + m_tip W^2 L,
// and nothing else; along the span the tension falls as the mass outboard does.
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
    // Along the span: N(s) = W^2 (rho (L^2 - s^2) / 2 + m_tip L).
    const std::vector<double> stations{0.0, 0.7, 1.5, 2.9, 3.0};
    const std::vector<SectionLoad> span = beam_section_loads(m, d, q, v, v_dot, section_stations(m, beam, stations));
    for (size_t k = 0; k < stations.size(); ++k) {
      const double s = stations[k], l = b.length;
      const double n = rate * rate * (b.mass / l * (l * l - s * s) / 2.0 + b.tip_mass * l);
      EXPECT_NEAR(span[k].force.x(), -n, 1e-9 * tension) << s;
      EXPECT_LT(span[k].force.tail<2>().norm() + span[k].moment.norm(), 1e-9 * tension) << s;
    }
  }
}

// A uniform beam of mass m on a free pin at the centre of mass of a floating
// base M, at rest, the base pushed across the beam by F. The pin passes no
// moment, so the beam turns about its centre of percussion: the acceleration
// across it is a (1 - 3x / 2L), with a = F / (M + m / 4) that of the pin. The
// section loads are those of that acceleration field,
//   shear   V(s) = rho a (L - s)(L - 3s) / 4L,
//   moment  M(s) = rho a ((L - s)^2 / 2 - 3/(2L) ((L^3 - s^3) / 3 - s (L^2 - s^2) / 2)),
// zero at the pin and the tip and largest, m a L / 27, at s = L / 3, where the
// shear vanishes. The beam bends only out of that plane (modes_y), so in it the
// beam is rigid and the field exact.
TEST(SectionLoads, BeamOnAFreePinUnderABaseAccelerationMatchesTheClosedForm) {
  for (bool stiffening : {false, true}) {
    Model m;
    const double base_mass = 40.0, force = 120.0;
    add_root(m, "base", JointType::Free, RigidProperties{base_mass, Vec3::Zero(), Mat3::Identity() * 30.0});
    BeamProperties b;
    b.length = 4.0;
    b.mass = 12.0;
    b.ei_y = b.ei_z = 800.0;
    b.modes_y = 2;
    b.geometric_stiffening = stiffening;
    const int beam = add_beam(m, "boom", FrameRef{0}, JointType::Revolute, Vec3::UnitY(), b);
    finalize(m);
    Data d(m);
    const VecX q = neutral_configuration(m), v = VecX::Zero(m.nv);
    VecX f = VecX::Zero(m.nv);
    f[2] = force;  // along z, across the beam, through the base's centre of mass
    const VecX v_dot = forward_dynamics(m, d, q, v, f);
    const double l = b.length, rho = b.mass / l, a = force / (base_mass + b.mass / 4.0);
    EXPECT_NEAR(v_dot[2], a, 1e-12 * a);
    EXPECT_NEAR(v_dot[m.bodies[beam].idx_v], 1.5 * a / l, 1e-12 * a / l);  // turning about y, the tip lagging
    const std::vector<double> stations{0.0, 0.5, l / 3.0, 2.0, 3.1, l};
    const std::vector<SectionLoad> span = beam_section_loads(m, d, q, v, v_dot, section_stations(m, beam, stations));
    const double peak = b.mass * a * l / 27.0;
    for (size_t k = 0; k < stations.size(); ++k) {
      const double x = stations[k];
      const double shear = rho * a * (l - x) * (l - 3.0 * x) / (4.0 * l);
      const double moment =
          rho * a * ((l - x) * (l - x) / 2.0 - 1.5 / l * ((l * l * l - x * x * x) / 3.0 - x * (l * l - x * x) / 2.0));
      EXPECT_NEAR(std::abs(span[k].force.z()), std::abs(shear), 1e-10 * peak / l) << x;
      EXPECT_NEAR(std::abs(span[k].moment.y()), std::abs(moment), 1e-10 * peak) << x;
      EXPECT_LT(std::abs(span[k].force.x()) + std::abs(span[k].force.y()) + std::abs(span[k].moment.x()) +
                    std::abs(span[k].moment.z()),
                1e-10 * peak) << x;
    }
    EXPECT_NEAR(std::abs(span[2].moment.y()), peak, 1e-10 * peak);
  }
}

namespace {

// Base, a twisting beam with a body on a joint at mid-span and a second beam on a
// joint at its tip, and a payload welded to the second beam's tip; no tip masses.
Model chain(std::mt19937& rng, double orbit, bool stiffening) {
  Model m;
  add_root(m, "base", JointType::Free, RigidProperties{500.0, test::random_vec(rng, 0.3), test::random_inertia(rng, 300.0)});
  auto beam = [&](int modes_t) {
    BeamProperties b = test::random_beam(rng, 2, 2, modes_t, 0.02, stiffening);
    b.tip_mass = 0.0;
    b.tip_inertia.setZero();
    return b;
  };
  const int l1 = add_beam(m, "link1", FrameRef{0, 0.0, Vec3(1.0, 0.2, 0.0)}, JointType::Revolute, Vec3::UnitZ(), beam(2));
  add_rigid_body(m, "side", FrameRef{l1, 1.1, Vec3(0.0, 0.3, 0.1), test::random_rotation(rng)}, JointType::Revolute,
                 Vec3::UnitY(), RigidProperties{8.0, test::random_vec(rng, 0.2), test::random_inertia(rng, 1.0)});
  const int l2 = add_beam(m, "link2", FrameRef{l1, m.bodies[l1].beam.length, Vec3::Zero(), test::random_rotation(rng)},
                          JointType::Revolute, Vec3::UnitY(), beam(0));
  add_rigid_body(m, "payload", FrameRef{l2, m.bodies[l2].beam.length}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{60.0, test::random_vec(rng, 0.5), test::random_inertia(rng, 20.0)});
  set_orbit(m, Orbit{orbit, 6.778e6});
  finalize(m);
  return m;
}

// A body's root load in its parent beam's root axes, about its own root origin.
SectionLoad in_parent_axes(const Data& d, int parent, int child, const SectionLoad& l) {
  const Mat3 r = d.body[parent].rotation.transpose() * d.body[child].rotation;
  return {r * l.force, r * l.moment};
}

}  // namespace

// Along a beam the loads are the root's less the stretch inboard of the section,
// integrated by Gauss points of their own: they meet what the dynamics' closed-form
// beam integrals give (the root loads) at both ends. At the tip the section
// carries exactly the next body's root load; past a body on the span the loads
// drop by its root load; at the root they are the root load.
TEST(SectionLoads, AlongTheSpanTheyMeetTheRootLoadsAtBothEnds) {
  std::mt19937 rng(5);
  for (double orbit : {0.0, 0.0011})
    for (bool stiffening : {false, true}) {
      const Model m = chain(rng, orbit, stiffening);
      Data d(m);
      VecX q, v;
      test::random_state(m, rng, q, v);
      const VecX v_dot = forward_dynamics(m, d, q, v, VecX());
      const std::vector<SectionLoad> roots = root_section_loads(m, d, q, v, v_dot);
      const double scale = std::max(roots[1].force.norm(), roots[1].moment.norm());
      for (auto [beam, tip_body] : {std::pair{1, 3}, std::pair{3, 4}}) {
        const double length = m.bodies[beam].beam.length;
        const std::vector<SectionLoad> s = beam_section_loads(m, d, q, v, v_dot, section_stations(m, beam, {0.0, length}));
        EXPECT_LT((s[0].force - roots[beam].force).norm() + (s[0].moment - roots[beam].moment).norm(), 1e-12 * scale);
        const SectionLoad tip = in_parent_axes(d, beam, tip_body, roots[tip_body]);
        EXPECT_LT((s[1].force - tip.force).norm(), 1e-9 * scale) << m.bodies[beam].name << " " << orbit << stiffening
                                                                 << "\n" << s[1].force.transpose() << "\n" << tip.force.transpose();
        EXPECT_LT((s[1].moment - tip.moment).norm(), 1e-9 * scale) << m.bodies[beam].name << " " << orbit << stiffening
                                                                   << "\n" << s[1].moment.transpose() << "\n" << tip.moment.transpose();
      }
      // A station's loads do not depend on the other stations asked for (the
      // stretches between them are integrated apart).
      const double l1 = m.bodies[1].beam.length;
      const SectionLoad alone = beam_section_loads(m, d, q, v, v_dot, section_stations(m, 1, {0.8 * l1}))[0];
      const SectionLoad among =
          beam_section_loads(m, d, q, v, v_dot, section_stations(m, 1, even_stations(l1, 9)))[8];  // 0.8 L
      EXPECT_LT((alone.force - among.force).norm() + (alone.moment - among.moment).norm(), 1e-10 * scale);
      // Across the body at 1.1 m on link1 the shear drops by its root load (the
      // stretch between the two stations adds its own O(1e-7) share).
      const std::vector<SectionLoad> across = beam_section_loads(m, d, q, v, v_dot, section_stations(m, 1, {1.1 - 1e-7, 1.1 + 1e-7}));
      const SectionLoad side = in_parent_axes(d, 1, 2, roots[2]);
      EXPECT_LT((across[0].force - across[1].force - side.force).norm(), 1e-5 * scale);
    }
}

// A stiff cantilever held at rest in the orbital frame, tilted by theta from the
// along-track axis toward the radial one, carries the tidal field's load
// g = 3 W^2 z e_z (Hill): per unit length 3 W^2 x sin(theta) (cos, sin) across
// and along it. In the static deflection (found by Newton's method on the modal
// forces) the section loads are, to the deflection's order,
//   axial   -3 W^2 rho sin^2 (L^2 - s^2) / 2        (tension)
//   shear   -3 W^2 rho sin cos (L^2 - s^2) / 2
//   bending  3 W^2 rho sin cos ((L^3 - s^3) / 3 - s (L^2 - s^2) / 2)  (about y).
TEST(SectionLoads, StaticCantileverInTheTidalFieldMatchesTheClosedForm) {
  const double theta = 0.6, rate = 0.01, length = 3.0, mass = 6.0;
  Model m;
  add_root(m, "station", JointType::Fixed, RigidProperties{1000.0, Vec3::Zero(), Mat3::Identity() * 100.0});
  BeamProperties b;
  b.length = length;
  b.mass = mass;
  b.ei_y = b.ei_z = 1e6;
  b.modes_z = 3;
  const Mat3 tilt = Eigen::AngleAxisd(-theta, Vec3::UnitY()).toRotationMatrix();  // x to (cos, 0, sin)
  const int beam = add_beam(m, "boom", FrameRef{0, 0.0, Vec3::Zero(), tilt}, JointType::Fixed, Vec3::UnitZ(), b);
  set_orbit(m, Orbit{rate, 6.778e6});
  finalize(m);
  Data d(m);
  VecX q = neutral_configuration(m);
  const VecX v = VecX::Zero(m.nv);
  for (int it = 0; it < 4; ++it) {  // modal forces c(eta) = 0
    const VecX c = bias_force(m, d, q, v);
    MatX jac(m.nv, m.nv);
    for (int j = 0; j < m.nv; ++j) {
      VecX dq = q;
      dq[j] += 1e-9;
      jac.col(j) = (bias_force(m, d, dq, v) - c) / 1e-9;
    }
    q -= jac.lu().solve(c);
  }
  const VecX v_dot = forward_dynamics(m, d, q, v, VecX());
  ASSERT_LT(v_dot.norm(), 1e-9);
  const double rho = mass / length, sn = std::sin(theta), cs = std::cos(theta), g = 3.0 * rate * rate * rho;
  const std::vector<double> stations{0.0, 1.0, 2.2, 3.0};
  const std::vector<SectionLoad> loads = beam_section_loads(m, d, q, v, v_dot, section_stations(m, beam, stations));
  const double scale = g * length * length * length;
  for (size_t k = 0; k < stations.size(); ++k) {
    const double s = stations[k], l = length;
    EXPECT_NEAR(loads[k].force.x(), -g * sn * sn * (l * l - s * s) / 2.0, 1e-7 * scale) << s;
    EXPECT_NEAR(loads[k].force.z(), -g * sn * cs * (l * l - s * s) / 2.0, 1e-7 * scale) << s;
    EXPECT_NEAR(loads[k].moment.y(), g * sn * cs * ((l * l * l - s * s * s) / 3.0 - s * (l * l - s * s) / 2.0),
                1e-7 * scale) << s;
    EXPECT_LT(std::abs(loads[k].force.y()) + std::abs(loads[k].moment.x()) + std::abs(loads[k].moment.z()), 1e-7 * scale);
  }
}
