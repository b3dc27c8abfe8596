// atmolut render: the CPU renderer of whole views (a view preset, a camera, or the sky's fisheye)
// by any method, on all cores; the image does not depend on the thread count.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include <atmolut/error.h>
#include <atmolut/exr.h>
#include <atmolut/names.h>

#include "commands.h"
#include "image_write.h"
#include "query.h"
#include "render_view.h"

namespace atmolut::cli {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double finite_in(const char* option, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    std::ostringstream m;
    m << option << ": expected a number from " << lo << " to " << hi << ", got " << value;
    throw Error(m.str());
  }
  return value;
}

}  // namespace

glm::dvec3 parse_vector(const char* option, const std::string& text) {
  const std::string message = std::string(option) + ": expected three finite numbers X,Y,Z, got \"" + text + "\"";
  glm::dvec3 v(0.0);
  std::istringstream in(text);
  std::string part;
  int n = 0;
  while (std::getline(in, part, ',')) {
    const auto x = parse_finite(part);
    if (n >= 3 || !x) throw Error(message);
    v[n++] = *x;
  }
  if (n != 3 || (!text.empty() && text.back() == ',')) throw Error(message);
  return v;
}

namespace {

// "WxH" or "N" (N x N), each side 1 to 8192.
std::pair<int, int> parse_size(const std::string& text) {
  const std::string message = "--size: expected WxH or N, each from 1 to 8192 pixels, got \"" + text + "\"";
  auto side = [&](const std::string& s) {
    const auto n = parse_integer(s, 1, 8192);
    if (!n) throw Error(message);
    return static_cast<int>(*n);
  };
  const size_t x = text.find_first_of("xX");
  if (x == std::string::npos) return {side(text), side(text)};
  return {side(text.substr(0, x)), side(text.substr(x + 1))};
}

// The camera of a custom view: forward along `direction`, the image's up towards the local zenith.
ViewPreset custom_camera(const glm::dvec3& position, const glm::dvec3& direction, double fov_deg,
                         const AtmosphereParams& p) {
  if (glm::length(position) < p.bottom_radius * (1.0 - 1e-12))
    throw Error("--position: the camera is below the ground (|position| < bottom_radius " +
                std::to_string(p.bottom_radius) + " m; the planet's centre is the origin)");
  if (!(glm::length(direction) > 0.0)) throw Error("--direction: must not be the zero vector");
  ViewPreset v;
  v.name = "camera";
  v.position = position;
  v.forward = glm::normalize(direction);
  const glm::dvec3 zenith = glm::normalize(position);
  glm::dvec3 up = zenith - glm::dot(zenith, v.forward) * v.forward;
  if (glm::length(up) < 1e-9) {  // looking straight up or down: any up orthogonal to forward
    up = glm::cross(v.forward, std::abs(v.forward.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
  }
  v.up = glm::normalize(up);
  v.vertical_fov_deg = fov_deg;
  return v;
}

// Rows handed out one at a time; progress on the log while the workers run.
void render_rows(int width, int height, unsigned threads, bool progress, bool tty, std::ostream& log,
                 const std::function<void(int)>& row) {
  std::atomic<int> next{0}, done{0};
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int y = next++; y < height; y = next++) {
        row(y);
        ++done;
      }
    });
  const auto start = std::chrono::steady_clock::now();
  int last_tenth = 0;
  while (done.load() < height) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int d = done.load();
    if (!progress || elapsed < 1.0) continue;
    const double fraction = double(d) / height;
    if (tty) {
      const int bar = int(40 * fraction);
      char line[128];
      std::snprintf(line, sizeof line, "\ratmolut render [%-40s] %3.0f %% %5.0f s", std::string(size_t(bar), '#').c_str(),
                    100.0 * fraction, elapsed);
      log << line << std::flush;
    } else if (int(10 * fraction) > last_tenth) {
      last_tenth = int(10 * fraction);
      log << "atmolut render: " << 10 * last_tenth << " % of " << width << "x" << height << " after "
          << int(elapsed) << " s\n";
    }
  }
  for (auto& t : pool) t.join();
  if (progress && tty) log << "\n";
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

