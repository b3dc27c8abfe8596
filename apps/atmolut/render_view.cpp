#include "render_view.h"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include <atmolut/error.h>
#include <atmolut/geometry.h>
#include <atmolut/monte_carlo.h>
#include <atmolut/physics.h>
#include <atmolut/reference.h>

namespace atmolut::cli {

RenderMethod render_method(const std::string& name) {
  for (RenderMethod m : {RenderMethod::lut, RenderMethod::raymarch, RenderMethod::seed, RenderMethod::reference})
    if (name == name_of(m)) return m;
  throw Error("--method: expected lut, raymarch, seed or reference, got \"" + name + "\"");
}

const char* name_of(RenderMethod method) {
  switch (method) {
    case RenderMethod::raymarch: return "raymarch";
    case RenderMethod::seed: return "seed";
    case RenderMethod::reference: return "reference";
    default: return "lut";
  }
}

PixelShader::PixelShader(const AtmosphereParams& params, const LutSet* luts, const RenderSettings& settings)
    : params_(params), luts_(luts), settings_(settings) {
  const bool needs_luts = settings.method == RenderMethod::lut || settings.method == RenderMethod::raymarch;
  if (needs_luts && !luts) throw Error(std::string("render: --method ") + name_of(settings.method) + " needs LUTs");
  if (settings.all_orders && (settings.method == RenderMethod::seed || settings.method == RenderMethod::raymarch))
    throw Error("--scattering multiple: seed and raymarch are single scattering only; use lut or reference");
}

PixelLight PixelShader::shade(const ViewRay& ray, std::uint64_t pixel_index) const {
  const AtmosphereParams& p = params_;
  const AirSegment seg = clip_to_atmosphere(ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
  const bool reference = settings_.method == RenderMethod::reference;
  MonteCarloOptions mc;
  mc.paths = settings_.monte_carlo_paths;
  mc.seed = settings_.seed + pixel_index;
  mc.min_paths = std::min<std::uint64_t>(mc.min_paths, mc.paths);
  PixelLight out;
  RadianceTransmittance air;
  switch (settings_.method) {
    case RenderMethod::lut:
      air = luts_->radiance_along(seg, settings_.all_orders);
      out.clamped = seg.in_air && !luts_->in_scattering_domain(seg.r, seg.mu_s);
      break;
    case RenderMethod::raymarch: air = raymarch_single_scattering(*luts_, seg, settings_.samples.in_scatter); break;
    case RenderMethod::seed: air = seed_single_scattering(p, seg, settings_.samples); break;
    case RenderMethod::reference:
      if (settings_.all_orders) {
        const MonteCarloEstimate e = monte_carlo_radiance(p, seg, mc);
        air = {e.radiance, e.transmittance};
        out.standard_error = e.standard_error;
      } else {
        air = reference_single_scattering(p, seg);
      }
      break;
  }
  out.radiance = air.radiance;
  const bool tables = settings_.method == RenderMethod::lut || settings_.method == RenderMethod::raymarch;
  if (seg.in_air && seg.ends_on_ground) {
    // The ground point's sun cosine, from the segment's start (exact on the sphere).
    const double r_g = p.bottom_radius;
    const double mu_s = clamp_cosine(mu_s_at(seg.r, seg.mu_s, seg.nu, seg.length, r_g));
    const Rgb to_sun = tables ? luts_->transmittance_to_sun(r_g, mu_s) : reference_transmittance_to_sun(p, r_g, mu_s);
    Rgb irradiance = p.solar_irradiance * to_sun * sun_disk_cos_factor(mu_s, p.sun_angular_radius);
    if (settings_.all_orders) {
      if (reference) {
        const MonteCarloEstimate sky = monte_carlo_sky_irradiance(p, r_g, mu_s, mc);
        irradiance += sky.radiance;
        out.standard_error += air.transmittance * p.ground_albedo * sky.standard_error / std::numbers::pi;
      } else {
        irradiance += luts_->sky_irradiance(r_g, mu_s);
      }
    }
    out.radiance += air.transmittance * p.ground_albedo * irradiance / std::numbers::pi;
  } else if (!(seg.in_air && seg.ray_hits_ground)) {
    // A ray that leaves the air (or never enters it): the sun's disk behind it.
    const double sin_view_sun = glm::length(glm::cross(ray.direction, ray.sun_direction));
    out.radiance += air.transmittance * sun_disk_radiance(p, sin_view_sun, glm::dot(ray.direction, ray.sun_direction));
  }
  return out;
}

bool sky_fisheye_ray(const AtmosphereParams& params, double altitude_m, const glm::dvec3& sun, int width, int height,
                     int px, int py, ViewRay& ray) {
  const double side = std::min(width, height);
  const double sx = (2.0 * (px + 0.5) - width) / side, sy = (height - 2.0 * (py + 0.5)) / side;
  const double radius = std::sqrt(sx * sx + sy * sy);
  if (radius > 1.0) return false;
  const double zenith = radius * 0.5 * std::numbers::pi, azimuth = std::atan2(sy, sx);
  ray.origin = glm::dvec3(0.0, 0.0, params.bottom_radius + altitude_m);
  ray.direction = glm::dvec3(std::sin(zenith) * std::cos(azimuth), std::sin(zenith) * std::sin(azimuth), std::cos(zenith));
  ray.sun_direction = sun;
  ray.max_distance = -1.0;
  return true;
}

}  // namespace atmolut::cli
