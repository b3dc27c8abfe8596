// The in-scatter tables against the converged references: single scattering on 10,000+ views,
// aerial perspective across the horizon, sky irradiance, and what a scene's declaration bakes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <thread>

#include <atmolut/accuracy.h>
#include <atmolut/lut_set.h>
#include <atmolut/physics.h>
#include <atmolut/reference.h>

#include "hard_cases.h"
#include "test_scenes.h"
#include "quadrature.h"
#include "scattering_bake.h"  // internal: the irradiance quadrature on a synthetic table, the phase kernel

using namespace atmolut;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Converged enough for a 1 % test (1e-7 relative) and 3x cheaper than the default 1e-10.
const ReferenceOptions kReference{1e-7, 1};

// Runs f(i) for i in [0, n) on two threads (the references dominate the test's time).
template <class F>
void parallel(size_t n, F&& f) {
  std::thread other([&] {
    for (size_t i = 1; i < n; i += 2) f(i);
  });
  for (size_t i = 0; i < n; i += 2) f(i);
  other.join();
}

AtmosphereParams single_only(const char* name) {
  AtmosphereParams p = preset(name);
  p.scene.multiple_scattering = MultipleScattering::none;
  return p;
}

struct SingleBound {
  const char* name;
  int views;
  double p99, max;  // set just above what was measured (docs/accuracy.md section 5)
};
// GetParam() as the preset, not as raw bytes.
void PrintTo(const SingleBound& b, std::ostream* os) { *os << b.name; }

// The limb-darkened sun disk: its integral over the disk's solid angle (2 pi sin(theta) dtheta,
// midpoint rule in double, 20000 rings) is the solar irradiance, and its centre-to-limb profile
// is Hestroffer and Magnan's mu^alpha (at 550 nm alpha = -0.023 + 0.292 / 0.55 = 0.508).
TEST(SunDisk, IntegratesToTheSolarIrradianceWithThePowerLawProfile) {
  const AtmosphereParams p = preset("earth");
  const int rings = 20000;
  const double r_sun = p.sun_angular_radius;
  Rgb sum(0.0);
  for (int i = 0; i < rings; ++i) {
    const double theta = (i + 0.5) / rings * r_sun;
    sum += sun_disk_radiance(p, std::sin(theta), std::cos(theta)) * (2.0 * std::numbers::pi * std::sin(theta) * r_sun / rings);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c] / p.solar_irradiance[c], 1.0, 1e-4) << "channel " << c;
  const Rgb alpha = sun_limb_darkening_exponent(p.wavelengths_nm);
  EXPECT_NEAR(alpha[1], 0.5079, 1e-4);
  EXPECT_GT(alpha[2], alpha[1]);  // the blue limb darker
  EXPECT_GT(alpha[1], alpha[0]);
  // At mu_disk = 0.6 (sin of the offset 0.8 of the disk's radius): 0.6^alpha of the centre.
  const Rgb centre = sun_disk_radiance(p, 0.0, 1.0);
  const Rgb at = sun_disk_radiance(p, 0.8 * std::sin(r_sun), std::sqrt(1.0 - std::pow(0.8 * std::sin(r_sun), 2)));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(at[c] / centre[c], std::pow(0.6, alpha[c]), 1e-12);
  EXPECT_EQ(sun_disk_radiance(p, 1.0001 * std::sin(r_sun), 0.9999).x, 0.0);
  EXPECT_EQ(sun_disk_radiance(p, 0.0, -1.0).x, 0.0);  // the point opposite the sun
}

}  // namespace

class SingleScatteringLut : public ::testing::TestWithParam<SingleBound> {};

