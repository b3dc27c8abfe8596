#pragma once
// The display rule the apps share (atmolut render, atmolut-viewer): radiance divided by the sun's
// colour (so the sun is white), times the exposure, tone-mapped by 1 - exp(-x), sRGB-encoded to
// 8 bits.
#include <algorithm>
#include <cmath>

namespace atmolut::cli {

inline unsigned char to_display(double radiance_over_sun, double exposure) {
  const double x = 1.0 - std::exp(-std::max(radiance_over_sun, 0.0) * exposure);
  const double s = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
  return static_cast<unsigned char>(std::clamp(s * 255.0 + 0.5, 0.0, 255.0));
}

}  // namespace atmolut::cli
