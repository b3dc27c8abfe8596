#pragma once
// The GL tests' one context, made on first use and current on the main thread until exit.
#include <atmolut/gl.h>

inline atmolut::gl::GlContext& test_context() {
  static atmolut::gl::GlContext context;
  return context;
}
