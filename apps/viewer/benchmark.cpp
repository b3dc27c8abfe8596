#include "benchmark.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "scene_gl.h"

namespace atmolut::viewer {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Row {
  std::string name;
  double gpu_ms, wall_ms;
};

}  // namespace

void run_benchmark(const LutSet& luts, const ViewPreset& view, const BenchmarkOptions& o, std::ostream& out) {
  struct Method {
    std::string name;
    SceneMethod method;
    bool sky_view;
  };
  const std::string table = std::to_string(o.sky_view_width) + "x" + std::to_string(o.sky_view_height);
  const std::vector<Method> methods = {{"lut (per pixel, all orders)", SceneMethod::lut, false},
                                       {"lut, sky-view " + table + " (all orders)", SceneMethod::lut, true},
                                       {"seed (30 x 20 loops, single)", SceneMethod::seed, false},
                                       {"raymarch (64 samples, single)", SceneMethod::raymarch, false}};
  std::vector<Row> rows;
  for (const Method& m : methods) {
    SceneRenderer renderer(luts, ShaderTextureFormat::float32, m.sky_view ? o.sky_view_width : 0,
                           m.sky_view ? o.sky_view_height : 0, m.method);
    renderer.time_frames(view, o.width, o.height, 1);  // compiles and warms the driver
    std::vector<double> gpu, wall;
    for (const SceneRenderer::FrameTime& t : renderer.time_frames(view, o.width, o.height, o.frames)) {
      gpu.push_back(t.gpu_ms);
      wall.push_back(t.wall_ms);
    }
    rows.push_back({m.name, median(gpu), median(wall)});
  }
  const double seed_ms = rows[2].wall_ms;
  char line[256];
  std::snprintf(line, sizeof line, "%s %dx%d, median of %d frames (glFinish after each):\n", view.name.c_str(), o.width,
                o.height, o.frames);
  out << line;
  std::snprintf(line, sizeof line, "  %-40s %10s %10s %12s\n", "method", "gpu ms", "wall ms", "seed / it");
  out << line;
  for (const Row& r : rows) {
    std::snprintf(line, sizeof line, "  %-40s %10.1f %10.1f %11.1fx\n", r.name.c_str(), r.gpu_ms, r.wall_ms,
                  r.wall_ms > 0.0 ? seed_ms / r.wall_ms : 0.0);
    out << line;
  }
}

}  // namespace atmolut::viewer
