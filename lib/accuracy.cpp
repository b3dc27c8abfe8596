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

ViewRay ViewAngles::ray(const AtmosphereParams& params) const {
  return view_ray_from_angles(params.bottom_radius, altitude_m, view_zenith, sun_zenith, azimuth, distance_m);
}

std::vector<ViewAngles> scattering_test_views(const AtmosphereParams& params, int count, std::uint64_t seed,
                                              double max_sun_zenith_deg) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double deg = std::numbers::pi / 180.0;
  std::vector<ViewAngles> views;
  views.reserve(count);
  for (int i = 0; i < count; ++i) {
    ViewAngles v;
    // Altitude: a quarter on the ground, the rest log-uniform over 8 decades of the shell's
    // thickness (earth: 1 m to 1e8 m).
    v.altitude_m = uniform(rng) < 0.25 ? 0.0 : params.thickness() * std::pow(10.0, 8.0 * uniform(rng) - 4.78);
    const double r = params.bottom_radius + v.altitude_m;
    const double horizon_zenith = std::acos(horizon_mu(r, params.bottom_radius));
    const int kind = i % 3;
    const bool near_horizon = kind == 1 || (kind == 2 && uniform(rng) < 0.5);
    v.view_zenith = near_horizon ? horizon_zenith + (2.0 * uniform(rng) - 1.0) * 0.5 * deg
                                 : std::acos(2.0 * uniform(rng) - 1.0);
    v.view_zenith = std::clamp(v.view_zenith, 0.0, std::numbers::pi);
    const double lo = kind == 2 ? std::min(85.0, max_sun_zenith_deg) : 0.0;
    v.sun_zenith = (lo + (max_sun_zenith_deg - lo) * uniform(rng)) * deg;
    v.azimuth = std::numbers::pi * uniform(rng);
    views.push_back(v);
  }
  return views;
}

std::vector<ViewAngles> multiple_scattering_test_views(const AtmosphereParams& params) {
  const double deg = std::numbers::pi / 180.0;
  const double t = params.thickness();
  std::vector<ViewAngles> views;
  const double altitudes[] = {0.0, t / 6.0, 5.0 * t / 6.0, 3.0 * t};
  const double suns[] = {30.0, 80.0, std::min(96.0, params.scene.max_sun_zenith_deg)};
  for (double alt : altitudes) {
    const double r = params.bottom_radius + alt;
    std::vector<double> zeniths;
    if (alt == 0.0) {
      zeniths = {5.0, 45.0, 75.0, 87.0, 89.5, 89.9};  // below the horizon a ground camera sees no air
    } else if (alt < t) {
      const double horizon = std::acos(horizon_mu(r, params.bottom_radius)) / deg;
      zeniths = {5.0, 45.0, horizon - 3.0, horizon + 2.0, 150.0, 178.0};
    } else {
      // From space: across the disk, and through the limb (angles from the nadir).
      const double ground = std::asin(params.bottom_radius / r) / deg, top = std::asin(params.top_radius / r) / deg;
      zeniths = {180.0, 180.0 - 0.5 * ground, 180.0 - 0.95 * ground, 180.0 - (ground + 0.3 * (top - ground)),
                 180.0 - (ground + 0.7 * (top - ground)), 180.0 - 0.2 * ground};
    }
    int k = 0;
    for (double sun : suns)
      for (double vz : zeniths) {
        ViewAngles v;
        v.altitude_m = alt;
        v.sun_zenith = sun * deg;
        v.view_zenith = std::clamp(vz, 0.0, 180.0) * deg;
        v.azimuth = (k++ % 3) * 90.0 * deg;
        views.push_back(v);
      }
  }
  return views;
}

RadianceErrors compare_radiance(const std::vector<RadianceTransmittance>& values,
                                const std::vector<RadianceTransmittance>& reference) {
  RadianceErrors out;
  std::vector<Rgb> ref_radiance;
  for (const auto& r : reference) ref_radiance.push_back(r.radiance);
  const Rgb p90 = radiance_p90(ref_radiance);
  std::vector<double> t_err;
  for (size_t i = 0; i < values.size() && i < reference.size(); ++i) {
    out.per_row.push_back(radiance_error(values[i].radiance, reference[i].radiance, p90));
    t_err.push_back(transmittance_error(values[i].transmittance, reference[i].transmittance));
  }
  out.radiance = summarize_errors(out.per_row);
  out.transmittance = summarize_errors(t_err);
  return out;
}

}  // namespace atmolut
