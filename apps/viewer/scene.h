#pragma once
// atmolut-viewer's scene, GL-free: the analytic ground sphere under the baked atmosphere, seen
// through a ViewPreset. What the fragment shader (scene_gl.cpp) takes per frame, computed here
// in double, and the same pixel in C++ from LutSet (the parity tests' reference).
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <atmolut/lut_set.h>
#include <atmolut/views.h>

namespace atmolut::viewer {

// The shader's uniforms: camera-relative directions and the camera's altitude, never a world
// position (docs/shaders.md section 3).
struct FrameInputs {
  glm::dmat4 inverse_view_projection{1.0};  // camera-relative (inverse_view_projection in views.h)
  double altitude_m = 0.0;                  // of the camera above the ground sphere
  glm::dvec3 up{0.0, 0.0, 1.0};             // the local zenith at the camera
  glm::dvec3 sun{0.0, 0.0, 1.0};            // unit, towards the sun
  int width = 1, height = 1;
};
FrameInputs frame_inputs(const ViewPreset& view, const AtmosphereParams& params, int width, int height);

// The aerial perspective's segment ends this far beyond the ground's hit distance (relative):
// rounding must not cut the ray to the ground a metre short of it, which would turn its table
// lookup into a segment cut short (the direct integration, 15 times the cost on llvmpipe). The
// segment still ends at the ground.
inline constexpr double kHitDistancePad = 1e-4;

struct ScenePixel {
  Rgb radiance{0.0};         // in the set's units (solar irradiance applied)
  bool ground = false;       // the view hits the ground sphere
  double hit_distance = -1;  // metres from the camera to the ground (< 0: none)
};

// Distance along a unit direction from the camera at `position` (planet-centred) to the ground
// sphere, < 0 where it misses: the near root in the form that does not cancel.
double ground_distance(const glm::dvec3& position, const glm::dvec3& direction, double bottom_radius);

// Lambertian ground of albedo params.ground_albedo lit by the sun and the sky (irradiance at the
// ground, altitude 0, mu_s there) over pi.
Rgb ground_radiance(const LutSet& luts, double mu_s);

// One pixel in C++: the ground (its shading through the aerial perspective to it, L = T surface
// + in-scatter, luts.sky with max_distance the padded hit distance) or the sky (luts.sky) with
// the sun's disk (sun_disk_radiance in physics.h times the view's transmittance).
ScenePixel cpu_pixel(const LutSet& luts, const ViewPreset& view, int width, int height, int px, int py);

}  // namespace atmolut::viewer
