// Geometric stiffening against analytic and independent results: the beam-column
// under tip tension, and the bending frequencies of a cantilever on a spinning
// hub (Southwell coefficients, and a polynomial Galerkin solution of the
// rotating-beam equation written here from scratch), in both families of bending
// shapes.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/algorithm/outputs.hpp"

using namespace postcapture;

namespace {

const double kLength = 8.13, kMass = 20.0, kEI = 881.0;

BeamProperties boom(int modes_y, int modes_z, bool stiffening, BendingShapes shapes = BendingShapes::Cantilever) {
  BeamProperties b;
  b.bending_shapes = shapes;
  b.length = kLength;
  b.mass = kMass;
  b.ei_y = b.ei_z = kEI;
  b.modes_y = modes_y;
  b.modes_z = modes_z;
  b.geometric_stiffening = stiffening;
  return b;
}

// Static tip deflection (along y) of a cantilever clamped to a fixed root under a
// tip force (axial, transverse, 0): the equilibrium c(q, 0) + J_tip^T F = 0, by
// Newton's method on finite differences (the residual does not assume linearity).
double static_tip_deflection(int modes, bool stiffening, double axial, double transverse,
                             BendingShapes shapes = BendingShapes::Cantilever) {
  Model m;
  add_root(m, "ground", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  const int beam =
      add_beam(m, "beam", FrameRef{0}, JointType::Fixed, Vec3::UnitZ(), boom(modes, 0, stiffening, shapes));
  finalize(m);
  Data d(m);
  const FrameRef tip{beam, kLength};
  const Vec6 force = (Vec6() << axial, transverse, 0.0, 0.0, 0.0, 0.0).finished();
  const VecX v = VecX::Zero(m.nv);
  auto residual = [&](const VecX& q) {
    return VecX(bias_force(m, d, q, v) + frame_jacobian(m, d, q, tip).transpose() * force);
  };
  VecX q = VecX::Zero(m.nq);
  for (int it = 0; it < 20; ++it) {
    const VecX r = residual(q);
    MatX jac(m.nv, m.nv);
    for (int k = 0; k < m.nv; ++k) {
      VecX dq = VecX::Zero(m.nq);
      dq[k] = 1e-6;
      jac.col(k) = (residual(q + dq) - residual(q - dq)) / 2e-6;
    }
    const VecX step = jac.lu().solve(-r);
    q += step;
    if (step.norm() < 1e-14) break;
  }
  return tip_deflection(m, beam, q)[0];
}

}  // namespace

// delta = F (kL - tanh kL) / (P k), k = sqrt(P / EI): the exact beam-column.
TEST(BeamColumn, TipTensionStiffensLikeTheExactSolution) {
  const double transverse = 0.5;
  for (double kl : {1.0, 2.0, 3.0}) {
    const double k = kl / kLength, tension = k * k * kEI;
    const double exact = transverse * (kl - std::tanh(kl)) / (tension * k);
    const double stiffened = static_tip_deflection(8, true, tension, transverse);
    EXPECT_NEAR(stiffened / exact, 1.0, 5e-3) << "kL = " << kl;
    // The linear beam ignores the tension: FL^3/3EI whatever P.
    const double linear = static_tip_deflection(8, false, tension, transverse);
    EXPECT_NEAR(linear / (transverse * std::pow(kLength, 3) / (3.0 * kEI)), 1.0, 5e-4) << "kL = " << kl;
    EXPECT_GT(linear / exact, 1.3) << "kL = " << kl;
  }
  // Compression softens it: the same formula with k imaginary.
  const double p = 0.5 * M_PI * M_PI * kEI / (4.0 * kLength * kLength);  // half the Euler load
  const double kc = std::sqrt(p / kEI);
  const double exact = transverse * (std::tan(kc * kLength) - kc * kLength) / (p * kc);
  EXPECT_NEAR(static_tip_deflection(8, true, -p, transverse) / exact, 1.0, 5e-3);
}

// The same beam-column in the tip-load shapes: their foreshortening comes from
// their own slopes, and converges to the exact deflection (measured: 6.5e-6 to
// 2.2e-4 with 4 functions, 1.1e-7 to 4.7e-6 with 8).
TEST(BeamColumn, TipLoadShapesConvergeToTheExactSolution) {
  const double transverse = 0.5;
  for (double kl : {1.0, 2.0, 3.0}) {
    const double k = kl / kLength, tension = k * k * kEI;
    const double exact = transverse * (kl - std::tanh(kl)) / (tension * k);
    auto error = [&](int n) {
      return std::abs(static_tip_deflection(n, true, tension, transverse, BendingShapes::TipLoad) / exact - 1.0);
    };
    const double four = error(4), eight = error(8);
    EXPECT_LT(four, 5e-4) << "kL = " << kl;
    EXPECT_LT(eight, 1e-5) << "kL = " << kl;
    EXPECT_LT(eight, 0.2 * four) << "kL = " << kl;
  }
}

namespace {

// A cantilever clamped at zero radius to a hub of huge inertia turning about z:
// modes_y bend in the plane of rotation, modes_z out of it.
Model spinning_cantilever(int modes, bool stiffening, BendingShapes shapes = BendingShapes::Cantilever) {
  Model m;
  add_root(m, "ground", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  const int hub = add_rigid_body(m, "hub", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(),
                                 RigidProperties{1.0, Vec3::Zero(), Mat3::Identity() * 1e12});
  add_beam(m, "beam", FrameRef{hub}, JointType::Fixed, Vec3::UnitZ(), boom(modes, modes, stiffening, shapes));
  finalize(m);
  return m;
}

// Bending frequencies (rad/s, ascending, in the rotating frame) of small motions
// about the steady spin: eigenvalues of the first-order system linearized by
// central differences of the forward dynamics.
VecX frequencies_about_spin(const Model& m, double spin) {
  Data d(m);
  const int n = m.nv;
  VecX q0 = VecX::Zero(m.nq), v0 = VecX::Zero(n);
  v0[0] = spin;
  MatX a = MatX::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  const VecX none;
  for (int k = 0; k < 2 * n; ++k) {
    const double h = 1e-6;
    VecX qp = q0, qm = q0, vp = v0, vm = v0;
    (k < n ? qp[k] : vp[k - n]) += h;
    (k < n ? qm[k] : vm[k - n]) -= h;
    const VecX plus = forward_dynamics(m, d, qp, vp, none);  // a copy: the result lives in d
    a.block(n, k, n, 1) = (plus - forward_dynamics(m, d, qm, vm, none)) / (2 * h);
  }
  Eigen::EigenSolver<MatX> eig(a);
  std::vector<double> w;
  for (int i = 0; i < 2 * n; ++i)
    if (eig.eigenvalues()[i].imag() > 1e-6) w.push_back(eig.eigenvalues()[i].imag());
  std::sort(w.begin(), w.end());
  if (w.empty()) throw std::runtime_error("no oscillating mode");
  return Eigen::Map<VecX>(w.data(), static_cast<Eigen::Index>(w.size()));
}

// First bending frequency of a uniform cantilever spinning at `spin` about an axis
// through its root, from the rotating-beam equation
//   EI w'''' - (T w')' - s rho Omega^2 w = rho omega^2 w,  T = rho Omega^2 (L^2 - x^2) / 2,
// s = 1 in the plane of rotation, 0 out of it: Galerkin with w = sum a_k xi^(k+1),
// xi = x / L, k = 1..n (clamped root), every integral in closed form.
double galerkin_first_frequency(double spin, bool in_plane, int n = 10) {
  const double rho = kMass / kLength, l = kLength, w2 = spin * spin;
  MatX mass(n, n), stiff(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = i + 2, b = j + 2;  // powers of xi
      const double int_phi = l / (a + b + 1);
      const double int_d1 = a * b / l / (a + b - 1);
      const double int_d1_xi2 = a * b / l / (a + b + 1);
      const double int_d2 = a * (a - 1) * b * (b - 1) / std::pow(l, 3) / (a + b - 3);
      mass(i, j) = rho * int_phi;
      stiff(i, j) = kEI * int_d2 + 0.5 * rho * w2 * l * l * (int_d1 - int_d1_xi2) - (in_plane ? rho * w2 * int_phi : 0.0);
    }
  Eigen::GeneralizedSelfAdjointEigenSolver<MatX> eig(stiff, mass);
  return std::sqrt(eig.eigenvalues()[0]);
}

}  // namespace

TEST(SpinningCantilever, GalerkinReferenceReproducesTheCantilever) {
  const double beta = 1.8751040687;
  const double exact = beta * beta * std::sqrt(kEI / (kMass / kLength)) / (kLength * kLength);
  EXPECT_NEAR(galerkin_first_frequency(0.0, false) / exact, 1.0, 1e-8);
}

// Southwell: omega^2 = omega_0^2 + K Omega^2 at small spin, with the first-mode
// coefficients of a uniform cantilever at zero hub radius 1.193 out of the plane
// of rotation and 1.193 - 1 in it.
TEST(SpinningCantilever, SouthwellCoefficients) {
  const Model m = spinning_cantilever(4, true);
  const VecX rest = frequencies_about_spin(m, 0.0);
  const double w0 = rest[0];  // both planes alike
  for (double ratio : {0.1, 0.25, 0.5}) {
    const double spin = ratio * w0;
    const VecX w = frequencies_about_spin(m, spin);
    // The two first modes: in-plane (lower), out-of-plane.
    const double in_plane = (w[0] * w[0] - w0 * w0) / (spin * spin);
    const double out_of_plane = (w[1] * w[1] - w0 * w0) / (spin * spin);
    EXPECT_NEAR(out_of_plane / 1.193, 1.0, 0.01) << "Omega / omega_0 = " << ratio;
    EXPECT_NEAR(in_plane / 0.193, 1.0, 0.01 * 1.193 / 0.193) << "Omega / omega_0 = " << ratio;
  }
}

// At high spin against the independent Galerkin solution; the linear beam softens
// in the plane of rotation (omega^2 = omega_0^2 - Omega^2) and is unstable beyond omega_0.
TEST(SpinningCantilever, HighSpinAgainstGalerkinAndLinearBeamDiverges) {
  const Model stiffened = spinning_cantilever(6, true), linear = spinning_cantilever(4, false);
  // The other family, stiffened: 8 tip-load shapes (6 are 1.5e-3 off at three
  // times omega_0, where the load is the tension along the span, not at the tip).
  const Model tip_load = spinning_cantilever(8, true, BendingShapes::TipLoad);
  const double w0 = frequencies_about_spin(stiffened, 0.0)[0];
  for (double ratio : {0.5, 1.0, 2.0, 3.0}) {
    const double spin = ratio * w0;
    for (const Model* m : {&stiffened, &tip_load}) {
      const VecX w = frequencies_about_spin(*m, spin);
      EXPECT_NEAR(w[0] / galerkin_first_frequency(spin, true), 1.0, 1e-3) << "Omega / omega_0 = " << ratio;
      EXPECT_NEAR(w[1] / galerkin_first_frequency(spin, false), 1.0, 1e-3) << "Omega / omega_0 = " << ratio;
    }
  }
  const VecX slow = frequencies_about_spin(linear, 0.5 * w0);
  EXPECT_NEAR(slow[0] / (w0 * std::sqrt(1.0 - 0.25)), 1.0, 1e-3);
  // Beyond omega_0 the in-plane linear mode has no frequency (it grows exponentially).
  EXPECT_NEAR(frequencies_about_spin(linear, 1.5 * w0)[0] / w0, 1.0, 1e-3);  // only out-of-plane left
}
