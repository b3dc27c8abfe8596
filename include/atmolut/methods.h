#pragma once
// Direct per-ray methods that need no in-scatter LUT: the seed paper's nested loops and the
// one-loop ray-march over the optical-depth LUT. Both use the point sun with the planet's shadow.
#include "atmolut/geometry.h"
#include "atmolut/lut_set.h"
#include "atmolut/reference.h"

namespace atmolut {

struct SeedSamples {
  int in_scatter = 30;     // N_in: in-scatter points along the view ray
  int optical_depth = 20;  // N_od: points of each optical-depth march (to the sun, to the camera)
};

// The seed paper's Algorithms 1 and 2 done right: midpoint samples (no N/(N-1) step bias), the
// phase functions, every modelled component. At each of N_in points a fresh N_od-point march
// towards the sun and another back to the camera: N_in (2 N_od + 1) density evaluations.
RadianceTransmittance seed_single_scattering(const AtmosphereParams& params, const AirSegment& segment,
                                             const SeedSamples& samples = {});

// One loop of N_in midpoint in-scatter samples; every transmittance (to the camera, to the sun,
// of the whole segment) comes from the optical-depth LUT.
RadianceTransmittance raymarch_single_scattering(const LutSet& luts, const AirSegment& segment,
                                                 int in_scatter_samples = 30);

}  // namespace atmolut
