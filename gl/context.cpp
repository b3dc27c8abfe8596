// GlContext: a headless OpenGL 4.1 core context through EGL, without a surface.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include "atmolut/error.h"
#include "atmolut/gl.h"

namespace atmolut::gl {

namespace {

// Whether the space-separated extension list holds `name` as a whole word.
bool has_extension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error_text() {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "EGL error 0x%04x", static_cast<unsigned>(eglGetError()));
  return buffer;
}

// The displays to try, each with its platform's name, or why it is not on offer.
struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
  std::string why_not;  // non-empty: no display of this platform
};

std::vector<Candidate> candidate_displays() {
  // Client extensions: queried without a display (EGL_EXT_client_extensions); null without them.
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const bool platform_base = has_extension(client, "EGL_EXT_platform_base");
  std::vector<Candidate> out;

  Candidate surfaceless{EGL_NO_DISPLAY, "surfaceless", ""};
  if (!platform_base || !has_extension(client, "EGL_MESA_platform_surfaceless"))
    surfaceless.why_not = "no EGL_MESA_platform_surfaceless";
  else if ((surfaceless.display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY,
                                                           nullptr)) == EGL_NO_DISPLAY)
    surfaceless.why_not = "eglGetPlatformDisplayEXT failed: " + egl_error_text();
  out.push_back(surfaceless);

  Candidate device{EGL_NO_DISPLAY, "device", ""};
  if (!platform_base || !has_extension(client, "EGL_EXT_platform_device") ||
      !has_extension(client, "EGL_EXT_device_enumeration")) {
    device.why_not = "no EGL_EXT_platform_device";
  } else {
    EGLDeviceEXT first = nullptr;
    EGLint count = 0;
    if (!eglQueryDevicesEXT(1, &first, &count) || count < 1)
      device.why_not = "eglQueryDevicesEXT found no device";
    else if ((device.display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, first, nullptr)) == EGL_NO_DISPLAY)
      device.why_not = "eglGetPlatformDisplayEXT failed: " + egl_error_text();
  }
  out.push_back(device);

  Candidate fallback{eglGetDisplay(EGL_DEFAULT_DISPLAY), "default", ""};
  if (fallback.display == EGL_NO_DISPLAY) fallback.why_not = "eglGetDisplay failed: " + egl_error_text();
  out.push_back(fallback);
  return out;
}

// Makes a 4.1 core context current on `display` without a surface; "" on success, else why not
// (and the display is terminated again).
std::string make_current(EGLDisplay display, EGLContext& context) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) return "eglInitialize failed: " + egl_error_text();
  auto fail = [&](const std::string& why) {
    eglTerminate(display);
    return why;
  };
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(extensions, "EGL_KHR_surfaceless_context")) return fail("no EGL_KHR_surfaceless_context");
  if ((major < 1 || (major == 1 && minor < 5)) && !has_extension(extensions, "EGL_KHR_create_context"))
    return fail("EGL " + std::to_string(major) + "." + std::to_string(minor) + " without EGL_KHR_create_context");
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API) failed: " + egl_error_text());

  // No surface is ever made, so any config that renders OpenGL will do; none where allowed.
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!has_extension(extensions, "EGL_KHR_no_config_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_DONT_CARE, EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(display, wanted, &config, 1, &count) || count < 1)
      return fail("no EGL config renders OpenGL");
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 1,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) return fail("eglCreateContext (OpenGL 4.1 core) failed: " + egl_error_text());
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const std::string why = "eglMakeCurrent without a surface failed: " + egl_error_text();
    eglDestroyContext(display, context);
    context = EGL_NO_CONTEXT;
    return fail(why);
  }
  return "";
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace

GlContext::GlContext() {
  std::string failures;
  for (const Candidate& c : candidate_displays()) {
    std::string why = c.why_not;
    EGLContext context = EGL_NO_CONTEXT;
    if (why.empty()) why = make_current(c.display, context);
    if (why.empty()) {
      display_ = c.display;
      context_ = context;
      platform_ = c.platform;
      break;
    }
    failures += (failures.empty() ? "" : "; ") + c.platform + ": " + why;
  }
  if (context_ == nullptr) throw Error("no headless OpenGL 4.1 core context through EGL (" + failures + ")");

  renderer_ = gl_string(GL_RENDERER);
  version_ = gl_string(GL_VERSION);
  glGetIntegerv(GL_MAJOR_VERSION, &major_);
  glGetIntegerv(GL_MINOR_VERSION, &minor_);
  if (major_ < 4 || (major_ == 4 && minor_ < 1)) {
    release();
    throw Error("the EGL context (" + platform_ + ") is OpenGL " + version_ + ", not 4.1 or later");
  }
}

GlContext::~GlContext() { release(); }

void GlContext::release() {
  if (context_ == nullptr) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  // EGL counts eglInitialize calls per display only once: terminating here would also end any
  // other GlContext on the same display, so the display stays initialised for the process.
  eglReleaseThread();
  context_ = nullptr;
}

}  // namespace atmolut::gl
