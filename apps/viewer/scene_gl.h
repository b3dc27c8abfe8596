#pragma once
// atmolut-viewer's frame on GL 4.1 core: one full-screen fragment shader (the shared GLSL and
// the scene's main) that ray-traces the ground sphere and samples the baked tables per pixel.
// Needs a current GlContext from construction to destruction.
#include <memory>
#include <string>
#include <vector>

#include <atmolut/gl.h>
#include <atmolut/lut_set.h>
#include <atmolut/shader_data.h>
#include <atmolut/views.h>

#include "scene.h"

namespace atmolut::gl::detail {
class FloatTarget;
}

namespace atmolut::viewer {
class ObjectsGl;
}

namespace atmolut::viewer {

// "#version 410 core", the set's defines, the scene's (objects_defines), shader_library_source(),
// the comparison methods (shaders/methods/), objects_glsl() and the scene's main for `method`;
// with sky_view, the main that reads the frame's sky-view table.
std::string scene_fragment_source(const ShaderData& data, bool sky_view = false, SceneMethod method = SceneMethod::lut,
                                  bool all_orders = true, const std::string& scene_defines = "");

// Linear radiance, RGBA floats, row 0 at the top; alpha 1 where the view hits the ground, 2
// where it hits an object first.
struct LinearImage {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

class SceneRenderer {
 public:
  // sky_view_width x sky_view_height > 0: a camera in the atmosphere takes each frame's light and
  // transmittance from a sky-view table of that size and the ground's irradiance from the set's
  // surface irradiance table (atmolut_sky_view.glsl; 4 reads a pixel, about 1 % at 192 x 108), a
  // camera in space the per-pixel evaluation.
  // `method`: the light along each view from the tables (lut), or single scattering by the seed
  // paper's loops or the ray-march (scene.h); the sky-view table serves the lut method only
  // (Error otherwise). all_orders false: the tables' light along a view is single scattering
  // alone (the surfaces' sky irradiance keeps every order).
  // content (it must outlive the renderer): objects on the ground, which cast their shadow on
  // the ground, each other and into the haze, and the ground's albedo map (docs/objects.md).
  explicit SceneRenderer(const LutSet& luts, ShaderTextureFormat format = ShaderTextureFormat::float32,
                         int sky_view_width = 0, int sky_view_height = 0, SceneMethod method = SceneMethod::lut,
                         bool all_orders = true, const SceneContent* content = nullptr);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // One frame into an RGBA32F target, read back. Throws Error on a GL error.
  LinearImage render(const ViewPreset& view, int width, int height);
  // Each of `frames` frames of the view: milliseconds of GPU time (a GL_TIME_ELAPSED query) and
  // of wall time to glFinish.
  struct FrameTime {
    double gpu_ms, wall_ms;
  };
  std::vector<FrameTime> time_frames(const ViewPreset& view, int width, int height, int frames);
  // Whether the objects cast their shadow (on by default; off: what the shadow tests compare to).
  void set_shadows(bool on) { shadows_ = on; }
  const ObjectsGl* objects() const { return objects_.get(); }
  // One frame into attachment 0 of `target` (the window's frame), left bound, not read back.
  void render_into(const gl::detail::FloatTarget& target, const ViewPreset& view);

 private:
  void draw(const ViewPreset& view, int width, int height);
  void draw_irradiance_table();
  float irradiance_top_m() const;
  const LutSet* luts_;
  ShaderData data_;
  gl::GlAtmosphere atmosphere_;
  gl::GlProgram program_;
  std::unique_ptr<gl::GlProgram> sky_view_program_, table_program_;
  std::unique_ptr<gl::detail::FloatTarget> table_, irradiance_;
  std::unique_ptr<ObjectsGl> objects_;
  bool shadows_ = true;
  unsigned vertex_array_ = 0;
};

}  // namespace atmolut::viewer
