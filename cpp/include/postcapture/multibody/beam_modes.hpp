// The bending shape functions of a uniform beam held at x = 0, the torsion
// modes, and Gauss-Legendre quadrature to integrate them.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace postcapture {

// Which functions describe a beam's bending (both planes):
// - Cantilever: the clamped-free eigenfunctions, unit tip value (the paper's).
//   Each carries no shear and no moment at the tip, so a load there (a joint, a
//   payload) is reached only as modes are added.
// - TipLoad: first the static deflection under a tip force, x^2 (3L - x) / 2L^3
//   (unit tip value), then the one under a tip moment with the tip held in place,
//   (27/4) x^2 (L - x) / L^3 (unit peak), then the clamped-clamped eigenfunctions
//   (unit mean square). The first two span every static response to tip loads,
//   the rest the interior's (a Craig-Bampton basis for a tip interface), so a
//   tip-loaded link needs far fewer of them.
// - Pinned, Clamped: the eigenfunctions of the beam with its root pinned (no
//   deflection, no moment: a free joint) or clamped, carrying its tip body (the
//   beam's tip_mass and tip_inertia) at the free end; unit mean square. A pinned
//   eigenfunction turns at the root; its shape is taken less that rigid turn
//   (w - w'(0) x), which the joint angle carries, so every shape keeps the root
//   tangent (the joint angle and the tip deflection mean what they mean for the
//   other families) and the joint angle with the shapes spans the eigenfunctions.
//   A beam held and loaded so is then described exactly, mode for mode, and a
//   pinned beam's root carries no modal moment. Clamped with no tip body is
//   Cantilever, normalized otherwise.
// - Fitted (the default): Pinned on a revolute joint, Clamped on a fixed one,
//   carrying what the beam holds at its tip (fitted_shapes.hpp); finalize()
//   resolves it, and bending_shape() takes the resolved family only.
enum class BendingShapes { Cantilever, TipLoad, Pinned, Clamped, Fitted };

// The families by the names scenario files and Python spell them: cantilever,
// tip-load, pinned, clamped, fitted (std::invalid_argument naming them if unknown).
BendingShapes parse_bending_shapes(const std::string& name);
std::string bending_shapes_name(BendingShapes shapes);
std::vector<std::string> bending_shapes_names();  // every name parse_bending_shapes accepts

// The tip body a Pinned or Clamped family carries in one bending plane, relative
// to the beam: its mass over the beam's, and its rotary inertia about the tip
// point, about the axis the plane's slope turns the section about (z for
// deflection along y, y for deflection along z), over mass x length^2.
struct TipBody {
  double mass_ratio = 0.0, inertia_ratio = 0.0;
};

// The largest ratios of a TipBody the Pinned and Clamped families are computed
// for: beyond them the first eigenvalue falls below the root search's start.
constexpr double kMaxTipBodyRatio = 1e4;

// k-th eigenvalue beta L (k >= 1) of the Pinned or Clamped family with that tip
// body: the k-th root of the characteristic determinant, the pin's rigid
// rotation (beta = 0) excluded; the frequency is (beta L)^2 sqrt(EI / (m L^3)).
double fitted_beta(BendingShapes family, int k, const TipBody& tip);

// k-th root (k >= 1) of cos(b) cosh(b) = -1: 1.87510, 4.69409, 7.85476, ...
double cantilever_beta(int k);

// k-th nonzero root (k >= 1) of cos(b) cosh(b) = 1: 4.73004, 7.85320, 10.99561, ...
double clamped_clamped_beta(int k);

// Bending shape function k (k >= 1) of the given family at station x of a beam of
// length L (carrying `tip` if the family is Pinned or Clamped), and its first and
// second derivatives with respect to x.
struct ModeValue {
  double w, dw, d2w;
};
ModeValue bending_shape(BendingShapes shapes, int k, double x, double length, const TipBody& tip = {});

// Torsion eigenfunction k: sin((2k-1) pi x / 2L) with unit tip value.
ModeValue torsion_mode(int k, double x, double length);

// Gauss-Legendre nodes and weights on [a, b].
void gauss_legendre(int n, double a, double b, Eigen::VectorXd& nodes, Eigen::VectorXd& weights);

}  // namespace postcapture
