#pragma once
// The error measures of design.md, and the standard ray sets the tests, `bench` and the bake's
// self-check use.
#include <cstdint>
#include <vector>

#include "atmolut/geometry.h"
#include "atmolut/lut_set.h"

namespace atmolut {

// p50, p99 and max of per-row errors, and how many rows were not finite (any is a failure).
struct ErrorSummary {
  double p50 = 0.0, p99 = 0.0, max = 0.0;
  std::size_t count = 0, non_finite = 0;
};
ErrorSummary summarize_errors(std::vector<double> per_row_errors);

// Per row, the largest over channels of |T - T_ref| / T_ref where T_ref >= 1e-3, else |T - T_ref|.
double transmittance_error(const Rgb& value, const Rgb& reference);
// Per row, the largest over channels of |L - L_ref| / max(L_ref, 1e-3 * p90_c), with p90_c the
// 90th percentile of the reference radiance of channel c over the set (see radiance_p90).
double radiance_error(const Rgb& value, const Rgb& reference, const Rgb& p90);
Rgb radiance_p90(const std::vector<Rgb>& reference_radiance);

// A ray in the (r, mu) form the LUTs use, with its segment length.
struct RadialRay {
  double r = 0.0, mu = 0.0, d = 0.0;
  bool ray_hits_ground = false;
};

// `count` rays, reproducible from `seed`: half random (altitudes biased low, random mu, full or
// cut segments), half within 0.5 degrees of the horizon.
std::vector<RadialRay> optical_depth_test_rays(const AtmosphereParams& params, int count, std::uint64_t seed);

// Transmittance error of the LUT set's optical-depth table against the reference on those rays.
ErrorSummary measure_transmittance_error(const LutSet& luts, const std::vector<RadialRay>& rays);

}  // namespace atmolut
