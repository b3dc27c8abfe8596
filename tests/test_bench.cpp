// atmolut bench's report: a quick run on small tables into a scratch folder, its CSV read back
// (every series, finite errors, positive times, the Pareto flags recomputed from the rows), the
// other files, the replay of probes.csv through query, and the option checks made before measuring.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include <atmolut/accuracy.h>
#include <atmolut/error.h>

#include "bench.h"
#include "commands.h"
#include "query.h"

namespace atmolut::cli {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string f;
  while (std::getline(s, f, ',')) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// A CSV as rows of named fields.
std::vector<std::map<std::string, std::string>> read_csv(const std::string& text, std::vector<std::string>* header_out = nullptr) {
  std::stringstream in(text);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  if (header_out) *header_out = header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    EXPECT_EQ(f.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

std::string read_file(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Earth with small tables: the sweep's every series in seconds.
AtmosphereParams small_earth() {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = 64;
  p.luts.transmittance_r = 32;
  // exact's table of orders is at most 4 times these per axis: 8 x 16 x 64 x 16.
  p.luts.scattering_nu = 2;
  p.luts.scattering_mu_s = 4;
  p.luts.scattering_mu = 16;
  p.luts.scattering_r = 4;
  p.luts.irradiance_mu_s = 16;
  p.luts.irradiance_r = 4;
  return p;
}

class BenchReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("atmolut_bench_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const fs::path viewer = fs::temp_directory_path() / ("atmolut_bench_viewer_" + std::to_string(::getpid()) + ".txt");
    std::ofstream(viewer) << "ground-noon 1280x720: 12.5 ms per frame (test text)\n";
    BenchOptions o;
    o.out_dir = (dir_ / "report").string();
    o.quick = true;
    o.rays = 60;
    o.repeats = 1;
    o.monte_carlo_paths = 2048;
    o.viewer_benchmark_path = viewer.string();
    std::ostringstream out;
    run_bench(small_earth(), o, out);
    stdout_ = out.str();
    fs::remove(viewer);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path report() { return dir_ / "report"; }

  static fs::path dir_;
  static std::string stdout_;
};
fs::path BenchReport::dir_;
std::string BenchReport::stdout_;

TEST_F(BenchReport, CsvHasEverySeriesWithFiniteErrorsAndPositiveTimes) {
  std::vector<std::string> header;
  const auto rows = read_csv(read_file(report() / "speed_vs_error.csv"), &header);
  const std::vector<std::string> expected = {"series", "method", "setting", "multiple", "scattering", "format",
                                             "reference", "threads_1_ns_per_ray", "threads_all_ns_per_ray", "bake_s",
                                             "table_bytes", "err_p50", "err_p99", "err_max", "non_finite", "pareto"};
  EXPECT_EQ(header, expected);
  std::set<std::string> series, lut_modes;
  for (const auto& r : rows) {
    series.insert(r.at("series"));
    if (r.at("method") == "lut") lut_modes.insert(r.at("multiple") + " " + r.at("scattering"));
    EXPECT_GT(std::stod(r.at("threads_1_ns_per_ray")), 0.0) << r.at("series") << " " << r.at("setting");
    EXPECT_GT(std::stod(r.at("threads_all_ns_per_ray")), 0.0) << r.at("series") << " " << r.at("setting");
    const bool with_table = r.at("method") == "lut" || r.at("method") == "raymarch";
    EXPECT_EQ(std::stod(r.at("bake_s")) > 0.0, with_table) << r.at("series");
    EXPECT_EQ(std::stoull(r.at("table_bytes")) > 0, with_table) << r.at("series");
    if (r.at("method") == "reference") continue;
    for (const char* e : {"err_p50", "err_p99", "err_max"}) {
      const double v = std::stod(r.at(e));
      EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << r.at("series") << " " << e;
    }
    EXPECT_LE(std::stod(r.at("err_p50")), std::stod(r.at("err_p99")));
    EXPECT_LE(std::stod(r.at("err_p99")), std::stod(r.at("err_max")));
    EXPECT_EQ(r.at("non_finite"), "0") << r.at("series") << " " << r.at("setting");
    EXPECT_EQ(r.at("reference"), r.at("scattering") == "single" ? "reference_single" : "monte_carlo");
  }
  EXPECT_EQ(series, (std::set<std::string>{"seed", "raymarch", "lut float32", "lut float16", "reference"}));
  // quick bakes exact with 2 orders.
  EXPECT_EQ(lut_modes, (std::set<std::string>{"none single", "none all", "fast single", "fast all", "exact2 single",
                                              "exact2 all"}));
  // More samples are more accurate: the sweep measures what it says.
  std::map<std::string, double> seed_p99;
  for (const auto& r : rows)
    if (r.at("method") == "seed") seed_p99[r.at("setting")] = std::stod(r.at("err_p99"));
  EXPECT_LT(seed_p99.at("120/80"), seed_p99.at("8/4"));
}

TEST_F(BenchReport, ParetoFlagsMatchTheDominanceOfTheRows) {
  const auto rows = read_csv(read_file(report() / "speed_vs_error.csv"));
  std::map<std::string, int> front_size;
  for (const auto& b : rows) {
    if (b.at("method") == "reference") {
      EXPECT_EQ(b.at("pareto"), "0");
      continue;
    }
    const double tb = std::stod(b.at("threads_1_ns_per_ray")), eb = std::stod(b.at("err_p99"));
    bool dominated = false;
    for (const auto& a : rows) {
      if (&a == &b || a.at("method") == "reference" || a.at("scattering") != b.at("scattering")) continue;
      const double ta = std::stod(a.at("threads_1_ns_per_ray")), ea = std::stod(a.at("err_p99"));
      if (ta <= tb && ea <= eb && (ta < tb || ea < eb)) dominated = true;
    }
    EXPECT_EQ(b.at("pareto"), dominated ? "0" : "1") << b.at("series") << " " << b.at("setting") << " " << b.at("multiple");
    if (!dominated) ++front_size[b.at("scattering")];
  }
  EXPECT_GE(front_size["single"], 1);
  EXPECT_GE(front_size["all"], 1);
}

TEST_F(BenchReport, WritesTheMarkdownTheChartAndQuotesTheViewer) {
  const std::string md = read_file(report() / "speed_vs_error.md");
  EXPECT_EQ(md, stdout_);
  for (const char* text : {"Probe set", "At equal error", "| seed | 30/20 |", "Optical-depth LUT bake",
                           "In-scatter bake", "## Sky pass", "LutSet::SkyPass", "## Viewer", "12.5 ms per frame (test text)"})
    EXPECT_NE(md.find(text), std::string::npos) << text;
  const std::string gp = read_file(report() / "speed_vs_error.gp");
  EXPECT_NE(gp.find("set logscale xy"), std::string::npos);
  EXPECT_NE(gp.find("$front"), std::string::npos);
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(fs::exists(report() / "speed_vs_error.png"));
    EXPECT_GT(fs::file_size(report() / "speed_vs_error.png"), 1000u);
  }
}

// probes.csv through `atmolut query` (seed 30/20 and the reference) gives back the report's
// seed 30/20 errors: the file holds the very rays the bench measured.
TEST_F(BenchReport, ProbesReplayThroughQuery) {
  const std::string probes = read_file(report() / "probes.csv");
  const auto probe_rows = read_csv(probes);
  EXPECT_EQ(probe_rows.size(), 60u);
  std::map<std::string, int> kinds;
  for (const auto& r : probe_rows) ++kinds[r.at("probe")];
  for (const char* kind : {"random", "horizon", "twilight", "segment"}) EXPECT_GT(kinds[kind], 0) << kind;
  auto query = [&](Method method) {
    QueryOptions q;
    q.params = small_earth();
    q.method = method;
    q.threads = 1;
    std::istringstream in(probes);
    std::ostringstream out, err;
    run_query(in, out, err, q);
    std::vector<Rgb> radiance;
    for (const auto& r : read_csv(out.str()))
      radiance.push_back({std::stod(r.at("radiance_r")), std::stod(r.at("radiance_g")), std::stod(r.at("radiance_b"))});
    return radiance;
  };
  const std::vector<Rgb> reference = query(Method::reference), seed = query(Method::seed);
  ASSERT_EQ(seed.size(), reference.size());
  const Rgb p90 = radiance_p90(reference);
  std::vector<double> errors;
  for (size_t i = 0; i < seed.size(); ++i) errors.push_back(radiance_error(seed[i], reference[i], p90));
  const ErrorSummary replay = summarize_errors(errors);
  for (const auto& r : read_csv(read_file(report() / "speed_vs_error.csv")))
    if (r.at("method") == "seed" && r.at("setting") == "30/20") {
      EXPECT_NEAR(replay.p99, std::stod(r.at("err_p99")), 1e-6 * (1.0 + replay.p99));
      EXPECT_NEAR(replay.max, std::stod(r.at("err_max")), 1e-6 * (1.0 + replay.max));
    }
}

TEST(BenchOptionsCheck, RejectsBadOptionsBeforeMeasuring) {
  const fs::path file = fs::temp_directory_path() / ("atmolut_bench_file_" + std::to_string(::getpid()));
  std::ofstream(file) << "not a folder";
  BenchOptions o;
  o.quick = true;
  o.out_dir = (file / "report").string();  // under a regular file: cannot be created
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(run_bench(small_earth(), o, std::cout), Error);
  o.out_dir = (fs::temp_directory_path() / ("atmolut_bench_unused_" + std::to_string(::getpid()))).string();
  o.rays = 10;
  EXPECT_THROW(run_bench(small_earth(), o, std::cout), Error);
  o.rays = 0;
  o.repeats = 51;
  EXPECT_THROW(run_bench(small_earth(), o, std::cout), Error);
  o.repeats = 0;
  o.viewer_benchmark_path = (file / "missing.txt").string();
  EXPECT_THROW(run_bench(small_earth(), o, std::cout), Error);
  // Each failed at once, not after a sweep.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  fs::remove(file);
}

}  // namespace
}  // namespace atmolut::cli
