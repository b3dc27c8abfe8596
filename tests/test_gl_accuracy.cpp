// The shared GLSL on the GL driver (llvmpipe here) against LutSet, the library's own evaluation:
// the driver's filtering, float arithmetic and texture formats, on the views of glsl_views.h.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include <atmolut/accuracy.h>
#include <atmolut/atmolut.h>
#include <atmolut/gl.h>
#include <atmolut/shader_data.h>

#include "gl_test_context.h"
#include "glsl_views.h"

namespace atmolut {
namespace {

using gl::GlRay;

struct Bounds {
  double radiance_p99, radiance_max, transmittance_p99, transmittance_max;
};

void check_on_driver(const std::string& name, const AtmosphereParams& params, ShaderTextureFormat format,
                     const Bounds& bounds) {
  test_context();
  const LutSet luts = bake(params);
  // With the set's defines (the emulated GLSL of test_glsl tests the uniforms' branches).
  const ShaderData data = shader_data(luts);
  const gl::GlAtmosphere atmosphere(data, format);
  gl::GlRayEvaluator evaluator(atmosphere, data.defines + shader_library_source());
  const std::vector<ViewAngles> views = test::glsl_views(params);
  std::vector<GlRay> rays(views.size());
  for (size_t k = 0; k < views.size(); ++k) {
    const test::ShaderViewInputs in = test::shader_view_inputs(params, views[k]);
    rays[k].altitude_m = float(in.altitude_m);
    rays[k].mu = float(in.mu);
    rays[k].sin_mu = float(in.sin_mu);
    rays[k].mu_s = float(in.mu_s);
    rays[k].nu = float(in.nu);
    rays[k].sun_across = float(in.sun_across);
    rays[k].max_distance_m = float(in.max_distance_m);
  }
  for (bool multiple : {false, true}) {
    const gl::GlRayResults out = evaluator.evaluate(rays, multiple);
    std::vector<RadianceTransmittance> got(views.size()), want(views.size());
    for (size_t k = 0; k < views.size(); ++k) {
      got[k] = {out.radiance[k], out.transmittance[k]};
      want[k] = luts.sky(views[k].ray(params), glm::dvec3(0.0), multiple);
    }
    const RadianceErrors e = compare_radiance(got, want);
    std::printf("%s %s %s: radiance p50 %.2e p99 %.2e max %.2e; transmittance p99 %.2e max %.2e (%zu texture bytes)\n",
                name.c_str(), format == ShaderTextureFormat::float32 ? "float32" : "float16",
                multiple ? "all orders" : "single", e.radiance.p50, e.radiance.p99, e.radiance.max, e.transmittance.p99,
                e.transmittance.max, atmosphere.texture_bytes());
    EXPECT_EQ(e.radiance.non_finite + e.transmittance.non_finite, 0u);
    EXPECT_LE(e.radiance.p99, bounds.radiance_p99);
    EXPECT_LE(e.radiance.max, bounds.radiance_max);
    EXPECT_LE(e.transmittance.p99, bounds.transmittance_p99);
    EXPECT_LE(e.transmittance.max, bounds.transmittance_max);
  }
  gl::check_gl_error("the accuracy test's evaluations");
}

// float32 textures: the bounds for the driver (p99 1e-3, max 1e-2).
constexpr Bounds kFloat32{1e-3, 1e-2, 1e-3, 1e-2};
// float16 in-scatter textures (their logs to 1/64 near |ln| = 20): measured p99 3.3e-3, max 5.7e-3
// on earth; the optical-depth table stays float32.
constexpr Bounds kFloat16{1e-2, 3e-2, 1e-3, 1e-2};

TEST(GlslOnDriver, EarthFloat32) { check_on_driver("earth", preset("earth"), ShaderTextureFormat::float32, kFloat32); }
TEST(GlslOnDriver, MarsFloat32) { check_on_driver("mars", preset("mars"), ShaderTextureFormat::float32, kFloat32); }
TEST(GlslOnDriver, SeedFloat32) { check_on_driver("seed", preset("seed"), ShaderTextureFormat::float32, kFloat32); }
TEST(GlslOnDriver, EarthExactFloat32) {
  AtmosphereParams p = preset("earth");
  p.scene.multiple_scattering = MultipleScattering::exact;
  p.scene.orders = 3;
  check_on_driver("earth exact", p, ShaderTextureFormat::float32, kFloat32);
}
TEST(GlslOnDriver, EarthFloat16) { check_on_driver("earth", preset("earth"), ShaderTextureFormat::float16, kFloat16); }

}  // namespace
}  // namespace atmolut
