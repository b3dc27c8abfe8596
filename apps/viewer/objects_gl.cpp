#include "objects_gl.h"

#include <cmath>
#include <numbers>

#include <epoxy/gl.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <atmolut/error.h>

namespace atmolut::viewer {

namespace {

// The G-buffer's depth: the distance over this, written to a float depth buffer, keeps float's
// relative precision at every distance (a perspective depth would keep 1e-3 of it at 30 km).
constexpr double kDepthRange_m = 1e12;
constexpr double kNearPlane_m = 0.01;  // the G-buffer's projection clips nearer than this
// The depth bias of the shadow's comparison and the surfaces' normal offset, in shadow texels:
// a lit surface's own depth varies by its slope times a texel between the four compared texels.
constexpr double kShadowBiasTexels = 1.5, kNormalOffsetTexels = 1.5;

// The shadow map is a float depth texture: the orthographic depth is z / 2R_b, the metres behind
// the tangent plane over the sphere's diameter, in [0, 1] for every surface within the sphere.
const char* kShadowVertex = R"(#version 410 core
layout(location = 0) in vec3 viewer_position;
uniform mat4 viewer_object_to_shadow;  // object frame to shadow coordinates (u, v, z metres)
uniform float viewer_shadow_radius_m;
void main() {
  vec4 s = viewer_object_to_shadow * vec4(viewer_position, 1.0);
  gl_Position = vec4(2.0 * s.x - 1.0, 2.0 * s.y - 1.0, s.z / viewer_shadow_radius_m - 1.0, 1.0);
}
)";
const char* kShadowFragment = R"(#version 410 core
void main() {}
)";

const char* kGbufferVertex = R"(#version 410 core
layout(location = 0) in vec3 viewer_position;
layout(location = 1) in vec3 viewer_normal;
uniform mat4 viewer_object_to_camera;  // object frame to camera-relative world axes
uniform mat3 viewer_normal_to_world;
uniform mat4 viewer_view_projection;   // the view's rotation and perspective, no translation
out vec3 viewer_relative;
out vec3 viewer_world_normal;
void main() {
  vec4 p = viewer_object_to_camera * vec4(viewer_position, 1.0);
  viewer_relative = p.xyz;
  viewer_world_normal = viewer_normal_to_world * viewer_normal;
  gl_Position = viewer_view_projection * vec4(p.xyz, 1.0);
}
)";
// Interpolated at the pixel's centre, the camera-relative position lies on the pixel's ray: its
// length is the distance along that ray. A back face's normal is turned to the viewer.
const char* kGbufferFragment = R"(#version 410 core
in vec3 viewer_relative;
in vec3 viewer_world_normal;
uniform vec3 viewer_albedo;
uniform float viewer_depth_scale;
layout(location = 0) out vec4 viewer_geometry;
layout(location = 1) out vec4 viewer_surface;
void main() {
  float d = length(viewer_relative);
  vec3 n = normalize(viewer_world_normal);
  if (!gl_FrontFacing) n = -n;
  viewer_geometry = vec4(d, n);
  viewer_surface = vec4(viewer_albedo, 1.0);
  gl_FragDepth = min(d * viewer_depth_scale, 1.0);
}
)";

const char* kObjectsGlsl = R"(
uniform sampler2D viewer_object_geometry;  // the G-buffer: distance along the ray (< 0: none), world normal
uniform sampler2D viewer_object_surface;   // albedo
uniform sampler2DShadow viewer_shadow_map;  // the first surface's z / 2R_b; compared GREATER, filtered LINEAR
uniform sampler2D viewer_ground_albedo_map;
uniform bool viewer_shadows_on;
uniform vec3 viewer_shadow_origin;         // the camera's shadow coordinates (u, v, z)
uniform mat3 viewer_shadow_axes;           // their derivative along a camera-relative offset
uniform float viewer_shadow_depth_scale;    // 1 / 2R_b
uniform float viewer_shadow_bias_m;
uniform float viewer_shadow_normal_offset_m;

vec3 viewer_shadow_coords(vec3 relative) { return viewer_shadow_origin + viewer_shadow_axes * relative; }

