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
#include <atmolut/atmolut.h>
#include <atmolut/shader_data.h>

#include "evaluation.h"
#include "glsl_views.h"
#include "glsl/glsl_emulation.h"

namespace atmolut {
namespace {

namespace g = atmolut::glsl;

// Every field of the GLSL's `atmo` struct by its uniform name.
struct Fields {
  std::map<std::string, float*> floats;
  std::map<std::string, int*> ints;
  void f(const std::string& n, float* p, int count = 1) {
    for (int k = 0; k < count; ++k) {
      std::string name = "atmo.";
      name += n;
      if (count > 1) {
        name += '#';
        name += std::to_string(k);
      }
      floats[name] = p + k;
    }
  }
  void i(const std::string& n, int* p) {
    std::string name = "atmo.";
    name += n;
    ints[name] = p;
  }
};
void table_4d_fields(Fields& fl, const std::string& n, g::AtmoTable4D& t) {
  fl.i(n + ".present", &t.present);
  fl.i(n + ".nu", &t.nu);
  fl.i(n + ".mu_s", &t.mu_s);
  fl.i(n + ".mu", &t.mu);
  fl.i(n + ".r", &t.r);
  fl.i(n + ".quantities", &t.quantities);
  fl.i(n + ".quantity0", &t.quantity0);
  fl.i(n + ".quantity1", &t.quantity1);
  fl.i(n + ".quantity2", &t.quantity2);
  fl.i(n + ".quantity3", &t.quantity3);
  fl.i(n + ".normalized", &t.normalized);
  fl.f(n + ".altitude_min", &t.altitude_min);
  fl.f(n + ".altitude_max", &t.altitude_max);
  fl.f(n + ".rho_min", &t.rho_min);
  fl.f(n + ".rho_max", &t.rho_max);
  fl.f(n + ".mu_s_d_min", &t.mu_s_d_min);
  fl.f(n + ".mu_s_per_metre", &t.mu_s_per_metre);
  fl.f(n + ".mu_s_per_a_min", &t.mu_s_per_a_min);
}
void table_2d_fields(Fields& fl, const std::string& n, g::AtmoTable2D& t) {
  fl.i(n + ".present", &t.present);
  fl.i(n + ".mu_s", &t.mu_s);
  fl.i(n + ".r", &t.r);
  fl.i(n + ".layers", &t.layers);
  fl.i(n + ".extrapolate", &t.extrapolate);
  fl.f(n + ".mu_s_min", &t.mu_s_min);
  fl.f(n + ".s_min", &t.s_min);
  fl.f(n + ".per_s", &t.per_s);
}
Fields atmo_fields() {
  g::AtmosphereParameters& a = g::atmo;
  Fields fl;
  fl.f("bottom_radius", &a.bottom_radius);
  fl.f("top_radius", &a.top_radius);
  fl.f("thickness", &a.thickness);
  fl.f("shell_h", &a.shell_h);
  fl.f("solar_irradiance", &a.solar_irradiance.x, 3);
  fl.f("sun_angular_radius", &a.sun_angular_radius);
  fl.i("od_mu", &a.od_mu);
  fl.i("od_r", &a.od_r);
  fl.i("od_channels", &a.od_channels);
  for (int k = 0; k < 4; ++k) fl.f("channel_extinction[" + std::to_string(k) + "]", &a.channel_extinction[k].x, 3);
  for (const char* c : {"rayleigh", "mie"}) {
    const bool r = std::string(c) == "rayleigh";
    const std::string n = c;
    fl.i("has_" + n, r ? &a.has_rayleigh : &a.has_mie);
    fl.f(n + "_scattering", r ? &a.rayleigh_scattering.x : &a.mie_scattering.x, 3);
    fl.i(n + "_density_kind", r ? &a.rayleigh_density_kind : &a.mie_density_kind);
    fl.f(n + "_density", r ? &a.rayleigh_density.x : &a.mie_density.x, 4);
    fl.i(n + "_phase_kind", r ? &a.rayleigh_phase_kind : &a.mie_phase_kind);
    fl.f(n + "_g", r ? &a.rayleigh_g : &a.mie_g);
    fl.f(n + "_gain1", r ? &a.rayleigh_gain1 : &a.mie_gain1);
    fl.f(n + "_gain2", r ? &a.rayleigh_gain2 : &a.mie_gain2);
  }
  fl.f("density_scale_m", &a.density_scale_m);
  fl.i("kink_count", &a.kink_count);
  for (int k = 0; k < g::ATMO_MAX_KINKS; ++k) fl.f("kink_altitude[" + std::to_string(k) + "]", &a.kink_altitude[k]);
  table_4d_fields(fl, "scattering", a.scattering);
  table_4d_fields(fl, "multiple", a.multiple);
  table_2d_fields(fl, "irradiance", a.irradiance);
  table_2d_fields(fl, "transfer", a.transfer);
  fl.i("has_mie_mie_kernel", &a.has_mie_mie_kernel);
  return fl;
}

// Sets the GLSL's uniforms and samplers from the data (which must outlive their use); every
// uniform of the data must name a field and every field must be set.
void bind(const ShaderData& data) {
  Fields fl = atmo_fields();
  size_t set = 0;
  for (const ShaderUniform& u : data.uniforms) {
    if (u.is_int) {
      ASSERT_TRUE(fl.ints.count(u.name)) << u.name;
      ASSERT_EQ(u.i.size(), 1u) << u.name;
      *fl.ints[u.name] = u.i[0];
      ++set;
    } else if (u.f.size() == 1) {
      ASSERT_TRUE(fl.floats.count(u.name)) << u.name;
      *fl.floats[u.name] = u.f[0];
      ++set;
    } else {
      for (size_t k = 0; k < u.f.size(); ++k) {
        std::string n = u.name;
        n += '#';
        n += std::to_string(k);
        ASSERT_TRUE(fl.floats.count(n)) << n;
        *fl.floats[n] = u.f[k];
        ++set;
      }
    }
  }
  EXPECT_EQ(set, fl.floats.size() + fl.ints.size()) << "a field of the GLSL's atmo struct has no uniform";
  const std::map<std::string, g::Texture*> samplers = {
      {"atmo_optical_depth", &g::atmo_optical_depth}, {"atmo_scattering0", &g::atmo_scattering0},
      {"atmo_scattering1", &g::atmo_scattering1},     {"atmo_scattering2", &g::atmo_scattering2},
      {"atmo_multiple0", &g::atmo_multiple0},         {"atmo_multiple1", &g::atmo_multiple1},
      {"atmo_multiple2", &g::atmo_multiple2},         {"atmo_irradiance", &g::atmo_irradiance},
      {"atmo_transfer", &g::atmo_transfer},           {"atmo_mie_mie_kernel", &g::atmo_mie_mie_kernel}};
  EXPECT_EQ(data.textures.size(), samplers.size());
  for (const ShaderTexture& t : data.textures) {
    ASSERT_TRUE(samplers.count(t.name)) << t.name;
    samplers.at(t.name)->bind(t);
  }
}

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
  bind(data);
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

}  // namespace
}  // namespace atmolut
