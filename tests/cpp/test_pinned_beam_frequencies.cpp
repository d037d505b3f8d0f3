// A uniform beam on a free pin with a tip mass: MacLean, Huynh and Quiocho,
// "Boundary conditions for flexible spacecraft manipulators", ASME DETC2007-35511
// (NASA JSC): rho = 2.82 kg/m, L = 3.372 m, EI = 5.974^2 rho N m^2, tip mass 5.18
// times the beam's; published frequencies 5.28, 20.9, 46.7 and 83.4 rad/s. The
// exact ones solve the pinned-free characteristic equation with the tip mass;
// the linearized system's modes (elastic_modes) approach them from above
// (Rayleigh-Ritz) in the clamped bases, and equal them in the pinned one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "postcapture/algorithm/natural_frequencies.hpp"

using namespace postcapture;

namespace {

const double kRho = 2.82, kLength = 3.372, kEI = 5.974 * 5.974 * kRho, kBeamMass = kRho * kLength;
const double kTipMass = 5.18 * kBeamMass;

// w = A sin bx + B sinh bx (w = w'' = 0 at the pin), w''(L) = 0, and EI w'''(L) = -M w2 w(L):
// EI b^3 (coth(bL) sin(bL) - cos(bL)) + 2 M w2 sin(bL) = 0 with w2 = EI b^4 / rho.
std::vector<double> exact_frequencies(int count) {
  auto f = [](double bl) {
    const double b = bl / kLength, w2 = kEI * std::pow(b, 4) / kRho;
    return kEI * b * b * b * (std::sin(bl) / std::tanh(bl) - std::cos(bl)) + 2.0 * kTipMass * w2 * std::sin(bl);
  };
  std::vector<double> out;
  for (double lo = 0.05; static_cast<int>(out.size()) < count; lo += 0.01) {
    double hi = lo + 0.01;
    if (f(lo) * f(hi) >= 0.0) continue;
    for (int i = 0; i < 100; ++i) ((f(lo) * f(0.5 * (lo + hi)) <= 0.0) ? hi : lo) = 0.5 * (lo + hi);
    out.push_back(std::pow(lo / kLength, 2) * std::sqrt(kEI / kRho));
  }
  return out;
}

std::vector<ElasticMode> modes(BendingShapes shapes, int count) {
  Model m;
  add_root(m, "ground", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  BeamProperties b;
  b.length = kLength;
  b.mass = kBeamMass;
  b.ei_y = b.ei_z = kEI;
  b.modes_y = count;
  b.tip_mass = kTipMass;
  b.bending_shapes = shapes;
  b.geometric_stiffening = false;
  add_beam(m, "beam", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(), b);
  finalize(m);
  return elastic_modes(m, neutral_configuration(m));
}

}  // namespace

TEST(PinnedBeamWithTipMass, ExactFrequenciesAgreeWithThePublishedOnes) {
  const std::vector<double> exact = exact_frequencies(4), published{5.28, 20.9, 46.7, 83.4};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(exact[i] / published[i], 1.0, 3e-3) << i;
  // The published fourth is 0.4 % above the exact one, and above every
  // Rayleigh-Ritz bound below (an upper bound on the exact frequency).
  EXPECT_NEAR(exact[3] / published[3], 1.0, 5e-3);
}

TEST(PinnedBeamWithTipMass, ModesConvergeFromAboveInBothBases) {
  const std::vector<double> exact = exact_frequencies(4);
  for (BendingShapes shapes : {BendingShapes::Cantilever, BendingShapes::TipLoad}) {
    const std::vector<ElasticMode> eight = modes(shapes, 8);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(eight[i].frequency, exact[i] * (1.0 - 1e-9)) << static_cast<int>(shapes) << " " << i;
      EXPECT_NEAR(eight[i].frequency / exact[i], 1.0, 5e-3) << static_cast<int>(shapes) << " " << i;
    }
  }
  // With 4 clamped-free modes the first three are within 1.5 %, the third no
  // better than 0.5 %; the fourth is far off.
  const std::vector<ElasticMode> four = modes(BendingShapes::Cantilever, 4);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(four[i].frequency / exact[i], 1.0, 1.5e-2) << i;
  EXPECT_GT(four[2].frequency / exact[2] - 1.0, 5e-3);
  EXPECT_GT(four[3].frequency / exact[3] - 1.0, 0.5);
}

// The pinned shapes carrying the tip mass are the system's own modes: each
// shape adds one exact frequency (to the quadrature's round-off), so 4 shapes
// give the first three published frequencies within 0.5 % (the target)
// and the fourth too, and 6 shapes the same four. The default shapes are these
// (fitted to the revolute joint and the tip mass).
TEST(PinnedBeamWithTipMass, PinnedShapesGiveTheExactFrequenciesShapeForShape) {
  const std::vector<double> exact = exact_frequencies(6), published{5.28, 20.9, 46.7, 83.4};
  for (int count : {1, 4, 6})
    for (BendingShapes shapes : {BendingShapes::Pinned, BendingShapes::Fitted}) {
    const std::vector<ElasticMode> pinned = modes(shapes, count);
    ASSERT_EQ(static_cast<int>(pinned.size()), count);
    for (int i = 0; i < count; ++i) EXPECT_NEAR(pinned[i].frequency / exact[i], 1.0, 1e-9) << count << " " << i;
    for (int i = 0; i < std::min(count, 4); ++i)
      EXPECT_NEAR(pinned[i].frequency / published[i], 1.0, 5e-3) << count << " " << i;
    }
}