// The fraction of the sun the objects hide at shadow coordinates s, by a filtered comparison
// (the sampler's: GL compares each of the four texels around s, 1 where s lies more than the
// bias behind the surface it holds, then blends the four bilinearly), so the result is
// continuous across the shadow's edge. Beyond the sphere the reference clamps to 1, still
// behind every surface; outside the map the border texels answer, which the bounding sphere
// leaves empty (depth 1).
float viewer_shadow_occlusion(vec3 s) {
#ifdef VIEWER_HAS_OBJECTS
  float reference = clamp((s.z - viewer_shadow_bias_m) * viewer_shadow_depth_scale, 0.0f, 1.0f);
  return textureLod(viewer_shadow_map, vec3(s.x, s.y, reference), 0.0f);
#else
  return 0.0f;
#endif
}

// The shadowed interval [a, b] of the view ray over [0, t_end] (objects_gl.h: marched through
// the map, its length and centroid); vec2(1, 0) where it has none.
vec2 viewer_shadow_interval(vec3 view, float t_end) {
  vec2 none = vec2(1.0f, 0.0f);
#ifdef VIEWER_HAS_OBJECTS
  if (!viewer_shadows_on) return none;
  vec3 s0 = viewer_shadow_origin;
  vec3 ds = viewer_shadow_axes * view;
  float t0 = 0.0f;
  float t1 = t_end;
  // The prism the map's square sweeps along the sun: 0 <= u, v <= 1.
  for (int k = 0; k < 2; ++k) {
    if (abs(ds[k]) < 1e-20f) {
      if (s0[k] < 0.0f || s0[k] > 1.0f) return none;
    } else {
      float ta = -s0[k] / ds[k];
      float tb = (1.0f - s0[k]) / ds[k];
      t0 = max(t0, min(ta, tb));
      t1 = min(t1, max(ta, tb));
    }
  }
  // Behind the sun-facing tangent plane, z >= 0.
  if (ds.z > 0.0f) t0 = max(t0, -s0.z / ds.z);
  else if (ds.z < 0.0f) t1 = min(t1, -s0.z / ds.z);
  else if (s0.z < 0.0f) return none;
  if (!(t1 > t0)) return none;
  const int kSteps = 64;
  const int kRefine = 8;
  float dt = (t1 - t0) / float(kSteps);
  float length_m = 0.0f;
  float moment = 0.0f;  // integral of t o(t) dt
  float o_prev = viewer_shadow_occlusion(s0 + t0 * ds);
  for (int i = 1; i <= kSteps; ++i) {
    float t = t0 + float(i) * dt;
    float o = viewer_shadow_occlusion(s0 + t * ds);
    if (o != o_prev) {
      for (int j = 0; j < kRefine; ++j) {
        float tj = t - dt + (float(j) + 0.5f) * dt / float(kRefine);
        float oj = viewer_shadow_occlusion(s0 + tj * ds);
        length_m += oj * dt / float(kRefine);
        moment += oj * tj * dt / float(kRefine);
      }
    } else {
      length_m += o * dt;
      moment += o * (t - 0.5f * dt) * dt;
    }
    o_prev = o;
  }
  if (!(length_m > 0.0f)) return none;
  float c = moment / length_m;
  return vec2(max(c - 0.5f * length_m, 0.0f), min(c + 0.5f * length_m, t_end));
#else
  return none;
#endif
}

// The ground's albedo at the unit direction n from the planet's centre (albedo_map.h's rule).
vec3 viewer_ground_albedo(vec3 n, vec3 fallback) {
#ifdef VIEWER_HAS_ALBEDO_MAP
  float longitude = atan(n.x, n.z);
  float latitude = asin(clamp(n.y, -1.0f, 1.0f));
  return textureLod(viewer_ground_albedo_map, vec2(0.5f + longitude / (2.0f * ATMO_PI), 0.5f - latitude / ATMO_PI), 0.0f).rgb;
#else
  return fallback;
#endif
}
)";

void attach_texture(GLuint texture, GLint internal_format, int width, int height, GLenum format, GLenum attachment) {
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexImage2D(GL_TEXTURE_2D, 0, internal_format, width, height, 0, format, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, attachment, GL_TEXTURE_2D, texture, 0);
}

void check_framebuffer(const char* what) {
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) throw Error(std::string("atmolut-viewer: the ") + what + " is not a complete framebuffer");
}

