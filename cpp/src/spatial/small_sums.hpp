// Sums of a handful of terms (a beam's few modes): plain loops that keep their
// sums in registers. Eigen's dots of runtime size cost more than their terms here.
#pragma once

#include <array>
#include <cstddef>

namespace postcapture::detail {

// sum_p a_p x_c[p] for each of the C vectors x_c, their sums in flight together.
template <std::size_t C>
[[gnu::always_inline]] inline
std::array<double, C> dots(const double* __restrict a, const std::array<const double*, C>& x, int n) {
  std::array<double, C> sum{};
  for (int p = 0; p < n; ++p)
    for (std::size_t c = 0; c < C; ++c) sum[c] += a[p] * x[c][p];
  return sum;
}

[[gnu::always_inline]] inline
double dot(const double* __restrict a, const double* __restrict b, int n) { return dots<1>(a, {b}, n)[0]; }

// a . b of two contiguous vectors (Eigen vectors or segments) of a's size.
template <class A, class B>
double dot(const A& a, const B& b) {
  return dot(a.data(), b.data(), static_cast<int>(a.size()));
}

}  // namespace postcapture::detail
