#pragma once
// LUT parametrizations: the one written specification of how a table's texture coordinates map
// to physical arguments. shaders/atmolut_parametrization.glsl implements the same functions with
// the same names; tests hold the two equal.
#include <glm/vec2.hpp>

namespace atmolut {

// Texel-centre rule: unit x in [0, 1] onto texture coordinate u in [0.5/n, 1 - 0.5/n], so that
// x = 0 and x = 1 fall on the first and last texel centres (Bruneton issue #24).
double texcoord_from_unit_range(double x, int texels);
double unit_range_from_texcoord(double u, int texels);

// Optical depth / transmittance table over (r, mu) for rays that do not hit the ground
// (Bruneton 2017): x_r = rho / H with rho = sqrt(r^2 - R_g^2), H = sqrt(R_t^2 - R_g^2);
// x_mu = (d - d_min) / (d_max - d_min) with d the distance to the top, d_min = R_t - r,
// d_max = rho + H. Returns (u, v) = (mu axis, r axis) texture coordinates.
glm::dvec2 transmittance_uv_from_r_mu(double bottom_radius, double top_radius, double r, double mu,
                                      int mu_texels, int r_texels);
// The inverse: the (r, mu) at texture coordinates (u, v).
void transmittance_r_mu_from_uv(double bottom_radius, double top_radius, glm::dvec2 uv, int mu_texels,
                                int r_texels, double& r, double& mu);

}  // namespace atmolut
