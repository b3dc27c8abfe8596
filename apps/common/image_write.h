#pragma once
// The images the apps write (atmolut render, atmolut-viewer's screenshots), through OpenImageIO.
#include <optional>
#include <string>
#include <vector>

namespace atmolut::cli {

// Whether `path` ends in ".exr" (any case): the linear format.
bool is_exr_path(const std::string& path);

// Checks before any work that `path` can be written: a format OpenImageIO writes (from its
// extension) in a folder that exists and is writable. Throws Error saying which.
void check_writable_image_path(const std::string& path);

// `over_sun`: width x height pixels, row 0 at the top, three floats each: the radiance divided
// by the solar colour per channel. ".exr": those floats, linear, before exposure; any other
// extension (".png"): 8-bit sRGB through the apps' display rule (display.glsl: exposed,
// 1 - exp(-x), sRGB-encoded, dithered), at `exposure` or, without one, the automatic exposure of
// the image (display.h). Returns the exposure used (0 for EXR). Throws Error.
double write_over_sun_image(const std::string& path, const std::vector<float>& over_sun, int width, int height,
                            std::optional<double> exposure);

}  // namespace atmolut::cli
