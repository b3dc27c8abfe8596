// atmolut bench: the speed-versus-error report. Checks everything it can before measuring (the
// options' ranges, the output folder, the viewer's file), then runs the sweep (bench_sweep.cpp)
// and writes the report (bench_report.cpp).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <system_error>
#include <thread>

#include <atmolut/error.h>

#include "bench.h"
#include "commands.h"

namespace atmolut::cli {

namespace {

namespace fs = std::filesystem;

// Creates the folder and proves it writable with a scratch file, so a bad --out fails at once
// and not after minutes of measuring.
void check_writable_folder(const std::string& dir) {
  if (dir.empty()) throw Error("bench: --out DIR is required");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw Error("bench: --out " + dir + ": cannot create the folder" + (ec ? ": " + ec.message() : ""));
  const fs::path probe = fs::path(dir) / ".atmolut_bench_write_check";
  {
    std::ofstream f(probe);
    if (!(f << "x") || !f.flush()) throw Error("bench: --out " + dir + ": the folder is not writable");
  }
  fs::remove(probe, ec);
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error("bench: --viewer-benchmark " + path + ": cannot read the file");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

void run_bench(const AtmosphereParams& params, const BenchOptions& o, std::ostream& out) {
  if (o.rays != 0 && (o.rays < 30 || o.rays > 100000)) throw Error("bench: --rays must be in [30, 100000]");
  if (o.repeats != 0 && (o.repeats < 1 || o.repeats > 50)) throw Error("bench: --repeats must be in [1, 50]");
  if (o.monte_carlo_paths > 100000000ull) throw Error("bench: Monte Carlo paths must be in [1, 100000000]");
  std::string viewer_text;
  if (o.viewer_benchmark_path) {
    viewer_text = read_text(*o.viewer_benchmark_path);
    if (viewer_text.empty()) throw Error("bench: --viewer-benchmark " + *o.viewer_benchmark_path + ": the file is empty");
  }
  check_writable_folder(o.out_dir);

  SweepOptions s;
  s.quick = o.quick;
  s.rays = o.rays != 0 ? o.rays : o.quick ? 300 : 2000;
  s.repeats = o.repeats != 0 ? o.repeats : 3;
  s.bake_repeats = o.quick ? 1 : s.repeats;
  s.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  s.mc_paths = o.monte_carlo_paths;
  s.log = o.log;
  const SweepResult sweep = run_sweep(params, s);

  ReportInputs in;
  in.preset_note = o.atmosphere;
  in.threads = s.threads;
  in.quick = o.quick;
  in.repeats = s.repeats;
  in.viewer_benchmark = viewer_text;
  out << write_report(o.out_dir, sweep, in);
}

}  // namespace atmolut::cli
