// The compiled vector and dense-matrix kernels against SUNDIALS' own serial ones,
// called as CVODE calls them (the generic N_V* and SUNMat* functions): the same
// bits on random data, for the coefficients SUNDIALS treats specially (±1, a = b,
// a = -b) and with the result in place of an operand.
#include <gtest/gtest.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "solver/sundials_kernels.hpp"

using postcapture::detail::use_compiled_kernels;

namespace {

constexpr int kLength = 37;

// The same vectors twice: SUNDIALS' serial operations and the compiled ones.
struct Pair {
  SUNContext ctx;
  std::vector<N_Vector> theirs, ours;
  explicit Pair(int count) {
    SUNContext_Create(nullptr, &ctx);
    N_Vector t = N_VNew_Serial(kLength, ctx), o = N_VNew_Serial(kLength, ctx);
    use_compiled_kernels(o);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int k = 0; k < count; ++k) {
      theirs.push_back(k == 0 ? t : N_VClone(t));
      ours.push_back(k == 0 ? o : N_VClone(o));  // clones keep the kernels
      for (int i = 0; i < kLength; ++i) NV_Ith_S(theirs[k], i) = NV_Ith_S(ours[k], i) = u(rng);
    }
  }
  ~Pair() {
    for (N_Vector v : theirs) N_VDestroy(v);
    for (N_Vector v : ours) N_VDestroy(v);
    SUNContext_Free(&ctx);
  }
  void expect_same(const char* what) const {
    for (size_t k = 0; k < theirs.size(); ++k)
      EXPECT_EQ(0, std::memcmp(N_VGetArrayPointer(theirs[k]), N_VGetArrayPointer(ours[k]), kLength * sizeof(double)))
          << what << ": vector " << k;
  }
};

// Runs op on both sets and compares every vector and the returned value.
void same(const char* what, const std::function<double(std::vector<N_Vector>&)>& op) {
  Pair p(4);
  const double theirs = op(p.theirs), ours = op(p.ours);
  EXPECT_EQ(0, std::memcmp(&theirs, &ours, sizeof(double))) << what << ": " << theirs << " against " << ours;
  p.expect_same(what);
}

