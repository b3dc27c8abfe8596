#pragma once
// What the shaders in shaders/atmolut/ read, laid out from a LutSet: the textures (as float
// arrays, in GL's row order) and the uniform values of the `atmo` parameter struct, each by the
// name the GLSL gives it. GL-free: atmolut::gl uploads this, the tests hand the same arrays to
// the GLSL compiled as C++, and an engine with its own renderer uploads it itself
// (docs/shaders.md says the formats and the packing).
#include <cstddef>
#include <string>
#include <vector>

#include "atmolut/lut_set.h"

namespace atmolut {

// A texture's shape: a 2D texture, a 3D texture, or a 2D array of `depth` layers.
enum class ShaderTextureKind { texture_2d, texture_3d, texture_2d_array };

struct ShaderTexture {
  std::string name;  // the GLSL sampler's name, e.g. "atmo_scattering0"
  ShaderTextureKind kind = ShaderTextureKind::texture_2d;
  int width = 1, height = 1, depth = 1;
  int channels = 4;          // 4 (RGBA) or 1 (R)
  bool present = true;       // false: a 1 x 1 placeholder the shader never reads (bind it anyway)
  // Kept float32 at ShaderTextureFormat::float16 too (the optical-depth table, as in the files):
  // half a log column's spacing near ln 15 is 0.4 % of the column, 4 % of a transmittance of 1e-4.
  bool always_float32 = false;
  // width * height * depth * channels floats, x fastest, then y, then z (layer), then channel
  // innermost: what glTexImage3D takes with GL_RGBA / GL_FLOAT.
  std::vector<float> texels;
  // Sampled with linear filtering, clamp to edge, no mipmaps; every texture is.
};

// One uniform: `name` is the GLSL's, e.g. "atmo.bottom_radius", "atmo.channel_extinction[2]".
// Floats go to glUniform{1,2,3,4}f by their count; ints to glUniform{1,4}i.
struct ShaderUniform {
  std::string name;
  bool is_int = false;
  std::vector<float> f;  // 1 to 4 values, when !is_int
  std::vector<int> i;    // 1 to 4 values, when is_int
};

// Texture formats an uploader may choose: float32 is what the tests' error figures are for;
// float16 halves the in-scatter tables' bytes for an error of about 1 % (docs/shaders.md).
enum class ShaderTextureFormat { float32, float16 };

struct ShaderData {
  std::vector<ShaderTexture> textures;
  std::vector<ShaderUniform> uniforms;
  // "#define ATMO_HAS_... true|false" lines for what the set holds: put them before the shared
  // GLSL to compile a program for this set alone (optional; without them the shaders test the
  // uniforms).
  std::string defines;
  // The texture with this sampler name (throws Error if absent).
  const ShaderTexture& texture(const std::string& name) const;
  const ShaderUniform& uniform(const std::string& name) const;
  // Bytes of the present textures at a format (what the GPU holds).
  std::size_t texture_bytes(ShaderTextureFormat format = ShaderTextureFormat::float32) const;
};

// Everything the shaders need to evaluate this set. Throws Error for a set the shaders cannot
// evaluate (more than 4 quantities in a table, a texture axis past GL's guaranteed 2048).
ShaderData shader_data(const LutSet& luts);

// The GLSL sources in the order an engine concatenates them (after its own #version line), as
// embedded strings: shaders/atmolut/*.glsl at build time.
struct ShaderSource {
  const char* file;  // "atmolut_common.glsl", ...
  const char* text;
};
const std::vector<ShaderSource>& shader_sources();
// All of them joined in order.
std::string shader_library_source();

}  // namespace atmolut
