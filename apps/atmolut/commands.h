#pragma once
// The subcommands other than query, each a thin layer over the library.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include <cstdint>

#include <glm/vec3.hpp>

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
  std::string out_path = "sky.png";  // .exr: linear; else (.png) tone-mapped by the display rule
  std::string view = "sky";          // sky: the fisheye looking up; else a view preset (views.h)
  std::optional<glm::dvec3> position, direction;  // a custom camera (planet-centred metres), instead of a preset
  double fov_deg = 60.0;                           // its vertical field of view
  std::optional<double> altitude_m;                // the fisheye's camera altitude (default 0)
  std::optional<double> sun_zenith_deg, sun_azimuth_deg;  // override the preset's sun (fisheye: 80, 0)
  std::string size;                  // "WxH" or "N"; "": 256 x 256 for the fisheye, else 480 x 270
  std::string method = "lut";        // lut | raymarch | seed | reference
  std::string scattering = "single"; // single | multiple
  std::string samples;               // N_in[,N_od] (seed, raymarch), or paths a pixel (reference, multiple)
  std::string exposure = "auto";     // of a PNG: auto or a number
  std::uint64_t seed = 1;            // of the Monte Carlo paths
  int threads = 0;                   // 0: all cores
  bool progress = true, progress_tty = false;
};
// Renders the view into options.out_path, with a summary line (and the Monte Carlo's standard
// error) on `log`. Every option is checked before any work; throws Error.
// "X,Y,Z": three finite numbers; throws Error naming the option.
glm::dvec3 parse_vector(const char* option, const std::string& text);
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
