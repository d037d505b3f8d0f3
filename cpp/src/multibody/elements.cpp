#include "multibody/elements.hpp"

namespace postcapture::detail {

void beam_points(const Body& b, const BeamDiscretization& d, const VecX& q, const VecX& v, bool rates,
                 BeamPoints& p) {
  const BeamProperties& beam = b.beam;
  const int ny = beam.modes_y, nz = beam.modes_z, nt = beam.modes_torsion;
  const auto eta = q.segment(b.idx_modes_q, b.n_modes);
  const auto rate = v.segment(b.idx_modes_v, b.n_modes);
  p.foreshortened = beam.geometric_stiffening;
  p.wy = d.shape_y.lazyProduct(eta.head(ny));
  p.wz = d.shape_z.lazyProduct(eta.segment(ny, nz));
  if (rates || p.foreshortened) {
    p.wy_rate = d.shape_y.lazyProduct(rate.head(ny));
    p.wz_rate = d.shape_z.lazyProduct(rate.segment(ny, nz));
  }
  if (nt > 0 && beam.polar_inertia > 0.0) p.twist_rate = d.shape_t.lazyProduct(rate.tail(nt));
  if (!p.foreshortened) return;
  // Point k's u = -1/2 sum_ij H_k,ij eta_i eta_j per plane, H_k,ij (row k, column
  // i n + j of slope_products) = int_0^{x_k} phi_i' phi_j': g_k,i = sum_j H_k,ij eta_j,
  // u_dot = -g . eta_dot.
  const int nk = static_cast<int>(d.station.size());
  p.g.setZero(nk, ny + nz);
  auto plane = [&](const MatX& h, int n, int offset) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) p.g.col(offset + i) += h.col(i * n + j) * eta[offset + j];
  };
  plane(d.slope_products_y, ny, 0);
  plane(d.slope_products_z, nz, ny);
  p.u = -0.5 * p.g.lazyProduct(eta.head(ny + nz));
  p.u_rate = -p.g.lazyProduct(rate.head(ny + nz));
}

}  // namespace postcapture::detail
