#include "dense_lu_solver.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <cmath>
#include <memory>
#include <new>

namespace postcapture::detail {

namespace {

struct Content {
  explicit Content(int n) : lu(n) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  sunindextype last_flag = SUNLS_SUCCESS;
};

Content& content(SUNLinearSolver s) { return *static_cast<Content*>(s->content); }

SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }

int setup(SUNLinearSolver s, SUNMatrix a) {
  Content& c = content(s);
  const auto n = SUNDenseMatrix_Rows(a);
  c.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(a), n, n));
  const auto pivots = c.lu.matrixLU().diagonal().array();
  // The first zero or non-finite pivot (1-based), as SUNDIALS' dense solver reports it.
  c.last_flag = SUNLS_SUCCESS;
  for (Eigen::Index k = 0; k < n; ++k)
    if (!(pivots[k] != 0.0 && std::isfinite(pivots[k]))) {
      c.last_flag = k + 1;
      return SUNLS_LUFACT_FAIL;
    }
  return SUNLS_SUCCESS;
}

int solve(SUNLinearSolver s, SUNMatrix, N_Vector x, N_Vector b, realtype) {
  Content& c = content(s);
  const auto n = N_VGetLength_Serial(b);
  const Eigen::Map<const Eigen::VectorXd> rhs(N_VGetArrayPointer(b), n);
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n) = c.lu.solve(rhs);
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
