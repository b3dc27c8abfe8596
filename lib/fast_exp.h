#pragma once
// exp of a handful of floats at once, four per SIMD register. A table lookup ends in up to 18 exps
// (log-space texels, log-space optical-depth columns, exp(-optical depth)); libm's expf is one
// call per value, a large part of a lookup's cost. A shader has exp in hardware; this is the
// CPU's stand-in for it. GCC and Clang vector extensions (SSE2 on x86-64, NEON on arm64); other
// compilers take libm's expf.
#include <cmath>
#include <cstdint>

namespace atmolut::detail {

#if defined(__GNUC__) || defined(__clang__)
typedef float Float4 __attribute__((vector_size(16)));
typedef int32_t Int4 __attribute__((vector_size(16)));

// exp of each lane. Relative error below 3e-7 (a few float ulps) for x in [-87, 88]; exactly 0
// below -87 (float's normal range ends at 1.2e-38) and for -inf; 88 and above give exp(88) =
// 1.65e38, never inf; NaN gives 0 (the callers' dropped lanes may hold NaN).
inline Float4 exp4(Float4 x) {
  constexpr float kLog2e = 1.44269504f, kLn2Hi = 0.693359375f, kLn2Lo = -2.12194440e-4f;
  constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: adding and subtracting it rounds to an integer
  const Int4 under = ~(x >= -87.0f);     // lanes of all ones where true; NaN lanes count as under
  const Int4 over = x > 88.0f;
  Float4 v = (Float4)(((Int4)x & ~(under | over)) | ((Int4)(Float4{} + 88.0f) & over));
  // Cody-Waite: v = k ln2 + r, |r| <= ln2 / 2, with ln2 split so k ln2_hi is exact in float.
  const Float4 k = (v * kLog2e + kRound) - kRound;
  const Float4 r = (v - k * kLn2Hi) - k * kLn2Lo;
  // Taylor series to r^7 (the first omitted term is below 0.35^8 / 8! = 5e-9), by Estrin's scheme:
  // pairs of terms in parallel, so the latency is that of 4 multiply-adds rather than 7.
  const Float4 r2 = r * r;
  const Float4 low = (r + 1.0f) + r2 * (r * (1.0f / 6.0f) + 0.5f);
  const Float4 high = (r * (1.0f / 120.0f) + 1.0f / 24.0f) + r2 * (r * (1.0f / 5040.0f) + 1.0f / 720.0f);
  const Float4 p = low + (r2 * r2) * high;
  // 2^k from its exponent bits; under lanes have v = 0 (k = 0) and are zeroed after.
  const Int4 scale = (__builtin_convertvector(k, Int4) + 127) << 23;
  return (Float4)((Int4)(p * (Float4)scale) & ~under);
}

// The smaller of each pair of lanes.
inline Float4 min4(Float4 a, Float4 b) {
  const Int4 a_less = a < b;
  return (Float4)(((Int4)a & a_less) | ((Int4)b & ~a_less));
}

// a's lane where x's lane is above -inf, else b's.
inline Float4 where_above_minus_inf(Float4 x, Float4 a, Float4 b) {
  const Int4 above = x > -__builtin_huge_valf();
  return (Float4)(((Int4)a & above) | ((Int4)b & ~above));
}

#else
// The same interface and ends without vector extensions: four floats, libm's expf each.
struct Float4 {
  float v[4];
  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }
};
inline Float4 exp4(Float4 x) {
  for (float& v : x.v) v = !(v >= -87.0f) ? 0.0f : std::exp(v < 88.0f ? v : 88.0f);
  return x;
}
inline Float4 operator+(Float4 a, Float4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] += b.v[i];
  return a;
}
inline Float4 operator-(Float4 a, Float4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] -= b.v[i];
  return a;
}
inline Float4& operator+=(Float4& a, Float4 b) { return a = a + b; }
inline Float4 min4(Float4 a, Float4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] = b.v[i] < a.v[i] ? b.v[i] : a.v[i];
  return a;
}
inline Float4 where_above_minus_inf(Float4 x, Float4 a, Float4 b) {
  for (int i = 0; i < 4; ++i) a.v[i] = x.v[i] > -HUGE_VALF ? a.v[i] : b.v[i];
  return a;
}
inline Float4 operator*(float s, Float4 a) {
  for (float& v : a.v) v *= s;
  return a;
}
#endif

}  // namespace atmolut::detail
