#pragma once
// LUT parametrizations: the one written specification of how a table's texture coordinates map
// to physical arguments. A shader must implement these same functions with the same names, with
// a test holding the two equal; no GLSL exists yet (shaders/README.md).
#include <algorithm>

#include <glm/vec2.hpp>

#include "atmolut/geometry.h"

namespace atmolut {

// Texel-centre rule: unit x in [0, 1] onto texture coordinate u in [0.5/n, 1 - 0.5/n], so that
// x = 0 and x = 1 fall on the first and last texel centres (Bruneton issue #24).
double texcoord_from_unit_range(double x, int texels);
double unit_range_from_texcoord(double u, int texels);

// Optical depth / transmittance table over (r, mu) for rays that do not hit the ground
// (Bruneton 2017): x_r = rho / H with rho = sqrt(r^2 - R_g^2), H = sqrt(R_t^2 - R_g^2);
// x_mu = (d - d_min) / (d_max - d_min) with d the distance to the top, d_min = R_t - r,
// d_max = rho + H. Returns (u, v) = (mu axis, r axis) texture coordinates.
// The two coordinates apart, given r's rho = sqrt(r^2 - R_g^2) and H (many lookups at one radius).
double transmittance_u_from_mu(double top_radius, double r, double rho, double H, double mu, int mu_texels);
// The mu axis at one radius as a texel-index position in [0, n_mu - 1] (u = (position + 0.5) /
// n_mu), for many lookups at that radius: the radius's part is taken once, and a lookup is a
// square root and two multiply-adds. The distance d is taken as -r mu + sqrt(...), which cancels
// for mu > 0 but only to ~1e-16 r absolute: a billionth of a texel, so no conjugate division.
struct TransmittanceMuAxis {
  double r = 0.0, shell_rt2 = 0.0;  // r and R_t^2 - r^2
  double d_min = 0.0;               // R_t - r
  double texels_per_metre = 0.0;    // (n_mu - 1) / (d_max - d_min), 0 where the axis is one point
  double last = 0.0;                // n_mu - 1
  double position(double mu) const {
    mu = clamp_cosine(mu);
    return position_at_distance(-r * mu + safe_sqrt(shell_rt2 + r * r * mu * mu));
  }
  // The same from the ray's distance d to the top, where the caller has it.
  double position_at_distance(double d) const { return std::clamp((d - d_min) * texels_per_metre, 0.0, last); }
};
TransmittanceMuAxis transmittance_mu_axis(double top_radius, double r, double rho, double H, int mu_texels);
double transmittance_v_from_rho(double rho, double H, int r_texels);
glm::dvec2 transmittance_uv_from_r_mu(double bottom_radius, double top_radius, double r, double mu,
                                      int mu_texels, int r_texels);
// The inverse: the (r, mu) at texture coordinates (u, v).
void transmittance_r_mu_from_uv(double bottom_radius, double top_radius, glm::dvec2 uv, int mu_texels,
                                int r_texels, double& r, double& mu);

}  // namespace atmolut

