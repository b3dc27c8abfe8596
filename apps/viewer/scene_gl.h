#pragma once
// atmolut-viewer's frame on GL 4.1 core: one full-screen fragment shader (the shared GLSL and
// the scene's main) that ray-traces the ground sphere and samples the baked tables per pixel.
// Needs a current GlContext from construction to destruction.
#include <string>
#include <vector>

#include <atmolut/gl.h>
#include <atmolut/lut_set.h>
#include <atmolut/shader_data.h>
#include <atmolut/views.h>

namespace atmolut::viewer {

// "#version 410 core", the set's defines, shader_library_source() and the scene's main.
std::string scene_fragment_source(const ShaderData& data);

// Linear radiance, RGBA floats, row 0 at the top; alpha 1 where the view hits the ground.
struct LinearImage {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

class SceneRenderer {
 public:
  explicit SceneRenderer(const LutSet& luts, ShaderTextureFormat format = ShaderTextureFormat::float32);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // One frame into an RGBA32F target, read back. Throws Error on a GL error.
  LinearImage render(const ViewPreset& view, int width, int height);
  // Milliseconds of each of `frames` frames of the view, glFinish after each.
  std::vector<double> time_frames(const ViewPreset& view, int width, int height, int frames);

 private:
  void draw(const ViewPreset& view, int width, int height);
  const LutSet* luts_;
  ShaderData data_;
  gl::GlAtmosphere atmosphere_;
  gl::GlProgram program_;
  unsigned vertex_array_ = 0;
};

}  // namespace atmolut::viewer
