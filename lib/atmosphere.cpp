#include "atmolut/atmosphere.h"

#include <algorithm>
#include <cstring>

#include "atmolut/geometry.h"
#include "fast_exp.h"
#include "quadrature.h"
#include "sun_disk.h"

namespace atmolut {

Atmosphere::Atmosphere(AtmosphereParams params, OpticalDepthLut optical_depth)
    : params_(std::move(params)), optical_depth_(std::move(optical_depth)), extinction_(params_) {
  for (int i = 0; i < kComponentCount; ++i)
    for (int c = 0; c < 3; ++c) extinction_lanes_[i][c] = static_cast<float>(extinction_.per_component[i][c]);
  const std::vector<ComponentId>& channels = optical_depth_.channels();
  for (size_t k = 0; k < channels.size(); ++k)
    std::memcpy(channel_extinction_lanes_[k], extinction_lanes_[static_cast<int>(channels[k])], sizeof channel_extinction_lanes_[k]);
  if (params_.rayleigh) phase_moments_[int(ComponentId::rayleigh)] = atmolut::phase_moments(*params_.rayleigh);
  if (params_.mie) phase_moments_[int(ComponentId::mie)] = atmolut::phase_moments(*params_.mie);
}

namespace {
// exp(-optical depth), the depth capped at 1e4 (exp4 gives 0 from 87 on anyway).
Rgb transmittance_of_depth(const detail::Float4& tau) {
  const detail::Float4 t = detail::exp4(detail::Float4{} - detail::min4(tau, detail::Float4{1e4f, 1e4f, 1e4f, 1e4f}));
  return Rgb(t[0], t[1], t[2]);
}
}  // namespace

Rgb Atmosphere::transmittance_of(const Columns& columns) const {
  // Optical depth sum_c extinction_c max(column_c, 0) in float, like the texels the columns come
  // from. Each column is clamped to [0, 1e30] before its conversion (a finite double past float's
  // range would be undefined behaviour).
  detail::Float4 tau{};
  for (int i = 0; i < kComponentCount; ++i) {
    detail::Float4 e;
    std::memcpy(&e, extinction_lanes_[i], sizeof e);
    tau += static_cast<float>(std::clamp(columns.m[i], 0.0, 1e30)) * e;
  }
  return transmittance_of_depth(tau);
}

Rgb Atmosphere::transmittance_to_top_at_distance(const OpticalDepthLut::RadiusRow& row, double d) const {
  // transmittance_of's sum, channel by channel (the others add 0 there), in the same order.
  float columns[4];
  optical_depth_.channel_columns_to_top_at_distance(row, d, columns);
  detail::Float4 tau{};
  for (size_t k = 0; k < optical_depth_.channels().size(); ++k) {
    detail::Float4 e;
    std::memcpy(&e, channel_extinction_lanes_[k], sizeof e);
    tau += std::min(columns[k], 1e30f) * e;
  }
  return transmittance_of_depth(tau);
}

Rgb Atmosphere::transmittance_to_top(double r, double mu) const {
  return transmittance_of(optical_depth_.column_to_top(r, mu));
}

Rgb Atmosphere::transmittance_along(double r, double mu, double d, bool ray_hits_ground) const {
  return transmittance_of(optical_depth_.column_along(r, mu, d, ray_hits_ground));
}

Rgb Atmosphere::transmittance_to_point_sun(double r, double mu_s) const {
  r = clamp_radius(r, params_.bottom_radius, params_.top_radius);
  if (ray_intersects_ground(r, mu_s, params_.bottom_radius)) return Rgb(0.0);
  return transmittance_to_top(r, mu_s);
}

Rgb Atmosphere::transmittance_to_sun(double r, double mu_s) const {
  // Eight chords: across a disk cut by the horizon the transmittance spans decades, and a short
  // rule misses the average (test_lut.cpp, sun-disk test).
  static const detail::GaussLegendre rule(8);
  r = clamp_radius(r, params_.bottom_radius, params_.top_radius);
  return detail::sun_disk_average<Rgb>(r, mu_s, params_.bottom_radius, params_.sun_angular_radius, rule,
                                       [&](double mu) { return transmittance_to_top(r, mu); });
}

Rgb Atmosphere::sun_irradiance(double r, double mu_s) const {
  return params_.solar_irradiance * transmittance_to_sun(r, mu_s) * sun_disk_cos_factor(mu_s, params_.sun_angular_radius);
}

}  // namespace atmolut
