#pragma once
// Atmospheres and a quadrature shared by the test suites.
#include <numbers>
#include <vector>

#include <atmolut/params.h>

#include "../lib/quadrature.h"

namespace atmolut::test {

// Earth's coefficients on a planet of radius 1e9 m (plane-parallel in effect), sun at the
// zenith, nothing absorbs (no ozone, Mie extinction = scattering), black ground: energy is
// conserved exactly.
inline AtmosphereParams conservative_plane_parallel() {
  AtmosphereParams p = preset("earth");
  p.bottom_radius = 1e9;
  p.top_radius = 1e9 + 6e4;
  p.ozone.reset();
  p.mie->absorption = Rgb(0.0);
  p.ground_albedo = Rgb(0.0);
  return p;
}

// Earth made extreme (docs/physics.md, section 8): Mie g of 0 and 0.999, a vertical optical depth of
// 1e4, scale heights of 1 m and of 1e6 m (beyond the shell), a 1 m thick atmosphere, a 1e9 m
// planet.
inline std::vector<AtmosphereParams> extreme_atmospheres() {
  std::vector<AtmosphereParams> atmospheres;
  for (double g : {0.0, 0.999}) {
    AtmosphereParams p = preset("earth");
    p.mie->g = g;
    atmospheres.push_back(p);
  }
  {
    AtmosphereParams p = preset("earth");
    p.rayleigh->scattering = Rgb(1e4 / 8000.0);  // vertical optical depth 1e4
    atmospheres.push_back(p);
  }
  for (double H : {1.0, 1e6}) {
    AtmosphereParams p = preset("earth");
    p.rayleigh->density.scale_height = H;
    p.mie->density.scale_height = H;
    atmospheres.push_back(p);
  }
  {
    AtmosphereParams p = preset("earth");
    p.top_radius = p.bottom_radius + 1.0;
    atmospheres.push_back(p);
  }
  {
    AtmosphereParams p = preset("earth");
    p.bottom_radius = 1e9;
    p.top_radius = 1e9 + 6e4;
    atmospheres.push_back(p);
  }
  return atmospheres;
}

// 2 pi * integral over mu in (0, 1) of L(mu) mu (an azimuthally symmetric radiance) by n-point
// Gauss-Legendre in mu; radiance(mu) returns an Rgb.
template <class F>
Rgb hemisphere_flux_of(int n, F&& radiance) {
  const detail::GaussLegendre rule(n);
  Rgb s(0.0);
  for (int i = 0; i < n; ++i) {
    const double mu = 0.5 * (rule.nodes[i] + 1.0);
    s += 2.0 * std::numbers::pi * 0.5 * rule.weights[i] * mu * radiance(mu);
  }
  return s;
}

}  // namespace atmolut::test
