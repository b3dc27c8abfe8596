// Presets, configuration JSON and validation: every rejected input names its field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <atmolut/error.h>
#include <atmolut/params.h>

using namespace atmolut;

namespace {

// Expects params_from_json(json) to throw an Error whose message contains every fragment.
void expect_rejected(const std::string& json, std::initializer_list<const char*> fragments) {
  try {
    params_from_json(json);
    ADD_FAILURE() << "accepted: " << json;
  } catch (const Error& e) {
    for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << " lacks " << f;
  }
}

}  // namespace

TEST(Presets, EarthMatchesBruneton2017Demo) {
  const AtmosphereParams p = preset("earth");
  EXPECT_EQ(p.bottom_radius, 6360e3);
  EXPECT_EQ(p.top_radius, 6420e3);
  ASSERT_TRUE(p.rayleigh && p.mie && p.ozone);
  EXPECT_DOUBLE_EQ(p.rayleigh->scattering.b, 33.1e-6);
  EXPECT_EQ(p.rayleigh->density.scale_height, 8000.0);
  EXPECT_DOUBLE_EQ(p.mie->extinction().r, 4.440e-6);
  EXPECT_EQ(p.mie->density.scale_height, 1200.0);
  EXPECT_EQ(p.mie->g, 0.8);
  EXPECT_EQ(p.mie->phase, PhaseKind::cornette_shanks);
  EXPECT_DOUBLE_EQ(p.ozone->absorption.g, 1.881e-6);
  EXPECT_EQ(p.ozone->density.kind, DensityKind::tent);
  EXPECT_EQ(p.ozone->density.center - p.ozone->density.width / 2, 10000.0);
  EXPECT_EQ(p.ozone->density.center + p.ozone->density.width / 2, 40000.0);
  EXPECT_EQ(p.ground_albedo, Rgb(0.1));
  EXPECT_EQ(p.sun_angular_radius, 0.004675);
  EXPECT_EQ(p.solar_irradiance, Rgb(1.474, 1.8504, 1.91198));
  EXPECT_EQ(p.scene.max_sun_zenith_deg, 102.0);
}

TEST(Presets, SeedAndMars) {
  const AtmosphereParams s = preset("seed");
  EXPECT_EQ(s.bottom_radius, 8.0);
  EXPECT_EQ(s.top_radius, 12.0);
  ASSERT_TRUE(s.rayleigh);
  EXPECT_FALSE(s.mie);
  EXPECT_FALSE(s.ozone);
  EXPECT_NEAR(s.rayleigh->scattering.r, 1.919, 5e-4);
  EXPECT_NEAR(s.rayleigh->scattering.g, 5.840, 5e-4);
  EXPECT_NEAR(s.rayleigh->scattering.b, 12.294, 5e-4);
  EXPECT_EQ(s.rayleigh->density.kind, DensityKind::seed);
  EXPECT_EQ(s.scene.max_sun_zenith_deg, 180.0);
  EXPECT_EQ(s.ground_albedo, Rgb(0.0));
  const AtmosphereParams m = preset("mars");
  EXPECT_EQ(m.bottom_radius, 3386.19e3);
  EXPECT_EQ(m.top_radius, 3463.17e3);
  EXPECT_FALSE(m.ozone);
  EXPECT_DOUBLE_EQ(m.mie->extinction().r, 53.6e-6 / 0.98979);
  EXPECT_EQ(m.mie->g, 0.85);
  EXPECT_EQ(m.rayleigh->density.scale_height, 10440.0);
  EXPECT_THROW(preset("venus"), Error);
}

TEST(Config, PresetInheritanceChangesOnlyListedFields) {
  const AtmosphereParams p = params_from_json(R"({"preset": "earth", "mie": {"g": 0.7}, "ozone": null,
                                                  "scene": {"max_sun_zenith_deg": 120}})");
  EXPECT_EQ(p.mie->g, 0.7);
  EXPECT_EQ(p.mie->density.scale_height, 1200.0);
  EXPECT_FALSE(p.ozone);
  EXPECT_TRUE(p.rayleigh);
  EXPECT_EQ(p.scene.max_sun_zenith_deg, 120.0);
  EXPECT_EQ(p.bottom_radius, 6360e3);
}

