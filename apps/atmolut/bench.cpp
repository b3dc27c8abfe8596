#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <numbers>
#include <ostream>
#include <random>
#include <sstream>
#include <vector>

#include <atmolut/accuracy.h>
#include <atmolut/error.h>
#include <atmolut/names.h>
#include <atmolut/methods.h>

#include "commands.h"

namespace atmolut::cli {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// View rays as `query` takes them: cameras biased to low altitudes, any view direction, suns
// from the zenith to below the horizon, a quarter of the rays cut to a segment.
std::vector<AirSegment> bench_rays(const AtmosphereParams& p, int count) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double deg = std::numbers::pi / 180.0;
  std::vector<AirSegment> rays;
  while (static_cast<int>(rays.size()) < count) {
    const double a = u(rng);
    const double altitude = p.thickness() * a * a;
    const double view = std::acos(2.0 * u(rng) - 1.0);
    const double sun = (95.0 * u(rng)) * deg;
    const double distance = rays.size() % 4 == 1 ? std::exp(u(rng) * std::log(1e6)) : -1.0;
    const ViewRay ray = view_ray_from_angles(p.bottom_radius, altitude, view, sun, 2.0 * std::numbers::pi * u(rng), distance);
    const AirSegment seg = clip_to_atmosphere(ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
    if (seg.in_air) rays.push_back(seg);
  }
  return rays;
}

}  // namespace

