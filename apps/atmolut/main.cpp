// atmolut: bake, query, render, bench and inspect atmosphere LUTs from the command line.
// A thin layer over the library: every number comes from atmolut's public API.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include <atmolut/accuracy.h>
#include <atmolut/error.h>
#include <atmolut/exr.h>

#include "commands.h"
#include "compare.h"
#include "query.h"

using namespace atmolut;

namespace {

struct ParamsSource {
  std::string preset_name;
  std::string config_path;
  void add_to(CLI::App* cmd) {
    auto* p = cmd->add_option("--preset", preset_name, "built-in atmosphere: earth (default), seed, mars");
    auto* c = cmd->add_option("--config", config_path, "atmosphere configuration JSON (docs/configuration.md)");
    p->excludes(c);
  }
  bool given() const { return !preset_name.empty() || !config_path.empty(); }
  AtmosphereParams load() const {
    if (!config_path.empty()) return load_params_file(config_path);
    return preset(preset_name.empty() ? "earth" : preset_name);
  }
};

// Progress on stderr, only once a bake has run for more than 2 s.
ProgressCallback stderr_progress() {
  const auto start = std::chrono::steady_clock::now();
  return [start, last = -1.0, last_stage = std::string()](std::string_view stage, double fraction) mutable {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stage != last_stage) {  // each stage from its start, its 100 % once
      last_stage = std::string(stage);
      last = -1.0;
    }
    if (elapsed > 2.0 && (fraction - last >= 0.1 || (fraction >= 1.0 && last < 1.0))) {
      std::fprintf(stderr, "atmolut: baking %.*s %3.0f %%\n", int(stage.size()), stage.data(), 100.0 * fraction);
      last = fraction;
    }
    return true;
  };
}

}  // namespace

// Worker threads: 0 (all cores) to 4096; more would only fail to start.
const CLI::Range kThreadRange(0, 4096);
// A seed is a non-negative integer as written (CLI11 would wrap "-1" round to 2^64 - 1).
const CLI::Validator kSeedText(
    [](const std::string& text) {
      return cli::parse_integer(text, 0, std::numeric_limits<std::uint64_t>::max())
                 ? std::string()
                 : std::string("expected a non-negative integer of at most 19 digits, got \"" + text + "\"");
    },
    "UINT64");

