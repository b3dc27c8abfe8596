// The window mode: GLFW and Dear ImGui around the headless path's SceneRenderer. Per frame: a
// finished bake swapped in, the panel, the camera's input, the scene into a float target (timed
// on the GPU), the display pass to the window, the panel drawn over it.
#include "window.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>
#include <vector>

#include <epoxy/gl.h>
// After epoxy: GLFW must not include a GL header of its own.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <atmolut/error.h>
#include <atmolut/gl.h>

#include "atmosphere_edits.h"
#include "bake_worker.h"
#include "camera.h"
#include "display.h"
#include "display_gl.h"
#include "render_target.h"
#include "scene_gl.h"
#include "window_panel.h"

namespace atmolut::viewer {

namespace {

using Clock = std::chrono::steady_clock;

// GLFW reports errors through a callback; the last one goes into the exception's message.
std::string& last_glfw_error() {
  static std::string text;
  return text;
}

void on_glfw_error(int code, const char* description) {
  last_glfw_error() = description ? description : "GLFW error " + std::to_string(code);
}

// What GLFW's callbacks leave for the frame loop: the window's user pointer. Installed before
// Dear ImGui's backend, which then calls them after its own; the panel keeps what it uses.
struct Events {
  double scroll_steps = 0.0;
  int tab_presses = 0;
};

bool panel_wants(bool ImGuiIO::*field) { return ImGui::GetCurrentContext() && ImGui::GetIO().*field; }

void on_scroll(GLFWwindow* window, double, double y_steps) {
  if (panel_wants(&ImGuiIO::WantCaptureMouse)) return;
  static_cast<Events*>(glfwGetWindowUserPointer(window))->scroll_steps += y_steps;
}

void on_key(GLFWwindow* window, int key, int, int action, int) {
  if (action != GLFW_PRESS || panel_wants(&ImGuiIO::WantCaptureKeyboard)) return;
  if (key == GLFW_KEY_TAB) ++static_cast<Events*>(glfwGetWindowUserPointer(window))->tab_presses;
  if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(window, GLFW_TRUE);
}

void install_callbacks(GLFWwindow* window, Events& events) {
  glfwSetWindowUserPointer(window, &events);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetKeyCallback(window, on_key);
}

// glfwInit and a window with a current OpenGL 4.1 core, forward-compatible context, vsync on.
class GlfwWindow {
 public:
  GlfwWindow(int width, int height, const std::string& title) {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) throw Error("cannot open a window: " + last_glfw_error());
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 1);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      throw Error("cannot open a window with an OpenGL 4.1 core context: " + last_glfw_error());
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
  }
  ~GlfwWindow() {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  GLFWwindow* get() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

// Dear ImGui's context and its GLFW and OpenGL 3 backends ("#version 410"), for one window.
class ImGuiSession {
 public:
  explicit ImGuiSession(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(window, true) || !ImGui_ImplOpenGL3_Init("#version 410")) {
      ImGui::DestroyContext();
      throw Error("Dear ImGui's GLFW or OpenGL 3 backend did not start");
    }
  }
  ~ImGuiSession() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
};

// The scene pass's GPU time from GL_TIME_ELAPSED queries, read a few frames late so that
// reading never waits for the GPU (unless all of them are still in flight).
class GpuTimer {
 public:
  GpuTimer() { glGenQueries(kQueries, queries_); }
  ~GpuTimer() { glDeleteQueries(kQueries, queries_); }
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  void begin() {
    if (pending_[next_]) read(next_, true);
    glBeginQuery(GL_TIME_ELAPSED, queries_[next_]);
  }
  void end() {
    glEndQuery(GL_TIME_ELAPSED);
    pending_[next_] = true;
    next_ = (next_ + 1) % kQueries;
    for (int k = 0; k < kQueries; ++k)
      if (pending_[k]) read(k, false);
  }
  double last_ms() const { return last_ms_; }  // < 0 before the first result