// The caller's framebuffer binding and viewport, put back on destruction.
struct SavedTarget {
  GLint framebuffer = 0, viewport[4] = {0, 0, 0, 0};
  SavedTarget() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &framebuffer);
    glGetIntegerv(GL_VIEWPORT, viewport);
  }
  ~SavedTarget() {
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(framebuffer));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  }
};

glm::mat4 to_float(const glm::dmat4& m) { return glm::mat4(m); }

}  // namespace

glm::dvec3 ShadowFrame::coords(const glm::dvec3& world) const {
  const glm::dvec3 p = world - center;
  return glm::dvec3(glm::dot(p, s1) / (2.0 * radius) + 0.5, glm::dot(p, s2) / (2.0 * radius) + 0.5, radius - glm::dot(p, sun));
}

ShadowFrame shadow_frame(const ObjectGeometry& geometry, const glm::dvec3& sun, int size) {
  ShadowFrame f;
  f.center = geometry.bounds_center();
  f.radius = std::max(geometry.bounds_radius(), 1e-6);
  f.sun = glm::normalize(sun);
  f.s1 = glm::normalize(std::abs(f.sun.x) < 0.9 ? glm::cross(f.sun, glm::dvec3(1, 0, 0)) : glm::cross(f.sun, glm::dvec3(0, 1, 0)));
  f.s2 = glm::cross(f.sun, f.s1);
  f.size = size;
  return f;
}

const char* objects_glsl() { return kObjectsGlsl; }

std::string objects_defines(const SceneContent& content) {
  std::string d;
  if (!content.objects.empty()) d += "#define VIEWER_HAS_OBJECTS\n";
  if (!content.albedo.empty()) d += "#define VIEWER_HAS_ALBEDO_MAP\n";
  return d;
}

