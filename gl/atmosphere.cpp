// GlAtmosphere: a ShaderData's textures and uniforms on the GPU (OpenGL 4.1 core: glTexImage*,
// no texture storage).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "atmolut/error.h"
#include "atmolut/gl.h"

namespace atmolut::gl {

namespace {

GLenum target_of(ShaderTextureKind kind) {
  switch (kind) {
    case ShaderTextureKind::texture_2d: return GL_TEXTURE_2D;
    case ShaderTextureKind::texture_3d: return GL_TEXTURE_3D;
    case ShaderTextureKind::texture_2d_array: return GL_TEXTURE_2D_ARRAY;
  }
  return GL_TEXTURE_2D;
}

GLint get_int(GLenum name) {
  GLint v = 0;
  glGetIntegerv(name, &v);
  return v;
}

// Throws unless the texture's shape, channels and texel count agree and GL takes its size.
void check_texture(const ShaderTexture& t) {
  const std::string what = "texture " + t.name + ": ";
  if (t.channels != 1 && t.channels != 4)
    throw Error(what + "channels must be 1 or 4, got " + std::to_string(t.channels));
  if (t.width < 1 || t.height < 1 || t.depth < 1) throw Error(what + "every axis needs at least 1 texel");
  if (t.kind == ShaderTextureKind::texture_2d && t.depth != 1)
    throw Error(what + "a 2D texture has depth 1, got " + std::to_string(t.depth));
  if (!t.present) return;
  const size_t expected = size_t(t.width) * size_t(t.height) * size_t(t.depth) * size_t(t.channels);
  if (t.texels.size() != expected)
    throw Error(what + "expected " + std::to_string(expected) + " floats, got " + std::to_string(t.texels.size()));
  const std::string size = std::to_string(t.width) + " x " + std::to_string(t.height) +
                           (t.kind == ShaderTextureKind::texture_2d ? "" : " x " + std::to_string(t.depth));
  const GLint max_2d = get_int(GL_MAX_TEXTURE_SIZE);
  if (t.kind == ShaderTextureKind::texture_3d) {
    const GLint max_3d = get_int(GL_MAX_3D_TEXTURE_SIZE);
    if (t.width > max_3d || t.height > max_3d || t.depth > max_3d)
      throw Error(what + size + " exceeds GL_MAX_3D_TEXTURE_SIZE " + std::to_string(max_3d));
    return;
  }
  if (t.width > max_2d || t.height > max_2d)
    throw Error(what + size + " exceeds GL_MAX_TEXTURE_SIZE " + std::to_string(max_2d));
  const GLint max_layers = get_int(GL_MAX_ARRAY_TEXTURE_LAYERS);
  if (t.kind == ShaderTextureKind::texture_2d_array && t.depth > max_layers)
    throw Error(what + size + " exceeds GL_MAX_ARRAY_TEXTURE_LAYERS " + std::to_string(max_layers));
}

// Creates, fills and configures one texture; returns its name.
GLuint upload(const ShaderTexture& t, ShaderTextureFormat format) {
  const GLenum target = target_of(t.kind);
  const bool half = format == ShaderTextureFormat::float16 && !t.always_float32;
  const GLint internal = t.channels == 4 ? (half ? GL_RGBA16F : GL_RGBA32F) : (half ? GL_R16F : GL_R32F);
  const GLenum layout = t.channels == 4 ? GL_RGBA : GL_RED;
  // A texture the shader never reads is one texel of zeros, of the same kind and channels.
  const std::vector<float> zeros(t.present ? 0 : size_t(t.channels), 0.0f);
  const float* texels = t.present ? t.texels.data() : zeros.data();
  const GLsizei w = t.present ? t.width : 1, h = t.present ? t.height : 1, d = t.present ? t.depth : 1;

  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(target, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);  // rows of floats are always 4-byte aligned
  if (target == GL_TEXTURE_2D) glTexImage2D(target, 0, internal, w, h, 0, layout, GL_FLOAT, texels);
  else glTexImage3D(target, 0, internal, w, h, d, 0, layout, GL_FLOAT, texels);
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
  glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, 0);
  glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(target, 0);
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) {
    glDeleteTextures(1, &id);
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", error);
    throw Error("texture " + t.name + ": uploading it gave GL error " + code +
                (error == GL_OUT_OF_MEMORY ? " (out of memory)" : ""));
  }
  return id;
}

void set_uniform(GLint location, const ShaderUniform& u) {
  const size_t n = u.is_int ? u.i.size() : u.f.size();
  if (n < 1 || n > 4) throw Error("uniform " + u.name + ": expected 1 to 4 values, got " + std::to_string(n));
  if (u.is_int) {
    const int* v = u.i.data();
    if (n == 1) glUniform1i(location, v[0]);
    else if (n == 2) glUniform2i(location, v[0], v[1]);
    else if (n == 3) glUniform3i(location, v[0], v[1], v[2]);
    else glUniform4i(location, v[0], v[1], v[2], v[3]);
  } else {
    const float* v = u.f.data();
    if (n == 1) glUniform1f(location, v[0]);
    else if (n == 2) glUniform2f(location, v[0], v[1]);
    else if (n == 3) glUniform3f(location, v[0], v[1], v[2]);
    else glUniform4f(location, v[0], v[1], v[2], v[3]);
  }
}

}  // namespace

GlAtmosphere::GlAtmosphere(const ShaderData& data, ShaderTextureFormat format)
    : uniforms_(data.uniforms), format_(format) {
  for (const ShaderTexture& t : data.textures) check_texture(t);
  try {
    for (const ShaderTexture& t : data.textures) {
      textures_.push_back({t.name, upload(t, format), target_of(t.kind)});
      if (t.present) bytes_ += t.texels.size() * (format == ShaderTextureFormat::float16 && !t.always_float32 ? 2 : 4);
    }
  } catch (...) {
    for (const Texture& t : textures_) glDeleteTextures(1, &t.id);
    throw;
  }
}

GlAtmosphere::~GlAtmosphere() {
  for (const Texture& t : textures_) glDeleteTextures(1, &t.id);
}

void GlAtmosphere::bind(unsigned program, int first_unit) const {
  const GLint units = std::min(get_int(GL_MAX_COMBINED_TEXTURE_IMAGE_UNITS), get_int(GL_MAX_TEXTURE_IMAGE_UNITS));
  if (first_unit < 0 || first_unit + static_cast<GLint>(textures_.size()) > units)
    throw Error("GlAtmosphere::bind: " + std::to_string(textures_.size()) + " textures from unit " +
                std::to_string(first_unit) + " exceed the " + std::to_string(units) + " texture units");
  glUseProgram(program);
  for (size_t k = 0; k < textures_.size(); ++k) {
    const GLint unit = first_unit + static_cast<GLint>(k);
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(unit));
    glBindTexture(textures_[k].target, textures_[k].id);
    const GLint location = glGetUniformLocation(program, textures_[k].name.c_str());
    if (location >= 0) glUniform1i(location, unit);
  }
  glActiveTexture(GL_TEXTURE0);
  for (const ShaderUniform& u : uniforms_) {
    const GLint location = glGetUniformLocation(program, u.name.c_str());
    if (location >= 0) set_uniform(location, u);  // -1: not used by this program
  }
  check_gl_error("GlAtmosphere::bind");
}

}  // namespace atmolut::gl