TEST(Config, WholeFileModelsOnlyItsComponents) {
  const AtmosphereParams p = params_from_json(R"({"rayleigh": {"scattering": [1e-5, 2e-5, 3e-5],
      "density": {"type": "exponential", "scale_height": 7000}}})");
  EXPECT_TRUE(p.rayleigh);
  EXPECT_FALSE(p.mie);
  EXPECT_FALSE(p.ozone);
  EXPECT_EQ(p.rayleigh->density.scale_height, 7000.0);
  EXPECT_EQ(p.top_radius, 6420e3);  // scalars default to earth's
  const AtmosphereParams vacuum = params_from_json("{}");
  EXPECT_TRUE(vacuum.modelled_components().empty());
}

TEST(Config, TentAndSeedDensitiesAndLuts) {
  const AtmosphereParams p = params_from_json(R"({"preset": "earth",
      "ozone": {"density": {"type": "tent", "center": 20000, "width": 10000}},
      "luts": {"transmittance": {"mu": 128, "r": 32}, "format": "float16"},
      "scene": {"camera_altitude_m": [0, 100], "multiple_scattering": "exact", "orders": 4}})");
  EXPECT_EQ(p.ozone->density.center, 20000.0);
  EXPECT_EQ(p.luts.transmittance_mu, 128);
  EXPECT_EQ(p.luts.transmittance_r, 32);
  EXPECT_EQ(p.luts.format, StorageFormat::float16);
  EXPECT_EQ(p.scene.multiple_scattering, MultipleScattering::exact);
  EXPECT_EQ(p.scene.orders, 4);
  EXPECT_EQ(p.scene.camera_altitude_max_m, 100.0);
}

TEST(Config, EveryValidationErrorNamesItsField) {
  expect_rejected("[1, 2]", {"configuration", "expected an object"});
  expect_rejected("{not json", {"not valid JSON"});
  expect_rejected(R"({"preset": "earth", "colour": 1})", {"colour", "unknown key"});
  expect_rejected(R"({"preset": "earth", "mie": {"asymmetry": 1}})", {"mie.asymmetry", "unknown key"});
  expect_rejected(R"({"preset": "earth", "bottom_radius": "big"})", {"bottom_radius", "expected a number"});
  expect_rejected(R"({"preset": "earth", "ground_albedo": [0.1, 0.2]})", {"ground_albedo", "array of 3"});
  expect_rejected(R"({"preset": "earth", "top_radius": 1e999})", {"configuration", "overflow"});
  expect_rejected(R"({"preset": "earth", "bottom_radius": 0})", {"bottom_radius", "> 0"});
  expect_rejected(R"({"preset": "earth", "bottom_radius": -5})", {"bottom_radius", "> 0"});
  expect_rejected(R"({"preset": "earth", "top_radius": 6000e3})", {"top_radius", "> bottom_radius"});
  expect_rejected(R"({"preset": "earth", "rayleigh": {"scattering": [1e-6, -1e-6, 1e-6]}})",
                  {"rayleigh.scattering", "negative"});
  expect_rejected(R"({"preset": "earth", "ozone": {"absorption": -1}})", {"ozone.absorption", "negative"});
  expect_rejected(R"({"preset": "earth", "mie": {"scattering": 5e-6, "extinction": 4e-6}})",
                  {"mie.extinction", ">= scattering"});
  expect_rejected(R"({"preset": "earth", "ground_albedo": 1.5})", {"ground_albedo", "[0, 1]"});
  expect_rejected(R"({"preset": "earth", "ground_albedo": -0.1})", {"ground_albedo", "[0, 1]"});
  expect_rejected(R"({"preset": "earth", "rayleigh": {"density": {"scale_height": 0}}})",
                  {"rayleigh.density.scale_height", "> 0"});
  expect_rejected(R"({"preset": "earth", "ozone": {"density": {"type": "tent", "width": -3}}})",
                  {"ozone.density.width", "> 0"});
  expect_rejected(R"({"preset": "earth", "mie": {"density": {"type": "gaussian"}}})", {"mie.density.type"});
  expect_rejected(R"({"preset": "earth", "mie": {"g": 1.0}})", {"mie.g", "|g| must be at most 0.999"});
  expect_rejected(R"({"preset": "earth", "mie": {"g": -1.5}})", {"mie.g"});
  expect_rejected(R"({"preset": "earth", "mie": {"phase": "rayleigh"}})", {"mie.phase"});
  expect_rejected(R"({"preset": "earth", "sun_angular_radius": 0})", {"sun_angular_radius", "(0, 0.1]"});
  expect_rejected(R"({"preset": "earth", "sun_angular_radius": 0.2})", {"sun_angular_radius", "(0, 0.1]"});
  expect_rejected(R"({"preset": "earth", "scene": {"max_sun_zenith_deg": 80}})",
                  {"scene.max_sun_zenith_deg", "[90, 180]"});
  expect_rejected(R"({"preset": "earth", "scene": {"max_sun_zenith_deg": 181}})", {"scene.max_sun_zenith_deg"});
  expect_rejected(R"({"preset": "earth", "scene": {"multiple_scattering": "some"}})", {"scene.multiple_scattering"});
  expect_rejected(R"({"preset": "earth", "scene": {"orders": 0}})", {"scene.orders"});
  expect_rejected(R"({"preset": "earth", "scene": {"camera_altitude_m": [100, 10]}})", {"scene.camera_altitude_m"});
  expect_rejected(R"({"preset": "earth", "luts": {"transmittance": {"mu": 0}}})",
                  {"luts.transmittance.mu", "at least"});
  expect_rejected(R"({"preset": "earth", "luts": {"irradiance": {"r": 2.5}}})", {"luts.irradiance.r", "integer"});
  expect_rejected(R"({"preset": "earth", "luts": {"scattering": {"nu": 64, "mu_s": 256, "mu": 512, "r": 128}}})",
                  {"luts", "1 GiB"});
  expect_rejected(R"({"preset": "earth", "luts": {"transmittance": {"height": 3}}})",
                  {"luts.transmittance.height", "unknown axis"});
  expect_rejected(R"({"preset": "pluto"})", {"preset", "pluto"});
}

