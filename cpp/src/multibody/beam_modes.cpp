#include "postcapture/multibody/beam_modes.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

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

namespace {

// The n-th derivative in u of w = a e^(u - bl) + b e^(-u) + c cos u + d sin u,
// per coefficient: on 0 <= u <= bl every function is bounded by 1, so the
// boundary conditions of high modes stay well conditioned (cosh and sinh would not).
Eigen::RowVector4d fitted_functions(int n, double u, double bl) {
  const double ep = std::exp(u - bl), em = std::exp(-u), c = std::cos(u), s = std::sin(u);
  switch (n) {
    case 0: return {ep, em, c, s};
    case 1: return {ep, -em, -s, c};
    case 2: return {ep, em, -c, -s};
    default: return {ep, -em, s, -c};
  }
}

// The boundary conditions at beta L = bl, each row scaled to a unit largest entry
// (its determinant then changes sign at the eigenvalues and nowhere else): at the
// root w = 0 and w'' = 0 (pinned) or w' = 0 (clamped); at the tip, with the tip
// body's mass ratio mu and inertia ratio iota and w2 = EI beta^4 / rho,
// EI w'' = w2 J w' and EI w''' = -w2 M w, that is w'' = bl^3 iota w' and
// w''' = -bl mu w in u.
Eigen::Matrix4d boundary_conditions(BendingShapes family, double bl, const TipBody& tip) {
  Eigen::Matrix4d a;
  a.row(0) = fitted_functions(0, 0.0, bl);
  a.row(1) = fitted_functions(family == BendingShapes::Pinned ? 2 : 1, 0.0, bl);
  a.row(2) = fitted_functions(2, bl, bl) - bl * bl * bl * tip.inertia_ratio * fitted_functions(1, bl, bl);
  a.row(3) = fitted_functions(3, bl, bl) + bl * tip.mass_ratio * fitted_functions(0, bl, bl);
  for (int i = 0; i < 4; ++i) a.row(i) /= a.row(i).cwiseAbs().maxCoeff();
  return a;
}

// One shape: beta L, the eigenfunction's coefficients and its root slope in u,
// which the shape takes off (w - slope u), both scaled to a unit mean square of
// the shape.
struct FittedMode {
  double bl;
  Eigen::Vector4d c;
  double slope;
};

// The shape's value and derivatives in u.
ModeValue fitted_value(const FittedMode& m, double u) {
  return {fitted_functions(0, u, m.bl).dot(m.c) - m.slope * u, fitted_functions(1, u, m.bl).dot(m.c) - m.slope,
          fitted_functions(2, u, m.bl).dot(m.c)};
}

FittedMode fitted_mode_at(BendingShapes family, double bl, const TipBody& tip) {
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(boundary_conditions(family, bl, tip), Eigen::ComputeFullV);
  FittedMode m{bl, svd.matrixV().col(3), 0.0};
  m.slope = fitted_functions(1, 0.0, bl).dot(m.c);
  Eigen::VectorXd u, weight;
  gauss_legendre(64, 0.0, bl, u, weight);
  double square = 0.0, peak = 0.0;
  for (int i = 0; i < u.size(); ++i) {
    const double w = fitted_value(m, u[i]).w;
    square += weight[i] * w * w;
    if (std::abs(w) > std::abs(peak)) peak = w;
  }
  const double scale = (peak < 0.0 ? -1.0 : 1.0) / std::sqrt(square / bl);  // the largest deflection positive
  m.c *= scale;
  m.slope *= scale;
  return m;
}

// The first `count` eigenfunctions, by a scan of the determinant in steps of 0.02
// (well below the roots' spacing) from beta L = 0.05 (below the first root for
// ratios up to kMaxTipBodyRatio) and bisection to round-off.
std::vector<FittedMode> fitted_modes(BendingShapes family, const TipBody& tip, int count) {
  auto det = [&](double bl) { return boundary_conditions(family, bl, tip).determinant(); };
  std::vector<FittedMode> out;
  double lo = 0.05, f_lo = det(lo);
  while (static_cast<int>(out.size()) < count) {
    double hi = lo + 0.02, f_hi = det(hi);
    if ((f_lo < 0.0) != (f_hi < 0.0)) {
      double a = lo, b = hi, fa = f_lo;
      for (int i = 0; i < 200 && b - a > 1e-15 * b; ++i) {
        const double mid = 0.5 * (a + b), fm = det(mid);
        ((fa < 0.0) == (fm < 0.0) ? a : b) = mid;
        if (a == mid) fa = fm;
      }
      out.push_back(fitted_mode_at(family, 0.5 * (a + b), tip));
    }
    lo = hi;
    f_lo = f_hi;
  }
  return out;
}

// The modes of each (family, tip body), computed once per thread: finalizing a
// beam evaluates them at every Gauss point of every station's rule.
const FittedMode& fitted_mode(BendingShapes family, int k, const TipBody& tip) {
  if (!(tip.mass_ratio >= 0.0 && tip.mass_ratio <= kMaxTipBodyRatio && tip.inertia_ratio >= 0.0 &&
        tip.inertia_ratio <= kMaxTipBodyRatio))
    throw std::invalid_argument("bending_shape: the tip body's mass and inertia ratios (" +
                                std::to_string(tip.mass_ratio) + ", " + std::to_string(tip.inertia_ratio) +
                                ") must be within 0 and " + std::to_string(kMaxTipBodyRatio));
  using Key = std::tuple<BendingShapes, double, double>;
  thread_local std::map<Key, std::vector<FittedMode>> known;
  const Key key{family, tip.mass_ratio, tip.inertia_ratio};
  auto it = known.find(key);
  if (it == known.end() || static_cast<int>(it->second.size()) < k) {
    if (known.size() >= 1024) known.clear();  // bounded, for sweeps of the tip body
    it = known.insert_or_assign(key, fitted_modes(family, tip, std::max(k, kTabulatedModes))).first;
  }
  return it->second[static_cast<size_t>(k - 1)];
}

}  // namespace

