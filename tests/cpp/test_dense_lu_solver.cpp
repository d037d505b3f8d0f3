// The LU behind CVODE's Newton systems against SUNDIALS' own dense solver:
// the same solutions on random systems, the same report of a singular matrix.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <limits>

#include "dense_lu_solver.hpp"

namespace {

struct Solvers {
  explicit Solvers(int n) {
    SUNContext_Create(nullptr, &ctx);
    a = SUNDenseMatrix(n, n, ctx);
    b = N_VNew_Serial(n, ctx);
    ours = postcapture::detail::dense_lu_solver(n, ctx);
    theirs = SUNLinSol_Dense(b, a, ctx);
  }
  ~Solvers() {
    SUNLinSolFree(ours);
    SUNLinSolFree(theirs);
    N_VDestroy(b);
    SUNMatDestroy(a);
    SUNContext_Free(&ctx);
  }
  Eigen::Map<Eigen::MatrixXd> matrix() {
    return {SUNDenseMatrix_Data(a), SUNDenseMatrix_Rows(a), SUNDenseMatrix_Columns(a)};
  }
  // Factors `m` with `s` (on its own copy: SUNDIALS factors in place) and solves for the right-hand side `rhs`.
  Eigen::VectorXd solve(SUNLinearSolver s, const Eigen::MatrixXd& m, const Eigen::VectorXd& rhs, int& setup_flag) {
    matrix() = m;
    setup_flag = SUNLinSolSetup(s, a);
    if (setup_flag != SUNLS_SUCCESS) return {};
    N_Vector x = N_VClone(b);
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(b), rhs.size()) = rhs;
    EXPECT_EQ(SUNLinSolSolve(s, a, x, b, 0.0), SUNLS_SUCCESS);
    Eigen::VectorXd out = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), rhs.size());
    N_VDestroy(x);
    return out;
  }
  SUNContext ctx = nullptr;
  SUNMatrix a = nullptr;
  N_Vector b = nullptr;
  SUNLinearSolver ours = nullptr, theirs = nullptr;
};

TEST(DenseLuSolver, SolvesAsSundialsDenseDoes) {
  std::srand(3);
  for (int n : {1, 7, 23, 40}) {
    Solvers s(n);
    for (int trial = 0; trial < 5; ++trial) {
      // A Newton matrix's shape: the identity minus a multiple of a random Jacobian.
      const Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n) - 0.3 * Eigen::MatrixXd::Random(n, n);
      const Eigen::VectorXd rhs = Eigen::VectorXd::Random(n);
      int ours_flag = -1, theirs_flag = -1;
      const Eigen::VectorXd x = s.solve(s.ours, m, rhs, ours_flag), y = s.solve(s.theirs, m, rhs, theirs_flag);
      ASSERT_EQ(ours_flag, SUNLS_SUCCESS);
      ASSERT_EQ(theirs_flag, SUNLS_SUCCESS);
      const double cond = m.jacobiSvd().singularValues()(0) / m.jacobiSvd().singularValues()(n - 1);
      EXPECT_LE((x - y).norm(), 10.0 * n * cond * 1e-16 * y.norm()) << "n = " << n;
      EXPECT_LE((m * x - rhs).norm(), 10.0 * n * 1e-16 * m.norm() * x.norm()) << "n = " << n;
    }
  }
}

TEST(DenseLuSolver, ReportsTheFirstZeroPivotAsSundialsDenseDoes) {
  const int n = 9;
  Solvers s(n);
  for (int column : {0, 4, 8}) {
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n) + 0.2 * Eigen::MatrixXd::Random(n, n);
    m.col(column).setZero();
    int ours_flag = 0, theirs_flag = 0;
    s.solve(s.ours, m, Eigen::VectorXd::Ones(n), ours_flag);
    const sunindextype ours_last = SUNLinSolLastFlag(s.ours);
    s.solve(s.theirs, m, Eigen::VectorXd::Ones(n), theirs_flag);
    EXPECT_EQ(ours_flag, SUNLS_LUFACT_FAIL);
    EXPECT_EQ(theirs_flag, SUNLS_LUFACT_FAIL);
    EXPECT_EQ(ours_last, column + 1);
    EXPECT_EQ(SUNLinSolLastFlag(s.theirs), column + 1);
  }
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  m(3, 3) = std::numeric_limits<double>::quiet_NaN();
  int flag = 0;
  s.solve(s.ours, m, Eigen::VectorXd::Ones(n), flag);
  EXPECT_EQ(flag, SUNLS_LUFACT_FAIL) << "a non-finite pivot is a failed factorization";
}

}  // namespace
