#include "atmolut/accuracy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "atmolut/reference.h"

namespace atmolut {

ErrorSummary summarize_errors(std::vector<double> errors) {
  ErrorSummary s;
  s.count = errors.size();
  std::vector<double> finite;
  finite.reserve(errors.size());
  for (double e : errors) {
    if (std::isfinite(e)) finite.push_back(e);
    else ++s.non_finite;
  }
  if (finite.empty()) return s;
  std::sort(finite.begin(), finite.end());
  auto quantile = [&](double q) {
    // Nearest rank: the smallest value with at least a fraction q of the rows at or below it.
    const double rank = std::ceil(q * static_cast<double>(finite.size()));
    const size_t i = rank >= 1.0 ? static_cast<size_t>(rank) - 1 : 0;
    return finite[std::min(i, finite.size() - 1)];
  };
  s.p50 = quantile(0.5);
  s.p99 = quantile(0.99);
  s.max = finite.back();
  return s;
}

double transmittance_error(const Rgb& value, const Rgb& reference) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double diff = std::abs(value[c] - reference[c]);
    const double err = reference[c] >= 1e-3 ? diff / reference[c] : diff;
    e = std::isfinite(value[c]) ? std::max(e, err) : INFINITY;
  }
  return e;
}

double radiance_error(const Rgb& value, const Rgb& reference, const Rgb& p90) {
  double e = 0.0;
  for (int c = 0; c < 3; ++c) {
    const double denom = std::max(reference[c], 1e-3 * p90[c]);
    const double err = denom > 0.0 ? std::abs(value[c] - reference[c]) / denom : std::abs(value[c] - reference[c]);
    e = std::isfinite(value[c]) ? std::max(e, err) : INFINITY;
  }
  return e;
}

Rgb radiance_p90(const std::vector<Rgb>& reference) {
  Rgb p(0.0);
  if (reference.empty()) return p;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> v;
    v.reserve(reference.size());
    for (const Rgb& x : reference) v.push_back(x[c]);
    std::sort(v.begin(), v.end());
    p[c] = v[std::min(v.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(v.size())))];
  }
  return p;
}

std::vector<RadialRay> optical_depth_test_rays(const AtmosphereParams& params, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double half_degree = 0.5 * std::numbers::pi / 180.0;
  std::vector<RadialRay> rays;
  rays.reserve(count);
  for (int i = 0; i < count; ++i) {
    // Altitudes: a third cubed towards the ground, where the air is densest.
    const double a = uniform(rng);
    const double altitude = params.thickness() * (i % 3 == 0 ? a * a * a : a);
    RadialRay ray;
    ray.r = params.bottom_radius + altitude;
    if (i % 2 == 0) {
      ray.mu = 2.0 * uniform(rng) - 1.0;
    } else {  // within 0.5 degrees of the horizon, both sides
      const double horizon_zenith = std::acos(horizon_mu(ray.r, params.bottom_radius));
      ray.mu = std::cos(horizon_zenith + (2.0 * uniform(rng) - 1.0) * half_degree);
    }
    ray.mu = clamp_cosine(ray.mu);
    ray.ray_hits_ground = ray_intersects_ground(ray.r, ray.mu, params.bottom_radius);
    const double full = distance_to_nearest_boundary(ray.r, ray.mu, params.bottom_radius, params.top_radius,
                                                     ray.ray_hits_ground);
    // A quarter of the rays stop short: aerial-perspective segments, log-uniform from 1 m.
    const double u = uniform(rng);
    ray.d = (i % 4 == 1 && full > 1.0) ? std::exp(u * std::log(full)) : full;
    rays.push_back(ray);
  }
  return rays;
}

ErrorSummary measure_transmittance_error(const LutSet& luts, const std::vector<RadialRay>& rays) {
  std::vector<double> errors;
  errors.reserve(rays.size());
  for (const RadialRay& ray : rays) {
    const Rgb lut = luts.transmittance_along(ray.r, ray.mu, ray.d, ray.ray_hits_ground);
    const Rgb ref = reference_transmittance(luts.params(), ray.r, ray.mu, ray.d);
    errors.push_back(transmittance_error(lut, ref));
  }
  return summarize_errors(errors);
}

}  // namespace atmolut
