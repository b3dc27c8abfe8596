#include "scene_gl.h"

#include <chrono>
#include <memory>

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <atmolut/error.h>

#include "methods_glsl.h"
#include "objects_gl.h"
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
uniform sampler2D viewer_sky_rest, viewer_sky_mie, viewer_sky_transmittance, viewer_irradiance;
uniform float viewer_irradiance_top_m;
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

// The view's segment from the point `start_m` along it (0: the camera), cut at max_distance_m
// from there (< 0: to the top or the ground): atmo_segment_from_vectors at the camera (the same
// operations, so the same bits), else its cosines carried along the ray (Bruneton's formulas,
// the altitude from r_d^2 - R_g^2 without cancellation; l = r sin_mu and sun_across do not
// change along it).
AtmoSegment viewer_segment_along(float h, vec3 up, vec3 view, vec3 sun, float start_m, float max_distance_m) {
  vec3 across = cross(view, cross(up, view));
  float sin_mu = length(across);
  float sun_across = sin_mu > 0.0f ? dot(across, sun) / sin_mu : 0.0f;
  float mu = dot(up, view);
  float mu_s = dot(up, sun);
  float nu = dot(view, sun);
  if (start_m > 0.0f) {
    float r = atmo.bottom_radius + h;
    AtmoPoint p = atmo_point_at(r, h, mu, start_m);
    sin_mu *= r / p.r;
    mu = atmo_mu_at(r, mu, start_m, p.r);
    mu_s = atmo_mu_s_at(r, mu_s, nu, start_m, p.r);
    h = p.h;
  }
  return atmo_segment(h, mu, sin_mu, mu_s, nu, sun_across, max_distance_m);
}

// The light of a segment by the frame's method (the seed's and the ray-march's: single
// scattering, so a shadow's part is all of it).
vec3 viewer_segment_light(AtmoSegment seg, bool all_orders, OUT(vec3) transmittance) {
#if defined(VIEWER_METHOD_SEED)
  return atmo_seed_segment(seg, transmittance);
#elif defined(VIEWER_METHOD_RAYMARCH)
  return atmo_raymarch_segment(seg, transmittance);
#else
  return atmo_segment_radiance(seg, all_orders, transmittance);
#endif
}

// The average of max(cos, 0) over the sun's disk for a surface whose normal makes cosine c with
// the sun (atmo_sun_irradiance's factor, for any normal): 0 below -alpha, c above alpha.
float viewer_disk_cos_factor(float c) {
  float alpha = atmo.sun_angular_radius;
  return c < -alpha ? 0.0f : (c > alpha ? c : (c + alpha) * (c + alpha) / (4.0f * alpha));
}

