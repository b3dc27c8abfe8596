#pragma once
// The physical model (docs/physics.md): density profiles, phase functions, column
// densities and the optical depth and transmittance they give.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "atmolut/params.h"

namespace atmolut {

// Density relative to the peak at altitude_m above the ground sphere, in [0, 1].
double density_at_altitude(const DensityProfile& profile, double altitude_m, double thickness_m);

// Phase functions, normalised over the sphere (per steradian); nu = cosine of the scattering angle.
// Inline: the orders of scattering evaluate them for every pair of directions.
inline double rayleigh_phase(double nu) { return 3.0 / (16.0 * std::numbers::pi) * (1.0 + nu * nu); }
inline double cornette_shanks_phase(double nu, double g) {
  const double g2 = g * g;
  const double denom = std::max(1.0 + g2 - 2.0 * g * nu, 1e-300);
  return 3.0 / (8.0 * std::numbers::pi) * (1.0 - g2) * (1.0 + nu * nu) / ((2.0 + g2) * denom * std::sqrt(denom));
}
inline double henyey_greenstein_phase(double nu, double g) {
  const double g2 = g * g;
  const double denom = std::max(1.0 + g2 - 2.0 * g * nu, 1e-300);
  return (1.0 - g2) / (4.0 * std::numbers::pi * denom * std::sqrt(denom));
}
// The phase function of a kind with asymmetry g (ignored by Rayleigh); 0 for none.
inline double phase_function(PhaseKind kind, double g, double nu) {
  switch (kind) {
    case PhaseKind::rayleigh: return rayleigh_phase(nu);
    case PhaseKind::cornette_shanks: return cornette_shanks_phase(nu, g);
    case PhaseKind::henyey_greenstein: return henyey_greenstein_phase(nu, g);
    case PhaseKind::none: return 0.0;
  }
  return 0.0;
}
inline double component_phase(const Component& component, double nu) {
  return phase_function(component.phase, component.g, nu);
}

// Legendre moments chi_l = 2 pi int_{-1}^{1} P(nu) P_l(nu) dnu, l = 0..max_order, of a
// component's phase function (chi_0 = 1): a light field's l-th harmonic scatters into chi_l
// times itself (Funk-Hecke). Rayleigh's are 1, 0, 1/10 and no more; Henyey-Greenstein's g^l.
std::vector<double> legendre_moments(const Component& component, int max_order);
// The first two, which the fast mode's last scattering uses.
struct PhaseMoments {
  double chi1 = 0.0, chi2 = 0.0;
};
PhaseMoments phase_moments(const Component& component);

// Column density (metres of air at peak density) of each component, indexed by ComponentId;
// unmodelled components stay 0.
struct Columns {
  std::array<double, kComponentCount> m{};
  double& operator[](ComponentId id) { return m[static_cast<int>(id)]; }
  double operator[](ComponentId id) const { return m[static_cast<int>(id)]; }
  Columns& operator+=(const Columns& o) {
    for (int i = 0; i < kComponentCount; ++i) m[i] += o.m[i];
    return *this;
  }
  Columns operator+(const Columns& o) const {
    Columns c = *this;
    return c += o;
  }
  Columns operator-(const Columns& o) const {
    Columns c;
    for (int i = 0; i < kComponentCount; ++i) c.m[i] = m[i] - o.m[i];
    return c;
  }
  Columns operator*(double s) const {
    Columns c;
    for (int i = 0; i < kComponentCount; ++i) c.m[i] = m[i] * s;
    return c;
  }
};

// Density of every component at one altitude.
Columns densities_at_altitude(const AtmosphereParams& params, double altitude_m);

// exp(-optical depth) per channel, exactly 0 past exp's range (never NaN).
inline Rgb exp_neg(const Rgb& optical_depth) {
  Rgb t;
  for (int c = 0; c < 3; ++c) t[c] = optical_depth[c] < 700.0 ? std::exp(-optical_depth[c]) : 0.0;
  return t;
}

// The sun's limb darkening, Hestroffer and Magnan 1998 (A&A 333, 338): the disk's radiance at
// mu_disk (the cosine of the emergent angle on the sun, 1 at the disk's centre, 0 at its limb)
// is I(1) mu_disk^alpha, with alpha = -0.023 + 0.292 / lambda (lambda in micrometres, their
// fit over 0.4 to 1.5 um). Per channel, from the wavelengths.
Rgb sun_limb_darkening_exponent(const Rgb& wavelengths_nm);

// The average of max(cos, 0) over the sun's disk for a surface whose normal is at cosine
// cos_normal_sun to the sun's centre (Bruneton 2017's smooth form): 0 below -alpha, the cosine
// above alpha, (c + alpha)^2 / (4 alpha) between (alpha: the sun's angular radius).
double sun_disk_cos_factor(double cos_normal_sun, double sun_angular_radius);

// Radiance of the sun's disk before the atmosphere, along a view whose angle from the sun's
// centre has sine sin_view_sun (the cross product's length: exact in float at these angles) and
// cosine cos_view_sun; 0 off the disk. The limb-darkened disk is normalized so that its
// integral over the disk's solid angle is the solar irradiance: I(1) = E (alpha + 2) /
// (2 pi sin^2 r_sun) (the disk taken flat; off by under (r_sun)^2 / 4, 5e-6 for the sun). The
// same rule is atmo_sun_disk_radiance in the shared GLSL.
Rgb sun_disk_radiance(const AtmosphereParams& params, double sin_view_sun, double cos_view_sun);

// Extinction coefficients per component, taken once from the parameters (0 where unmodelled).
struct Extinction {
  std::array<Rgb, kComponentCount> per_component{};
  explicit Extinction(const AtmosphereParams& params);
  // Optical depth sum_c extinction_c * column_c.
  Rgb optical_depth(const Columns& columns) const {
    Rgb tau(0.0);
    // A column can come out a hair below 0 from a LUT difference; optical depth cannot.
    for (int i = 0; i < kComponentCount; ++i) tau += per_component[i] * std::max(columns.m[i], 0.0);
    return tau;
  }
  // exp(-optical depth), exactly 0 past exp's range (never NaN).
  Rgb transmittance(const Columns& columns) const { return exp_neg(optical_depth(columns)); }
};

// Scattering coefficient times phase per component for one scattering angle, taken once per ray;
// at(densities) is the fraction of sunlight scattered into the view per metre and steradian.
struct ScatteringPhase {
  std::array<Rgb, kComponentCount> per_component{};
  ScatteringPhase(const AtmosphereParams& params, double nu);
  Rgb at(const Columns& densities) const;
};


// Radiance (units of solar_irradiance per steradian) and transmittance along a ray.
struct RadianceTransmittance {
  Rgb radiance{0.0};
  Rgb transmittance{1.0};
};

}  // namespace atmolut
