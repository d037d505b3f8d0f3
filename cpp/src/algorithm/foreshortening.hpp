// The foreshortening's share of a beam's mass moments, from the polynomial sums
// of ForeshorteningIntegrals at the bending amplitudes e and rates e_dot (y modes,
// then z modes). They are the sums over the Gauss points of the foreshortening u,
// its rate u_dot = -g . e_dot, its bias u_b = -e_dot^T H e_dot and g = H e
// (beam_points), at a cost that does not grow with the points.
#pragma once

#include "multibody/station.hpp"

namespace postcapture::detail {

using BendingVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 24, 1>;
using BendingMoments = Eigen::Matrix<double, Eigen::Dynamic, 4, 0, 24, 4>;
using BendingMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 24, 24>;

// Sums over the points of m times: u, u x, u u, u (w_y, w_z); phi_l u per bending
// mode l; g (1, x + u, w_y, w_z) (a row per mode) and g g^T.
struct ForeshorteningMoments {
  double u = 0.0, ux = 0.0, uu = 0.0;
  Eigen::Vector2d uw;
  BendingVector phi_u;
  BendingMoments g;
  BendingMatrix gg;
};

// Sums over the points of m times: u_dot, u_dot (x + u), u_dot (w_y, w_z),
// u (w_y_dot, w_z_dot), u_b, u_b (w_y, w_z); phi_l u_dot; g (u_dot, w_y_dot,
// w_z_dot, u_b).
struct ForeshorteningRateMoments {
  double ud = 0.0, ud_xu = 0.0, ub = 0.0;
  Eigen::Vector2d ud_w, u_wd, ub_w;
  BendingVector phi_ud;
  BendingMoments g;
};

// The position sums at amplitudes e into *s and, given rates e_dot, the rate sums
// into *r (both or neither); ny: the number of y modes (the first entries of e).
void foreshortening_moments(const ForeshorteningIntegrals& f, int ny, const BendingVector& e,
                            const BendingVector* e_dot, ForeshorteningMoments& s, ForeshorteningRateMoments* r);

}  // namespace postcapture::detail
