// Integrals of motion over long simulations of a 3D tree with bending and torsion.
#include <gtest/gtest.h>

#include "postcapture/algorithm/energy.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/algorithm/outputs.hpp"
#include "test_support.hpp"

using namespace postcapture;

namespace {

// An implicit integrator path: CVODE's method and its Newton Jacobian.
struct Path {
  Integrator integrator;
  NewtonJacobian jacobian;
};
const Path kPaths[] = {{Integrator::CvodeAdams, NewtonJacobian::Elastic},
                       {Integrator::CvodeAdams, NewtonJacobian::DifferenceQuotient},
                       {Integrator::CvodeAdams, NewtonJacobian::Structured},
                       {Integrator::CvodeBdf, NewtonJacobian::Structured},
                       {Integrator::CvodeBdf, NewtonJacobian::Elastic}};

Trajectory run(const Model& m, const VecX& q, const VecX& v, double t_end, int n_out, double rtol = 1e-12,
               const Path& path = kPaths[0]) {
  IntegratorOptions o;
  o.integrator = path.integrator;
  o.newton_jacobian = path.jacobian;
  o.rtol = rtol;
  o.atol = 1e-13;
  return simulate(m, q, v, VecX::LinSpaced(n_out, 0.0, t_end), o);
}

}  // namespace

// Both beam models, geometric stiffening (the default) and the paper's linear
// beams, with every implicit integrator path.
class Conservation : public ::testing::TestWithParam<std::tuple<bool, Path>> {};

TEST_P(Conservation, FreeSpaceEnergyAndMomentum) {
  std::mt19937 rng(11);
  const auto [stiffened, path] = GetParam();
  Model m = test::random_tree(rng, JointType::Free, 0.0, 0.0, true, stiffened);
  Data d(m);
  VecX q, v;
  test::random_state(m, rng, q, v, 0.2);
  const Trajectory tr = run(m, q, v, 100.0, 11, 1e-12, path);
  const Energies e0 = energies(m, d, q, v);
  const Momentum h0 = momentum(m, d, q, v);
  // BDF's global error on these lightly coupled oscillations grows faster than
  // Adams': its angular momentum drifts to 2.2e-8 by 100 s (Adams: 1.4e-10).
  const double bound = path.integrator == Integrator::CvodeBdf ? 1e-7 : 1e-8;
  for (int k = 1; k < tr.t.size(); ++k) {
    const VecX qk = tr.q.row(k).transpose(), vk = tr.v.row(k).transpose();
    const Energies e = energies(m, d, qk, vk);
    const Momentum h = momentum(m, d, qk, vk);
    EXPECT_LT(std::abs(e.jacobi - e0.jacobi) / e0.jacobi, 1e-8) << "t = " << tr.t[k];
    EXPECT_LT((h.linear - h0.linear).norm() / h0.linear.norm(), bound) << "t = " << tr.t[k];
    EXPECT_LT((h.angular - h0.angular).norm() / h0.angular.norm(), bound) << "t = " << tr.t[k];
  }
  // The motion is not trivial: the elastic energy exchanged is a sizeable share.
  EXPECT_GT(energies(m, d, tr.q.row(5).transpose(), tr.v.row(5).transpose()).elastic, 1e-3 * e0.jacobi);
}

TEST_P(Conservation, OrbitJacobiIntegral) {
  std::mt19937 rng(12);
  // Without torsion modes: the slices' polar inertia is then one rigid element.
  const auto [stiffened, path] = GetParam();
  Model m = test::random_tree(rng, JointType::Free, 0.0, 1.1e-3, false, stiffened);
  Data d(m);
  VecX q, v;
  test::random_state(m, rng, q, v, 0.2);
  const Trajectory tr = run(m, q, v, 100.0, 11, 1e-12, path);
  const double h0 = energies(m, d, q, v).jacobi;
  const double scale = energies(m, d, q, v).kinetic;
  for (int k = 1; k < tr.t.size(); ++k) {
    const double h = energies(m, d, tr.q.row(k).transpose(), tr.v.row(k).transpose()).jacobi;
    EXPECT_LT(std::abs(h - h0) / scale, 1e-8) << "t = " << tr.t[k];
  }
}

INSTANTIATE_TEST_SUITE_P(BeamModelAndPath, Conservation,
                         ::testing::Combine(::testing::Values(true, false), ::testing::ValuesIn(kPaths)),
                         [](const auto& info) {
                           const Path& p = std::get<1>(info.param);
                           return std::string(std::get<0>(info.param) ? "stiffened" : "linear") +
                                  (p.integrator == Integrator::CvodeAdams ? "_adams" : "_bdf") +
                                  (p.jacobian == NewtonJacobian::Structured   ? "_structured"
                                   : p.jacobian == NewtonJacobian::Elastic    ? "_elastic"
                                                                              : "_dq");
                         });