int main(int argc, char** argv) {
  CLI::App app{"atmolut: precomputed atmosphere lookup tables"};
  app.require_subcommand(1);

  ParamsSource bake_src, query_src, render_src, bench_src;
  std::string bake_out, bake_max_error;
  int bake_threads = 0, bake_check_rays = 2000;
  auto* bake_cmd = app.add_subcommand("bake", "bake the LUTs and write them with manifest.json");
  bake_src.add_to(bake_cmd);
  bake_cmd->add_option("--out", bake_out, "output folder")->required();
  bake_cmd->add_option("--threads", bake_threads, "worker threads (0 = all cores)")->check(kThreadRange);
  bake_cmd->add_option("--check-rays", bake_check_rays, "rays of the error self-check (0 = none)")
      ->check(CLI::Range(0, 10000000));
  bake_cmd->add_option("--max-error", bake_max_error,
                       "size the tables to this single-scattering radiance p99, e.g. 0.5% or 0.005 (overrides "
                       "scene.max_error; docs/accuracy.md)");

  std::string method = "reference", scattering = "single", samples, query_luts, gl_format = "float32";
  int query_threads = 0;
  std::uint64_t query_seed = 1;
  auto* query_cmd = app.add_subcommand("query", "rays in (CSV on stdin), radiance and transmittance out");
  query_src.add_to(query_cmd);
  query_cmd->add_option("--luts", query_luts, "baked folder (else baked in memory)");
  query_cmd->add_option("--method", method, "lut | raymarch | seed | reference | glsl")->required();
  query_cmd->add_option("--scattering", scattering, "single (default) | multiple");
  query_cmd->add_option("--samples", samples,
                        "N_in[,N_od] for raymarch and seed (default 30,20); for reference with --scattering "
                        "multiple, Monte Carlo paths per row (default 16384)");
  query_cmd->add_option("--seed", query_seed, "seed of the Monte Carlo paths (reference, multiple; default 1)")
      ->check(kSeedText);
  query_cmd->add_option("--threads", query_threads, "worker threads (0 = all cores)")->check(kThreadRange);
  query_cmd->add_option("--gl-format", gl_format, "texture format for glsl: float32 (default) | float16");

  std::string info_path;
  auto* info_cmd = app.add_subcommand("info", "describe a baked folder or one of its files");
  info_cmd->add_option("path", info_path, "FILE or DIR")->required();

  cli::RenderOptions render;
  std::string render_luts, render_position, render_direction;
  auto* render_cmd = app.add_subcommand("render", "render a view on the CPU by any method (PNG or linear EXR)");
  render_src.add_to(render_cmd);
  render_cmd->add_option("--luts", render_luts, "baked folder (else baked in memory for lut and raymarch)");
  render_cmd->add_option("--out", render.out_path, "image file: .png (tone-mapped) or .exr (linear, radiance / solar)");
  render_cmd->add_option("--view", render.view,
                         "sky (fisheye looking up) or a view preset: ground-noon, sunset, twilight, flight-10km, "
                         "orbit-400km, space, seed-scene (docs/views.md)");
  render_cmd->add_option("--position", render_position, "a custom camera X,Y,Z (planet-centred metres), with --direction");
  render_cmd->add_option("--direction", render_direction, "the custom camera's view direction X,Y,Z");
  render_cmd->add_option("--fov-deg", render.fov_deg, "the custom camera's vertical field of view (default 60)");
  render_cmd->add_option("--altitude-m", render.altitude_m, "the sky fisheye's camera altitude (default 0)");
  render_cmd->add_option("--sun-zenith-deg", render.sun_zenith_deg, "sun zenith angle at the camera (overrides the preset's)");
  render_cmd->add_option("--sun-azimuth-deg", render.sun_azimuth_deg,
                         "sun azimuth from the view's forward towards its right (overrides the preset's)");
  render_cmd->add_option("--size", render.size, "WxH or N pixels (default 480x270; sky 256)");
  render_cmd->add_option("--method", render.method, "lut (default) | raymarch | seed | reference");
  render_cmd->add_option("--scattering", render.scattering, "single (default) | multiple (lut, reference: Monte Carlo)");
  render_cmd->add_option("--samples", render.samples,
                         "N_in[,N_od] for seed and raymarch (default 30,20); Monte Carlo paths a pixel for reference "
                         "with --scattering multiple (default 4096)");
  render_cmd->add_option("--seed", render.seed, "seed of the Monte Carlo paths (default 1)")->check(kSeedText);
  render_cmd->add_option("--exposure", render.exposure, "exposure of a PNG: auto (default) or a number");
  render_cmd->add_option("--threads", render.threads, "worker threads (0 = all cores)")->check(kThreadRange);

  cli::BenchOptions bench;
  std::string bench_viewer;
  auto* bench_cmd = app.add_subcommand("bench", "speed versus error of every method, and bake times: a report in a folder");
  bench_src.add_to(bench_cmd);
  bench_cmd->add_option("--out", bench.out_dir,
                        "report folder (created): speed_vs_error.csv/.md/.gp/.png, probes.csv")->required();
  bench_cmd->add_flag("--quick", bench.quick, "a short run (<= 60 s on 2 cores): fewer probes, sizes and paths");
  bench_cmd->add_option("--rays", bench.rays, "probes, 30 - 100000 (default 2000; --quick 300)");
  bench_cmd->add_option("--repeats", bench.repeats, "timing repeats, 1 - 50 (default 3; medians are reported)");
  bench_cmd->add_option("--viewer-benchmark", bench_viewer,
                        "a file with atmolut-viewer --benchmark's output, quoted in the report");

  cli::CompareOptions compare;
  std::optional<double> compare_max_p99;
  auto* compare_cmd = app.add_subcommand("compare", "a test image's error against a reference image (linear EXR)");
  compare_cmd->add_option("reference", compare.reference_path, "REFERENCE.exr")->required();
  compare_cmd->add_option("test", compare.test_path, "TEST.exr")->required();
  compare_cmd->add_option("--heatmap", compare.heatmap_path, "write the relative error as a PNG heat map with its scale");
  compare_cmd->add_option("--exposure", compare.exposure,
                          "exposure of the tone-mapped pictures for CIEDE2000 (default: the reference's automatic one)");
  compare_cmd->add_option("--max-p99", compare_max_p99,
                          "exit 1 when the p99 relative error is above this or a test pixel is not finite");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }

  try {
    // Each command is a process of its own: its files are read and written on its threads.
    const int threads = *bake_cmd ? bake_threads : *query_cmd ? query_threads : 0;
    set_file_threads(threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    if (*bake_cmd) {
      const AtmosphereParams params = bake_src.load();
      cli::BakeCommandOptions b;
      b.out_dir = bake_out;
      b.threads = bake_threads;
      b.check_rays = bake_check_rays;
      if (!bake_max_error.empty()) b.max_error = parse_error_budget(bake_max_error, "--max-error");
      b.progress = stderr_progress();
      cli::run_bake(params, b, std::cout);
    } else if (*query_cmd) {
      cli::QueryOptions q;
      q.params = query_src.load();
      q.params_given = query_src.given();
      if (!query_luts.empty()) q.luts_dir = query_luts;
      q.method = cli::parse_method(method);
      if (scattering != "single" && scattering != "multiple")
        throw Error("--scattering: expected single or multiple, got \"" + scattering + "\"");
      q.multiple_scattering = scattering == "multiple";
      if (!samples.empty() && q.method == cli::Method::reference && q.multiple_scattering) {
        q.monte_carlo_paths = cli::parse_path_count(samples);
      } else if (!samples.empty()) {
        const SeedSamples counts = cli::parse_sample_counts(samples);
        q.in_scatter_samples = counts.in_scatter;
        q.optical_depth_samples = counts.optical_depth;
      }
      q.seed = query_seed;
      q.threads = query_threads;
      if (gl_format != "float32" && gl_format != "float16")
        throw Error("--gl-format: expected float32 or float16, got \"" + gl_format + "\"");
      q.gl_format = gl_format == "float16" ? ShaderTextureFormat::float16 : ShaderTextureFormat::float32;
      cli::run_query(std::cin, std::cout, std::cerr, q);
    } else if (*info_cmd) {
      std::cout << describe_baked(info_path);
    } else if (*render_cmd) {
      if (!render_position.empty()) render.position = cli::parse_vector("--position", render_position);
      if (!render_direction.empty()) render.direction = cli::parse_vector("--direction", render_direction);
      render.progress_tty = isatty(fileno(stderr)) != 0;
      cli::run_render(render_src.load(), render_luts.empty() ? std::nullopt : std::optional(render_luts), render,
                      std::cerr);
    } else if (*bench_cmd) {
      if (!bench_viewer.empty()) bench.viewer_benchmark_path = bench_viewer;
      bench.atmosphere = !bench_src.config_path.empty() ? std::filesystem::path(bench_src.config_path).filename().string()
                         : bench_src.preset_name.empty() ? "earth" : bench_src.preset_name;
      bench.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
      cli::run_bench(bench_src.load(), bench, std::cout);
    } else if (*compare_cmd) {
      if (compare_max_p99 && !(*compare_max_p99 >= 0.0 && std::isfinite(*compare_max_p99)))
        throw Error("--max-p99: expected a finite number >= 0");
      const cli::CompareResult r = cli::compare_images(compare);
      cli::write_compare(r, compare, std::cout);
      if (compare_max_p99 && (r.non_finite > 0 || !(r.p99 <= *compare_max_p99))) return 1;
    }
    // Every write to stdout is checked: a full disk or a closed pipe is an error, not a success.
    std::cout.flush();
    if (!std::cout) throw Error("cannot write to stdout (a full disk or a closed pipe?)");
  } catch (const Error& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "atmolut: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atmolut: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
