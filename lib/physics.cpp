#include "atmolut/physics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadrature.h"

namespace atmolut {

PhaseMoments phase_moments(const Component& component) {
  // Gauss-Legendre panels graded geometrically towards nu = 1, where a forward peak of width
  // about (1 - g)^2 / g lives: [-1, 0], then [1 - 4^-k, 1 - 4^-(k+1)] down to 1e-13 of it.
  static const detail::GaussLegendre rule(16);
  PhaseMoments out;
  auto panel = [&](double a, double b) {
    for (size_t i = 0; i < rule.nodes.size(); ++i) {
      const double nu = 0.5 * (a + b) + 0.5 * (b - a) * rule.nodes[i];
      const double w = 0.5 * (b - a) * rule.weights[i] * 2.0 * std::numbers::pi * component_phase(component, nu);
      out.chi1 += w * nu;
      out.chi2 += w * 0.5 * (3.0 * nu * nu - 1.0);
    }
  };
  panel(-1.0, 0.0);
  double lo = 0.0;
  for (int k = 0; k < 22; ++k) {
    const double hi = 1.0 - std::pow(4.0, -(k + 1));
    panel(lo, hi);
    lo = hi;
  }
  panel(lo, 1.0);
  return out;
}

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