// Every number has a stated range (docs/configuration.md section 6), inside which every method
// stays finite; just outside it is refused before any work, naming the field and the range.
TEST(Config, EveryNumberHasARange) {
  const char* e = R"({"preset": "earth", )";
  auto j = [&](const std::string& rest) { return std::string(e) + rest + "}"; };
  expect_rejected(j(R"("bottom_radius": 1e-300, "top_radius": 1e-299)"), {"bottom_radius", "[1e-3, 1e10]"});
  expect_rejected(j(R"("bottom_radius": 1e300, "top_radius": 1e308)"), {"bottom_radius", "[1e-3, 1e10]"});
  expect_rejected(j(R"("bottom_radius": 6.36e6, "top_radius": 6.3600001e6)"), {"top_radius", "1e-7"});
  expect_rejected(j(R"("bottom_radius": 6.36e6, "top_radius": 6.4e7)"), {"top_radius", "10 bottom_radius"});
  expect_rejected(j(R"("solar_irradiance": 1e13)"), {"solar_irradiance", "1e12"});
  expect_rejected(j(R"("wavelengths_nm": [680, 550, 99])"), {"wavelengths_nm", "[100, 10000]"});
  expect_rejected(j(R"("wavelengths_nm": 2e4)"), {"wavelengths_nm", "[100, 10000]"});
  expect_rejected(j(R"("rayleigh": {"scattering": 2})"), {"rayleigh.scattering", "1e5"});  // 2 x 60 km
  expect_rejected(j(R"("ozone": {"absorption": 1e300})"), {"ozone.absorption", "1e5"});
  expect_rejected(j(R"("mie": {"density": {"type": "exponential", "scale_height": 0.01}})"),
                  {"mie.density.scale_height", "1e-6"});
  expect_rejected(j(R"("mie": {"density": {"type": "exponential", "scale_height": 1e13}})"),
                  {"mie.density.scale_height", "1e12"});
  expect_rejected(j(R"("ozone": {"density": {"type": "tent", "center": 1e300, "width": 15000}})"), {"ozone.density"});
  expect_rejected(j(R"("rayleigh": {"density": {"type": "seed", "falloff": 1e4}})"), {"rayleigh.density.falloff"});
  for (const char* g : {"0.9990001", "-0.9995", "0.999999999"})
    expect_rejected(j(std::string(R"("mie": {"g": )") + g + "}"), {"mie.g", "0.999"});
  expect_rejected(j(R"("luts": {"scattering": {"mu": 2}})"), {"luts.scattering.mu", "even and at least 4"});
  expect_rejected(j(R"("luts": {"scattering": {"mu": 65}})"), {"luts.scattering.mu", "even"});
  expect_rejected(j(R"("luts": {"transmittance": {"mu": 16385}})"), {"luts.transmittance.mu", "16384"});
  // Sizes whose product wraps a 64-bit count around (16384^4 x 24 bytes would): still over 1 GiB.
  expect_rejected(j(R"("luts": {"scattering": {"nu": 16384, "mu_s": 16384, "mu": 16384, "r": 16384}})"), {"luts", "1 GiB"});
  LutSizes huge;
  huge.scattering_nu = huge.scattering_mu_s = huge.scattering_mu = huge.scattering_r = 2147483647;
  EXPECT_EQ(lut_set_bytes(huge, 3), std::numeric_limits<std::uint64_t>::max());
  // The edges themselves are accepted.
  EXPECT_NO_THROW(params_from_json(j(R"("mie": {"g": 0.999})")));
  EXPECT_NO_THROW(params_from_json(j(R"("mie": {"g": -0.999})")));
  EXPECT_NO_THROW(params_from_json(j(R"("bottom_radius": 1e-3, "top_radius": 2e-3)")));
  EXPECT_NO_THROW(params_from_json(j(R"("bottom_radius": 1e10, "top_radius": 1.000001e10)")));
  EXPECT_NO_THROW(params_from_json(j(R"("rayleigh": {"scattering": 1.6})")));
}

