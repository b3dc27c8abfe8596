#include "atmolut/parametrization.h"

#include <algorithm>
#include <cmath>

#include "atmolut/geometry.h"
#include "fast_exp.h"

namespace atmolut {

double texcoord_from_unit_range(double x, int texels) { return 0.5 / texels + x * (1.0 - 1.0 / texels); }
double unit_range_from_texcoord(double u, int texels) { return (u - 0.5 / texels) / (1.0 - 1.0 / texels); }

TransmittanceMuAxis transmittance_mu_axis(double top_radius, double r, double rho, double H, int mu_texels) {
  TransmittanceMuAxis axis;
  axis.r = r;
  axis.shell_rt2 = (top_radius - r) * (top_radius + r);
  axis.d_min = top_radius - r;
  const double d_max = rho + H;
  axis.last = mu_texels - 1;
  axis.texels_per_metre = d_max > axis.d_min ? axis.last / (d_max - axis.d_min) : 0.0;
  return axis;
}

double transmittance_u_from_mu(double top_radius, double r, double rho, double H, double mu, int mu_texels) {
  return (transmittance_mu_axis(top_radius, r, rho, H, mu_texels).position(mu) + 0.5) / mu_texels;
}

glm::dvec2 transmittance_uv_from_r_mu(double bottom_radius, double top_radius, double r, double mu,
                                      int mu_texels, int r_texels) {
  r = clamp_radius(r, bottom_radius, top_radius);
  const double H = horizon_distance(top_radius, bottom_radius);
  const double rho = horizon_distance(r, bottom_radius);
  return {transmittance_u_from_mu(top_radius, r, rho, H, mu, mu_texels), transmittance_v_from_rho(rho, H, r_texels)};
}

double transmittance_v_from_rho(double rho, double H, int r_texels) {
  return texcoord_from_unit_range(std::clamp(rho / H, 0.0, 1.0), r_texels);
}

void transmittance_r_mu_from_uv(double bottom_radius, double top_radius, glm::dvec2 uv, int mu_texels,
                                int r_texels, double& r, double& mu) {
  const double x_mu = std::clamp(unit_range_from_texcoord(uv.x, mu_texels), 0.0, 1.0);
  const double x_r = std::clamp(unit_range_from_texcoord(uv.y, r_texels), 0.0, 1.0);
  const double H = horizon_distance(top_radius, bottom_radius);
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

#include "atmolut/scattering_lut.h"

namespace atmolut {

double scattering_x_r(const ScatteringDomain& domain, double r) {
  return scattering_x_r_from_rho(horizon_distance(clamp_radius(r, domain.r_min, domain.r_max), domain.bottom_radius),
                                 horizon_distance(domain.r_min, domain.bottom_radius), horizon_distance(domain.r_max, domain.bottom_radius));
}

double scattering_x_r_from_rho(double rho, double rho_min, double rho_max) {
  if (!(rho_max > rho_min)) return 0.0;
  return std::clamp((rho - rho_min) / (rho_max - rho_min), 0.0, 1.0);
}

double scattering_r_from_x(const ScatteringDomain& domain, double x_r) {
  const double rho_min = horizon_distance(domain.r_min, domain.bottom_radius);
  const double rho_max = horizon_distance(domain.r_max, domain.bottom_radius);
  const double rho = rho_min + std::clamp(x_r, 0.0, 1.0) * (rho_max - rho_min);
  return clamp_radius(std::sqrt(rho * rho + domain.bottom_radius * domain.bottom_radius), domain.r_min, domain.r_max);
}

double scattering_mu_index(double bottom_radius, double top_radius, double r, double mu, bool ray_hits_ground,
                           int mu_texels) {
  r = clamp_radius(r, bottom_radius, top_radius);
  const double rho = horizon_distance(r, bottom_radius);
  const ScatteringRay ray = scattering_ray(bottom_radius, top_radius, r, rho, mu, ray_hits_ground);
  return scattering_mu_index_from_distance(bottom_radius, top_radius, r, rho, horizon_distance(top_radius, bottom_radius), ray.d,
                                           ray_hits_ground, mu_texels);
}

ScatteringRay scattering_ray(double bottom_radius, double top_radius, double r, double rho, double mu,
                             bool ray_hits_ground) {
  const double mu_h = scattering_horizon_mu(bottom_radius, r, rho);
  ScatteringRay ray;
  ray.mu = ray_hits_ground ? std::min(clamp_cosine(mu), mu_h) : std::max(clamp_cosine(mu), mu_h);
  ray.d = ray_hits_ground ? distance_to_bottom_boundary(r, ray.mu, bottom_radius)
                          : distance_to_top_boundary(r, ray.mu, top_radius);
  return ray;
}

double scattering_mu_index_from_distance(double bottom_radius, double top_radius, double r, double rho, double H,
                                         double d, bool ray_hits_ground, int mu_texels) {
  const double half_last = mu_texels / 2 - 1;
  if (ray_hits_ground) {
    // Distance to the ground, from r - R_g (straight down) to rho (the horizon).
    const double d_min = r - bottom_radius, d_max = rho;
    const double x = d_max > d_min ? std::clamp((d - d_min) / (d_max - d_min), 0.0, 1.0) : 0.0;
    // sqrt, as for the sky half: near the nadir d - d_min grows with the square of the angle, and
    // a linear map would leave the cone about the nadir one texel wide.
    return half_last * (1.0 - std::sqrt(x));
  }
  // Distance to the top, from R_t - r (straight up) to rho + H (the horizon).
  const double d_min = top_radius - r, d_max = rho + H;
  const double x = d_max > d_min ? std::clamp((d - d_min) / (d_max - d_min), 0.0, 1.0) : 0.0;
  // sqrt: near the zenith d - d_min grows with the square of the angle, and a linear map would
  // leave the cone about the zenith one texel wide (docs/parametrizations.md section 7).
  return mu_texels / 2 + half_last * std::sqrt(x);
}

double scattering_mu_from_index(double bottom_radius, double top_radius, double r, double mu_index, int mu_texels,
                                bool& ray_hits_ground) {
  r = clamp_radius(r, bottom_radius, top_radius);
  const double H = horizon_distance(top_radius, bottom_radius);
  const double rho = horizon_distance(r, bottom_radius);
  const int half = mu_texels / 2;
  const double half_last = half - 1;
  if (mu_index < half) {
    ray_hits_ground = true;
    const double x_warped = std::clamp(1.0 - mu_index / half_last, 0.0, 1.0);
    const double x = x_warped * x_warped;
    const double d_min = r - bottom_radius, d_max = rho;
    const double d = d_min + x * (d_max - d_min);
    // R_g^2 = r^2 + d^2 + 2 r d mu.
    return d == 0.0 ? -1.0 : clamp_cosine(-(rho * rho + d * d) / (2.0 * r * d));
  }
  ray_hits_ground = false;
  const double x_warped = std::clamp((mu_index - half) / half_last, 0.0, 1.0);
  const double x = x_warped * x_warped;
  const double d_min = top_radius - r, d_max = rho + H;
  const double d = d_min + x * (d_max - d_min);
  return d == 0.0 ? 1.0 : clamp_cosine((H * H - rho * rho - d * d) / (2.0 * r * d));
}

// a(mu_s) of Bruneton's mu_s mapping.
double scattering_mu_s_a(double bottom_radius, double top_radius, double mu_s) {
  const double d_min = top_radius - bottom_radius;
  const double d = distance_to_top_boundary(bottom_radius, clamp_cosine(mu_s), top_radius);
  return (d - d_min) / (horizon_distance(top_radius, bottom_radius) - d_min);
}

ScatteringMuSAxis scattering_mu_s_axis(double bottom_radius, double top_radius, double mu_s_min) {
  ScatteringMuSAxis axis;
  axis.bottom_radius = bottom_radius;
  axis.top_radius = top_radius;
  axis.d_min = top_radius - bottom_radius;
  axis.per_metre = 1.0 / (horizon_distance(top_radius, bottom_radius) - axis.d_min);
  axis.per_a_min = 1.0 / scattering_mu_s_a(bottom_radius, top_radius, mu_s_min);
  return axis;
}

double ScatteringMuSAxis::x(double mu_s) const {
  const double a = (distance_to_top_boundary(bottom_radius, clamp_cosine(mu_s), top_radius) - d_min) * per_metre;
  return std::clamp(std::max(1.0 - a * per_a_min, 0.0) / (1.0 + a), 0.0, 1.0);
}

double scattering_x_mu_s(double bottom_radius, double top_radius, double mu_s_min, double mu_s) {
  return scattering_mu_s_axis(bottom_radius, top_radius, mu_s_min).x(mu_s);
}

double scattering_mu_s_from_x(double bottom_radius, double top_radius, double mu_s_min, double x) {
  x = std::clamp(x, 0.0, 1.0);
  const double H = horizon_distance(top_radius, bottom_radius);
  const double d_min = top_radius - bottom_radius;
  const double A = scattering_mu_s_a(bottom_radius, top_radius, mu_s_min);
  const double a = (A - x * A) / (1.0 + x * A);
  const double d = d_min + std::min(a, A) * (H - d_min);
  // R_t^2 = R_g^2 + d^2 + 2 R_g d mu_s.
  return d == 0.0 ? 1.0 : clamp_cosine((H * H - d * d) / (2.0 * bottom_radius * d));
}

double scattering_x_nu(double mu, double mu_s, double nu) {
  mu = clamp_cosine(mu);
  mu_s = clamp_cosine(mu_s);
  const double s = std::sqrt(std::max((1.0 - mu * mu) * (1.0 - mu_s * mu_s), 0.0));
  if (!(s > 1e-12)) return 0.0;
  const double cos_phi = std::clamp((nu - mu * mu_s) / s, -1.0, 1.0);
  return 0.5 * (1.0 - cos_phi);
}

double scattering_nu_from_x(double mu, double mu_s, double x) {
  mu = clamp_cosine(mu);
  mu_s = clamp_cosine(mu_s);
  const double s = std::sqrt(std::max((1.0 - mu * mu) * (1.0 - mu_s * mu_s), 0.0));
  return clamp_cosine(mu * mu_s + s * (1.0 - 2.0 * std::clamp(x, 0.0, 1.0)));
}

double ray_length_factor(double bottom_radius, double top_radius, double d) {
  const double x = std::max(d, 0.0) * 8.0 / (top_radius - bottom_radius);
  // 1 - e^-x without libm (its expm1 and exp are a large part of a lookup's cost): below x = 1/4
  // its series to x^7 (relative error under x^7 / 8! = 1.5e-9), above it the float exp4 (relative
  // error 3e-7 against 1 - e^-x > 0.22: the float texels' own). Bake and lookup share this
  // function, so its error cancels. The series multiplies by reciprocals: the compiler keeps a
  // division by 3, 5, 6 or 7 exact, and divisions in a row are a long latency chain.
  if (x < 0.25) {
    constexpr double k3 = 1.0 / 3.0, k5 = 1.0 / 5.0, k6 = 1.0 / 6.0, k7 = 1.0 / 7.0;
    return x * (1.0 - x * 0.5 * (1.0 - x * k3 * (1.0 - x * 0.25 * (1.0 - x * k5 * (1.0 - x * k6 * (1.0 - x * k7))))));
  }
  const detail::Float4 e = detail::exp4(detail::Float4{static_cast<float>(-std::min(x, 100.0)), 0.0f, 0.0f, 0.0f});
  return 1.0 - static_cast<double>(e[0]);
}

namespace {
// s = mu_s / (1 + |mu_s|), ds/dmu_s = 1 / (1 + |mu_s|)^2: texels 4 times denser at the horizon
// than at the zenith, for one division (the fast bake looks the transfer table up some 40
// million times). The maps measured against it: docs/parametrizations.md section 7.
double sun_angle_s(double mu_s) { return mu_s / (1.0 + std::abs(mu_s)); }
double sun_angle_mu_s_of_s(double s) { return s / (1.0 - std::abs(s)); }
}  // namespace

SunAngleMuSAxis sun_angle_mu_s_axis(double mu_s_min) {
  const double lo = sun_angle_s(mu_s_min);
  return {lo, 1.0 / (sun_angle_s(1.0) - lo)};
}
double SunAngleMuSAxis::x(double mu_s) const { return (sun_angle_s(std::clamp(mu_s, -1.0, 1.0)) - s_min) * per_s; }

double sun_angle_x_mu_s(double mu_s_min, double mu_s) { return sun_angle_mu_s_axis(mu_s_min).x(mu_s); }

double sun_angle_mu_s_from_x(double mu_s_min, double x) {
  const double lo = sun_angle_s(mu_s_min);
  return clamp_cosine(sun_angle_mu_s_of_s(lo + std::clamp(x, 0.0, 1.0) * (sun_angle_s(1.0) - lo)));
}

double sun_angle_mu_s_index(double mu_s_min, double mu_s, int mu_s_texels) {
  return std::clamp(sun_angle_x_mu_s(mu_s_min, mu_s), 0.0, 1.0) * (mu_s_texels - 1);
}
double sun_angle_r_index(double bottom_radius, double top_radius, double r, int r_texels) {
  const double H = horizon_distance(top_radius, bottom_radius);
  return std::clamp(horizon_distance(clamp_radius(r, bottom_radius, top_radius), bottom_radius) / H, 0.0, 1.0) * (r_texels - 1);
}
glm::dvec2 sun_angle_index(double bottom_radius, double top_radius, double mu_s_min, double r, double mu_s,
                           int mu_s_texels, int r_texels) {
  return {sun_angle_mu_s_index(mu_s_min, mu_s, mu_s_texels), sun_angle_r_index(bottom_radius, top_radius, r, r_texels)};
}

void sun_angle_r_mu_s_from_index(double bottom_radius, double top_radius, double mu_s_min, glm::dvec2 index,
                                 int mu_s_texels, int r_texels, double& r, double& mu_s) {
  const double x_mu_s = std::clamp(index.x / (mu_s_texels - 1), 0.0, 1.0);
  const double x_r = std::clamp(index.y / (r_texels - 1), 0.0, 1.0);
  const double rho = x_r * horizon_distance(top_radius, bottom_radius);
  r = clamp_radius(std::sqrt(rho * rho + bottom_radius * bottom_radius), bottom_radius, top_radius);
  mu_s = sun_angle_mu_s_from_x(mu_s_min, x_mu_s);
}

}  // namespace atmolut
