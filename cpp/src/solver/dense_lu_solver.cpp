#include "solver/dense_lu_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace postcapture::detail {

namespace {

// A column-major matrix of `rows` rows at `d` (a SUNDIALS dense matrix or a
// block of this solver's own).
struct Columns {
  double* d;
  sunindextype rows;
  double& operator()(sunindextype i, sunindextype j) const { return d[j * rows + i]; }
  double* col(sunindextype j) const { return d + j * rows; }
};

// Partial-pivoting LU of the leading n x n block of a, in place, by columns (the
// inner loops run down contiguous columns): SUNDIALS' dense algorithm. Returns
// 0, or the first zero or non-finite pivot (1-based), as SUNDIALS reports it.
sunindextype factor(Columns a, sunindextype n, sunindextype* pivots) {
  for (sunindextype k = 0; k < n; ++k) {
    double* ck = a.col(k);
    sunindextype p = k;
    for (sunindextype i = k + 1; i < n; ++i)
      if (std::abs(ck[i]) > std::abs(ck[p])) p = i;
    if (!(ck[p] != 0.0 && std::isfinite(ck[p]))) return k + 1;
    pivots[k] = p;
    if (p != k)
      for (sunindextype j = 0; j < n; ++j) std::swap(a(k, j), a(p, j));
    const double inv = 1.0 / ck[k];
    for (sunindextype i = k + 1; i < n; ++i) ck[i] *= inv;
    for (sunindextype j = k + 1; j < n; ++j) {
      double* __restrict cj = a.col(j);
      const double akj = cj[k];
      if (akj == 0.0) continue;  // the Jacobians' many structural zeros
      for (sunindextype i = k + 1; i < n; ++i) cj[i] -= ck[i] * akj;
    }
  }
  return 0;
}

// x = (LU)^-1 P x for the factors of factor().
void solve_factored(Columns lu, sunindextype n, const sunindextype* pivots, double* __restrict x) {
  for (sunindextype k = 0; k < n; ++k) std::swap(x[k], x[pivots[k]]);
  for (sunindextype k = 0; k < n; ++k) {  // L y = P b, L unit lower
    const double* __restrict ck = lu.col(k);
    const double xk = x[k];
    for (sunindextype i = k + 1; i < n; ++i) x[i] -= ck[i] * xk;
  }
  for (sunindextype k = n; k-- > 0;) {  // U x = y
    const double* __restrict ck = lu.col(k);
    const double xk = x[k] /= ck[k];
    for (sunindextype i = 0; i < k; ++i) x[i] -= ck[i] * xk;
  }
}

// The reduced solve of a Newton matrix [A_qq A_qv; A_vq A_vv] whose first nq
// rows are configuration rates q_dot_r = v_c (a base on a joint other than a free
// one: then A_qq = I and each row of A_qv holds one entry, -gamma). The system
// reduces to the Schur complement S = A_vv - A_vq A_qv on the nv = n - nq other
// rows, whose solves take half the full LU's work. (The full LU's factorization
// skips A_qq's zeros and costs about as much as S's; its solves do not.)
struct Reduced {
  Reduced(sunindextype n, sunindextype nq)
      : nv(n - nq), column_of(static_cast<std::size_t>(nq)), entry(static_cast<std::size_t>(nq)),
        schur(static_cast<std::size_t>(nv * nv)), schur_pivots(static_cast<std::size_t>(nv)) {}
  sunindextype nv;
  std::vector<sunindextype> column_of;  // per configuration row r: the column c of its entry A_qv(r, c), or -1
  std::vector<double> entry;            // and that entry
  std::vector<double> schur;            // S, then its LU
  std::vector<sunindextype> schur_pivots;
};

struct Content {
  Content(int n, int nq) : pivots(static_cast<std::size_t>(n)), nq(nq) {
    if (nq > 0 && nq < n) reduced = std::make_unique<Reduced>(n, nq);
  }
  std::vector<sunindextype> pivots;  // row k was swapped with row pivots[k]
  sunindextype nq;
  std::unique_ptr<Reduced> reduced;  // with configuration rows
  bool reduced_factors = false;      // the last setup took the reduced form
  sunindextype last_flag = SUNLS_SUCCESS;
};

Content& content(SUNLinearSolver s) { return *static_cast<Content*>(s->content); }

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

// The reduced factors of `a` (left unchanged: the solves read its A_vq): 0, a
// failed pivot (1-based, its row in the full matrix), or -1 where the first nq
// rows of `a` are not those of Reduced.
sunindextype setup_reduced(Columns a, sunindextype nq, Reduced& r) {
  const sunindextype n = a.rows, nv = r.nv;
  for (sunindextype i = 0; i < nq; ++i) {
    for (sunindextype j = 0; j < nq; ++j)
      if (a(i, j) != (i == j ? 1.0 : 0.0)) return -1;
    sunindextype column = -1;
    for (sunindextype j = nq; j < n; ++j) {
      if (a(i, j) == 0.0) continue;
      if (column >= 0) return -1;
      column = j - nq;
    }
    r.column_of[static_cast<std::size_t>(i)] = column;
    r.entry[static_cast<std::size_t>(i)] = column < 0 ? 0.0 : a(i, nq + column);
  }
  const Columns s{r.schur.data(), nv};
  for (sunindextype j = 0; j < nv; ++j) std::copy(a.col(nq + j) + nq, a.col(nq + j) + n, s.col(j));
  for (sunindextype q = 0; q < nq; ++q) {
    const sunindextype j = r.column_of[static_cast<std::size_t>(q)];
    if (j < 0) continue;
    const double e = r.entry[static_cast<std::size_t>(q)];
    const double* __restrict aq = a.col(q) + nq;
    double* __restrict sj = s.col(j);
    for (sunindextype i = 0; i < nv; ++i) sj[i] -= aq[i] * e;
  }
  const sunindextype failed = factor(s, nv, r.schur_pivots.data());
  return failed == 0 ? 0 : nq + failed;
}

// x = A^-1 x by the factors of setup_reduced(): S x_v = b_v - A_vq b_q, then
// x_q = b_q - A_qv x_v.
void solve_reduced(Columns a, sunindextype nq, Reduced& r, double* __restrict x) {
  double* __restrict xv = x + nq;
  for (sunindextype q = 0; q < nq; ++q) {
    const double bq = x[q];
    const double* __restrict aq = a.col(q) + nq;
    for (sunindextype i = 0; i < r.nv; ++i) xv[i] -= aq[i] * bq;
  }
  solve_factored(Columns{r.schur.data(), r.nv}, r.nv, r.schur_pivots.data(), xv);
  for (sunindextype q = 0; q < nq; ++q) {
    const sunindextype j = r.column_of[static_cast<std::size_t>(q)];
    if (j >= 0) x[q] -= r.entry[static_cast<std::size_t>(q)] * xv[j];
  }
}

// CVODE forms the matrix anew from its saved Jacobian before each setup.
int setup(SUNLinearSolver s, SUNMatrix a) {
  Content& c = content(s);
  const Columns m{SM_DATA_D(a), SM_ROWS_D(a)};
  c.last_flag = SUNLS_SUCCESS;
  c.reduced_factors = false;
  if (c.reduced) {
    const sunindextype failed = setup_reduced(m, c.nq, *c.reduced);
    if (failed >= 0) {
      c.reduced_factors = true;
      c.last_flag = failed;
      return failed == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
    }
  }
  c.last_flag = factor(m, m.rows, c.pivots.data());
  return c.last_flag == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

int solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype) {
  Content& c = content(s);
  const Columns m{SM_DATA_D(a), SM_ROWS_D(a)};
  const double* bd = N_VGetArrayPointer(b);
  double* xd = N_VGetArrayPointer(x);
  if (xd != bd)
    for (sunindextype i = 0; i < m.rows; ++i) xd[i] = bd[i];
  if (c.reduced_factors) solve_reduced(m, c.nq, *c.reduced, xd);
  else solve_factored(m, m.rows, c.pivots.data(), xd);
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

SUNLinearSolver dense_lu_solver(int n, SUNContext ctx, int configuration_rows) {
  auto c = std::make_unique<Content>(n, configuration_rows);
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

bool dense_lu_solver_reduced(SUNLinearSolver s) { return content(s).reduced_factors; }

}  // namespace postcapture::detail