TEST(Config, ProgrammaticParamsAreValidatedToo) {
  AtmosphereParams p = preset("earth");
  p.mie->g = std::nan("");
  EXPECT_THROW(validate(p), Error);
  p = preset("earth");
  p.rayleigh->density.scale_height = -1.0;
  try {
    validate(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rayleigh.density.scale_height"), std::string::npos);
  }
}

TEST(Config, MaxErrorIsAFractionOrAPercentage) {
  EXPECT_DOUBLE_EQ(parse_error_budget("0.5%", "--max-error"), 0.005);
  EXPECT_DOUBLE_EQ(parse_error_budget("0.005", "--max-error"), 0.005);
  EXPECT_DOUBLE_EQ(parse_error_budget(" 2 % ", "--max-error"), 0.02);
  EXPECT_DOUBLE_EQ(parse_error_budget("1e-3", "--max-error"), 0.001);
  for (const char* bad : {"nan", "inf", "-inf", "0", "0%", "-0.5%", "1", "100%", "150%", "2", "abc", "", "%", "0.5%%",
                          "0.5 x"}) {
    try {
      parse_error_budget(bad, "--max-error");
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const Error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("--max-error: expected a relative error in (0, 1)"), std::string::npos) << m;
      EXPECT_NE(m.find(std::string("got \"") + bad + "\""), std::string::npos) << m;
    }
  }
  EXPECT_EQ(params_from_json(R"({"preset": "earth", "scene": {"max_error": "0.5%"}})").scene.max_error, 0.005);
  EXPECT_EQ(params_from_json(R"({"preset": "earth", "scene": {"max_error": 0.002}})").scene.max_error, 0.002);
  EXPECT_EQ(params_from_json(R"({"preset": "earth", "scene": {"max_error": null}})").scene.max_error, 0.0);
  EXPECT_EQ(preset("earth").scene.max_error, 0.0);
  expect_rejected(R"({"preset": "earth", "scene": {"max_error": 0}})", {"scene.max_error", "(0, 1)"});
  expect_rejected(R"({"preset": "earth", "scene": {"max_error": 1}})", {"scene.max_error", "(0, 1)"});
  expect_rejected(R"({"preset": "earth", "scene": {"max_error": -0.01}})", {"scene.max_error", "(0, 1)"});
  expect_rejected(R"({"preset": "earth", "scene": {"max_error": "150%"}})", {"scene.max_error", "150%"});
  expect_rejected(R"({"preset": "earth", "scene": {"max_error": true}})", {"scene.max_error", "expected a number"});
  AtmosphereParams p = preset("earth");
  p.scene.max_error = 2.0;
  EXPECT_THROW(validate(p), Error);
  p.scene.max_error = std::nan("");
  EXPECT_THROW(validate(p), Error);
  // Written only when set: the parameters of a set baked before the field hash as before.
  EXPECT_EQ(canonical_json(preset("earth")).find("max_error"), std::string::npos);
  p.scene.max_error = 0.005;
  EXPECT_NE(canonical_json(p).find("\"max_error\":0.005"), std::string::npos);
  EXPECT_EQ(params_from_json(canonical_json(p)).scene.max_error, 0.005);
  EXPECT_NE(params_hash(p), params_hash(preset("earth")));
}

TEST(Config, CanonicalJsonRoundTripsAndHashIsStable) {
  for (const std::string& name : preset_names()) {
    const AtmosphereParams p = preset(name);
    const AtmosphereParams q = params_from_json(canonical_json(p));
    EXPECT_EQ(canonical_json(p), canonical_json(q)) << name;
    EXPECT_EQ(params_hash(p), params_hash(q)) << name;
  }
  EXPECT_NE(params_hash(preset("earth")), params_hash(preset("mars")));
  // FNV-1a 64 of the empty string and of "a" (published test vectors).
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cull);
}
