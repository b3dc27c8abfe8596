#pragma once
// The views the shaders are held to the library on (test_glsl: the GLSL compiled as C++;
// test_gl_accuracy: on the GL driver), and a view's inputs as the shaders take them.
#include <cmath>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include <atmolut/accuracy.h>

namespace atmolut::test {

// 1000 views (random, the horizon band, twilight; cameras on the ground, in the air and in
// space), 250 more from space, and 1000 segments cut short (aerial perspective).
inline std::vector<ViewAngles> glsl_views(const AtmosphereParams& p) {
  std::vector<ViewAngles> views = scattering_test_views(p, 1000, 17, p.scene.max_sun_zenith_deg);
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double pi = std::acos(-1.0), max_sun = p.scene.max_sun_zenith_deg * pi / 180.0;
  for (int i = 0; i < 250; ++i)
    views.push_back({p.thickness() * (1.0 + 100.0 * u(rng) * u(rng)), pi * u(rng), max_sun * u(rng), pi * u(rng), -1.0});
  for (int i = 0; i < 1000; ++i) {
    const double h = p.thickness() * 0.3 * u(rng) * u(rng);
    views.push_back({h, pi * (0.3 + 0.65 * u(rng)), max_sun * u(rng), pi * u(rng), p.thickness() * 4.0 * u(rng)});
  }
  return views;
}

// What atmo_segment takes, in double from the view's vectors: the cosines, and a camera in
// space's sin_mu and sun_across.
struct ShaderViewInputs {
  double altitude_m, mu, sin_mu, mu_s, nu, sun_across, max_distance_m;
};
inline ShaderViewInputs shader_view_inputs(const AtmosphereParams& p, const ViewAngles& v) {
  const ViewRay ray = v.ray(p);
  const glm::dvec3 up = glm::normalize(ray.origin), dir = glm::normalize(ray.direction),
                   sun = glm::normalize(ray.sun_direction);
  const glm::dvec3 across = glm::cross(dir, glm::cross(up, dir));
  const double sin_mu = glm::length(across);
  return {v.altitude_m, glm::dot(up, dir), sin_mu, glm::dot(up, sun), glm::dot(dir, sun),
          sin_mu > 0.0 ? glm::dot(across, sun) / sin_mu : 0.0, v.distance_m};
}

}  // namespace atmolut::test
