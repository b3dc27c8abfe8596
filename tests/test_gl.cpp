// atmolut::gl on a headless context: the context itself, textures from a hand-made ShaderData
// read back exactly with texelFetch, linear filtering halfway between texels, texture_bytes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <gtest/gtest.h>

#include <atmolut/error.h>
#include <atmolut/gl.h>

#include "gl_test_context.h"
#include "render_target.h"

using namespace atmolut;
using namespace atmolut::gl;

namespace {

// A texture whose texel (x, y, z), channel c holds a distinct value exact in float32 and float16.
ShaderTexture make_texture(const std::string& name, ShaderTextureKind kind, int w, int h, int d, int channels) {
  ShaderTexture t;
  t.name = name;
  t.kind = kind;
  t.width = w;
  t.height = h;
  t.depth = d;
  t.channels = channels;
  for (int z = 0; z < d; ++z)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < channels; ++c) t.texels.push_back(float(1 + x + 8 * y + 64 * z) + 0.25f * float(c));
  return t;
}

float texel(const ShaderTexture& t, int x, int y, int z, int c) {
  return t.texels[size_t(((z * t.height + y) * t.width + x) * t.channels + c)];
}

const char* sampler_type(ShaderTextureKind kind) {
  switch (kind) {
    case ShaderTextureKind::texture_2d: return "sampler2D";
    case ShaderTextureKind::texture_3d: return "sampler3D";
    default: return "sampler2DArray";
  }
}

// Renders one texel per probe: texelFetch at probe k when `fetch`, else textureLod at the
// coordinates coords[k] (normalised; the layer of a 2D array as its index).
std::vector<glm::vec4> probe(const GlAtmosphere& atmosphere, const ShaderTexture& t, bool fetch,
                             const std::vector<glm::vec3>& coords) {
  const bool is_2d = t.kind == ShaderTextureKind::texture_2d;
  const std::string lookup = fetch ? (is_2d ? "texelFetch(tex, ivec2(q.xy), 0)" : "texelFetch(tex, ivec3(q), 0)")
                                   : (is_2d ? "textureLod(tex, q.xy, 0.0)" : "textureLod(tex, q, 0.0)");
  const std::string fs = std::string("#version 410 core\n") + "uniform " + sampler_type(t.kind) + " " + t.name +
                         ";\n#define tex " + t.name +
                         "\nuniform vec3 probes[8];\nout vec4 colour;\n"
                         "void main() { vec3 q = probes[int(gl_FragCoord.x)]; colour = " + lookup + "; }\n";
  const GlProgram program(fullscreen_triangle_vertex_source(), fs, "probe " + t.name);
  // Made before bind(): making a texture changes the binding of the active unit.
  const atmolut::gl::detail::FloatTarget target(int(coords.size()), 1, 1);
  atmosphere.bind(program.id());
  const GLint location = glGetUniformLocation(program.id(), "probes");
  std::vector<float> flat;
  for (const glm::vec3& c : coords) flat.insert(flat.end(), {c.x, c.y, c.z});
  glUniform3fv(location, GLsizei(coords.size()), flat.data());
  target.bind();
  GLuint vao = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDeleteVertexArrays(1, &vao);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check_gl_error("probe draw");
  const std::vector<float> out = target.read(0);
  std::vector<glm::vec4> result;
  for (size_t k = 0; k < coords.size(); ++k) result.emplace_back(out[4 * k], out[4 * k + 1], out[4 * k + 2], out[4 * k + 3]);
  return result;
}

ShaderData sample_data() {
  ShaderData data;
  data.textures.push_back(make_texture("atmo_test_2d", ShaderTextureKind::texture_2d, 5, 3, 1, 4));
  data.textures.push_back(make_texture("atmo_test_3d", ShaderTextureKind::texture_3d, 4, 3, 2, 4));
  data.textures.push_back(make_texture("atmo_test_array", ShaderTextureKind::texture_2d_array, 3, 2, 3, 1));
  data.textures.push_back(make_texture("atmo_test_r2d", ShaderTextureKind::texture_2d, 7, 2, 1, 1));
  ShaderTexture absent;
  absent.name = "atmo_test_absent";
  absent.present = false;
  data.textures.push_back(absent);
  return data;
}

}  // namespace

TEST(GlContext, IsOpenGl41CoreWithoutErrors) {
  const GlContext& context = test_context();
  EXPECT_FALSE(context.renderer().empty());
  EXPECT_FALSE(context.version().empty());
  EXPECT_TRUE(context.major_version() > 4 || (context.major_version() == 4 && context.minor_version() >= 1))
      << context.version();
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  EXPECT_NO_THROW(check_gl_error("making the context"));
  std::printf("renderer: %s; version: %s; platform: %s\n", context.renderer().c_str(), context.version().c_str(),
              context.platform().c_str());
}

