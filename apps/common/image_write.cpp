#include "image_write.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <atmolut/error.h>

#include "display.h"

namespace atmolut::cli {

bool is_exr_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string tail = path.substr(path.size() - 4);
  for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  return tail == ".exr";
}

void check_writable_image_path(const std::string& path) {
  if (path.empty()) throw Error("--out: an image path is needed");
  if (!OIIO::ImageOutput::create(path)) throw Error(path + ": cannot write this image format (use .png or .exr)");
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  const std::string dir = folder.empty() ? "." : folder.string();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(path + ": the folder " + dir + " does not exist");
  if (access(dir.c_str(), W_OK) != 0) throw Error(path + ": the folder " + dir + " is not writable");
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a folder, not an image file");
}

double write_over_sun_image(const std::string& path, const std::vector<float>& over_sun, int width, int height,
                            std::optional<double> exposure) {
  const size_t pixels = size_t(width) * size_t(height);
  if (over_sun.size() != pixels * 3) throw Error(path + ": image of " + std::to_string(over_sun.size()) +
                                                 " floats for " + std::to_string(width) + "x" + std::to_string(height));
  const bool linear = is_exr_path(path);
  std::vector<unsigned char> display(linear ? 0 : pixels * 3);
  const double e = linear ? 0.0 : (exposure ? *exposure : auto_exposure(over_sun.data(), pixels, 3));
  if (!linear) {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t k = size_t(y) * size_t(width) + size_t(x);
        const auto code = to_display(over_sun[k * 3], over_sun[k * 3 + 1], over_sun[k * 3 + 2], e, x, y);
        std::copy(code.begin(), code.end(), display.begin() + std::ptrdiff_t(k * 3));
      }
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write this image format");
  const OIIO::TypeDesc type = linear ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  const OIIO::ImageSpec spec(width, height, 3, type);
  const void* data = linear ? static_cast<const void*>(over_sun.data()) : static_cast<const void*>(display.data());
  if (!out->open(path, spec) || !out->write_image(type, data) || !out->close())
    throw Error(path + ": " + out->geterror());
  return e;
}

}  // namespace atmolut::cli
