// A cantilever on a base of huge mass against Euler-Bernoulli theory.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "postcapture/beam_modes.hpp"
#include "postcapture/dynamics.hpp"
#include "postcapture/integrate.hpp"
#include "postcapture/kinematics.hpp"
#include "postcapture/outputs.hpp"

using namespace postcapture;

namespace {

const double kLength = 8.13, kMass = 20.0, kEI = 881.0, kGJ = 600.0, kPolar = 0.05;

Model cantilever(int modes_y, int modes_t, double base_mass = 1e12) {
  Model m;
  add_root(m, "base", JointType::Free, RigidProperties{base_mass, Vec3::Zero(), Mat3::Identity() * base_mass});
  BeamProperties b;
  b.length = kLength;
  b.mass = kMass;
  b.ei_y = kEI;
  b.ei_z = kEI;
  b.gj = kGJ;
  b.polar_inertia = kPolar;
  b.modes_y = modes_y;
  b.modes_torsion = modes_t;
  add_beam(m, "beam", FrameRef{0}, JointType::Fixed, Vec3::UnitZ(), b);
  finalize(m);
  return m;
}

// Natural frequencies of the linearized system about the neutral state.
VecX frequencies(const Model& m) {
  Data d(m);
  const VecX q = neutral_configuration(m), v = VecX::Zero(m.nv);
  const MatX mm = mass_matrix(m, d, q);
  // Stiffness: -dc/dq by central differences (c is linear in eta).
  MatX k(m.nv, m.nv);
  for (int j = 0; j < m.nv; ++j) {
    VecX dv = VecX::Zero(m.nv);
    dv[j] = 1e-6;
    const VecX cp = bias_force(m, d, integrate_configuration(m, q, dv, 1.0), v);
    const VecX cm = bias_force(m, d, integrate_configuration(m, q, -dv, 1.0), v);
    k.col(j) = -(cp - cm) / 2e-6;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<MatX> eig(0.5 * (k + k.transpose()), mm);
  VecX w = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  std::sort(w.data(), w.data() + w.size());
  return w;
}

}  // namespace

TEST(Beam, CantileverRoots) {
  EXPECT_NEAR(cantilever_beta(1), 1.8751040687, 1e-9);
  EXPECT_NEAR(cantilever_beta(2), 4.6940911330, 1e-9);
  EXPECT_NEAR(cantilever_beta(3), 7.8547574382, 1e-9);
  for (int k = 1; k <= 12; ++k) {
    const double b = cantilever_beta(k);
    EXPECT_NEAR(std::cos(b) * std::cosh(b), -1.0, 1e-9 * std::cosh(b));
  }
}

TEST(Beam, BendingFrequencies) {
  const Model m = cantilever(4, 0);
  const VecX w = frequencies(m);
  const double rho = kMass / kLength;
  // The six rigid-body modes of the (huge) base come first, near zero.
  for (int k = 1; k <= 3; ++k) {
    const double b = cantilever_beta(k);
    const double expected = b * b * std::sqrt(kEI / (rho * std::pow(kLength, 4)));
    EXPECT_NEAR(w[5 + k] / expected, 1.0, 1e-3) << "mode " << k;
  }
}

TEST(Beam, TorsionFrequency) {
  const Model m = cantilever(0, 2);
  const VecX w = frequencies(m);
  const double expected = M_PI / (2.0 * kLength) * std::sqrt(kGJ / kPolar);
  EXPECT_NEAR(w[6] / expected, 1.0, 1e-3);
}

// Static tip deflection under a constant tip force: F L^3 / 3 EI as modes are
// added. The equilibrium K eta = Phi(L)^T F is read off a heavily damped run.
TEST(Beam, StaticTipDeflectionConverges) {
  const double force = 2.0, exact = force * std::pow(kLength, 3) / (3.0 * kEI);
  double previous_error = 1.0;
  for (int modes = 1; modes <= 4; ++modes) {
    Model m = cantilever(modes, 0);
    m.bodies[1].beam.damping_ratio = 1.0;
    m.finalized = false;
    finalize(m);
    const int beam = 1;
    // Generalized force of a tip force along y: the tip value of each mode (unit).
    VecX f = VecX::Zero(m.nv);
    for (int i = 0; i < modes; ++i) f[m.bodies[beam].idx_modes_v + i] = force * m.beams[beam].tip.wy[i];
    IntegratorOptions o;
    o.method = Method::BDF;
    o.rtol = 1e-10;
    o.atol = 1e-12;
    const Trajectory tr = simulate(m, neutral_configuration(m), VecX::Zero(m.nv), VecX::LinSpaced(2, 0.0, 400.0), o,
                                   [&](double, const VecX&, const VecX&, VecX& out) { out = f; });
    const double tip = tip_deflection(m, beam, tr.q.row(1).transpose())[0];
    const double error = std::abs(tip / exact - 1.0);
    EXPECT_LT(error, previous_error + 1e-12) << modes << " modes";
    if (modes == 4) EXPECT_LT(error, 0.01);
    previous_error = error;
  }
}