void run_bench(const AtmosphereParams& params, const BenchOptions& o, std::ostream& out) {
  if (o.rays < 10 || o.repeats < 1) throw Error("bench: --rays must be >= 10 and --repeats >= 1");
  std::ostringstream report;
  char line[512];

  // ---- bake time of the optical-depth LUT, 256 x 64 and the default size, 1 and 2 threads
  report << "## Optical-depth LUT bake (median of " << std::max(o.repeats, 5) << ")\n\n"
         << "| size (mu x r) | threads | bake ms | speed-up |\n|---|---|---|---|\n";
  for (auto [nmu, nr] : {std::pair{256, 64}, std::pair{params.luts.transmittance_mu, params.luts.transmittance_r}}) {
    AtmosphereParams p = params;
    p.luts.transmittance_mu = nmu;
    p.luts.transmittance_r = nr;
    double one_thread = 0.0;
    for (int threads : {1, 2}) {
      std::vector<double> times;
      for (int k = 0; k < std::max(o.repeats, 5); ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const OpticalDepthLut lut = bake_optical_depth_lut(p, BakeOptions{threads, {}});
        times.push_back(seconds_since(t0) * 1e3);
      }
      const double ms = median(times);
      if (threads == 1) one_thread = ms;
      std::snprintf(line, sizeof line, "| %d x %d | %d | %.1f | %.2f |\n", nmu, nr, threads, ms, one_thread / ms);
      report << line;
    }
  }

  // ---- in-scatter bakes: each multiple-scattering mode, 2 threads, stages from the bake record
  report << "\n## In-scatter bake, 2 threads (median of " << o.repeats << ")\n\n"
         << "| multiple scattering | orders | total s | optical depth s | multiple s | 4D table s | irradiance s |\n"
         << "|---|---|---|---|---|---|---|\n";
  for (MultipleScattering mode : {MultipleScattering::none, MultipleScattering::fast, MultipleScattering::exact}) {
    AtmosphereParams p = params;
    p.scene.multiple_scattering = mode;
    if (mode == MultipleScattering::exact) p.scene.orders = 4;
    std::vector<double> total, od_s, ms_s, single_s, irr_s;
    int orders = 1;
    std::string name;
    for (int k = 0; k < o.repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const LutSet l = bake(p, BakeOptions{2, {}});
      total.push_back(seconds_since(t0));
      od_s.push_back(l.record().optical_depth_seconds);
      ms_s.push_back(l.record().multiple_seconds);
      single_s.push_back(l.record().single_seconds);
      irr_s.push_back(l.record().irradiance_seconds);
      orders = l.record().orders;
      name = name_of(l.record().multiple_scattering);
    }
    std::snprintf(line, sizeof line, "| %s | %s | %.2f | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(),
                  orders == 0 ? "transfer" : std::to_string(orders).c_str(), median(total), median(od_s), median(ms_s),
                  median(single_s), median(irr_s));
    report << line;
  }

  // ---- speed versus error, one thread, all methods on the same rays in one run
  const std::vector<AirSegment> rays = bench_rays(params, o.rays);
  AtmosphereParams single_params = params;
  single_params.scene.multiple_scattering = MultipleScattering::none;
  const LutSet luts = bake(single_params);
  const ErrorSummary od = measure_transmittance_error(luts, optical_depth_test_rays(params, 4000, 7));
  std::vector<RadianceTransmittance> reference(rays.size());
  std::vector<double> ref_times;
  for (int k = 0; k < o.repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < rays.size(); ++i) reference[i] = reference_single_scattering(params, rays[i]);
    ref_times.push_back(seconds_since(t0) / static_cast<double>(rays.size()));
  }
  std::vector<Rgb> ref_radiance;
  for (const auto& r : reference) ref_radiance.push_back(r.radiance);
  const Rgb p90 = radiance_p90(ref_radiance);

  report << "\n## Single scattering: time per ray and error against the reference\n\n"
         << rays.size() << " view rays (cameras from the ground to the top, any view, sun zenith 0-95 deg, "
         << "a quarter cut to segments of 1 m - 1000 km); one thread; time = median of " << o.repeats
         << " runs.\nErrors are docs/accuracy.md's measures (radiance relative to max(L_ref, 1e-3 P90)).\n\n"
         << "| method | samples | ns / ray | radiance p50 | p99 | max | transmittance p50 | p99 | max | non-finite |\n"
         << "|---|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const std::string& samples,
                 const std::function<RadianceTransmittance(const AirSegment&)>& method) {
    std::vector<RadianceTransmittance> results(rays.size());
    std::vector<double> times;
    for (int k = 0; k < o.repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t i = 0; i < rays.size(); ++i) results[i] = method(rays[i]);
      times.push_back(seconds_since(t0) / static_cast<double>(rays.size()));
    }
    std::vector<double> radiance_errors, transmittance_errors;
    for (size_t i = 0; i < rays.size(); ++i) {
      radiance_errors.push_back(radiance_error(results[i].radiance, reference[i].radiance, p90));
      transmittance_errors.push_back(transmittance_error(results[i].transmittance, reference[i].transmittance));
    }
    const ErrorSummary re = summarize_errors(radiance_errors), te = summarize_errors(transmittance_errors);
    std::snprintf(line, sizeof line, "| %s | %s | %.0f | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %zu |\n",
                  name.c_str(), samples.c_str(), median(times) * 1e9, re.p50, re.p99, re.max, te.p50, te.p99,
                  te.max, re.non_finite + te.non_finite);
    report << line;
  };
  row("lut", "4D table + direct twilight/segments", [&](const AirSegment& s) { return luts.radiance_along(s); });
  {
    // The table alone: the subset of whole rays the 4D table answers (outside the twilight
    // band), against the other methods on the same subset.
    std::vector<size_t> subset;
    for (size_t i = 0; i < rays.size(); ++i)
      if (!luts.uses_direct_single(rays[i])) subset.push_back(i);
    std::vector<RadianceTransmittance> results(subset.size());
    std::vector<double> times;
    for (int k = 0; k < std::max(o.repeats, 3); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      for (size_t j = 0; j < subset.size(); ++j) results[j] = luts.radiance_along(rays[subset[j]]);
      times.push_back(seconds_since(t0) / static_cast<double>(std::max<size_t>(subset.size(), 1)));
    }
    std::vector<double> radiance_errors, transmittance_errors;
    for (size_t j = 0; j < subset.size(); ++j) {
      radiance_errors.push_back(radiance_error(results[j].radiance, reference[subset[j]].radiance, p90));
      transmittance_errors.push_back(transmittance_error(results[j].transmittance, reference[subset[j]].transmittance));
    }
    const ErrorSummary re = summarize_errors(radiance_errors), te = summarize_errors(transmittance_errors);
    std::snprintf(line, sizeof line, "| lut (table only: %zu whole rays, sun >= 6 deg up) | 16 texels + transmittance | %.0f | %.2e | %.2e | %.2e | %.2e | %.2e | %.2e | %zu |\n",
                  subset.size(), median(times) * 1e9, re.p50, re.p99, re.max, te.p50, te.p99, te.max,
                  re.non_finite + te.non_finite);
    report << line;
  }
  row("seed", "30/20", [&](const AirSegment& s) { return seed_single_scattering(params, s, {30, 20}); });
  row("seed", "120/80", [&](const AirSegment& s) { return seed_single_scattering(params, s, {120, 80}); });
  for (int n : {8, 16, 30, 64, 128, 256})
    row("raymarch", std::to_string(n), [&](const AirSegment& s) { return raymarch_single_scattering(luts, s, n); });
  std::snprintf(line, sizeof line, "| reference | adaptive, rel_tol 1e-10 | %.0f | 0 | 0 | 0 | 0 | 0 | 0 | 0 |\n",
                median(ref_times) * 1e9);
  report << line;
  {
    // A sky pass as an engine runs it: one camera, neighbouring pixels in scanline order, so the
    // lookups share cache lines (the random rays above miss the cache on most of the 16 texels).
    // A 64 x 64 grid over the upper hemisphere (zenith angle by row, azimuth by column) from 1 m
    // up, the sun 45 degrees from the zenith; the table answers every ray.
    std::vector<ViewRay> sky_rays;
    std::vector<AirSegment> sky;
    for (int row_i = 0; row_i < 64; ++row_i)
      for (int col = 0; col < 64; ++col) {
        const double zenith = (row_i + 0.5) / 64.0 * 0.5 * std::numbers::pi;
        const double azimuth = (col + 0.5) / 64.0 * 2.0 * std::numbers::pi;
        sky_rays.push_back(view_ray_from_angles(params.bottom_radius, 1.0, zenith, std::numbers::pi / 4.0, azimuth, -1.0));
        sky.push_back(clip_to_atmosphere(sky_rays.back(), glm::dvec3(0.0), params.bottom_radius, params.top_radius));
      }
    std::vector<RadianceTransmittance> sky_ref(sky.size());
    std::vector<Rgb> sky_ref_radiance;
    for (size_t i = 0; i < sky.size(); ++i) {
      sky_ref[i] = reference_single_scattering(params, sky[i]);
      sky_ref_radiance.push_back(sky_ref[i].radiance);
    }
    const Rgb sky_p90 = radiance_p90(sky_ref_radiance);
    report << "\n## Sky pass: " << sky.size() << " neighbouring pixels of one camera (1 m up, sun 45 deg from the zenith), one thread, median of "
           << std::max(o.repeats, 3) << "\n\n| method | samples | ns / ray | radiance p50 | p99 | max | non-finite |\n|---|---|---|---|---|---|---|\n";
    // `pass` sets up the pass (its time is counted, spread over the pixels) and gives pixel i's ray.
    using Pixel = std::function<RadianceTransmittance(size_t)>;
    auto sky_row = [&](const std::string& name, const std::string& samples, const std::function<Pixel()>& pass) {
      std::vector<RadianceTransmittance> results(sky.size());
      std::vector<double> times;
      for (int k = 0; k < std::max(o.repeats, 3); ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const Pixel pixel = pass();
        for (size_t i = 0; i < sky.size(); ++i) results[i] = pixel(i);
        times.push_back(seconds_since(t0) / static_cast<double>(sky.size()));
      }
      std::vector<double> errors;
      for (size_t i = 0; i < sky.size(); ++i) errors.push_back(radiance_error(results[i].radiance, sky_ref[i].radiance, sky_p90));
      const ErrorSummary e = summarize_errors(errors);
      std::snprintf(line, sizeof line, "| %s | %s | %.0f | %.2e | %.2e | %.2e | %zu |\n", name.c_str(), samples.c_str(),
                    median(times) * 1e9, e.p50, e.p99, e.max, e.non_finite);
      report << line;
    };
    sky_row("lut", "16 texels + transmittance", [&] { return Pixel([&](size_t i) { return luts.radiance_along(sky[i]); }); });
    // The same table through LutSet::SkyPass: the camera's and the sun's parts once per pass.
    sky_row("lut, SkyPass", "4 texels (slice) + transmittance", [&] {
      auto pass = std::make_shared<LutSet::SkyPass>(luts.sky_pass(sky_rays[0].origin, sky_rays[0].sun_direction));
      return Pixel([&, pass](size_t i) { return pass->radiance(sky_rays[i].direction); });
    });
    sky_row("seed", "30/20", [&] { return Pixel([&](size_t i) { return seed_single_scattering(params, sky[i], {30, 20}); }); });
  }
  std::snprintf(line, sizeof line,
                "\nOptical-depth LUT (%d x %d, log-bilinear) transmittance error on %zu test rays: p50 %.2e, "
                "p99 %.2e, max %.2e, non-finite %zu.\n",
                params.luts.transmittance_mu, params.luts.transmittance_r, od.count, od.p50, od.p99, od.max,
                od.non_finite);
  report << line;
  out << report.str();
  if (o.out_path) {
    std::ofstream f(*o.out_path);
    if (!(f << report.str())) throw Error(*o.out_path + ": cannot write the report");
  }
}

}  // namespace atmolut::cli
