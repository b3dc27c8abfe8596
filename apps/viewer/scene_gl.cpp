#include "scene_gl.h"

#include <chrono>
#include <memory>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include "render_target.h"
#include "scene.h"

namespace atmolut::viewer {

namespace {

// Per pixel: the view from the inverse view-projection (camera-relative), then the ground sphere
// (its near root from the camera's altitude, docs/shaders.md section 3) or the sky.
const char* kSceneMain = R"(
uniform mat4 viewer_inverse_view_projection;
uniform vec2 viewer_size;
uniform float viewer_altitude_m;
uniform vec3 viewer_up;
uniform vec3 viewer_sun;
uniform vec3 viewer_albedo;
uniform float viewer_hit_pad;
uniform sampler2D viewer_sky_rest, viewer_sky_mie;
out vec4 viewer_color;

// Distance to the ground sphere along the view, < 0 where it misses. Inside the atmosphere the
// library's own test and root (the segment's); beyond it, from the altitude of the view's
// closest point to the centre, h_l = h sin_mu - R_g mu^2 / (1 + sin_mu), as atmo_segment enters
// the top: R_g^2 - l^2 = -h_l (2 R_g + h_l) keeps the limb where r^2 mu^2 - rho^2 cancels.
float viewer_ground_distance(float h, vec3 up, vec3 view) {
  float r = atmo.bottom_radius + h;
  float mu = atmo_clamp_cosine(dot(up, view));
  if (h <= atmo.thickness) return atmo_ray_hits_ground(r, h, mu) ? atmo_distance_to_bottom(r, h, mu) : -1.0f;
  float sin_mu = length(cross(view, cross(up, view)));
  float h_l = h * sin_mu - atmo.bottom_radius * mu * mu / (1.0f + sin_mu);
  if (mu >= 0.0f || h_l > 0.0f) return -1.0f;
  return atmo_rho2(h) / (-r * mu + atmo_safe_sqrt(-h_l * (2.0f * atmo.bottom_radius + h_l)));
}

void main() {
  vec2 ndc = gl_FragCoord.xy / viewer_size * 2.0f - vec2(1.0f);
  vec4 near_point = viewer_inverse_view_projection * vec4(ndc, -1.0f, 1.0f);
  vec4 far_point = viewer_inverse_view_projection * vec4(ndc, 1.0f, 1.0f);
  vec3 view = normalize(far_point.xyz / far_point.w - near_point.xyz / near_point.w);
  float h = max(viewer_altitude_m, 0.0f);
  float d = viewer_ground_distance(h, viewer_up, view);
#ifdef VIEWER_SKY_VIEW
  // The frame's sky-view table gives the light of the whole view, to the top or to the ground
  // (a camera in the atmosphere); the transmittance per pixel.
  vec3 radiance = atmo_sky_from_view_table(viewer_sky_rest, viewer_sky_mie, h, viewer_up, view, viewer_sun);
  float r_c = atmo.bottom_radius + h;
  float mu_c = atmo_clamp_cosine(dot(viewer_up, view));
  vec3 transmittance = atmo_transmittance_along(r_c, h, mu_c, d >= 0.0f ? d : atmo_distance_to_top(r_c, h, mu_c),
                                                d >= 0.0f);
#else
  // One call site of the segment's radiance for the ground and the sky: a SIMD software
  // rasteriser runs both sides of a branch, so two (atmo_radiance_to_point on the ground,
  // atmo_sky_radiance in the sky) would cost twice. The bodies of those two functions: the
  // segment to the (padded) hit on the ground, the whole view in the sky.
  float max_distance = d >= 0.0f ? d * (1.0f + viewer_hit_pad) : -1.0f;
  AtmoSegment seg = atmo_segment_from_vectors(h, viewer_up, view, viewer_sun, max_distance);
  vec3 transmittance;
  vec3 radiance = atmo_segment_radiance(seg, true, transmittance);
#endif
  if (d >= 0.0f) {
    float r = atmo.bottom_radius + h;
    float mu_s = atmo_mu_s_at(r, dot(viewer_up, viewer_sun), dot(view, viewer_sun), d, atmo.bottom_radius);
    vec3 surface = viewer_albedo * (atmo_sun_irradiance(0.0f, mu_s) + atmo_sky_irradiance(0.0f, mu_s)) / ATMO_PI;
    radiance += transmittance * surface;
  } else {
    radiance += transmittance * atmo_sun_disk_radiance(view, viewer_sun);
  }
  viewer_color = vec4(radiance, d >= 0.0f ? 1.0f : 0.0f);
}
)";

// The frame's sky-view table (atmolut_sky_view.glsl): texel (x, y) by the full evaluation.
const char* kSkyViewMain = R"(
uniform float viewer_altitude_m, viewer_mu_s;
uniform ivec2 viewer_table_size;
layout(location = 0) out vec4 viewer_rest;
layout(location = 1) out vec4 viewer_mie;
void main() {
  atmo_sky_view_texels(int(gl_FragCoord.x), int(gl_FragCoord.y), viewer_table_size.x, viewer_table_size.y,
                       viewer_altitude_m, viewer_mu_s, true, viewer_rest, viewer_mie);
}
)";