// The work of an applied force law, which the integrator carries beside the
// state, is the rise of the Jacobi integral of an undamped system in orbit at
// every output (the energies are sums over the mass elements, independent of it).
class Work : public ::testing::TestWithParam<int> {};

TEST_P(Work, IsTheRiseOfTheJacobiIntegral) {
  std::mt19937 rng(15);
  Model m = test::random_tree(rng, JointType::Free, 0.0, 1.1e-3, false);
  Data d(m);
  VecX q, v;
  test::random_state(m, rng, q, v, 0.2);
  VecX amplitude(m.nv);
  for (int i = 0; i < m.nv; ++i) amplitude[i] = 20.0 * std::sin(1.3 * i + 0.4);
  const ForceLaw law = [&](double t, const VecX&, const VecX& vs, VecX& f) {
    f = amplitude * std::sin(0.7 * t) - 5.0 * vs;
  };
  IntegratorOptions o;
  const int path = GetParam();
  if (path < 0) {
    o.integrator = Integrator::RK4;
    o.step = 1e-3;
  } else {
    o.integrator = kPaths[path].integrator;
    o.newton_jacobian = kPaths[path].jacobian;
    o.rtol = 1e-11;
    o.atol = 1e-13;
  }
  const Trajectory tr = simulate(m, q, v, VecX::LinSpaced(11, 0.0, 20.0), o, law);
  ASSERT_EQ(tr.work.size(), tr.t.size());
  EXPECT_EQ(tr.work[0], 0.0);
  const double j0 = energies(m, d, q, v).jacobi, scale = energies(m, d, q, v).kinetic;
  for (int k = 1; k < tr.t.size(); ++k) {
    const double j = energies(m, d, tr.q.row(k).transpose(), tr.v.row(k).transpose()).jacobi;
    EXPECT_LT(std::abs(j - j0 - tr.work[k]) / scale, 1e-8) << "t = " << tr.t[k];
  }
  EXPECT_GT(std::abs(tr.work.maxCoeff() - tr.work.minCoeff()), 0.1 * scale);  // the force does work
  EXPECT_EQ(simulate(m, q, v, VecX::LinSpaced(3, 0.0, 1.0), o).work.size(), 0);  // none without a law
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, Work, ::testing::Values(-1, 0, 1, 2, 3, 4),
                         [](const auto& info) { return info.param < 0 ? std::string("rk4") : "path" + std::to_string(info.param); });

TEST(Dissipation, DampingNeverIncreasesEnergy) {
  std::mt19937 rng(13);
  Model m = test::random_tree(rng, JointType::Free, 0.05, 1.1e-3);
  Data d(m);
  VecX q, v;
  test::random_state(m, rng, q, v, 0.2);
  const Trajectory tr = run(m, q, v, 50.0, 201, 1e-11);
  double previous = energies(m, d, q, v).jacobi;
  const double first = previous;
  for (int k = 1; k < tr.t.size(); ++k) {
    const double h = energies(m, d, tr.q.row(k).transpose(), tr.v.row(k).transpose()).jacobi;
    EXPECT_LE(h, previous + 1e-9 * std::abs(first)) << "t = " << tr.t[k];
    previous = h;
  }
  EXPECT_LT(previous, first - 1e-3 * std::abs(first));
}

// A rigid body near the local-vertical equilibrium librates in pitch at
// Omega sqrt(3 (Ix - Iz) / Iy) (x along-track, y orbit normal, z radial).
TEST(Orbit, PitchLibrationFrequency) {
  const double rate = 1.1e-3, ix = 900.0, iy = 1000.0, iz = 300.0;
  Model m;
  add_root(m, "body", JointType::Free, RigidProperties{1000.0, Vec3::Zero(), Vec3(ix, iy, iz).asDiagonal()});
  set_orbit(m, Orbit{rate, 6.778e6});
  finalize(m);
  VecX q = neutral_configuration(m), v = VecX::Zero(m.nv);
  const double amplitude = 1e-3;
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(amplitude, Vec3::UnitY()));
  q.segment<4>(3) << q0.x(), q0.y(), q0.z(), q0.w();
  const double expected = rate * std::sqrt(3.0 * (ix - iz) / iy);
  const double period = 2.0 * M_PI / expected;
  // Find the time of the first return to maximum pitch by sampling densely around one period.
  IntegratorOptions o;
  o.rtol = 1e-11;
  o.atol = 1e-14;
  const VecX t = VecX::LinSpaced(2001, 0.0, 1.2 * period);
  const Trajectory tr = simulate(m, q, v, t, o);
  // Zero crossings of the pitch angle (downward and the next downward one) give the period.
  std::vector<double> crossings;
  for (int k = 1; k < t.size(); ++k) {
    const double a = base_pitch_roll_yaw(m, tr.q.row(k - 1).transpose())[0];
    const double b = base_pitch_roll_yaw(m, tr.q.row(k).transpose())[0];
    if (a > 0 && b <= 0) crossings.push_back(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
  }
  ASSERT_GE(crossings.size(), 1u);
  // First downward crossing is at a quarter period from the maximum.
  EXPECT_NEAR(crossings[0] / (0.25 * period), 1.0, 5e-3);
  if (crossings.size() >= 2) EXPECT_NEAR((crossings[1] - crossings[0]) / period, 1.0, 5e-3);
}

