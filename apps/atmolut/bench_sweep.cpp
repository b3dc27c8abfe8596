// atmolut bench's measurements: the fixed probe set, each method timed on it with one thread and
// with all, and its radiance error against the right reference (single scattering: the
// deterministic quadrature; all orders: the Monte Carlo on a smaller view set).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <stdlib.h>  // getloadavg

#include <atmolut/error.h>
#include <atmolut/methods.h>
#include <atmolut/monte_carlo.h>
#include <atmolut/names.h>
#include <atmolut/reference.h>

#include "bench.h"

namespace atmolut::cli {

namespace {

using Clock = std::chrono::steady_clock;
using RayMethod = std::function<RadianceTransmittance(const AirSegment&)>;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// fn(i) for i in [0, n), in `threads` contiguous blocks: each result depends on its i alone, so
// the results are the same for any thread count.
void for_each_parallel(size_t n, int threads, const std::function<void(size_t)>& fn) {
  if (threads <= 1 || n < 2) {
    for (size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::vector<std::thread> pool;
  const size_t block = (n + threads - 1) / threads;
  for (int t = 0; t < threads; ++t) {
    const size_t begin = t * block, end = std::min(n, begin + block);
    if (begin < end) pool.emplace_back([&fn, begin, end] {
      for (size_t i = begin; i < end; ++i) fn(i);
    });
  }
  for (auto& th : pool) th.join();
}

// A method on every segment, timed: the median over `repeats` of the wall time per ray, each
// repeat running the whole set enough times to last at least min_repeat_s (so a 200 ns lookup
// is not timed by the clock's and the threads' start-up overhead), after one warm-up pass that
// also sizes the repeats. repeats = 0: the warm-up pass alone is timed (for the slow reference).
struct Timing {
  double ns_per_ray = 0.0;
  std::vector<RadianceTransmittance> results;
};
Timing time_method(const std::vector<AirSegment>& segs, int threads, int repeats, double min_repeat_s,
                   const RayMethod& method) {
  Timing out;
  out.results.resize(segs.size());
  auto pass = [&] { for_each_parallel(segs.size(), threads, [&](size_t i) { out.results[i] = method(segs[i]); }); };
  const auto t0 = Clock::now();
  pass();
  const double first_s = seconds_since(t0);
  if (repeats == 0) {
    out.ns_per_ray = first_s * 1e9 / double(segs.size());
    return out;
  }
  const int passes = first_s >= min_repeat_s ? 1 : std::min(1000, int(std::ceil(min_repeat_s / std::max(first_s, 1e-9))));
  std::vector<double> ns;
  for (int k = 0; k < repeats; ++k) {
    const auto t1 = Clock::now();
    for (int p = 0; p < passes; ++p) pass();
    ns.push_back(seconds_since(t1) * 1e9 / double(segs.size() * passes));
  }
  out.ns_per_ray = median(ns);
  return out;
}

bool same_bits(const std::vector<RadianceTransmittance>& a, const std::vector<RadianceTransmittance>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(RadianceTransmittance)) == 0;
}

// docs/accuracy.md's radiance errors, summarised; `worst` gets the row of the largest.
ErrorSummary radiance_errors(const std::vector<RadianceTransmittance>& values, const std::vector<Rgb>& reference,
                             int* worst = nullptr) {
  const Rgb p90 = radiance_p90(reference);
  std::vector<double> e(values.size());
  for (size_t i = 0; i < values.size(); ++i) e[i] = radiance_error(values[i].radiance, reference[i], p90);
  if (worst) *worst = e.empty() ? -1 : int(std::max_element(e.begin(), e.end()) - e.begin());
  return summarize_errors(e);
}

int scaled_even(int n, double factor) { return std::max(2, 2 * int(std::lround(n * factor / 2.0))); }

// The LUT sizes at `factor` of the given ones: the 4D table's view (mu) and altitude (r) axes,
// where its texels and its horizon detail are, and both optical-depth axes. The sun (mu_s) and
// azimuth (nu) axes stay: twilight, where they matter, is integrated directly.
LutSizes scaled_sizes(LutSizes l, double factor) {
  l.scattering_mu = scaled_even(l.scattering_mu, factor);
  l.scattering_r = scaled_even(l.scattering_r, factor);
  l.transmittance_mu = scaled_even(l.transmittance_mu, factor);
  l.transmittance_r = scaled_even(l.transmittance_r, factor);
  return l;
}

// Bytes of a baked set as stored: the optical-depth table in float32, the others in the format.
std::uint64_t stored_bytes(const LutSet& luts, StorageFormat format) {
  const std::uint64_t value = format == StorageFormat::float16 ? 2 : 4;
  std::uint64_t bytes = luts.optical_depth().texels().size() * 4;
  if (luts.scattering()) bytes += luts.scattering()->texels().size() * value;
  if (luts.multiple()) bytes += luts.multiple()->texels().size() * value;
  if (luts.irradiance()) bytes += luts.irradiance()->texels().size() * value;
  if (luts.multiple_transfer()) bytes += luts.multiple_transfer()->texels().size() * value;
  return bytes;
}

std::string fmt(const char* format, double a, double b = 0.0) {
  char s[96];
  std::snprintf(s, sizeof s, format, a, b);
  return s;
}

// The probes in degrees as query reads them, and the ray query would build from those numbers.
Probe probe_from_angles(const AtmosphereParams& params, std::string kind, const ViewAngles& v) {
  const double deg = std::numbers::pi / 180.0;
  Probe p;
  p.kind = std::move(kind);
  // Through the CSV's text and back, so the bench and a replay of probes.csv see the same doubles.
  auto round_trip = [](double x) { return std::strtod(fmt("%.17g", x).c_str(), nullptr); };
  p.altitude_m = round_trip(v.altitude_m);
  p.view_zenith_deg = std::clamp(round_trip(v.view_zenith / deg), 0.0, 180.0);
  p.sun_zenith_deg = std::clamp(round_trip(v.sun_zenith / deg), 0.0, 180.0);
  p.azimuth_deg = round_trip(v.azimuth / deg);
  p.distance_m = v.distance_m < 0.0 ? -1.0 : round_trip(v.distance_m);
  const ViewRay ray = view_ray_from_angles(params.bottom_radius, p.altitude_m, p.view_zenith_deg * deg,
                                           p.sun_zenith_deg * deg, p.azimuth_deg * deg, p.distance_m);
  p.segment = clip_to_atmosphere(ray, glm::dvec3(0.0), params.bottom_radius, params.top_radius);
  return p;
}

}  // namespace

std::vector<Probe> bench_probes(const AtmosphereParams& params, int count) {
  const int whole = count - count / 4;
  std::vector<Probe> probes;
  const char* thirds[] = {"random", "horizon", "twilight"};
  // Ask for more views than needed: a few from space miss the atmosphere.
  const std::vector<ViewAngles> views = scattering_test_views(params, 2 * whole + 16, 2026, params.scene.max_sun_zenith_deg);
  for (size_t i = 0; i < views.size() && int(probes.size()) < whole; ++i) {
    Probe p = probe_from_angles(params, thirds[i % 3], views[i]);
    if (p.segment.in_air) probes.push_back(std::move(p));
  }
  // Aerial perspective: a camera low in the shell, any view, the sun anywhere the scene shows,
  // the ray cut after 10 m - 300 km (log-uniform).
  std::mt19937_64 rng(2027);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double deg = std::numbers::pi / 180.0;
  while (int(probes.size()) < count) {
    ViewAngles v;
    const double a = u(rng);
    v.altitude_m = 0.3 * params.thickness() * a * a;
    v.view_zenith = std::acos(2.0 * u(rng) - 1.0);
    v.sun_zenith = params.scene.max_sun_zenith_deg * u(rng) * deg;
    v.azimuth = std::numbers::pi * u(rng);
    v.distance_m = 10.0 * std::pow(3e4, u(rng));
    Probe p = probe_from_angles(params, "segment", v);
    if (p.segment.in_air) probes.push_back(std::move(p));
  }
  return probes;
}

std::string probes_csv(const std::vector<Probe>& probes) {
  std::ostringstream s;
  s << "probe,altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg,distance_m\n";
  char line[256];
  for (const Probe& p : probes) {
    std::snprintf(line, sizeof line, "%s,%.17g,%.17g,%.17g,%.17g,", p.kind.c_str(), p.altitude_m, p.view_zenith_deg,
                  p.sun_zenith_deg, p.azimuth_deg);
    s << line;
    if (p.distance_m >= 0.0) s << fmt("%.17g", p.distance_m);
    s << "\n";
  }
  return s.str();
}

namespace {

// The largest relative standard error (largest channel) of a Monte Carlo view the all-orders
// errors use.
constexpr double kMaxMonteCarloRelativeSe = 0.05;

// The state the series share: the probes, the references, the timing settings.
struct Sweep {
  const AtmosphereParams& params;
  const SweepOptions& o;
  SweepResult& result;
  std::vector<AirSegment> segs;          // the probes' segments
  std::vector<Rgb> reference;            // single scattering on the probes
  std::vector<AirSegment> mc_segs;       // the Monte Carlo's views the errors use (see kMaxMonteCarloRelativeSe)
  std::vector<Rgb> mc_reference;         // all orders on them
  std::vector<int> mc_index;             // each one's index in result.mc_view_angles
  double min_repeat_s = 0.02;