// The 4D table (with twilight integrated directly) against the converged single-scattering
// reference: random views, a dense band within 0.5 degrees of the horizon, twilight suns, cameras
// from the ground to 1e8 m, and the hard cases.
TEST_P(SingleScatteringLut, AgainstReference) {
  const SingleBound bound = GetParam();
  const AtmosphereParams p = single_only(bound.name);
  const LutSet luts = bake(p);
  std::vector<ViewRay> rays;
  for (const ViewAngles& v : scattering_test_views(p, bound.views, 2024, p.scene.max_sun_zenith_deg))
    rays.push_back(v.ray(p));
  // The named case (docs/accuracy.md section 5): the horizontal ray at the ground with the sun
  // on the horizon. (Not azimuth 180: looking exactly away from a sun exactly on the horizon, the
  // whole ray lies on the shadow cylinder's surface, a knife edge where lit or dark is decided
  // by rounding.)
  for (double az : {0.0, 45.0, 90.0, 135.0})
    rays.push_back(view_ray_from_angles(p.bottom_radius, 0.0, 90.0 * kDeg, 90.0 * kDeg, az * kDeg, -1.0));
  const size_t measured = rays.size();
  // The hard cases are checked and their error reported, not bounded: some are knife edges (a
  // ray along the shadow cylinder's surface) where lit or dark is decided by rounding.
  for (const auto& c : test::hard_cases(p)) rays.push_back(c.ray);
  std::vector<RadianceTransmittance> lut(rays.size()), ref(rays.size());
  parallel(rays.size(), [&](size_t i) {
    ref[i] = reference_single_scattering(p, rays[i], kReference);
    lut[i] = luts.sky(rays[i]);
  });
  const RadianceErrors all = compare_radiance(lut, ref);
  const RadianceErrors e = compare_radiance({lut.begin(), lut.begin() + measured}, {ref.begin(), ref.begin() + measured});
  std::printf("%s: hard cases: max radiance error %.3e\n", bound.name,
              *std::max_element(all.per_row.begin() + measured, all.per_row.end()));
  if (std::getenv("ATMOLUT_TEST_VERBOSE"))
    for (size_t i = 0; i < rays.size(); ++i)
      if (all.per_row[i] > bound.max) {
        const AirSegment s = clip_to_atmosphere(rays[i], glm::dvec3(0.0), p.bottom_radius, p.top_radius);
        std::printf("  err %.3e r-Rg %.6g mu %.9f mu_s %.6f nu %.6f len %.6g ground %d: lut %.6e ref %.6e\n", all.per_row[i],
                    s.r - p.bottom_radius, s.mu, s.mu_s, s.nu, s.length, int(s.ray_hits_ground), lut[i].radiance[2], ref[i].radiance[2]);
      }
  std::printf("%s: %zu views, single-scattering radiance error p50 %.3e p99 %.3e max %.3e; transmittance p99 %.3e\n",
              bound.name, e.radiance.count, e.radiance.p50, e.radiance.p99, e.radiance.max, e.transmittance.p99);
  EXPECT_EQ(e.radiance.non_finite, 0u);
  EXPECT_LE(e.radiance.p99, bound.p99);
  EXPECT_LE(e.radiance.max, bound.max);
  for (const auto& v : lut)
    for (int c = 0; c < 3; ++c) {
      ASSERT_GE(v.radiance[c], 0.0);
      ASSERT_TRUE(v.transmittance[c] >= 0.0 && v.transmittance[c] <= 1.0);
    }
}

