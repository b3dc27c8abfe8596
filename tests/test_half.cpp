// Half-float storage (lib/half_float.h): rounding equal to Imath's, the storage scale, and the
// per-quantity rounding of a table that a float16 file reproduces.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <Imath/half.h>

#include "../lib/half_float.h"
#include "atmolut/error.h"

namespace atmolut {
namespace {

using detail::half_quantity_scales;
using detail::half_storage_scale;
using detail::round_quantities_to_half;
using detail::round_to_half;

float imath_round(float v) { return static_cast<float>(Imath::half(v)); }

// Bit-for-bit equality with Imath; NaN only needs to stay NaN (the payload of a NaN depends on
// whether Imath uses the F16C instruction).
::testing::AssertionResult same_as_imath(float v) {
  const float ours = round_to_half(v), theirs = imath_round(v);
  if (std::isnan(theirs)) {
    if (std::isnan(ours)) return ::testing::AssertionSuccess();
  } else if (std::bit_cast<std::uint32_t>(ours) == std::bit_cast<std::uint32_t>(theirs)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "input " << v << " (bits 0x" << std::hex << std::bit_cast<std::uint32_t>(v)
                                       << "): round_to_half gives 0x" << std::bit_cast<std::uint32_t>(ours)
                                       << ", Imath::half 0x" << std::bit_cast<std::uint32_t>(theirs);
}

float next_up(float v) { return std::nextafter(v, std::numeric_limits<float>::infinity()); }
float next_down(float v) { return std::nextafter(v, -std::numeric_limits<float>::infinity()); }

TEST(HalfFloat, EdgeCases) {
  const float inf = std::numeric_limits<float>::infinity();
  const float cases[] = {0.0f, -0.0f, 1.0f, -1.0f, 65504.0f, 65519.0f, 65519.996f, 65520.0f, 65536.0f, 1e10f,
                         std::numeric_limits<float>::max(), inf, -inf, std::numeric_limits<float>::quiet_NaN(),
                         std::numeric_limits<float>::signaling_NaN(), -std::numeric_limits<float>::quiet_NaN(),
                         0x1p-14f, 0x1p-15f, 0x1p-24f, 0x1p-25f, next_up(0x1p-25f), next_down(0x1p-25f),
                         0x1.8p-25f, 0x1.8p-24f, 0x1.4p-24f, 0x1.cp-24f, 0x1.ffcp-15f, 0x1.ffep-15f, 0x1.fffp-15f,
                         std::numeric_limits<float>::min(), std::numeric_limits<float>::denorm_min(), 1e-30f,
                         3.14159265f, 2049.0f, 2050.0f, 2051.0f, 1.0f + 0x1p-11f, 1.0f + 0x1.8p-11f, 32768.0f,
                         16392.0f, 16391.0f, 16393.0f};
  for (float v : cases) {
    EXPECT_TRUE(same_as_imath(v));
    EXPECT_TRUE(same_as_imath(-v));
  }
  // The values that define the format.
  EXPECT_EQ(round_to_half(65519.0f), 65504.0f);
  EXPECT_EQ(round_to_half(65520.0f), inf);
  EXPECT_EQ(round_to_half(-65520.0f), -inf);
  EXPECT_EQ(round_to_half(0x1p-24f), 0x1p-24f);  // the smallest subnormal half
  EXPECT_EQ(round_to_half(0x1p-25f), 0.0f);      // a tie: to the even neighbour, zero
  EXPECT_EQ(round_to_half(next_up(0x1p-25f)), 0x1p-24f);
  EXPECT_EQ(round_to_half(0x1.8p-24f), 0x1p-23f);  // 1.5 ulp: a tie, to even (2)
  EXPECT_EQ(round_to_half(0x1.4p-24f), 0x1p-24f);
  EXPECT_EQ(round_to_half(1.0f + 0x1p-11f), 1.0f);                // tie to even
  EXPECT_EQ(round_to_half(1.0f + 0x1.8p-11f), 1.0f + 0x1p-10f);   // above the tie
  // Ties to even where rounding away from zero would give the odd neighbour (GLM's rounding).
  EXPECT_EQ(round_to_half(2049.0f), 2048.0f);
  EXPECT_EQ(round_to_half(-2049.0f), -2048.0f);
  EXPECT_EQ(round_to_half(2051.0f), 2052.0f);
  EXPECT_EQ(round_to_half(16392.0f), 16384.0f);  // half_quantity_scales relies on this one
  EXPECT_EQ(round_to_half(65488.0f), 65472.0f);  // the largest finite tie
  EXPECT_EQ(round_to_half(0x1.4p-23f), 0x1p-23f);  // a subnormal tie (2.5 steps of 2^-24)
  EXPECT_TRUE(std::signbit(round_to_half(-0x1p-25f)));
  EXPECT_TRUE(std::signbit(round_to_half(-1e-30f)));
  EXPECT_TRUE(std::isnan(round_to_half(std::numeric_limits<float>::signaling_NaN())));
}

// Every half value, the midpoints between neighbours (ties) and the floats just beside them.
TEST(HalfFloat, EveryHalfAndEveryTieMatchesImath) {
  for (std::uint32_t bits = 0; bits < 0x7c00u; ++bits) {
    const float h = static_cast<float>(Imath::half(Imath::half::FromBits, static_cast<std::uint16_t>(bits)));
    const float next = bits + 1 < 0x7c00u
                           ? static_cast<float>(Imath::half(Imath::half::FromBits, static_cast<std::uint16_t>(bits + 1)))
                           : 65536.0f;
    const float mid = 0.5f * (h + next);  // exact: halves have 11 significant bits
    for (float v : {h, next_up(h), next_down(h), mid, next_up(mid), next_down(mid)}) {
      ASSERT_TRUE(same_as_imath(v));
      ASSERT_TRUE(same_as_imath(-v));
    }
    ASSERT_EQ(round_to_half(h), h);
  }
}

// A deterministic spread over every float bit pattern (every exponent, NaNs and infinities
// included).
TEST(HalfFloat, ManyFloatsMatchImath) {
  std::uint64_t state = 0x9e3779b97f4a7c15ull;
  for (int i = 0; i < 2000000; ++i) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    const auto bits = static_cast<std::uint32_t>(state >> 32);
    ASSERT_TRUE(same_as_imath(std::bit_cast<float>(bits)));
  }
  // Every float of the binades where the rounding changes form: underflow and the smallest
  // subnormal, the largest subnormals (rounding up onto the smallest normal), and the top binade
  // with the overflow to infinity.
  for (auto [lo, hi] : {std::pair{0x1p-26f, 0x1p-24f}, std::pair{0x1p-15f, 0x1p-14f}, std::pair{32768.0f, 65536.0f}}) {
    for (std::uint32_t bits = std::bit_cast<std::uint32_t>(lo); bits <= std::bit_cast<std::uint32_t>(hi); ++bits)
      ASSERT_TRUE(same_as_imath(std::bit_cast<float>(bits)));
  }
}

TEST(HalfFloat, StorageScale) {
  EXPECT_EQ(half_storage_scale(0.0), 1.0);
  EXPECT_EQ(half_storage_scale(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_EQ(half_storage_scale(std::numeric_limits<double>::quiet_NaN()), 1.0);
  EXPECT_EQ(half_storage_scale(1.0), 32768.0);
  EXPECT_EQ(half_storage_scale(-1.0), 32768.0);
  EXPECT_EQ(half_storage_scale(1.5), 16384.0);
  EXPECT_EQ(half_storage_scale(32768.0), 1.0);
  EXPECT_EQ(half_storage_scale(32769.0), 0.5);
  EXPECT_EQ(half_storage_scale(65536.0), 0.5);
  EXPECT_EQ(half_storage_scale(1e-9), std::ldexp(1.0, 44));
  for (double max = 1e-40; max < 1e30; max *= 1.37) {
    const double s = half_storage_scale(max);
    int e = 0;
    EXPECT_EQ(std::frexp(s, &e), 0.5) << max;  // a power of two
    EXPECT_LE(max * s, 32768.0) << max;
    EXPECT_GT(max * s * 2.0, 32768.0) << max;  // the largest such
    // The dim end stays normal: 4e-9 of the maximum is above the smallest normal half.
    EXPECT_GE(max * 4e-9 * s, 0x1p-14) << max;
  }
}

// A table (texel, quantity, RGB) with smooth values from ~1 down to ~1e-9, the second quantity
// a hundred times dimmer.
std::vector<float> sky_like_table(size_t texels, int quantities) {
  std::vector<float> t(texels * size_t(quantities) * 3);
  for (size_t i = 0; i < texels; ++i)
    for (int q = 0; q < quantities; ++q)
      for (int c = 0; c < 3; ++c) {
        const double x = double(i) / double(texels - 1);
        const double v = std::pow(10.0, -9.0 * x) * (0.6 + 0.3 * std::sin(7.0 * x + c)) * std::pow(0.01, q);
        t[(i * size_t(quantities) + size_t(q)) * 3 + size_t(c)] = static_cast<float>(v);
      }
  return t;
}

TEST(HalfFloat, RoundQuantitiesMatchesAFloat16File) {
  const int nq = 3;
  const std::vector<float> original = sky_like_table(4001, nq);
  std::vector<float> rounded = original;
  std::vector<double> scales;
  round_quantities_to_half(rounded, nq, scales);
  ASSERT_EQ(scales.size(), size_t(nq));
  EXPECT_EQ(scales, half_quantity_scales(original, nq));
  for (int q = 0; q < nq; ++q) {
    float max = 0.0f;
    for (size_t i = size_t(q) * 3; i < original.size(); i += size_t(nq) * 3)
      for (int c = 0; c < 3; ++c) max = std::max(max, original[i + size_t(c)]);
    EXPECT_EQ(scales[size_t(q)], half_storage_scale(max)) << q;
  }
  for (size_t i = 0; i < original.size(); ++i) {
    const double s = scales[(i % (nq * 3)) / 3];
    // Exactly what writing v * s as a half and dividing it out again gives.
    const float file_value = static_cast<float>(double(imath_round(static_cast<float>(original[i] * s))) / s);
    ASSERT_EQ(std::bit_cast<std::uint32_t>(rounded[i]), std::bit_cast<std::uint32_t>(file_value)) << i;
    // 11 significant bits while the scaled value is a normal half (down to ~4e-9 of the
    // maximum), half a subnormal step below.
    ASSERT_LE(std::fabs(double(rounded[i]) - double(original[i])), std::max(original[i] * 0x1p-11, 0x1p-25 / s))
        << i << " " << original[i];
  }
}

TEST(HalfFloat, RoundQuantitiesIsIdempotent) {
  std::vector<std::vector<float>> tables{sky_like_table(999, 2), sky_like_table(10, 1)};
  // A maximum whose scaled value (16385) rounds down onto 16384, a power of two.
  tables.push_back({16385.0f / 32768.0f, 0.25f, 1e-6f, 3e-9f, 0.0f, 0.1f});
  // One just under the tie and one just over it, a tiny table and one with zeros only.
  tables.push_back({16392.0f, 1.0f, 2.0f});
  tables.push_back({16393.0f, 1.0f, 2.0f});
  tables.push_back({1e-30f, 3e-31f, 1e-38f});
  tables.push_back({0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f});
  for (size_t k = 0; k < tables.size(); ++k) {
    std::vector<float> once = tables[k];
    std::vector<double> scales_once, scales_twice;
    round_quantities_to_half(once, 1, scales_once);
    std::vector<float> twice = once;
    round_quantities_to_half(twice, 1, scales_twice);
    EXPECT_EQ(scales_once, scales_twice) << "table " << k;
    for (size_t i = 0; i < once.size(); ++i)
      EXPECT_EQ(std::bit_cast<std::uint32_t>(once[i]), std::bit_cast<std::uint32_t>(twice[i])) << k << " " << i;
  }
  // The tie case: the scale is that of the rounded maximum, and nothing overflows.
  std::vector<float> t = tables[2];
  std::vector<double> scales;
  round_quantities_to_half(t, 1, scales);
  EXPECT_EQ(scales[0], 65536.0);
  EXPECT_EQ(t[0], 0.5f);
  EXPECT_EQ(half_storage_scale(t[0]), scales[0]);
  // Zeros: scale 1.
  t = tables.back();
  round_quantities_to_half(t, 2, scales);
  EXPECT_EQ(scales, (std::vector<double>{1.0, 1.0}));
}

TEST(HalfFloat, RoundQuantitiesRefusesBadLayouts) {
  std::vector<float> t(7, 1.0f);
  std::vector<double> scales;
  EXPECT_THROW(round_quantities_to_half(t, 1, scales), Error);
  t.resize(6);
  EXPECT_THROW(round_quantities_to_half(t, 0, scales), Error);
  EXPECT_THROW(round_quantities_to_half(t, 4, scales), Error);
  EXPECT_NO_THROW(round_quantities_to_half(t, 2, scales));
}

}  // namespace
}  // namespace atmolut
