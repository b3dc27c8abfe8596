// atmolut_gl_bench: the cost per pixel of the shared GLSL. A full-screen sky pass on the GL
// driver (llvmpipe without a GPU) per view, against the seed paper's nested loops written as a
// shader, in one run: ms per frame (median of the frames, glFinish between), and texture reads
// per pixel counted on the same views by the GLSL compiled as C++.
//
//   atmolut_gl_bench [--size WxH] [--frames N] [--seed-frames N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include <atmolut/atmolut.h>
#include <atmolut/gl.h>
#include <atmolut/shader_data.h>

#include "glsl/glsl_bind.h"
#include "methods_glsl.h"
#include "render_target.h"

namespace {

using namespace atmolut;


// Per pixel: the view through a pinhole camera (forward, right, up_cam; tan of the half angles),
// the local zenith +z, then the pass's function.
std::string pass_main(const std::string& call) {
  return R"(
uniform float bench_altitude_m;
uniform vec3 bench_forward, bench_right, bench_up, bench_sun;
uniform vec2 bench_tan_half, bench_size;
uniform float bench_distance_m;
uniform sampler2D bench_sky_rest, bench_sky_mie;
out vec4 bench_color;
void main() {
  vec2 ndc = gl_FragCoord.xy / bench_size * 2.0 - vec2(1.0);
  vec3 view = normalize(bench_forward + ndc.x * bench_tan_half.x * bench_right + ndc.y * bench_tan_half.y * bench_up);
  vec3 zenith = vec3(0.0, 0.0, 1.0);
  vec3 transmittance;
  vec3 radiance = )" + call + R"(;
  bench_color = vec4(radiance, transmittance.x);
}
)";
}

// The per-frame sky-view table: texel (x, y) by the full evaluation, two attachments.
const char* kTableMain = R"(
uniform float bench_altitude_m, bench_mu_s;
uniform ivec2 bench_table_size;
layout(location = 0) out vec4 bench_rest;
layout(location = 1) out vec4 bench_mie;
void main() {
  atmo_sky_view_texels(int(gl_FragCoord.x), int(gl_FragCoord.y), bench_table_size.x, bench_table_size.y,
                       bench_altitude_m, bench_mu_s, true, bench_rest, bench_mie);
}
)";

struct Pass {
  const char* name;
  const char* what;
  std::string defines, call;
  double sun_zenith_deg, distance_m;
  bool seed;
  bool half = false;  // float16 in-scatter textures
  int table_width = 0, table_height = 0;  // > 0: a sky-view table of this size per frame, then the pass reads it
};

