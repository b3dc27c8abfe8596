#pragma once
// A baked set of LUTs with the atmosphere they were made for, and the evaluation functions that
// read them (the same formulas the shaders use).
#include "atmolut/bake.h"
#include "atmolut/optical_depth_lut.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"

namespace atmolut {

class LutSet {
 public:
  LutSet(AtmosphereParams params, OpticalDepthLut optical_depth);

  const AtmosphereParams& params() const { return params_; }
  const OpticalDepthLut& optical_depth() const { return optical_depth_; }
  const Extinction& extinction() const { return extinction_; }

  // Transmittance from (r, mu) to the top (a ray that does not hit the ground).
  Rgb transmittance_to_top(double r, double mu) const;
  // Transmittance over the first d metres of the ray (r, mu); ray_hits_ground decided once.
  Rgb transmittance_along(double r, double mu, double d, bool ray_hits_ground) const;
  // Transmittance from radius r to a point sun at mu_s: 0 in the planet's shadow.
  Rgb transmittance_to_point_sun(double r, double mu_s) const;
  // Transmittance to the sun averaged over its disk; the part below the horizon gives 0.
  Rgb transmittance_to_sun(double r, double mu_s) const;

 private:
  AtmosphereParams params_;
  OpticalDepthLut optical_depth_;
  Extinction extinction_;
};

// Bakes every table the parameters' scene needs (so far: the optical-depth LUT).
LutSet bake(const AtmosphereParams& params, const BakeOptions& options = {});

}  // namespace atmolut
