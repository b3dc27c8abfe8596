#include "bake_grid.h"

#include <cmath>
#include <numbers>

#include "atmolut/geometry.h"
#include "atmolut/parametrization.h"
#include "quadrature.h"

namespace atmolut::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// One part of sphere_directions' zenith range, [lo, hi] on one side of the horizon (at
// `horizon`, lo or hi), ring by ring. The nodes are placed by mu = horizon +/- span u^2 with
// Gauss-Legendre in u, so they crowd towards the horizon, where the light changes fastest (the
// twilight arch, the bright band of long horizontal paths).
void add_zenith_part(const GaussLegendre& rule, double lo, double hi, bool hits, double horizon, int phi_count, int phi_made,
                     double phi_weight, std::vector<Direction>& out) {
  const double span = hi - lo, sign = horizon == lo ? 1.0 : -1.0;
  for (size_t i = 0; i < rule.nodes.size(); ++i) {
    const double u = 0.5 * (1.0 + rule.nodes[i]);
    const double mu = horizon + sign * span * u * u, w = rule.weights[i] * span * u;
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    for (int k = 0; k < phi_made; ++k) {
      const double phi = (k + 0.5) * 2.0 * kPi / phi_count;
      out.push_back({mu, sin_theta, std::cos(phi), std::sin(phi), w * phi_weight, hits});
    }
  }
}

}  // namespace

void sphere_directions(double r, double bottom_radius, int mu_per_part, int phi_count, bool upper_hemisphere_only,
                       bool even_in_azimuth, std::vector<Direction>& out, int ground_mu_per_part) {
  const bool mirrored = even_in_azimuth && phi_count % 2 == 0;
  const int phi_made = mirrored ? phi_count / 2 : phi_count;
  const double phi_weight = (mirrored ? 2.0 : 1.0) * 2.0 * kPi / phi_count;
  const GaussLegendre sky_rule(mu_per_part), ground_rule(ground_mu_per_part > 0 ? ground_mu_per_part : mu_per_part);
  out.clear();
  const double mu_h = upper_hemisphere_only ? 0.0 : horizon_mu(r, bottom_radius);
  if (!upper_hemisphere_only) add_zenith_part(ground_rule, -1.0, mu_h, true, mu_h, phi_count, phi_made, phi_weight, out);
  add_zenith_part(sky_rule, upper_hemisphere_only ? 0.0 : mu_h, 1.0, false, upper_hemisphere_only ? 0.0 : mu_h, phi_count,
                  phi_made, phi_weight, out);
}

double table_r(const ScatteringDomain& domain, const ScatteringSizes& sizes, int r_i) {
  return sizes.r == 1 ? domain.r_min : scattering_r_from_x(domain, double(r_i) / (sizes.r - 1));
}

TableRow table_row(const ScatteringDomain& domain, const ScatteringSizes& sizes, int y) {
  const int r_i = y / sizes.mu, mu_i = y % sizes.mu;
  TableRow row;
  row.r = table_r(domain, sizes, r_i);
  row.mu = scattering_mu_from_index(domain.bottom_radius, domain.top_radius, row.r, mu_i, sizes.mu, row.hits_ground);
  row.d = distance_to_nearest_boundary(row.r, row.mu, domain.bottom_radius, domain.top_radius, row.hits_ground);
  // Stored divided by ray_length_factor (ScatteringLut::lookup). On the ground row looking down
  // and the top row looking up rays have length 0; their quotient is the limit of a ray a
  // millionth of the shell long.
  row.d = std::max(row.d, 1e-6 * (domain.top_radius - domain.bottom_radius));
  row.scale = 1.0 / ray_length_factor(domain.bottom_radius, domain.top_radius, row.d);
  return row;
}

double table_mu_s(const ScatteringDomain& domain, const ScatteringSizes& sizes, int mu_s_i) {
  return scattering_mu_s_from_x(domain.bottom_radius, domain.top_radius, domain.mu_s_min, double(mu_s_i) / (sizes.mu_s - 1));
}

double table_nu(const ScatteringSizes& sizes, double mu, double mu_s, int nu_i) {
  return scattering_nu_from_x(mu, mu_s, double(nu_i) / (sizes.nu - 1));
}

double ground_mu_s(int j) { return -1.0 + 2.0 * j / (kGroundMuS - 1); }

Rgb ground_lookup(const std::vector<Rgb>& e, double mu_s) {
  const double x = std::clamp((mu_s + 1.0) * 0.5 * (kGroundMuS - 1), 0.0, double(kGroundMuS - 1));
  const int i0 = std::min(static_cast<int>(x), kGroundMuS - 2);
  const double w = x - i0;
  return e[i0] * (1.0 - w) + e[i0 + 1] * w;
}

}  // namespace atmolut::detail
