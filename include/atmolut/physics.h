#pragma once
// The physical model (physics.md section 1): density profiles, phase functions, column
// densities and the optical depth and transmittance they give.
#include <array>

#include "atmolut/params.h"

namespace atmolut {

// Density relative to the peak at altitude_m above the ground sphere, in [0, 1].
double density_at_altitude(const DensityProfile& profile, double altitude_m, double thickness_m);

// Phase functions, normalised over the sphere (per steradian); nu = cosine of the scattering angle.
double rayleigh_phase(double nu);
double cornette_shanks_phase(double nu, double g);
double henyey_greenstein_phase(double nu, double g);
double component_phase(const Component& component, double nu);

// Column density (metres of air at peak density) of each component, indexed by ComponentId;
// unmodelled components stay 0.
struct Columns {
  std::array<double, kComponentCount> m{};
  double& operator[](ComponentId id) { return m[static_cast<int>(id)]; }
  double operator[](ComponentId id) const { return m[static_cast<int>(id)]; }
  Columns& operator+=(const Columns& o);
  Columns operator+(const Columns& o) const;
  Columns operator-(const Columns& o) const;
  Columns operator*(double s) const;
};

// Density of every component at one altitude.
Columns densities_at_altitude(const AtmosphereParams& params, double altitude_m);

// Extinction coefficients per component, taken once from the parameters (0 where unmodelled).
struct Extinction {
  std::array<Rgb, kComponentCount> per_component{};
  explicit Extinction(const AtmosphereParams& params);
  // Optical depth sum_c extinction_c * column_c.
  Rgb optical_depth(const Columns& columns) const;
  // exp(-optical depth), exactly 0 past exp's range (never NaN).
  Rgb transmittance(const Columns& columns) const;
};

// Scattering coefficient times phase per component for one scattering angle, taken once per ray;
// at(densities) is the fraction of sunlight scattered into the view per metre and steradian.
struct ScatteringPhase {
  std::array<Rgb, kComponentCount> per_component{};
  ScatteringPhase(const AtmosphereParams& params, double nu);
  Rgb at(const Columns& densities) const;
};

Rgb exp_neg(const Rgb& optical_depth);

// Radiance (units of solar_irradiance per steradian) and transmittance along a ray.
struct RadianceTransmittance {
  Rgb radiance{0.0};
  Rgb transmittance{1.0};
};

}  // namespace atmolut
