// The viewer's scene in double on the CPU: the shader's inputs, and each pixel from LutSet.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include <atmolut/error.h>
#include <atmolut/geometry.h>
#include <atmolut/methods.h>
#include <atmolut/physics.h>

#include "scene.h"

namespace atmolut::viewer {

SceneMethod scene_method(const std::string& name) {
  for (SceneMethod m : {SceneMethod::lut, SceneMethod::seed, SceneMethod::raymarch})
    if (name == name_of(m)) return m;
  throw Error("unknown method \"" + name + "\": expected lut, seed or raymarch");
}

const char* name_of(SceneMethod method) {
  switch (method) {
    case SceneMethod::seed: return "seed";
    case SceneMethod::raymarch: return "raymarch";
    default: return "lut";
  }
}

FrameInputs frame_inputs(const ViewPreset& view, const AtmosphereParams& params, int width, int height) {
  FrameInputs f;
  f.inverse_view_projection = inverse_view_projection(view, width, height);
  f.altitude_m = glm::length(view.position) - params.bottom_radius;
  f.up = local_zenith(view);
  f.sun = sun_direction(view);
  f.width = width;
  f.height = height;
  return f;
}

double ground_distance(const glm::dvec3& position, const glm::dvec3& direction, double bottom_radius) {
  const double r = std::max(glm::length(position), bottom_radius);
  const double mu = glm::dot(position, direction) / glm::length(position);
  if (!ray_intersects_ground(r, mu, bottom_radius)) return -1.0;
  return distance_to_bottom_boundary(r, mu, bottom_radius);
}

Rgb ground_radiance(const LutSet& luts, double mu_s) {
  const AtmosphereParams& p = luts.params();
  const Rgb irradiance = luts.sun_irradiance(p.bottom_radius, mu_s) + luts.sky_irradiance(p.bottom_radius, mu_s);
  return p.ground_albedo * irradiance / std::numbers::pi;
}

namespace {

// The light along the ray by `method` (the shader's segment: to the top, or the padded ground).
RadianceTransmittance segment_light(const LutSet& luts, const ViewRay& ray, SceneMethod method, bool all_orders) {
  if (method == SceneMethod::lut) return luts.sky(ray, glm::dvec3(0.0), all_orders);
  const AtmosphereParams& p = luts.params();
  const AirSegment seg = clip_to_atmosphere(ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
  return method == SceneMethod::seed ? seed_single_scattering(p, seg) : raymarch_single_scattering(luts, seg, 64);
}

}  // namespace

Rgb surface_irradiance(const LutSet& luts, double r, double mu_s, double n_sun, double n_zenith, double lit) {
  const AtmosphereParams& p = luts.params();
  const double cos_factor = sun_disk_cos_factor(n_sun, p.sun_angular_radius);
  const Rgb sun = p.solar_irradiance * luts.transmittance_to_sun(r, mu_s) * (cos_factor * lit);
  return sun + luts.sky_irradiance(r, mu_s) * (n_zenith >= 1.0 ? 1.0 : 0.5 * (1.0 + n_zenith));
}

namespace {

// The objects' part of a pixel: the nearest surface (ground or object), the exact shadow.
ScenePixel scene_pixel(const LutSet& luts, const ViewRay& view_ray, SceneMethod method, bool all_orders,
                       const CpuScene& scene) {
  const AtmosphereParams& p = luts.params();
  ViewRay ray = view_ray;
  ScenePixel pixel;
  const double d_ground = ground_distance(ray.origin, ray.direction, p.bottom_radius);
  const ObjectHit hit = scene.geometry.intersect(ray.origin, ray.direction, d_ground >= 0.0 ? d_ground : 1e300);
  pixel.object = hit.distance > 0.0;
  pixel.hit_distance = pixel.object ? hit.distance : d_ground;
  pixel.ground = pixel.hit_distance >= 0.0;
  const double d = pixel.hit_distance;
  // The view's end for its shadow: the surface, the top, or past the atmosphere's far side.
  const double r = glm::length(ray.origin), mu = glm::dot(ray.origin, ray.direction) / r;
  const double t_end = pixel.ground ? d : (r <= p.top_radius ? distance_to_top_boundary(r, mu, p.top_radius) : r + p.top_radius);
  const std::vector<Interval> shadow =
      scene.shadows ? scene.geometry.shadowed_intervals(ray.origin, ray.direction, t_end, ray.sun_direction)
                    : std::vector<Interval>{};
  ray.max_distance = pixel.object ? d : (pixel.ground ? d * (1.0 + kHitDistancePad) : -1.0);
  const RadianceTransmittance view = segment_light(luts, ray, method, all_orders);
  Rgb removed(0.0);
  for (const Interval& part : shadow) {
    pixel.shadowed_m += part.end - part.begin;
    ViewRay to_a = ray, along = ray;
    to_a.max_distance = part.begin;
    along.origin = ray.origin + part.begin * ray.direction;
    along.max_distance = part.end - part.begin;
    removed += luts.sky(to_a).transmittance * segment_light(luts, along, method, false).radiance;
  }
  pixel.radiance = glm::max(view.radiance - removed, Rgb(0.0));
  if (pixel.ground) {
    const glm::dvec3 point = ray.origin + d * ray.direction;
    const glm::dvec3 zenith = glm::normalize(point);
    const double mu_s = glm::dot(zenith, ray.sun_direction);
    glm::dvec3 n = zenith;
    Rgb albedo = scene.content->albedo.empty() ? p.ground_albedo : scene.content->albedo.sample(zenith);
    if (pixel.object) {
      n = hit.front_face ? hit.normal : -hit.normal;  // a back face's turned to the viewer, as on GL
      albedo = hit.albedo;
    }
    // The exact shadow: a ray towards the sun from just off the surface (the face's side).
    const glm::dvec3 off = (pixel.object ? hit.face_normal : zenith) * (0.05 + 1e-7 * d);
    const double lit = scene.shadows && scene.geometry.occluded(point + off, ray.sun_direction) ? 0.0 : 1.0;
    pixel.lit = lit;
    const double radius = pixel.object ? std::max(glm::length(point), p.bottom_radius) : p.bottom_radius;
    const Rgb e = surface_irradiance(luts, radius, mu_s, pixel.object ? glm::dot(n, ray.sun_direction) : mu_s,
                                     pixel.object ? glm::dot(n, zenith) : 1.0, lit);
    pixel.radiance += view.transmittance * albedo * e / std::numbers::pi;
  } else {
    const double sin_view_sun = glm::length(glm::cross(ray.direction, ray.sun_direction));
    pixel.radiance += view.transmittance * sun_disk_radiance(p, sin_view_sun, glm::dot(ray.direction, ray.sun_direction));
  }
  return pixel;
}

}  // namespace

ScenePixel cpu_pixel(const LutSet& luts, const ViewPreset& view, int width, int height, int px, int py,
                     SceneMethod method, bool all_orders, const CpuScene* scene) {
  const AtmosphereParams& p = luts.params();
  ViewRay ray = pixel_ray(view, width, height, px, py);
  if (scene) return scene_pixel(luts, ray, method, all_orders, *scene);
  ScenePixel pixel;
  pixel.hit_distance = ground_distance(ray.origin, ray.direction, p.bottom_radius);
  pixel.ground = pixel.hit_distance >= 0.0;
  if (pixel.ground) {
    const glm::dvec3 hit = ray.origin + pixel.hit_distance * ray.direction;
    const Rgb surface = ground_radiance(luts, glm::dot(glm::normalize(hit), ray.sun_direction));
    ray.max_distance = pixel.hit_distance * (1.0 + kHitDistancePad);
    const RadianceTransmittance aerial = segment_light(luts, ray, method, all_orders);
    pixel.radiance = aerial.transmittance * surface + aerial.radiance;
  } else {
    const RadianceTransmittance sky = segment_light(luts, ray, method, all_orders);
    const double sin_view_sun = glm::length(glm::cross(ray.direction, ray.sun_direction));
    pixel.radiance = sky.radiance + sky.transmittance * sun_disk_radiance(p, sin_view_sun,
                                                                          glm::dot(ray.direction, ray.sun_direction));
  }
  return pixel;
}

}  // namespace atmolut::viewer
