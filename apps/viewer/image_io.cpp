#include "image_io.h"

#include <OpenImageIO/imageio.h>

#include <atmolut/error.h>

#include "display.h"

namespace atmolut::viewer {

namespace {

bool ends_with_exr(const std::string& path) {
  if (path.size() < 4) return false;
  std::string tail = path.substr(path.size() - 4);
  for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  return tail == ".exr";
}

}  // namespace

void write_screenshot(const std::string& path, const LinearImage& image, const Rgb& solar_irradiance, double exposure) {
  const size_t pixels = size_t(image.width) * size_t(image.height);
  const bool linear = ends_with_exr(path);
  std::vector<float> linear_rgb(linear ? pixels * 3 : 0);
  std::vector<unsigned char> display(linear ? 0 : pixels * 3);
  for (size_t k = 0; k < pixels; ++k)
    for (int c = 0; c < 3; ++c) {
      const double over_sun = double(image.rgba[k * 4 + size_t(c)]) / solar_irradiance[c];
      if (linear)
        linear_rgb[k * 3 + size_t(c)] = float(over_sun);
      else
        display[k * 3 + size_t(c)] = cli::to_display(over_sun, exposure);
    }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write this image format");
  const OIIO::TypeDesc type = linear ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  const OIIO::ImageSpec spec(image.width, image.height, 3, type);
  const void* data = linear ? static_cast<const void*>(linear_rgb.data()) : static_cast<const void*>(display.data());
  if (!out->open(path, spec) || !out->write_image(type, data) || !out->close())
    throw Error(path + ": " + out->geterror());
}

}  // namespace atmolut::viewer
