#pragma once
// The ground's albedo map, GL-free: read and written through OpenImageIO, and sampled on the CPU
// by the same rule as the viewer's shader (scene_gl.cpp's viewer_ground_albedo).
//
// The rule, one definition for both languages (the GLSL twin is held to it by the parity tests):
// a ground point's unit direction n from the planet's centre (world axes, objects.h's frame:
// +y the pole) has longitude atan2(n.x, n.z) and latitude asin(n.y); the map is equirectangular,
//   u = 0.5 + longitude / (2 pi),  v = 0.5 - latitude / pi   (v = 0 at +y: the image's top row),
// sampled bilinearly between texel centres ((i + 0.5) / width, (j + 0.5) / height), wrapping in
// u and clamped in v: GL_LINEAR with GL_REPEAT on s and GL_CLAMP_TO_EDGE on t, the image's row j
// uploaded as the texture's row j.
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <atmolut/params.h>

namespace atmolut::viewer {

struct AlbedoMap {
  int width = 0, height = 0;
  std::vector<float> rgb;  // linear albedo, 3 floats a texel, row 0 at the top (+y)

  bool empty() const { return rgb.empty(); }
  // The bilinear sample at texture coordinates (u, v) by the rule above.
  Rgb sample_uv(double u, double v) const;
  // The albedo of the ground point in the unit direction n.
  Rgb sample(const glm::dvec3& n) const { const glm::dvec2 uv = albedo_map_uv(n); return sample_uv(uv.x, uv.y); }
  static glm::dvec2 albedo_map_uv(const glm::dvec3& n);
};

// Any image OpenImageIO reads: 1 channel (grey) or 3 or more (RGB); an 8-bit or 16-bit file, or
// one whose colour space says sRGB, is decoded from sRGB to linear, floats are taken as linear.
// Throws Error.
AlbedoMap load_albedo_map(const std::string& path);
// .exr: linear float (half); any other extension: 8-bit sRGB-encoded. Throws Error.
void write_albedo_map(const std::string& path, const AlbedoMap& map);

}  // namespace atmolut::viewer