constexpr int kSkyViewUnit = 14;  // the table's two texture units (the atmosphere's take 0 to 10)

}  // namespace

std::string scene_fragment_source(const ShaderData& data, bool sky_view) {
  return "#version 410 core\n" + data.defines + (sky_view ? "#define VIEWER_SKY_VIEW\n" : "") +
         shader_library_source() + kSceneMain;
}

SceneRenderer::SceneRenderer(const LutSet& luts, ShaderTextureFormat format, int sky_view_width, int sky_view_height)
    : luts_(&luts),
      data_(shader_data(luts)),
      atmosphere_(data_, format),
      program_(gl::fullscreen_triangle_vertex_source(), scene_fragment_source(data_, false), "atmolut-viewer scene") {
  glGenVertexArrays(1, &vertex_array_);
  if (sky_view_width > 0) {
    sky_view_program_ = std::make_unique<gl::GlProgram>(gl::fullscreen_triangle_vertex_source(),
                                                        scene_fragment_source(data_, true), "atmolut-viewer scene, sky view");
    table_program_ = std::make_unique<gl::GlProgram>(
        gl::fullscreen_triangle_vertex_source(), "#version 410 core\n" + data_.defines + shader_library_source() + kSkyViewMain,
        "atmolut-viewer sky-view table");
    table_ = std::make_unique<gl::detail::FloatTarget>(sky_view_width, sky_view_height, 2);
    table_->bind_textures(kSkyViewUnit);
  }
  gl::check_gl_error("atmolut-viewer: setting up");
}

SceneRenderer::~SceneRenderer() { glDeleteVertexArrays(1, &vertex_array_); }

void SceneRenderer::draw(const ViewPreset& view, int width, int height) {
  const FrameInputs f = frame_inputs(view, luts_->params(), width, height);
  // The sky-view table serves a camera in the atmosphere; from space every pixel takes its own.
  const bool sky_view = table_ && f.altitude_m <= luts_->params().thickness();
  if (sky_view) {
    GLint target = 0, viewport[4];
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    glGetIntegerv(GL_VIEWPORT, viewport);
    const unsigned t = table_program_->id();
    atmosphere_.bind(t);
    glUniform1f(glGetUniformLocation(t, "viewer_altitude_m"), float(f.altitude_m));
    glUniform1f(glGetUniformLocation(t, "viewer_mu_s"), float(glm::dot(f.up, f.sun)));
    glUniform2i(glGetUniformLocation(t, "viewer_table_size"), table_->width(), table_->height());
    table_->bind();
    glBindVertexArray(vertex_array_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  }
  const unsigned p = sky_view ? sky_view_program_->id() : program_.id();
  atmosphere_.bind(p);
  if (sky_view) {
    glUniform1i(glGetUniformLocation(p, "viewer_sky_rest"), kSkyViewUnit);
    glUniform1i(glGetUniformLocation(p, "viewer_sky_mie"), kSkyViewUnit + 1);
  }
  const glm::mat4 inverse(f.inverse_view_projection);
  const auto v3 = [&](const char* name, const glm::dvec3& v) {
    glUniform3f(glGetUniformLocation(p, name), float(v.x), float(v.y), float(v.z));
  };
  glUniformMatrix4fv(glGetUniformLocation(p, "viewer_inverse_view_projection"), 1, GL_FALSE, glm::value_ptr(inverse));
  glUniform2f(glGetUniformLocation(p, "viewer_size"), float(width), float(height));
  glUniform1f(glGetUniformLocation(p, "viewer_altitude_m"), float(f.altitude_m));
  glUniform1f(glGetUniformLocation(p, "viewer_hit_pad"), float(kHitDistancePad));
  v3("viewer_up", f.up);
  v3("viewer_sun", f.sun);
  v3("viewer_albedo", luts_->params().ground_albedo);
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  gl::check_gl_error("atmolut-viewer: drawing the scene");
}

LinearImage SceneRenderer::render(const ViewPreset& view, int width, int height) {
  gl::detail::FloatTarget target(width, height, 1);
  target.bind();
  draw(view, width, height);
  const std::vector<float> bottom_up = target.read(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::check_gl_error("atmolut-viewer: reading the frame back");
  LinearImage image{width, height, std::vector<float>(bottom_up.size())};
  const size_t row = size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(bottom_up.begin() + std::ptrdiff_t(size_t(height - 1 - y) * row), row,
                image.rgba.begin() + std::ptrdiff_t(size_t(y) * row));
  return image;
}

std::vector<double> SceneRenderer::time_frames(const ViewPreset& view, int width, int height, int frames) {
  gl::detail::FloatTarget target(width, height, 1);
  target.bind();
  std::vector<double> ms;
  glFinish();
  for (int k = 0; k < frames; ++k) {
    const auto start = std::chrono::steady_clock::now();
    draw(view, width, height);
    glFinish();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return ms;
}

}  // namespace atmolut::viewer
