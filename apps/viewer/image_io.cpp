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

void write_screenshot(const std::string& path, const LinearImage& image, const Rgb& solar_irradiance,
                      std::optional<double> exposure) {
  const size_t pixels = size_t(image.width) * size_t(image.height);
  const bool linear = ends_with_exr(path);
  std::vector<float> over_sun(pixels * 3);
  for (size_t k = 0; k < pixels; ++k)
    for (size_t c = 0; c < 3; ++c) over_sun[k * 3 + c] = float(double(image.rgba[k * 4 + c]) / solar_irradiance[int(c)]);
  std::vector<unsigned char> display(linear ? 0 : pixels * 3);
  if (!linear) {
    const double e = exposure ? *exposure : cli::auto_exposure(over_sun.data(), pixels, 3);
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const size_t k = size_t(y) * size_t(image.width) + size_t(x);
        const auto code = cli::to_display(over_sun[k * 3], over_sun[k * 3 + 1], over_sun[k * 3 + 2], e, x, y);
        std::copy(code.begin(), code.end(), display.begin() + std::ptrdiff_t(k * 3));
      }
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write this image format");
  const OIIO::TypeDesc type = linear ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  const OIIO::ImageSpec spec(image.width, image.height, 3, type);
  const void* data = linear ? static_cast<const void*>(over_sun.data()) : static_cast<const void*>(display.data());
  if (!out->open(path, spec) || !out->write_image(type, data) || !out->close())
    throw Error(path + ": " + out->geterror());
}

}  // namespace atmolut::viewer
