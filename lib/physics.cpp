#include "atmolut/physics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace atmolut {

double density_at_altitude(const DensityProfile& profile, double altitude_m, double thickness_m) {
  const double h = std::max(altitude_m, 0.0);
  switch (profile.kind) {
    case DensityKind::exponential:
      return std::exp(-h / profile.scale_height);
    case DensityKind::tent:
      return std::max(0.0, 1.0 - std::abs(h - profile.center) / (0.5 * profile.width));
    case DensityKind::seed: {
      const double x = std::clamp(h / thickness_m, 0.0, 1.0);
      return std::exp(-profile.falloff * x) * (1.0 - x);
    }
  }
  return 0.0;
}

Columns densities_at_altitude(const AtmosphereParams& params, double altitude_m) {
  Columns d;
  for (int i = 0; i < kComponentCount; ++i) {
    const auto& c = params.component(static_cast<ComponentId>(i));
    if (c) d.m[i] = density_at_altitude(c->density, altitude_m, params.thickness());
  }
  return d;
}

Extinction::Extinction(const AtmosphereParams& params) {
  for (int i = 0; i < kComponentCount; ++i) {
    const auto& c = params.component(static_cast<ComponentId>(i));
    if (c) per_component[i] = c->extinction();
  }
}




ScatteringPhase::ScatteringPhase(const AtmosphereParams& params, double nu) {
  for (int i = 0; i < kComponentCount; ++i) {
    const auto& c = params.component(static_cast<ComponentId>(i));
    if (c) per_component[i] = c->scattering * component_phase(*c, nu);
  }
}

Rgb ScatteringPhase::at(const Columns& densities) const {
  Rgb s(0.0);
  for (int i = 0; i < kComponentCount; ++i) s += per_component[i] * densities.m[i];
  return s;
}

}  // namespace atmolut
