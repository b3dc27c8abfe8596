#pragma once
// The in-scatter bakers' grids (internal header): quadrature directions about a point, the
// texels of a 4D table, and the ground's irradiance by the sun's angle. Shared by the transfer,
// scattering, orders-of-scattering and irradiance bakers.
#include <algorithm>
#include <cmath>
#include <vector>

#include "atmolut/geometry.h"
#include "atmolut/scattering_lut.h"

namespace atmolut::detail {

// The orders of scattering's azimuths about each point (bake_orders_of_scattering's density).
inline constexpr int kDensityAzimuths = 24;
// Azimuths on which order 2's and 3's peaked light is taken (see the density), and the fast
// mode's order 1 Mie light.
inline constexpr int kPeakedAzimuths = 4 * kDensityAzimuths;

// Gauss-Legendre directions over the sphere, split at the horizon of radius r so that no node
// straddles the jump between sky and ground radiance; azimuth phi about the zenith from the
// sun's vertical plane. Weights are solid angles (sum 4 pi).
// even_in_azimuth: for an integrand that depends on the direction only through mu and nu (the
// light of a sky lit by one sun, not a view's phase function), which is even in phi: only the
// azimuths in (0, pi) are made, each with twice the weight. Their mirror images in the sun's
// vertical plane would give the same values, so the sums are the same at half the cost.
// ground_mu_per_part (if > 0): zenith nodes below the horizon, where they differ from above.
// Directions come ring by ring (one zenith node, then its azimuths in order).
struct Direction {
  double mu, sin_theta, cos_phi, sin_phi, weight;
  bool hits_ground;
};
void sphere_directions(double r, double bottom_radius, int mu_per_part, int phi_count, bool upper_hemisphere_only,
                       bool even_in_azimuth, std::vector<Direction>& out, int ground_mu_per_part = 0);

// The cosine between a direction (mu, sin_theta, cos_phi; phi from the sun's vertical plane)
// and the sun at mu_s.
inline double sun_nu(double mu, double sin_theta, double cos_phi, double mu_s) {
  return clamp_cosine(mu * mu_s + sin_theta * std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s)) * cos_phi);
}

// The radius of radius index r_i of a 4D table.
double table_r(const ScatteringDomain& domain, const ScatteringSizes& sizes, int r_i);

// The (r, mu, hits_ground) of row y of a 4D table, and its radius.
struct TableRow {
  double r, mu, d;
  bool hits_ground;
  double scale;  // what the texels of the row store per unit light: 1 / ray_length_factor
};
TableRow table_row(const ScatteringDomain& domain, const ScatteringSizes& sizes, int y);
double table_mu_s(const ScatteringDomain& domain, const ScatteringSizes& sizes, int mu_s_i);
double table_nu(const ScatteringSizes& sizes, double mu, double mu_s, int nu_i);

// Ground irradiance per unit solar irradiance as a function of mu_s, sampled at K points over [-1, 1].
inline constexpr int kGroundMuS = 256;
double ground_mu_s(int j);
Rgb ground_lookup(const std::vector<Rgb>& e, double mu_s);

// Irradiance on a horizontal surface at radius r from the radiance radiance(mu, nu) of the upper
// hemisphere.
template <class Radiance>
Rgb hemisphere_irradiance(double mu_s, const std::vector<Direction>& dirs, Radiance&& radiance) {
  Rgb e(0.0);
  for (const Direction& d : dirs)
    e += radiance(d.mu, sun_nu(d.mu, d.sin_theta, d.cos_phi, mu_s)) * (d.weight * d.mu);
  return e;
}

// Ground irradiance (per unit solar irradiance) from the sky of one order held by
// radiance(mu, mu_s, nu), at the kGroundMuS suns of ground_mu_s.
template <class Radiance>
std::vector<Rgb> ground_irradiance(double bottom_radius, Radiance&& radiance) {
  std::vector<Direction> dirs;
  sphere_directions(bottom_radius, bottom_radius, 16, 16, true, true, dirs);
  std::vector<Rgb> e(kGroundMuS);
  for (int j = 0; j < kGroundMuS; ++j) {
    const double mu_s = ground_mu_s(j);
    e[j] = hemisphere_irradiance(mu_s, dirs, [&](double mu, double nu) { return radiance(mu, mu_s, nu); });
  }
  return e;
}

}  // namespace atmolut::detail