TEST(SundialsKernels, VectorOperationsGiveSundialsBits) {
  const std::vector<std::pair<double, double>> coefficients{{1, 1},   {1, -1}, {-1, 1}, {1, 0.3}, {0.3, 1},
                                                            {-1, 0.3}, {0.3, -1}, {0.7, 0.7}, {0.7, -0.7}, {0.3, 2.1}};
  for (auto [a, b] : coefficients) {
    same("linear sum", [=](auto& v) { return N_VLinearSum(a, v[0], b, v[1], v[2]), 0.0; });
    same("linear sum into x", [=](auto& v) { return N_VLinearSum(a, v[0], b, v[1], v[0]), 0.0; });
    same("linear sum into y", [=](auto& v) { return N_VLinearSum(a, v[0], b, v[1], v[1]), 0.0; });
    same("scale", [=](auto& v) { return N_VScale(a, v[0], v[1]), 0.0; });
    same("scale in place", [=](auto& v) { return N_VScale(b, v[0], v[0]), 0.0; });
  }
  same("const", [](auto& v) { return N_VConst(0.25, v[0]), 0.0; });
  same("prod", [](auto& v) { return N_VProd(v[0], v[1], v[2]), 0.0; });
  same("div", [](auto& v) { return N_VDiv(v[0], v[1], v[2]), 0.0; });
  same("abs", [](auto& v) { return N_VAbs(v[0], v[1]), 0.0; });
  same("inv", [](auto& v) { return N_VInv(v[0], v[1]), 0.0; });
  same("add const", [](auto& v) { return N_VAddConst(v[0], -0.5, v[1]), 0.0; });
  same("max norm", [](auto& v) { return N_VMaxNorm(v[0]); });
  same("wrms norm", [](auto& v) { return N_VWrmsNorm(v[0], v[1]); });
  same("weighted square sum", [](auto& v) { return N_VWSqrSumLocal(v[0], v[1]); });
  for (double c0 : {1.0, -1.0, 0.6}) {
    same("linear combination", [=](auto& v) {
      double c[] = {c0, -1.0, 1.0, 0.4};
      return N_VLinearCombination(3, c, v.data() + 1, v[0]), 0.0;
    });
    same("linear combination into X0", [=](auto& v) {
      double c[] = {c0, 0.3, -1.0, 1.0};
      return N_VLinearCombination(4, c, v.data(), v[0]), 0.0;
    });
  }
  same("scale add multi", [](auto& v) {
    double a[] = {1.0, -0.3};
    N_Vector y[] = {v[1], v[2]}, z[] = {v[3], v[2]};
    return N_VScaleAddMulti(2, a, v[0], y, z), 0.0;
  });
  same("linear sum vector array", [](auto& v) {
    N_Vector x[] = {v[0], v[1]}, y[] = {v[2], v[3]}, z[] = {v[2], v[0]};
    return N_VLinearSumVectorArray(2, 0.5, x, -0.5, y, z), 0.0;
  });
  same("scale vector array", [](auto& v) {
    double c[] = {-1.0, 0.7};
    N_Vector x[] = {v[0], v[1]}, z[] = {v[2], v[1]};
    return N_VScaleVectorArray(2, c, x, z), 0.0;
  });
  same("const vector array", [](auto& v) {
    N_Vector z[] = {v[0], v[3]};
    return N_VConstVectorArray(2, 1.5, z), 0.0;
  });
  same("wrms norm vector array", [](auto& v) {
    N_Vector x[] = {v[0], v[1]}, w[] = {v[2], v[3]};
    double norms[2];
    N_VWrmsNormVectorArray(2, x, w, norms);
    return norms[0] + 3.0 * norms[1];
  });
}

TEST(SundialsKernels, DenseMatrixOperationsGiveSundialsBits) {
  SUNContext ctx;
  SUNContext_Create(nullptr, &ctx);
  const int n = 9;
  SUNMatrix theirs = SUNDenseMatrix(n, n, ctx), ours = SUNDenseMatrix(n, n, ctx);
  use_compiled_kernels(ours);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < n * n; ++k) SM_DATA_D(theirs)[k] = SM_DATA_D(ours)[k] = u(rng);
  auto expect_same = [&](SUNMatrix a, SUNMatrix b, const char* what) {
    EXPECT_EQ(0, std::memcmp(SM_DATA_D(a), SM_DATA_D(b), n * n * sizeof(double))) << what;
  };
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatScaleAddI(-0.37, theirs));
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatScaleAddI(-0.37, ours));
  expect_same(theirs, ours, "scale add identity");
  SUNMatrix their_copy = SUNMatClone(theirs), our_copy = SUNMatClone(ours);
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatCopy(theirs, their_copy));
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatCopy(ours, our_copy));
  expect_same(their_copy, our_copy, "copy");
  // The clone has the kernels too: scale-add on it still matches.
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatScaleAddI(2.5, their_copy));
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatScaleAddI(2.5, our_copy));
  expect_same(their_copy, our_copy, "scale add identity on the clone");
  EXPECT_EQ(our_copy->ops->scaleaddi, ours->ops->scaleaddi);
  SUNMatrix wrong = SUNDenseMatrix(n, n + 1, ctx);
  EXPECT_EQ(SUNMAT_ILL_INPUT, SUNMatCopy(ours, wrong));
  ASSERT_EQ(SUNMAT_SUCCESS, SUNMatZero(our_copy));
  for (int k = 0; k < n * n; ++k) EXPECT_EQ(0.0, SM_DATA_D(our_copy)[k]);
  for (SUNMatrix m : {theirs, ours, their_copy, our_copy, wrong}) SUNMatDestroy(m);
  SUNContext_Free(&ctx);
}

}  // namespace
