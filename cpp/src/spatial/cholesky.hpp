// Cholesky factorization of small symmetric positive definite matrices and the
// triangular solves with the factor. Plain loops: at the sizes of these models
// (n ~ 1-40) Eigen's blocked LLT and triangular solvers spend more in dispatch
// than in arithmetic, and the rows of one column here are independent (the
// up-looking and right-looking orders measured slower).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace postcapture::detail {

// The lower factor L of a (lower triangle read) into l, with 1/L_jj on its
// diagonal: multiplications in place of all but n divisions. False if a is not
// positive definite.
template <class A, class L>
bool factor_spd(const A& a, L& l) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / std::sqrt(d);
    l(j, j) = inv;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s * inv;
    }
  }
  return true;
}

// x <- L^-1 x.
template <class L, class X>
void forward_substitute(const L& l, X&& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    for (Eigen::Index k = 0; k < i; ++k) x[i] -= l(i, k) * x[k];
    x[i] *= l(i, i);
  }
}

// x <- L^-T x.
template <class L, class X>
void backward_substitute(const L& l, X&& x) {
  for (Eigen::Index i = x.size(); i-- > 0;) {
    for (Eigen::Index k = i + 1; k < x.size(); ++k) x[i] -= l(k, i) * x[k];
    x[i] *= l(i, i);
  }
}

}  // namespace postcapture::detail
