#pragma once
// `atmolut query --method glsl`: the rows' rays through the shared GLSL on a headless GL context.
// Built only with atmolut::gl (ATMOLUT_HAVE_GL).
#include <iosfwd>
#include <vector>

#include <atmolut/lut_set.h>
#include <atmolut/physics.h>
#include <atmolut/shader_data.h>

#include "query.h"

namespace atmolut::cli {

// One result per camera ray, in order. Throws Error when no GL context can be made or the
// shaders fail; writes the renderer it ran on to `err`.
std::vector<RadianceTransmittance> evaluate_glsl(const LutSet& luts, const std::vector<CameraRay>& rays,
                                                 bool multiple_scattering, ShaderTextureFormat format,
                                                 std::ostream& err);

}  // namespace atmolut::cli
