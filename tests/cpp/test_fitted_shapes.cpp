// The pinned and clamped bending shapes (beam_modes.hpp): eigenfunctions of a
// uniform beam held at its root and carrying a tip body. Checked against the
// closed-form characteristic equation of a clamped beam with a tip mass and a tip
// rotary inertia (Blevins, "Formulas for Natural Frequency and Mode Shape",
// 1979, Table 8-1; also Laura, Pombo and Susemihl, J. Sound Vib. 37, 1974), the
// boundary conditions they are defined by, and the linearized model's modes.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "postcapture/algorithm/natural_frequencies.hpp"

using namespace postcapture;

namespace {

// 1 + cos cosh + l mu (cos sinh - sin cosh) - l^3 iota (cos sinh + sin cosh)
// + l^4 mu iota (1 - cos cosh) = 0, divided by cosh l to stay bounded.
double clamped_characteristic(double l, const TipBody& t) {
  const double c = std::cos(l), s = std::sin(l), ch = std::cosh(l), sh = std::sinh(l);
  const double mu = t.mass_ratio, io = t.inertia_ratio;
  return (1.0 + c * ch + l * mu * (c * sh - s * ch) - l * l * l * io * (c * sh + s * ch) +
          std::pow(l, 4) * mu * io * (1.0 - c * ch)) / ch;
}

std::vector<double> clamped_roots(const TipBody& t, int count) {
  std::vector<double> out;
  for (double lo = 0.05; static_cast<int>(out.size()) < count; lo += 0.005) {
    double hi = lo + 0.005;
    if (clamped_characteristic(lo, t) * clamped_characteristic(hi, t) >= 0.0) continue;
    for (int i = 0; i < 100; ++i)
      ((clamped_characteristic(lo, t) * clamped_characteristic(0.5 * (lo + hi), t) <= 0.0) ? hi : lo) = 0.5 * (lo + hi);
    out.push_back(lo);
  }
  return out;
}

const std::vector<TipBody> kTips = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.1}, {0.3, 0.05}, {80.0, 2.0}};

// The third derivative by central differences of the second.
double third_derivative(BendingShapes f, int k, double x, double l, const TipBody& t) {
  const double h = 1e-5 * l;
  return (bending_shape(f, k, x + h, l, t).d2w - bending_shape(f, k, x - h, l, t).d2w) / (2.0 * h);
}

// The linear beam of these tests (3 m, 6 kg, EI 250 N m^2) in `f`'s shapes, and a
// model holding only its fixed ground.
constexpr double kL = 3.0, kMass = 6.0, kEI = 250.0;
BeamProperties test_beam(BendingShapes f, int modes) {
  BeamProperties b;
  b.length = kL;
  b.mass = kMass;
  b.ei_y = b.ei_z = kEI;
  b.modes_y = modes;
  b.bending_shapes = f;
  b.geometric_stiffening = false;
  return b;
}
Model grounded() {
  Model m;
  add_root(m, "ground", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  return m;
}
double frequency(double beta_l) { return beta_l * beta_l * std::sqrt(kEI / (kMass * kL * kL * kL)); }

}  // namespace

TEST(FittedShapes, ClampedEigenvaluesSolveTheClosedFormWithTipMassAndInertia) {
  for (const TipBody& t : kTips) {
    const std::vector<double> roots = clamped_roots(t, 6);
    for (int k = 1; k <= 6; ++k)
      EXPECT_NEAR(fitted_beta(BendingShapes::Clamped, k, t), roots[k - 1], 1e-9 * roots[k - 1])
          << t.mass_ratio << " " << t.inertia_ratio << " " << k;
  }
  // No tip body: the clamped-free roots.
  for (int k = 1; k <= 12; ++k) EXPECT_NEAR(fitted_beta(BendingShapes::Clamped, k, {}), cantilever_beta(k), 1e-10);
}

