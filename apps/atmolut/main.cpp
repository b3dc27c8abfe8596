// atmolut: bake, query, render, bench and inspect atmosphere LUTs from the command line.
// A thin layer over the library: every number comes from atmolut's public API.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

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
  return [start, last = -1.0](std::string_view stage, double fraction) mutable {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > 2.0 && (fraction - last >= 0.1 || fraction >= 1.0)) {
      std::fprintf(stderr, "atmolut: baking %.*s %3.0f %%\n", int(stage.size()), stage.data(), 100.0 * fraction);
      last = fraction;
    }
    return true;
  };
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"atmolut: precomputed atmosphere lookup tables"};
  app.require_subcommand(1);

  ParamsSource bake_src, query_src, render_src, bench_src;
  std::string bake_out, bake_max_error;
  int bake_threads = 0, bake_check_rays = 2000;
  auto* bake_cmd = app.add_subcommand("bake", "bake the LUTs and write them with manifest.json");
  bake_src.add_to(bake_cmd);
  bake_cmd->add_option("--out", bake_out, "output folder")->required();
  bake_cmd->add_option("--threads", bake_threads, "worker threads (0 = all cores)");
  bake_cmd->add_option("--check-rays", bake_check_rays, "rays of the error self-check (0 = none)");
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
  query_cmd->add_option("--seed", query_seed, "seed of the Monte Carlo paths (reference, multiple; default 1)");
  query_cmd->add_option("--threads", query_threads, "worker threads (0 = all cores)");
  query_cmd->add_option("--gl-format", gl_format, "texture format for glsl: float32 (default) | float16");

  std::string info_path;
  auto* info_cmd = app.add_subcommand("info", "describe a baked folder or one of its files");
  info_cmd->add_option("path", info_path, "FILE or DIR")->required();

  cli::RenderOptions render;
  std::string render_luts;
  auto* render_cmd = app.add_subcommand("render", "render a picture of the sky (single scattering, raymarch)");
  render_src.add_to(render_cmd);
  render_cmd->add_option("--luts", render_luts, "baked folder (else baked in memory)");
  render_cmd->add_option("--out", render.out_path, "image file (PNG, EXR, ...)");
  render_cmd->add_option("--view", render.view, "sky (fisheye from the camera) | space (the planet)");
  render_cmd->add_option("--altitude-m", render.altitude_m, "camera altitude");
  render_cmd->add_option("--sun-zenith-deg", render.sun_zenith_deg, "sun zenith angle");
  render_cmd->add_option("--size", render.size, "pixels per side");
  render_cmd->add_option("--samples", render.in_scatter_samples, "in-scatter samples per pixel");
  render_cmd->add_option("--exposure", render.exposure, "exposure before tone mapping");

  cli::BenchOptions bench;
  std::string bench_out;
  auto* bench_cmd = app.add_subcommand("bench", "bake time and speed versus error of every method");
  bench_src.add_to(bench_cmd);
  bench_cmd->add_option("--rays", bench.rays, "view rays");
  bench_cmd->add_option("--repeats", bench.repeats, "timing repeats (medians are reported)");
  bench_cmd->add_option("--out", bench_out, "also write the report (Markdown) here");

  cli::CompareOptions compare;
  std::optional<double> compare_max_p99;
  auto* compare_cmd = app.add_subcommand("compare", "a test image's error against a reference image (linear EXR)");
  compare_cmd->add_option("reference", compare.reference_path, "REFERENCE.exr")->required();
  compare_cmd->add_option("test", compare.test_path, "TEST.exr")->required();
  compare_cmd->add_option("--heatmap", compare.heatmap_path, "write the relative error as a PNG heat map with its scale");
  compare_cmd->add_option("--exposure", compare.exposure, "exposure of the tone-mapped pictures for CIEDE2000 (10)");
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
        size_t used = 0;
        unsigned long long n = 0;
        try {
          n = std::stoull(samples, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != samples.size() || samples[0] == '-' || n < 1 || n > 1000000000ull)
          throw Error("--samples: expected a path count from 1 to 1000000000 for --method reference --scattering "
                      "multiple, got \"" + samples + "\"");
        q.monte_carlo_paths = n;
      } else if (!samples.empty()) {
        cli::parse_samples(samples, q);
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
      cli::run_render(render_src.load(), render_luts.empty() ? std::nullopt : std::optional(render_luts), render,
                      std::cerr);
    } else if (*bench_cmd) {
      if (!bench_out.empty()) bench.out_path = bench_out;
      cli::run_bench(bench_src.load(), bench, std::cout);
    } else if (*compare_cmd) {
      if (compare_max_p99 && !(*compare_max_p99 >= 0.0 && std::isfinite(*compare_max_p99)))
        throw Error("--max-p99: expected a finite number >= 0");
      const cli::CompareResult r = cli::compare_images(compare);
      cli::write_compare(r, compare, std::cout);
      if (compare_max_p99 && (r.non_finite > 0 || !(r.p99 <= *compare_max_p99))) return 1;
    }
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
