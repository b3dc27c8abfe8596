// `atmolut bake`: bake, self-check the transmittance, write the set and say what it cost.
#include <chrono>
#include <cstdio>
#include <ostream>

#include <atmolut/accuracy.h>
#include <atmolut/exr.h>
#include <atmolut/names.h>
#include <atmolut/lut_set.h>

#include "commands.h"

namespace atmolut::cli {

void run_bake(const AtmosphereParams& params, const BakeCommandOptions& options, std::ostream& out) {
  check_lut_set_folder(options.out_dir);  // before the bake's seconds, not after them
  const auto t0 = std::chrono::steady_clock::now();
  const LutSet luts = bake(params, BakeOptions{options.threads, options.progress});
  // Each table's time is in the bake's record, which the manifest lists; the report's
  // optical-depth override is for a table baked apart, so the whole bake's time stays here.
  const double total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BakeReport report;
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