ObjectsGl::ObjectsGl(const SceneContent& content, double bottom_radius, int shadow_size)
    : geometry_(content.objects, bottom_radius), shadow_size_(shadow_size) {
  for (const PlacedModel& object : content.objects)
    for (const Mesh& mesh : object.model->meshes) {
      Draw d;
      d.object_to_world = object_to_world(object.placement, bottom_radius);
      d.albedo = glm::vec3(mesh.albedo);
      d.index_count = int(mesh.indices.size());
      glGenVertexArrays(1, &d.vertex_array);
      glBindVertexArray(d.vertex_array);
      glGenBuffers(3, d.buffers);
      glBindBuffer(GL_ARRAY_BUFFER, d.buffers[0]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.positions.size() * sizeof(glm::vec3)), mesh.positions.data(), GL_STATIC_DRAW);
      glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(0);
      glBindBuffer(GL_ARRAY_BUFFER, d.buffers[1]);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.normals.size() * sizeof(glm::vec3)), mesh.normals.data(), GL_STATIC_DRAW);
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(1);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.buffers[2]);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(),
                   GL_STATIC_DRAW);
      glBindVertexArray(0);
      draws_.push_back(d);
    }
  if (has_objects()) {
    shadow_program_ = std::make_unique<gl::GlProgram>(kShadowVertex, kShadowFragment, "atmolut-viewer shadow map");
    gbuffer_program_ = std::make_unique<gl::GlProgram>(kGbufferVertex, kGbufferFragment, "atmolut-viewer object G-buffer");
    glGenFramebuffers(1, &shadow_framebuffer_);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer_);
    glGenTextures(1, &shadow_texture_);
    glBindTexture(GL_TEXTURE_2D, shadow_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, shadow_size_, shadow_size_, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_GREATER);  // 1: the reference lies behind
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture_, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    check_framebuffer("shadow map");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  // The albedo map, or a 1 x 1 placeholder every unused sampler reads.
  glGenTextures(1, &empty_texture_);
  glBindTexture(GL_TEXTURE_2D, empty_texture_);
  const float zero[4] = {-1.0f, 0.0f, 0.0f, 0.0f};
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 1, 1, 0, GL_RGBA, GL_FLOAT, zero);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  if (!content.albedo.empty()) {
    glGenTextures(1, &albedo_texture_);
    glBindTexture(GL_TEXTURE_2D, albedo_texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, content.albedo.width, content.albedo.height, 0, GL_RGB, GL_FLOAT,
                 content.albedo.rgb.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  gl::check_gl_error("atmolut-viewer: uploading the objects");
}

ObjectsGl::~ObjectsGl() {
  for (Draw& d : draws_) {
    glDeleteBuffers(3, d.buffers);
    glDeleteVertexArrays(1, &d.vertex_array);
  }
  glDeleteTextures(1, &shadow_texture_);
  glDeleteFramebuffers(1, &shadow_framebuffer_);
  glDeleteTextures(2, gbuffer_textures_);
  glDeleteRenderbuffers(1, &gbuffer_depth_);
  glDeleteFramebuffers(1, &gbuffer_);
  glDeleteTextures(1, &albedo_texture_);
  glDeleteTextures(1, &empty_texture_);
}

void ObjectsGl::draw_shadow_map(const glm::dvec3& sun) {
  frame_ = shadow_frame(geometry_, sun, shadow_size_);
  // World to shadow coordinates as an affine map, in double; composed with each object's
  // placement before the rounding to float (the centre's 6e6 m cancel in double).
  glm::dmat4 world_to_shadow(1.0);
  const double scale = 1.0 / (2.0 * frame_.radius);
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 axis = k == 0 ? frame_.s1 * scale : k == 1 ? frame_.s2 * scale : -frame_.sun;
    for (int c = 0; c < 3; ++c) world_to_shadow[c][k] = axis[c];
    world_to_shadow[3][k] = -glm::dot(axis, frame_.center) + (k < 2 ? 0.5 : frame_.radius);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer_);
  glViewport(0, 0, shadow_size_, shadow_size_);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  const unsigned p = shadow_program_->id();
  glUseProgram(p);
  glUniform1f(glGetUniformLocation(p, "viewer_shadow_radius_m"), float(frame_.radius));
  for (const Draw& d : draws_) {
    const glm::mat4 m = to_float(world_to_shadow * d.object_to_world);
    glUniformMatrix4fv(glGetUniformLocation(p, "viewer_object_to_shadow"), 1, GL_FALSE, glm::value_ptr(m));
    glBindVertexArray(d.vertex_array);
    glDrawElements(GL_TRIANGLES, d.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(0);
  shadow_valid_ = true;
  gl::check_gl_error("atmolut-viewer: drawing the shadow map");
}

void ObjectsGl::make_gbuffer(int width, int height) {
  if (gbuffer_ && width == gbuffer_width_ && height == gbuffer_height_) return;
  glDeleteTextures(2, gbuffer_textures_);
  glDeleteRenderbuffers(1, &gbuffer_depth_);
  glDeleteFramebuffers(1, &gbuffer_);
  glGenFramebuffers(1, &gbuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, gbuffer_);
  glGenTextures(2, gbuffer_textures_);
  for (int k = 0; k < 2; ++k)
    attach_texture(gbuffer_textures_[k], GL_RGBA32F, width, height, GL_RGBA, GL_COLOR_ATTACHMENT0 + GLenum(k));
  glGenRenderbuffers(1, &gbuffer_depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, gbuffer_depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, gbuffer_depth_);
  check_framebuffer("object G-buffer");
  gbuffer_width_ = width;
  gbuffer_height_ = height;
}

void ObjectsGl::prepare(const ViewPreset& view, int width, int height) {
  if (!has_objects()) return;
  const SavedTarget saved;
  const glm::dvec3 sun = sun_direction(view);
  if (!shadow_valid_ || glm::length(sun - frame_.sun) > 1e-12) draw_shadow_map(sun);
  make_gbuffer(width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, gbuffer_);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  glViewport(0, 0, width, height);
  const float none[4] = {-1.0f, 0.0f, 0.0f, 0.0f}, black[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  glClearBufferfv(GL_COLOR, 0, none);
  glClearBufferfv(GL_COLOR, 1, black);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  // The view's perspective (views.h's: the same field and aspect; an infinite far plane) after
  // its rotation alone: the vertices come camera-relative.
  constexpr double kDeg = std::numbers::pi / 180.0;
  const glm::dmat4 rotation = glm::lookAt(glm::dvec3(0.0), view.forward, view.up);
  const glm::mat4 view_projection =
      to_float(glm::infinitePerspective(view.vertical_fov_deg * kDeg, double(width) / double(height), kNearPlane_m) * rotation);
  const unsigned p = gbuffer_program_->id();
  glUseProgram(p);
  glUniformMatrix4fv(glGetUniformLocation(p, "viewer_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
  glUniform1f(glGetUniformLocation(p, "viewer_depth_scale"), float(1.0 / kDepthRange_m));
  for (const Draw& d : draws_) {
    glm::dmat4 relative = d.object_to_world;
    relative[3] -= glm::dvec4(view.position, 0.0);  // the camera subtracted in double
    const glm::mat4 m = to_float(relative);
    const glm::dmat3 linear(d.object_to_world);
    const glm::mat3 normal_to_world(glm::transpose(glm::inverse(linear)));
    glUniformMatrix4fv(glGetUniformLocation(p, "viewer_object_to_camera"), 1, GL_FALSE, glm::value_ptr(m));
    glUniformMatrix3fv(glGetUniformLocation(p, "viewer_normal_to_world"), 1, GL_FALSE, glm::value_ptr(normal_to_world));
    glUniform3f(glGetUniformLocation(p, "viewer_albedo"), d.albedo.x, d.albedo.y, d.albedo.z);
    glBindVertexArray(d.vertex_array);
    glDrawElements(GL_TRIANGLES, d.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_DEPTH_TEST);
  glBindVertexArray(0);
  gl::check_gl_error("atmolut-viewer: drawing the object G-buffer");
}

void ObjectsGl::bind(unsigned program, int first_unit, const ViewPreset& view, bool shadows) const {
  const auto unit = [&](int k, unsigned texture, const char* name) {
    glActiveTexture(GL_TEXTURE0 + GLenum(first_unit + k));
    glBindTexture(GL_TEXTURE_2D, texture ? texture : empty_texture_);
    glUniform1i(glGetUniformLocation(program, name), first_unit + k);
  };
  glUseProgram(program);
  unit(0, has_objects() ? gbuffer_textures_[0] : 0, "viewer_object_geometry");
  unit(1, has_objects() ? gbuffer_textures_[1] : 0, "viewer_object_surface");
  unit(2, shadow_texture_, "viewer_shadow_map");
  unit(3, albedo_texture_, "viewer_ground_albedo_map");
  glActiveTexture(GL_TEXTURE0);
  // The camera's shadow coordinates in double, rounded after; the axes map a camera-relative
  // offset to coordinate changes (u and v per metre over the map's width, z against the sun).
  const glm::dvec3 origin = frame_.coords(view.position);
  const double scale = 1.0 / (2.0 * frame_.radius);
  glm::mat3 axes(0.0f);
  for (int c = 0; c < 3; ++c) {
    axes[c][0] = float(frame_.s1[c] * scale);
    axes[c][1] = float(frame_.s2[c] * scale);
    axes[c][2] = float(-frame_.sun[c]);
  }
  glUniform1i(glGetUniformLocation(program, "viewer_shadows_on"), shadows && has_objects() ? 1 : 0);
  glUniform3f(glGetUniformLocation(program, "viewer_shadow_origin"), float(origin.x), float(origin.y), float(origin.z));
  glUniformMatrix3fv(glGetUniformLocation(program, "viewer_shadow_axes"), 1, GL_FALSE, glm::value_ptr(axes));
  glUniform1f(glGetUniformLocation(program, "viewer_shadow_depth_scale"), float(scale));
  glUniform1f(glGetUniformLocation(program, "viewer_shadow_bias_m"), float(kShadowBiasTexels * frame_.texel_m()));
  glUniform1f(glGetUniformLocation(program, "viewer_shadow_normal_offset_m"), float(kNormalOffsetTexels * frame_.texel_m()));
  gl::check_gl_error("atmolut-viewer: binding the objects");
}

std::vector<float> ObjectsGl::read_geometry() const {
  std::vector<float> texels(size_t(gbuffer_width_) * size_t(gbuffer_height_) * 4);
  if (!has_objects()) return texels;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gbuffer_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, gbuffer_width_, gbuffer_height_, GL_RGBA, GL_FLOAT, texels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl::check_gl_error("atmolut-viewer: reading the G-buffer");
  return texels;
}

}  // namespace atmolut::viewer