std::vector<Pass> passes() {
  const std::string sky = "atmo_sky_radiance(bench_altitude_m, zenith, view, bench_sun, true, transmittance)";
  const std::string aerial =
      "atmo_radiance_to_point(bench_altitude_m, zenith, view, bench_distance_m, bench_sun, true, transmittance)";
  const std::string seed =
      "atmo_seed_segment(atmo_segment_from_vectors(bench_altitude_m, zenith, view, bench_sun, -1.0), transmittance)";
  return {
      {"lut", "LUTs, sampler-blended logs", "", sky, 45.0, -1.0, false},
      {"lut-defines", "LUTs, the set's ATMO_HAS_ defines", "defines", sky, 45.0, -1.0, false},
      {"lut-table-only", "LUTs, the set's defines and ATMO_TABLE_ONLY (no direct integration)",
       "defines#define ATMO_TABLE_ONLY\n", sky, 45.0, -1.0, false},
      {"lut-table-only-f16", "the same, float16 in-scatter textures", "defines#define ATMO_TABLE_ONLY\n", sky, 45.0,
       -1.0, false, true},
      {"sky-view-192x108", "per-frame sky-view table 192 x 108 (full shader), then 2 reads a pixel", "defines",
       "atmo_sky_from_view_table(bench_sky_rest, bench_sky_mie, bench_altitude_m, zenith, view, bench_sun); "
       "transmittance = vec3(1.0)", 45.0, -1.0, false, false, 192, 108},
      {"sky-view-256x144", "the same, table 256 x 144", "defines",
       "atmo_sky_from_view_table(bench_sky_rest, bench_sky_mie, bench_altitude_m, zenith, view, bench_sun); "
       "transmittance = vec3(1.0)", 45.0, -1.0, false, false, 256, 144},
      {"sky-view-twilight", "sky-view table 192 x 108, sun 96 deg", "defines",
       "atmo_sky_from_view_table(bench_sky_rest, bench_sky_mie, bench_altitude_m, zenith, view, bench_sun); "
       "transmittance = vec3(1.0)", 96.0, -1.0, false, false, 192, 108},
      {"lut-manual", "LUTs, 4D blend by hand (ATMO_MANUAL_FILTER)", "#define ATMO_MANUAL_FILTER\n", sky, 45.0, -1.0, false},
      {"seed", "seed paper's nested loops, 30 x 20", "", seed, 45.0, -1.0, true},
      {"lut-twilight", "LUTs, sun 96 deg (twilight band: direct single)", "", sky, 96.0, -1.0, false},
      {"lut-aerial", "LUTs, every pixel a 20 km segment (aerial perspective)", "", aerial, 45.0, 20000.0, false},
  };
}

struct Camera {
  glm::dvec3 forward, right, up, sun;
  double tan_x, tan_y;
};
Camera camera(int width, int height, double sun_zenith_deg) {
  const double pi = std::acos(-1.0), fov_y = 60.0 * pi / 180.0, sz = sun_zenith_deg * pi / 180.0;
  Camera c;
  c.forward = {1.0, 0.0, 0.0};  // at the horizon: the lower half of the frame sees the ground
  c.right = {0.0, -1.0, 0.0};
  c.up = {0.0, 0.0, 1.0};
  const double sun_azimuth = 30.0 * pi / 180.0;  // from the view's azimuth
  c.sun = {std::sin(sz) * std::cos(sun_azimuth), std::sin(sz) * std::sin(sun_azimuth), std::cos(sz)};
  c.tan_y = std::tan(0.5 * fov_y);
  c.tan_x = c.tan_y * width / height;
  return c;
}

void set_uniforms(unsigned program, const Camera& c, int width, int height, double altitude_m, double distance_m) {
  const auto v3 = [&](const char* n, const glm::dvec3& v) {
    glUniform3f(glGetUniformLocation(program, n), float(v.x), float(v.y), float(v.z));
  };
  glUniform1f(glGetUniformLocation(program, "bench_altitude_m"), float(altitude_m));
  v3("bench_forward", c.forward);
  v3("bench_right", c.right);
  v3("bench_up", c.up);
  v3("bench_sun", c.sun);
  glUniform2f(glGetUniformLocation(program, "bench_tan_half"), float(c.tan_x), float(c.tan_y));
  glUniform2f(glGetUniformLocation(program, "bench_size"), float(width), float(height));
  glUniform1f(glGetUniformLocation(program, "bench_distance_m"), float(distance_m));
}

constexpr int kTableUnit = 14;  // the sky-view table's units (the atmosphere's take 0 to 10)

// p50, p99 and max over pixels of the largest channel's |L - L_ref| / max(L_ref, 1e-3 p90_c).
std::string image_error(const std::vector<float>& got, const std::vector<float>& want) {
  const size_t n = want.size() / 4;
  float p90[3];
  for (int c = 0; c < 3; ++c) {
    std::vector<float> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = want[i * 4 + c];
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(n * 9 / 10), v.end());
    p90[c] = v[n * 9 / 10];
  }
  std::vector<double> e(n);
  size_t non_finite = 0;
  for (size_t i = 0; i < n; ++i) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double g = got[i * 4 + c], w = want[i * 4 + c];
      if (!std::isfinite(g)) ++non_finite;
      worst = std::max(worst, std::abs(g - w) / std::max(w, 1e-3 * p90[c]));
    }
    e[i] = worst;
  }
  std::sort(e.begin(), e.end());
  char text[160];
  std::snprintf(text, sizeof text, "p50 %.2e p99 %.2e max %.2e (%zu non-finite)", e[n / 2], e[n * 99 / 100], e[n - 1],
                non_finite);
  return text;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Texture reads per pixel of a pass on a grid of its views, by the GLSL compiled as C++.
