// GlRayEvaluator's plumbing with a stand-in atmo_view(): the rays reach the shader unchanged, the
// uniforms and textures of the ShaderData are bound by name, the results come back in order.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <atmolut/error.h>
#include <atmolut/gl.h>

#include "gl_test_context.h"

using namespace atmolut;
using namespace atmolut::gl;

namespace {

// Echoes its arguments, or (for altitude_m < 0) shows what bind() set.
const char* kFakeLibrary = R"(
struct AtmoTestParams { float bottom_radius; vec4 channel_extinction[3]; int order; float unused_here; };
uniform AtmoTestParams atmo;
uniform sampler2D atmo_test_table;
void atmo_view_from_space(float altitude_m, float mu, float sin_mu, float mu_s, float nu, float sun_across,
                          float max_distance_m, bool include_multiple, out vec3 radiance, out vec3 transmittance) {
  if (altitude_m >= 0.0) {
    radiance = vec3(altitude_m, mu, mu_s);
    transmittance = vec3(nu, max_distance_m, include_multiple ? sin_mu + sun_across : 0.0);
  } else {
    radiance = vec3(atmo.bottom_radius, atmo.channel_extinction[2].y, float(atmo.order));
    transmittance = texelFetch(atmo_test_table, ivec2(1, 0), 0).rgb;
  }
}
)";

ShaderData fake_data() {
  ShaderData data;
  ShaderTexture table;
  table.name = "atmo_test_table";
  table.width = 2;
  table.texels = {0, 0, 0, 0, 0.5f, 0.25f, 0.125f, 1};
  data.textures.push_back(table);
  data.uniforms.push_back({"atmo.bottom_radius", false, {6360000.0f}, {}});
  data.uniforms.push_back({"atmo.channel_extinction[2]", false, {1, 2.5f, 3, 4}, {}});
  data.uniforms.push_back({"atmo.order", true, {}, {7}});
  data.uniforms.push_back({"atmo.unused_here", false, {1}, {}});    // optimised away: skipped
  data.uniforms.push_back({"atmo.not_declared", false, {1}, {}});   // not in the program: skipped
  return data;
}

}  // namespace

TEST(GlRayEvaluator, RaysReachTheShaderUnchangedOverSeveralRows) {
  test_context();
  const GlAtmosphere atmosphere(fake_data());
  GlRayEvaluator evaluator(atmosphere, kFakeLibrary);
  std::vector<GlRay> rays(GlRayEvaluator::max_width + 905);  // two rows, the last one partial
  for (size_t k = 0; k < rays.size(); ++k) {
    const float f = float(k);
    rays[k].altitude_m = 12.5f * f;
    rays[k].mu = -1.0f + f / 4096.0f;
    rays[k].mu_s = 0.001f * f;
    rays[k].nu = 1.0f / (1.0f + f);
    rays[k].max_distance_m = k % 3 == 0 ? -1.0f : 1000.0f + f;
    rays[k].sin_mu = 0.25f;
    rays[k].sun_across = 0.5f;
  }
  for (const bool multiple : {false, true}) {
    const GlRayResults r = evaluator.evaluate(rays, multiple);
    ASSERT_EQ(r.radiance.size(), rays.size());
    ASSERT_EQ(r.transmittance.size(), rays.size());
    for (size_t k = 0; k < rays.size(); ++k) {
      ASSERT_EQ(r.radiance[k], glm::dvec3(rays[k].altitude_m, rays[k].mu, rays[k].mu_s)) << "ray " << k;
      ASSERT_EQ(r.transmittance[k], glm::dvec3(rays[k].nu, rays[k].max_distance_m, multiple ? 0.75 : 0.0))
          << "ray " << k;
    }
  }
  EXPECT_TRUE(evaluator.evaluate({}, false).radiance.empty());
}

TEST(GlRayEvaluator, BindsTheShaderDataByName) {
  test_context();
  const GlAtmosphere atmosphere(fake_data());
  GlRayEvaluator evaluator(atmosphere, kFakeLibrary);
  GlRay probe;
  probe.altitude_m = -1.0f;
  const GlRayResults r = evaluator.evaluate({probe}, false);
  EXPECT_EQ(r.radiance[0], glm::dvec3(6360000.0, 2.5, 7.0));
  EXPECT_EQ(r.transmittance[0], glm::dvec3(0.5, 0.25, 0.125));
}

TEST(GlRayEvaluator, ShaderErrorsNameTheEvaluator) {
  test_context();
  const GlAtmosphere atmosphere(fake_data());
  try {
    GlRayEvaluator evaluator(atmosphere, "// no atmo_view_from_space here\n");
    FAIL() << "compiled without atmo_view";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ray evaluator"), std::string::npos) << e.what();
  }
}
