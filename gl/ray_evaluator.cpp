// GlRayEvaluator: one fragment per view ray, atmo_view() in the shared GLSL, results read back.
#include <algorithm>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "atmolut/error.h"
#include "atmolut/gl.h"
#include "render_target.h"

namespace atmolut::gl {

namespace {

// Texture units of the two ray textures; the atmosphere's textures follow them.
constexpr int kRayUnits = 2;

std::string fragment_source(const std::string& library_source) {
  return "#version 410 core\n" + library_source +
         "\n"
         "// atmolut::gl's ray evaluator: ray k of the row-major grid is texel k of both textures.\n"
         "uniform sampler2D atmolut_eval_rays0;  // altitude_m, mu, mu_s, nu\n"
         "uniform sampler2D atmolut_eval_rays1;  // max_distance_m, sin_mu, sun_across, unused\n"
         "uniform int atmolut_include_multiple;\n"
         "layout(location = 0) out vec4 atmolut_out_radiance;\n"
         "layout(location = 1) out vec4 atmolut_out_transmittance;\n"
         "void main() {\n"
         "  ivec2 p = ivec2(gl_FragCoord.xy);\n"
         "  vec4 a = texelFetch(atmolut_eval_rays0, p, 0);\n"
         "  vec4 b = texelFetch(atmolut_eval_rays1, p, 0);\n"
         "  vec3 radiance, transmittance;\n"
         "  atmo_view_from_space(a.x, a.y, b.y, a.z, a.w, b.z, b.x, atmolut_include_multiple != 0, radiance,\n"
         "                       transmittance);\n"
         "  atmolut_out_radiance = vec4(radiance, 1.0);\n"
         "  atmolut_out_transmittance = vec4(transmittance, 1.0);\n"
         "}\n";
}

}  // namespace

GlRayEvaluator::GlRayEvaluator(const GlAtmosphere& atmosphere, const std::string& library_source)
    : atmosphere_(&atmosphere),
      program_(fullscreen_triangle_vertex_source(), fragment_source(library_source), "the ray evaluator") {
  glGenVertexArrays(1, &vertex_array_);  // core profile draws need a VAO, even without attributes
  check_gl_error("glGenVertexArrays");
}

GlRayEvaluator::~GlRayEvaluator() { glDeleteVertexArrays(1, &vertex_array_); }

GlRayResults GlRayEvaluator::evaluate(const std::vector<GlRay>& rays, bool include_multiple) {
  GlRayResults results;
  if (rays.empty()) return results;
  const size_t n = rays.size();
  const int width = static_cast<int>(std::min<size_t>(n, max_width));
  const size_t rows = (n + size_t(width) - 1) / size_t(width);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (rows > size_t(max_size))
    throw Error("GlRayEvaluator: " + std::to_string(n) + " rays need " + std::to_string(rows) +
                " rows, more than GL_MAX_TEXTURE_SIZE " + std::to_string(max_size) + "; evaluate them in parts");
  const int height = static_cast<int>(rows);

  // The padding texels of the last row hold a default GlRay: a valid ray whose result is dropped.
  const size_t texels = size_t(width) * size_t(height);
  std::vector<float> first(texels * 4), second(texels * 4);
  for (size_t k = 0; k < texels; ++k) {
    const GlRay ray = k < n ? rays[k] : GlRay{};
    const float a[4] = {ray.altitude_m, ray.mu, ray.mu_s, ray.nu};
    const float b[4] = {ray.max_distance_m, ray.sin_mu, ray.sun_across, ray.unused};
    std::copy(a, a + 4, first.begin() + std::ptrdiff_t(4 * k));
    std::copy(b, b + 4, second.begin() + std::ptrdiff_t(4 * k));
  }
  GLuint ray_textures[2] = {detail::upload_rgba32f(width, height, first), 0};
  try {
    ray_textures[1] = detail::upload_rgba32f(width, height, second);
    const detail::FloatTarget target(width, height, 2);

    const GLuint program = program_.id();
    atmosphere_->bind(program, kRayUnits);  // also makes the program current
    const char* samplers[2] = {"atmolut_eval_rays0", "atmolut_eval_rays1"};
    for (int u = 0; u < kRayUnits; ++u) {
      glActiveTexture(GL_TEXTURE0 + GLenum(u));
      glBindTexture(GL_TEXTURE_2D, ray_textures[u]);
      glUniform1i(glGetUniformLocation(program, samplers[u]), u);
    }
    glActiveTexture(GL_TEXTURE0);
    glUniform1i(glGetUniformLocation(program, "atmolut_include_multiple"), include_multiple ? 1 : 0);

    target.bind();
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glBindVertexArray(vertex_array_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    check_gl_error("GlRayEvaluator: glDrawArrays");

    const std::vector<float> radiance = target.read(0), transmittance = target.read(1);
    results.radiance.resize(n);
    results.transmittance.resize(n);
    for (size_t k = 0; k < n; ++k) {
      results.radiance[k] = glm::dvec3(radiance[4 * k], radiance[4 * k + 1], radiance[4 * k + 2]);
      results.transmittance[k] = glm::dvec3(transmittance[4 * k], transmittance[4 * k + 1], transmittance[4 * k + 2]);
    }
  } catch (...) {
    glDeleteTextures(2, ray_textures);
    throw;
  }
  glDeleteTextures(2, ray_textures);
  return results;
}

}  // namespace atmolut::gl
