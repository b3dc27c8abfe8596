#include "display_gl.h"

#include <epoxy/gl.h>

#include "display_glsl.h"  // generated from apps/common/display.glsl

namespace atmolut::viewer {

std::string display_fragment_source() {
  // The rule is apps/common/display.glsl's display_code (the PNGs' too, through display.h);
  // this main only feeds it the window's pixel.
  return std::string("#version 410 core\n") + display_glsl_source() + R"(
uniform sampler2D display_radiance;  // linear radiance, the set's units
uniform vec3 display_solar_irradiance;
uniform float display_exposure;
uniform vec2 display_viewport_size;  // pixels of the framebuffer drawn to
out vec4 display_color;

void main() {
  vec3 radiance = texture(display_radiance, gl_FragCoord.xy / display_viewport_size).rgb;
  // The pixel numbered as in a screenshot, row 0 at the top: the dither's hash takes it.
  int x = int(gl_FragCoord.x), y = int(display_viewport_size.y) - 1 - int(gl_FragCoord.y);
  display_color = vec4(display_code(radiance / display_solar_irradiance, display_exposure, x, y) / 255.0f, 1.0f);
}
)";
}

DisplayPass::DisplayPass()
    : program_(gl::fullscreen_triangle_vertex_source(), display_fragment_source(), "atmolut-viewer display") {
  glGenVertexArrays(1, &vertex_array_);
  radiance_location_ = glGetUniformLocation(program_.id(), "display_radiance");
  solar_location_ = glGetUniformLocation(program_.id(), "display_solar_irradiance");
  exposure_location_ = glGetUniformLocation(program_.id(), "display_exposure");
  viewport_location_ = glGetUniformLocation(program_.id(), "display_viewport_size");
  gl::check_gl_error("atmolut-viewer: setting up the display pass");
}

DisplayPass::~DisplayPass() { glDeleteVertexArrays(1, &vertex_array_); }

void DisplayPass::draw(unsigned radiance_texture, const Rgb& solar_irradiance, double exposure) {
  GLint viewport[4] = {0, 0, 1, 1};
  glGetIntegerv(GL_VIEWPORT, viewport);
  glUseProgram(program_.id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, radiance_texture);
  // Bilinear: the frame may be smaller than the window (the panel's render scale).
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glUniform1i(radiance_location_, 0);
  glUniform3f(solar_location_, float(solar_irradiance.r), float(solar_irradiance.g), float(solar_irradiance.b));
  glUniform1f(exposure_location_, float(exposure));
  glUniform2f(viewport_location_, float(viewport[2]), float(viewport[3]));
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  gl::check_gl_error("atmolut-viewer: the display pass");
}

}  // namespace atmolut::viewer
