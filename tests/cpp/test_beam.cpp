// A cantilever on a base of huge mass against Euler-Bernoulli theory, in both
// families of bending shapes.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <initializer_list>

#include "postcapture/multibody/beam_modes.hpp"
#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/algorithm/outputs.hpp"

using namespace postcapture;

namespace {

const double kLength = 8.13, kMass = 20.0, kEI = 881.0, kGJ = 600.0, kPolar = 0.05;

Model cantilever(int modes_y, int modes_t, double base_mass = 1e12, BendingShapes shapes = BendingShapes::Cantilever,
                 double tip_mass = 0.0, double damping = 0.0) {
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
  b.bending_shapes = shapes;
  b.tip_mass = tip_mass;
  b.damping_ratio = damping;
  add_beam(m, "beam", FrameRef{0}, JointType::Fixed, Vec3::UnitZ(), b);
  finalize(m);
  return m;
}

// -d(bias force)/d(state) about the neutral state, by central differences: the
// stiffness (over the coordinates' increments) and the damping. c is linear in the
// modal coordinates and rates there: free space, no load.
MatX negative_bias_derivative(const Model& m, bool rates) {
  Data d(m);
  const VecX q = neutral_configuration(m), v = VecX::Zero(m.nv);
  MatX k(m.nv, m.nv);
  for (int j = 0; j < m.nv; ++j) {
    VecX dv = VecX::Zero(m.nv);
    dv[j] = 1e-6;
    const VecX cp = rates ? bias_force(m, d, q, dv) : bias_force(m, d, integrate_configuration(m, q, dv, 1.0), v);
    const VecX cm = rates ? bias_force(m, d, q, -dv) : bias_force(m, d, integrate_configuration(m, q, -dv, 1.0), v);
    k.col(j) = -(cp - cm) / 2e-6;
  }
  return 0.5 * (k + k.transpose());
}

// Natural frequencies of the linearized system about the neutral state.
VecX frequencies(const Model& m) {
  Data d(m);
  const MatX mm = mass_matrix(m, d, neutral_configuration(m));
  Eigen::GeneralizedSelfAdjointEigenSolver<MatX> eig(negative_bias_derivative(m, false), mm);
  VecX w = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  std::sort(w.data(), w.data() + w.size());
  return w;
}

// The static modal response to a modal force on the beam (body 1), from the
// stiffness of the dynamics.
VecX static_modes(const Model& m, const VecX& modal_force) {
  const int i0 = m.bodies[1].idx_modes_v, n = m.bodies[1].n_modes;
  const MatX k = negative_bias_derivative(m, false).block(i0, i0, n, n);
  return k.ldlt().solve(modal_force);
}

// The first roots of cos b cosh b = sign against tabulated values; the first 12
// are roots, one per interval of pi (none skipped).
void expect_roots(double (*beta)(int), double sign, std::initializer_list<double> first) {
  int k = 1;
  for (double expected : first) EXPECT_NEAR(beta(k++), expected, 1e-9);
  for (k = 1; k <= 12; ++k) {
    const double b = beta(k);
    EXPECT_NEAR(std::cos(b) * std::cosh(b), sign, 1e-9 * std::cosh(b));
    if (k > 1) EXPECT_NEAR(b - beta(k - 1), M_PI, 0.5) << k;  // 2.82 for the first cantilever pair
  }
}

}  // namespace

TEST(Beam, CantileverRoots) { expect_roots(cantilever_beta, -1.0, {1.8751040687, 4.6940911330, 7.8547574382}); }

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
    o.integrator = Integrator::CvodeBdf;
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

TEST(Beam, ClampedClampedRoots) {
  expect_roots(clamped_clamped_beta, 1.0, {4.7300407449, 7.8532046241, 10.9956078380});
}

// Every tip-load shape is clamped at the root; its derivatives are those of its
// values; the first two are the static tip-force and tip-moment deflections (a
// cubic with no moment at the tip, one with no deflection there), and the rest
// clamped at the tip too, with a unit mean square.
TEST(Beam, TipLoadShapes) {
  const double l = kLength, h = 1e-5;
  Eigen::VectorXd x, w;
  gauss_legendre(40, 0.0, l, x, w);
  for (int k = 1; k <= 12; ++k) {
    auto at = [&](double s) { return bending_shape(BendingShapes::TipLoad, k, s, l); };
    EXPECT_EQ(at(0.0).w, 0.0) << k;
    EXPECT_NEAR(at(0.0).dw, 0.0, 1e-12) << k;
    for (double s : {0.1 * l, 0.37 * l, 0.8 * l}) {
      const double scale = 1.0 + std::abs(at(s).d2w) * l * l;
      EXPECT_NEAR(at(s).dw * l, (at(s + h).w - at(s - h).w) / (2 * h) * l, 1e-7 * scale) << k;
      EXPECT_NEAR(at(s).d2w * l * l, (at(s + h).dw - at(s - h).dw) / (2 * h) * l * l, 1e-6 * scale) << k;
    }
    if (k == 1) {
      EXPECT_NEAR(at(l).w, 1.0, 1e-15);
      EXPECT_NEAR(at(l).d2w, 0.0, 1e-15);  // no moment at the loaded tip
    } else if (k == 2) {
      EXPECT_NEAR(at(l).w, 0.0, 1e-15);
      EXPECT_NEAR(at(2.0 * l / 3.0).w, 1.0, 1e-15);  // its peak
    } else {
      EXPECT_NEAR(at(l).w, 0.0, 1e-9) << k;
      EXPECT_NEAR(at(l).dw * l, 0.0, 1e-8) << k;
      double mean_square = 0.0;
      for (int i = 0; i < x.size(); ++i) mean_square += w[i] * at(x[i]).w * at(x[i]).w / l;
      EXPECT_NEAR(mean_square, 1.0, 1e-10) << k;
    }
  }
}

