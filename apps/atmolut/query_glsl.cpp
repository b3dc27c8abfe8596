#include "query_glsl.h"

#include <ostream>

#include <atmolut/gl.h>

namespace atmolut::cli {

std::vector<RadianceTransmittance> evaluate_glsl(const LutSet& luts, const std::vector<CameraRay>& rays,
                                                 bool multiple_scattering, ShaderTextureFormat format,
                                                 std::ostream& err) {
  const gl::GlContext context;
  err << "atmolut query: glsl on " << context.renderer() << " (OpenGL " << context.version() << ")\n";
  const ShaderData data = shader_data(luts);
  const gl::GlAtmosphere atmosphere(data, format);
  gl::GlRayEvaluator evaluator(atmosphere, data.defines + shader_library_source());
  std::vector<gl::GlRay> input(rays.size());
  for (size_t k = 0; k < rays.size(); ++k) {
    input[k].altitude_m = static_cast<float>(rays[k].altitude_m);
    input[k].mu = static_cast<float>(rays[k].mu);
    input[k].mu_s = static_cast<float>(rays[k].mu_s);
    input[k].nu = static_cast<float>(rays[k].nu);
    input[k].max_distance_m = static_cast<float>(rays[k].max_distance_m);
    input[k].sin_mu = static_cast<float>(rays[k].sin_mu);
    input[k].sun_across = static_cast<float>(rays[k].sun_across);
  }
  const gl::GlRayResults out = evaluator.evaluate(input, multiple_scattering);
  std::vector<RadianceTransmittance> results(rays.size());
  for (size_t k = 0; k < rays.size(); ++k) results[k] = {out.radiance[k], out.transmittance[k]};
  return results;
}

}  // namespace atmolut::cli
