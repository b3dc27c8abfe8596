#include "atmolut/lut_set.h"

#include "atmolut/geometry.h"
#include "quadrature.h"
#include "sun_disk.h"

namespace atmolut {

LutSet::LutSet(AtmosphereParams params, OpticalDepthLut optical_depth)
    : params_(std::move(params)), optical_depth_(std::move(optical_depth)), extinction_(params_) {}

Rgb LutSet::transmittance_to_top(double r, double mu) const {
  return extinction_.transmittance(optical_depth_.column_to_top(r, mu));
}

Rgb LutSet::transmittance_along(double r, double mu, double d, bool ray_hits_ground) const {
  return extinction_.transmittance(optical_depth_.column_along(r, mu, d, ray_hits_ground));
}

Rgb LutSet::transmittance_to_point_sun(double r, double mu_s) const {
  r = clamp_radius(r, params_.bottom_radius, params_.top_radius);
  if (ray_intersects_ground(r, mu_s, params_.bottom_radius)) return Rgb(0.0);
  return transmittance_to_top(r, mu_s);
}

Rgb LutSet::transmittance_to_sun(double r, double mu_s) const {
  // Eight chords: across a disk cut by the horizon the transmittance spans decades; 4 chords
  // missed the converged average by 5 %, 8 by 0.05 % (test_lut.cpp, sun-disk test).
  static const detail::GaussLegendre rule(8);
  r = clamp_radius(r, params_.bottom_radius, params_.top_radius);
  return detail::sun_disk_average<Rgb>(r, mu_s, params_.bottom_radius, params_.sun_angular_radius, rule,
                                       [&](double mu) { return transmittance_to_top(r, mu); });
}

LutSet bake(const AtmosphereParams& params, const BakeOptions& options) {
  validate(params);
  return LutSet(params, bake_optical_depth_lut(params, options));
}

}  // namespace atmolut
