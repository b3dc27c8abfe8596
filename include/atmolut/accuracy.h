#pragma once
// The error measures (docs/accuracy.md, section 1), and the standard ray sets the tests, `bench` and the bake's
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

// A view as a `query` row: camera altitude, view and sun zenith angles, azimuth from the sun
// (radians), and an optional segment length (< 0: to the top or the ground).
struct ViewAngles {
  double altitude_m = 0.0, view_zenith = 0.0, sun_zenith = 0.0, azimuth = 0.0, distance_m = -1.0;
  ViewRay ray(const AtmosphereParams& params) const;
};

// `count` views for the in-scatter tables, reproducible from `seed`, with suns down to
// max_sun_zenith_deg: a third random (cameras from the ground to 1600 shell thicknesses out:
// earth 1e8 m; a quarter of them on the ground), a third within 0.5 degrees of the horizon, a third in twilight (sun zenith 85 degrees
// to the lowest sun), half of those near the horizon too.
std::vector<ViewAngles> scattering_test_views(const AtmosphereParams& params, int count, std::uint64_t seed,
                                              double max_sun_zenith_deg);

// Views for multiple scattering against the Monte Carlo reference (docs/accuracy.md section
// 8.1): cameras on the ground, at 1/6 and 5/6 of the shell's thickness and in space twice the
// thickness above the top; the sun high (30 degrees), low (80) and set (96, or the preset's
// lowest sun if higher); six view zenith angles at three azimuths each (72 views).
std::vector<ViewAngles> multiple_scattering_test_views(const AtmosphereParams& params);

// Radiance and transmittance errors of one method over a set of views against reference values
// (docs/accuracy.md's measures: P90 from the reference set).
struct RadianceErrors {
  ErrorSummary radiance, transmittance;
  std::vector<double> per_row;  // radiance error per view
};
RadianceErrors compare_radiance(const std::vector<RadianceTransmittance>& values,
                                const std::vector<RadianceTransmittance>& reference);

}  // namespace atmolut
