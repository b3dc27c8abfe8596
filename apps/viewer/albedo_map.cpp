#include "albedo_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <OpenImageIO/imageio.h>

#include <atmolut/error.h>

namespace atmolut::viewer {

namespace {

double srgb_to_linear(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }
double linear_to_srgb(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055; }

bool is_exr(const std::string& path) {
  if (path.size() < 4) return false;
  std::string tail = path.substr(path.size() - 4);
  for (char& c : tail) c = char(std::tolower(static_cast<unsigned char>(c)));
  return tail == ".exr";
}

}  // namespace

glm::dvec2 AlbedoMap::albedo_map_uv(const glm::dvec3& n) {
  const double longitude = std::atan2(n.x, n.z);
  const double latitude = std::asin(std::clamp(n.y / std::sqrt(glm::dot(n, n)), -1.0, 1.0));
  return glm::dvec2(0.5 + longitude / (2.0 * std::numbers::pi), 0.5 - latitude / std::numbers::pi);
}

Rgb AlbedoMap::sample_uv(double u, double v) const {
  if (empty()) return Rgb(0.0);
  const double x = u * width - 0.5, y = v * height - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y);
  const double fx = x - x0, fy = y - y0;
  const auto texel = [&](long i, long j) {
    i = ((i % width) + width) % width;  // GL_REPEAT
    j = std::clamp(j, 0L, long(height) - 1);  // GL_CLAMP_TO_EDGE
    const float* p = &rgb[(size_t(j) * size_t(width) + size_t(i)) * 3];
    return Rgb(p[0], p[1], p[2]);
  };
  const long i = long(x0), j = long(y0);
  return (1.0 - fy) * ((1.0 - fx) * texel(i, j) + fx * texel(i + 1, j)) +
         fy * ((1.0 - fx) * texel(i, j + 1) + fx * texel(i + 1, j + 1));
}

AlbedoMap load_albedo_map(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int channels = spec.nchannels;
  if (spec.width < 1 || spec.height < 1 || (channels != 1 && channels < 3))
    throw Error(path + ": an albedo map needs 1 (grey) or 3 or more channels (RGB)");
  std::vector<float> pixels(size_t(spec.width) * size_t(spec.height) * size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data())) throw Error(path + ": " + in->geterror());
  const std::string space = spec.get_string_attribute("oiio:ColorSpace");
  const bool srgb = spec.format.basetype == OIIO::TypeDesc::UINT8 || spec.format.basetype == OIIO::TypeDesc::UINT16 ||
                    space == "sRGB" || space == "srgb_rec709_scene";
  in->close();
  AlbedoMap map;
  map.width = spec.width;
  map.height = spec.height;
  map.rgb.resize(size_t(map.width) * size_t(map.height) * 3);
  for (size_t k = 0; k < size_t(map.width) * size_t(map.height); ++k)
    for (int c = 0; c < 3; ++c) {
      const double s = pixels[k * size_t(channels) + size_t(channels == 1 ? 0 : c)];
      map.rgb[k * 3 + size_t(c)] = float(srgb ? srgb_to_linear(std::clamp(s, 0.0, 1.0)) : std::max(s, 0.0));
    }
  return map;
}

void write_albedo_map(const std::string& path, const AlbedoMap& map) {
  if (map.empty() || map.rgb.size() != size_t(map.width) * size_t(map.height) * 3) throw Error(path + ": an empty map");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write this image format");
  const bool linear = is_exr(path);
  OIIO::ImageSpec spec(map.width, map.height, 3, linear ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", linear ? "Linear" : "sRGB");
  std::vector<float> pixels(map.rgb.size());
  for (size_t k = 0; k < pixels.size(); ++k)
    pixels[k] = linear ? map.rgb[k] : float(linear_to_srgb(std::clamp(double(map.rgb[k]), 0.0, 1.0)));
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()) || !out->close())
    throw Error(path + ": " + out->geterror());
}

}  // namespace atmolut::viewer
