#include "ray_partition.h"

#include <algorithm>
#include <cmath>

#include "atmolut/geometry.h"
#include "quadrature.h"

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

// Gauss-Legendre rules of 1..16 points, made once.
static const GaussLegendre& gauss_legendre_rule(int n) {
  static const std::vector<GaussLegendre> rules = [] {
    std::vector<GaussLegendre> v;
    for (int k = 1; k <= 16; ++k) v.emplace_back(k);
    return v;
  }();
  return rules[static_cast<size_t>(std::clamp(n, 1, 16) - 1)];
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

void add_shadow_crossings(double bottom_radius, double r, double mu, double mu_s, double nu, double d,
                          std::vector<double>& edges) {
  // Squared distance to the sun axis: (1 - nu^2) t^2 + 2 r (mu - mu_s nu) t + r^2 (1 - mu_s^2) = R_g^2.
  const double a = (1.0 - nu) * (1.0 + nu);
  const double b = r * (mu - mu_s * nu);
  const double c = r * r * (1.0 - mu_s) * (1.0 + mu_s) - bottom_radius * bottom_radius;
  const double disc = b * b - a * c;
  if (!(a > 0.0) || disc < 0.0) return;
  const double q = -b - std::copysign(std::sqrt(disc), b);
  const double roots[2] = {q / a, q != 0.0 ? c / q : 0.0};
  for (double t : roots)
    if (t > 0.0 && t < d) edges.push_back(t);
}

void add_graded_ray_nodes(const AtmosphereParams& params, double r, double mu, double t_a, double t_b,
                          const GaussLegendre& rule, std::vector<RayNode>& nodes, bool share_at_kinks) {
  if (!(t_b > t_a)) return;
  const double dh = density_altitude_scale(params);
  struct Piece {
    double t_low, t_far;  // lowest point of the piece, and its other end
    double r0, mu0;       // radius and outward zenith cosine at the lowest point
  };
  Piece pieces[2];
  int n_pieces = 0;
  const double t_closest = -r * mu;
  const double r_closest = r * std::sqrt(std::max(0.0, (1.0 - mu) * (1.0 + mu)));
  auto outward_mu = [&](double t, double sign) {
    const double r_t = radius_at(r, mu, t);
    return std::max(sign * mu_at(r, mu, t, r_t), 0.0);
  };
  if (t_closest > t_a && t_closest < t_b) {
    pieces[n_pieces++] = {t_closest, t_a, r_closest, 0.0};
    pieces[n_pieces++] = {t_closest, t_b, r_closest, 0.0};
  } else if (t_closest <= t_a) {
    pieces[n_pieces++] = {t_a, t_b, radius_at(r, mu, t_a), outward_mu(t_a, 1.0)};
  } else {
    pieces[n_pieces++] = {t_b, t_a, radius_at(r, mu, t_b), outward_mu(t_b, -1.0)};
  }
  thread_local std::vector<double> kinks, cuts;
  kinks.clear();
  add_density_kink_crossings(params, r, mu, t_b, kinks);
  for (int k = 0; k < n_pieces; ++k) {
    const Piece& piece = pieces[k];
    const double span = std::abs(piece.t_far - piece.t_low);
    if (!(span > 0.0)) continue;
    const double dir = piece.t_far > piece.t_low ? 1.0 : -1.0;
    const double ell = distance_to_rise(piece.r0, piece.mu0, dh);
    cuts.assign({0.0, span});
    for (double t : kinks) {
      const double s = (t - piece.t_low) * dir;
      if (s > 0.0 && s < span) cuts.push_back(s);
    }
    std::sort(cuts.begin(), cuts.end());
    const double u_span = std::log1p(span / ell);
    for (size_t j = 0; j + 1 < cuts.size(); ++j) {
      const double u0 = std::log1p(cuts[j] / ell), u1 = std::log1p(cuts[j + 1] / ell);
      const double half = 0.5 * (u1 - u0), mid = 0.5 * (u1 + u0);
      const GaussLegendre* used = &rule;
      if (share_at_kinks && cuts.size() > 2) {
        const int n = std::clamp(static_cast<int>(std::lround(double(rule.nodes.size()) * (u1 - u0) / u_span)), 4,
                                 static_cast<int>(rule.nodes.size()));
        used = &gauss_legendre_rule(n);
      }
      for (size_t i = 0; i < used->nodes.size(); ++i) {
        const double u = mid + half * used->nodes[i];
        nodes.push_back({piece.t_low + dir * ell * std::expm1(u), used->weights[i] * half * ell * std::exp(u)});
      }
    }
  }
}

}  // namespace atmolut::detail
