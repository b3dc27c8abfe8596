#include "image_io.h"

#include "image_write.h"

namespace atmolut::viewer {

void write_screenshot(const std::string& path, const LinearImage& image, const Rgb& solar_irradiance,
                      std::optional<double> exposure) {
  const size_t pixels = size_t(image.width) * size_t(image.height);
  std::vector<float> over_sun(pixels * 3);
  for (size_t k = 0; k < pixels; ++k)
    for (size_t c = 0; c < 3; ++c) over_sun[k * 3 + c] = float(double(image.rgba[k * 4 + c]) / solar_irradiance[int(c)]);
  cli::write_over_sun_image(path, over_sun, image.width, image.height, exposure);
}

}  // namespace atmolut::viewer
