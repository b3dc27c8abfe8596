#pragma once
// Named cameras with a sun (docs/views.md): the viewer's presets, GL-free so that the viewer, the
// command-line renderer and the tests share one definition. World space is planet-centred
// (the planet's centre at the origin), in metres; every vector is in double.
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "atmolut/geometry.h"
#include "atmolut/params.h"

namespace atmolut {

struct ViewPreset {
  std::string name;
  glm::dvec3 position{0.0};           // the camera, planet-centred, metres
  glm::dvec3 forward{1.0, 0.0, 0.0};  // unit view direction (the image's centre)
  glm::dvec3 up{0.0, 0.0, 1.0};       // unit, orthogonal to forward: the image's up
  double vertical_fov_deg = 60.0;     // full angle from the top row's edge to the bottom row's
  // The sun's zenith angle at the camera (to its local zenith, position / |position|), and its
  // azimuth, measured from the camera's forward azimuth (forward's part orthogonal to the local
  // zenith; `up`'s where forward is vertical) towards the camera's right (forward x up).
  double sun_zenith_deg = 45.0;
  double sun_azimuth_deg = 0.0;
  // The built-in atmosphere the view was made for ("seed" for seed-scene), "" for any.
  std::string atmosphere;
};

// A preset for an atmosphere (docs/views.md): its positions scale with the radii. Throws Error
// listing the names when `name` is not one.
ViewPreset view_preset(std::string_view name, const AtmosphereParams& params);
std::vector<std::string> view_preset_names();

// The camera's local zenith, position / |position|.
glm::dvec3 local_zenith(const ViewPreset& view);
// The unit vector towards the sun in world space.
glm::dvec3 sun_direction(const ViewPreset& view);
// The camera's right, forward x up.
glm::dvec3 view_right(const ViewPreset& view);

// The inverse of the camera's view-projection in double: a perspective of vertical_fov_deg with
// aspect width / height (near plane 1, far plane 2: only directions matter) after the view's
// rotation alone, so that it maps normalized device coordinates to camera-relative points, as a
// shader takes it (cast to float: no world position enters it).
glm::dmat4 inverse_view_projection(const ViewPreset& view, int width, int height);

// The world-space ray through the centre of pixel (px, py) of a width x height image, row 0 at
// the TOP, from the camera towards the top or the ground (max_distance -1), with the view's sun.
// The rule: the pixel's centre (px + 0.5, py + 0.5) maps to normalized device coordinates
// x = 2 (px + 0.5) / width - 1, y = 1 - 2 (py + 0.5) / height; the ray is the inverse of the
// camera's view-projection (a perspective of vertical_fov_deg and aspect width / height, the
// view rotation alone: camera-relative) applied to that point on the near and the far plane,
// their difference normalized. px and py may be fractional (px = width / 2 - 0.5: the centre).
ViewRay pixel_ray(const ViewPreset& view, int width, int height, double px, double py);

}  // namespace atmolut
