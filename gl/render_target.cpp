// FloatTarget and the data textures the evaluator reads with texelFetch.
#include "render_target.h"

#include <string>

#include <epoxy/gl.h>

#include "atmolut/error.h"
#include "atmolut/gl.h"

namespace atmolut::gl::detail {

namespace {

void check_size(int width, int height, const char* what) {
  GLint max_size = 0, max_viewport[2] = {0, 0};
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, max_viewport);
  if (width < 1 || height < 1 || width > max_size || height > max_size || width > max_viewport[0] ||
      height > max_viewport[1])
    throw Error(std::string(what) + ": " + std::to_string(width) + " x " + std::to_string(height) +
                " texels is beyond GL_MAX_TEXTURE_SIZE " + std::to_string(max_size) + " or GL_MAX_VIEWPORT_DIMS");
}

}  // namespace

unsigned upload_rgba32f(int width, int height, const std::vector<float>& texels) {
  check_size(width, height, "data texture");
  if (texels.size() != size_t(width) * size_t(height) * 4) throw Error("data texture: wrong texel count");
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, texels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  try {
    check_gl_error("uploading a data texture");
  } catch (...) {
    glDeleteTextures(1, &id);
    throw;
  }
  return id;
}

FloatTarget::FloatTarget(int width, int height, int attachments) : width_(width), height_(height) {
  check_size(width, height, "render target");
  if (attachments < 1 || attachments > 8) throw Error("render target: 1 to 8 attachments");
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  textures_.assign(static_cast<size_t>(attachments), 0);
  glGenTextures(attachments, textures_.data());
  for (int k = 0; k < attachments; ++k) {
    glBindTexture(GL_TEXTURE_2D, textures_[size_t(k)]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + GLenum(k), GL_TEXTURE_2D, textures_[size_t(k)], 0);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  const GLenum error = glGetError();
  if (status != GL_FRAMEBUFFER_COMPLETE || error != GL_NO_ERROR) {
    glDeleteTextures(attachments, textures_.data());
    glDeleteFramebuffers(1, &framebuffer_);
    throw Error("render target: " + std::to_string(attachments) + " RGBA32F attachments of " +
                std::to_string(width) + " x " + std::to_string(height) +
                (error == GL_OUT_OF_MEMORY ? " do not fit in GPU memory" : " are not a complete framebuffer"));
  }
}

FloatTarget::~FloatTarget() {
  glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  glDeleteFramebuffers(1, &framebuffer_);
}

void FloatTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  std::vector<GLenum> buffers;
  for (size_t k = 0; k < textures_.size(); ++k) buffers.push_back(GL_COLOR_ATTACHMENT0 + GLenum(k));
  glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
  glViewport(0, 0, width_, height_);
}

std::vector<float> FloatTarget::read(int k) const {
  std::vector<float> texels(size_t(width_) * size_t(height_) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  glReadBuffer(GL_COLOR_ATTACHMENT0 + GLenum(k));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, texels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  check_gl_error("glReadPixels");
  return texels;
}

void FloatTarget::bind_textures(int first_unit) const {
  for (size_t k = 0; k < textures_.size(); ++k) {
    glActiveTexture(GL_TEXTURE0 + GLenum(first_unit) + GLenum(k));
    glBindTexture(GL_TEXTURE_2D, textures_[k]);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glActiveTexture(GL_TEXTURE0);
  check_gl_error("binding a render target's textures");
}

}  // namespace atmolut::gl::detail
