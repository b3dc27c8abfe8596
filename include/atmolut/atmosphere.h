#pragma once
// An atmosphere with its baked optical-depth table: the transmittance that every evaluation and
// every bake reads, and what is derived from the parameters once (extinction, phase moments).
// LutSet adds the in-scatter tables to it; the bakers take this alone.
#include "atmolut/optical_depth_lut.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"

namespace atmolut {

class Atmosphere {
 public:
  Atmosphere(AtmosphereParams params, OpticalDepthLut optical_depth);

  const AtmosphereParams& params() const { return params_; }
  const OpticalDepthLut& optical_depth() const { return optical_depth_; }
  const Extinction& extinction() const { return extinction_; }
  // Legendre moments of each component's phase function (0 where unmodelled), taken once.
  const PhaseMoments& phase_moments(ComponentId id) const { return phase_moments_[static_cast<int>(id)]; }

  // exp(-optical depth) of columns looked up in the optical-depth table, in single precision like
  // its texels (four at once, lib/fast_exp.h): what every transmittance of the evaluation and the
  // bakes goes through. 0 below 1.6e-38.
  Rgb transmittance_of(const Columns& columns) const;
  // Transmittance from (r, mu) to the top (a ray that does not hit the ground).
  Rgb transmittance_to_top(double r, double mu) const;
  // transmittance_to_top from the optical-depth row at r and the ray's length d to the top, the
  // columns taken as the texels' floats (transmittance_of's figures, without its doubles).
  Rgb transmittance_to_top_at_distance(const OpticalDepthLut::RadiusRow& row, double d) const;
  // Transmittance over the first d metres of the ray (r, mu); ray_hits_ground decided once.
  Rgb transmittance_along(double r, double mu, double d, bool ray_hits_ground) const;
  // Transmittance from radius r to a point sun at mu_s: 0 in the planet's shadow.
  Rgb transmittance_to_point_sun(double r, double mu_s) const;
  // Transmittance to the sun averaged over its disk; the part below the horizon gives 0.
  Rgb transmittance_to_sun(double r, double mu_s) const;
  // Direct sunlight on a horizontal surface at radius r (disk-averaged transmittance, the part
  // of the disk below the horizon hidden), in units of solar_irradiance.
  Rgb sun_irradiance(double r, double mu_s) const;

 private:
  AtmosphereParams params_;
  OpticalDepthLut optical_depth_;
  Extinction extinction_;
  // The same per component in single precision, four lanes (R, G, B, 0) each: transmittance_of's
  // three multiply-adds.
  alignas(16) float extinction_lanes_[kComponentCount][4] = {};
  alignas(16) float channel_extinction_lanes_[4][4] = {};  // the same per channel of the optical-depth table
  PhaseMoments phase_moments_[kComponentCount];
};

}  // namespace atmolut