TEST(GlAtmosphere, TexelFetchReadsEveryKindExactly) {
  test_context();
  const ShaderData data = sample_data();
  const GlAtmosphere atmosphere(data);
  for (size_t k = 0; k + 1 < data.textures.size(); ++k) {
    const ShaderTexture& t = data.textures[k];
    // Corners and an inside texel of every layer.
    std::vector<glm::vec3> at;
    for (int z = 0; z < t.depth; ++z) {
      at.emplace_back(0, 0, z);
      at.emplace_back(t.width - 1, t.height - 1, z);
      at.emplace_back(t.width / 2, t.height / 2, z);
    }
    at.resize(std::min<size_t>(at.size(), 8));
    const std::vector<glm::vec4> got = probe(atmosphere, t, true, at);
    for (size_t p = 0; p < at.size(); ++p) {
      const int x = int(at[p].x), y = int(at[p].y), z = int(at[p].z);
      for (int c = 0; c < 4; ++c) {
        // GL_RED reads as (r, 0, 0, 1).
        const float expected = c < t.channels ? texel(t, x, y, z, c) : (c == 3 ? 1.0f : 0.0f);
        EXPECT_EQ(got[p][c], expected) << t.name << " texel " << x << "," << y << "," << z << " channel " << c;
      }
    }
  }
  const std::vector<glm::vec4> absent = probe(atmosphere, data.textures.back(), true, {glm::vec3(0)});
  EXPECT_EQ(absent[0], glm::vec4(0, 0, 0, 0));
}

TEST(GlAtmosphere, LinearFilteringHalfwayGivesTheMean) {
  test_context();
  const ShaderData data = sample_data();
  const GlAtmosphere atmosphere(data);
  for (size_t k = 0; k + 1 < data.textures.size(); ++k) {
    const ShaderTexture& t = data.textures[k];
    const float w = float(t.width), h = float(t.height), d = float(t.depth);
    const bool is_3d = t.kind == ShaderTextureKind::texture_3d;
    // Halfway between texels (1, 1, 1) and (2, 1, 1) along x; between (1,0,0) and (1,1,0) along y.
    const float z = is_3d ? 1.5f / d : 1.0f;
    const std::vector<glm::vec3> at = {{2.0f / w, 1.5f / h, z}, {1.5f / w, 1.0f / h, is_3d ? 0.5f / d : 0.0f}};
    const std::vector<glm::vec4> got = probe(atmosphere, t, false, at);
    const int layer = t.kind == ShaderTextureKind::texture_2d ? 0 : 1;
    for (int c = 0; c < t.channels; ++c) {
      const double mean_x = 0.5 * (double(texel(t, 1, 1, layer, c)) + texel(t, 2, 1, layer, c));
      const double mean_y = 0.5 * (double(texel(t, 1, 0, 0, c)) + texel(t, 1, 1, 0, c));
      EXPECT_NEAR(got[0][c], mean_x, 1e-6 * mean_x) << t.name << " channel " << c;
      EXPECT_NEAR(got[1][c], mean_y, 1e-6 * mean_y) << t.name << " channel " << c;
    }
  }
}

TEST(GlAtmosphere, Float16HalvesTheBytesAndKeepsSmallValues) {
  test_context();
  const ShaderData data = sample_data();
  const GlAtmosphere full(data), half(data, ShaderTextureFormat::float16);
  const size_t floats = 5 * 3 * 4 + 4 * 3 * 2 * 4 + 3 * 2 * 3 + 7 * 2;  // the absent texture counts 0
  EXPECT_EQ(full.texture_bytes(), floats * 4);
  EXPECT_EQ(half.texture_bytes(), floats * 2);
  EXPECT_EQ(full.texture_count(), data.textures.size());
  const ShaderTexture& t = data.textures[1];
  const std::vector<glm::vec4> got = probe(half, t, true, {glm::vec3(3, 2, 1)});
  for (int c = 0; c < 4; ++c) EXPECT_EQ(got[0][c], texel(t, 3, 2, 1, c)) << c;  // < 2048: exact in half
}

TEST(GlAtmosphere, RejectsInconsistentOrOversizedTextures) {
  test_context();
  ShaderData data;
  data.textures.push_back(make_texture("atmo_short", ShaderTextureKind::texture_2d, 2, 2, 1, 4));
  data.textures.back().texels.pop_back();
  try {
    GlAtmosphere a(data);
    FAIL() << "no error for a short texel array";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("atmo_short"), std::string::npos) << e.what();
  }
  GLint max_3d = 0;
  glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max_3d);
  ShaderTexture big;
  big.name = "atmo_too_deep";
  big.kind = ShaderTextureKind::texture_3d;
  big.depth = max_3d + 1;
  big.channels = 1;
  big.texels.assign(size_t(big.depth), 0.0f);
  data.textures = {big};
  try {
    GlAtmosphere a(data);
    FAIL() << "no error for a 3D texture deeper than GL_MAX_3D_TEXTURE_SIZE";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("atmo_too_deep"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("GL_MAX_3D_TEXTURE_SIZE"), std::string::npos) << e.what();
  }
}

TEST(GlProgram, ErrorCarriesTheInfoLog) {
  test_context();
  try {
    GlProgram p(fullscreen_triangle_vertex_source(), "#version 410 core\nvoid main() { undeclared = 1.0; }\n",
                "broken");
    FAIL() << "a broken shader compiled";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("broken"), std::string::npos) << what;
    EXPECT_NE(what.find("undeclared"), std::string::npos) << what;
  }
}
