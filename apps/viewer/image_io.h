#pragma once
// atmolut-viewer's screenshots through OpenImageIO.
#include <string>

#include <atmolut/params.h>

#include "scene_gl.h"

namespace atmolut::viewer {

// ".exr": linear RGB float, the radiance divided by the solar colour (before exposure), what
// `atmolut render` writes; any other extension (".png"): 8-bit sRGB through the apps' display
// rule (display.h: divided by the solar colour, exposed, 1 - exp(-x), sRGB-encoded). Throws Error.
void write_screenshot(const std::string& path, const LinearImage& image, const Rgb& solar_irradiance, double exposure);

}  // namespace atmolut::viewer