// The observer sees the continuous solution in increasing time from t0 to t_end,
// several points per output interval, without changing the trajectory; an
// Interrupted it throws stops the integration, and the outputs reached come back,
// marked incomplete, equal to those of the whole run.
TEST(Observer, SeesEveryStepAndCanStopTheRun) {
  std::mt19937 rng(14);
  Model m = test::random_tree(rng);
  VecX q, v;
  test::random_state(m, rng, q, v, 0.2);
  const VecX t = VecX::LinSpaced(21, 0.0, 2.0);
  for (Integrator integrator : {Integrator::CvodeAdams, Integrator::RK4}) {
    IntegratorOptions o;
    o.integrator = integrator;
    o.step = 1e-3;
    std::vector<double> seen;
    const Trajectory plain = simulate(m, q, v, t, o);
    const Trajectory observed = simulate(m, q, v, t, o, {}, {}, [&](double ts, const VecX&, const VecX&) { seen.push_back(ts); });
    EXPECT_EQ((plain.q - observed.q).norm(), 0.0);
    ASSERT_GT(seen.size(), 5u * t.size());
    EXPECT_EQ(static_cast<long>(seen.size()), observed.stats.steps + 1);  // t0 and every step's end
    // A force law's work rides with the state: the observer still sees the step ends alone.
    const ForceLaw zero = [](double, const VecX&, const VecX&, VecX& f) { f.setZero(); };
    long forced_points = 0;
    const Trajectory forced = simulate(m, q, v, t, o, zero, {}, [&](double, const VecX&, const VecX&) { ++forced_points; });
    EXPECT_EQ(forced_points, forced.stats.steps + 1);
    EXPECT_LT((forced.q - plain.q).norm(), 1e-6 * plain.q.norm());
    EXPECT_EQ(seen.front(), 0.0);
    EXPECT_EQ(seen.back(), 2.0);
    for (size_t k = 1; k < seen.size(); ++k) ASSERT_GT(seen[k], seen[k - 1]);

    const Trajectory part = simulate(m, q, v, t, o, {}, {}, [](double ts, const VecX&, const VecX&) {
      if (ts > 1.05) throw Interrupted();
    });
    EXPECT_TRUE(plain.complete);
    EXPECT_FALSE(part.complete);
    ASSERT_EQ(part.t.size(), 11);  // outputs 0, 0.1, ..., 1.0
    EXPECT_EQ(part.q.rows(), 11);
    const Trajectory forced_part = simulate(m, q, v, t, o, zero, {}, [](double ts, const VecX&, const VecX&) {
      if (ts > 1.05) throw Interrupted();
    });
    EXPECT_EQ(forced_part.work.size(), 11);
    EXPECT_LT((part.q - plain.q.topRows(11)).norm(), 1e-12 * plain.q.norm());
  }
}

// A run's histories take both in one pass over the elements: the same sums, so
// the same values to the bit, in orbit and with damping and every kind of body.
TEST(EnergiesAndMomentum, OnePassGivesTheSeparateValues) {
  std::mt19937 rng(14);
  const Model m = test::random_tree(rng, JointType::Free, 0.05, 1.1e-3);
  Data d(m);
  for (int trial = 0; trial < 3; ++trial) {
    VecX q, v;
    test::random_state(m, rng, q, v);
    Energies e;
    Momentum h;
    energies_and_momentum(m, d, q, v, e, h);
    const Energies e1 = energies(m, d, q, v);
    const Momentum h1 = momentum(m, d, q, v);
    EXPECT_EQ(e.kinetic, e1.kinetic);
    EXPECT_EQ(e.gravitational, e1.gravitational);
    EXPECT_EQ(e.elastic, e1.elastic);
    EXPECT_EQ(e.jacobi, e1.jacobi);
    EXPECT_EQ(h.linear, h1.linear);
    EXPECT_EQ(h.angular, h1.angular);
  }
}
