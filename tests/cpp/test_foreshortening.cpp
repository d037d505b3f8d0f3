// The foreshortening's mass moments from the precomputed polynomial sums against
// the same sums taken point by point over the Gauss points (beam_points' u, its
// rate and bias, g = H e, the deflections and their rates), at random amplitudes
// and rates, for both families of bending shapes and unequal planes.
#include <gtest/gtest.h>

#include <random>
#include <tuple>

#include "multibody/elements.hpp"
#include "algorithm/foreshortening.hpp"

using namespace postcapture;
using namespace postcapture::detail;

namespace {

struct Case {
  int modes_y, modes_z;
  BendingShapes shapes;
};

class Foreshortening : public ::testing::TestWithParam<Case> {};

TEST_P(Foreshortening, PolynomialSumsEqualThePointSums) {
  const Case c = GetParam();
  Model m;
  add_root(m, "base", JointType::Fixed, RigidProperties{100.0, Vec3::Zero(), Mat3::Identity()});
  BeamProperties beam;
  beam.length = 2.5;
  beam.mass = 12.0;
  beam.ei_y = 300.0;
  beam.ei_z = 400.0;
  beam.modes_y = c.modes_y;
  beam.modes_z = c.modes_z;
  beam.bending_shapes = c.shapes;
  add_beam(m, "beam", FrameRef{0, 0.0, Vec3::Zero(), Mat3::Identity()}, JointType::Revolute, Vec3::UnitZ(), beam);
  finalize(m);
  const Body& b = m.bodies[1];
  const BeamDiscretization& d = m.beams[1];
  const int ny = c.modes_y, nb = c.modes_y + c.modes_z;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 5; ++trial) {
    VecX q = neutral_configuration(m), v = VecX::Zero(m.nv);
    for (int k = 0; k < nb; ++k) {
      q[b.idx_modes_q + k] = u(rng);
      v[b.idx_modes_v + k] = u(rng);
    }
    BeamPoints p;
    beam_points(b, d, q, v, true, p);
    ASSERT_TRUE(p.foreshortened);
    const BendingVector e = q.segment(b.idx_modes_q, nb), ed = v.segment(b.idx_modes_v, nb);
    ForeshorteningMoments s;
    ForeshorteningRateMoments r;
    foreshortening_moments(d.foreshortening, ny, e, &ed, s, &r);
    // The point sums; phi: the bending shapes, y modes then z modes.
    const VecX& w = d.mass;
    MatX phi(d.station.size(), nb);
    phi << d.shape_y, d.shape_z;
    // Point k's bias u_b = -e_dot^T H_k e_dot per plane, H_k from row k of the slope products.
    VecX ub = VecX::Zero(d.station.size());
    for (Eigen::Index k = 0; k < ub.size(); ++k)
      for (const auto& [products, n, first] : {std::tuple<const MatX&, int, int>{d.slope_products_y, ny, 0},
                                               std::tuple<const MatX&, int, int>{d.slope_products_z, nb - ny, ny}}) {
        const MatX h = products.row(k).reshaped(n, n);  // column i n + j: entry (j, i); H_k is symmetric
        ub[k] -= ed.segment(first, n).dot(h * ed.segment(first, n));
      }
    const VecX mu = w.cwiseProduct(p.u), mud = w.cwiseProduct(p.u_rate), mub = w.cwiseProduct(ub);
    MatX moments(d.station.size(), 4), rates(d.station.size(), 4);
    moments << w, w.cwiseProduct(d.station) + mu, w.cwiseProduct(p.wy), w.cwiseProduct(p.wz);
    rates << mud, w.cwiseProduct(p.wy_rate), w.cwiseProduct(p.wz_rate), mub;
    const double scale = std::max(1.0, mu.cwiseAbs().sum());
    const double tol = 1e-13 * scale;
    EXPECT_NEAR(s.u, mu.sum(), tol);
    EXPECT_NEAR(s.ux, mu.dot(d.station), tol);
    EXPECT_NEAR(s.uu, mu.dot(p.u), tol);
    EXPECT_NEAR(s.uw[0], mu.dot(p.wy), tol);
    EXPECT_NEAR(s.uw[1], mu.dot(p.wz), tol);
    EXPECT_LT((s.phi_u - phi.transpose() * mu).cwiseAbs().maxCoeff(), tol);
    EXPECT_LT((s.g - p.g.transpose() * moments).cwiseAbs().maxCoeff(), tol);
    EXPECT_LT((s.gg - p.g.transpose() * w.asDiagonal() * p.g).cwiseAbs().maxCoeff(), tol);
    EXPECT_NEAR(r.ud, mud.sum(), tol);
    EXPECT_NEAR(r.ud_xu, mud.dot(d.station + p.u), tol);
    EXPECT_NEAR(r.ud_w[0], mud.dot(p.wy), tol);
    EXPECT_NEAR(r.ud_w[1], mud.dot(p.wz), tol);
    EXPECT_NEAR(r.u_wd[0], mu.dot(p.wy_rate), tol);
    EXPECT_NEAR(r.u_wd[1], mu.dot(p.wz_rate), tol);
    EXPECT_NEAR(r.ub, mub.sum(), tol);
    EXPECT_NEAR(r.ub_w[0], mub.dot(p.wy), tol);
    EXPECT_NEAR(r.ub_w[1], mub.dot(p.wz), tol);
    EXPECT_LT((r.phi_ud - phi.transpose() * mud).cwiseAbs().maxCoeff(), tol);
    EXPECT_LT((r.g - p.g.transpose() * rates).cwiseAbs().maxCoeff(), tol);
    // Not a vacuous match: the foreshortening is there.
    EXPECT_GT(std::abs(s.u), 1e-4);
    EXPECT_GT(std::abs(r.ub), 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(Planes, Foreshortening,
                         ::testing::Values(Case{0, 1, BendingShapes::Cantilever}, Case{2, 3, BendingShapes::Cantilever},
                                           Case{3, 1, BendingShapes::TipLoad}, Case{4, 4, BendingShapes::TipLoad},
                                           Case{6, 2, BendingShapes::Cantilever}, Case{5, 0, BendingShapes::TipLoad}),
                         [](const auto& info) {
                           const Case& c = info.param;
                           return std::to_string(c.modes_y) + "y" + std::to_string(c.modes_z) + "z" +
                                  (c.shapes == BendingShapes::TipLoad ? "TipLoad" : "Cantilever");
                         });

}  // namespace
