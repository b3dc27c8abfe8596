// GL error checks and programs from vertex + fragment source.
#include <algorithm>
#include <string>

#include <epoxy/gl.h>

#include "atmolut/error.h"
#include "atmolut/gl.h"

namespace atmolut::gl {

namespace {

const char* error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "an unknown GL error";
  }
}

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  else glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
  GLsizei written = 0;
  if (is_program) glGetProgramInfoLog(object, length, &written, log.data());
  else glGetShaderInfoLog(object, length, &written, log.data());
  log.resize(static_cast<size_t>(std::max(written, 0)));
  return log.empty() ? "(no info log)" : log;
}

GLuint compile(GLenum stage, const std::string& source, const std::string& label) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  const GLint length = static_cast<GLint>(source.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = info_log(shader, false);
    glDeleteShader(shader);
    throw Error(label + ": the " + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                " shader does not compile (line numbers count from its #version line):\n" + log);
  }
  return shader;
}

}  // namespace

void check_gl_error(const char* call) {
  const GLenum first = glGetError();
  if (first == GL_NO_ERROR) return;
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }  // drain the others: they belong to this failure
  throw Error(std::string("GL error ") + error_name(first) + " after " + call);
}

GlProgram::GlProgram(const std::string& vertex_source, const std::string& fragment_source,
                     const std::string& label) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex_source, label);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment_source, label);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDetachShader(id_, vs);
  glDetachShader(id_, fs);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = info_log(id_, true);
    glDeleteProgram(id_);
    throw Error(label + ": the program does not link:\n" + log);
  }
  check_gl_error(("linking " + label).c_str());
}

GlProgram::~GlProgram() {
  if (id_ != 0) glDeleteProgram(id_);
}

const char* fullscreen_triangle_vertex_source() {
  // Vertices (-1,-1), (3,-1), (-1,3): one triangle whose inside covers the clip square.
  return "#version 410 core\n"
         "void main() {\n"
         "  vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);\n"
         "  gl_Position = vec4(p, 0.0, 1.0);\n"
         "}\n";
}

}  // namespace atmolut::gl