 private:
  static constexpr int kQueries = 4;
  void read(int k, bool wait) {
    GLint available = 0;
    if (!wait) glGetQueryObjectiv(queries_[k], GL_QUERY_RESULT_AVAILABLE, &available);
    if (!wait && !available) return;
    GLuint64 ns = 0;
    glGetQueryObjectui64v(queries_[k], GL_QUERY_RESULT, &ns);
    last_ms_ = double(ns) * 1e-6;
    pending_[k] = false;
  }
  GLuint queries_[kQueries] = {};
  bool pending_[kQueries] = {};
  int next_ = 0;
  double last_ms_ = -1.0;
};

// The re-bake test's steps (WindowOptions::rebake_test).
enum class RebakeTest { off, first_change, second_change, waiting, passed };

class ViewerWindow {
 public:
  ViewerWindow(GLFWwindow* window, Events& events, const AtmosphereParams& params, std::unique_ptr<LutSet> luts,
               const ViewPreset& start, const WindowOptions& options);
  int run();

 private:
  void frame();
  void read_camera_input(double dt_s, int window_height);
  void request_bake();
  void take_bake();
  bool build_renderer(const LutSet& luts, std::unique_ptr<SceneRenderer>& out);
  void draw_scene(int framebuffer_width, int framebuffer_height);
  void set_auto_exposure();
  bool step_rebake_test();

