#pragma once
// The display rule the apps share (atmolut render, atmolut-viewer): display.glsl compiled as C++
// with GLM, so the window's display pass and the written PNGs are one source. What the rule is
// (white point, tone map, encoding, dither) is stated in display.glsl.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <glm/glm.hpp>

namespace atmolut::cli {

namespace display_glsl {
namespace {  // internal linkage: several files of one program include display.h (the viewer's)
using namespace glm;
#define DISPLAY_CPP
#define IN(x) const x&
#include "display.glsl"
#undef IN
#undef DISPLAY_CPP
}  // namespace
}  // namespace display_glsl

// The 8-bit sRGB code of a pixel (x, y) of radiance divided by the solar colour.
inline std::array<unsigned char, 3> to_display(double r, double g, double b, double exposure, int x, int y) {
  const glm::vec3 code = display_glsl::display_code(glm::vec3(float(r), float(g), float(b)), float(exposure), x, y);
  return {static_cast<unsigned char>(code.x), static_cast<unsigned char>(code.y), static_cast<unsigned char>(code.z)};
}

// The automatic exposure: the key over the log-average luminance (Reinhard et al. 2002) of the
// pixels' radiance divided by the solar colour, `rgb` interleaved with `stride` floats a pixel;
// the exponential tone map takes the log-average to 1 - exp(-key). Pixels at or below
// kDisplayBlack (space's background) take no part; all of them: exposure 1.
inline constexpr double kDisplayKey = 0.5;
inline constexpr double kDisplayBlack = 1e-9;
inline double auto_exposure(const float* rgb, size_t pixels, size_t stride) {
  double sum_log = 0.0;
  size_t counted = 0;
  for (size_t k = 0; k < pixels; ++k) {
    const float* p = rgb + k * stride;
    const double y = display_glsl::display_luminance(glm::vec3(p[0], p[1], p[2]));
    if (!(y > kDisplayBlack) || !std::isfinite(y)) continue;
    sum_log += std::log(y);
    ++counted;
  }
  return counted == 0 ? 1.0 : kDisplayKey / std::exp(sum_log / double(counted));
}

}  // namespace atmolut::cli