void run_render(const AtmosphereParams& params_in, const std::optional<std::string>& luts_dir,
                const RenderOptions& o, std::ostream& log) {
  // ---- every option checked before any work
  const bool fisheye = o.view == "sky" && !o.position;
  if (o.position && !o.view.empty() && o.view != "sky")
    throw Error("--position: give either --view PRESET or --position/--direction, not both");
  if (o.position.has_value() != o.direction.has_value())
    throw Error("--position and --direction: give both (a custom camera) or neither");
  if (o.altitude_m && !fisheye) throw Error("--altitude-m: only for --view sky (the presets fix their camera)");
  const auto [width, height] = parse_size(o.size.empty() ? (fisheye ? "256" : "480x270") : o.size);
  if (o.threads < 0 || o.threads > 4096) throw Error("--threads: expected 0 (all cores) to 4096");
  const RenderMethod method = render_method(o.method);
  if (o.scattering != "single" && o.scattering != "multiple")
    throw Error("--scattering: expected single or multiple, got \"" + o.scattering + "\"");
  RenderSettings settings;
  settings.method = method;
  settings.all_orders = o.scattering == "multiple";
  settings.seed = o.seed;
  if (!o.samples.empty()) {
    if (method == RenderMethod::reference && settings.all_orders) {
      settings.monte_carlo_paths = parse_path_count(o.samples);
    } else if (method == RenderMethod::seed || method == RenderMethod::raymarch) {
      settings.samples = parse_sample_counts(o.samples);
    } else {
      throw Error("--samples: only for seed and raymarch (N_in[,N_od]) and for reference with --scattering multiple "
                  "(paths per pixel)");
    }
  }
  std::optional<double> exposure;
  if (o.exposure != "auto") {
    const auto e = parse_finite(o.exposure);
    if (!e || !(*e > 0.0 && *e <= 1e12))
      throw Error("--exposure: expected auto or a number above 0 and at most 1e12, got \"" + o.exposure + "\"");
    exposure = *e;
  }
  if (o.sun_zenith_deg) finite_in("--sun-zenith-deg", *o.sun_zenith_deg, 0.0, 180.0);
  if (o.sun_azimuth_deg) finite_in("--sun-azimuth-deg", *o.sun_azimuth_deg, -360.0, 360.0);
  if (o.position) finite_in("--fov-deg", o.fov_deg, 1e-3, 179.0);
  if (o.altitude_m) finite_in("--altitude-m", *o.altitude_m, 0.0, 1e12);
  if (settings.all_orders && (method == RenderMethod::seed || method == RenderMethod::raymarch))
    throw Error("--scattering multiple: seed and raymarch are single scattering only; use lut or reference");
  // The camera, checked before any bake (an unknown preset: the list); built again below from
  // the set's parameters, with which the presets scale (a loaded set's may differ).
  if (!fisheye && !luts_dir) (void)(o.position ? custom_camera(*o.position, *o.direction, o.fov_deg, params_in) : view_preset(o.view, params_in));
  check_writable_image_path(o.out_path);

  // ---- the tables the method reads, the camera
  std::unique_ptr<LutSet> luts;
  const bool needs_luts = method == RenderMethod::lut || method == RenderMethod::raymarch;
  if (luts_dir) {
    luts = std::make_unique<LutSet>(load_lut_set(*luts_dir));
  } else if (method == RenderMethod::raymarch) {
    luts = std::make_unique<LutSet>(params_in, bake_optical_depth_lut(params_in, {o.threads, {}}));
  } else if (method == RenderMethod::lut) {
    AtmosphereParams p = params_in;
    if (!settings.all_orders) p.scene.multiple_scattering = MultipleScattering::none;  // single needs no more
    luts = std::make_unique<LutSet>(bake(p, BakeOptions{o.threads, {}}));
  }
  if (method == RenderMethod::lut && settings.all_orders && luts->record().multiple_scattering == MultipleScattering::none)
    throw Error("--scattering multiple: the LUTs in " + luts_dir.value_or("memory") +
                " were baked with multiple_scattering \"none\"");
  const AtmosphereParams& p = luts ? luts->params() : params_in;
  ViewPreset view;
  glm::dvec3 fisheye_sun(0.0, 0.0, 1.0);
  if (fisheye) {
    const double z = o.sun_zenith_deg.value_or(80.0) * kDeg, a = o.sun_azimuth_deg.value_or(0.0) * kDeg;
    fisheye_sun = glm::dvec3(std::sin(z) * std::cos(a), std::sin(z) * std::sin(a), std::cos(z));
  } else {
    view = o.position ? custom_camera(*o.position, *o.direction, o.fov_deg, p) : view_preset(o.view, p);
    if (o.sun_zenith_deg) view.sun_zenith_deg = *o.sun_zenith_deg;
    if (o.sun_azimuth_deg) view.sun_azimuth_deg = *o.sun_azimuth_deg;
  }
  const PixelShader shader(p, needs_luts ? luts.get() : nullptr, settings);

  // ---- render
  std::vector<float> over_sun(size_t(width) * size_t(height) * 3, 0.0f);
  std::vector<double> relative_se;  // Monte Carlo: standard error over radiance, per lit pixel
  std::vector<std::vector<double>> row_se(static_cast<size_t>(height));
  std::atomic<long> clamped{0};
  auto row = [&](int y) {
    for (int x = 0; x < width; ++x) {
      ViewRay ray;
      if (fisheye) {
        if (!sky_fisheye_ray(p, o.altitude_m.value_or(0.0), fisheye_sun, width, height, x, y, ray)) continue;
      } else {
        ray = pixel_ray(view, width, height, x, y);
      }
      const std::uint64_t k = std::uint64_t(y) * std::uint64_t(width) + std::uint64_t(x);
      const PixelLight light = shader.shade(ray, k);
      if (light.clamped) ++clamped;
      for (int c = 0; c < 3; ++c) {
        over_sun[k * 3 + size_t(c)] = float(light.radiance[c] / p.solar_irradiance[c]);
        if (light.standard_error[c] > 0.0 && light.radiance[c] > 0.0)
          row_se[size_t(y)].push_back(light.standard_error[c] / light.radiance[c]);
      }
    }
  };
  const unsigned threads = o.threads > 0 ? unsigned(o.threads) : std::max(1u, std::thread::hardware_concurrency());
  const auto t0 = std::chrono::steady_clock::now();
  render_rows(width, height, threads, o.progress, o.progress_tty, log, row);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double used_exposure = write_over_sun_image(o.out_path, over_sun, width, height, exposure);

  // ---- what was done
  for (auto& r : row_se) relative_se.insert(relative_se.end(), r.begin(), r.end());
  std::ostringstream m;
  m << "wrote " << o.out_path << " (" << width << "x" << height << ", "
    << (fisheye ? std::string("sky fisheye") : "view " + view.name) << ", sun zenith "
    << (fisheye ? o.sun_zenith_deg.value_or(80.0) : view.sun_zenith_deg) << " deg, method " << name_of(method) << ", "
    << o.scattering << " scattering";
  if (method == RenderMethod::lut) m << " (multiple_scattering " << name_of(luts->record().multiple_scattering) << ")";
  if (method == RenderMethod::seed) m << " (" << settings.samples.in_scatter << " x " << settings.samples.optical_depth << " samples)";
  if (method == RenderMethod::raymarch) m << " (" << settings.samples.in_scatter << " samples)";
  if (!is_exr_path(o.out_path)) m << ", exposure " << used_exposure << (exposure ? "" : " (auto)");
  char t[128];
  std::snprintf(t, sizeof t, ") in %.2f s on %u threads, %.3g us per pixel-thread\n", seconds, threads,
                seconds * threads * 1e6 / (double(width) * height));
  m << t;
  if (!relative_se.empty()) {
    std::sort(relative_se.begin(), relative_se.end());
    std::snprintf(t, sizeof t, "Monte Carlo: %llu paths a pixel, standard error / radiance median %.3g, p99 %.3g\n",
                  static_cast<unsigned long long>(settings.monte_carlo_paths), median_of(relative_se),
                  relative_se[std::min(relative_se.size() - 1, size_t(0.99 * double(relative_se.size())))]);
    m << t;
  }
  if (clamped > 0)
    m << "warning: " << clamped.load() << " pixels lie outside what the LUTs were baked for (camera altitude or sun "
      << "below the scene's range) and were read at the tables' edge\n";
  log << m.str();
}

}  // namespace atmolut::cli