INSTANTIATE_TEST_SUITE_P(Presets, SingleScatteringLut,
                         // Measured: earth p99 7.3e-3 max 1.9e-2 (targets 1e-2, 3e-2); mars 7.7e-3, 2.5e-2; seed 4.8e-2,
                         // 1.1e-1 (no target: 8 m planet, optically thick).
                         ::testing::Values(SingleBound{"earth", 10000, 8e-3, 2.5e-2}, SingleBound{"mars", 3000, 9e-3, 3e-2},
                                           SingleBound{"seed", 3000, 6e-2, 1.5e-1}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

// Aerial perspective: segments from 1 m to 500 km, the view swept across the horizon in steps of
// 0.01 degrees. Never negative, within 2 % p99 of the reference, and no jump at the horizon
// larger than the reference's own.
TEST(AerialPerspective, HorizonSweepAgainstReference) {
  const AtmosphereParams p = single_only("earth");
  const LutSet luts = bake(p);
  struct Case {
    double altitude_m, sun_zenith_deg, azimuth_deg, distance_m;
  };
  std::vector<Case> cases;
  for (double alt : {0.0, 300.0, 3000.0})
    for (double sun : {30.0, 75.0, 88.0})
      for (double dist : {1.0, 30.0, 1e3, 2e4, 1e5, 5e5}) cases.push_back({alt, sun, sun > 80.0 ? 150.0 : 60.0, dist});
  std::vector<ViewRay> rays;
  std::vector<int> case_of;
  constexpr int kSteps = 121;  // -0.6 to +0.6 degrees about the horizon in 0.01 degree steps
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const double horizon = std::acos(horizon_mu(p.bottom_radius + c.altitude_m, p.bottom_radius)) / kDeg;
    for (int i = 0; i < kSteps; ++i) {
      const double vz = horizon - 0.6 + 0.01 * i;
      rays.push_back(view_ray_from_angles(p.bottom_radius, c.altitude_m, vz * kDeg, c.sun_zenith_deg * kDeg,
                                          c.azimuth_deg * kDeg, c.distance_m));
      case_of.push_back(int(k));
    }
  }
  std::vector<RadianceTransmittance> lut(rays.size()), ref(rays.size());
  parallel(rays.size(), [&](size_t i) {
    ref[i] = reference_single_scattering(p, rays[i], kReference);
    lut[i] = luts.sky(rays[i]);
  });
  // Errors per segment length, so a 1 m segment is measured against 1 m segments.
  double worst_p99 = 0.0, worst_max = 0.0;
  for (size_t k = 0; k < cases.size(); ++k) {
    std::vector<RadianceTransmittance> a(lut.begin() + k * kSteps, lut.begin() + (k + 1) * kSteps);
    std::vector<RadianceTransmittance> b(ref.begin() + k * kSteps, ref.begin() + (k + 1) * kSteps);
    const RadianceErrors e = compare_radiance(a, b);
    worst_p99 = std::max(worst_p99, e.radiance.p99);
    worst_max = std::max(worst_max, e.radiance.max);
    EXPECT_EQ(e.radiance.non_finite, 0u);
    // Each step between neighbouring views against the reference's own, plus 1 % of the larger
    // neighbour (the error bound of either side) and 1e-3 of the case's P90 radiance.
    std::vector<Rgb> refs;
    for (const auto& v : b) refs.push_back(v.radiance);
    const Rgb p90 = radiance_p90(refs);
    for (int i = 0; i + 1 < kSteps; ++i)
      for (int c = 0; c < 3; ++c) {
        const double jump_lut = std::abs(a[i + 1].radiance[c] - a[i].radiance[c]);
        const double jump_ref = std::abs(b[i + 1].radiance[c] - b[i].radiance[c]);
        EXPECT_LE(jump_lut, jump_ref + 1e-2 * std::max(b[i].radiance[c], b[i + 1].radiance[c]) + 1e-3 * p90[c])
            << "alt " << cases[k].altitude_m << " sun " << cases[k].sun_zenith_deg << " dist " << cases[k].distance_m
            << " step " << i;
      }
  }
  std::printf("aerial perspective: %zu views, worst per-case radiance error p99 %.3e max %.3e\n", rays.size(), worst_p99,
              worst_max);
  EXPECT_LE(worst_p99, 2e-2);
  for (const auto& v : lut)
    for (int c = 0; c < 3; ++c) ASSERT_GE(v.radiance[c], 0.0);
}

// A sky of uniform radiance L gives pi L on a horizontal surface: the irradiance quadrature on a
// synthetic table holding L everywhere.
TEST(SkyIrradiance, UniformSkyGivesPiL) {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = 32;
  p.luts.transmittance_r = 16;
  const LutSet base(p, bake_optical_depth_lut(p));
  ScatteringDomain domain{p.bottom_radius, p.top_radius, p.bottom_radius, p.top_radius, -0.5};
  const ScatteringSizes sizes{2, 4, 8, 4};
  const double L = 0.37;
  std::vector<float> texels(size_t(2 * 4) * 8 * 4 * 3, float(L));
  const ScatteringLut uniform(domain, sizes, {ScatteringQuantity::multiple}, texels, false);
  const SunAngleTable e = detail::bake_sky_irradiance(base, uniform, -0.5, 8, 4, {});
  for (float v : e.texels()) EXPECT_NEAR(v, std::numbers::pi * L, 1e-6 * L);
}

// The irradiance LUT (single scattering only) against the hemisphere integral of the converged
// single-scattering reference.
TEST(SkyIrradiance, LutAgainstReference) {
  const AtmosphereParams p = single_only("earth");
  const LutSet luts = bake(p);
  std::vector<double> errors;
  for (double alt : {0.0, 2000.0, 20000.0})
    for (double sun_deg : {0.0, 45.0, 80.0, 89.0, 93.0}) {
      const double r = p.bottom_radius + alt, mu_s = std::cos(sun_deg * kDeg);
      // Gauss-Legendre in mu over [0, 1] (12 points) times 12 azimuths over [0, pi], doubled.
      const int n_mu = 12, n_phi = 12;
      std::vector<double> x(n_mu), w(n_mu);
      for (int i = 0; i < n_mu; ++i) {  // nodes by Newton iteration on P_n
        double z = std::cos(std::numbers::pi * (i + 0.75) / (n_mu + 0.5)), dp = 0.0;
        for (int it = 0; it < 100; ++it) {
          double p0 = 1.0, p1 = 0.0;
          for (int k = 1; k <= n_mu; ++k) {
            const double p2 = p1;
            p1 = p0;
            p0 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p2) / k;
          }
          dp = n_mu * (z * p0 - p1) / (z * z - 1.0);
          const double dz = p0 / dp;
          z -= dz;
          if (std::abs(dz) < 1e-15) break;
        }
        x[i] = 0.5 * (z + 1.0);
        w[i] = 1.0 / ((1.0 - z * z) * dp * dp);  // weight on [0, 1] (half of 2 / ((1 - z^2) P'^2))
      }
      std::vector<ViewRay> rays;
      std::vector<double> weights;
      for (int i = 0; i < n_mu; ++i)
        for (int k = 0; k < n_phi; ++k) {
          const double phi = (k + 0.5) * std::numbers::pi / n_phi;
          rays.push_back(view_ray_from_angles(p.bottom_radius, alt, std::acos(x[i]), sun_deg * kDeg, phi, -1.0));
          weights.push_back(w[i] * x[i] * 2.0 * std::numbers::pi / n_phi);
        }
      std::vector<Rgb> radiance(rays.size());
      parallel(rays.size(), [&](size_t i) { radiance[i] = reference_single_scattering(p, rays[i], kReference).radiance; });
      Rgb ref(0.0);
      for (size_t i = 0; i < rays.size(); ++i) ref += radiance[i] * weights[i];
      const Rgb lut = luts.sky_irradiance(r, mu_s);
      const Rgb scale = luts.sky_irradiance(p.bottom_radius, 1.0);  // the noon sky, for a floor
      double err = 0.0;
      for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(lut[c] - ref[c]) / std::max(ref[c], 1e-3 * scale[c]));
      std::printf("sky irradiance alt %.0f sun %.0f: lut %.4e ref %.4e (blue) error %.3e\n", alt, sun_deg, lut[2], ref[2], err);
      errors.push_back(err);
      // Measured: sun up to 80 degrees at most 1.2e-2; 89-93 degrees (twilight) 7.7e-3 to 4.2e-2:
      // the table's interpolation (docs/accuracy.md section 7).
      EXPECT_LE(err, sun_deg <= 80.0 ? 1.3e-2 : 4.5e-2) << "alt " << alt << " sun " << sun_deg;
    }
  const ErrorSummary e = summarize_errors(errors);
  std::printf("sky irradiance: p50 %.3e max %.3e\n", e.p50, e.max);
}

