#include "postcapture/beam_modes.hpp"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace postcapture {

namespace {

double solve_cantilever_beta(int k) {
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

// What a clamped-free mode's shape needs besides the station: its root beta L,
// the coefficients s and 1 - s, and the tip value that normalizes it.
struct ModeConstants {
  double b, s, one_minus_s, tip;
};

// phi(u) = cosh u - cos u - s (sinh u - sin u) and its first two derivatives in
// u. For large b, s -> 1 and cosh - s sinh cancels catastrophically; written with
// 1 - s and exp(-u), which are exact.
ModeValue unit_shape(const ModeConstants& c, double u) {
  const double em = std::exp(-u), ch = std::cosh(u), sh = std::sinh(u);
  const double cs = std::cos(u), sn = std::sin(u);
  return ModeValue{em + c.one_minus_s * sh - cs + c.s * sn, -em + c.one_minus_s * ch + sn + c.s * cs,
                   em + c.one_minus_s * sh + cs - c.s * sn};
}

ModeConstants mode_constants(int k) {
  ModeConstants c;
  c.b = solve_cantilever_beta(k);
  const double den = std::cosh(c.b) + std::cos(c.b);
  c.s = (std::sinh(c.b) - std::sin(c.b)) / den;
  c.one_minus_s = (std::exp(-c.b) + std::cos(c.b) + std::sin(c.b)) / den;
  c.tip = unit_shape(c, c.b).w;
  return c;
}

// The constants of the first modes, computed once: finalizing a model evaluates
// the modes at every Gauss point of every station's rule.
constexpr int kTabulatedModes = 16;
const ModeConstants& constants_of_mode(int k) {
  static const auto table = [] {
    std::array<ModeConstants, kTabulatedModes + 1> t{};
    for (int i = 1; i <= kTabulatedModes; ++i) t[i] = mode_constants(i);
    return t;
  }();
  thread_local ModeConstants other;
  if (k <= kTabulatedModes) return table[k];
  other = mode_constants(k);
  return other;
}

}  // namespace

double cantilever_beta(int k) {
  if (k < 1) throw std::invalid_argument("cantilever_beta: mode number must be >= 1");
  return constants_of_mode(k).b;
}

ModeValue bending_mode(int k, double x, double length) {
  if (k < 1) throw std::invalid_argument("bending_mode: mode number must be >= 1");
  const ModeConstants& c = constants_of_mode(k);
  const double bl = c.b / length;
  const ModeValue m = unit_shape(c, bl * x);
  return ModeValue{m.w / c.tip, bl * m.dw / c.tip, bl * bl * m.d2w / c.tip};
}

ModeValue torsion_mode(int k, double x, double length) {
  if (k < 1) throw std::invalid_argument("torsion_mode: mode number must be >= 1");
  const double a = (2.0 * k - 1.0) * M_PI / (2.0 * length);
  const double sign = (k % 2 == 1) ? 1.0 : -1.0;  // sin((2k-1) pi/2) = (-1)^(k+1)
  return {sign * std::sin(a * x), sign * a * std::cos(a * x), -sign * a * a * std::sin(a * x)};
}

namespace {

// The n-point rule on [-1, 1]: nodes x_i and the denominators (1 - x_i^2) P_n'(x_i)^2
// of its weights, by Newton on the Legendre polynomial.
struct UnitRule {
  Eigen::VectorXd x, denominator;
};

UnitRule unit_rule(int n) {
  UnitRule r{Eigen::VectorXd(n), Eigen::VectorXd(n)};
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
    r.x[i] = x;
    r.denominator[i] = (1.0 - x * x) * dp * dp;
  }
  return r;
}

}  // namespace

void gauss_legendre(int n, double a, double b, Eigen::VectorXd& nodes, Eigen::VectorXd& weights) {
  // Remembered per thread by n: finalizing a beam uses one rule per Gauss station.
  thread_local std::map<int, UnitRule> rules;
  auto it = rules.find(n);
  if (it == rules.end()) it = rules.emplace(n, unit_rule(n)).first;
  const UnitRule& r = it->second;
  nodes.resize(n);
  weights.resize(n);
  for (int i = 0; i < n; ++i) {
    nodes[i] = 0.5 * (b - a) * r.x[i] + 0.5 * (b + a);
    weights[i] = (b - a) / r.denominator[i];
  }
}

}  // namespace postcapture