void main() {
  vec2 ndc = gl_FragCoord.xy / viewer_size * 2.0f - vec2(1.0f);
  vec4 near_point = viewer_inverse_view_projection * vec4(ndc, -1.0f, 1.0f);
  vec4 far_point = viewer_inverse_view_projection * vec4(ndc, 1.0f, 1.0f);
  vec3 view = normalize(far_point.xyz / far_point.w - near_point.xyz / near_point.w);
  float h = max(viewer_altitude_m, 0.0f);
  float r = atmo.bottom_radius + h;
  float mu = atmo_clamp_cosine(dot(viewer_up, view));
  float d_ground = viewer_ground_distance(h, viewer_up, view);
  // The nearest surface: an object of the G-buffer where it is nearer than the ground.
#ifdef VIEWER_HAS_OBJECTS
  vec4 object = texelFetch(viewer_object_geometry, ivec2(gl_FragCoord.xy), 0);
#else
  vec4 object = vec4(-1.0f);
#endif
  bool on_object = object.x > 0.0f && (d_ground < 0.0f || object.x < d_ground);
  float d = on_object ? object.x : d_ground;
  bool surface = d >= 0.0f;
  // The objects' shadow along the view: [a, b] within the view's end (the surface, or the top;
  // from space a bound past the atmosphere's far side).
  float t_end = surface ? d : (h <= atmo.thickness ? atmo_distance_to_top(r, h, mu) : r + atmo.top_radius);
  vec2 shadow = viewer_shadow_interval(view, t_end);
  bool shadowed = shadow.y > shadow.x;
  vec3 transmittance = vec3(1.0f);
  vec3 radiance = vec3(0.0f);
  vec3 removed = vec3(0.0f);
  int first_part = 0;
#ifdef VIEWER_SKY_VIEW
  // The frame's sky-view table gives the light and the transmittance of the whole view, to the
  // top or to the ground (a camera in the atmosphere). An object cuts the view short: its pixels
  // take part 0 below.
  radiance = atmo_sky_from_view_table(viewer_sky_rest, viewer_sky_mie, h, viewer_up, view, viewer_sun);
  transmittance = atmo_transmittance_from_view_table(viewer_sky_transmittance, h, viewer_up, view);
  first_part = on_object ? 0 : 1;
#endif
  // One call site of the segment's radiance, in a loop over at most two parts: a SIMD software
  // rasteriser runs both sides of a branch, so separate calls would each cost every pixel, while
  // a loop stops where all its pixels are done. Part 0: the view's segment, all orders, to the
  // (padded) ground hit (the table's whole ray), to the object (a segment cut short) or to the
  // top. Part 1, where the view crosses the objects' shadow: single scattering of [a, b] seen
  // from a, which the objects keep the sun from (its multiple scattering stays: the sky still
  // lights the shadow). The view's light less T(0, a) times it is S_total - T(0,a) (S(a) -
  // T(a,b) S(b)), which tends to S_total as b - a -> 0: no step at the shadow's edge.
  // llvmpipe runs a loop's body once more than its pixels do (its mask is tested at the end), so
  // without objects there is no loop: one call per pixel, none at all in the sky-view frame.
#if defined(VIEWER_HAS_OBJECTS)
  int parts = shadowed ? 2 : 1;
  for (int k = first_part; k < parts; ++k) {
    bool whole = k == 0;
    float max_distance = on_object ? d : (surface ? d * (1.0f + viewer_hit_pad) : -1.0f);
    AtmoSegment seg = viewer_segment_along(h, viewer_up, view, viewer_sun, whole ? 0.0f : shadow.x,
                                           whole ? max_distance : shadow.y - shadow.x);
    vec3 part_transmittance;
    vec3 light = viewer_segment_light(seg, whole && VIEWER_ALL_ORDERS, part_transmittance);
    if (whole) {
      radiance = light;
      transmittance = part_transmittance;
    } else {
      removed = light;
    }
  }
#elif !defined(VIEWER_SKY_VIEW)
  AtmoSegment seg = viewer_segment_along(h, viewer_up, view, viewer_sun, 0.0f, surface ? d * (1.0f + viewer_hit_pad) : -1.0f);
  radiance = viewer_segment_light(seg, VIEWER_ALL_ORDERS, transmittance);
#endif
#ifdef VIEWER_HAS_OBJECTS
  if (shadowed) {
    AtmoSegment to_a = viewer_segment_along(h, viewer_up, view, viewer_sun, 0.0f, shadow.x);
    vec3 t_a = to_a.in_air ? atmo_transmittance_along(to_a.r, to_a.h, to_a.mu, to_a.air_m, to_a.ray_hits_ground) : vec3(1.0f);
    radiance = max(radiance - t_a * removed, vec3(0.0f));
  }
#endif
  if (surface) {
    // Lambertian: albedo (sun's irradiance at the point for its normal, where the objects leave
    // it lit, + the sky's, Bruneton's (1 + n.zenith) / 2 for a tilted surface) / pi.
    AtmoPoint p = atmo_point_at(r, h, mu, d);
    float altitude = on_object ? max(p.h, 0.0f) : 0.0f;
    float mu_s = atmo_mu_s_at(r, dot(viewer_up, viewer_sun), dot(view, viewer_sun), d,
                              on_object ? p.r : atmo.bottom_radius);
    vec3 zenith = normalize(viewer_up * r + view * d);
    vec3 n = on_object ? vec3(object.y, object.z, object.w) : zenith;
#ifdef VIEWER_HAS_OBJECTS
    vec3 albedo = on_object ? texelFetch(viewer_object_surface, ivec2(gl_FragCoord.xy), 0).rgb
                            : viewer_ground_albedo(zenith, viewer_albedo);
    float lit = viewer_shadows_on
                    ? 1.0f - viewer_shadow_occlusion(viewer_shadow_coords(view * d + n * viewer_shadow_normal_offset_m))
                    : 1.0f;
#else
    vec3 albedo = viewer_ground_albedo(zenith, viewer_albedo);
    float lit = 1.0f;
#endif
    // The irradiance at the point, per pixel (the disk's 8 chords); with the sky-view table the
    // ground where the objects leave it lit reads the set's surface irradiance table instead. A
    // loop of none or one pass, so that a SIMD rasteriser skips it where all its pixels read
    // the table.
    vec3 irradiance = vec3(0.0f);
#if defined(VIEWER_SKY_VIEW) && !defined(VIEWER_HAS_OBJECTS)
    irradiance = atmo_irradiance_from_table(viewer_irradiance, viewer_irradiance_top_m, 0.0f, mu_s);
#elif !defined(VIEWER_HAS_OBJECTS)
    irradiance = atmo_sun_irradiance(0.0f, mu_s) + atmo_sky_irradiance(0.0f, mu_s);
#else
    int own = 1;
#ifdef VIEWER_SKY_VIEW
    own = on_object || lit < 1.0f ? 1 : 0;
    if (own == 0) irradiance = atmo_irradiance_from_table(viewer_irradiance, viewer_irradiance_top_m, 0.0f, mu_s);
#endif
    for (int i = 0; i < own; ++i) {
      vec3 sun_light = atmo.solar_irradiance * atmo_transmittance_to_sun(altitude, mu_s) *
                       (viewer_disk_cos_factor(on_object ? dot(n, viewer_sun) : mu_s) * lit);
      vec3 sky_light = atmo_sky_irradiance(altitude, mu_s) * (on_object ? 0.5f * (1.0f + dot(n, zenith)) : 1.0f);
      irradiance = sun_light + sky_light;
    }
#endif
    radiance += transmittance * albedo * irradiance / ATMO_PI;
  } else {
    radiance += transmittance * atmo_sun_disk_radiance(view, viewer_sun);
  }
  viewer_color = vec4(radiance, surface ? (on_object ? 2.0f : 1.0f) : 0.0f);
}
)";