// Small tables for the finiteness tests: 3 orders, 64 x 32 optical depth, 2 nu texels.
static AtmosphereParams with_small_tables(AtmosphereParams p, int mu_s, int mu, int r) {
  p.scene.orders = 3;
  p.luts.transmittance_mu = 64;
  p.luts.transmittance_r = 32;
  p.luts.scattering_nu = 2;
  p.luts.scattering_mu_s = mu_s;
  p.luts.scattering_mu = mu;
  p.luts.scattering_r = r;
  return p;
}

// Every hard case through every public evaluation function: finite, non-negative,
// transmittance in [0, 1]; each preset, each multiple-scattering mode, small tables.
TEST(InScatter, HardCasesStayFiniteAndNonNegative) {
  for (const char* name : {"earth", "seed", "mars"})
    for (MultipleScattering mode : {MultipleScattering::none, MultipleScattering::fast, MultipleScattering::exact}) {
      AtmosphereParams p = preset(name);
      p.scene.multiple_scattering = mode;
      const LutSet luts = bake(with_small_tables(p, 8, 32, 8));
      for (const auto& c : test::hard_cases(p)) {
        const RadianceTransmittance v = luts.sky(c.ray);
        for (int k = 0; k < 3; ++k) {
          ASSERT_TRUE(std::isfinite(v.radiance[k]) && v.radiance[k] >= 0.0) << name << " " << c.name;
          ASSERT_TRUE(v.transmittance[k] >= 0.0 && v.transmittance[k] <= 1.0) << name << " " << c.name;
        }
      }
      for (double r : {p.bottom_radius - 1.0, p.bottom_radius, 0.5 * (p.bottom_radius + p.top_radius), p.top_radius,
                       p.top_radius + 1e7})
        for (double mu_s : {-1.0, -0.3, -0.01, 0.0, 0.01, 0.5, 1.0}) {
          const Rgb sun = luts.sun_irradiance(r, mu_s), sky = luts.sky_irradiance(r, mu_s);
          for (int k = 0; k < 3; ++k) {
            ASSERT_TRUE(std::isfinite(sun[k]) && sun[k] >= 0.0) << name;
            ASSERT_TRUE(std::isfinite(sky[k]) && sky[k] >= 0.0) << name;
          }
        }
    }
}

