#include "dense_lu_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace postcapture::detail {

namespace {

struct Content {
  explicit Content(int n) : pivots(static_cast<std::size_t>(n)) {}
  std::vector<sunindextype> pivots;  // row k was swapped with row pivots[k]
  sunindextype last_flag = SUNLS_SUCCESS;
};

Content& content(SUNLinearSolver s) { return *static_cast<Content*>(s->content); }

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

// Partial-pivoting LU in place (column-major, as SUNDIALS' dense solver: CVODE
// forms the matrix anew from its saved Jacobian before each setup), by columns:
// the inner loops run down contiguous columns.
int setup(SUNLinearSolver s, SUNMatrix a) {
  Content& c = content(s);
  const sunindextype n = SM_ROWS_D(a);
  double* d = SM_DATA_D(a);
  c.last_flag = SUNLS_SUCCESS;
  for (sunindextype k = 0; k < n; ++k) {
    double* ck = d + k * n;
    sunindextype p = k;
    for (sunindextype i = k + 1; i < n; ++i)
      if (std::abs(ck[i]) > std::abs(ck[p])) p = i;
    // The first zero or non-finite pivot (1-based), as SUNDIALS' dense solver reports it.
    if (!(ck[p] != 0.0 && std::isfinite(ck[p]))) {
      c.last_flag = k + 1;
      return SUNLS_LUFACT_FAIL;
    }
    c.pivots[static_cast<std::size_t>(k)] = p;
    if (p != k)
      for (sunindextype j = 0; j < n; ++j) std::swap(d[j * n + k], d[j * n + p]);
    const double inv = 1.0 / ck[k];
    for (sunindextype i = k + 1; i < n; ++i) ck[i] *= inv;
    for (sunindextype j = k + 1; j < n; ++j) {
      double* __restrict cj = d + j * n;
      const double akj = cj[k];
      if (akj == 0.0) continue;  // the Jacobians' many structural zeros
      for (sunindextype i = k + 1; i < n; ++i) cj[i] -= ck[i] * akj;
    }
  }
  return SUNLS_SUCCESS;
}

int solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype) {
  Content& c = content(s);
  const sunindextype n = SM_ROWS_D(a);
  const double* __restrict d = SM_DATA_D(a);
  const double* bd = N_VGetArrayPointer(b);
  double* __restrict xd = N_VGetArrayPointer(x);
  if (xd != bd)
    for (sunindextype i = 0; i < n; ++i) xd[i] = bd[i];
  for (sunindextype k = 0; k < n; ++k) std::swap(xd[k], xd[c.pivots[static_cast<std::size_t>(k)]]);
  for (sunindextype k = 0; k < n; ++k) {  // L y = P b, L unit lower
    const double* __restrict ck = d + k * n;
    const double xk = xd[k];
    for (sunindextype i = k + 1; i < n; ++i) xd[i] -= ck[i] * xk;
  }
  for (sunindextype k = n; k-- > 0;) {  // U x = y
    const double* __restrict ck = d + k * n;
    const double xk = xd[k] /= ck[k];
    for (sunindextype i = 0; i < k; ++i) xd[i] -= ck[i] * xk;
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver s) { return content(s).last_flag; }

int free_solver(SUNLinearSolver s) {
  if (!s) return SUNLS_SUCCESS;
  delete static_cast<Content*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver dense_lu_solver(int n, SUNContext ctx) {
  auto c = std::make_unique<Content>(n);
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) throw std::bad_alloc();
  s->ops->gettype = type;
  s->ops->getid = id;
  s->ops->setup = setup;
  s->ops->solve = solve;
  s->ops->lastflag = last_flag;
  s->ops->free = free_solver;
  s->content = c.release();
  return s;
}

}  // namespace postcapture::detail
