#include "ray_partition.h"

#include <algorithm>
#include <cmath>

#include "atmolut/geometry.h"

namespace atmolut::detail {

double density_altitude_scale(const AtmosphereParams& params) {
  double scale = params.thickness();
  for (ComponentId id : params.modelled_components()) {
    const DensityProfile& d = params.component(id)->density;
    switch (d.kind) {
      case DensityKind::exponential: scale = std::min(scale, d.scale_height); break;
      case DensityKind::tent: scale = std::min(scale, 0.5 * d.width); break;
      case DensityKind::seed: scale = std::min(scale, params.thickness() / (1.0 + d.falloff)); break;
    }
  }
  return std::max(scale, 1e-9 * params.thickness());
}

double distance_to_rise(double r0, double mu0, double dh) {
  const double b = r0 * mu0;
  const double c = dh * (2.0 * r0 + dh);  // (r0 + dh)^2 - r0^2 without cancellation
  return c / (b + std::sqrt(b * b + c));
}

void add_sphere_crossings(double r, double mu, double d, double radius, std::vector<double>& edges) {
  // t^2 + 2 r mu t + r^2 - R^2 = 0, roots in the non-cancelling form.
  const double b = r * mu;
  const double c = (r - radius) * (r + radius);
  const double disc = b * b - c;
  if (disc < 0.0) return;
  const double q = -b - std::copysign(std::sqrt(disc), b);
  const double roots[2] = {q, q != 0.0 ? c / q : 0.0};
  for (double t : roots)
    if (t > 0.0 && t < d) edges.push_back(t);
}

void add_density_kink_crossings(const AtmosphereParams& params, double r, double mu, double d,
                                std::vector<double>& edges) {
  for (int i = 0; i < kComponentCount; ++i) {
    const auto& component = params.component(static_cast<ComponentId>(i));
    if (!component || component->density.kind != DensityKind::tent) continue;
    const DensityProfile& p = component->density;
    for (double h : {p.center - 0.5 * p.width, p.center, p.center + 0.5 * p.width})
      if (h > 0.0 && h < params.thickness()) add_sphere_crossings(r, mu, d, params.bottom_radius + h, edges);
  }
}

// Edges at lowest + s * (2^k - 1) * scale, going from `lowest` towards `far` (exclusive).
static void add_graded(double lowest, double far, double scale, std::vector<double>& edges) {
  const double span = std::abs(far - lowest);
  const double dir = far > lowest ? 1.0 : -1.0;
  for (double offset = scale; offset < span; offset = 2.0 * offset + scale)
    edges.push_back(lowest + dir * offset);
}

std::vector<double> ray_panel_edges(const AtmosphereParams& params, double r, double mu, double d) {
  std::vector<double> edges = {0.0, d};
  const double dh = density_altitude_scale(params);
  const double t_closest = -r * mu;
  if (t_closest > 0.0 && t_closest < d) {
    edges.push_back(t_closest);
    const double r0 = r * std::sqrt(std::max(0.0, (1.0 - mu) * (1.0 + mu)));
    const double scale = distance_to_rise(r0, 0.0, dh);
    add_graded(t_closest, 0.0, scale, edges);
    add_graded(t_closest, d, scale, edges);
  } else if (t_closest <= 0.0) {
    add_graded(0.0, d, distance_to_rise(r, std::max(mu, 0.0), dh), edges);
  } else {  // still descending at d: the densest air is at the end
    const double r_d = radius_at(r, mu, d);
    const double mu_d = mu_at(r, mu, d, r_d);
    add_graded(d, 0.0, distance_to_rise(r_d, std::max(-mu_d, 0.0), dh), edges);
  }
  add_density_kink_crossings(params, r, mu, d, edges);
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

}  // namespace atmolut::detail