// The same through the extreme atmospheres of test_scenes.h (Mie g of 0 and 0.999, where the
// orders' Mie product kernel does not converge and the bake keeps the plain rule; vertical
// optical depth 1e4; scale heights of 1 m and 1e6 m; a 1 m shell; a 1e9 m planet), exact
// multiple scattering with small tables.
TEST(InScatter, ExtremeAtmospheresStayFiniteAndNonNegative) {
  for (AtmosphereParams p : test::extreme_atmospheres()) {
    p.scene.multiple_scattering = MultipleScattering::exact;
    // The orders run on at most 4x these (8 x 16 x 64 x 16): a second a bake.
    const LutSet luts = bake(with_small_tables(p, 4, 16, 4));
    const std::string what = "g " + std::to_string(p.mie->g) + ", R_g " + std::to_string(p.bottom_radius) +
                             ", thickness " + std::to_string(p.thickness());
    for (const auto& c : test::hard_cases(p)) {
      const RadianceTransmittance v = luts.sky(c.ray);
      for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(std::isfinite(v.radiance[k]) && v.radiance[k] >= 0.0) << what << ": " << c.name;
        ASSERT_TRUE(v.transmittance[k] >= 0.0 && v.transmittance[k] <= 1.0) << what << ": " << c.name;
      }
    }
    for (double mu_s : {-0.3, 0.0, 0.5, 1.0}) {
      const Rgb sky = luts.sky_irradiance(p.bottom_radius, mu_s);
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(sky[k]) && sky[k] >= 0.0) << what;
    }
  }
}

