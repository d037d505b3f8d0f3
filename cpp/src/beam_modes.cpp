#include "postcapture/beam_modes.hpp"

#include <cmath>
#include <stdexcept>

namespace postcapture {

double cantilever_beta(int k) {
  if (k < 1) throw std::invalid_argument("cantilever_beta: mode number must be >= 1");
  // Newton on f(b) = cos b cosh b + 1 from the asymptotic root (2k-1) pi / 2.
  double b = k == 1 ? 1.875 : (2.0 * k - 1.0) * M_PI / 2.0;
  for (int it = 0; it < 50; ++it) {
    // Scaled by 1/cosh(b) to stay well conditioned for large b.
    const double f = std::cos(b) + 1.0 / std::cosh(b);
    const double df = -std::sin(b) - std::tanh(b) / std::cosh(b);
    const double step = f / df;
    b -= step;
    if (std::abs(step) < 1e-15 * b) break;
  }
  return b;
}

ModeValue bending_mode(int k, double x, double length) {
  const double b = cantilever_beta(k);
  // phi(u) = cosh u - cos u - s (sinh u - sin u). For large b, s -> 1 and cosh - s sinh
  // cancels catastrophically; rewrite with 1 - s and exp(-u), which are exact.
  const double den = std::cosh(b) + std::cos(b);
  const double s = (std::sinh(b) - std::sin(b)) / den;
  const double one_minus_s = (std::exp(-b) + std::cos(b) + std::sin(b)) / den;
  const double bl = b / length;
  auto shape = [&](double u) {
    const double em = std::exp(-u), ch = std::cosh(u), sh = std::sinh(u);
    const double c = std::cos(u), sn = std::sin(u);
    return ModeValue{em + one_minus_s * sh - c + s * sn,
                     bl * (-em + one_minus_s * ch + sn + s * c),
                     bl * bl * (em + one_minus_s * sh + c - s * sn)};
  };
  const double tip = shape(b).w;
  ModeValue m = shape(bl * x);
  m.w /= tip;
  m.dw /= tip;
  m.d2w /= tip;
  return m;
}

ModeValue torsion_mode(int k, double x, double length) {
  if (k < 1) throw std::invalid_argument("torsion_mode: mode number must be >= 1");
  const double a = (2.0 * k - 1.0) * M_PI / (2.0 * length);
  const double sign = (k % 2 == 1) ? 1.0 : -1.0;  // sin((2k-1) pi/2) = (-1)^(k+1)
  return {sign * std::sin(a * x), sign * a * std::cos(a * x), -sign * a * a * std::sin(a * x)};
}

void gauss_legendre(int n, double a, double b, Eigen::VectorXd& nodes, Eigen::VectorXd& weights) {
  nodes.resize(n);
  weights.resize(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int j = 2; j <= n; ++j) {
        const double p2 = ((2.0 * j - 1.0) * x * p1 - (j - 1.0) * p0) / j;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) { p1 = x; p0 = 1.0; }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    nodes[i] = 0.5 * (b - a) * x + 0.5 * (b + a);
    weights[i] = (b - a) / ((1.0 - x * x) * dp * dp);
  }
}

}  // namespace postcapture
