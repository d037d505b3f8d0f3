// Clamped-free (cantilever) eigenfunctions of a uniform beam, normalized to a unit
// tip value, and Gauss-Legendre quadrature to integrate them.
#pragma once

#include <Eigen/Core>

namespace postcapture {

// k-th root (k >= 1) of cos(b) cosh(b) = -1: 1.87510, 4.69409, 7.85476, ...
double cantilever_beta(int k);

// Bending eigenfunction k at station x of a beam of length L, and its first and
// second derivatives with respect to x; unit tip value.
struct ModeValue {
  double w, dw, d2w;
};
ModeValue bending_mode(int k, double x, double length);

// Torsion eigenfunction k: sin((2k-1) pi x / 2L) with unit tip value.
ModeValue torsion_mode(int k, double x, double length);

// Gauss-Legendre nodes and weights on [a, b].
void gauss_legendre(int n, double a, double b, Eigen::VectorXd& nodes, Eigen::VectorXd& weights);

}  // namespace postcapture
