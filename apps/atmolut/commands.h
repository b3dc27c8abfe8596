#pragma once
// The subcommands other than query, each a thin layer over the library.
#include <iosfwd>
#include <optional>
#include <string>

#include <atmolut/params.h>
#include <atmolut/bake.h>

namespace atmolut::cli {

struct BakeCommandOptions {
  std::string out_dir;
  int threads = 0;         // 0: all cores
  int check_rays = 2000;   // rays of the transmittance self-check (0: none)
  double max_error = 0.0;  // --max-error: > 0 overrides scene.max_error (0: the scene's)
  ProgressCallback progress;
};
// Bakes, writes the set (tables and manifest) and prints one line: the whole bake's time and
// each stage's. With a budget (options.max_error or scene.max_error) the sizes come from
// bake_to_error_budget, and a line before it gives the search's sizes, p99 and bakes.
void run_bake(const AtmosphereParams& params, const BakeCommandOptions& options, std::ostream& out);

struct RenderOptions {
  std::string out_path = "sky.png";
  std::string view = "sky";        // sky: fisheye looking up; space: the planet from altitude_m
  double altitude_m = 0.0;
  double sun_zenith_deg = 80.0;
  int size = 256;
  int in_scatter_samples = 32;
  double exposure = 10.0;
  int threads = 0;
};
void run_render(const AtmosphereParams& params, const std::optional<std::string>& luts_dir,
                const RenderOptions& options, std::ostream& log);

struct BenchOptions {
  int rays = 400;
  int repeats = 3;
  std::optional<std::string> out_path;
};
void run_bench(const AtmosphereParams& params, const BenchOptions& options, std::ostream& out);

}  // namespace atmolut::cli