double fetches_per_pixel(const Pass& pass, int width, int height, double altitude_m) {
  namespace g = atmolut::glsl;
  const Camera c = camera(width, height, pass.sun_zenith_deg);
  const g::vec3 zenith(0.0f, 0.0f, 1.0f), sun(c.sun);
  long pixels = 0;
  g::emulation::fetches = 0;
  for (int y = 0; y < height; y += height / 36)
    for (int x = 0; x < width; x += width / 64) {
      const double nx = (x + 0.5) / width * 2.0 - 1.0, ny = (y + 0.5) / height * 2.0 - 1.0;
      const g::vec3 view(glm::normalize(c.forward + nx * c.tan_x * c.right + ny * c.tan_y * c.up));
      g::vec3 t;
      if (pass.distance_m >= 0.0)
        g::atmo_radiance_to_point(float(altitude_m), zenith, view, float(pass.distance_m), sun, true, t);
      else
        g::atmo_sky_radiance(float(altitude_m), zenith, view, sun, true, t);
      ++pixels;
    }
  return double(g::emulation::fetches) / double(pixels);
}

}  // namespace

int main(int argc, char** argv) {
  int width = 1280, height = 720, frames = 20, seed_frames = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--size") && std::sscanf(argv[i + 1], "%dx%d", &width, &height) == 2) continue;
    if (!std::strcmp(argv[i], "--frames") && (frames = std::atoi(argv[i + 1])) > 0) continue;
    if (!std::strcmp(argv[i], "--seed-frames") && (seed_frames = std::atoi(argv[i + 1])) > 0) continue;
    std::fprintf(stderr, "usage: atmolut_gl_bench [--size WxH] [--frames N] [--seed-frames N]\n");
    return 2;
  }
  try {
    const double altitude_m = 1.0;
    const gl::GlContext context;
    const LutSet luts = bake(preset("earth"));
    const ShaderData data = shader_data(luts);
    const std::string bound = atmolut::glsl::bind(data);
    if (!bound.empty()) throw Error("the C++ GLSL: " + bound);
    const gl::GlAtmosphere atmosphere(data);
    const gl::GlAtmosphere atmosphere16(data, ShaderTextureFormat::float16);
    gl::detail::FloatTarget target(width, height, 1);
    unsigned vao = 0;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    std::printf("atmolut_gl_bench: earth (fast), camera %.0f m up looking at the horizon (60 deg vertical), %dx%d, on %s "
                "(OpenGL %s); texture bytes %zu\n\n",
                altitude_m, width, height, context.renderer().c_str(), context.version().c_str(),
                atmosphere.texture_bytes());
    std::printf("| pass | what | sun zenith | ms / frame (median) | min | frames | texture reads / pixel |\n"
                "|---|---|---|---|---|---|---|\n");
    double lut_ms = 0.0, seed_ms = 0.0;
    const auto timed = [](int n, const std::function<void()>& draw) {
      std::vector<double> ms;
      for (int f = -1; f < n; ++f) {  // frame -1 warms up (the driver compiles on first draw)
        glFinish();
        const auto t0 = std::chrono::steady_clock::now();
        draw();
        glFinish();
        const double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (f >= 0) ms.push_back(dt);
      }
      return ms;
    };
    std::vector<std::string> errors;
    for (const Pass& pass : passes()) {
      std::string defines = pass.defines;
      if (defines.rfind("defines", 0) == 0) defines = data.defines + defines.substr(7);
      const std::string library = "#version 410 core\n" + defines + shader_library_source();
      const gl::GlProgram program(gl::fullscreen_triangle_vertex_source(),
                                  library + (pass.seed ? bench::methods_glsl_source() : "") + pass_main(pass.call), pass.name);
      const gl::GlAtmosphere& atmo = pass.half ? atmosphere16 : atmosphere;
      const Camera cam = camera(width, height, pass.sun_zenith_deg);
      atmo.bind(program.id());
      set_uniforms(program.id(), cam, width, height, altitude_m, pass.distance_m);
      const int n = pass.seed ? seed_frames : frames;
      std::vector<double> ms;
      if (pass.table_width == 0) {
        ms = timed(n, [&] {
          target.bind();
          glUseProgram(program.id());
          glDrawArrays(GL_TRIANGLES, 0, 3);
        });
      } else {
        // The table's program and target; its two textures sampled linearly by the pass.
        const gl::GlProgram table_program(gl::fullscreen_triangle_vertex_source(), library + kTableMain, "sky-view table");
        gl::detail::FloatTarget table(pass.table_width, pass.table_height, 2);
        atmo.bind(table_program.id());
        glUniform1f(glGetUniformLocation(table_program.id(), "bench_altitude_m"), float(altitude_m));
        glUniform1f(glGetUniformLocation(table_program.id(), "bench_mu_s"), float(cam.sun.z));
        glUniform2i(glGetUniformLocation(table_program.id(), "bench_table_size"), pass.table_width, pass.table_height);
        table.bind_textures(kTableUnit);
        glUseProgram(program.id());
        glUniform1i(glGetUniformLocation(program.id(), "bench_sky_rest"), kTableUnit);
        glUniform1i(glGetUniformLocation(program.id(), "bench_sky_mie"), kTableUnit + 1);
        ms = timed(n, [&] {
          table.bind();
          glUseProgram(table_program.id());
          glDrawArrays(GL_TRIANGLES, 0, 3);
          target.bind();
          glUseProgram(program.id());
          glDrawArrays(GL_TRIANGLES, 0, 3);
        });
        // Its error: the same frame by the full shader per pixel, the tests' radiance measure.
        const std::vector<float> got = target.read(0);
        const gl::GlProgram reference(gl::fullscreen_triangle_vertex_source(), library + pass_main(
            "atmo_sky_radiance(bench_altitude_m, zenith, view, bench_sun, true, transmittance)"), "per-pixel reference");
        atmo.bind(reference.id());
        set_uniforms(reference.id(), cam, width, height, altitude_m, pass.distance_m);
        target.bind();
        glDrawArrays(GL_TRIANGLES, 0, 3);
        const std::vector<float> want = target.read(0);
        errors.push_back(std::string(pass.name) + ": " + image_error(got, want));
      }
      gl::check_gl_error(pass.name);
      const double m = median(ms);
      if (!std::strcmp(pass.name, "lut")) lut_ms = m;
      if (pass.seed) seed_ms = m;
      const std::string reads = pass.seed ? "0 (densities only)"
                                : pass.table_width ? "2 (+ the table's)"
                                                   : std::to_string(fetches_per_pixel(pass, width, height, altitude_m));
      std::printf("| %s | %s | %.0f | %.1f | %.1f | %d | %s |\n", pass.name, pass.what, pass.sun_zenith_deg, m,
                  *std::min_element(ms.begin(), ms.end()), n, reads.c_str());
    }
    std::printf("\nradiance error against the full shader per pixel (p90 floor 1e-3, as the tests):\n");
    for (const std::string& e : errors) std::printf("  %s\n", e.c_str());
    std::printf("\nseed / lut: %.1fx\n", lut_ms > 0.0 ? seed_ms / lut_ms : 0.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atmolut_gl_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
