// The lookups' four-wide exp (unit tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "../lib/fast_exp.h"

using namespace atmolut;

// The lookups' four-wide exp (lib/fast_exp.h) against libm's double exp: within 3e-7 relative over
// float's normal range, exact at 0 (a vacuum's transmittance is 1), 0 below it and for NaN, never
// inf.
TEST(FastExp, MatchesLibmAndClampsTheEnds) {
  double worst = 0.0;
  int n = 0;
  for (double x = -87.0; x <= 88.0; x += 3.1e-4, ++n) {
    const float xf = static_cast<float>(x);
    const detail::Float4 e = detail::exp4(detail::Float4{xf, -xf * 0.5f, xf * 1e-3f, 0.0f});
    worst = std::max(worst, std::abs(e[0] / std::exp(double(xf)) - 1.0));
    worst = std::max(worst, std::abs(e[1] / std::exp(double(-xf * 0.5f)) - 1.0));
    worst = std::max(worst, std::abs(e[2] / std::exp(double(xf * 1e-3f)) - 1.0));
    ASSERT_EQ(e[3], 1.0f);
  }
  EXPECT_GT(n, 500000);
  EXPECT_LT(worst, 3e-7);
  const float inf = std::numeric_limits<float>::infinity();
  const detail::Float4 ends = detail::exp4(detail::Float4{-87.5f, -inf, 88.7f, 1e30f});
  EXPECT_EQ(ends[0], 0.0f);
  EXPECT_EQ(ends[1], 0.0f);
  EXPECT_EQ(detail::exp4(detail::Float4{std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 0.0f})[0], 0.0f);
  for (int i : {2, 3}) {
    EXPECT_TRUE(std::isfinite(ends[i]));
    EXPECT_GT(ends[i], 1e38f);
  }
}
