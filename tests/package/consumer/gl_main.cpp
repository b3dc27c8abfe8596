// Links atmolut::gl from the installed package (its epoxy and EGL found by atmolutConfig.cmake)
// and makes a context where one can be made: 0 with a context, 1 without.
#include <atmolut/error.h>
#include <atmolut/gl.h>

#include <cstdio>

int main() {
  try {
    const atmolut::gl::GlContext context;
    std::printf("atmolut::gl: %s\n", context.renderer().c_str());
    return 0;
  } catch (const atmolut::Error& e) {
    std::printf("atmolut::gl: %s\n", e.what());
    return 1;
  }
}