  Clock::time_point start = Clock::now();

  void log(const std::string& line) const {
    if (o.log) o.log(fmt("[%5.1f s] ", seconds_since(start)) + line);
  }
  // Times `method` with 1 and with all threads; checks both give the same bits.
  std::pair<Timing, double> time_both(const RayMethod& method, int repeats) {
    Timing one = time_method(segs, 1, repeats, min_repeat_s, method);
    const Timing all = time_method(segs, o.threads, repeats, min_repeat_s, method);
    if (!same_bits(one.results, all.results)) result.threads_agree = false;
    return {std::move(one), all.ns_per_ray};
  }
  SeriesPoint& add_direct(const std::string& method, const std::string& setting, const RayMethod& f) {
    auto [one, ns_all] = time_both(f, o.repeats);
    SeriesPoint p;
    p.series = p.method = method;
    p.setting = setting;
    p.multiple = "-";
    p.scattering = "single";
    p.format = "-";
    p.reference = "reference_single";
    p.ns_per_ray_1 = one.ns_per_ray;
    p.ns_per_ray_all = ns_all;
    p.error = radiance_errors(one.results, reference, &p.worst_row);
    result.points.push_back(p);
    return result.points.back();
  }
};

void measure_references(Sweep& s) {
  // Single scattering: the converged quadrature on every probe, timed once per thread count.
  s.log("bench: reference single scattering on " + std::to_string(s.segs.size()) + " probes");
  const RayMethod ref = [&](const AirSegment& seg) { return reference_single_scattering(s.params, seg); };
  auto [one, ns_all] = s.time_both(ref, 0);
  for (const auto& r : one.results) s.reference.push_back(r.radiance);
  SeriesPoint p;
  p.series = p.method = "reference";
  p.setting = "adaptive GK rel_tol 1e-10";
  p.multiple = p.format = p.reference = "-";
  p.scattering = "single";
  p.ns_per_ray_1 = one.ns_per_ray;
  p.ns_per_ray_all = ns_all;
  s.result.points.push_back(p);

  // All orders: the Monte Carlo on the multiple-scattering views (quick: every sixth).
  std::vector<ViewAngles> views = multiple_scattering_test_views(s.params);
  if (s.o.quick) {
    std::vector<ViewAngles> subset;
    for (size_t i = 0; i < views.size(); i += 6) subset.push_back(views[i]);
    views = subset;
  }
  MonteCarloOptions mc;
  mc.paths = s.o.mc_paths > 0 ? s.o.mc_paths : s.o.quick ? 4096 : 16384;
  mc.seed = 1;
  mc.threads = s.o.threads;
  s.log("bench: Monte Carlo reference on " + std::to_string(views.size()) + " views, " + std::to_string(mc.paths) +
        " paths each");
  const auto t0 = Clock::now();
  std::vector<double> relative_se;
  std::vector<AirSegment> segs;
  std::vector<Rgb> radiance;
  for (const ViewAngles& v : views) {
    const AirSegment seg = clip_to_atmosphere(v.ray(s.params), glm::dvec3(0.0), s.params.bottom_radius, s.params.top_radius);
    const MonteCarloEstimate e = monte_carlo_radiance(s.params, seg, mc);
    segs.push_back(seg);
    radiance.push_back(e.radiance);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
      if (e.radiance[c] > 0.0) worst = std::max(worst, e.standard_error[c] / e.radiance[c]);
    relative_se.push_back(worst);
  }
  // A view whose estimate is itself uncertain by more than kMaxMonteCarloRelativeSe (deep
  // twilight, where rare paths carry the light) would measure the Monte Carlo's noise, not the
  // table: the all-orders errors leave it out (and use every view if none is sure enough).
  for (size_t i = 0; i < views.size(); ++i)
    if (relative_se[i] <= kMaxMonteCarloRelativeSe) s.mc_index.push_back(int(i));
  if (s.mc_index.empty())
    for (size_t i = 0; i < views.size(); ++i) s.mc_index.push_back(int(i));
  for (int i : s.mc_index) {
    s.mc_segs.push_back(segs[i]);
    s.mc_reference.push_back(radiance[i]);
  }
  s.result.mc_used_views = int(s.mc_index.size());
  s.result.mc_view_angles = views;
  s.result.mc_relative_se = relative_se;
  s.result.mc_seconds = seconds_since(t0);
  s.result.mc_views = int(views.size());
  s.result.mc_paths = mc.paths;
  s.result.mc_median_relative_se = median(relative_se);
}

struct LutConfig {
  double factor;
  StorageFormat format;
  MultipleScattering mode;
};

// The bake-time record of each multiple mode's repeated bakes (default size, float32).
struct StageTimes {
  std::string mode;
  int orders = 0;
  std::vector<double> total, optical_depth, multiple, single, irradiance;
};

// A sky pass as an engine runs it: one camera, neighbouring pixels in scanline order, so the
// lookups share cache lines (the probes above miss the cache on most texels). 64 x 64 directions
// over the upper hemisphere from 1 m up, the sun 45 degrees from the zenith: the 4D table answers
// every ray. Through radiance_along, through LutSet::SkyPass (the camera's and the sun's parts
// once per pass, its set-up counted), and seed 30/20; one thread.
std::string sky_pass_table(const AtmosphereParams& params, const LutSet& luts, int repeats) {
  std::vector<ViewRay> rays;
  std::vector<AirSegment> segs;
  for (int row = 0; row < 64; ++row)
    for (int col = 0; col < 64; ++col) {
      const double zenith = (row + 0.5) / 64.0 * 0.5 * std::numbers::pi, azimuth = (col + 0.5) / 64.0 * 2.0 * std::numbers::pi;
      rays.push_back(view_ray_from_angles(params.bottom_radius, 1.0, zenith, std::numbers::pi / 4.0, azimuth, -1.0));
      segs.push_back(clip_to_atmosphere(rays.back(), glm::dvec3(0.0), params.bottom_radius, params.top_radius));
    }
  std::vector<Rgb> reference;
  for (const AirSegment& seg : segs) reference.push_back(reference_single_scattering(params, seg).radiance);
  std::ostringstream md;
  md << "\n## Sky pass: " << segs.size() << " neighbouring pixels of one camera (1 m up, sun 45 deg from the zenith), "
     << "single scattering, one thread, median of " << repeats << "\n\n"
     << "| method | ns / ray | p50 | p99 | max | non-finite |\n|---|---|---|---|---|---|\n";
  // `pass` runs the whole pass (set-up included) into results.
  auto row = [&](const char* name, const std::function<void(std::vector<RadianceTransmittance>&)>& pass) {
    std::vector<RadianceTransmittance> results(segs.size());
    std::vector<double> ns;
    pass(results);  // warm-up
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = Clock::now();
      pass(results);
      ns.push_back(seconds_since(t0) * 1e9 / double(segs.size()));
    }
    const ErrorSummary e = radiance_errors(results, reference);
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.0f | %.2e | %.2e | %.2e | %zu |\n", name, median(ns), e.p50, e.p99, e.max,
                  e.non_finite);
    md << line;
  };
  row("lut (radiance_along)", [&](auto& out) {
    for (size_t i = 0; i < segs.size(); ++i) out[i] = luts.radiance_along(segs[i], false);
  });
  row("lut (LutSet::SkyPass)", [&](auto& out) {
    const LutSet::SkyPass pass = luts.sky_pass(rays[0].origin, rays[0].sun_direction);
    for (size_t i = 0; i < rays.size(); ++i) out[i] = pass.radiance(rays[i].direction, false);
  });
  row("seed 30/20", [&](auto& out) {
    for (size_t i = 0; i < segs.size(); ++i) out[i] = seed_single_scattering(params, segs[i], {30, 20});
  });
  return md.str();
}

void measure_lut(Sweep& s, const LutConfig& c, std::vector<StageTimes>& stages) {
  AtmosphereParams p = s.params;
  p.luts = scaled_sizes(p.luts, c.factor);
  p.luts.format = c.format;
  p.scene.multiple_scattering = c.mode;
  // exact: 4 orders (quick: 2, a third of the bake; its orders' table is the bake's main cost).
  if (c.mode == MultipleScattering::exact) p.scene.orders = s.o.quick ? 2 : 4;
  const std::string mode = c.mode == MultipleScattering::exact ? "exact" + std::to_string(p.scene.orders) : name_of(c.mode);
  const std::string format = c.format == StorageFormat::float16 ? "float16" : "float32";
  s.log("bench: lut " + mode + " " + format + " x" + fmt("%g", c.factor));
  // The default-size float32 bake of each mode is repeated for the stage table (exact's, a
  // minute or more, once).
  const bool staged = c.factor == 1.0 && c.format == StorageFormat::float32;
  const int bakes = staged && c.mode != MultipleScattering::exact ? s.o.bake_repeats : 1;
  StageTimes st;
  st.mode = mode;
  std::optional<LutSet> luts;
  for (int k = 0; k < bakes; ++k) {
    luts.reset();
    const auto t0 = Clock::now();
    luts.emplace(bake(p, BakeOptions{s.o.threads, {}}));
    st.total.push_back(seconds_since(t0));
    const BakeRecord& r = luts->record();
    st.optical_depth.push_back(r.optical_depth_seconds);
    st.multiple.push_back(r.multiple_seconds);
    st.single.push_back(r.single_seconds);
    st.irradiance.push_back(r.irradiance_seconds);
    st.orders = r.orders;
  }
  if (staged) stages.push_back(st);

  SeriesPoint point;
  point.series = "lut " + format;
  point.method = "lut";
  point.setting = "x" + fmt("%g", c.factor);
  point.multiple = mode;
  point.format = format;
  point.bake_s = median(st.total);
  point.table_bytes = stored_bytes(*luts, c.format);
  const auto& l = p.luts;
  point.sizes = std::to_string(l.scattering_nu) + "x" + std::to_string(l.scattering_mu_s) + "x" +
                std::to_string(l.scattering_mu) + "x" + std::to_string(l.scattering_r) + ", od " +
                std::to_string(l.transmittance_mu) + "x" + std::to_string(l.transmittance_r);
  if (c.factor == 1.0 && c.format == StorageFormat::float32 && c.mode == MultipleScattering::fast) {
    // Where its time goes: the rays the 4D table answers, and those it integrates directly.
    std::vector<AirSegment> table, direct;
    for (const AirSegment& seg : s.segs) (luts->uses_direct_single(seg) ? direct : table).push_back(seg);
    s.result.lut_direct_probes = int(direct.size());
    const RayMethod f = [&](const AirSegment& seg) { return luts->radiance_along(seg, false); };
    if (!table.empty()) s.result.lut_table_ns = time_method(table, 1, s.o.repeats, s.min_repeat_s, f).ns_per_ray;
    if (!direct.empty()) s.result.lut_direct_ns = time_method(direct, 1, s.o.repeats, s.min_repeat_s, f).ns_per_ray;
    s.result.sky_pass_md = sky_pass_table(p, *luts, std::max(s.o.repeats, 3));
  }
  for (bool all_orders : {false, true}) {
    const RayMethod f = [&](const AirSegment& seg) { return luts->radiance_along(seg, all_orders); };
    auto [one, ns_all] = s.time_both(f, s.o.repeats);
    SeriesPoint q = point;
    q.ns_per_ray_1 = one.ns_per_ray;
    q.ns_per_ray_all = ns_all;
    if (!all_orders) {
      q.scattering = "single";
      q.reference = "reference_single";
      q.error = radiance_errors(one.results, s.reference, &q.worst_row);
    } else {
      // Timed on the probes like every row; the error on the Monte Carlo's views.
      q.scattering = "all";
      q.reference = "monte_carlo";
      std::vector<RadianceTransmittance> values(s.mc_segs.size());
      for (size_t i = 0; i < values.size(); ++i) values[i] = luts->radiance_along(s.mc_segs[i], true);
      q.error = radiance_errors(values, s.mc_reference, &q.worst_row);
      if (q.worst_row >= 0) q.worst_row = s.mc_index[q.worst_row];
    }
    s.result.points.push_back(q);
  }
}

std::string bake_tables(const AtmosphereParams& params, const SweepOptions& o, const std::vector<StageTimes>& stages) {
  std::ostringstream md;
  const int od_repeats = o.quick ? 3 : std::max(o.repeats, 5);
  md << "## Optical-depth LUT bake (median of " << od_repeats << ")\n\n"
     << "| size (mu x r) | threads | bake ms | speed-up |\n|---|---|---|---|\n";
  for (double factor : {0.5, 1.0}) {
    AtmosphereParams p = params;
    p.luts = scaled_sizes(p.luts, factor);
    double one_thread_ms = 0.0;
    for (int threads : {1, o.threads}) {
      std::vector<double> ms;
      for (int k = 0; k < od_repeats; ++k) {
        const auto t0 = Clock::now();
        const OpticalDepthLut lut = bake_optical_depth_lut(p, BakeOptions{threads, {}});
        ms.push_back(seconds_since(t0) * 1e3);
      }
      if (threads == 1) one_thread_ms = median(ms);
      char line[160];
      std::snprintf(line, sizeof line, "| %d x %d | %d | %.1f | %.2f |\n", p.luts.transmittance_mu,
                    p.luts.transmittance_r, threads, median(ms), one_thread_ms / median(ms));
      md << line;
      if (o.threads == 1) break;
    }
  }
  md << "\n## In-scatter bake, default sizes, float32, " << o.threads << " threads (median of the bakes)\n\n"
     << "| multiple scattering | orders | bakes | total s | optical depth s | multiple s | 4D table s | irradiance s |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const StageTimes& st : stages) {
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %s | %zu | %.2f | %.2f | %.2f | %.2f | %.2f |\n", st.mode.c_str(),
                  st.orders == 0 ? "transfer" : std::to_string(st.orders).c_str(), st.total.size(), median(st.total),
                  median(st.optical_depth), median(st.multiple), median(st.single), median(st.irradiance));
    md << line;
  }
  return md.str();
}

}  // namespace