namespace {
const std::array<std::pair<BendingShapes, const char*>, 5> kShapeNames = {{{BendingShapes::Cantilever, "cantilever"},
                                                                          {BendingShapes::TipLoad, "tip-load"},
                                                                          {BendingShapes::Pinned, "pinned"},
                                                                          {BendingShapes::Clamped, "clamped"},
                                                                          {BendingShapes::Fitted, "fitted"}}};
}  // namespace

BendingShapes parse_bending_shapes(const std::string& name) {
  for (const auto& [shapes, spelled] : kShapeNames)
    if (name == spelled) return shapes;
  std::string known;
  for (const std::string& n : bending_shapes_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("bending shapes '" + name + "': expected one of " + known);
}

std::string bending_shapes_name(BendingShapes shapes) {
  for (const auto& [s, spelled] : kShapeNames)
    if (s == shapes) return spelled;
  throw std::invalid_argument("bending_shapes_name: unknown BendingShapes " + std::to_string(static_cast<int>(shapes)));
}

std::vector<std::string> bending_shapes_names() {
  std::vector<std::string> out;
  for (const auto& entry : kShapeNames) out.emplace_back(entry.second);
  return out;
}

double fitted_beta(BendingShapes family, int k, const TipBody& tip) {
  require_mode_number("fitted_beta", k);
  if (family != BendingShapes::Pinned && family != BendingShapes::Clamped)
    throw std::invalid_argument("fitted_beta: the family must be Pinned or Clamped");
  return fitted_mode(family, k, tip).bl;
}

ModeValue bending_shape(BendingShapes shapes, int k, double x, double length, const TipBody& tip) {
  require_mode_number("bending_shape", k);
  if (shapes == BendingShapes::Pinned || shapes == BendingShapes::Clamped) {
    const FittedMode& f = fitted_mode(shapes, k, tip);
    const double b = f.bl / length;
    const ModeValue m = fitted_value(f, b * x);
    return {m.w, b * m.dw, b * b * m.d2w};
  }
  if (shapes == BendingShapes::Cantilever) return scaled_shape(tabulated<cantilever_constants>(k), x, length);
  if (shapes != BendingShapes::TipLoad)
    throw std::invalid_argument("bending_shape: the fitted shapes are a choice of Pinned or Clamped that finalize() "
                                "makes per beam; ask for the family it resolved to");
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
