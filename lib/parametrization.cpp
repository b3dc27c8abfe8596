#include "atmolut/parametrization.h"

#include <algorithm>
#include <cmath>

#include "atmolut/geometry.h"

namespace atmolut {

double texcoord_from_unit_range(double x, int texels) { return 0.5 / texels + x * (1.0 - 1.0 / texels); }
double unit_range_from_texcoord(double u, int texels) { return (u - 0.5 / texels) / (1.0 - 1.0 / texels); }

glm::dvec2 transmittance_uv_from_r_mu(double bottom_radius, double top_radius, double r, double mu,
                                      int mu_texels, int r_texels) {
  r = clamp_radius(r, bottom_radius, top_radius);
  const double H = std::sqrt((top_radius - bottom_radius) * (top_radius + bottom_radius));
  const double rho = safe_sqrt((r - bottom_radius) * (r + bottom_radius));
  const double d = distance_to_top_boundary(r, clamp_cosine(mu), top_radius);
  const double d_min = top_radius - r;
  const double d_max = rho + H;
  const double x_mu = d_max > d_min ? std::clamp((d - d_min) / (d_max - d_min), 0.0, 1.0) : 0.0;
  const double x_r = std::clamp(rho / H, 0.0, 1.0);
  return {texcoord_from_unit_range(x_mu, mu_texels), texcoord_from_unit_range(x_r, r_texels)};
}

void transmittance_r_mu_from_uv(double bottom_radius, double top_radius, glm::dvec2 uv, int mu_texels,
                                int r_texels, double& r, double& mu) {
  const double x_mu = std::clamp(unit_range_from_texcoord(uv.x, mu_texels), 0.0, 1.0);
  const double x_r = std::clamp(unit_range_from_texcoord(uv.y, r_texels), 0.0, 1.0);
  const double H = std::sqrt((top_radius - bottom_radius) * (top_radius + bottom_radius));
  const double rho = H * x_r;
  r = std::sqrt(rho * rho + bottom_radius * bottom_radius);
  const double d_min = top_radius - r;
  const double d_max = rho + H;
  const double d = d_min + x_mu * (d_max - d_min);
  // mu from d: R_t^2 = r^2 + d^2 + 2 r d mu; d = 0 only at r = R_t looking up.
  mu = d == 0.0 ? 1.0 : clamp_cosine((H * H - rho * rho - d * d) / (2.0 * r * d));
  r = clamp_radius(r, bottom_radius, top_radius);
}

}  // namespace atmolut
