#pragma once
// atmolut-viewer's display pass: a float texture of linear radiance (the scene's frame) drawn to
// the current framebuffer through the display rule. Needs a current GL 4.1 core context from
// construction to destruction.
#include <string>

#include <atmolut/gl.h>
#include <atmolut/params.h>

namespace atmolut::viewer {

// The display pass's whole fragment shader ("#version 410 core"): the apps' display rule,
// apps/common/display.glsl (radiance divided by the solar irradiance per channel, exposed,
// 1 - exp(-x), sRGB-encoded, dithered: the screenshots' rule, one source), applied to each
// window pixel numbered as a screenshot's (row 0 at the top), so that the window shows the
// PNG's codes. The window's GLSL is here alone.
std::string display_fragment_source();

class DisplayPass {
 public:
  DisplayPass();
  ~DisplayPass();
  DisplayPass(const DisplayPass&) = delete;
  DisplayPass& operator=(const DisplayPass&) = delete;

  // Covers the current viewport (at the origin) with `radiance_texture` (GL_TEXTURE_2D, any
  // size: sampled bilinearly, so a frame rendered at a fraction of the window fills it) through
  // the rule, into a framebuffer of 8 bits a channel (the codes / 255).
  // Uses texture unit 0 and leaves it active. Throws Error on a GL error.
  void draw(unsigned radiance_texture, const Rgb& solar_irradiance, double exposure);

 private:
  gl::GlProgram program_;
  unsigned vertex_array_ = 0;
  int radiance_location_ = -1, solar_location_ = -1, exposure_location_ = -1, viewport_location_ = -1;
};

}  // namespace atmolut::viewer
