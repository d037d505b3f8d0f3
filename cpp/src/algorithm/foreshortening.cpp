#include "algorithm/foreshortening.hpp"

#include <algorithm>
#include <array>
#include <utility>

#include "spatial/small_sums.hpp"

namespace postcapture::detail {

namespace {

// Per pair of modes of one plane, i <= j (at most 2 x 12 x 13 / 2).
constexpr int kMaxPairs = 156;
using PairVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPairs, 1>;
using PairModes = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxPairs, 24>;

// The sums have a handful of terms each: plain loops that keep their sums in
// registers. (Eigen's expressions of runtime size, and sums accumulated in
// memory just zeroed, cost several times the arithmetic here.) The helpers are
// inlined into each instance of moments() below, whose sizes then fold into
// their loops.

// A bending plane: its modes offset ... offset + size - 1, and its ordered pairs
// (i, j) at ForeshorteningIntegrals::pair_of[block + i * size + j].
struct Plane {
  int offset, size, block;
};
[[gnu::always_inline]] inline
std::array<Plane, 2> planes(int ny, int nb) { return {{{0, ny, 0}, {ny, nb - ny, ny * ny}}}; }

// Column `col` of a column-major matrix.
template <class M>
[[gnu::always_inline]] inline
const double* column(const M& m, int col) {
  return m.data() + static_cast<Eigen::Index>(col) * m.rows();
}

// y = sum over c < count of a_c times the column cols(c) (np entries): the first
// term written, the rest added (a sum built on memory just zeroed waits on it).
template <class Columns>
[[gnu::always_inline]] inline
void combine(Columns cols, int count, const double* __restrict a, int np, double* __restrict y) {
  if (count == 0) {
    std::fill(y, y + np, 0.0);
    return;
  }
  const double* __restrict first = cols(0);
  for (int p = 0; p < np; ++p) y[p] = first[p] * a[0];
  for (int c = 1; c < count; ++c) {
    const double* __restrict x = cols(c);
    for (int p = 0; p < np; ++p) y[p] += x[p] * a[c];
  }
}

// Consecutive columns of m from `first`.
template <class M>
[[gnu::always_inline]] inline
auto columns_from(const M& m, int first) {
  return [&m, first](int c) { return column(m, first + c); };
}

// The symmetrized products of a and b per pair p = (i, j): a_i b_j + a_j b_i, and
// a_i b_i for i = j, so that sum over the ordered pairs of x_ij a_i b_j is
// sum_p x_p (a b)_p for any symmetric x.
[[gnu::always_inline]] inline
void pair_products(const ForeshorteningIntegrals& f, int np, const BendingVector& a, const BendingVector& b,
                   PairVector& out) {
  out.resize(np);
  for (int p = 0; p < np; ++p) {
    const int i = f.pairs[p][0], j = f.pairs[p][1];
    out[p] = i == j ? a[i] * b[i] : a[i] * b[j] + a[j] * b[i];
  }
}

// sum m H_p w_y and sum m H_p w_z per pair, w the deflection of amplitudes a.
[[gnu::always_inline]] inline
void deflection_pairs(const ForeshorteningIntegrals& f, int np, int ny, int nb, const BendingVector& a, PairVector& y,
                      PairVector& z) {
  y.resize(np);
  z.resize(np);
  combine(columns_from(f.moments, 2), ny, a.data(), np, y.data());
  combine(columns_from(f.moments, 2 + ny), nb - ny, a.data() + ny, np, z.data());
}

// (a_y . b_y, a_z . b_z) of two bending vectors.
[[gnu::always_inline]] inline
Eigen::Vector2d plane_dots(int ny, int nb, const BendingVector& a, const BendingVector& b) {
  return {dot(a.data(), b.data(), ny), dot(a.data() + ny, b.data() + ny, nb - ny)};
}

// Entry (i, first + c) of out, for the bending modes i: sum over the modes j of
// i's plane of x_c[(i, j)] e_j.
template <std::size_t C>
[[gnu::always_inline]] inline
void contract_rows(const ForeshorteningIntegrals& f, const std::array<Plane, 2>& ps,
                   const std::array<const double*, C>& x, const BendingVector& e, int first, BendingMoments& out) {
  for (const Plane& pl : ps)
    for (int i = 0; i < pl.size; ++i) {
      const int* pair = f.pair_of.data() + pl.block + i * pl.size;
      const double* ep = e.data() + pl.offset;
      std::array<double, C> sum{};
      for (int j = 0; j < pl.size; ++j)
        for (std::size_t c = 0; c < C; ++c) sum[c] += x[c][pair[j]] * ep[j];
      for (std::size_t c = 0; c < C; ++c) out(pl.offset + i, first + static_cast<int>(c)) = sum[c];
    }
}

// The sums for NY y modes and NZ z modes, or (-1) the sizes ny_given, nz_given:
// with the sizes known, the compiler unrolls the loops of a few terms each.
template <int NY, int NZ>
void moments(const ForeshorteningIntegrals& f, int ny_given, int nz_given, const BendingVector& e,
             const BendingVector* e_dot, ForeshorteningMoments& s, ForeshorteningRateMoments* r) {
  const int ny = NY < 0 ? ny_given : NY, nz = NZ < 0 ? nz_given : NZ, nb = ny + nz;
  const int np = ny * (ny + 1) / 2 + nz * (nz + 1) / 2;
  const std::array<Plane, 2> ps = planes(ny, nb);
  // Y_pk = sum_l (sum m H_p H_q) e_l over q = (k, l): every sum that is quadratic
  // in the pairs is a contraction of Y (hh is symmetric, and so is H_q in k, l).
  PairModes y(np, nb);
  for (int k = 0; k < 2; ++k) {
    const Plane& b = ps[static_cast<std::size_t>(k)];
    combine(columns_from(f.hh[static_cast<std::size_t>(k)], 0), b.size, e.data() + b.offset, np * b.size,
            y.data() + static_cast<Eigen::Index>(b.offset) * np);
  }
  // Per pair: e_i e_j (symmetrized), and its contractions with the integrals.
  PairVector ee, hh_ee(np), wy, wz;
  pair_products(f, np, e, e, ee);
  combine(columns_from(y, 0), nb, e.data(), np, hh_ee.data());  // sum_q hh_pq ee_q = sum_k Y_pk e_k
  deflection_pairs(f, np, ny, nb, e, wy, wz);
  // sum m g_i (1, x + u, w_y, w_z): sum m H_p (1, x, w_y, w_z) and -1/2 sum m H_p
  // H_q e_k e_l (q = (k, l)) over the pairs p = (i, j), times e_j.
  PairVector xu(np);
  for (int p = 0; p < np; ++p) xu[p] = f.moments(p, 1) - 0.5 * hh_ee[p];
  s.g.resize(nb, 4);
  contract_rows<4>(f, ps, {column(f.moments, 0), xu.data(), wy.data(), wz.data()}, e, 0, s.g);
  // sum m g_i g_k = sum of (sum m H_p H_q) e_j e_l over p = (i, j), q = (k, l):
  // Y's column k at the pairs (i, j) times e_j; symmetric.
  s.gg.resize(nb, nb);
  for (const Plane& a : ps)
    for (int i = 0; i < a.size; ++i) {
      const int row = a.offset + i;
      const int* pair = f.pair_of.data() + a.block + i * a.size;
      const double* ep = e.data() + a.offset;
      for (int k = row; k < nb; ++k) {
        const double* yk = column(y, k);
        double sum = 0.0;
        for (int j = 0; j < a.size; ++j) sum += yk[pair[j]] * ep[j];
        s.gg(row, k) = s.gg(k, row) = sum;
      }
    }
  s.uu = 0.25 * dot(ee.data(), hh_ee.data(), np);
  s.phi_u.resize(nb);
  if (!r) {
    s.u = -0.5 * dot(column(f.moments, 0), ee.data(), np);
    s.ux = -0.5 * dot(column(f.moments, 1), ee.data(), np);
    for (int l = 0; l < nb; ++l) s.phi_u[l] = -0.5 * dot(column(f.moments, 2 + l), ee.data(), np);
    s.uw = plane_dots(ny, nb, s.phi_u, e);
    return;
  }
  // H is symmetric, so sum_p H_p e_i e_dot_j is g . e_dot: u_dot = -sum_p H_p (e
  // e_dot)_p and u_b = -sum_p H_p (e_dot e_dot)_p.
  const BendingVector& ed = *e_dot;
  PairVector eed, edd, wy_dot, wz_dot;
  pair_products(f, np, e, ed, eed);
  pair_products(f, np, ed, ed, edd);
  // The moments' sums against ee, eed and edd together.
  const std::array<const double*, 3> x{ee.data(), eed.data(), edd.data()};
  const std::array<double, 3> h = dots<3>(column(f.moments, 0), x, np), xh = dots<3>(column(f.moments, 1), x, np);
  s.u = -0.5 * h[0];
  s.ux = -0.5 * xh[0];
  r->ud = -h[1];
  r->ub = -h[2];
  r->phi_ud.resize(nb);
  for (int l = 0; l < nb; ++l) {
    const std::array<double, 3> m = dots<3>(column(f.moments, 2 + l), x, np);
    s.phi_u[l] = -0.5 * m[0];
    r->phi_ud[l] = -m[1];
  }
  s.uw = plane_dots(ny, nb, s.phi_u, e);
  r->ud_xu = -xh[1] + 0.5 * dot(eed.data(), hh_ee.data(), np);
  const std::array<const double*, 2> rates{eed.data(), edd.data()};
  const std::array<double, 2> dy = dots<2>(wy.data(), rates, np), dz = dots<2>(wz.data(), rates, np);
  r->ud_w = {-dy[0], -dz[0]};
  r->ub_w = {-dy[1], -dz[1]};
  r->u_wd = plane_dots(ny, nb, s.phi_u, ed);
  // sum m g_i (u_dot, w_y_dot, w_z_dot, u_b): the rates' deflections as in s.g; the
  // rest -sum_j (sum_q hh_(i,j)q x_q) e_j = -sum_q x_q Y_qi for x = e e_dot, e_dot e_dot.
  deflection_pairs(f, np, ny, nb, ed, wy_dot, wz_dot);
  r->g.resize(nb, 4);
  contract_rows<2>(f, ps, {wy_dot.data(), wz_dot.data()}, e, 1, r->g);
  for (int i = 0; i < nb; ++i) {
    const std::array<double, 2> g = dots<2>(column(y, i), rates, np);
    r->g(i, 0) = -g[0];
    r->g(i, 3) = -g[1];
  }
}

using Moments = void (*)(const ForeshorteningIntegrals&, int, int, const BendingVector&, const BendingVector*,
                         ForeshorteningMoments&, ForeshorteningRateMoments*);
constexpr int kUnrolled = 4;  // modes per plane up to which the sizes are compiled in

// (0, 0), no bending modes, has nothing to unroll.
template <int NY, int NZ>
constexpr Moments unrolled() {
  if constexpr (NY == 0 && NZ == 0) return &moments<-1, -1>;
  else return &moments<NY, NZ>;
}
template <int NY, std::size_t... NZ>
constexpr std::array<Moments, sizeof...(NZ)> unrolled_row(std::index_sequence<NZ...>) {
  return {unrolled<NY, static_cast<int>(NZ)>()...};
}
template <std::size_t... NY>
constexpr auto unrolled_table(std::index_sequence<NY...>) {
  return std::array{unrolled_row<static_cast<int>(NY)>(std::make_index_sequence<kUnrolled + 1>())...};
}
constexpr auto kMoments = unrolled_table(std::make_index_sequence<kUnrolled + 1>());

}  // namespace

void foreshortening_moments(const ForeshorteningIntegrals& f, int ny, const BendingVector& e,
                            const BendingVector* e_dot, ForeshorteningMoments& s, ForeshorteningRateMoments* r) {
  const int nz = static_cast<int>(e.size()) - ny;
  if (ny <= kUnrolled && nz <= kUnrolled)
    return kMoments[static_cast<std::size_t>(ny)][static_cast<std::size_t>(nz)](f, ny, nz, e, e_dot, s, r);
  moments<-1, -1>(f, ny, nz, e, e_dot, s, r);
}

}  // namespace postcapture::detail