namespace {
double load_average() {
  double load[1];
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}
}  // namespace

SweepResult run_sweep(const AtmosphereParams& params, const SweepOptions& o) {
  SweepResult result;
  // Other work on the machine slows every timing alike (and the 2-thread ones most): the report
  // states the load it ran under.
  result.load_average_start = load_average();
  Sweep s{params, o, result, {}, {}, {}, {}, {}, o.quick ? 0.005 : 0.02};
  result.probes = bench_probes(params, o.rays);
  for (const Probe& p : result.probes) s.segs.push_back(p.segment);
  measure_references(s);

  for (const SeedSamples samples : {SeedSamples{8, 4}, SeedSamples{15, 10}, SeedSamples{30, 20}, SeedSamples{60, 40},
                                    SeedSamples{120, 80}})
    s.add_direct("seed", std::to_string(samples.in_scatter) + "/" + std::to_string(samples.optical_depth),
                 [&, samples](const AirSegment& seg) { return seed_single_scattering(params, seg, samples); });

  // raymarch reads only the optical-depth table: its bake is the method's table.
  const auto t0 = Clock::now();
  const LutSet od_only(params, bake_optical_depth_lut(params, BakeOptions{o.threads, {}}));
  const double od_bake_s = seconds_since(t0);
  for (int n : {8, 16, 32, 64, 128, 256}) {
    SeriesPoint& p = s.add_direct("raymarch", std::to_string(n),
                                  [&, n](const AirSegment& seg) { return raymarch_single_scattering(od_only, seg, n); });
    p.bake_s = od_bake_s;
    p.table_bytes = od_only.optical_depth().texels().size() * 4;
  }

  using MS = MultipleScattering;
  using SF = StorageFormat;
  std::vector<LutConfig> configs;
  const std::vector<double> factors = o.quick ? std::vector<double>{0.5, 1.0} : std::vector<double>{0.5, 1.0, 2.0};
  for (double f : factors)
    for (SF format : {SF::float32, SF::float16}) configs.push_back({f, format, MS::fast});
  // The other modes at the default size; float16 shown by fast at every size (and none), not by
  // exact, whose bake is the longest by far.
  configs.push_back({1.0, SF::float32, MS::none});
  if (!o.quick) configs.push_back({1.0, SF::float16, MS::none});
  configs.push_back({1.0, SF::float32, MS::exact});
  std::vector<StageTimes> stages;
  for (const LutConfig& c : configs) measure_lut(s, c, stages);
  // The stage table in the modes' order.
  std::sort(stages.begin(), stages.end(), [](const StageTimes& a, const StageTimes& b) {
    auto rank = [](const std::string& m) { return m == "none" ? 0 : m == "fast" ? 1 : 2; };  // exact last
    return rank(a.mode) < rank(b.mode);
  });
  result.bake_tables_md = bake_tables(params, o, stages);
  mark_pareto(result.points);
  result.load_average_end = load_average();
  return result;
}

}  // namespace atmolut::cli
