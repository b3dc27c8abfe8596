#pragma once
// IEEE 754 binary16 ("half") storage of the in-scatter tables, without OpenEXR: the core rounds a
// table in memory exactly as a float16 file would give it back, so a set baked for float16 looks
// up the same values whether it comes from the bake or from disk.
//
// Half floats have 11 significant bits and a narrow range (normal from 2^-14 ~ 6.1e-5 up to
// 65504). Sky radiance for unit solar irradiance spans ~1 down to ~1e-9 in deep twilight, so each
// quantity is stored multiplied by a power of two that puts its maximum just under 2^15: the
// dimmest values (down to ~4e-9 of the maximum) stay normal, with ~5e-4 relative rounding error,
// and nothing overflows. A power of two keeps the scaling itself exact.
#include <vector>

namespace atmolut::detail {

// `value` rounded to the nearest binary16 value (ties to even), returned as a float: subnormal
// halves (multiples of 2^-24 below 2^-14) included, magnitudes from 65520 up overflow to infinity,
// below 2^-25 underflow to a zero of the same sign; NaN stays NaN. Equal bit for bit to the
// conversion float -> Imath::half -> float.
float round_to_half(float value);

// The power of two 2^k, the largest with max_abs_value * 2^k <= 32768 (2^15, half the largest
// finite half); 1 when max_abs_value is 0 or not finite.
double half_storage_scale(double max_abs_value);

// A value as stored in a float16 file with `scale` (round_to_half(value * scale)), and back.
float half_stored_value(float value, double scale);
float value_from_half_stored(float stored, double scale);

// The storage scale of each quantity of a table laid out as (texel, quantity, RGB): value index
// (texel * quantities + q) * 3 + c. It is half_storage_scale of the quantity's largest magnitude
// over all texels and channels, except where that maximum rounds down onto a power of two (the
// scaled maximum in (16384, 16392]): then twice that, the scale of the rounded maximum, so that
// rounding a rounded table again finds the same scales.
std::vector<double> half_quantity_scales(const std::vector<float>& texels, int quantities);

// Replaces every value v by value_from_half_stored(half_stored_value(v, s), s), s the scale of
// its quantity (half_quantity_scales, returned in `scales`): afterwards the table equals exactly
// what a float16 file written with those scales reads back. Idempotent: a second call finds the
// same scales and leaves every value as it is. Throws Error unless quantities >= 1 and the size
// is a multiple of quantities * 3.
void round_quantities_to_half(std::vector<float>& texels, int quantities, std::vector<double>& scales);

}  // namespace atmolut::detail
