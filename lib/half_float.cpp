#include "half_float.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>

#include "atmolut/error.h"

namespace atmolut::detail {

namespace {

// Our own rounding, not a kept library's: GLM's packHalf1x16 rounds ties away from zero (30,720
// normal and 1,024 subnormal ties of the 2^32 floats come out one half-ulp off, e.g. 2049 ->
// 2050, 16392 -> 16400, which half_quantity_scales relies on rounding down), and Imath's half,
// which rounds ties to even, is OpenEXR's and may not enter the core. tests/test_half.cpp holds
// this equal to Imath's.

// binary32 fields: 1 sign bit, 8 exponent bits (bias 127), 23 mantissa bits. binary16 keeps 10
// mantissa bits (bias 15), so a normal half is a float whose 13 lowest mantissa bits are 0.
constexpr std::uint32_t kSignBit = 0x80000000u;
constexpr std::uint32_t kFloatInfinity = 0x7f800000u;
constexpr std::uint32_t kMantissaMask = 0x007fffffu;
constexpr int kDroppedBits = 23 - 10;
constexpr std::uint32_t kDroppedMask = (1u << kDroppedBits) - 1u;
// The smallest normal half, 2^-14, and 2^16: the first magnitude past the largest finite half
// (65504) that rounding reaches, where it becomes infinity.
constexpr std::uint32_t kHalfMinNormal = (127u - 14u) << 23;
constexpr std::uint32_t kHalfOverflow = (127u + 16u) << 23;
// Below 2^-25 (half the smallest subnormal half, 2^-24) a value rounds to zero; 2^-25 itself is
// a tie that goes to the even neighbour, zero.
constexpr std::uint32_t kHalfUnderflowExponent = 127u - 25u;

float from_bits(std::uint32_t bits) { return std::bit_cast<float>(bits); }

}  // namespace

float round_to_half(float value) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(value);
  const std::uint32_t sign = bits & kSignBit;
  const std::uint32_t magnitude = bits & ~kSignBit;

  if (magnitude >= kFloatInfinity) {
    if (magnitude == kFloatInfinity) return value;
    // NaN: keep the payload's 10 high bits, and at least one bit so that it stays a NaN.
    std::uint32_t payload = (magnitude & kMantissaMask) >> kDroppedBits;
    if (payload == 0) payload = 1;
    return from_bits(sign | kFloatInfinity | (payload << kDroppedBits));
  }

  if (magnitude >= kHalfMinNormal) {
    // A normal half: drop the 13 low mantissa bits, rounding to nearest with ties to even (add
    // just under half a unit, plus one when the kept part is odd). A carry out of the mantissa
    // moves into the exponent, which is the correct result (the next binade's first value).
    const std::uint32_t kept_lsb = (magnitude >> kDroppedBits) & 1u;
    const std::uint32_t rounded = (magnitude + (kDroppedMask >> 1) + kept_lsb) & ~kDroppedMask;
    if (rounded >= kHalfOverflow) return from_bits(sign | kFloatInfinity);
    return from_bits(sign | rounded);
  }

  // A subnormal half: n * 2^-24 with n = |value| * 2^24 rounded to nearest, ties to even.
  const std::uint32_t exponent = magnitude >> 23;
  if (exponent < kHalfUnderflowExponent) return from_bits(sign);
  // |value| = significand * 2^(exponent - 150), so |value| * 2^24 = significand / 2^shift.
  const std::uint32_t significand = (magnitude & kMantissaMask) | (1u << 23);
  const std::uint32_t shift = 126u - exponent;  // 14 .. 24
  std::uint32_t n = significand >> shift;
  const std::uint32_t remainder = significand & ((1u << shift) - 1u);
  const std::uint32_t halfway = 1u << (shift - 1u);
  if (remainder > halfway || (remainder == halfway && (n & 1u) != 0)) ++n;
  // n <= 1024, so n * 2^-24 is exact (n = 1024 is the smallest normal half).
  const float result = static_cast<float>(n) * 0x1p-24f;
  return from_bits(sign | std::bit_cast<std::uint32_t>(result));
}

double half_storage_scale(double max_abs_value) {
  const double m = std::fabs(max_abs_value);
  if (!(m > 0.0) || !std::isfinite(m)) return 1.0;
  // m = fraction * 2^e with fraction in [0.5, 1): m * 2^k <= 2^15 holds for k = 15 - e, and for
  // k = 16 - e too when m is itself a power of two (fraction exactly 0.5).
  int e = 0;
  const double fraction = std::frexp(m, &e);
  int k = (fraction == 0.5 ? 16 : 15) - e;
  // Keep the scale a finite double (only a maximum below ~1e-303 would need more).
  k = std::min(k, 1023);
  return std::ldexp(1.0, k);
}

float half_stored_value(float value, double scale) {
  return round_to_half(static_cast<float>(static_cast<double>(value) * scale));
}

float value_from_half_stored(float stored, double scale) {
  return static_cast<float>(static_cast<double>(stored) / scale);
}

std::vector<double> half_quantity_scales(const std::vector<float>& texels, int quantities) {
  if (quantities < 1) throw Error("half-float storage: a table needs at least one quantity");
  const size_t group = size_t(quantities) * 3;
  if (texels.size() % group != 0)
    throw Error("half-float storage: " + std::to_string(texels.size()) + " values are not a whole number of " +
                std::to_string(quantities) + "-quantity RGB texels");
  std::vector<float> maxima(size_t(quantities), 0.0f);
  for (size_t i = 0; i < texels.size(); ++i) {
    const size_t q = (i % group) / 3;
    const float a = std::fabs(texels[i]);
    // An infinity makes the maximum infinite (scale 1); a NaN is skipped.
    if (a > maxima[q]) maxima[q] = a;
  }
  std::vector<double> scales(size_t(quantities), 1.0);
  for (size_t q = 0; q < scales.size(); ++q) {
    const float max = maxima[q];
    double scale = half_storage_scale(max);
    if (max > 0.0f && std::isfinite(max)) {
      // A scaled maximum in (16384, 16392] rounds down to 16384: the rounded table's maximum is
      // then a power of two whose own scale is twice this one. Take that scale (the maximum then
      // rounds to 32768, no overflow), so that rounding the rounded table finds it again.
      const float rounded_max = value_from_half_stored(half_stored_value(max, scale), scale);
      scale = half_storage_scale(rounded_max);
    }
    scales[q] = scale;
  }
  return scales;
}

void round_quantities_to_half(std::vector<float>& texels, int quantities, std::vector<double>& scales) {
  scales = half_quantity_scales(texels, quantities);
  const size_t group = size_t(quantities) * 3;
  for (size_t i = 0; i < texels.size(); ++i) {
    const double scale = scales[(i % group) / 3];
    texels[i] = value_from_half_stored(half_stored_value(texels[i], scale), scale);
  }
}

}  // namespace atmolut::detail