// A tip force deflects the tip by F L^3 / 3 EI and a tip moment by M L^2 / 2 EI,
// turning it by M L / EI: exactly with the tip-load shapes (they span both static
// responses), whatever else is added; the clamped-free modes only approach it.
TEST(Beam, TipLoadShapesCarryTipLoadsExactly) {
  const double force = 2.0, moment = 3.0, l = kLength;
  for (int modes = 1; modes <= 5; ++modes) {
    const Model m = cantilever(modes, 0, 1e12, BendingShapes::TipLoad);
    const StationModes& tip = m.beams[1].tip;
    const VecX by_force = static_modes(m, force * tip.wy);
    EXPECT_NEAR(tip.wy.dot(by_force) / (force * l * l * l / (3.0 * kEI)), 1.0, 1e-9) << modes;
    if (modes < 2) continue;
    const VecX by_moment = static_modes(m, moment * tip.dwy);
    EXPECT_NEAR(tip.wy.dot(by_moment) / (moment * l * l / (2.0 * kEI)), 1.0, 1e-9) << modes;
    EXPECT_NEAR(tip.dwy.dot(by_moment) / (moment * l / kEI), 1.0, 1e-9) << modes;
  }
  const Model one_mode = cantilever(1, 0);
  const double cantilever_tip = one_mode.beams[1].tip.wy.dot(static_modes(one_mode, force * one_mode.beams[1].tip.wy));
  EXPECT_GT(std::abs(cantilever_tip / (force * l * l * l / (3.0 * kEI)) - 1.0), 0.02);
}

// The first frequency of a cantilever with a tip mass r times its own, from
// 1 + cos b cosh b + r b (cos b sinh b - sin b cosh b) = 0: the tip-load shapes
// converge to it with fewer functions than the clamped-free modes, the more so the
// heavier the tip.
TEST(Beam, TipMassFrequencyConvergesFasterWithTipLoadShapes) {
  const double rho = kMass / kLength;
  for (double r : {0.5, 5.0, 50.0}) {
    auto f = [r](double b) {
      return 1.0 + std::cos(b) * std::cosh(b) + r * b * (std::cos(b) * std::sinh(b) - std::sin(b) * std::cosh(b));
    };
    double lo = 0.1, hi = cantilever_beta(1);  // f(lo) > 0 > f(hi)
    for (int it = 0; it < 200; ++it) (f(0.5 * (lo + hi)) > 0.0 ? lo : hi) = 0.5 * (lo + hi);
    const double exact = lo * lo * std::sqrt(kEI / (rho * std::pow(kLength, 4)));
    auto error = [&](BendingShapes shapes, int modes) {
      return frequencies(cantilever(modes, 0, 1e12, shapes, r * kMass))[6] / exact - 1.0;
    };
    for (int modes = 1; modes <= 3; ++modes) {
      const double tip_load = error(BendingShapes::TipLoad, modes), clamped_free = error(BendingShapes::Cantilever, modes);
      EXPECT_GT(tip_load, -1e-7) << r << " " << modes;  // Rayleigh-Ritz: from above
      // Measured: 2.2 to 9 times smaller for r = 0.5, over 200 times for r >= 5.
      EXPECT_LT(tip_load, clamped_free / (r < 1.0 ? 2.0 : 100.0)) << r << " " << modes;
    }
    EXPECT_LT(error(BendingShapes::TipLoad, 1), 0.02 / (1.0 + r)) << r;
  }
}

// With coupled shape functions the damping is still modal: every bending mode of
// the clamped beam decays at damping_ratio, read off the eigenvalues of the
// linearized first-order system of the dynamics.
TEST(Beam, EveryModeDecaysAtTheDampingRatio) {
  const double zeta = 0.05;
  for (BendingShapes shapes : {BendingShapes::Cantilever, BendingShapes::TipLoad}) {
    const Model m = cantilever(4, 0, 1e12, shapes, 0.0, zeta);
    Data d(m);
    const int i0 = m.bodies[1].idx_modes_v, n = m.bodies[1].n_modes;
    const MatX mm = mass_matrix(m, d, neutral_configuration(m)).block(i0, i0, n, n);
    const MatX k = negative_bias_derivative(m, false).block(i0, i0, n, n);
    const MatX c = negative_bias_derivative(m, true).block(i0, i0, n, n);
    MatX a = MatX::Zero(2 * n, 2 * n);
    a.topRightCorner(n, n).setIdentity();
    a.bottomLeftCorner(n, n) = -mm.ldlt().solve(k);
    a.bottomRightCorner(n, n) = -mm.ldlt().solve(c);
    const Eigen::VectorXcd lambda = Eigen::EigenSolver<MatX>(a).eigenvalues();
    for (int i = 0; i < lambda.size(); ++i)
      EXPECT_NEAR(-lambda[i].real() / std::abs(lambda[i]), zeta, 1e-6) << static_cast<int>(shapes) << " " << lambda[i];
  }
}
