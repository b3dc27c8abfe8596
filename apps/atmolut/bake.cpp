// `atmolut bake`: bake, self-check the transmittance, write the set and say what it cost.
#include <chrono>
#include <cstdio>
#include <optional>
#include <ostream>

#include <atmolut/accuracy.h>
#include <atmolut/exr.h>
#include <atmolut/names.h>
#include <atmolut/lut_set.h>
#include <atmolut/size_search.h>

#include "commands.h"

namespace atmolut::cli {

namespace {

// The search's line: the sizes it chose, their bytes against the given sizes', the p99 and the bakes.
void print_search(const SizeSearchResult& r, std::ostream& out) {
  const LutSizes& z = r.sizes;
  char line[512];
  std::snprintf(line, sizeof line,
                "size search for max_error %.3g %%: optical depth %d x %d (mu, r), scattering %dx%dx%dx%d (nu, mu_s, "
                "mu, r); %.1f MB (the given sizes: %.1f MB); single-scattering radiance p99 %.3g %% (worst part %.3g %%) on %d "
                "probe views; %d bakes in %.1f s\n",
                100.0 * r.max_error, z.transmittance_mu, z.transmittance_r, z.scattering_nu, z.scattering_mu_s,
                z.scattering_mu, z.scattering_r, double(r.bytes) / 1e6, double(r.default_bytes) / 1e6, 100.0 * r.plain_p99,
                100.0 * r.p99, r.probe_views,
                r.bakes, r.seconds);
  out << line;
  int k = 0;
  for (const SizeSearchStep& step : r.steps) {
    const LutSizes& t = step.sizes;
    std::snprintf(line, sizeof line, "  bake %d (%s): %d x %d, %dx%dx%dx%d, %.1f MB: p99 worst part %.3g %%\n", ++k,
                  step.role.c_str(), t.transmittance_mu, t.transmittance_r, t.scattering_nu, t.scattering_mu_s,
                  t.scattering_mu, t.scattering_r, double(step.bytes) / 1e6, 100.0 * step.p99);
    out << line;
  }
}

}  // namespace

void run_bake(const AtmosphereParams& given, const BakeCommandOptions& options, std::ostream& out) {
  check_lut_set_folder(options.out_dir);  // before the bake's seconds, not after them
  const LutSetFolderLock lock(options.out_dir);  // a second bake into the folder fails at once
  const auto t0 = std::chrono::steady_clock::now();
  AtmosphereParams params = given;
  if (options.max_error > 0.0) params.scene.max_error = options.max_error;
  BakeReport report;
  std::optional<LutSet> baked;
  if (params.scene.max_error > 0.0) {
    SizeSearchOptions search;
    search.max_error = params.scene.max_error;
    search.bake = BakeOptions{options.threads, options.progress};
    SizeSearchResult r = bake_to_error_budget(params, search);
    print_search(r, out);
    params = r.luts->params();
    report.size_search = {r.max_error, r.plain_p99, r.p99, r.probe_views, r.bakes, r.seconds, r.bytes, r.default_bytes};
    baked = std::move(r.luts);
  } else {
    baked = bake(params, BakeOptions{options.threads, options.progress});
  }
  const LutSet& luts = *baked;
  // Each table's time is in the bake's record, which the manifest lists; the report's
  // optical-depth override is for a table baked apart, so the whole bake's time stays here.
  const double total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.check_rays > 0) {
    const ErrorSummary e = measure_transmittance_error(luts, optical_depth_test_rays(params, options.check_rays, 1));
    report.transmittance_error_p50 = e.p50;
    report.transmittance_error_p99 = e.p99;
    report.transmittance_error_max = e.max;
    report.error_rays = static_cast<int>(e.count);
  }
  write_lut_set(luts, options.out_dir, report);
  const BakeRecord& rec = luts.record();
  char line[512];
  std::snprintf(line, sizeof line, "baked %s in %.2f s: optical depth %d x %d (%zu channels) %.2f s",
                options.out_dir.c_str(), total_seconds, params.luts.transmittance_mu, params.luts.transmittance_r,
                luts.optical_depth().channels().size(), rec.optical_depth_seconds);
  out << line;
  if (luts.scattering()) {
    const ScatteringSizes& z = luts.scattering()->sizes();
    std::snprintf(line, sizeof line, "; scattering %dx%dx%dx%d (nu, mu_s, mu, r) %.2f s; multiple scattering %s", z.nu,
                  z.mu_s, z.mu, z.r, rec.single_seconds, name_of(rec.multiple_scattering));
    out << line;
    if (rec.multiple_scattering == MultipleScattering::exact) out << " (" << rec.orders << " orders)";
    if (luts.multiple()) {
      const ScatteringSizes& m = luts.multiple()->sizes();
      std::snprintf(line, sizeof line, ", table %dx%dx%dx%d", m.nu, m.mu_s, m.mu, m.r);
      out << line;
    }
    std::snprintf(line, sizeof line, " %.2f s; irradiance %.2f s", rec.multiple_seconds, rec.irradiance_seconds);
    out << line;
  }
  if (report.error_rays > 0) {
    std::snprintf(line, sizeof line, "; transmittance error on %d rays: p50 %.2e p99 %.2e max %.2e", report.error_rays,
                  report.transmittance_error_p50, report.transmittance_error_p99, report.transmittance_error_max);
    out << line;
  }
  out << "\n";
}

}  // namespace atmolut::cli
