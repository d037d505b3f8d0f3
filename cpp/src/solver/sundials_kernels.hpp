// CVODE's vector and dense-matrix kernels, compiled with this project's flags.
// Debian's SUNDIALS 6.4 is built without optimization (before SUNDIALS 7 its CMake
// set no build type by default, llnl/sundials#422), and its serial vector and
// dense matrix operations then took a quarter of the instructions of a
// scenario-1 integration (callgrind): the Nordsieck array's linear sums, the
// weighted norms of the error test, the iteration matrix I - gamma J. These
// replace them in the operation tables SUNDIALS dispatches through; the
// integrator's algorithms stay SUNDIALS'.
#pragma once

#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace postcapture::detail {

// A serial vector's arithmetic, norms, and fused and vector-array operations
// (N_VClone copies the table, so CVODE's internal vectors get them too).
void use_compiled_kernels(N_Vector v);

// A dense matrix's zero, copy, scale-add-identity and clone (whose clone gets
// them too).
void use_compiled_kernels(SUNMatrix a);

}  // namespace postcapture::detail
