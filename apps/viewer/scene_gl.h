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

#include "objects.h"

namespace atmolut::gl::detail {
class FloatTarget;
}

namespace atmolut::viewer {
class ObjectsGl;
}

namespace atmolut::viewer {

// "#version 410 core", the set's defines, the scene's (objects_defines), shader_library_source(),
// objects_glsl() and the scene's main; with sky_view, the main that reads the frame's sky-view
// table.
std::string scene_fragment_source(const ShaderData& data, bool sky_view = false, const std::string& scene_defines = "");

// Linear radiance, RGBA floats, row 0 at the top; alpha 1 where the view hits the ground, 2
// where it hits an object first.
struct LinearImage {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

class SceneRenderer {
 public:
  // sky_view_width x sky_view_height > 0: a camera in the atmosphere takes each frame's light from
  // a sky-view table of that size (atmolut_sky_view.glsl; 2 reads a pixel, about 1 % at 192 x 108),
  // a camera in space the per-pixel evaluation.
  // content (it must outlive the renderer): objects on the ground, which cast their shadow on
  // the ground, each other and into the haze, and the ground's albedo map.
  explicit SceneRenderer(const LutSet& luts, ShaderTextureFormat format = ShaderTextureFormat::float32,
                         int sky_view_width = 0, int sky_view_height = 0, const SceneContent* content = nullptr);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // One frame into an RGBA32F target, read back. Throws Error on a GL error.
  LinearImage render(const ViewPreset& view, int width, int height);
  // Milliseconds of each of `frames` frames of the view, glFinish after each.
  std::vector<double> time_frames(const ViewPreset& view, int width, int height, int frames);
  // Whether the objects cast their shadow (on by default; off: what the shadow tests compare to).
  void set_shadows(bool on) { shadows_ = on; }
  const ObjectsGl* objects() const { return objects_.get(); }

 private:
  void draw(const ViewPreset& view, int width, int height);
  const LutSet* luts_;
  ShaderData data_;
  gl::GlAtmosphere atmosphere_;
  gl::GlProgram program_;
  std::unique_ptr<gl::GlProgram> sky_view_program_, table_program_;
  std::unique_ptr<gl::detail::FloatTarget> table_;
  std::unique_ptr<ObjectsGl> objects_;
  bool shadows_ = true;
  unsigned vertex_array_ = 0;
};

}  // namespace atmolut::viewer
