#pragma once
// atmolut-viewer's scene, GL-free: the analytic ground sphere under the baked atmosphere, seen
// through a ViewPreset. What the fragment shader (scene_gl.cpp) takes per frame, computed here
// in double, and the same pixel in C++ from LutSet (the parity tests' reference).
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <atmolut/lut_set.h>
#include <atmolut/views.h>

#include "objects.h"

namespace atmolut::viewer {

// What gives the light along each view: the baked tables (all orders), or single scattering by
// the seed paper's nested loops (30 x 20 samples) or a 64-sample ray-march over the optical-depth
// table (shaders/methods/atmolut_methods.glsl; C++: methods.h). The ground's shading is the
// tables' in every method.
enum class SceneMethod { lut, seed, raymarch };
SceneMethod scene_method(const std::string& name);  // "lut", "seed", "raymarch"; Error otherwise
const char* name_of(SceneMethod method);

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
  bool ground = false;       // the view hits a surface: the ground sphere or an object
  bool object = false;       // that surface is an object's
  double hit_distance = -1;  // metres from the camera to the surface (< 0: none)
  double shadowed_m = 0.0;   // metres of the view in the objects' shadow
  double lit = 1.0;          // 0 where the objects hide the sun from the surface point (exact: 0 or 1)
};

// The CPU's scene beyond the bare ground sphere: the content (which must outlive it) and its
// objects' triangles in world space, the exact reference of the GL path.
struct CpuScene {
  CpuScene(const SceneContent& c, double bottom_radius) : content(&c), geometry(c.objects, bottom_radius) {}
  const SceneContent* content;
  ObjectGeometry geometry;
  bool shadows = true;  // the objects cast their shadow
};

// Distance along a unit direction from the camera at `position` (planet-centred) to the ground
// sphere, < 0 where it misses: the near root in the form that does not cancel.
double ground_distance(const glm::dvec3& position, const glm::dvec3& direction, double bottom_radius);

// Lambertian ground of albedo params.ground_albedo lit by the sun and the sky (irradiance at the
// ground, altitude 0, mu_s there) over pi.
Rgb ground_radiance(const LutSet& luts, double mu_s);

// The irradiance a Lambertian surface at radius r receives: the sun's (the disk's transmittance
// from r at the zenith cosine mu_s, times the disk-averaged max(cos, 0) for the normal's cosine
// n_sun to the sun, times `lit`) and the sky's (the horizontal surface's, times (1 + n_zenith) / 2
// for a normal at cosine n_zenith to the zenith: Bruneton 2017's approximation). For the ground
// (n_sun = mu_s, n_zenith = 1) the sum is sun_irradiance + sky_irradiance.
Rgb surface_irradiance(const LutSet& luts, double r, double mu_s, double n_sun, double n_zenith, double lit);

// One pixel in C++: the ground (its shading through the aerial perspective to it, L = T surface
// + in-scatter, luts.sky with max_distance the padded hit distance) or the sky (luts.sky) with
// the sun's disk (sun_disk_radiance in physics.h times the view's transmittance).
// `method`: the C++ twin of the shader's (seed_single_scattering, raymarch_single_scattering
// with 64 samples), whose GLSL takes Rayleigh and Mie only: compare on a set without ozone.
// With a scene: the nearest of the ground and the objects (the exact ray-mesh hit), each surface
// lit where an exact shadow ray towards the sun leaves the objects, and from the view's light,
// for each interval [a, b] of it in the objects' shadow (the exact intervals), T(0, a) times the
// single scattering of [a, b] seen from a removed (from the point a: luts.sky with
// include_multiple false, or the method's own single scattering).
ScenePixel cpu_pixel(const LutSet& luts, const ViewPreset& view, int width, int height, int px, int py,
                     SceneMethod method = SceneMethod::lut, bool all_orders = true, const CpuScene* scene = nullptr);

}  // namespace atmolut::viewer
