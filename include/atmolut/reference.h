#pragma once
// Reference integrators: double precision, converged adaptive Gauss-Kronrod quadrature with the
// integrand's kinks (closest approach, density kinks, the planet's shadow) as panel edges and
// panels graded towards the densest air. No LUT is involved; tests and `query --method
// reference` compare everything else against these.
#include "atmolut/geometry.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"

namespace atmolut {

struct ReferenceOptions {
  double rel_tol = 1e-10;  // requested relative error of every integral
  int panel_split = 1;     // each initial panel cut into this many (a "halved step" test uses 2)
};

// Column density of each component along the segment from (r, mu) over distance d (in the air).
Columns reference_columns(const AtmosphereParams& params, double r, double mu, double d,
                          const ReferenceOptions& options = {});
// Transmittance along that segment.
Rgb reference_transmittance(const AtmosphereParams& params, double r, double mu, double d,
                            const ReferenceOptions& options = {});
// Transmittance from radius r to the top towards a point sun at mu_s; 0 in the planet's shadow.
Rgb reference_transmittance_to_point_sun(const AtmosphereParams& params, double r, double mu_s,
                                         const ReferenceOptions& options = {});
// Transmittance to the sun averaged over its disk (the part of the disk below the horizon
// contributes 0).
Rgb reference_transmittance_to_sun(const AtmosphereParams& params, double r, double mu_s,
                                   const ReferenceOptions& options = {});
// Single-scattered radiance along the air segment of a view ray, point sun, planet shadow.
RadianceTransmittance reference_single_scattering(const AtmosphereParams& params, const AirSegment& segment,
                                                  const ReferenceOptions& options = {});
RadianceTransmittance reference_single_scattering(const AtmosphereParams& params, const ViewRay& ray,
                                                  const ReferenceOptions& options = {});

}  // namespace atmolut
