#pragma once
// atmolut::gl: evaluates the shared GLSL (shaders/atmolut/) with OpenGL 4.1 core, headless
// (EGL, no window): Mesa's llvmpipe where there is no GPU. It uploads a ShaderData, compiles
// programs and runs view rays through atmo_view(). GL types stay in the .cpp files (<epoxy/gl.h>);
// here a GL object name is an `unsigned`.
//
// Every class needs its GlContext current on the calling thread, from construction to
// destruction; everything stays within OpenGL 4.1 core (no texture storage, DSA or compute).
#include <cstddef>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "atmolut/shader_data.h"

namespace atmolut::gl {

// A headless OpenGL 4.1 core context, current on the constructing thread until destroyed.
// Tries, in order: EGL_MESA_platform_surfaceless, the first EGL_EXT_platform_device device, the
// default display; each must offer EGL_KHR_surfaceless_context (no surface is made).
// Throws Error saying what each attempt lacked when none gives a context.
class GlContext {
 public:
  GlContext();
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const std::string& renderer() const { return renderer_; }  // GL_RENDERER
  const std::string& version() const { return version_; }    // GL_VERSION
  const std::string& platform() const { return platform_; }  // "surfaceless", "device" or "default"
  // GL_MAJOR_VERSION and GL_MINOR_VERSION of the context made.
  int major_version() const { return major_; }
  int minor_version() const { return minor_; }

 private:
  void release();
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string renderer_, version_, platform_;
  int major_ = 0, minor_ = 0;
};

// Throws Error("GL error GL_INVALID_... after <call>") when glGetError reports one; clears all
// pending errors either way.
void check_gl_error(const char* call);

// A linked program from vertex and fragment source. Throws Error with `label`, the stage and
// the driver's info log when a stage does not compile or the program does not link.
class GlProgram {
 public:
  GlProgram(const std::string& vertex_source, const std::string& fragment_source,
            const std::string& label = "program");
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;
  unsigned id() const { return id_; }

 private:
  unsigned id_ = 0;
};

// A vertex shader (#version 410 core) that covers the viewport with one triangle from
// gl_VertexID alone: draw it with glDrawArrays(GL_TRIANGLES, 0, 3) and any VAO bound.
const char* fullscreen_triangle_vertex_source();

// A ShaderData on the GPU: one texture per ShaderTexture (a placeholder 1 x 1 of zeros where
// present is false), linear filtering, clamp to edge, one level; and its uniforms, set by bind().
class GlAtmosphere {
 public:
  // float32: GL_RGBA32F / GL_R32F; float16: GL_RGBA16F / GL_R16F (GL converts the floats).
  // Throws Error naming the texture when its shape or texel count is inconsistent or it exceeds
  // GL_MAX_TEXTURE_SIZE, GL_MAX_3D_TEXTURE_SIZE or GL_MAX_ARRAY_TEXTURE_LAYERS.
  explicit GlAtmosphere(const ShaderData& data, ShaderTextureFormat format = ShaderTextureFormat::float32);
  ~GlAtmosphere();
  GlAtmosphere(const GlAtmosphere&) = delete;
  GlAtmosphere& operator=(const GlAtmosphere&) = delete;

  // Makes `program` current, binds texture k to unit first_unit + k, sets the sampler uniform
  // of the texture's name to that unit and every ShaderUniform by its name. Names the program
  // does not use (optimised away) are skipped. Throws Error when the units run out.
  void bind(unsigned program, int first_unit = 0) const;

  // Bytes of the present textures as uploaded (4 or 2 bytes per channel).
  std::size_t texture_bytes() const { return bytes_; }
  std::size_t texture_count() const { return textures_.size(); }
  unsigned texture_id(std::size_t k) const { return textures_[k].id; }
  const std::string& texture_name(std::size_t k) const { return textures_[k].name; }
  ShaderTextureFormat format() const { return format_; }

 private:
  struct Texture {
    std::string name;
    unsigned id = 0;
    unsigned target = 0;  // GL_TEXTURE_2D, GL_TEXTURE_3D or GL_TEXTURE_2D_ARRAY
  };
  std::vector<Texture> textures_;
  std::vector<ShaderUniform> uniforms_;
  ShaderTextureFormat format_;
  std::size_t bytes_ = 0;
};

// One view ray as the host hands it over: 8 floats, the last unused (padding to two texels).
// sin_mu and sun_across are what a camera in space needs beside the cosines, which float cannot
// give near -1 (atmo_segment in shaders/atmolut/atmolut_atmosphere.glsl): compute them in double.
struct GlRay {
  float altitude_m = 0.0f;       // of the camera, which may be in space
  float mu = 1.0f;               // view zenith cosine at the camera
  float mu_s = 1.0f;             // sun zenith cosine at the camera
  float nu = 1.0f;               // view . sun
  float max_distance_m = -1.0f;  // from the camera; < 0: to the top or the ground
  float sin_mu = 0.0f;           // sqrt(1 - mu^2)
  float sun_across = 0.0f;       // (mu_s - mu nu) / sin_mu (0 where sin_mu is 0)
  float unused = 0.0f;
};
static_assert(sizeof(GlRay) == 8 * sizeof(float));

struct GlRayResults {
  std::vector<glm::dvec3> radiance;       // in the set's units, solar irradiance applied
  std::vector<glm::dvec3> transmittance;
};

// Evaluates rays with the GLSL's atmo_view_from_space (atmo_view with sin_mu and sun_across);
// one fragment per ray: the rays go up as two RGBA32F textures (units 0 and 1), the results come
// back from two RGBA32F colour attachments (rows of at most 4096 rays). The atmosphere's
// textures take units 2 and up. `library_source` is the GLSL put after "#version 410 core":
// shader_library_source() for the shared shaders. The atmosphere must outlive the evaluator.
class GlRayEvaluator {
 public:
  GlRayEvaluator(const GlAtmosphere& atmosphere, const std::string& library_source);
  ~GlRayEvaluator();
  GlRayEvaluator(const GlRayEvaluator&) = delete;
  GlRayEvaluator& operator=(const GlRayEvaluator&) = delete;

  // Throws Error when the rays need a target larger than GL allows, or on a GL error.
  GlRayResults evaluate(const std::vector<GlRay>& rays, bool include_multiple);

  static constexpr int max_width = 4096;  // rays per row of the target

 private:
  const GlAtmosphere* atmosphere_;
  GlProgram program_;
  unsigned vertex_array_ = 0;
};

}  // namespace atmolut::gl