// A scene bakes only what it declares.
TEST(InScatter, SceneBakesOnlyWhatItDeclares) {
  AtmosphereParams p = preset("earth");
  p.luts.scattering_nu = 2;
  p.luts.scattering_mu_s = 8;
  p.luts.scattering_mu = 16;
  p.luts.scattering_r = 8;
  p.mie.reset();
  p.scene.multiple_scattering = MultipleScattering::none;
  {
    const LutSet luts = bake(p);
    ASSERT_TRUE(luts.scattering());
    EXPECT_EQ(luts.scattering()->quantities(), std::vector<ScatteringQuantity>{ScatteringQuantity::rayleigh});
    EXPECT_FALSE(luts.multiple_transfer());
    EXPECT_EQ(luts.record().multiple_scattering, MultipleScattering::none);
  }
  p.scene.multiple_scattering = MultipleScattering::fast;
  p.scene.camera_altitude_min_m = p.scene.camera_altitude_max_m = 0.0;
  p.scene.max_sun_zenith_deg = 90.0;
  {
    const LutSet luts = bake(p);
    EXPECT_EQ(luts.scattering()->quantities(),
              (std::vector<ScatteringQuantity>{ScatteringQuantity::rayleigh, ScatteringQuantity::multiple}));
    EXPECT_TRUE(luts.multiple_transfer());
    // A camera that never leaves the ground: one altitude, a 3D table.
    EXPECT_EQ(luts.scattering()->sizes().r, 1);
    EXPECT_EQ(luts.scattering()->domain().r_min, p.bottom_radius);
    EXPECT_NEAR(luts.scattering()->domain().mu_s_min, 0.0, 1e-12);
    // What other tables need stays whole.
    EXPECT_EQ(luts.irradiance()->top_radius(), p.top_radius);
    EXPECT_LT(luts.irradiance()->mu_s_min(), -0.2);
    // A ground view agrees with the full-shell bake's.
    AtmosphereParams q = p;
    q.scene = SceneNeeds{};
    q.scene.multiple_scattering = MultipleScattering::fast;
    const LutSet full = bake(q);
    const ViewRay ray = view_ray_from_angles(p.bottom_radius, 0.0, 60.0 * kDeg, 40.0 * kDeg, 1.0, -1.0);
    const Rgb a = luts.sky(ray).radiance, b = full.sky(ray).radiance;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 0.03 * b[c]);
    EXPECT_FALSE(luts.multiple());
  }
  // exact: the orders in a table of their own at the orders' grid, over the declared domain; the
  // scattering table keeps single scattering only.
  p.scene.multiple_scattering = MultipleScattering::exact;
  p.scene.orders = 2;
  {
    const LutSet luts = bake(p);
    EXPECT_EQ(luts.scattering()->quantities(), std::vector<ScatteringQuantity>{ScatteringQuantity::rayleigh});
    ASSERT_TRUE(luts.multiple());
    EXPECT_EQ(luts.multiple()->quantities(), std::vector<ScatteringQuantity>{ScatteringQuantity::multiple});
    const ScatteringSizes z = luts.multiple()->sizes(), want = multiple_table_sizes(p, true);
    EXPECT_EQ(z.nu, want.nu);
    EXPECT_EQ(z.mu_s, want.mu_s);
    EXPECT_EQ(z.mu, want.mu);
    EXPECT_EQ(z.r, 1);
    EXPECT_EQ(luts.multiple()->domain().r_min, luts.scattering()->domain().r_min);
    EXPECT_EQ(luts.multiple()->domain().mu_s_min, luts.scattering()->domain().mu_s_min);
    const ViewRay ray = view_ray_from_angles(p.bottom_radius, 0.0, 60.0 * kDeg, 40.0 * kDeg, 1.0, -1.0);
    const Rgb all = luts.sky(ray).radiance, single = luts.sky(ray, glm::dvec3(0.0), false).radiance;
    for (int c = 0; c < 3; ++c) EXPECT_GT(all[c], single[c] * 1.01);
  }
  p.ozone.reset();
  p.rayleigh.reset();
  EXPECT_FALSE(bake(p).scattering());  // a vacuum scatters nothing
}

// float16 storage: the scale per quantity keeps every value, the dim twilight sky included,
// within half precision's rounding of the float32 table's.
TEST(InScatter, Float16StorageMatchesFloat32) {
  AtmosphereParams p = preset("earth");
  p.luts.scattering_mu = 128;
  p.luts.scattering_r = 32;
  const LutSet f32 = bake(p);
  p.luts.format = StorageFormat::float16;
  const LutSet f16 = bake(p);
  double worst = 0.0;
  for (const ViewAngles& v : scattering_test_views(p, 600, 99, p.scene.max_sun_zenith_deg)) {
    const Rgb a = f32.sky(v.ray(p)).radiance, b = f16.sky(v.ray(p)).radiance;
    for (int c = 0; c < 3; ++c)
      if (a[c] > 0.0) worst = std::max(worst, std::abs(b[c] - a[c]) / a[c]);
  }
  std::printf("float16 against float32: worst relative difference %.3e\n", worst);
  // Measured 3.3e-4: half's relative rounding is 4.9e-4 down to about 4e-9 of a quantity's
  // maximum, coarser below (subnormals), where the deepest twilight texels of the table sit.
  EXPECT_LE(worst, 5e-3);
  EXPECT_NE(f16.scattering()->texels(), f32.scattering()->texels());  // it really was rounded
}

