#include "postcapture/multibody/beam_modes.hpp"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace postcapture {

namespace {

// The k-th root of cos(b) cosh(b) = sign (-1: clamped-free, +1: clamped-clamped,
// whose roots start past the trivial b = 0), by Newton from the asymptotic root.
double solve_beta(int k, double sign) {
  double b = sign < 0.0 ? (k == 1 ? 1.875 : (2.0 * k - 1.0) * M_PI / 2.0) : (2.0 * k + 1.0) * M_PI / 2.0;
  for (int it = 0; it < 50; ++it) {
    // Scaled by 1/cosh(b) to stay well conditioned for large b.
    const double f = std::cos(b) - sign / std::cosh(b);
    const double df = -std::sin(b) + sign * std::tanh(b) / std::cosh(b);
    const double step = f / df;
    b -= step;
    if (std::abs(step) < 1e-15 * b) break;
  }
  return b;
}

// What a mode's shape needs besides the station: its root beta L, the
// coefficients s and 1 - s, and the value that normalizes it.
struct ModeConstants {
  double b, s, one_minus_s, scale;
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

// Clamped-free: s = (sinh b - sin b) / (cosh b + cos b), scaled to a unit tip.
ModeConstants cantilever_constants(int k) {
  ModeConstants c;
  c.b = solve_beta(k, -1.0);
  const double den = std::cosh(c.b) + std::cos(c.b);
  c.s = (std::sinh(c.b) - std::sin(c.b)) / den;
  c.one_minus_s = (std::exp(-c.b) + std::cos(c.b) + std::sin(c.b)) / den;
  c.scale = unit_shape(c, c.b).w;
  return c;
}

// Clamped-clamped: s = (cosh b - cos b) / (sinh b - sin b); phi then has a unit
// mean square over the span as it stands.
ModeConstants clamped_clamped_constants(int k) {
  ModeConstants c;
  c.b = solve_beta(k, 1.0);
  const double den = std::sinh(c.b) - std::sin(c.b);
  c.s = (std::cosh(c.b) - std::cos(c.b)) / den;
  c.one_minus_s = (-std::exp(-c.b) - std::sin(c.b) + std::cos(c.b)) / den;
  c.scale = 1.0;
  return c;
}

// The constants of the first modes, computed once: finalizing a model evaluates
// the modes at every Gauss point of every station's rule.
constexpr int kTabulatedModes = 16;
template <ModeConstants (*kMake)(int)>
const ModeConstants& tabulated(int k) {
  static const auto table = [] {
    std::array<ModeConstants, kTabulatedModes + 1> t{};
    for (int i = 1; i <= kTabulatedModes; ++i) t[i] = kMake(i);
    return t;
  }();
  thread_local ModeConstants other;
  if (k <= kTabulatedModes) return table[k];
  other = kMake(k);
  return other;
}

ModeValue scaled_shape(const ModeConstants& c, double x, double length) {
  const double bl = c.b / length;
  const ModeValue m = unit_shape(c, bl * x);
  return ModeValue{m.w / c.scale, bl * m.dw / c.scale, bl * bl * m.d2w / c.scale};
}

void require_mode_number(const char* where, int k) {
  if (k < 1) throw std::invalid_argument(std::string(where) + ": mode number must be >= 1");
}

}  // namespace

double cantilever_beta(int k) {
  require_mode_number("cantilever_beta", k);
  return tabulated<cantilever_constants>(k).b;
}

double clamped_clamped_beta(int k) {
  require_mode_number("clamped_clamped_beta", k);
  return tabulated<clamped_clamped_constants>(k).b;
}

ModeValue bending_shape(BendingShapes shapes, int k, double x, double length) {
  require_mode_number("bending_shape", k);
  if (shapes == BendingShapes::Cantilever) return scaled_shape(tabulated<cantilever_constants>(k), x, length);
  const double e = x / length, l2 = length * length;
  if (k == 1) return {0.5 * e * e * (3.0 - e), 1.5 * e * (2.0 - e) / length, 3.0 * (1.0 - e) / l2};
  if (k == 2) {
    constexpr double kPeak = 27.0 / 4.0;  // e^2 (1 - e) peaks at 4/27, at e = 2/3
    return {kPeak * e * e * (1.0 - e), kPeak * e * (2.0 - 3.0 * e) / length, kPeak * (2.0 - 6.0 * e) / l2};
  }
  return scaled_shape(tabulated<clamped_clamped_constants>(k - 2), x, length);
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