// Every shape keeps the root's deflection and tangent (w = w' = 0 at 0), and a
// pinned one its moment too (w'' = 0). The eigenfunction, the shape plus a rigid
// turn c x (none for a clamped root), meets the tip's conditions:
// EI w'' = w^2 J w' and EI w''' = -w^2 M w at L, with w^2 = EI beta^4 / rho; the
// turn is found from one condition and the other checked. Its derivatives are
// those of its values; it has a unit mean square.
TEST(FittedShapes, MeetTheirBoundaryConditionsAndAreNormalized) {
  const double l = 2.5, rho = 1.0 / l;  // a beam of unit mass
  int turns_checked = 0;
  for (BendingShapes f : {BendingShapes::Pinned, BendingShapes::Clamped})
    for (const TipBody& t : kTips)
      for (int k = 1; k <= 12; ++k) {
        const double b = fitted_beta(f, k, t) / l, b4 = std::pow(b, 4);
        const double m_tip = t.mass_ratio, j_tip = t.inertia_ratio * l * l;
        const ModeValue root = bending_shape(f, k, 0.0, l, t), tip = bending_shape(f, k, l, l, t);
        const double scale = b * b;  // of w'' against a unit mean-square w
        EXPECT_NEAR(root.w, 0.0, 1e-12);
        EXPECT_NEAR(root.dw / b, 0.0, 1e-9) << k;
        if (f == BendingShapes::Pinned) EXPECT_NEAR(root.d2w / scale, 0.0, 1e-9) << k;
        const double w3 = third_derivative(f, k, l * (1.0 - 1e-9), l, t);
        double turn = 0.0;  // the rigid turn c
        if (f == BendingShapes::Pinned && m_tip > 0.0) {
          turn = (-w3 * rho / (b4 * m_tip) - tip.w) / l;
          ++turns_checked;
        } else if (f == BendingShapes::Pinned && j_tip > 0.0) {
          turn = tip.d2w * rho / (b4 * j_tip) - tip.dw;
        }
        EXPECT_NEAR(tip.d2w - b4 / rho * j_tip * (tip.dw + turn), 0.0, 1e-6 * scale * (1.0 + t.inertia_ratio * k * k))
            << static_cast<int>(f) << " " << t.mass_ratio << " " << k;
        EXPECT_NEAR(w3 + b4 / rho * m_tip * (tip.w + turn * l), 0.0, 1e-4 * scale * b * (1.0 + t.mass_ratio))
            << static_cast<int>(f) << " " << t.mass_ratio << " " << k;
        Eigen::VectorXd x, w;
        gauss_legendre(80, 0.0, l, x, w);
        double square = 0.0;
        for (int i = 0; i < x.size(); ++i) square += w[i] * std::pow(bending_shape(f, k, x[i], l, t).w, 2);
        EXPECT_NEAR(square / l, 1.0, 1e-10) << k;
        const double s = 0.37 * l, h = 1e-6 * l;
        const ModeValue m = bending_shape(f, k, s, l, t), up = bending_shape(f, k, s + h, l, t),
                        down = bending_shape(f, k, s - h, l, t);
        EXPECT_NEAR(m.dw, (up.w - down.w) / (2.0 * h), 1e-6 * b) << k;
        EXPECT_NEAR(m.d2w, (up.dw - down.dw) / (2.0 * h), 1e-6 * scale) << k;
      }
  EXPECT_EQ(turns_checked, 4 * 12);  // the tip bodies with mass: the moment condition checked with the turn
}

// A beam with its tip body, clamped at a fixed joint: the linearized model's
// frequencies in the clamped shapes are the closed form's, shape for shape; and
// a pinned beam's shapes carry no root curvature (the modal root moment of a
// free joint is zero, as the true one is).
TEST(FittedShapes, ClampedBeamModesAreExactAndPinnedRootsCarryNoMoment) {
  for (const TipBody& t : kTips) {
    for (BendingShapes f : {BendingShapes::Clamped, BendingShapes::Pinned}) {
      Model m = grounded();
      BeamProperties b = test_beam(f, 5);
      b.tip_mass = t.mass_ratio * kMass;
      b.tip_inertia = Mat3::Identity() * (t.inertia_ratio * kMass * kL * kL);
      add_beam(m, "beam", FrameRef{0}, f == BendingShapes::Clamped ? JointType::Fixed : JointType::Revolute,
               Vec3::UnitZ(), b);
      finalize(m);
      if (f == BendingShapes::Pinned) {
        EXPECT_LT(m.beams[1].root_curvature_y.cwiseAbs().maxCoeff(), 1e-9);
        continue;
      }
      const std::vector<double> roots = clamped_roots(t, 5);
      const std::vector<ElasticMode> modes = elastic_modes(m, neutral_configuration(m));
      ASSERT_EQ(modes.size(), 5u);
      for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(modes[k].frequency / frequency(roots[k]), 1.0, 1e-9) << t.mass_ratio << " " << t.inertia_ratio << " " << k;
    }
  }
}

