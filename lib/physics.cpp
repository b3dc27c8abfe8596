#include "atmolut/physics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadrature.h"

namespace atmolut {

std::vector<double> legendre_moments(const Component& component, int max_order) {
  std::vector<double> m(max_order + 1, 0.0);
  if (component.phase == PhaseKind::rayleigh) {  // 1/(4 pi) (1 + P_2 / 2)
    m[0] = 1.0;
    if (max_order >= 2) m[2] = 0.1;
    return m;
  }
  // In u = sin(theta / 2), nu = 1 - 2 u^2: a forward peak some (1 - g) wide in theta is as wide
  // in u. Gauss-Legendre panels of width 1/256 (8 nodes each, to l = 2000), the first of them
  // graded geometrically down to 2^-30 for peaks far narrower than a panel (g near 1).
  static const detail::GaussLegendre rule(8);
  constexpr int kPanels = 256, kGraded = 22;
  auto panel = [&](double a, double b) {
    for (size_t k = 0; k < rule.nodes.size(); ++k) {
      const double u = 0.5 * (a + b) + 0.5 * (b - a) * rule.nodes[k];
      const double nu = 1.0 - 2.0 * u * u;
      const double f = component_phase(component, nu) * 0.5 * (b - a) * rule.weights[k] * 4.0 * u * 2.0 * std::numbers::pi;
      double p0 = 1.0, p1 = nu;
      m[0] += f;
      if (max_order >= 1) m[1] += f * nu;
      for (int l = 1; l < max_order; ++l) {
        const double p2 = ((2.0 * l + 1.0) * nu * p1 - l * p0) / (l + 1.0);
        m[l + 1] += f * p2;
        p0 = p1;
        p1 = p2;
      }
    }
  };
  double lo = 0.0;
  for (int k = kGraded; k > 0; --k) {
    const double hi = std::ldexp(1.0, -k - 8);
    panel(lo, hi);
    lo = hi;
  }
  panel(lo, 1.0 / kPanels);
  for (int i = 1; i < kPanels; ++i) panel(double(i) / kPanels, double(i + 1) / kPanels);
  return m;
}

PhaseMoments phase_moments(const Component& component) {
  const std::vector<double> m = legendre_moments(component, 2);
  return {m[1], m[2]};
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

Rgb sun_limb_darkening_exponent(const Rgb& wavelengths_nm) {
  Rgb alpha;
  for (int c = 0; c < 3; ++c) alpha[c] = std::max(0.0, -0.023 + 0.292 / (wavelengths_nm[c] * 1e-3));
  return alpha;
}

double sun_disk_cos_factor(double c, double alpha) {
  return c < -alpha ? 0.0 : (c > alpha ? c : (c + alpha) * (c + alpha) / (4.0 * alpha));
}

Rgb sun_disk_radiance(const AtmosphereParams& params, double sin_view_sun, double cos_view_sun) {
  const double sin_r = std::sin(params.sun_angular_radius);
  const double rho = sin_view_sun / sin_r;  // the fraction of the disk's radius
  if (!(cos_view_sun > 0.0) || !(rho < 1.0)) return Rgb(0.0);
  const double mu_disk = std::sqrt(1.0 - rho * rho);
  const Rgb alpha = sun_limb_darkening_exponent(params.wavelengths_nm);
  Rgb radiance;
  for (int c = 0; c < 3; ++c)
    radiance[c] = params.solar_irradiance[c] * (alpha[c] + 2.0) / (2.0 * std::numbers::pi * sin_r * sin_r) *
                  std::pow(mu_disk, alpha[c]);
  return radiance;
}

}  // namespace atmolut