namespace atmolut {

struct ScatteringDomain;

// ---- The 4D scattering table over (r, mu, mu_s, nu) (scattering_lut.h), "atmolut-scattering-v1".
// Each axis maps to a unit coordinate x in [0, 1]; texel i of n sits at x = i / (n - 1) (the
// texel-centre rule in index space), except mu, whose two halves are laid out as Bruneton 2017's.
//
// r: x_r = (rho - rho_min) / (rho_max - rho_min), rho = sqrt(r^2 - R_g^2), over the domain's
//    radii (0 when the table covers one altitude).
double scattering_x_r(const ScatteringDomain& domain, double r);
double scattering_r_from_x(const ScatteringDomain& domain, double x_r);
// The same from rho and the domain's rho at r_min and r_max (a table keeps those).
double scattering_x_r_from_rho(double rho, double rho_min, double rho_max);
// mu: as a texel-index position in [0, n_mu - 1]. Rays that hit the ground use the lower half
//    [0, n_mu/2 - 1] (index n_mu/2 - 1 straight down, 0 at the horizon), by the square root of
//    the distance to the ground's position in [r - R_g, rho]; rays that reach the top use the
//    upper half [n_mu/2, n_mu - 1] (n_mu/2 straight up, n_mu - 1 at the horizon), by the square
//    root of the distance to the top's position in [R_t - r, rho + H]. (Bruneton's linear maps
//    left the cones near the zenith and the nadir one texel: the distance grows with the
//    square of the angle there.) The half is chosen by ray_hits_ground, decided once by the caller:
//    filtering never crosses the horizon.
double scattering_mu_index(double bottom_radius, double top_radius, double r, double mu, bool ray_hits_ground,
                           int mu_texels);
// The ray the mu axis takes for (r, mu), given rho = sqrt(r^2 - R_g^2): mu clamped to its half
// at the horizon, and d, its distance to the boundary it reaches (the ray-length factor's too).
struct ScatteringRay {
  double mu = 0.0, d = 0.0;
};
// The horizon's zenith cosine at r, from rho (horizon_mu without its square root).
inline double scattering_horizon_mu(double bottom_radius, double r, double rho) { return r > bottom_radius ? -rho / r : 0.0; }
ScatteringRay scattering_ray(double bottom_radius, double top_radius, double r, double rho, double mu,
                             bool ray_hits_ground);
// The same index from what a lookup has at hand: r (clamped to the shell), rho, H =
// sqrt(R_t^2 - R_g^2) and scattering_ray's d.
double scattering_mu_index_from_distance(double bottom_radius, double top_radius, double r, double rho, double H,
                                         double d, bool ray_hits_ground, int mu_texels);
// The inverse for a texel-index position inside one half; sets ray_hits_ground from the half.
double scattering_mu_from_index(double bottom_radius, double top_radius, double r, double mu_index, int mu_texels,
                                bool& ray_hits_ground);
// mu_s: Bruneton 2017's, dense near the horizon: with d the distance from the ground to the top
//    towards the sun, a = (d - d_min) / (H - d_min), A the same for mu_s_min,
//    x = max(1 - a / A, 0) / (1 + a).
double scattering_x_mu_s(double bottom_radius, double top_radius, double mu_s_min, double mu_s);
double scattering_mu_s_a(double bottom_radius, double top_radius, double mu_s);
// The same with the table's constants taken once: a lookup takes one square root and one
// division.
struct ScatteringMuSAxis {
  double bottom_radius = 0.0, top_radius = 0.0;
  double d_min = 0.0, per_metre = 0.0;  // R_t - R_g, and 1 / (H - d_min)
  double per_a_min = 0.0;               // 1 / A
  double x(double mu_s) const;
};
ScatteringMuSAxis scattering_mu_s_axis(double bottom_radius, double top_radius, double mu_s_min);
double scattering_mu_s_from_x(double bottom_radius, double top_radius, double mu_s_min, double x_mu_s);
// nu, as the view's azimuth about the zenith relative to the sun: x = (1 - cos phi) / 2 with
//    nu = mu mu_s + sqrt((1 - mu^2)(1 - mu_s^2)) cos phi, so every slice lies inside the range of
//    nu that mu and mu_s allow (Bruneton's (1 + nu) / 2 leaves most slices outside it when the
//    view or the sun is high). A nu outside that range is clamped into it.
double scattering_x_nu(double mu, double mu_s, double nu);
double scattering_nu_from_x(double mu, double mu_s, double x_nu);

// The factor the 4D radiance tables divide their light by: 1 - exp(-d / l) for a ray of length d
// to the top or the ground, l = (R_t - R_g) / 8. Short rays carry light in proportion to their
// length and long ones saturate; the quotient is smooth in both.
double ray_length_factor(double bottom_radius, double top_radius, double d);

// ---- The 2D tables over (r, mu_s) (irradiance, multiple_transfer): x_r = rho / H over the shell
// (dense near the ground, where the Mie haze makes the light change within a kilometre), and
// x_mu_s affine in s = mu_s / (1 + |mu_s|) over [mu_s_min, 1]: texels 4 times denser at the
// horizon than at the zenith, where the light falls by decades as the sun sets and changes slowly
// with a high sun; blended in log space like the 4D table (docs/parametrizations.md section 4).
// Returns texel-index positions (x: mu_s axis, y: r axis).
// x_mu_s itself, unclamped below mu_s_min (negative there), and its inverse (x clamped to [0, 1]).
double sun_angle_x_mu_s(double mu_s_min, double mu_s);
// The same with the table's constants taken once (a table looks up millions of suns).
struct SunAngleMuSAxis {
  double s_min = 0.0, per_s = 1.0;  // s(mu_s_min), and 1 / (s(1) - s(mu_s_min))
  double x(double mu_s) const;      // x_mu_s, unclamped
};
SunAngleMuSAxis sun_angle_mu_s_axis(double mu_s_min);
double sun_angle_mu_s_from_x(double mu_s_min, double x_mu_s);
// The two axes apart (sun_angle_index is both): texel-index positions along mu_s and along r.
double sun_angle_mu_s_index(double mu_s_min, double mu_s, int mu_s_texels);
double sun_angle_r_index(double bottom_radius, double top_radius, double r, int r_texels);
glm::dvec2 sun_angle_index(double bottom_radius, double top_radius, double mu_s_min, double r, double mu_s,
                           int mu_s_texels, int r_texels);
void sun_angle_r_mu_s_from_index(double bottom_radius, double top_radius, double mu_s_min, glm::dvec2 index,
                                 int mu_s_texels, int r_texels, double& r, double& mu_s);

}  // namespace atmolut