// The orders of scattering scale order 2's Mie-by-Mie term by the exact integral of the product
// of the two phase functions (Funk-Hecke over their Legendre moments). Two Henyey-Greenstein
// functions convolve to Henyey-Greenstein with the product of their g: a closed form.
TEST(PhaseProductKernel, HenyeyGreensteinPairIsHenyeyGreensteinOfTheProduct) {
  Component a, b;
  a.phase = b.phase = PhaseKind::henyey_greenstein;
  a.g = 0.7;
  b.g = 0.5;
  const detail::PhaseProductKernel k(a, b);
  ASSERT_TRUE(k.converged());
  for (double x : {-1.0, -0.5, 0.0, 0.5, 0.9, 0.99, 1.0})
    EXPECT_NEAR(k(x), henyey_greenstein_phase(x, 0.35), 1e-8 * henyey_greenstein_phase(x, 0.35)) << "x " << x;
  // A chain of three: Henyey-Greenstein with the product of the three g.
  Component c = a;
  c.g = 0.6;
  const detail::PhaseProductKernel k3({&a, &b, &c});
  for (double x : {-1.0, 0.0, 0.9, 1.0})
    EXPECT_NEAR(k3(x), henyey_greenstein_phase(x, 0.21), 1e-8 * henyey_greenstein_phase(x, 0.21)) << "x " << x;
  // g near 1 is a delta function the series cannot follow: the bake then keeps the old rule.
  a.g = b.g = 0.999;
  EXPECT_FALSE(detail::PhaseProductKernel(a, b).converged());
}

// Cornette-Shanks (earth's and mars's Mie) against a direct quadrature over the sphere, in the
// frame with s at the pole: panels in the polar angle cut at the two peaks (0 and theta).
// Both measured within 2e-10 (relative).
TEST(PhaseProductKernel, CornetteShanksAgainstDirectQuadrature) {
  Component mie;
  mie.phase = PhaseKind::cornette_shanks;
  mie.g = 0.85;
  EXPECT_NEAR(legendre_moments(mie, 4)[0], 1.0, 1e-9);
  const detail::PhaseProductKernel k(mie, mie);
  ASSERT_TRUE(k.converged());
  const detail::GaussLegendre rule(16);
  for (double theta_deg : {0.0, 5.0, 20.0, 60.0, 150.0}) {
    const double theta = theta_deg * std::numbers::pi / 180.0;
    std::vector<double> cuts = {0.0, std::numbers::pi};
    for (int i = 1; i < 64; ++i) {  // graded towards both peaks
      const double f = std::pow(double(i) / 64.0, 2.0);
      cuts.push_back(f * std::numbers::pi);
      if (theta > 0.0) {
        cuts.push_back(theta * (1.0 - f));
        cuts.push_back(theta + f * (std::numbers::pi - theta));
      }
    }
    std::sort(cuts.begin(), cuts.end());
    double direct = 0.0;
    const int azimuths = 2048;
    for (size_t p = 0; p + 1 < cuts.size(); ++p) {
      const double lo = cuts[p], hi = cuts[p + 1];
      if (!(hi > lo)) continue;
      for (size_t i = 0; i < rule.nodes.size(); ++i) {
        const double alpha = 0.5 * (lo + hi) + 0.5 * (hi - lo) * rule.nodes[i], w = 0.5 * (hi - lo) * rule.weights[i];
        double ring = 0.0;
        for (int j = 0; j < azimuths; ++j) {
          const double phi = (j + 0.5) * 2.0 * std::numbers::pi / azimuths;
          ring += component_phase(mie, std::cos(alpha) * std::cos(theta) + std::sin(alpha) * std::sin(theta) * std::cos(phi));
        }
        direct += w * std::sin(alpha) * component_phase(mie, std::cos(alpha)) * ring * 2.0 * std::numbers::pi / azimuths;
      }
    }
    EXPECT_NEAR(k(std::cos(theta)), direct, 1e-8 * direct) << "theta " << theta_deg;
  }
}

