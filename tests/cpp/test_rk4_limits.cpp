// RK4's step limits against its stability region, the elastic modes against
// Euler-Bernoulli theory, and a run refused beyond the limit, which does diverge
// there.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "postcapture/solver/integrate.hpp"
#include "postcapture/algorithm/natural_frequencies.hpp"

using namespace postcapture;

namespace {

const double kLength = 8.13, kMass = 20.0, kEI = 881.0;  // scenario 1's link 1

// A clamped-free beam on a base too heavy to move: its modes are the cantilever's.
Model cantilever(int modes, double damping = 0.0) {
  Model m;
  add_root(m, "base", JointType::Free, RigidProperties{1e12, Vec3::Zero(), Mat3::Identity() * 1e12});
  BeamProperties b;
  b.length = kLength;
  b.mass = kMass;
  b.ei_y = b.ei_z = kEI;
  b.modes_y = modes;
  b.damping_ratio = damping;
  b.geometric_stiffening = false;  // linear: growth stays exponential
  add_beam(m, "boom", FrameRef{0}, JointType::Fixed, Vec3::UnitZ(), b);
  finalize(m);
  return m;
}

}  // namespace

// The boundary of RK4's stability region: 2 sqrt 2 on the imaginary axis, and
// 2.785293563 on the negative real axis, where RK4's amplification
// R(x) = 1 + x + x^2/2 + x^3/6 + x^4/24 is -1.
TEST(Rk4StepLimits, StabilityRegionBoundary) {
  const double omega = 4.0;
  const Rk4StepLimits undamped = rk4_step_limits(omega, 0.0);
  EXPECT_NEAR(undamped.stability * omega, 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_DOUBLE_EQ(undamped.accuracy * omega, 0.3);
  const Rk4StepLimits critical = rk4_step_limits(omega, 1.0);
  EXPECT_NEAR(critical.stability * omega, 2.785293563, 1e-8);
  // A small damping ratio moves the eigenvalue into the region's bulge left of the axis.
  EXPECT_GT(rk4_step_limits(omega, 0.05).stability, undamped.stability);
  EXPECT_TRUE(std::isinf(rk4_step_limits(0.0, 0.0).stability));
}

TEST(Rk4StepLimits, StepUsedFillsTheOutputIntervalInWholeSteps) {
  EXPECT_DOUBLE_EQ(rk4_step_used(0.9, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(rk4_step_used(1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(rk4_step_used(2.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(rk4_step_used(1e-3, 0.01), 1e-3);
}

// omega_i = (beta_i L)^2 sqrt(EI / (rho L^4)), beta_i L the roots of
// 1 + cos b cosh b = 0; the modal damping ratio as given.
TEST(ElasticModes, CantileverFrequenciesAndDamping) {
  const Model m = cantilever(3, 0.02);
  const std::vector<ElasticMode> modes = elastic_modes(m, neutral_configuration(m));
  ASSERT_EQ(modes.size(), 3u);
  const double scale = std::sqrt(kEI / (kMass / kLength * std::pow(kLength, 4)));
  const double beta[] = {1.8751040687, 4.6940911330, 7.8547574382};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(modes[i].frequency / (beta[i] * beta[i] * scale), 1.0, 1e-6) << i;
    EXPECT_NEAR(modes[i].damping_ratio, 0.02, 1e-6) << i;
    EXPECT_EQ(modes[i].body, 1);
  }
}

// Stepped by hand just inside and just outside the stability limit of the
// fastest mode, the motion decays and grows; simulate refuses the latter step.
TEST(Rk4StepLimits, RunsDivergeBeyondTheLimitAndAreRefusedThere) {
  const Model m = cantilever(2);
  const VecX q0 = neutral_configuration(m);
  const ElasticMode fastest = elastic_modes(m, q0).back();
  const double limit = rk4_step_limits(fastest.frequency, 0.0).stability;
  auto amplitude_after = [&](double h) {
    Rk4Workspace ws(m);
    VecX q = q0, v = VecX::Zero(m.nv);
    v.tail(2).setConstant(1e-3);
    for (int k = 0; k < 60; ++k) rk4_step(m, ws, k * h, q, v, h, {});
    return v.tail(2).norm() / std::sqrt(2e-6);
  };
  EXPECT_LT(amplitude_after(0.98 * limit), 1.0);
  EXPECT_GT(amplitude_after(1.02 * limit), 100.0);  // |R| = 1.15 a step there

  IntegratorOptions o;
  o.integrator = Integrator::RK4;
  o.step = 1.02 * limit;
  VecX t_out(2);
  t_out << 0.0, 1.02 * limit;
  try {
    simulate(m, q0, VecX::Zero(m.nv), t_out, o);
    FAIL() << "an RK4 step beyond the stability limit was run";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'boom'"), std::string::npos) << e.what();
  }
  o.step = 0.98 * limit;
  t_out[1] = o.step;
  EXPECT_NO_THROW(simulate(m, q0, VecX::Zero(m.nv), t_out, o));
}
