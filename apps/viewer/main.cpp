// atmolut-viewer: the baked atmosphere over the ground sphere, sampled per pixel by the shared
// GLSL. --screenshot renders one view on an EGL surfaceless context and exits; without it the
// window opens (window.h, where GLFW and Dear ImGui were found at build time).
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include <atmolut/atmolut.h>
#include <atmolut/exr.h>
#include <atmolut/gl.h>

#include "benchmark.h"
#include "image_io.h"
#include "objects.h"
#include "scene_gl.h"
#ifdef ATMOLUT_VIEWER_WINDOW
#include "window.h"
#endif

using namespace atmolut;

namespace {

struct Options {
  std::string preset_name, config_path, luts_dir, view = "ground-noon", size = "1280x720", screenshot, sky_view;
  std::string exposure = "10", method = "lut", scattering = "multiple";
  std::string model = "default", texture = "default";  // a file, "default" (the generated asset) or "none"
  bool benchmark = false;
  int frames = 0;
  int quit_after_frames = 0;
  bool rebake_test = false;
};

// A generated asset (atmolut-make-assets): in the build tree's asset folder where the viewer
// runs from its build, else in share/atmolut/viewer beside the installed binary's bin/.
std::string generated_asset(const char* name, const char* argv0) {
#ifdef ATMOLUT_VIEWER_ASSET_DIR
  const std::filesystem::path built = std::filesystem::path(ATMOLUT_VIEWER_ASSET_DIR) / name;
  if (std::filesystem::exists(built)) return built.string();
#endif
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::canonical(std::filesystem::path(argv0), ec);
  const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "atmolut" / "viewer" / name;
  if (!ec && std::filesystem::exists(installed)) return installed.string();
  throw Error(std::string("the generated asset ") + name + " is not found (build the atmolut_viewer_assets target, "
              "or give the option a file or none)");
}

std::string asset_path(const std::string& option, const char* name, const char* argv0) {
  if (option == "none") return "";
  return option == "default" ? generated_asset(name, argv0) : option;
}

void parse_size(const std::string& text, int& width, int& height, const char* option = "--size") {
  char x = 0;
  int used = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%n", &width, &x, &height, &used) != 3 || (x != 'x' && x != 'X') ||
      size_t(used) != text.size() || width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error(std::string(option) + ": expected WxH (1 to 16384 each), got \"" + text + "\"");
}

// --exposure: a number > 0, or "auto" (none: display.h's automatic exposure).
std::optional<double> parse_exposure(const std::string& text) {
  if (text == "auto") return std::nullopt;
  size_t used = 0;
  double e = 0.0;
  try {
    e = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(e > 0.0) || !std::isfinite(e))
    throw Error("--exposure: expected a finite number > 0 or \"auto\", got \"" + text + "\"");
  return e;
}

// The atmosphere's parameters from a configuration, a preset, or the view's own (seed-scene's).
AtmosphereParams atmosphere_params(const Options& o) {
  if (!o.config_path.empty()) return load_params_file(o.config_path);
  std::string name = o.preset_name;
  if (name.empty()) name = view_preset(o.view, preset("earth")).atmosphere;
  return preset(name.empty() ? "earth" : name);
}

// The atmosphere: a baked folder, or the parameters baked.
LutSet load_atmosphere(const Options& o) {
  if (!o.luts_dir.empty()) return load_lut_set(o.luts_dir);
  return bake(atmosphere_params(o));
}

#ifdef ATMOLUT_VIEWER_WINDOW
// The window: a baked folder is loaded here, parameters are baked by the window on its worker.
int open_window(const Options& o, int width, int height, std::optional<double> exposure, viewer::SceneMethod method,
                const char* argv0) {
  std::unique_ptr<LutSet> luts;
  if (!o.luts_dir.empty()) luts = std::make_unique<LutSet>(load_lut_set(o.luts_dir));
  const AtmosphereParams params = luts ? luts->params() : atmosphere_params(o);
  const viewer::SceneContent content = viewer::load_scene_content(
      params, asset_path(o.model, "mountain.gltf", argv0), asset_path(o.texture, "albedo.png", argv0));
  viewer::WindowOptions w;
  w.width = width;
  w.height = height;
  w.title = "atmolut-viewer: " + o.view;
  w.exposure = exposure;
  w.method = method;
  w.all_orders = o.scattering == "multiple";
  if (!o.sky_view.empty()) parse_size(o.sky_view, w.sky_view_width, w.sky_view_height, "--sky-view");
  w.sky_view = !o.sky_view.empty();
  w.quit_after_frames = o.quit_after_frames;
  w.rebake_test = o.rebake_test;
  w.content = &content;
  return viewer::run_window(params, std::move(luts), view_preset(o.view, params), w);
}
#endif

int run(const Options& o, const char* argv0) {
  int width = 0, height = 0;
  parse_size(o.size, width, height);
  view_preset(o.view, preset("earth"));  // an unknown name fails before the bake
  const std::optional<double> exposure = parse_exposure(o.exposure);
  const viewer::SceneMethod method = viewer::scene_method(o.method);
  if (o.scattering != "single" && o.scattering != "multiple")
    throw Error("--scattering: expected single or multiple, got \"" + o.scattering + "\"");
  if (o.frames < 0 || o.frames > 100000) throw Error("--frames: expected 0 to 100000");
  if (o.benchmark) {
    set_file_threads(int(std::max(1u, std::thread::hardware_concurrency())));
    const LutSet luts = load_atmosphere(o);
    const gl::GlContext context;
    viewer::BenchmarkOptions b;
    b.width = width;
    b.height = height;
    if (o.frames > 0) b.frames = o.frames;
    if (!o.sky_view.empty()) parse_size(o.sky_view, b.sky_view_width, b.sky_view_height, "--sky-view");
    std::cout << "atmolut-viewer --benchmark on " << context.renderer() << "\n";
    viewer::run_benchmark(luts, view_preset(o.view, luts.params()), b, std::cout);
    return 0;
  }
  set_file_threads(int(std::max(1u, std::thread::hardware_concurrency())));
  if (o.screenshot.empty()) {
#ifdef ATMOLUT_VIEWER_WINDOW
    return open_window(o, width, height, exposure, method, argv0);
#else
    std::fprintf(stderr, "atmolut-viewer: the window mode is not built (GLFW or Dear ImGui was not found); "
                         "--screenshot FILE renders headless\n");
    return 2;
#endif
  }
  const LutSet luts = load_atmosphere(o);
  const ViewPreset view = view_preset(o.view, luts.params());
  const gl::GlContext context;
  int table_width = 0, table_height = 0;
  if (!o.sky_view.empty()) parse_size(o.sky_view, table_width, table_height, "--sky-view");
  const viewer::SceneContent content = viewer::load_scene_content(
      luts.params(), asset_path(o.model, "mountain.gltf", argv0), asset_path(o.texture, "albedo.png", argv0));
  viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, table_width, table_height, method,
                                 o.scattering == "multiple", &content);
  const viewer::LinearImage image = renderer.render(view, width, height);
  viewer::write_screenshot(o.screenshot, image, luts.params().solar_irradiance, exposure);
  std::cerr << "atmolut-viewer: wrote " << o.screenshot << " (" << width << "x" << height << ", view " << view.name
            << ", on " << context.renderer() << ")\n";
  if (o.frames > 0) {
    std::vector<double> gpu, wall;
    for (const auto& t : renderer.time_frames(view, width, height, o.frames)) {
      gpu.push_back(t.gpu_ms);
      wall.push_back(t.wall_ms);
    }
    std::sort(gpu.begin(), gpu.end());
    std::sort(wall.begin(), wall.end());
    std::printf("%s %dx%d, %s: %.1f ms per frame (median of %d; GPU time %.1f; min %.1f; glFinish after each)\n",
                view.name.c_str(), width, height, o.method.c_str(), wall[wall.size() / 2], o.frames,
                gpu[gpu.size() / 2], wall.front());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"atmolut-viewer: the baked atmosphere over its planet, sampled per pixel in GLSL"};
  Options o;
  auto* p = app.add_option("--preset", o.preset_name, "built-in atmosphere: earth (default), seed, mars");
  auto* c = app.add_option("--config", o.config_path, "atmosphere configuration JSON (docs/configuration.md)");
  auto* l = app.add_option("--luts", o.luts_dir, "baked folder (else baked in memory at start-up)");
  p->excludes(c);
  l->excludes(p)->excludes(c);
  app.add_option("--view", o.view, "view preset (docs/views.md): ground-noon (default), sunset, twilight, "
                                   "flight-10km, orbit-400km, space, seed-scene");
  app.add_option("--size", o.size, "image size WxH (default 1280x720)");
  app.add_option("--screenshot", o.screenshot, "render headless to FILE and exit: .png tone-mapped, .exr linear");
  app.add_option("--exposure", o.exposure,
                 "exposure before tone mapping: a number (default 10) or auto (key 0.5 over the log-average luminance)");
  app.add_option("--frames", o.frames, "then time this many frames and print ms per frame (median)");
  app.add_option("--method", o.method, "the light along each view: lut (default), seed, raymarch");
  app.add_option("--scattering", o.scattering,
                 "lut's light along each view: multiple (every baked order, default) or single");
  app.add_flag("--benchmark", o.benchmark,
               "render the view by every method (--frames each, default 5) headless and print ms per frame and "
               "the ratios");
  app.add_option("--quit-after-frames", o.quit_after_frames, "window: exit 0 after N frames of the scene (for tests)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--rebake-test", o.rebake_test,
               "window: two parameter changes in a row once the scene is up (the second cancels the first's "
               "bake); --quit-after-frames counts from the second set's arrival (for tests)");
  app.add_option("--sky-view", o.sky_view,
                 "WxH: a camera in the atmosphere takes each frame's light and transmittance from a sky-view "
                 "table of this size and the ground's irradiance from a table (e.g. 192x108: 4 reads a pixel, "
                 "under 1 % p99); default: every pixel its own evaluation");
  app.add_option("--model", o.model,
                 "glTF object (.gltf or .glb) standing on the ground ahead-left of the horizon cameras: a file, "
                 "default (the generated mountain) or none");
  app.add_option("--texture", o.texture,
                 "the ground's albedo map by longitude and latitude (equirectangular, +y the pole): a file, "
                 "default (the generated continents) or none (the atmosphere's ground_albedo)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    return run(o, argv[0]);
  } catch (const Error& e) {
    std::fprintf(stderr, "atmolut-viewer: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atmolut-viewer: internal error: %s\n", e.what());
    return 3;
  }
}
