#include "foreshortening.hpp"

#include <algorithm>
#include <array>

namespace postcapture::detail {

namespace {

// Per pair of modes of one plane (at most 2 x 12^2).
using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 288, 1>;
using PairModes = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 288, 24>;

// The sums have a handful of terms each: plain loops that keep their sums in
// registers. (Eigen's expressions of runtime size, and sums accumulated in
// memory just zeroed, cost several times the arithmetic here.)

// A bending plane: its modes offset ... offset + size - 1, and its pairs (i, j)
// at base + i * size + j (ForeshorteningIntegrals::pairs).
struct Plane {
  int offset, size, base;
};
std::array<Plane, 2> planes(int ny, int nb) { return {{{0, ny, 0}, {ny, nb - ny, ny * ny}}}; }

double dot(const double* __restrict a, const double* __restrict b, int n) {
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += a[k] * b[k];
  return sum;
}

// Column `col` of a matrix with n rows.
const double* column(const MatX& m, int col) { return m.data() + static_cast<Eigen::Index>(col) * m.rows(); }

// y = sum over c < count of a_c times column c of cols (np rows each): the first
// term written, the rest added (a sum built on memory just zeroed waits on it).
void combine_columns(const double* __restrict cols, int count, const double* __restrict a, int np,
                     double* __restrict y) {
  if (count == 0) {
    std::fill(y, y + np, 0.0);
    return;
  }
  for (int p = 0; p < np; ++p) y[p] = cols[p] * a[0];
  for (int c = 1; c < count; ++c)
    for (int p = 0; p < np; ++p) y[p] += cols[static_cast<Eigen::Index>(c) * np + p] * a[c];
}

// sum m H_p w_y and sum m H_p w_z per pair, w the deflection of amplitudes a.
void deflection_pairs(const ForeshorteningIntegrals& f, int ny, const BendingVector& a, PairVector& y,
                      PairVector& z) {
  const int np = static_cast<int>(f.pairs.size()), nb = static_cast<int>(a.size());
  y.resize(np);
  z.resize(np);
  combine_columns(f.hphi.data(), ny, a.data(), np, y.data());
  combine_columns(column(f.hphi, ny), nb - ny, a.data() + ny, np, z.data());
}

// out_l = scale * sum_p hphi_pl x_p.
void hphi_transpose_times(const ForeshorteningIntegrals& f, double scale, const PairVector& x, BendingVector& out) {
  const int nb = static_cast<int>(f.hphi.cols()), np = static_cast<int>(x.size());
  out.resize(nb);
  for (int l = 0; l < nb; ++l) out[l] = scale * dot(column(f.hphi, l), x.data(), np);
}

// (a_y . b_y, a_z . b_z) of two bending vectors.
Eigen::Vector2d plane_dots(int ny, const BendingVector& a, const BendingVector& b) {
  const int nb = static_cast<int>(a.size());
  return {dot(a.data(), b.data(), ny), dot(a.data() + ny, b.data() + ny, nb - ny)};
}

// Entry (i, first + c) of out, for the bending modes i: sum over the pairs
// p = (i, j) of x_c[p] e_j.
template <std::size_t C>
void contract_rows(const std::array<Plane, 2>& ps, const std::array<const double*, C>& x, const BendingVector& e,
                   int first, BendingMoments& out) {
  for (const Plane& pl : ps)
    for (int i = 0; i < pl.size; ++i) {
      const int p0 = pl.base + i * pl.size;
      const double* ep = e.data() + pl.offset;
      std::array<double, C> sum{};
      for (int j = 0; j < pl.size; ++j)
        for (std::size_t c = 0; c < C; ++c) sum[c] += x[c][p0 + j] * ep[j];
      for (std::size_t c = 0; c < C; ++c) out(pl.offset + i, first + static_cast<int>(c)) = sum[c];
    }
}

}  // namespace

void foreshortening_moments(const ForeshorteningIntegrals& f, int ny, const BendingVector& e,
                            const BendingVector* e_dot, ForeshorteningMoments& s, ForeshorteningRateMoments* r) {
  const int np = static_cast<int>(f.pairs.size()), nb = static_cast<int>(e.size());
  const std::array<Plane, 2> ps = planes(ny, nb);
  // Y_pk = sum_l (sum m H_p H_q) e_l over the pairs q = (k, l): every sum that is
  // quadratic in the pairs is a contraction of Y, since hh is symmetric and the
  // pairs come in both orders (hh_p(k,l) = hh_p(l,k) = hh_(k,l)p).
  PairModes y(np, nb);
  for (const Plane& b : ps)
    for (int k = 0; k < b.size; ++k)
      combine_columns(column(f.hh, b.base + k * b.size), b.size, e.data() + b.offset, np,
                      y.data() + static_cast<Eigen::Index>(b.offset + k) * np);
  // Per pair p = (i, j): e_i e_j, and its contractions with the integrals.
  PairVector ee(np), hh_ee(np), wy, wz;
  for (int p = 0; p < np; ++p) ee[p] = e[f.pairs[p][0]] * e[f.pairs[p][1]];
  combine_columns(y.data(), nb, e.data(), np, hh_ee.data());  // sum_q hh_pq ee_q = sum_k Y_pk e_k
  deflection_pairs(f, ny, e, wy, wz);
  s.u = -0.5 * dot(f.h.data(), ee.data(), np);
  s.ux = -0.5 * dot(f.xh.data(), ee.data(), np);
  s.uu = 0.25 * dot(ee.data(), hh_ee.data(), np);
  hphi_transpose_times(f, -0.5, ee, s.phi_u);
  s.uw = plane_dots(ny, s.phi_u, e);
  // sum m g_i (1, x + u, w_y, w_z): sum m H_p (1, x, w_y, w_z) and -1/2 sum m H_p
  // H_q e_k e_l (q = (k, l)) over the pairs p = (i, j), times e_j.
  PairVector xu(np);
  for (int p = 0; p < np; ++p) xu[p] = f.xh[p] - 0.5 * hh_ee[p];
  s.g.resize(nb, 4);
  contract_rows<4>(ps, {f.h.data(), xu.data(), wy.data(), wz.data()}, e, 0, s.g);
  // sum m g_i g_k = sum of (sum m H_p H_q) e_j e_l over p = (i, j), q = (k, l):
  // the rows p = (i, j) of Y's column k times e_j.
  s.gg.resize(nb, nb);
  for (int k = 0; k < nb; ++k)
    for (const Plane& a : ps)
      for (int i = 0; i < a.size; ++i)
        s.gg(a.offset + i, k) =
            dot(y.data() + static_cast<Eigen::Index>(k) * np + a.base + i * a.size, e.data() + a.offset, a.size);
  if (!r) return;
  // H is symmetric and the pairs come in both orders, so sum_p H_p e_i e_dot_j is
  // g . e_dot: u_dot = -sum_p H_p (e e_dot)_p and u_b = -sum_p H_p (e_dot e_dot)_p.
  const BendingVector& ed = *e_dot;
  PairVector eed(np), edd(np), wy_dot, wz_dot;
  for (int p = 0; p < np; ++p) {
    eed[p] = e[f.pairs[p][0]] * ed[f.pairs[p][1]];
    edd[p] = ed[f.pairs[p][0]] * ed[f.pairs[p][1]];
  }
  deflection_pairs(f, ny, ed, wy_dot, wz_dot);
  r->ud = -dot(f.h.data(), eed.data(), np);
  r->ud_xu = -dot(f.xh.data(), eed.data(), np) + 0.5 * dot(eed.data(), hh_ee.data(), np);
  r->ud_w = {-dot(eed.data(), wy.data(), np), -dot(eed.data(), wz.data(), np)};
  r->u_wd = plane_dots(ny, s.phi_u, ed);
  r->ub = -dot(f.h.data(), edd.data(), np);
  r->ub_w = {-dot(edd.data(), wy.data(), np), -dot(edd.data(), wz.data(), np)};
  hphi_transpose_times(f, -1.0, eed, r->phi_ud);
  // sum m g_i (u_dot, w_y_dot, w_z_dot, u_b): the rates' deflections as in s.g; the
  // rest -sum_j (sum_q hh_(i,j)q x_q) e_j = -sum_q x_q Y_qi for x = e e_dot, e_dot e_dot.
  r->g.resize(nb, 4);
  contract_rows<2>(ps, {wy_dot.data(), wz_dot.data()}, e, 1, r->g);
  for (int i = 0; i < nb; ++i) {
    const double* yi = y.data() + static_cast<Eigen::Index>(i) * np;
    r->g(i, 0) = -dot(yi, eed.data(), np);
    r->g(i, 3) = -dot(yi, edd.data(), np);
  }
}

}  // namespace postcapture::detail
