#include "solver/sundials_kernels.hpp"

#include <cmath>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace postcapture::detail {

namespace {

// Element-wise loops read x[i] and y[i] before writing z[i], so z may be x or y,
// as SUNDIALS allows.
double* data(N_Vector v) { return NV_DATA_S(v); }
sunindextype length(N_Vector v) { return NV_LENGTH_S(v); }

// As SUNDIALS rounds it: a (x + y) for a = b, a (x - y) for a = -b (its other
// special cases round as a x + b y). x + y, CVODE's prediction (its Nordsieck
// array's q (q + 1) / 2 sums a step), without the multiplications by one.
void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  const sunindextype n = length(z);
  const bool by_one = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
  if (a == 1.0 && b == 1.0)
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  else if (!by_one && a == b)
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  else if (!by_one && a == -b)
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  else
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}

void constant(double c, N_Vector z) {
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(double c, N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, double b, N_Vector z) {
  const double* xd = data(x);
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) zd[i] = xd[i] + b;
}

double weighted_square_sum(N_Vector x, N_Vector w) {
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) sum += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  return sum;
}

double wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w) / length(x)); }

double max_norm(N_Vector x) {
  const double* xd = data(x);
  double m = 0.0;
  for (sunindextype i = 0, n = length(x); i < n; ++i) m = std::fmax(m, std::abs(xd[i]));
  return m;
}

// z = sum_j c_j X_j, summed in order (z may be any of the X_j).
int linear_combination(int nvec, double* c, N_Vector* x, N_Vector z) {
  double* zd = data(z);
  for (sunindextype i = 0, n = length(z); i < n; ++i) {
    double s = c[0] * data(x[0])[i];
    for (int j = 1; j < nvec; ++j) s += c[j] * data(x[j])[i];
    zd[i] = s;
  }
  return 0;
}

// Z_j = a_j x + Y_j.
int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const double* xd = data(x);
  for (int j = 0; j < nvec; ++j) {
    const double* yd = data(y[j]);
    double* zd = data(z[j]);
    for (sunindextype i = 0, n = length(x); i < n; ++i) zd[i] = a[j] * xd[i] + yd[i];
  }
  return 0;
}

int linear_sum_array(int nvec, double a, N_Vector* x, double b, N_Vector* y, N_Vector* z) {
  for (int j = 0; j < nvec; ++j) linear_sum(a, x[j], b, y[j], z[j]);
  return 0;
}

int scale_array(int nvec, double* c, N_Vector* x, N_Vector* z) {
  for (int j = 0; j < nvec; ++j) scale(c[j], x[j], z[j]);
  return 0;
}

int constant_array(int nvec, double c, N_Vector* z) {
  for (int j = 0; j < nvec; ++j) constant(c, z[j]);
  return 0;
}

int wrms_norm_array(int nvec, N_Vector* x, N_Vector* w, double* norms) {
  for (int j = 0; j < nvec; ++j) norms[j] = wrms_norm(x[j], w[j]);
  return 0;
}

// Dense matrices: column-major, SM_LDATA_D entries.
bool same_shape(SUNMatrix a, SUNMatrix b) {
  return SUNMatGetID(b) == SUNMATRIX_DENSE && SM_ROWS_D(a) == SM_ROWS_D(b) && SM_COLUMNS_D(a) == SM_COLUMNS_D(b);
}

int matrix_zero(SUNMatrix a) {
  double* d = SM_DATA_D(a);
  for (sunindextype i = 0, n = SM_LDATA_D(a); i < n; ++i) d[i] = 0.0;
  return SUNMAT_SUCCESS;
}

int matrix_copy(SUNMatrix a, SUNMatrix b) {
  if (!same_shape(a, b)) return SUNMAT_ILL_INPUT;
  const double* from = SM_DATA_D(a);
  double* to = SM_DATA_D(b);
  for (sunindextype i = 0, n = SM_LDATA_D(a); i < n; ++i) to[i] = from[i];
  return SUNMAT_SUCCESS;
}

// A = c A + I.
int matrix_scale_add_identity(double c, SUNMatrix a) {
  const sunindextype rows = SM_ROWS_D(a), cols = SM_COLUMNS_D(a);
  double* d = SM_DATA_D(a);
  for (sunindextype j = 0; j < cols; ++j) {
    double* col = d + j * rows;
    for (sunindextype i = 0; i < rows; ++i) col[i] *= c;
    if (j < rows) col[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

SUNMatrix matrix_clone(SUNMatrix a) {
  SUNMatrix b = SUNMatClone_Dense(a);
  if (b) use_compiled_kernels(b);
  return b;
}

}  // namespace

void use_compiled_kernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvlinearsumvectorarray = linear_sum_array;
  ops->nvscalevectorarray = scale_array;
  ops->nvconstvectorarray = constant_array;
  ops->nvwrmsnormvectorarray = wrms_norm_array;
}

void use_compiled_kernels(SUNMatrix a) {
  SUNMatrix_Ops ops = a->ops;
  ops->zero = matrix_zero;
  ops->copy = matrix_copy;
  ops->scaleaddi = matrix_scale_add_identity;
  ops->clone = matrix_clone;
}

}  // namespace postcapture::detail
