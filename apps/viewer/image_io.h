#pragma once
// atmolut-viewer's screenshots through OpenImageIO.
#include <optional>
#include <string>

#include <atmolut/params.h>

#include "scene_gl.h"

namespace atmolut::viewer {

// ".exr": linear RGB float, the radiance divided by the solar colour (before exposure), what
// `atmolut render` writes; any other extension (".png"): 8-bit sRGB through the apps' display
// rule (display.glsl: divided by the solar colour, exposed, 1 - exp(-x), sRGB-encoded,
// dithered), at `exposure` or, without one, the automatic exposure of the image (display.h).
// Throws Error.
void write_screenshot(const std::string& path, const LinearImage& image, const Rgb& solar_irradiance,
                      std::optional<double> exposure);

}  // namespace atmolut::viewer
