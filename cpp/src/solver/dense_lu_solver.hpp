// CVODE's Newton systems (I - gamma J) x = b solved by partial-pivoting LU, as a
// SUNDIALS linear solver on CVODE's dense matrix: SUNDIALS' own algorithm (in
// place, by columns), compiled here with optimization, where Debian's build of
// SUNDIALS has none (sundials_kernels.hpp). At these sizes (n ~ 10-80) plain
// column loops take fewer instructions than Eigen's blocked LU and its
// triangular solvers. A zero or non-finite pivot is reported as SUNDIALS' dense
// solver reports it (SUNLS_LUFACT_FAIL, recoverable: CVODE then retries with a
// smaller step).
//
// Given the number of configuration rows (the state is q, then v and anything
// after it), a setup whose matrix has their structure q_dot = v (a model without
// a free base, whose quaternion rows do not have it) eliminates q: the LU is that
// of the Schur complement on the other rows, and each solve takes half the work.
// The matrix must then stay unchanged between a setup and its solves, as CVODE
// keeps it. Any other matrix takes the full LU.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace postcapture::detail {

// A solver for n x n dense matrices whose first `configuration_rows` rows are
// configuration rates (0: none); free it with SUNLinSolFree.
SUNLinearSolver dense_lu_solver(int n, SUNContext ctx, int configuration_rows = 0);

// Whether the last setup of `s` eliminated the configuration rows.
bool dense_lu_solver_reduced(SUNLinearSolver s);

}  // namespace postcapture::detail