TEST(FittedShapes, RefuseATipBodyBeyondTheirRangeNamingTheField) {
  Model m;
  add_root(m, "ground", JointType::Fixed, RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  BeamProperties b;
  b.length = 1.0;
  b.mass = 1.0;
  b.ei_y = 1.0;
  b.modes_y = 2;
  b.tip_mass = 2e4;
  b.bending_shapes = BendingShapes::Pinned;
  try {
    add_beam(m, "boom", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(), b);
    FAIL() << "accepted a tip mass 2e4 times the beam's";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("boom"), std::string::npos) << what;
    EXPECT_NE(what.find("tip_mass / mass"), std::string::npos) << what;
    EXPECT_NE(what.find("20000"), std::string::npos) << what;
  }
  b.bending_shapes = BendingShapes::Cantilever;  // the other families take any tip body
  EXPECT_NO_THROW(add_beam(m, "boom", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(), b));
}

TEST(FittedShapes, NamesRoundTrip) {
  for (const std::string& name : bending_shapes_names()) EXPECT_EQ(bending_shapes_name(parse_bending_shapes(name)), name);
  EXPECT_THROW(parse_bending_shapes("free-free"), std::invalid_argument);
}

// A body welded to the beam's tip (a payload) is not the beam's tip body, but the
// shapes can be fitted to it (shape_tip_mass, shape_tip_inertia): they then
// carry it exactly, shape for shape, as if it were.
TEST(FittedShapes, FitABodyWeldedAtTheTipThroughTheShapeTipBody) {
  const TipBody t{4.0, 0.3};
  const double m_tip = t.mass_ratio * kMass, j_tip = t.inertia_ratio * kMass * kL * kL;
  Model m = grounded();
  BeamProperties b = test_beam(BendingShapes::Clamped, 4);
  b.shape_tip_mass = m_tip;
  b.shape_tip_inertia = Mat3::Identity() * j_tip;
  const int beam = add_beam(m, "beam", FrameRef{0}, JointType::Fixed, Vec3::UnitZ(), b);
  add_rigid_body(m, "payload", FrameRef{beam, kL}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{m_tip, Vec3::Zero(), Mat3::Identity() * j_tip});
  finalize(m);
  const std::vector<double> roots = clamped_roots(t, 4);
  const std::vector<ElasticMode> modes = elastic_modes(m, neutral_configuration(m));
  ASSERT_EQ(modes.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(modes[k].frequency / frequency(roots[k]), 1.0, 1e-9) << k;
  // The beam's own tip body is untouched: the dynamics carry the payload once.
  EXPECT_EQ(m.bodies[beam].beam.tip_mass, 0.0);
}

// The default shapes find the body welded at the tip themselves: the beam is
// clamped (a fixed joint) and carries the payload, so its shapes are the
// system's modes, shape for shape, against the closed form.
TEST(FittedShapes, TheDefaultFindsTheBodyWeldedAtTheTip) {
  const TipBody t{4.0, 0.3};
  const double m_tip = t.mass_ratio * kMass, j_tip = t.inertia_ratio * kMass * kL * kL;
  Model m = grounded();
  const int beam = add_beam(m, "beam", FrameRef{0}, JointType::Fixed, Vec3::UnitZ(), test_beam(BendingShapes::Fitted, 4));
  add_rigid_body(m, "payload", FrameRef{beam, kL}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{m_tip, Vec3::Zero(), Mat3::Identity() * j_tip});
  finalize(m);
  EXPECT_EQ(m.bodies[beam].shapes, BendingShapes::Clamped);
  const std::vector<double> roots = clamped_roots(t, 4);
  const std::vector<ElasticMode> modes = elastic_modes(m, neutral_configuration(m));
  ASSERT_EQ(modes.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(modes[k].frequency / frequency(roots[k]), 1.0, 1e-9) << k;
}

// What a fitted beam carries: its own tip body; a body welded at its tip with
// its mass and its inertia about the tip point (parallel axes); everything
// beyond a joint, or beyond the welded body, as mass at the tip; nothing of a
// body along the span. Pinned on a revolute joint, clamped on a fixed one.
TEST(FittedShapes, CarryWhatIsMountedAtTheTip) {
  Model m = grounded();
  BeamProperties first = test_beam(BendingShapes::Fitted, 2);
  first.tip_mass = 0.5;
  const int a = add_beam(m, "a", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(), first);
  add_rigid_body(m, "mid", FrameRef{a, 0.5 * kL}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{7.0, Vec3::Zero(), Mat3::Identity()});
  FrameRef at_tip{a, kL, Vec3(0.0, 0.2, 0.0), Mat3::Identity()};
  const Vec3 com(0.4, 0.0, 0.0);
  const int welded = add_rigid_body(m, "welded", at_tip, JointType::Fixed, Vec3::UnitZ(),
                                    RigidProperties{3.0, com, Vec3(1.0, 2.0, 2.5).asDiagonal()});
  const int b = add_beam(m, "b", FrameRef{welded, 0.0, Vec3(1.0, 0.0, 0.0)}, JointType::Fixed, Vec3::UnitZ(),
                         test_beam(BendingShapes::Fitted, 2));
  add_rigid_body(m, "hand", FrameRef{b, kL}, JointType::Revolute, Vec3::UnitZ(),
                 RigidProperties{2.0, Vec3(0.5, 0.0, 0.0), Mat3::Identity()});
  finalize(m);
  const Body& ba = m.bodies[a];
  EXPECT_EQ(ba.shapes, BendingShapes::Pinned);
  // 0.5 (own) + 3 (welded) + 6 (beam b) + 2 (hand, beyond b's joint... and b beyond the welded body).
  EXPECT_DOUBLE_EQ(ba.shape_tip_mass, 0.5 + 3.0 + kMass + 2.0);
  // About z through the tip: 2.5 + 3 (0.4^2 + 0.2^2); about y: 2 + 3 x 0.4^2; about x: 1 + 3 x 0.2^2.
  EXPECT_NEAR(ba.shape_tip_inertia(2, 2), 2.5 + 3.0 * (0.16 + 0.04), 1e-12);
  EXPECT_NEAR(ba.shape_tip_inertia(1, 1), 2.0 + 3.0 * 0.16, 1e-12);
  EXPECT_NEAR(ba.shape_tip_inertia(0, 0), 1.0 + 3.0 * 0.04, 1e-12);
  EXPECT_NEAR(ba.shape_tip_inertia(0, 1), -3.0 * 0.4 * 0.2, 1e-12);
  // Beam b, clamped to the welded body, carries the hand beyond its joint as a mass.
  EXPECT_EQ(m.bodies[b].shapes, BendingShapes::Clamped);
  EXPECT_DOUBLE_EQ(m.bodies[b].shape_tip_mass, 2.0);
  EXPECT_TRUE(m.bodies[b].shape_tip_inertia.isZero(0.0));
  // A given shape tip body replaces what the model holds there; other families carry none of it.
  BeamProperties given = test_beam(BendingShapes::Fitted, 2);
  given.shape_tip_mass = 1.5;
  const int c = add_beam(m, "c", FrameRef{b, kL}, JointType::Fixed, Vec3::UnitZ(), given);
  add_rigid_body(m, "c_tip", FrameRef{c, kL}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{9.0, Vec3::Zero(), Mat3::Identity()});
  const int d = add_beam(m, "d", FrameRef{b, kL}, JointType::Fixed, Vec3::UnitZ(), test_beam(BendingShapes::Clamped, 2));
  add_rigid_body(m, "d_tip", FrameRef{d, kL}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{9.0, Vec3::Zero(), Mat3::Identity()});
  finalize(m);
  EXPECT_DOUBLE_EQ(m.bodies[c].shape_tip_mass, 1.5);
  EXPECT_TRUE(m.bodies[c].shape_tip_inertia.isApprox(Mat3::Identity()));
  EXPECT_DOUBLE_EQ(m.bodies[d].shape_tip_mass, 0.0);
}

// A tip body beyond the shapes' range (a light boom holding a station-sized
// payload) is capped there: the shapes have long stopped changing, and the
// dynamics still carry the whole payload.
TEST(FittedShapes, CapAHeavyTipBody) {
  Model m = grounded();
  const int a = add_beam(m, "a", FrameRef{0}, JointType::Revolute, Vec3::UnitZ(), test_beam(BendingShapes::Fitted, 2));
  add_rigid_body(m, "station", FrameRef{a, kL}, JointType::Fixed, Vec3::UnitZ(),
                 RigidProperties{1e9, Vec3::Zero(), Mat3::Identity() * 1e12});
  finalize(m);
  EXPECT_DOUBLE_EQ(m.bodies[a].shape_tip_mass, kMaxTipBodyRatio * kMass);
  EXPECT_NEAR(m.bodies[a].shape_tip_inertia.maxCoeff(), kMaxTipBodyRatio * kMass * kL * kL, 1e-6);
  EXPECT_NO_THROW(elastic_modes(m, neutral_configuration(m)));
}
