// The shared GLSL compiled as C++ (tests/glsl/glsl_emulation.h) against LutSet, the library's own
// evaluation in double precision: the same tables through the shaders' texture layout, GL's
// filtering rules and float arithmetic.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include <atmolut/accuracy.h>
#include <atmolut/methods.h>
#include <atmolut/atmolut.h>
#include <atmolut/shader_data.h>

#include "evaluation.h"
#include "glsl_views.h"
#include "glsl/glsl_bind.h"

namespace atmolut {
namespace {

namespace g = atmolut::glsl;

Rgb to_rgb(const g::vec3& v) { return Rgb(v.x, v.y, v.z); }

// The GLSL's answer for a view.
RadianceTransmittance glsl_view(const AtmosphereParams& p, const ViewAngles& v, bool include_multiple) {
  const test::ShaderViewInputs in = test::shader_view_inputs(p, v);
  const g::AtmoSegment seg = g::atmo_segment(float(in.altitude_m), float(in.mu), float(in.sin_mu), float(in.mu_s),
                                             float(in.nu), float(in.sun_across), float(in.max_distance_m));
  g::vec3 t;
  const g::vec3 l = g::atmo_segment_radiance(seg, include_multiple, t);
  return {to_rgb(l), to_rgb(t)};
}

struct GlslCase {
  std::string name;
  AtmosphereParams params;
};
void PrintTo(const GlslCase& c, std::ostream* os) { *os << c.name; }

const LutSet& baked(const GlslCase& c) {
  static std::map<std::string, LutSet> sets;
  auto it = sets.find(c.name);
  if (it == sets.end()) it = sets.emplace(c.name, bake(c.params)).first;
  return it->second;
}

std::vector<GlslCase> glsl_cases() {
  std::vector<GlslCase> cases;
  for (const char* name : {"earth", "mars", "seed"}) cases.push_back({name, preset(name)});
  AtmosphereParams exact = preset("earth");
  exact.scene.multiple_scattering = MultipleScattering::exact;
  exact.scene.orders = 3;
  cases.push_back({"earth_exact", exact});
  return cases;
}

class GlslAgainstLutSet : public ::testing::TestWithParam<GlslCase> {};

TEST_P(GlslAgainstLutSet, SameLightAsTheLibrary) {
  const GlslCase& c = GetParam();
  const LutSet& luts = baked(c);
  const ShaderData data = shader_data(luts);
  ASSERT_EQ(g::bind(data), "");
  const std::vector<ViewAngles> views = test::glsl_views(c.params);
  for (bool multiple : {false, true}) {
    std::vector<RadianceTransmittance> got, want;
    for (const ViewAngles& v : views) {
      got.push_back(glsl_view(c.params, v, multiple));
      want.push_back(luts.sky(v.ray(c.params), glm::dvec3(0.0), multiple));
    }
    const RadianceErrors e = compare_radiance(got, want);
    if (std::getenv("ATMOLUT_GLSL_DEBUG")) {
      std::vector<std::pair<double, size_t>> worst;
      for (size_t i = 0; i < views.size(); ++i)
        worst.push_back({std::getenv("ATMOLUT_GLSL_DEBUG")[0] == 'r' ? e.per_row[i]
                                                                   : transmittance_error(got[i].transmittance, want[i].transmittance), i});
      std::sort(worst.rbegin(), worst.rend());
      for (int k = 0; k < 8; ++k) {
        const ViewAngles& v = views[worst[k].second];
        std::printf("  err %.2e  h %.6g vz %.9g sz %.6g az %.4g d %.6g  T %.6g vs %.6g  L %.6g vs %.6g\n", worst[k].first,
                    v.altitude_m, v.view_zenith * 180 / M_PI, v.sun_zenith * 180 / M_PI, v.azimuth, v.distance_m,
                    got[worst[k].second].transmittance.z, want[worst[k].second].transmittance.z,
                    got[worst[k].second].radiance.z, want[worst[k].second].radiance.z);
      }
    }
    std::printf("%s %s: radiance p50 %.2e p99 %.2e max %.2e; transmittance p99 %.2e max %.2e\n", c.name.c_str(),
                multiple ? "all orders" : "single", e.radiance.p50, e.radiance.p99, e.radiance.max, e.transmittance.p99,
                e.transmittance.max);
    EXPECT_EQ(e.radiance.non_finite + e.transmittance.non_finite, 0u);
    EXPECT_LE(e.radiance.p99, 1e-4);
    EXPECT_LE(e.radiance.max, 1e-3);
    EXPECT_LE(e.transmittance.p99, 1e-4);
    EXPECT_LE(e.transmittance.max, 1e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, GlslAgainstLutSet, ::testing::ValuesIn(glsl_cases()),
                         [](const ::testing::TestParamInfo<GlslCase>& param_info) { return param_info.param.name; });

// The per-frame sky-view table (atmolut_sky_view.glsl) against the full evaluation of each
// view, for a camera on the ground, in flight and at the top, sun high and low: the table's
// interpolation error. 192 x 108 texels, the size Hillaire 2020 uses.
TEST(GlslSkyView, TableMatchesTheViewsItInterpolates) {
  const GlslCase c{"earth", preset("earth")};
  const LutSet& luts = baked(c);
  const ShaderData data = shader_data(luts);
  ASSERT_EQ(g::bind(data), "");
  constexpr int kW = 192, kH = 108;
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double altitude : {1.0, 10000.0, 59000.0})
    for (double sun_zenith_deg : {30.0, 80.0}) {
      const double sz = sun_zenith_deg * std::acos(-1.0) / 180.0;
      std::vector<float> rest(size_t(kW) * kH * 4), mie(rest.size()), trans(rest.size());
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          g::vec4 el, em;
          g::atmo_sky_view_texels(x, y, kW, kH, float(altitude), float(std::cos(sz)), true, el, em);
          const g::vec4 et = g::atmo_sky_view_transmittance_texel(y, kH, float(altitude));
          const size_t i = (size_t(y) * kW + x) * 4;
          for (int k = 0; k < 4; ++k) {
            rest[i + k] = el[k];
            mie[i + k] = em[k];
            trans[i + k] = et[k];
          }
        }
      g::sampler2D t_rest, t_mie, t_trans;
      t_rest.texels = rest.data();
      t_mie.texels = mie.data();
      t_trans.texels = trans.data();
      t_rest.width = t_mie.width = t_trans.width = kW;
      t_rest.height = t_mie.height = t_trans.height = kH;
      const g::vec3 up(0.0f, 0.0f, 1.0f), sun(float(std::sin(sz)), 0.0f, float(std::cos(sz)));
      std::vector<RadianceTransmittance> got, want;
      for (int i = 0; i < 2000; ++i) {
        const double z = std::acos(1.0 - 2.0 * u(rng)), a = 2.0 * std::acos(-1.0) * u(rng);
        const g::vec3 view(float(std::sin(z) * std::cos(a)), float(std::sin(z) * std::sin(a)), float(std::cos(z)));
        g::vec3 t;
        want.push_back({to_rgb(g::atmo_sky_radiance(float(altitude), up, view, sun, true, t)), to_rgb(t)});
        got.push_back({to_rgb(g::atmo_sky_from_view_table(t_rest, t_mie, float(altitude), up, view, sun)),
                       to_rgb(g::atmo_transmittance_from_view_table(t_trans, float(altitude), up, view))});
      }
      const RadianceErrors e = compare_radiance(got, want);
      std::printf("sky view %dx%d, camera %.0f m, sun %.0f deg: radiance p50 %.2e p99 %.2e max %.2e; transmittance "
                  "p99 %.2e max %.2e\n",
                  kW, kH, altitude, sun_zenith_deg, e.radiance.p50, e.radiance.p99, e.radiance.max, e.transmittance.p99,
                  e.transmittance.max);
      EXPECT_EQ(e.radiance.non_finite, 0u);
      EXPECT_EQ(e.transmittance.non_finite, 0u);
      // Measured p99 7.9e-3 from the ground, 2.1e-2 to 4.3e-2 at 10 km and near the top (ground
      // views just below the horizon, transmittance 1e-3 and less).
      EXPECT_LE(e.transmittance.p99, altitude < 100.0 ? 1e-2 : 5e-2);
      // Measured: in the air p99 3e-3 to 6e-3, max 2.6e-2; 1 km below the top, where the limb's
      // bright band is a few rows wide, p99 3.1e-2, max 4.7e-2.
      const bool near_top = altitude > 0.5 * c.params.thickness();
      EXPECT_LE(e.radiance.p99, near_top ? 4e-2 : 8e-3);
      EXPECT_LE(e.radiance.max, near_top ? 6e-2 : 3.5e-2);
    }
}

// The comparison methods' GLSL (shaders/methods/) against their C++ twins (methods.h) on the
// views of GlslAgainstLutSet: the same samples in float. Rayleigh and Mie only (the shader's
// densities), so on the seed atmosphere and on earth without its ozone.
TEST(GlslMethods, SeedAndRaymarchAsTheirCppTwins) {
  AtmosphereParams no_ozone = preset("earth");
  no_ozone.ozone.reset();
  for (const GlslCase& c : {GlslCase{"seed", preset("seed")}, GlslCase{"earth_no_ozone", no_ozone}}) {
    const LutSet& luts = baked(c);
    const ShaderData data = shader_data(luts);
    ASSERT_EQ(g::bind(data), "");
    std::vector<ViewAngles> views = test::glsl_views(c.params);
    views.resize(600);  // the seed's nested loops cost 1200 density evaluations a view
    std::vector<RadianceTransmittance> seed_got, seed_want, march_got, march_want;
    for (const ViewAngles& v : views) {
      const test::ShaderViewInputs in = test::shader_view_inputs(c.params, v);
      const g::AtmoSegment seg = g::atmo_segment(float(in.altitude_m), float(in.mu), float(in.sin_mu), float(in.mu_s),
                                                 float(in.nu), float(in.sun_across), float(in.max_distance_m));
      g::vec3 t;
      const g::vec3 l_seed = g::atmo_seed_segment(seg, t);
      seed_got.push_back({to_rgb(l_seed), to_rgb(t)});
      const g::vec3 l_march = g::atmo_raymarch_segment(seg, t);
      march_got.push_back({to_rgb(l_march), to_rgb(t)});
      const AirSegment air = clip_to_atmosphere(v.ray(c.params), glm::dvec3(0.0), c.params.bottom_radius,
                                                c.params.top_radius);
      seed_want.push_back(seed_single_scattering(c.params, air));
      march_want.push_back(raymarch_single_scattering(luts, air, g::ATMO_RAYMARCH_SAMPLES));
    }
    for (bool seed : {true, false}) {
      const RadianceErrors e = seed ? compare_radiance(seed_got, seed_want) : compare_radiance(march_got, march_want);
      std::printf("%s %s GLSL against C++: radiance p99 %.2e max %.2e; transmittance p99 %.2e max %.2e\n",
                  c.name.c_str(), seed ? "seed" : "raymarch", e.radiance.p99, e.radiance.max, e.transmittance.p99,
                  e.transmittance.max);
      EXPECT_EQ(e.radiance.non_finite + e.transmittance.non_finite, 0u);
      // Measured p99 under 5.2e-5, max 1.5e-4 (float against double, the same samples).
      EXPECT_LE(e.radiance.p99, 1e-4);
      EXPECT_LE(e.radiance.max, 1e-3);
      EXPECT_LE(e.transmittance.p99, 1e-4);
      EXPECT_LE(e.transmittance.max, 1e-3);
    }
  }
}

// The surface irradiance table (512 x 16 texels over 0 to 10 km) against atmo_sun_irradiance +
// atmo_sky_irradiance at random altitudes and sun cosines, 20 % of them within 0.05 of the
// horizon: its interpolation error, relative to the noon ground's irradiance (the scale an
// exposure sets; twilight's light is a 1e-3 of it and its own relative error is larger).
TEST(GlslIrradianceTable, MatchesTheIrradianceItInterpolates) {
  const GlslCase c{"earth", preset("earth")};
  const ShaderData data = shader_data(baked(c));  // the emulation reads its texels
  ASSERT_EQ(g::bind(data), "");
  constexpr int kW = 512, kH = 16;
  constexpr float kTop = 10000.0f;
  std::vector<float> table(size_t(kW) * kH * 4);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const g::vec4 e = g::atmo_irradiance_table_texel(x, y, kW, kH, kTop);
      for (int k = 0; k < 4; ++k) table[(size_t(y) * kW + x) * 4 + k] = e[k];
    }
  g::sampler2D t;
  t.texels = table.data();
  t.width = kW;
  t.height = kH;
  const auto direct = [](float h, float mu_s) { return g::atmo_sun_irradiance(h, mu_s) + g::atmo_sky_irradiance(h, mu_s); };
  const g::vec3 noon = direct(0.0f, 1.0f);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> errors;
  for (int i = 0; i < 5000; ++i) {
    const float h = i % 4 == 0 ? 0.0f : float(kTop * u(rng));
    const float mu_s = i % 5 == 0 ? float(0.1 * u(rng) - 0.05) : float(-0.3 + 1.3 * u(rng));
    const g::vec3 got = g::atmo_irradiance_from_table(t, kTop, h, mu_s), want = direct(h, mu_s);
    double e = 0.0;
    for (int ch = 0; ch < 3; ++ch) {
      ASSERT_TRUE(std::isfinite(got[ch]));
      e = std::max(e, std::abs(double(got[ch]) - want[ch]) / noon[ch]);
    }
    errors.push_back(e);
  }
  std::sort(errors.begin(), errors.end());
  const double p99 = errors[errors.size() * 99 / 100], max = errors.back();
  std::printf("irradiance table %dx%d: error / noon's p50 %.2e p99 %.2e max %.2e\n", kW, kH, errors[errors.size() / 2],
              p99, max);
  EXPECT_LE(p99, 1e-3);  // measured 3.2e-4
  EXPECT_LE(max, 2e-3);  // measured 4.7e-4
}

// atmo_sun_disk_radiance against sun_disk_radiance (physics.h) across the disk and just off it,
// the view built as the viewer builds it (unit vectors in float, the sine from their cross
// product).
TEST(GlslSunDisk, SameRadianceAsTheLibrary) {
  const GlslCase c{"earth", preset("earth")};
  const ShaderData data = shader_data(baked(c));
  ASSERT_EQ(g::bind(data), "");
  const AtmosphereParams& p = c.params;
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.3, -0.2, 0.9));
  const glm::dvec3 across = glm::normalize(glm::cross(sun, glm::dvec3(0.0, 0.0, 1.0)));
  const Rgb centre = sun_disk_radiance(p, 0.0, 1.0);
  double worst = 0.0;
  // Fractions of the disk's radius, kept 0.5 % clear of the limb: within float's rounding of the
  // limb (2e-5 of the radius) mu_disk^alpha has an infinite slope, and either answer is right.
  for (int k = 0; k <= 400; ++k) {
    const double rho = 1.2 * k / 400.0;
    if (std::abs(rho - 1.0) < 0.005) continue;
    const double angle = std::asin(rho * std::sin(p.sun_angular_radius));
    const glm::dvec3 view = std::cos(angle) * sun + std::sin(angle) * across;
    const g::vec3 got = g::atmo_sun_disk_radiance(g::vec3(view), g::vec3(sun));
    const Rgb want = sun_disk_radiance(p, glm::length(glm::cross(view, sun)), glm::dot(view, sun));
    for (int ch = 0; ch < 3; ++ch) {
      EXPECT_EQ(want[ch] == 0.0, rho > 1.0);
      worst = std::max(worst, std::abs(double(got[ch]) - want[ch]) / centre[ch]);
    }
  }
  std::printf("sun disk: largest GLSL - C++ difference %.2e of the centre's radiance\n", worst);
  EXPECT_LE(worst, 2e-3);
}


}  // namespace
}  // namespace atmolut
