// CVODE's Newton systems (I - gamma J) x = b solved by Eigen's partial-pivoting
// LU, as a SUNDIALS linear solver on CVODE's dense matrix. SUNDIALS' own dense
// LU (unblocked column loops, in Debian's build without optimization:
// sundials_kernels.hpp) took a tenth of a scenario-1 capture run in its
// triangular solves (perf); with this one the whole run is 7 % faster (the
// campaign envelope's cases, interleaved). A zero or non-finite pivot is reported
// as SUNDIALS' dense solver reports it (SUNLS_LUFACT_FAIL, recoverable: CVODE
// then retries with a smaller step).
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace postcapture::detail {

// A solver for n x n dense matrices; free it with SUNLinSolFree.
SUNLinearSolver dense_lu_solver(int n, SUNContext ctx);

}  // namespace postcapture::detail
