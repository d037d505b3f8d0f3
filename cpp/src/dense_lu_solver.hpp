// CVODE's Newton systems (I - gamma J) x = b solved by partial-pivoting LU, as a
// SUNDIALS linear solver on CVODE's dense matrix: SUNDIALS' own algorithm (in
// place, by columns), compiled here with optimization, where Debian's build of
// SUNDIALS has none (sundials_kernels.hpp). At these sizes (n ~ 10-80) plain
// column loops take fewer instructions than Eigen's blocked LU and its
// triangular solvers (3 % of the 4-mode arm's run, callgrind). A zero or
// non-finite pivot is reported as SUNDIALS' dense solver reports it
// (SUNLS_LUFACT_FAIL, recoverable: CVODE then retries with a smaller step).
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace postcapture::detail {

// A solver for n x n dense matrices; free it with SUNLinSolFree.
SUNLinearSolver dense_lu_solver(int n, SUNContext ctx);

}  // namespace postcapture::detail