// The frame's sky-view table (atmolut_sky_view.glsl): texel (x, y) by the full evaluation.
const char* kSkyViewMain = R"(
uniform float viewer_altitude_m, viewer_mu_s;
uniform ivec2 viewer_table_size;
layout(location = 0) out vec4 viewer_rest;
layout(location = 1) out vec4 viewer_mie;
layout(location = 2) out vec4 viewer_transmittance;
void main() {
  atmo_sky_view_texels(int(gl_FragCoord.x), int(gl_FragCoord.y), viewer_table_size.x, viewer_table_size.y,
                       viewer_altitude_m, viewer_mu_s, VIEWER_ALL_ORDERS, viewer_rest, viewer_mie);
  viewer_transmittance = atmo_sky_view_transmittance_texel(int(gl_FragCoord.y), viewer_table_size.y, viewer_altitude_m);
}
)";

// The set's surface irradiance table (atmolut_sky_view.glsl), drawn once.
const char* kIrradianceMain = R"(
uniform float viewer_irradiance_top_m;
uniform ivec2 viewer_table_size;
out vec4 viewer_irradiance;
void main() {
  viewer_irradiance = atmo_irradiance_table_texel(int(gl_FragCoord.x), int(gl_FragCoord.y), viewer_table_size.x,
                                                  viewer_table_size.y, viewer_irradiance_top_m);
}
)";

// Texture units: the atmosphere's take 0 to 10, the sky-view table's three 11 to 13, the
// irradiance table 14 (GL 4.1 promises 16 to a fragment shader).
constexpr int kSkyViewUnit = 11, kIrradianceUnit = 14;
// The objects' four (ObjectsGl::bind: the G-buffer's two, the shadow map, the albedo map), past
// the fragment shader's 16 in the combined range; a fragment shader uses at most the set's
// samplers it reads (7 of 11 for the default earth set) + 4 + the sky view's 4.
constexpr int kObjectUnit = 16;
// The surface irradiance table: 512 sun cosines x 16 altitudes up to a sixth of the shell
// (10 km on Earth), p99 3e-4 of the noon ground's irradiance (tests/test_glsl.cpp).
constexpr int kIrradianceWidth = 512, kIrradianceHeight = 16;

// The program's head: the version, the set's defines, whether the tables' light takes every
// baked order, the library.
std::string library_head(const ShaderData& data, bool all_orders, const std::string& defines = "") {
  return "#version 410 core\n" + data.defines + defines + "const bool VIEWER_ALL_ORDERS = " +
         (all_orders ? "true" : "false") + ";\n" + shader_library_source();
}

}  // namespace

std::string scene_fragment_source(const ShaderData& data, bool sky_view, SceneMethod method, bool all_orders,
                                  const std::string& scene_defines) {
  const char* define = method == SceneMethod::seed       ? "#define VIEWER_METHOD_SEED\n"
                       : method == SceneMethod::raymarch ? "#define VIEWER_METHOD_RAYMARCH\n"
                                                         : "";
  return library_head(data, all_orders, std::string(sky_view ? "#define VIEWER_SKY_VIEW\n" : "") + define + scene_defines) +
         methods_glsl_source() + objects_glsl() + kSceneMain;
}

