#include "atmolut/methods.h"

#include <algorithm>

namespace atmolut {

namespace {

// Midpoint-rule column densities over the first d metres of the ray (r, mu) with n samples.
Columns midpoint_columns(const AtmosphereParams& params, double r, double mu, double d, int n) {
  Columns c;
  const double dt = d / n;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * dt;
    c += densities_at_altitude(params, radius_at(r, mu, t) - params.bottom_radius);
  }
  return c * dt;
}

}  // namespace

RadianceTransmittance seed_single_scattering(const AtmosphereParams& params, const AirSegment& seg,
                                             const SeedSamples& samples) {
  RadianceTransmittance out;
  if (!seg.in_air) return out;
  const int n_in = std::max(samples.in_scatter, 1), n_od = std::max(samples.optical_depth, 1);
  const Extinction extinction(params);
  const ScatteringPhase scattering(params, seg.nu);
  const double dt = seg.length / n_in;
  Rgb sum(0.0);
  for (int i = 0; i < n_in; ++i) {
    const double t = (i + 0.5) * dt;
    const double r_t = clamp_radius(radius_at(seg.r, seg.mu, t), params.bottom_radius, params.top_radius);
    const double mu_s_t = mu_s_at(seg.r, seg.mu_s, seg.nu, t, r_t);
    if (ray_intersects_ground(r_t, mu_s_t, params.bottom_radius)) continue;
    Columns path = midpoint_columns(params, r_t, mu_s_t, distance_to_top_boundary(r_t, mu_s_t, params.top_radius), n_od);
    path += midpoint_columns(params, seg.r, seg.mu, t, n_od);
    sum += scattering.at(densities_at_altitude(params, r_t - params.bottom_radius)) * extinction.transmittance(path);
  }
  out.radiance = sum * dt * params.solar_irradiance;
  out.transmittance = extinction.transmittance(midpoint_columns(params, seg.r, seg.mu, seg.length, n_od));
  return out;
}

RadianceTransmittance raymarch_single_scattering(const LutSet& luts, const AirSegment& seg,
                                                 int in_scatter_samples) {
  RadianceTransmittance out;
  if (!seg.in_air) return out;
  const AtmosphereParams& params = luts.params();
  const int n = std::max(in_scatter_samples, 1);
  const ScatteringPhase scattering(params, seg.nu);
  const double dt = seg.length / n;
  const OpticalDepthLut& od = luts.optical_depth();
  const Columns start = od.ray_start_column(seg.r, seg.mu, seg.ray_hits_ground);  // once per ray
  Rgb sum(0.0);
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * dt;
    const double r_t = clamp_radius(radius_at(seg.r, seg.mu, t), params.bottom_radius, params.top_radius);
    const double mu_s_t = mu_s_at(seg.r, seg.mu_s, seg.nu, t, r_t);
    const Rgb to_sun = luts.transmittance_to_point_sun(r_t, mu_s_t);
    if (to_sun == Rgb(0.0)) continue;
    const Rgb to_camera = luts.transmittance_of(od.column_along_from(start, seg.r, seg.mu, t, seg.ray_hits_ground));
    sum += scattering.at(densities_at_altitude(params, r_t - params.bottom_radius)) * to_camera * to_sun;
  }
  out.radiance = sum * dt * params.solar_irradiance;
  out.transmittance =
      luts.transmittance_of(od.column_along_from(start, seg.r, seg.mu, seg.length, seg.ray_hits_ground));
  return out;
}

}  // namespace atmolut
