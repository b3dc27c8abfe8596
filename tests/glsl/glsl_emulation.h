#pragma once
// The shared GLSL of shaders/atmolut/ compiled as C++ (Bruneton 2017's device): GLM's vectors
// and functions in float, the parameter qualifiers as references, and GL 4.1's texture
// functions with its filtering rules (section 8.14 of the 4.1 core specification: LINEAR
// filtering at u w - 1/2, clamp to edge; an array layer at floor(layer + 1/2)). Include it in
// one translation unit: the GLSL's uniforms become that unit's globals.
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include <atmolut/shader_data.h>

namespace atmolut::glsl {

using namespace glm;

// A texture as the shaders see it: ShaderTexture's floats, 4 or 1 channels (1: R, 0, 0, 1).
struct Texture {
  const float* texels = nullptr;
  int width = 1, height = 1, depth = 1, channels = 4;
  vec4 at(int x, int y, int z) const {
    x = std::clamp(x, 0, width - 1);
    y = std::clamp(y, 0, height - 1);
    z = std::clamp(z, 0, depth - 1);
    const float* t = texels + ((size_t(z) * height + y) * width + x) * channels;
    return channels == 4 ? vec4(t[0], t[1], t[2], t[3]) : vec4(t[0], 0.0f, 0.0f, 1.0f);
  }
  void bind(const ShaderTexture& t) {
    texels = t.texels.data();
    width = t.width;
    height = t.height;
    depth = t.depth;
    channels = t.channels;
  }
};
struct sampler2D : Texture {};
struct sampler3D : Texture {};
struct sampler2DArray : Texture {};

namespace emulation {
// Texture reads since the last reset (textureLod and texelFetch each count 1): the cost model's
// fetches per pixel.
inline long fetches = 0;
// The lower texel and the weight of the upper along an axis of n texels at coordinate u.
inline void linear_axis(float u, int n, int& i0, float& w) {
  const float x = u * float(n) - 0.5f;
  const float f = std::floor(x);
  i0 = int(f);
  w = x - f;
}
}  // namespace emulation

inline ivec2 textureSize(const sampler2D& s, int) { return ivec2(s.width, s.height); }
inline vec4 texelFetch(const sampler2D& s, ivec2 p, int) {
  ++emulation::fetches;
  return s.at(p.x, p.y, 0);
}
inline vec4 textureLod(const sampler2D& s, vec2 uv, float) {
  ++emulation::fetches;
  int x0, y0;
  float a, b;
  emulation::linear_axis(uv.x, s.width, x0, a);
  emulation::linear_axis(uv.y, s.height, y0, b);
  return (1.0f - a) * (1.0f - b) * s.at(x0, y0, 0) + a * (1.0f - b) * s.at(x0 + 1, y0, 0) +
         (1.0f - a) * b * s.at(x0, y0 + 1, 0) + a * b * s.at(x0 + 1, y0 + 1, 0);
}
inline vec4 textureLod(const sampler3D& s, vec3 uvw, float) {
  ++emulation::fetches;
  int x0, y0, z0;
  float a, b, c;
  emulation::linear_axis(uvw.x, s.width, x0, a);
  emulation::linear_axis(uvw.y, s.height, y0, b);
  emulation::linear_axis(uvw.z, s.depth, z0, c);
  vec4 sum(0.0f);
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    const float w = (dx ? a : 1.0f - a) * (dy ? b : 1.0f - b) * (dz ? c : 1.0f - c);
    if (w != 0.0f) sum += w * s.at(x0 + dx, y0 + dy, z0 + dz);
  }
  return sum;
}
inline vec4 textureLod(const sampler2DArray& s, vec3 uvl, float) {
  ++emulation::fetches;
  int x0, y0;
  float a, b;
  emulation::linear_axis(uvl.x, s.width, x0, a);
  emulation::linear_axis(uvl.y, s.height, y0, b);
  const int layer = int(std::floor(uvl.z + 0.5f));
  return (1.0f - a) * (1.0f - b) * s.at(x0, y0, layer) + a * (1.0f - b) * s.at(x0 + 1, y0, layer) +
         (1.0f - a) * b * s.at(x0, y0 + 1, layer) + a * b * s.at(x0 + 1, y0 + 1, layer);
}

#define ATMO_CPP
#define IN(x) const x&
#define OUT(x) x&
#define INOUT(x) x&
#define uniform
#include "../../shaders/atmolut/atmolut_common.glsl"
#include "../../shaders/atmolut/atmolut_parametrization.glsl"
#include "../../shaders/atmolut/atmolut_tables.glsl"
#include "../../shaders/atmolut/atmolut_integrate.glsl"
#include "../../shaders/atmolut/atmolut_atmosphere.glsl"
#include "../../shaders/atmolut/atmolut_sky_view.glsl"
#include "../../shaders/methods/atmolut_methods.glsl"
#undef uniform
#undef IN
#undef OUT
#undef INOUT

}  // namespace atmolut::glsl
