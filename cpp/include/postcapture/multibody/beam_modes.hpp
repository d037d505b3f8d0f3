// The bending shape functions of a uniform beam clamped at x = 0, the torsion
// modes, and Gauss-Legendre quadrature to integrate them.
#pragma once

#include <Eigen/Core>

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
enum class BendingShapes { Cantilever, TipLoad };

// k-th root (k >= 1) of cos(b) cosh(b) = -1: 1.87510, 4.69409, 7.85476, ...
double cantilever_beta(int k);

// k-th nonzero root (k >= 1) of cos(b) cosh(b) = 1: 4.73004, 7.85320, 10.99561, ...
double clamped_clamped_beta(int k);

// Bending shape function k (k >= 1) of the given family at station x of a beam of
// length L, and its first and second derivatives with respect to x.
struct ModeValue {
  double w, dw, d2w;
};
ModeValue bending_shape(BendingShapes shapes, int k, double x, double length);

// Torsion eigenfunction k: sin((2k-1) pi x / 2L) with unit tip value.
ModeValue torsion_mode(int k, double x, double length);

// Gauss-Legendre nodes and weights on [a, b].
void gauss_legendre(int n, double a, double b, Eigen::VectorXd& nodes, Eigen::VectorXd& weights);

}  // namespace postcapture
