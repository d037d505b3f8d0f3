// span_moment_away_from: which output intervals it keeps, against its definition
// written out interval by interval.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "postcapture/study/extremes.hpp"

using namespace postcapture;

namespace {

struct Case {
  std::vector<double> straight, folded;
  double margin;
};

class SpanMomentAwayFrom : public ::testing::TestWithParam<Case> {};

}  // namespace

// Each output interval alone carries the envelope's largest value in turn, so the
// result tells which intervals are kept: exactly those (t_k-1, t_k] (the first:
// t_0 alone) wholly more than the margin from every passage.
TEST_P(SpanMomentAwayFrom, KeepsTheIntervalsWhollyBeyondTheMargin) {
  const Case c = GetParam();
  const VecX t = VecX::LinSpaced(11, 0.0, 10.0);
  Extremes e;
  std::vector<double> avoid = c.straight;
  avoid.insert(avoid.end(), c.folded.begin(), c.folded.end());
  // The definition: interval k lies wholly more than the margin from every passage.
  auto kept = [&](Eigen::Index k) {
    const double start = t[k > 0 ? k - 1 : 0];
    for (const std::vector<double>* passages : {&c.straight, &c.folded})
      for (double tc : *passages)
        if (!(start > tc + c.margin || t[k] < tc - c.margin)) return false;
    return true;
  };
  bool any = false;
  for (Eigen::Index k = 0; k < t.size(); ++k) any = any || kept(k);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    e.span_moment_envelope = MatX::Zero(t.size(), 2);
    e.span_moment_envelope(k, 1) = 1.0;
    const double value = span_moment_away_from(e, t, avoid, c.margin);
    if (!any) EXPECT_TRUE(std::isnan(value)) << "k = " << k;
    else EXPECT_EQ(value, kept(k) ? 1.0 : 0.0) << "k = " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Passages, SpanMomentAwayFrom,
                         ::testing::Values(Case{{4.5}, {}, 1.0}, Case{{4.0}, {}, 1.0}, Case{{-3.0}, {}, 1.0},
                                           Case{{0.2}, {9.9}, 0.5}, Case{{}, {12.0}, 1.0}, Case{{}, {}, 1.0},
                                           Case{{5.0}, {}, 20.0}));

TEST(SpanMomentAwayFrom, NeedsAnEnvelopeRowPerOutputTime) {
  Extremes e;
  EXPECT_TRUE(std::isnan(span_moment_away_from(e, VecX::LinSpaced(3, 0.0, 2.0), {1.0}, 1.0)));  // no envelope
  e.span_moment_envelope = MatX::Ones(4, 1);
  EXPECT_THROW(span_moment_away_from(e, VecX::LinSpaced(3, 0.0, 2.0), {1.0}, 1.0), std::invalid_argument);
}