  GLFWwindow* window_;
  Events& events_;
  WindowOptions options_;
  PanelState panel_;
  Camera camera_;
  ViewPreset start_;
  BakeWorker worker_;
  // The set before the renderer that points into it: destroyed after it.
  std::unique_ptr<LutSet> luts_;
  std::unique_ptr<SceneRenderer> renderer_;
  bool renderer_sky_view_ = false;
  SceneMethod renderer_method_ = SceneMethod::lut;
  std::unique_ptr<gl::detail::FloatTarget> target_;
  DisplayPass display_;
  GpuTimer timer_;
  std::uint64_t shown_request_ = 0;  // the bake request whose set is drawn (0: the one given)
  bool auto_exposure_pending_ = false;  // set the exposure from the next scene frame
  // Mouse drags: the button held since a press outside the panel, and the last position.
  bool dragging_ = false;
  double drag_x_ = 0.0, drag_y_ = 0.0;
  Clock::time_point last_frame_ = Clock::now();
  int frames_left_ = 0;  // with quit_after_frames: scene frames still to draw
  RebakeTest rebake_test_ = RebakeTest::off;
  std::uint64_t test_first_ = 0, test_second_ = 0;
  int exit_code_ = 0;
};

ViewerWindow::ViewerWindow(GLFWwindow* window, Events& events, const AtmosphereParams& params,
                           std::unique_ptr<LutSet> luts, const ViewPreset& start, const WindowOptions& options)
    : window_(window),
      events_(events),
      options_(options),
      camera_(start, params.bottom_radius, params.top_radius),
      start_(start),
      luts_(std::move(luts)),
      frames_left_(options.quit_after_frames) {
  panel_.base = params;
  panel_.edits = edits_from(params);
  panel_.exposure = options.exposure.value_or(10.0);
  auto_exposure_pending_ = !options.exposure;
  panel_.sky_view = options.sky_view;
  panel_.method = options.method;
  panel_.sky_view_width = options.sky_view_width;
  panel_.sky_view_height = options.sky_view_height;
  panel_.bake_threads = worker_.threads();
  if (options.rebake_test) rebake_test_ = RebakeTest::first_change;
  if (luts_) {
    if (!build_renderer(*luts_, renderer_)) throw Error(panel_.bake_error);
  } else {
    request_bake();  // the first set, with the window already up
  }
}

int ViewerWindow::run() {
  while (!glfwWindowShouldClose(window_)) {
    frame();
    if (options_.quit_after_frames > 0 && frames_left_ <= 0) break;
  }
  return exit_code_;
}

void ViewerWindow::request_bake() {
  panel_.bake_error.clear();
  panel_.bake_request = worker_.request(apply_edits(panel_.base, panel_.edits));
}

bool ViewerWindow::build_renderer(const LutSet& luts, std::unique_ptr<SceneRenderer>& out) {
  try {
    const bool sky_view = panel_.sky_view;
    out = std::make_unique<SceneRenderer>(luts, ShaderTextureFormat::float32, sky_view ? panel_.sky_view_width : 0,
                                          sky_view ? panel_.sky_view_height : 0, panel_.method, options_.all_orders,
                                          options_.content);
    renderer_sky_view_ = sky_view;
    renderer_method_ = panel_.method;
    return true;
  } catch (const Error& e) {
    panel_.bake_error = e.what();
    return false;
  }
}

// A finished bake: a new renderer on this (the GL) thread, then the old one and its set go.
void ViewerWindow::take_bake() {
  std::optional<BakeWorker::Result> done = worker_.take();
  if (!done) return;
  if (!done->luts) {  // the scene keeps the last good set
    panel_.bake_error = done->error;
    if (rebake_test_ != RebakeTest::off) {
      std::fprintf(stderr, "atmolut-viewer: the re-bake test's bake failed: %s\n", done->error.c_str());
      exit_code_ = 1;
      frames_left_ = 0;
      glfwSetWindowShouldClose(window_, GLFW_TRUE);
    }
    return;
  }
  std::unique_ptr<SceneRenderer> renderer;
  if (!build_renderer(*done->luts, renderer)) {
    // Nothing to draw at all (e.g. --sky-view with another --method): as the headless path would.
    if (!renderer_) throw Error(panel_.bake_error);
    return;
  }
  renderer_ = std::move(renderer);
  luts_ = std::move(done->luts);
  shown_request_ = done->request;
  panel_.last_bake_seconds = done->seconds;
}

void ViewerWindow::read_camera_input(double dt_s, int window_height) {
  const ImGuiIO& io = ImGui::GetIO();
  CameraInput in;
  in.dt_s = dt_s;
  in.viewport_height_px = window_height;
  if (!io.WantCaptureKeyboard) {
    const auto key = [&](int k) { return glfwGetKey(window_, k) == GLFW_PRESS ? 1.0 : 0.0; };
    in.move_forward = key(GLFW_KEY_W) - key(GLFW_KEY_S);
    in.move_right = key(GLFW_KEY_D) - key(GLFW_KEY_A);
    in.move_up = key(GLFW_KEY_E) - key(GLFW_KEY_Q);
    if (key(GLFW_KEY_LEFT_SHIFT) + key(GLFW_KEY_RIGHT_SHIFT) > 0.0) in.speed_factor = 10.0;
    if (key(GLFW_KEY_LEFT_CONTROL) + key(GLFW_KEY_RIGHT_CONTROL) > 0.0) in.speed_factor = 0.1;
  }
  for (; events_.tab_presses > 0; --events_.tab_presses) camera_.toggle_mode();
  in.wheel_steps = events_.scroll_steps;
  events_.scroll_steps = 0.0;
  // Free flight looks with the right button; orbit turns the planet with either.
  const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool held = right || (left && camera_.mode() == CameraMode::orbit);
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(window_, &x, &y);
  if (held && dragging_) {
    in.drag_x_px = x - drag_x_;
    in.drag_y_px = y - drag_y_;
  }
  dragging_ = held && (dragging_ || !io.WantCaptureMouse);  // a drag starts outside the panel
  drag_x_ = x;
  drag_y_ = y;
  camera_.update(in);
}

void ViewerWindow::draw_scene(int framebuffer_width, int framebuffer_height) {
  const int width = std::max(1, int(std::lround(framebuffer_width * panel_.render_scale)));
  const int height = std::max(1, int(std::lround(framebuffer_height * panel_.render_scale)));
  if (!target_ || target_->width() != width || target_->height() != height)
    target_ = std::make_unique<gl::detail::FloatTarget>(width, height, 1);
  if (renderer_sky_view_ != panel_.sky_view || renderer_method_ != panel_.method) {
    std::unique_ptr<SceneRenderer> renderer;
    if (build_renderer(*luts_, renderer)) {
      renderer_ = std::move(renderer);
    } else {  // the checkbox and the method back to what is drawn
      panel_.sky_view = renderer_sky_view_;
      panel_.method = renderer_method_;
    }
  }
  timer_.begin();
  renderer_->render_into(*target_, camera_.view());
  timer_.end();
  if (auto_exposure_pending_) set_auto_exposure();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, framebuffer_width, framebuffer_height);
  display_.draw(target_->texture(0), luts_->params().solar_irradiance, panel_.exposure);
}

