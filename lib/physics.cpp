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

double rayleigh_phase(double nu) {
  return 3.0 / (16.0 * std::numbers::pi) * (1.0 + nu * nu);
}

double cornette_shanks_phase(double nu, double g) {
  const double g2 = g * g;
  const double denom = std::max(1.0 + g2 - 2.0 * g * nu, 1e-300);
  return 3.0 / (8.0 * std::numbers::pi) * (1.0 - g2) * (1.0 + nu * nu) /
         ((2.0 + g2) * denom * std::sqrt(denom));
}

double henyey_greenstein_phase(double nu, double g) {
  const double g2 = g * g;
  const double denom = std::max(1.0 + g2 - 2.0 * g * nu, 1e-300);
  return (1.0 - g2) / (4.0 * std::numbers::pi * denom * std::sqrt(denom));
}

double component_phase(const Component& component, double nu) {
  switch (component.phase) {
    case PhaseKind::rayleigh: return rayleigh_phase(nu);
    case PhaseKind::cornette_shanks: return cornette_shanks_phase(nu, component.g);
    case PhaseKind::henyey_greenstein: return henyey_greenstein_phase(nu, component.g);
    case PhaseKind::none: return 0.0;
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
