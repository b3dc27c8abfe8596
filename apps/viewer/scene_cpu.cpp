// The viewer's scene in double on the CPU: the shader's inputs, and each pixel from LutSet.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include <atmolut/geometry.h>
#include <atmolut/physics.h>

#include "scene.h"

namespace atmolut::viewer {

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

ScenePixel cpu_pixel(const LutSet& luts, const ViewPreset& view, int width, int height, int px, int py) {
  const AtmosphereParams& p = luts.params();
  ViewRay ray = pixel_ray(view, width, height, px, py);
  ScenePixel pixel;
  pixel.hit_distance = ground_distance(ray.origin, ray.direction, p.bottom_radius);
  pixel.ground = pixel.hit_distance >= 0.0;
  if (pixel.ground) {
    const glm::dvec3 hit = ray.origin + pixel.hit_distance * ray.direction;
    const Rgb surface = ground_radiance(luts, glm::dot(glm::normalize(hit), ray.sun_direction));
    ray.max_distance = pixel.hit_distance * (1.0 + kHitDistancePad);
    const RadianceTransmittance aerial = luts.sky(ray);
    pixel.radiance = aerial.transmittance * surface + aerial.radiance;
  } else {
    const RadianceTransmittance sky = luts.sky(ray);
    const double sin_view_sun = glm::length(glm::cross(ray.direction, ray.sun_direction));
    pixel.radiance = sky.radiance + sky.transmittance * sun_disk_radiance(p, sin_view_sun,
                                                                          glm::dot(ray.direction, ray.sun_direction));
  }
  return pixel;
}

}  // namespace atmolut::viewer
