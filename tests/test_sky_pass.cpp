// LutSet::SkyPass against LutSet::sky (unit tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <atmolut/geometry.h>
#include <atmolut/lut_set.h>
#include <atmolut/parametrization.h>

using namespace atmolut;

// LutSet::SkyPass takes each 4D table's (mu, nu) slice at the camera's radius and sun once. Every
// direction must give sky()'s radiance within float rounding (the same log-space blend, summed in
// another order) and its transmittance exactly (the same lookups): fast and exact sets, a camera
// range that clamps the camera's radius, cameras below the ground, at the top and in space, suns
// from high to twilight (which takes sky()'s own path), directions through the horizon.
TEST(SkyPass, EqualsSkyWithinFloatRounding) {
  AtmosphereParams base = preset("earth");
  base.luts.transmittance_mu = 64;
  base.luts.transmittance_r = 32;
  base.luts.scattering_nu = 4;
  base.luts.scattering_mu_s = 8;
  base.luts.scattering_mu = 32;
  base.luts.scattering_r = 8;
  base.luts.irradiance_mu_s = 16;
  base.luts.irradiance_r = 4;
  std::vector<AtmosphereParams> sets(3, base);
  sets[1].scene.multiple_scattering = MultipleScattering::exact;
  sets[1].scene.orders = 2;
  sets[2].scene.camera_altitude_max_m = 2000.0;  // cameras above it read the table at 2 km
  const double deg = std::numbers::pi / 180.0;
  int compared = 0, differing = 0;
  double worst = 0.0;  // largest relative difference of the radiance
  for (const AtmosphereParams& p : sets) {
    const LutSet luts = bake(p);
    for (double alt : {-5.0, 0.0, 1500.0, 1e4, p.thickness() - 1.0, p.thickness(), 1e6})
      for (double sun_zenith : {20.0, 80.0, 88.0, 95.0}) {
        const glm::dvec3 camera(0.0, 0.0, p.bottom_radius + alt), sun(std::sin(sun_zenith * deg), 0.0, std::cos(sun_zenith * deg));
        const LutSet::SkyPass pass = luts.sky_pass(camera, sun);
        const double r = std::clamp(p.bottom_radius + alt, p.bottom_radius, p.top_radius);
        const double mu_h = horizon_mu(r, p.bottom_radius);
        std::vector<double> mus = {1.0, 0.7, 0.2, 0.02, 0.0, -0.3, -1.0};
        for (double dm : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) mus.push_back(mu_h + dm);
        for (double mu : mus)
          for (int k = 0; k < 8; ++k) {
            const double phi = 2.0 * std::numbers::pi * (k + 0.25) / 8.0, s = std::sqrt(std::max(0.0, 1.0 - mu * mu));
            const glm::dvec3 dir(s * std::cos(phi), s * std::sin(phi), mu);
            const RadianceTransmittance a = luts.sky(ViewRay{camera, dir, sun, -1.0}), b = pass.radiance(dir);
            const RadianceTransmittance a1 = luts.sky(ViewRay{camera, dir, sun, -1.0}, glm::dvec3(0.0), false),
                                        b1 = pass.radiance(dir, false);
            for (int c = 0; c < 3; ++c) {
              EXPECT_EQ(a.transmittance[c], b.transmittance[c]) << alt << " " << sun_zenith << " " << mu;
              EXPECT_NEAR(b.radiance[c], a.radiance[c], 4e-6 * a.radiance[c] + 1e-30) << alt << " " << sun_zenith << " " << mu;
              EXPECT_NEAR(b1.radiance[c], a1.radiance[c], 4e-6 * a1.radiance[c] + 1e-30) << alt << " " << sun_zenith << " " << mu;
            }
            for (int c = 0; c < 3; ++c)
              if (a.radiance[c] > 0.0) worst = std::max(worst, std::abs(b.radiance[c] / a.radiance[c] - 1.0));
            ++compared;
            differing += a.radiance != b.radiance;
          }
      }
  }
  std::printf("SkyPass: %d directions, %d not bit-identical, largest relative difference %.2e\n", compared, differing, worst);
  // Most directions took the slice (a pass that only called sky() would differ nowhere).
  EXPECT_GT(differing, compared / 5) << compared;
}
