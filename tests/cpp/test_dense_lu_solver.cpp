// The LU behind CVODE's Newton systems against SUNDIALS' own dense solver:
// the same solutions on random systems, full and with configuration rows
// eliminated, the same report of a singular matrix.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <limits>

#include "solver/dense_lu_solver.hpp"

namespace {

struct Solvers {
  explicit Solvers(int n, int configuration_rows = 0) {
    SUNContext_Create(nullptr, &ctx);
    a = SUNDenseMatrix(n, n, ctx);
    b = N_VNew_Serial(n, ctx);
    ours = postcapture::detail::dense_lu_solver(n, ctx, configuration_rows);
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

// A Newton matrix I - gamma J of the state (q, v, w): q_dot = v, but for a free
// base's quaternion rows 3-6, which depend on themselves and on v 3-5; one work
// state w (a zero row and column of J) if `work`.
Eigen::MatrixXd newton_matrix(int nv, bool free_base, bool work, double gamma) {
  const int nq = nv + (free_base ? 1 : 0), n = nq + nv + (work ? 1 : 0);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(n, n);
  for (int r = 0; r < nq; ++r) {
    if (free_base && r >= 3 && r < 7) continue;
    j(r, nq + (free_base && r >= 7 ? r - 1 : r)) = 1.0;
  }
  if (free_base) {
    j.block(3, 3, 4, 4).setRandom();
    j.block(3, nq + 3, 4, 3).setRandom();
  }
  // The accelerations' rows: stiff (large) in q, damped in v.
  j.block(nq, 0, nv, nq) = 50.0 * Eigen::MatrixXd::Random(nv, nq);
  j.block(nq, nq, nv, nv) = Eigen::MatrixXd::Random(nv, nv);
  return Eigen::MatrixXd::Identity(n, n) - gamma * j;
}

// Solves m x = rhs with both solvers (ours told the configuration rows); expects
// the same solution, and ours to have eliminated the rows or not.
void expect_solves_as_sundials(const Eigen::MatrixXd& m, int configuration_rows, bool reduced) {
  const int n = static_cast<int>(m.rows());
  Solvers s(n, configuration_rows);
  const Eigen::VectorXd rhs = Eigen::VectorXd::Random(n);
  int ours_flag = -1, theirs_flag = -1;
  const Eigen::VectorXd x = s.solve(s.ours, m, rhs, ours_flag), y = s.solve(s.theirs, m, rhs, theirs_flag);
  ASSERT_EQ(ours_flag, SUNLS_SUCCESS);
  ASSERT_EQ(theirs_flag, SUNLS_SUCCESS);
  EXPECT_EQ(postcapture::detail::dense_lu_solver_reduced(s.ours), reduced) << "n = " << n;
  const double cond = m.jacobiSvd().singularValues()(0) / m.jacobiSvd().singularValues()(n - 1);
  EXPECT_LE((x - y).norm(), 10.0 * n * cond * 1e-16 * y.norm()) << "n = " << n;
  EXPECT_LE((m * x - rhs).norm(), 10.0 * n * 1e-16 * m.norm() * x.norm()) << "n = " << n;
}

TEST(DenseLuSolver, EliminatesConfigurationRowsAsSundialsDenseSolves) {
  std::srand(5);
  for (const bool work : {false, true})
    for (const int nv : {1, 6, 11, 30}) expect_solves_as_sundials(newton_matrix(nv, false, work, 0.01), nv, true);
}

TEST(DenseLuSolver, TakesTheFullLuWhereTheRowsAreNotAllQDotEqualsV) {
  std::srand(7);
  for (const bool work : {false, true}) expect_solves_as_sundials(newton_matrix(8, true, work, 0.01), 9, false);
  Eigen::MatrixXd m = newton_matrix(8, false, false, 0.01);
  m(2, 12) = -0.01;  // a second velocity in a configuration rate
  expect_solves_as_sundials(m, 8, false);
}

TEST(DenseLuSolver, ReportsASingularReducedSystemAsAFailedFactorization) {
  const int nv = 6;
  Eigen::MatrixXd m = newton_matrix(nv, false, false, 0.01);
  m.col(m.cols() - 2).setZero();  // a velocity that nothing depends on
  Solvers s(static_cast<int>(m.rows()), nv);
  int ours_flag = 0, theirs_flag = 0;
  s.solve(s.ours, m, Eigen::VectorXd::Ones(m.rows()), ours_flag);
  s.solve(s.theirs, m, Eigen::VectorXd::Ones(m.rows()), theirs_flag);
  EXPECT_TRUE(postcapture::detail::dense_lu_solver_reduced(s.ours));
  EXPECT_EQ(ours_flag, SUNLS_LUFACT_FAIL);
  EXPECT_EQ(theirs_flag, SUNLS_LUFACT_FAIL);
  EXPECT_GT(SUNLinSolLastFlag(s.ours), 0);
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
