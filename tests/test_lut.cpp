// The optical-depth LUT against the reference integrator on 10,000+ rays per preset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <atmolut/accuracy.h>
#include <atmolut/error.h>
#include <atmolut/lut_set.h>
#include <atmolut/parametrization.h>
#include <atmolut/reference.h>

#include "hard_cases.h"

using namespace atmolut;

namespace {

// The hard cases (docs/physics.md, section 8) as (r, mu, d) segments.
std::vector<RadialRay> hard_radial_rays(const AtmosphereParams& p) {
  std::vector<RadialRay> rays;
  for (const auto& c : test::hard_cases(p)) {
    const AirSegment s = clip_to_atmosphere(c.ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
    if (s.in_air) rays.push_back({s.r, s.mu, s.length, s.ray_hits_ground});
  }
  return rays;
}

struct PresetBound {
  const char* name;
  double p99, max;  // set just above what was measured (docs/accuracy.md section 4)
};
// GetParam() as the preset, not as raw bytes.
void PrintTo(const PresetBound& b, std::ostream* os) { *os << b.name; }

}  // namespace

class OpticalDepthAccuracy : public ::testing::TestWithParam<PresetBound> {};

TEST_P(OpticalDepthAccuracy, TransmittanceAgainstReference) {
  const PresetBound bound = GetParam();
  const AtmosphereParams p = preset(bound.name);
  const LutSet luts(p, bake_optical_depth_lut(p));  // the optical-depth table alone
  std::vector<RadialRay> rays = optical_depth_test_rays(p, 10000, 12345);
  const std::vector<RadialRay> hard = hard_radial_rays(p);
  rays.insert(rays.end(), hard.begin(), hard.end());
  const ErrorSummary e = measure_transmittance_error(luts, rays);
  std::printf("%s: %zu rays, transmittance error p50 %.3e p99 %.3e max %.3e\n", bound.name, e.count, e.p50, e.p99, e.max);
  EXPECT_EQ(e.non_finite, 0u);
  EXPECT_LE(e.p99, bound.p99);
  EXPECT_LE(e.max, bound.max);
  // The targets (docs/accuracy.md section 4): p99 <= 0.1 %, max <= 0.5 %.
  EXPECT_LE(e.p99, 1e-3);
  EXPECT_LE(e.max, 5e-3);
  // Every value is a transmittance.
  for (const RadialRay& r : rays) {
    const Rgb t = luts.transmittance_along(r.r, r.mu, r.d, r.ray_hits_ground);
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(t[c] >= 0.0 && t[c] <= 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, OpticalDepthAccuracy,
                         ::testing::Values(PresetBound{"earth", 2e-4, 5e-4}, PresetBound{"seed", 7e-4, 2e-3},
                                           PresetBound{"mars", 4e-4, 1e-3}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(OpticalDepthAccuracy, TransmittanceToSunDiskAgainstReference) {
  for (const char* name : {"earth", "seed", "mars"}) {
    const AtmosphereParams p = preset(name);
    const LutSet luts(p, bake_optical_depth_lut(p));  // the optical-depth table alone
    std::vector<double> errors;
    for (double alt01 : {0.0, 0.001, 0.05, 0.3, 1.0}) {
      const double r = p.bottom_radius + alt01 * p.thickness();
      const double muh = horizon_mu(r, p.bottom_radius);
      const double horizon_zenith = std::acos(muh);
      for (double offset : {-0.5, -0.02, -0.01, -0.005, -0.002, 0.0, 0.002, 0.004, 0.006, 0.02}) {
        const double mu_s = std::cos(horizon_zenith + offset);
        const Rgb lut = luts.transmittance_to_sun(r, mu_s);
        const Rgb ref = reference_transmittance_to_sun(p, r, mu_s);
        errors.push_back(transmittance_error(lut, ref));
        for (int c = 0; c < 3; ++c) ASSERT_TRUE(lut[c] >= 0.0 && lut[c] <= 1.0);
      }
    }
    const ErrorSummary e = summarize_errors(errors);
    std::printf("%s: sun-disk transmittance error p50 %.3e max %.3e\n", name, e.p50, e.max);
    EXPECT_LE(e.max, 6e-4) << name;  // measured: earth 4.4e-4, mars 4.5e-4, seed 6e-5
  }
}
