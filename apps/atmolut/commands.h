#pragma once
// The subcommands other than query, each a thin layer over the library.
#include <cstdint>
#include <functional>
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
  ProgressCallback progress;
};
// Bakes, writes the set (tables and manifest) and prints one line: the whole bake's time and
// each stage's.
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
  std::string out_dir;            // the report's folder (created; must be writable)
  bool quick = false;             // a run of <= 60 s on 2 cores: fewer probes, sizes, bakes, paths
  int rays = 0;                   // probes, 30 - 100000 (0: 300 with quick, 2000 without)
  int repeats = 0;                // timing repeats, 1 - 50 (0: 3)
  std::uint64_t monte_carlo_paths = 0;  // per view (0: 4096 with quick, 16384 without)
  std::optional<std::string> viewer_benchmark_path;  // atmolut-viewer --benchmark's output, quoted in the report
  std::function<void(const std::string&)> log;       // progress lines (e.g. to stderr); may be empty
  std::string atmosphere = "earth";                 // its name in the report's title
};
// The speed-versus-error report (bench.h): checks the options and that out_dir is writable
// before measuring (Error otherwise), writes the files and prints the Markdown to `out`.
void run_bench(const AtmosphereParams& params, const BenchOptions& options, std::ostream& out);

}  // namespace atmolut::cli