SceneRenderer::SceneRenderer(const LutSet& luts, ShaderTextureFormat format, int sky_view_width, int sky_view_height,
                             SceneMethod method, bool all_orders, const SceneContent* content)
    : luts_(&luts),
      data_(shader_data(luts)),
      atmosphere_(data_, format),
      program_(gl::fullscreen_triangle_vertex_source(),
               scene_fragment_source(data_, false, method, all_orders, content ? objects_defines(*content) : ""),
               std::string("atmolut-viewer scene, ") + name_of(method)) {
  if (sky_view_width > 0 && method != SceneMethod::lut)
    throw Error(std::string("the sky-view table serves the lut method, not ") + name_of(method));
  glGenVertexArrays(1, &vertex_array_);
  if (content && !content->empty()) objects_ = std::make_unique<ObjectsGl>(*content, luts.params().bottom_radius);
  if (sky_view_width > 0) {
    sky_view_program_ = std::make_unique<gl::GlProgram>(
        gl::fullscreen_triangle_vertex_source(),
        scene_fragment_source(data_, true, method, all_orders, content ? objects_defines(*content) : ""),
        "atmolut-viewer scene, sky view");
    table_program_ = std::make_unique<gl::GlProgram>(
        gl::fullscreen_triangle_vertex_source(), library_head(data_, all_orders) + kSkyViewMain,
        "atmolut-viewer sky-view table");
    table_ = std::make_unique<gl::detail::FloatTarget>(sky_view_width, sky_view_height, 3);
    table_->bind_textures(kSkyViewUnit);
    draw_irradiance_table();
  }
  gl::check_gl_error("atmolut-viewer: setting up");
}

SceneRenderer::~SceneRenderer() {
  objects_.reset();
  glDeleteVertexArrays(1, &vertex_array_);
}

float SceneRenderer::irradiance_top_m() const { return float(luts_->params().thickness() / 6.0); }

void SceneRenderer::draw_irradiance_table() {
  const gl::GlProgram program(gl::fullscreen_triangle_vertex_source(),
                              library_head(data_, true) + kIrradianceMain,
                              "atmolut-viewer irradiance table");
  irradiance_ = std::make_unique<gl::detail::FloatTarget>(kIrradianceWidth, kIrradianceHeight, 1);
  GLint target = 0, viewport[4];
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  glGetIntegerv(GL_VIEWPORT, viewport);
  atmosphere_.bind(program.id());
  glUniform1f(glGetUniformLocation(program.id(), "viewer_irradiance_top_m"), irradiance_top_m());
  glUniform2i(glGetUniformLocation(program.id(), "viewer_table_size"), kIrradianceWidth, kIrradianceHeight);
  irradiance_->bind();
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  irradiance_->bind_textures(kIrradianceUnit);
  gl::check_gl_error("atmolut-viewer: the irradiance table");
}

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
  if (objects_) objects_->prepare(view, width, height);
  const unsigned p = sky_view ? sky_view_program_->id() : program_.id();
  atmosphere_.bind(p);
  if (objects_) objects_->bind(p, kObjectUnit, view, shadows_);
  if (sky_view) {
    glUniform1i(glGetUniformLocation(p, "viewer_sky_rest"), kSkyViewUnit);
    glUniform1i(glGetUniformLocation(p, "viewer_sky_mie"), kSkyViewUnit + 1);
    glUniform1i(glGetUniformLocation(p, "viewer_sky_transmittance"), kSkyViewUnit + 2);
    glUniform1i(glGetUniformLocation(p, "viewer_irradiance"), kIrradianceUnit);
    glUniform1f(glGetUniformLocation(p, "viewer_irradiance_top_m"), irradiance_top_m());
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

std::vector<SceneRenderer::FrameTime> SceneRenderer::time_frames(const ViewPreset& view, int width, int height,
                                                                 int frames) {
  gl::detail::FloatTarget target(width, height, 1);
  target.bind();
  GLuint query = 0;
  glGenQueries(1, &query);
  std::vector<FrameTime> times;
  glFinish();
  for (int k = 0; k < frames; ++k) {
    const auto start = std::chrono::steady_clock::now();
    glBeginQuery(GL_TIME_ELAPSED, query);
    draw(view, width, height);
    glEndQuery(GL_TIME_ELAPSED);
    glFinish();
    const double wall = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    GLuint64 ns = 0;
    glGetQueryObjectui64v(query, GL_QUERY_RESULT, &ns);
    times.push_back({double(ns) * 1e-6, wall});
  }
  glDeleteQueries(1, &query);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  gl::check_gl_error("atmolut-viewer: timing frames");
  return times;
}

void SceneRenderer::render_into(const gl::detail::FloatTarget& target, const ViewPreset& view) {
  target.bind();
  draw(view, target.width(), target.height());
}

}  // namespace atmolut::viewer