// The density's Mie integral over a ring of directions by azimuthal series (MieAzimuthKernel)
// against a direct quadrature of the same integral with 20,000 azimuths, for a light that is a
// band-limited cosine series (so the series is exact), near the horizon where the kernel is
// sharpest and away from it; and its m = 0 term over the sphere is the phase function's
// normalisation, 1.
TEST(MieAzimuthKernel, RingIntegralAgainstDirectQuadrature) {
  Component mie;
  mie.phase = PhaseKind::cornette_shanks;
  mie.g = 0.85;
  const std::vector<double> ring_mu = {0.05, 0.6, -0.3}, view_mu = {0.08, -0.2, 0.999};
  const int azimuths = 24;
  const detail::MieAzimuthKernel kernel(mie, ring_mu, view_mu, azimuths);
  ASSERT_EQ(kernel.harmonics(), 12);
  const double light[12] = {1.0, 0.7, -0.3, 0.2, 0.1, -0.05, 0.04, 0.03, -0.02, 0.01, 0.01, 0.005};
  double worst = 0.0;
  for (size_t v = 0; v < view_mu.size(); ++v)
    for (size_t k = 0; k < ring_mu.size(); ++k)
      for (double phi_v : {0.0, 0.3, 2.0}) {
        double series = 0.0;
        for (int m = 0; m < 12; ++m) series += light[m] * kernel.at(int(v), int(k))[m] * std::cos(m * phi_v);
        const double sin_k = std::sqrt(1.0 - ring_mu[k] * ring_mu[k]), sin_v = std::sqrt(1.0 - view_mu[v] * view_mu[v]);
        double direct = 0.0;
        const int n = 20000;
        for (int j = 0; j < n; ++j) {
          const double phi = (j + 0.5) * 2.0 * std::numbers::pi / n;
          double l = 0.0;
          for (int m = 0; m < 12; ++m) l += light[m] * std::cos(m * phi);
          direct += component_phase(mie, ring_mu[k] * view_mu[v] + sin_k * sin_v * std::cos(phi - phi_v)) * l;
        }
        direct *= 2.0 * std::numbers::pi / n;
        // Relative to the ring's integral of the phase function alone (the light's scale is 1).
        worst = std::max(worst, std::abs(series - direct) / kernel.at(int(v), int(k))[0]);
      }
  std::printf("ring integral by series against direct: worst %.3e (relative to C_0)\n", worst);
  EXPECT_LE(worst, 1e-13);  // measured 1.5e-14
  // Sum of C_0 over a fine zenith rule (400 uniform panels of 16 Gauss-Legendre nodes): 1.
  for (double mu_v : {0.08, -0.2, 0.999}) {
    std::vector<double> mus, weights;
    const detail::GaussLegendre rule(16);
    const int panels = 400;
    for (int p = 0; p < panels; ++p) {
      const double lo = -1.0 + 2.0 * p / panels, hi = lo + 2.0 / panels;
      for (size_t i = 0; i < rule.nodes.size(); ++i) {
        mus.push_back(0.5 * (lo + hi) + 0.5 * (hi - lo) * rule.nodes[i]);
        weights.push_back(0.5 * (hi - lo) * rule.weights[i]);
      }
    }
    const detail::MieAzimuthKernel sphere(mie, mus, {mu_v}, 2);
    double total = 0.0;
    for (size_t k = 0; k < mus.size(); ++k) total += weights[k] * sphere.at(0, int(k))[0];
    std::printf("mu_v %.3f: sum of C_0 over the sphere %.12f\n", mu_v, total);
    EXPECT_NEAR(total, 1.0, 1e-9) << "mu_v " << mu_v;  // measured within 1e-12
  }
}