// display.h's automatic exposure of the frame just drawn (read back: once, on request).
void ViewerWindow::set_auto_exposure() {
  const std::vector<float> rgba = target_->read(0);
  const Rgb& solar = luts_->params().solar_irradiance;
  std::vector<float> over_sun(rgba.size() / 4 * 3);
  for (size_t k = 0; k < rgba.size() / 4; ++k)
    for (size_t c = 0; c < 3; ++c) over_sun[k * 3 + c] = float(double(rgba[k * 4 + c]) / solar[int(c)]);
  panel_.exposure = cli::auto_exposure(over_sun.data(), over_sun.size() / 3, 3);
  auto_exposure_pending_ = false;
}

// The re-bake test: the first change once the scene is up, the second once the first bakes,
// then the frames count from the second set's arrival. Returns whether this frame counts.
bool ViewerWindow::step_rebake_test() {
  switch (rebake_test_) {
    case RebakeTest::off:
    case RebakeTest::passed:
      return true;
    case RebakeTest::first_change:
      panel_.edits.mie_scattering_scale *= 2.0;
      request_bake();
      test_first_ = panel_.bake_request;
      rebake_test_ = RebakeTest::second_change;
      return false;
    case RebakeTest::second_change: {
      const BakeWorker::Progress p = worker_.progress();
      if (shown_request_ != test_first_ && (p.stage.empty() || p.request != test_first_)) return false;
      panel_.edits.ground_albedo = Rgb(0.3);
      request_bake();
      test_second_ = panel_.bake_request;
      rebake_test_ = RebakeTest::waiting;
      return false;
    }
    case RebakeTest::waiting:
      if (shown_request_ != test_second_) return false;
      std::fprintf(stderr,
                   "atmolut-viewer: re-bake test: request %llu swapped in after %.2f s (%d bake(s) cancelled)\n",
                   static_cast<unsigned long long>(test_second_), panel_.last_bake_seconds, worker_.cancelled_count());
      rebake_test_ = RebakeTest::passed;
      return true;
  }
  return true;
}

void ViewerWindow::frame() {
  glfwPollEvents();
  const Clock::time_point now = Clock::now();
  const double frame_s = std::chrono::duration<double>(now - last_frame_).count();
  last_frame_ = now;
  int fb_width = 0, fb_height = 0;
  glfwGetFramebufferSize(window_, &fb_width, &fb_height);
  if (fb_width < 1 || fb_height < 1) {  // minimised
    glfwWaitEventsTimeout(0.1);
    return;
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();

  take_bake();
  const BakeWorker::Progress progress = worker_.progress();
  panel_.baking = progress.busy;
  panel_.bake_stage = progress.stage;
  panel_.bake_fraction = progress.fraction;
  panel_.has_scene = renderer_ != nullptr;
  panel_.frame_ms = frame_s * 1e3;
  panel_.scene_gpu_ms = timer_.last_ms();
  const PanelActions actions = draw_panel(panel_, camera_);
  if (actions.rebake) request_bake();
  if (actions.reset_camera) camera_.reset(start_);
  if (actions.auto_exposure) auto_exposure_pending_ = true;
  int window_width = 0, window_height = 0;  // screen coordinates, the cursor's (HiDPI: not pixels)
  glfwGetWindowSize(window_, &window_width, &window_height);
  read_camera_input(std::min(frame_s, 0.5), window_height);  // a stalled frame moves 0.5 s at most

  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_width, fb_height);
  glClearColor(0.05f, 0.05f, 0.06f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const bool counts = renderer_ && step_rebake_test();
  if (renderer_) draw_scene(fb_width, fb_height);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  gl::check_gl_error("atmolut-viewer: a window frame");
  glfwSwapBuffers(window_);
  if (counts) --frames_left_;
}

}  // namespace

int run_window(const AtmosphereParams& params, std::unique_ptr<LutSet> luts, const ViewPreset& start,
               const WindowOptions& options) {
  GlfwWindow window(options.width, options.height, options.title);
  Events events;
  install_callbacks(window.get(), events);
  ImGuiSession imgui(window.get());
  int exit_code = 0;
  {
    // Its GL objects go while the context is still current.
    ViewerWindow viewer(window.get(), events, params, std::move(luts), start, options);
    exit_code = viewer.run();
  }
  if (options.quit_after_frames > 0)
    std::fprintf(stderr, "atmolut-viewer: window closed after %d scene frames (%s)\n", options.quit_after_frames,
                 reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  return exit_code;
}

}  // namespace atmolut::viewer
