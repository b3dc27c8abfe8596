#pragma once
// atmolut bench's parts: the fixed probe set, the series of the speed-versus-error sweep
// (bench_sweep.cpp) and the report written from them (bench_report.cpp): CSV, Markdown and a
// gnuplot chart. bench.cpp is the command that joins them.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <atmolut/accuracy.h>
#include <atmolut/params.h>

namespace atmolut::cli {

// One probe as an `atmolut query` row (degrees, as the CSV holds them), and its air segment
// built from exactly those numbers, so that replaying probes.csv through query traces the same
// rays. distance_m < 0: to the top or the ground (an empty CSV field).
struct Probe {
  std::string kind;  // random, horizon, twilight (scattering_test_views' thirds), segment (cut short)
  double altitude_m = 0.0, view_zenith_deg = 0.0, sun_zenith_deg = 0.0, azimuth_deg = 0.0, distance_m = -1.0;
  AirSegment segment;
};

// `count` probes, the same every run (fixed seeds): three quarters scattering_test_views (random
// directions, the horizon band, twilight suns; cameras from the ground to space), a quarter
// aerial-perspective segments (cameras in the lowest 30 % of the shell, any view, cut to 10 m -
// 300 km). Only probes whose ray passes through air are kept.
std::vector<Probe> bench_probes(const AtmosphereParams& params, int count);
// The probes as `atmolut query` input: probe,altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg,distance_m.
std::string probes_csv(const std::vector<Probe>& probes);

// One row of the report: a method at one setting, timed on the probes and measured against its
// reference. Times in ns per ray (median of the repeats), with 1 thread and with all threads.
struct SeriesPoint {
  std::string series;      // the chart's series: seed, raymarch, lut float32, lut float16, reference
  std::string method;      // seed, raymarch, lut, reference
  std::string setting;     // samples (30/20, 64) or the LUT size factor (x1)
  std::string multiple;    // lut: none, fast, exact<orders> (exact4; --quick exact2); else -
  std::string scattering;  // single (order 1) or all (every order)
  std::string format;      // float32 / float16 for a LUT; - for the others
  std::string reference;   // what the errors are against: reference_single, monte_carlo, or - (the reference itself)
  double ns_per_ray_1 = 0.0, ns_per_ray_all = 0.0;
  double bake_s = 0.0;                 // the tables it needs, baked with all threads; 0 without one
  std::uint64_t table_bytes = 0;       // as stored in its format; 0 without one
  ErrorSummary error;                  // docs/accuracy.md's radiance error (all 0 for the reference row)
  bool pareto = false;                 // on the front of its scattering group (see mark_pareto)
  std::string sizes;                   // lut: the 4D and optical-depth table sizes, for the Markdown
  int worst_row = -1;                  // the row (probe or Monte Carlo view) of error.max
};

// Whether point a dominates b: no slower (1 thread) and no less accurate (p99), better in one.
bool dominates(const SeriesPoint& a, const SeriesPoint& b);
// Sets `pareto` on each point no other point of the same `scattering` group dominates; rows
// without an error measure (the reference) are never on the front.
void mark_pareto(std::vector<SeriesPoint>& points);

struct SweepOptions {
  bool quick = false;
  int rays = 2000;            // probes
  int repeats = 3;            // timing repeats (median)
  int bake_repeats = 3;       // bakes of each multiple mode at the default size (the stage table's median)
  int threads = 2;            // "all threads"
  std::uint64_t mc_paths = 0; // Monte Carlo paths per view (0: 4096 quick, 16384 default)
  std::function<void(const std::string&)> log;  // progress lines (may be empty)
};

// What the sweep measured, besides the rows.
struct SweepResult {
  std::vector<Probe> probes;
  std::vector<SeriesPoint> points;
  int mc_views = 0;
  std::uint64_t mc_paths = 0;
  double mc_median_relative_se = 0.0;  // median over views of the largest channel's standard error / mean
  int mc_used_views = 0;               // views whose relative standard error is <= 5 %: the all-orders errors' rows
  std::vector<ViewAngles> mc_view_angles;
  std::vector<double> mc_relative_se;  // per view
  int lut_direct_probes = -1;          // probes the default set integrates directly (LutSet::uses_direct_single)
  double lut_table_ns = 0.0, lut_direct_ns = 0.0;  // its single-scattering ns per ray (1 thread) on each part
  double mc_seconds = 0.0;
  bool threads_agree = true;           // every method gave the same bits on 1 and on all threads
  double load_average_start = -1.0, load_average_end = -1.0;  // the machine's 1-minute load (-1: unknown)
  std::string bake_tables_md;          // the bake-time tables (optical depth; each multiple mode's stages)
  std::string sky_pass_md;             // the default set in one camera's sky pass, against seed
};
SweepResult run_sweep(const AtmosphereParams& params, const SweepOptions& options);

// The report files in `dir`: speed_vs_error.csv, speed_vs_error.md (returned too), speed_vs_error.gp,
// and speed_vs_error.png when gnuplot runs (else a line in the Markdown says how to draw it).
struct ReportInputs {
  std::string preset_note;       // e.g. "earth"
  int threads = 2;
  bool quick = false;
  int repeats = 3;
  std::string viewer_benchmark;  // verbatim text of atmolut-viewer --benchmark's output, or empty
};
std::string sweep_csv(const std::vector<SeriesPoint>& points);
std::string sweep_markdown(const SweepResult& sweep, const ReportInputs& inputs, const std::string& chart_note);
std::string sweep_gnuplot(const std::vector<SeriesPoint>& points);
// Writes the files; returns the Markdown. `chart_note` of the Markdown says whether the PNG was drawn.
std::string write_report(const std::string& dir, const SweepResult& sweep, const ReportInputs& inputs);

}  // namespace atmolut::cli
