#include "atmolut/views.h"

#include <cmath>
#include <functional>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "atmolut/error.h"

namespace atmolut {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Altitudes named in metres are Earth's; on a thinner shell (the seed planet's is 4 m thick)
// they shrink with it, so a camera "10 km up" stays at the same fraction of the air.
double altitude_scale(const AtmosphereParams& p) { return std::min(1.0, p.thickness() / 60e3); }

// A camera at altitude h above the point (0, 0, R_g) looking along +x at the ground's horizon
// exactly (dipped below the local horizontal by acos(R_g / r)), so the horizon is mid-frame.
ViewPreset horizon_camera(const AtmosphereParams& p, double altitude_m) {
  ViewPreset v;
  const double r = p.bottom_radius + altitude_m;
  const double rho = std::sqrt(altitude_m * (2.0 * p.bottom_radius + altitude_m));  // r^2 - R_g^2, not cancelled
  const double sin_dip = rho / r, cos_dip = p.bottom_radius / r;
  v.position = glm::dvec3(0.0, 0.0, r);
  v.forward = glm::dvec3(cos_dip, 0.0, -sin_dip);
  v.up = glm::dvec3(sin_dip, 0.0, cos_dip);
  v.vertical_fov_deg = 60.0;
  return v;
}

// A horizon camera at an altitude named in Earth metres.
ViewPreset horizon_at(const AtmosphereParams& p, double earth_altitude_m) {
  return horizon_camera(p, earth_altitude_m * altitude_scale(p));
}

ViewPreset with_sun(ViewPreset v, double zenith_deg, double azimuth_deg) {
  v.sun_zenith_deg = zenith_deg;
  v.sun_azimuth_deg = azimuth_deg;
  return v;
}

// A camera on the +z axis at distance `distance` from the centre looking at it, pitched up by
// `pitch_deg` towards +y (the image's up).
ViewPreset far_camera(double distance, double pitch_deg, double vertical_fov_deg) {
  ViewPreset v;
  const double s = std::sin(pitch_deg * kDeg), c = std::cos(pitch_deg * kDeg);
  v.position = glm::dvec3(0.0, 0.0, distance);
  v.forward = glm::dvec3(0.0, s, -c);
  v.up = glm::dvec3(0.0, c, s);
  v.vertical_fov_deg = vertical_fov_deg;
  return v;
}

struct Entry {
  const char* name;
  std::function<ViewPreset(const AtmosphereParams&)> make;
};

// Each preset once (docs/views.md holds the same table).
const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {
      {"ground-noon", [](const AtmosphereParams& p) { return with_sun(horizon_at(p, 1.8), 30.0, 180.0); }},
      {"sunset", [](const AtmosphereParams& p) { return with_sun(horizon_at(p, 1.8), 89.5, 0.0); }},
      {"twilight", [](const AtmosphereParams& p) { return with_sun(horizon_at(p, 1.8), 96.0, 0.0); }},
      {"flight-10km", [](const AtmosphereParams& p) { return with_sun(horizon_at(p, 10e3), 60.0, 45.0); }},
      {"orbit-400km", [](const AtmosphereParams& p) { return with_sun(horizon_at(p, 400e3), 70.0, 30.0); }},
      // 4 top radii out, a 40 degree field: the top sphere's angular radius asin(1/4) = 14.5 deg.
      {"space", [](const AtmosphereParams& p) { return with_sun(far_camera(4.0 * p.top_radius, 0.0, 40.0), 60.0, 90.0); }},
      // The seed paper gives no camera: 3 top radii out with its rasteriser's 45 degree field,
      // pitched up 12 degrees so the planet fills the lower part of the frame, the sun above
      // it on the camera's side (the paper's figure 0 shows the planet at the bottom).
      {"seed-scene",
       [](const AtmosphereParams& p) {
         ViewPreset v = with_sun(far_camera(3.0 * p.top_radius, 12.0, 45.0), 60.0, 0.0);
         v.atmosphere = "seed";
         return v;
       }},
  };
  return list;
}

}  // namespace

std::vector<std::string> view_preset_names() {
  std::vector<std::string> names;
  for (const Entry& e : entries()) names.emplace_back(e.name);
  return names;
}

ViewPreset view_preset(std::string_view name, const AtmosphereParams& params) {
  for (const Entry& e : entries())
    if (name == e.name) {
      ViewPreset v = e.make(params);
      v.name = e.name;
      return v;
    }
  std::string list;
  for (const Entry& e : entries()) list += (list.empty() ? "" : ", ") + std::string(e.name);
  throw Error("unknown view \"" + std::string(name) + "\" (views: " + list + ")");
}

glm::dvec3 local_zenith(const ViewPreset& view) { return glm::normalize(view.position); }

glm::dvec3 view_right(const ViewPreset& view) { return glm::normalize(glm::cross(view.forward, view.up)); }

glm::dvec3 sun_direction(const ViewPreset& view) {
  const glm::dvec3 zenith = local_zenith(view);
  glm::dvec3 ahead = view.forward - glm::dot(view.forward, zenith) * zenith;
  if (glm::length(ahead) < 1e-9) ahead = view.up - glm::dot(view.up, zenith) * zenith;
  ahead = glm::normalize(ahead);
  const glm::dvec3 right = glm::cross(ahead, zenith);
  const double z = view.sun_zenith_deg * kDeg, a = view.sun_azimuth_deg * kDeg;
  return glm::normalize(std::cos(z) * zenith + std::sin(z) * (std::cos(a) * ahead + std::sin(a) * right));
}

glm::dmat4 inverse_view_projection(const ViewPreset& view, int width, int height) {
  if (width < 1 || height < 1) throw Error("view: the image size must be at least 1 x 1");
  const glm::dmat4 projection =
      glm::perspective(view.vertical_fov_deg * kDeg, double(width) / double(height), 1.0, 2.0);
  // The rotation of lookAt from the origin: the camera's axes as rows, -forward its z.
  const glm::dmat4 rotation = glm::lookAt(glm::dvec3(0.0), view.forward, view.up);
  return glm::inverse(projection * rotation);
}

ViewRay pixel_ray(const ViewPreset& view, int width, int height, double px, double py) {
  const glm::dmat4 inverse = inverse_view_projection(view, width, height);
  const double x = 2.0 * (px + 0.5) / width - 1.0, y = 1.0 - 2.0 * (py + 0.5) / height;
  const glm::dvec4 near_point = inverse * glm::dvec4(x, y, -1.0, 1.0);
  const glm::dvec4 far_point = inverse * glm::dvec4(x, y, 1.0, 1.0);
  ViewRay ray;
  ray.origin = view.position;
  ray.direction = glm::normalize(glm::dvec3(far_point) / far_point.w - glm::dvec3(near_point) / near_point.w);
  ray.sun_direction = sun_direction(view);
  ray.max_distance = -1.0;
  return ray;
}

}  // namespace atmolut
