// seed and raymarch converge to the reference as their sample counts grow; every public
// evaluation function stays finite on the hard cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <atmolut/accuracy.h>
#include <atmolut/methods.h>

#include "hard_cases.h"
#include "test_scenes.h"

using namespace atmolut;

namespace {

std::vector<AirSegment> view_rays(const AtmosphereParams& p, int count) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<AirSegment> rays;
  while (static_cast<int>(rays.size()) < count) {
    const double a = u(rng);
    const ViewRay ray = view_ray_from_angles(p.bottom_radius, p.thickness() * a * a, std::acos(2.0 * u(rng) - 1.0),
                                             1.6 * u(rng), 6.283 * u(rng), -1.0);
    const AirSegment s = clip_to_atmosphere(ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
    if (s.in_air) rays.push_back(s);
  }
  return rays;
}

struct Errors {
  double radiance_p50, radiance_p99;
};

template <class Method>
Errors errors_of(const std::vector<AirSegment>& rays, const std::vector<RadianceTransmittance>& ref, Method&& m) {
  std::vector<Rgb> ref_l;
  for (const auto& r : ref) ref_l.push_back(r.radiance);
  const Rgb p90 = radiance_p90(ref_l);
  std::vector<double> e;
  for (size_t i = 0; i < rays.size(); ++i) e.push_back(radiance_error(m(rays[i]).radiance, ref[i].radiance, p90));
  const ErrorSummary s = summarize_errors(e);
  EXPECT_EQ(s.non_finite, 0u);
  return {s.p50, s.p99};
}

}  // namespace

TEST(Methods, SeedAndRaymarchConvergeToTheReference) {
  for (const char* name : {"earth", "seed", "mars"}) {
    const AtmosphereParams p = preset(name);
    const LutSet luts(p, bake_optical_depth_lut(p));  // the optical-depth table alone
    const std::vector<AirSegment> rays = view_rays(p, 150);
    std::vector<RadianceTransmittance> ref;
    for (const auto& s : rays) ref.push_back(reference_single_scattering(p, s));
    double previous_seed = 1e9, previous_march = 1e9;
    for (int n : {8, 32, 128, 512}) {
      const Errors seed = errors_of(rays, ref, [&](const AirSegment& s) { return seed_single_scattering(p, s, {n, n}); });
      const Errors march = errors_of(rays, ref, [&](const AirSegment& s) { return raymarch_single_scattering(luts, s, n); });
      std::printf("%s N=%d: seed p50 %.3e p99 %.3e | raymarch p50 %.3e p99 %.3e\n", name, n, seed.radiance_p50,
                  seed.radiance_p99, march.radiance_p50, march.radiance_p99);
      EXPECT_LT(seed.radiance_p50, previous_seed) << name << " " << n;
      EXPECT_LT(march.radiance_p50, previous_march * 1.05 + 1e-4) << name << " " << n;
      previous_seed = seed.radiance_p50;
      previous_march = march.radiance_p50;
    }
    // With many samples both are near the reference; raymarch is then limited by the LUT.
    EXPECT_LT(previous_seed, 2e-3) << name;
    EXPECT_LT(previous_march, 3e-3) << name;
  }
}

TEST(Methods, SeedMidpointRuleHasNoStepBias) {
  // A uniform thin shell: any N gives the column exactly (the paper's L/(N-1) step would give N/(N-1)).
  AtmosphereParams p = preset("earth");
  p.mie.reset();
  p.ozone.reset();
  p.rayleigh->density.scale_height = 1e300;
  p.rayleigh->scattering = Rgb(1e-12);
  const ViewRay up{glm::dvec3(0, 0, p.bottom_radius), glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1), -1.0};
  const AirSegment s = clip_to_atmosphere(up, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
  const RadianceTransmittance r = seed_single_scattering(p, s, {3, 2});
  const double expected = 1e-12 * rayleigh_phase(1.0) * p.thickness();
  EXPECT_NEAR(r.radiance.r / p.solar_irradiance.r, expected, 1e-6 * expected);
  EXPECT_NEAR(-std::log(r.transmittance.r), 1e-12 * p.thickness(), 1e-15);
}

TEST(Methods, HardCasesStayFiniteEverywhere) {
  for (const char* name : {"earth", "seed", "mars"}) {
    AtmosphereParams p = preset(name);
    const LutSet luts(p, bake_optical_depth_lut(p));  // the optical-depth table alone
    for (const auto& c : test::hard_cases(p)) {
      const AirSegment s = clip_to_atmosphere(c.ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      const RadianceTransmittance results[] = {reference_single_scattering(p, s), seed_single_scattering(p, s),
                                               raymarch_single_scattering(luts, s)};
      for (const auto& r : results)
        for (int k = 0; k < 3; ++k) {
          ASSERT_TRUE(std::isfinite(r.radiance[k]) && r.radiance[k] >= 0.0) << name << " " << c.name;
          ASSERT_TRUE(r.transmittance[k] >= 0.0 && r.transmittance[k] <= 1.0) << name << " " << c.name;
        }
      for (double mu_s : {1.0, 0.0, -0.2, -1.0}) {
        for (const Rgb& t : {luts.transmittance_to_sun(s.r, mu_s), luts.transmittance_to_point_sun(s.r, mu_s),
                             luts.transmittance_to_top(s.r, s.mu), reference_transmittance_to_sun(p, s.r, mu_s)})
          for (int k = 0; k < 3; ++k) ASSERT_TRUE(t[k] >= 0.0 && t[k] <= 1.0) << name << " " << c.name;
      }
    }
  }
}

TEST(Methods, ExtremeAtmospheresStayFinite) {
  // Mie g of 0 and 0.999, an optical depth of 1e4, a scale height of 1 m and one larger than
  // the shell, a 1 m thick atmosphere, planets of 8 m and 1e9 m.
  std::vector<AtmosphereParams> atmospheres = test::extreme_atmospheres();
  atmospheres.push_back(preset("seed"));
  for (AtmosphereParams& p : atmospheres) {
    p.luts.transmittance_mu = 64;
    p.luts.transmittance_r = 32;
    const LutSet luts(p, bake_optical_depth_lut(p));  // the optical-depth table alone
    for (const auto& c : test::hard_cases(p)) {
      const AirSegment s = clip_to_atmosphere(c.ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      for (const auto& r : {reference_single_scattering(p, s, {1e-7, 1}), seed_single_scattering(p, s),
                            raymarch_single_scattering(luts, s)})
        for (int k = 0; k < 3; ++k) {
          ASSERT_TRUE(std::isfinite(r.radiance[k]) && r.radiance[k] >= 0.0) << c.name << " R=" << p.bottom_radius;
          ASSERT_TRUE(r.transmittance[k] >= 0.0 && r.transmittance[k] <= 1.0) << c.name;
        }
    }
  }
}
