#include "atmolut/reference.h"

#include <algorithm>
#include <cmath>

#include "quadrature.h"
#include "ray_partition.h"
#include "sun_disk.h"

namespace atmolut {

namespace {

double columns_norm(const Columns& c) {
  return std::max({std::abs(c.m[0]), std::abs(c.m[1]), std::abs(c.m[2])});
}
double rgb_norm(const Rgb& v) { return std::max({std::abs(v[0]), std::abs(v[1]), std::abs(v[2])}); }

std::vector<double> split_panels(std::vector<double> edges, int split) {
  if (split <= 1) return edges;
  std::vector<double> out;
  for (size_t i = 0; i + 1 < edges.size(); ++i)
    for (int k = 0; k < split; ++k) out.push_back(edges[i] + (edges[i + 1] - edges[i]) * k / split);
  out.push_back(edges.back());
  return out;
}

}  // namespace

Columns reference_columns(const AtmosphereParams& params, double r, double mu, double d,
                          const ReferenceOptions& options) {
  if (!(d > 0.0)) return Columns{};
  const std::vector<double> edges = split_panels(detail::ray_panel_edges(params, r, mu, d), options.panel_split);
  auto density = [&](double t) {
    return densities_at_altitude(params, radius_at(r, mu, t) - params.bottom_radius);
  };
  return detail::integrate_adaptive<Columns>(density, edges, options.rel_tol, columns_norm);
}

Rgb reference_transmittance(const AtmosphereParams& params, double r, double mu, double d,
                            const ReferenceOptions& options) {
  return Extinction(params).transmittance(reference_columns(params, r, mu, d, options));
}

Rgb reference_transmittance_to_point_sun(const AtmosphereParams& params, double r, double mu_s,
                                         const ReferenceOptions& options) {
  r = clamp_radius(r, params.bottom_radius, params.top_radius);
  if (ray_intersects_ground(r, mu_s, params.bottom_radius)) return Rgb(0.0);
  const double d = distance_to_top_boundary(r, mu_s, params.top_radius);
  return reference_transmittance(params, r, mu_s, d, options);
}

Rgb reference_transmittance_to_sun(const AtmosphereParams& params, double r, double mu_s,
                                   const ReferenceOptions& options) {
  r = clamp_radius(r, params.bottom_radius, params.top_radius);
  static const detail::GaussLegendre rule(48);
  return detail::sun_disk_average<Rgb>(r, mu_s, params.bottom_radius, params.sun_angular_radius, rule,
                                       [&](double mu) {
                                         if (ray_intersects_ground(r, mu, params.bottom_radius)) return Rgb(0.0);
                                         return reference_transmittance(
                                             params, r, mu, distance_to_top_boundary(r, mu, params.top_radius),
                                             options);
                                       });
}

RadianceTransmittance reference_single_scattering(const AtmosphereParams& params, const AirSegment& seg,
                                                  const ReferenceOptions& options) {
  RadianceTransmittance out;
  if (!seg.in_air) return out;
  const Extinction extinction(params);
  const ScatteringPhase scattering(params, seg.nu);
  const double r = seg.r, mu = seg.mu, mu_s = seg.mu_s, nu = seg.nu, length = seg.length;
  std::vector<double> edges = detail::ray_panel_edges(params, r, mu, length);
  // Shadow boundary: where the view ray crosses the cylinder of radius R_g behind the planet.
  detail::add_shadow_crossings(params.bottom_radius, r, mu, mu_s, nu, length, edges);
  std::sort(edges.begin(), edges.end());
  edges = split_panels(edges, options.panel_split);
  auto integrand = [&](double t) -> Rgb {
    const double r_t = radius_at(r, mu, t);
    const double mu_s_t = mu_s_at(r, mu_s, nu, t, r_t);
    const double r_c = clamp_radius(r_t, params.bottom_radius, params.top_radius);
    if (ray_intersects_ground(r_c, mu_s_t, params.bottom_radius)) return Rgb(0.0);
    const Columns to_camera = reference_columns(params, r, mu, t, options);
    const Columns to_sun = reference_columns(params, r_c, mu_s_t,
                                             distance_to_top_boundary(r_c, mu_s_t, params.top_radius), options);
    Columns total = to_camera;
    total += to_sun;
    const Columns density = densities_at_altitude(params, r_t - params.bottom_radius);
    return scattering.at(density) * extinction.transmittance(total);
  };
  const Rgb integral = detail::integrate_adaptive<Rgb>(integrand, edges, options.rel_tol * 10.0, rgb_norm);
  out.radiance = integral * params.solar_irradiance;
  out.transmittance = extinction.transmittance(reference_columns(params, r, mu, length, options));
  return out;
}

RadianceTransmittance reference_single_scattering(const AtmosphereParams& params, const ViewRay& ray,
                                                  const ReferenceOptions& options) {
  return reference_single_scattering(params, clip_to_atmosphere(ray, glm::dvec3(0.0), params.bottom_radius,
                                                                params.top_radius),
                                     options);
}

}  // namespace atmolut
