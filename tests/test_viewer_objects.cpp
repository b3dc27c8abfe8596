// atmolut-viewer's objects, GL-free: the glTF loader and writer, the placement on the ground, the
// CPU's ray-mesh geometry against the closed forms of a sphere, and the generated albedo map.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <atmolut/accuracy.h>
#include <atmolut/atmolut.h>
#include <atmolut/gl.h>

#include "assets/procedural.h"
#include "gl_test_context.h"
#include "image_io.h"
#include "objects.h"
#include "objects_gl.h"
#include "scene.h"
#include "scene_gl.h"

namespace atmolut {
namespace {

std::string scratch_dir(const char* name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("atmolut_viewer_objects_" + std::string(name));
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Near root of the ray with a sphere, < 0 where it misses.
double sphere_hit(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& center, double radius) {
  const glm::dvec3 oc = origin - center;
  const double b = glm::dot(oc, dir), c = glm::dot(oc, oc) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return -1.0;
  const double q = -b - std::sqrt(disc);
  return q > 0.0 ? q : c / q;  // c / q: the same root without cancellation where b > 0
}

TEST(ViewerObjects, GltfWrittenAndLoadedBackBitForBit) {
  viewer::Model model;
  model.meshes.push_back(viewer::sphere_mesh(1500.0, 12, 24, glm::dvec3(0.0, 1500.0, 0.0)));
  model.meshes.push_back(viewer::mountain_mesh(5000.0, 2500.0, 8, 16, 60.0));
  viewer::update_bounds(model);
  const std::string path = scratch_dir("gltf") + "/two.gltf";
  viewer::write_gltf(path, model);
  ASSERT_TRUE(std::filesystem::exists(scratch_dir("gltf") + "/two.bin"));
  const viewer::Model loaded = viewer::load_gltf(path);
  ASSERT_EQ(loaded.meshes.size(), 2u);
  for (size_t m = 0; m < 2; ++m) {
    const viewer::Mesh &a = model.meshes[m], &b = loaded.meshes[m];
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.uvs, b.uvs);
    ASSERT_EQ(a.normals.size(), b.normals.size());
    for (size_t i = 0; i < a.normals.size(); ++i) EXPECT_LT(glm::length(a.normals[i] - b.normals[i]), 1e-6f);
    EXPECT_EQ(a.albedo, b.albedo);
  }
  EXPECT_EQ(loaded.bounds_min, model.bounds_min);
  EXPECT_EQ(loaded.bounds_max, model.bounds_max);
  EXPECT_THROW(viewer::load_gltf(scratch_dir("gltf") + "/missing.gltf"), Error);
}

TEST(ViewerObjects, PlacementStandsOnTheGroundSphere) {
  const AtmosphereParams p = preset("earth");
  EXPECT_LT(glm::length(viewer::ground_direction(0.0, 0.0) - glm::dvec3(0.0, 0.0, 1.0)), 1e-15);
  viewer::Placement place;
  place.latitude_deg = 30.0;
  place.longitude_deg = -40.0;
  place.height_m = 12.0;
  place.heading_deg = 25.0;
  const glm::dmat4 m = viewer::object_to_world(place, p.bottom_radius);
  const glm::dvec3 x(m[0]), y(m[1]), z(m[2]), origin(m[3]);
  EXPECT_NEAR(glm::length(origin), p.bottom_radius + 12.0, 1e-6);
  EXPECT_LT(glm::length(y - viewer::ground_direction(30.0, -40.0)), 1e-12);  // +y is the zenith
  EXPECT_NEAR(glm::dot(x, y), 0.0, 1e-12);
  EXPECT_NEAR(glm::dot(x, z), 0.0, 1e-12);
  EXPECT_LT(glm::length(glm::cross(x, y) - z), 1e-12);  // right-handed, as glTF's frame
  // The default object stands 28 km ahead of the horizon cameras (+x) and 11 km to their left (+y).
  const glm::dvec3 at(viewer::object_to_world(viewer::default_placement(p), p.bottom_radius)[3]);
  EXPECT_NEAR(at.x, 28e3, 30.0);
  EXPECT_NEAR(at.y, 11e3, 30.0);
}

// Rays at a sphere mesh land between the sphere and its inner sphere (procedural.h's sag bound),
// through the placement and the file.
TEST(ViewerObjects, RayMeshHitsWithinTheTessellationsSag) {
  const AtmosphereParams p = preset("earth");
  const double radius = 1500.0;
  const int rings = 24, segments = 48;
  viewer::Model model;
  model.meshes.push_back(viewer::sphere_mesh(radius, rings, segments, glm::dvec3(0.0, radius, 0.0)));
  const std::string path = scratch_dir("sag") + "/sphere.gltf";
  viewer::write_gltf(path, model);
  viewer::Placement place;
  place.longitude_deg = 0.2;
  const std::vector<viewer::PlacedModel> objects = {{std::make_shared<const viewer::Model>(viewer::load_gltf(path)), place}};
  const viewer::ObjectGeometry geometry(objects, p.bottom_radius);
  const glm::dmat4 m = viewer::object_to_world(place, p.bottom_radius);
  const glm::dvec3 center(m * glm::dvec4(0.0, radius, 0.0, 1.0));
  const double inner = viewer::sphere_inner_radius(radius, rings, segments);
  std::printf("sphere mesh %d x %d of radius %.0f m: inner radius %.2f m (sag %.2f m)\n", rings, segments, radius, inner,
              radius - inner);
  const glm::dvec3 camera(0.0, 0.0, p.bottom_radius + 300.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0;
  double worst_normal = 0.0;
  for (int k = 0; k < 2000; ++k) {
    // Aim within 1.1 radii of the centre: some miss, some graze.
    const glm::dvec3 target = center + 1.1 * radius * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 dir = glm::normalize(target - camera);
    const double outer_t = sphere_hit(camera, dir, center, radius), inner_t = sphere_hit(camera, dir, center, inner);
    const viewer::ObjectHit hit = geometry.intersect(camera, dir, 1e9);
    if (outer_t < 0.0) {
      EXPECT_LT(hit.distance, 0.0) << k;  // outside the outer sphere: no facet
      continue;
    }
    if (inner_t > 0.0) {
      ASSERT_GT(hit.distance, 0.0) << k;  // through the inner sphere: some facet
    }
    if (hit.distance < 0.0) continue;   // between the two spheres' silhouettes: either
    ++hits;
    EXPECT_GE(hit.distance, outer_t - 1e-6) << k;
    if (inner_t > 0.0) {
      EXPECT_LE(hit.distance, inner_t + 1e-6) << k;
      // The vertex normals are radial, and hit - centre = sum w_i R n_i: the interpolated
      // normal is the radial one at the hit itself (this checks the barycentrics).
      const glm::dvec3 radial = glm::normalize(camera + hit.distance * dir - center);
      worst_normal = std::max(worst_normal, std::acos(std::min(glm::dot(radial, hit.normal), 1.0)));
    }
  }
  std::printf("ray-mesh: %d hits, the largest normal angle %.4f rad\n", hits, worst_normal);
  EXPECT_GT(hits, 800);
  EXPECT_LT(worst_normal, 1e-7);
}

// The sphere mesh's shadow along rays that cross its shadow cylinder far behind it: each
// interval lies between the chords of the outer and the inner cylinder; shadow rays from
// points on the axis behind it are blocked, from points beside it are not.
TEST(ViewerObjects, ShadowIntervalsWithinTheSpheresCylinders) {
  const AtmosphereParams p = preset("earth");
  const double radius = 1500.0;
  const int rings = 24, segments = 48;
  viewer::Placement place;
  place.longitude_deg = 0.2;
  const std::vector<viewer::PlacedModel> objects = {
      {std::make_shared<const viewer::Model>(viewer::Model{{viewer::sphere_mesh(radius, rings, segments, glm::dvec3(0.0, radius, 0.0))}}),
       place}};
  const viewer::ObjectGeometry geometry(objects, p.bottom_radius);
  const glm::dmat4 m = viewer::object_to_world(place, p.bottom_radius);
  const glm::dvec3 center(m * glm::dvec4(0.0, radius, 0.0, 1.0));
  const double inner = viewer::sphere_inner_radius(radius, rings, segments);
  const glm::dvec3 sun = glm::normalize(glm::dvec3(-0.9, 0.2, 0.3));
  // Rays crossing the axis 20 km behind the sphere, from 30 km to the side, at random angles.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const glm::dvec3 side = glm::normalize(glm::cross(sun, glm::dvec3(0.0, 0.0, 1.0)));
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    const glm::dvec3 through = center - 20e3 * sun + 1.3 * radius * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 origin = through + 30e3 * side + 5e3 * glm::dvec3(unit(rng), unit(rng), unit(rng));
    const glm::dvec3 dir = glm::normalize(through - origin);
    const std::vector<viewer::Interval> parts = geometry.shadowed_intervals(origin, dir, 1e6, sun);
    // The chord of the cylinder of radius q about the axis through `center` along the sun.
    const auto chord = [&](double q, double& a, double& b) {
      const glm::dvec3 o = origin - center;
      const glm::dvec3 op = o - glm::dot(o, sun) * sun, dp = dir - glm::dot(dir, sun) * sun;
      const double A = glm::dot(dp, dp), B = glm::dot(op, dp), C = glm::dot(op, op) - q * q;
      const double disc = B * B - A * C;
      if (disc < 0.0) return false;
      a = (-B - std::sqrt(disc)) / A;
      b = (-B + std::sqrt(disc)) / A;
      return true;
    };
    double oa = 0, ob = 0, ia = 0, ib = 0;
    const bool outer_hit = chord(radius, oa, ob), inner_hit = chord(inner, ia, ib);
    if (!outer_hit) {
      EXPECT_TRUE(parts.empty()) << k;
      continue;
    }
    if (inner_hit) {
      ASSERT_EQ(parts.size(), 1u) << k;
    }
    if (parts.empty()) continue;
    ASSERT_EQ(parts.size(), 1u) << k;  // a convex caster: one interval
    EXPECT_GE(parts[0].begin, oa - 1e-6) << k;
    EXPECT_LE(parts[0].end, ob + 1e-6) << k;
    if (inner_hit) {
      EXPECT_LE(parts[0].begin, ia + 1e-6) << k;
      EXPECT_GE(parts[0].end, ib - 1e-6) << k;
    }
    ++checked;
  }
  EXPECT_GT(checked, 150);
  // Shadow rays.
  EXPECT_TRUE(geometry.occluded(center - 5e3 * sun, sun));
  EXPECT_FALSE(geometry.occluded(center - 5e3 * sun + 1.05 * radius * side, sun));
  EXPECT_FALSE(geometry.occluded(center + 2.0 * radius * sun, sun));
}

TEST(ViewerObjects, GeneratedAlbedoMapIsPlausibleAndRoundTrips) {
  const viewer::AlbedoMap map = viewer::continents_albedo(256, 128);
  double lo = 1.0, hi = 0.0;
  int ocean = 0;
  for (size_t k = 0; k < map.rgb.size(); k += 3) {
    for (int c = 0; c < 3; ++c) {
      lo = std::min(lo, double(map.rgb[k + size_t(c)]));
      hi = std::max(hi, double(map.rgb[k + size_t(c)]));
    }
    ocean += map.rgb[k + 2] > map.rgb[k] + 0.02f;  // bluer than red: water
  }
  const double ocean_fraction = double(ocean) / double(map.rgb.size() / 3);
  std::printf("albedo map 256x128: channels within [%.3f, %.3f], ocean %.0f %%\n", lo, hi, 100.0 * ocean_fraction);
  EXPECT_GE(lo, 0.05 - 1e-7);
  EXPECT_LE(hi, 0.4 + 1e-7);
  EXPECT_GT(ocean_fraction, 0.25);
  EXPECT_LT(ocean_fraction, 0.8);
  const Rgb home = map.sample(glm::dvec3(0.0, 0.0, 1.0));  // under the horizon cameras: land
  EXPECT_GT(home.g, home.b);
  // The rule: a texel's centre gives the texel; u wraps.
  const float* t = &map.rgb[(size_t(5) * 256 + 7) * 3];
  EXPECT_NEAR(map.sample_uv(7.5 / 256, 5.5 / 128).r, t[0], 1e-7);
  EXPECT_NEAR(map.sample_uv(1.0 + 7.5 / 256, 5.5 / 128).g, t[1], 1e-7);
  const glm::dvec2 uv = viewer::AlbedoMap::albedo_map_uv(viewer::ground_direction(10.0, -30.0));
  EXPECT_NEAR(uv.x, 0.5 - 30.0 / 360.0, 1e-12);
  EXPECT_NEAR(uv.y, 0.5 - 10.0 / 180.0, 1e-12);
  // Files: 8-bit sRGB within half a code of sRGB, half-float EXR within 1e-3.
  const std::string dir = scratch_dir("albedo");
  viewer::write_albedo_map(dir + "/a.png", map);
  viewer::write_albedo_map(dir + "/a.exr", map);
  const viewer::AlbedoMap png = viewer::load_albedo_map(dir + "/a.png"), exr = viewer::load_albedo_map(dir + "/a.exr");
  ASSERT_EQ(png.rgb.size(), map.rgb.size());
  ASSERT_EQ(exr.rgb.size(), map.rgb.size());
  double png_err = 0.0, exr_err = 0.0;
  for (size_t k = 0; k < map.rgb.size(); ++k) {
    png_err = std::max(png_err, std::abs(double(png.rgb[k]) / map.rgb[k] - 1.0));
    exr_err = std::max(exr_err, std::abs(double(exr.rgb[k]) / map.rgb[k] - 1.0));
  }
  std::printf("albedo map files: png relative error %.2e, exr %.2e\n", png_err, exr_err);
  EXPECT_LT(png_err, 0.02);  // half a code of 255 at sRGB 0.25 (albedo 0.05): 0.8 %
  EXPECT_LT(exr_err, 1e-3);
}


// ---- On the GL driver (llvmpipe in CI): the objects' pixels against the CPU's exact geometry.

constexpr int kWidth = 96, kHeight = 54;

// The generated scene, made in memory: the mountain at the default placement and a coarse
// continents map.
const viewer::SceneContent& test_content(const AtmosphereParams& params) {
  static const viewer::SceneContent content = [&] {
    viewer::SceneContent c;
    viewer::Model mountain;
    mountain.meshes.push_back(viewer::mountain_mesh(5000.0, 2500.0, 32, 72, 60.0));
    viewer::update_bounds(mountain);
    c.objects.push_back({std::make_shared<const viewer::Model>(mountain), viewer::default_placement(params)});
    c.albedo = viewer::continents_albedo(512, 256);
    return c;
  }();
  return content;
}

Rgb image_pixel(const viewer::LinearImage& image, int x, int y) {
  const float* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
  return Rgb(p[0], p[1], p[2]);
}
float image_alpha(const viewer::LinearImage& image, int x, int y) {
  return image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4 + 3];
}

// Writes a frame into $ATMOLUT_TEST_IMAGES (when set) to look at.
void maybe_write(const viewer::LinearImage& image, const LutSet& luts, const std::string& name) {
  const char* dir = std::getenv("ATMOLUT_TEST_IMAGES");
  if (!dir) return;
  viewer::write_screenshot(std::string(dir) + "/" + name + ".png", image, luts.params().solar_irradiance, 10.0);
}

viewer::LinearImage cpu_image(const LutSet& luts, const ViewPreset& view, int width, int height,
                              const viewer::CpuScene& scene, std::vector<viewer::ScenePixel>* pixels = nullptr) {
  viewer::LinearImage image{width, height, std::vector<float>(size_t(width) * size_t(height) * 4)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const viewer::ScenePixel p =
          viewer::cpu_pixel(luts, view, width, height, x, y, viewer::SceneMethod::lut, true, &scene);
      float* q = &image.rgba[(size_t(y) * size_t(width) + size_t(x)) * 4];
      for (int c = 0; c < 3; ++c) q[c] = float(p.radiance[c]);
      q[3] = p.object ? 2.0f : (p.ground ? 1.0f : 0.0f);
      if (pixels) pixels->push_back(p);
    }
  return image;
}

double luminance(const LutSet& luts, const Rgb& radiance) {
  const Rgb over_sun = radiance / luts.params().solar_irradiance;
  return over_sun.r + over_sun.g + over_sun.b;
}

// The GL frame against the CPU's, pixel by pixel, by class (sky, ground, object, and the views
// that cross the objects' shadow); pixels the two classify apart (silhouettes) are counted and
// left out, and so are the surface pixels on the edge of the objects' shadow on a surface (the
// CPU's exact lit differs from a neighbour's): there the exact test at the pixel's centre and
// the shadow map's filtered one (10 m texels, a pixel 300 m on the mountain) may fall either
// side.
struct ParityFigures {
  double surface_p99 = 0.0, object_p99 = 0.0, shadowed_p99 = 0.0, all_max = 0.0;
  int apart = 0, surface_shadow_edge = 0, edge_off = 0, objects = 0, shadowed = 0;
};
ParityFigures object_parity(const LutSet& luts, viewer::SceneRenderer& renderer, const ViewPreset& view,
                            const viewer::CpuScene& scene, const std::string& name,
                            std::vector<viewer::ScenePixel>* cpu_pixels = nullptr) {
  const viewer::LinearImage image = renderer.render(view, kWidth, kHeight);
  std::vector<viewer::ScenePixel> own;
  std::vector<viewer::ScenePixel>& pixels = cpu_pixels ? *cpu_pixels : own;
  const viewer::LinearImage cpu = cpu_image(luts, view, kWidth, kHeight, scene, &pixels);
  maybe_write(image, luts, name + "_gl");
  maybe_write(cpu, luts, name + "_cpu");
  std::vector<RadianceTransmittance> got[4], want[4];  // sky, ground, object, shadowed
  ParityFigures f;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const viewer::ScenePixel& c = pixels[size_t(y) * kWidth + size_t(x)];
      const int cls = c.object ? 2 : (c.ground ? 1 : 0);
      if (std::abs(image_alpha(image, x, y) - float(cls)) > 0.5f) {
        ++f.apart;
        continue;
      }
      bool shadow_edge = false;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= kWidth || ny >= kHeight) continue;
        const viewer::ScenePixel& n = pixels[size_t(ny) * kWidth + size_t(nx)];
        shadow_edge = shadow_edge || (c.ground && n.ground && n.lit != c.lit);
      }
      const RadianceTransmittance g{image_pixel(image, x, y), Rgb(1.0)}, w{c.radiance, Rgb(1.0)};
      if (shadow_edge) {
        ++f.surface_shadow_edge;
        f.edge_off += luminance(luts, g.radiance) > 1.01 * luminance(luts, w.radiance) ||
                      luminance(luts, g.radiance) < 0.99 * luminance(luts, w.radiance);
        continue;
      }
      got[cls].push_back(g);
      want[cls].push_back(w);
      if (c.shadowed_m > 0.0) {
        got[3].push_back(g);
        want[3].push_back(w);
      }
    }
  const char* names[4] = {"sky", "ground", "object", "shadowed"};
  std::vector<RadianceTransmittance> surface_got = got[1], surface_want = want[1];
  surface_got.insert(surface_got.end(), got[2].begin(), got[2].end());
  surface_want.insert(surface_want.end(), want[2].begin(), want[2].end());
  for (int k = 0; k < 4; ++k) {
    if (got[k].empty()) continue;
    const RadianceErrors e = compare_radiance(got[k], want[k]);
    std::printf("objects parity %s %s (%zu pixels): p50 %.2e p99 %.2e max %.2e\n", name.c_str(), names[k], got[k].size(),
                e.radiance.p50, e.radiance.p99, e.radiance.max);
    EXPECT_EQ(e.radiance.non_finite, 0u) << name << " " << names[k];
    f.all_max = std::max(f.all_max, e.radiance.max);
    if (k == 2) f.object_p99 = e.radiance.p99;
    if (k == 3) f.shadowed_p99 = e.radiance.p99;
  }
  if (!surface_got.empty()) f.surface_p99 = compare_radiance(surface_got, surface_want).radiance.p99;
  f.objects = int(got[2].size());
  f.shadowed = int(got[3].size());
  std::printf("objects parity %s: surfaces p99 %.2e; %d pixels classified apart, %d on a surface shadow's edge "
              "(%d of them off by more than 1 %%)\n",
              name.c_str(), f.surface_p99, f.apart, f.surface_shadow_edge, f.edge_off);
  return f;
}

TEST(ViewerObjectsGl, ObjectAndGroundPixelsMatchTheCpu) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  const viewer::SceneContent& content = test_content(luts.params());
  viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, 0, 0, viewer::SceneMethod::lut, true, &content);
  const viewer::CpuScene scene(content, luts.params().bottom_radius);
  for (const char* name : {"ground-noon", "sunset", "flight-10km"}) {
    SCOPED_TRACE(name);
    const ParityFigures f = object_parity(luts, renderer, view_preset(name, luts.params()), scene, name);
    // Measured on llvmpipe: surfaces p99 1.0e-5 to 1.5e-5, the object's pixels 2.0e-5 to 4.2e-4
    // (sunset: its segments cut short, integrated in the twilight band against LutSet's own
    // path), no surface shadow-edge pixel off by 1 %. The bound is 0.5 %.
    EXPECT_LE(f.surface_p99, 1e-4) << name;
    EXPECT_LE(f.object_p99, 1e-3) << name;
    EXPECT_LE(f.apart, kWidth * kHeight / 100) << name;
    EXPECT_LE(f.edge_off, f.surface_shadow_edge / 10 + 1) << name;
  }
  gl::check_gl_error("the objects parity test");
}

// A sunset-like view with the mountain between the camera and the sun's opposite: 4 km up, 31 km
// from it, looking 5 degrees down at it with a 30 degree field; the sun 3 degrees above the
// horizon, behind the camera and 15 degrees to its left, so that the shadow reaches away from
// the camera and to the right of the peak, over the ground behind the mountain.
ViewPreset shadow_view(const AtmosphereParams& p) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double yaw = 21.0 * kDeg, pitch = -5.0 * kDeg;
  ViewPreset v;
  v.name = "shadow";
  v.position = glm::dvec3(0.0, 0.0, p.bottom_radius + 4000.0);
  v.forward = glm::dvec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  v.up = glm::normalize(glm::dvec3(0.0, 0.0, 1.0) - v.forward.z * v.forward);
  v.vertical_fov_deg = 30.0;
  v.sun_zenith_deg = 87.0;
  v.sun_azimuth_deg = 195.0;
  return v;
}

// The shaft: at the sunset-like view over a black ground (its pixels show the haze alone), the
// views that cross the mountain's shadow (the CPU's exact intervals) are darker with the
// shadow than without; the others are not changed; the shadowed pixels match the CPU; and along
// a row that crosses the shadow's far edge the steps between neighbouring pixels at the edge
// are no larger than elsewhere in the row.
TEST(ViewerObjectsGl, ShadowDarkensTheHazeBehindTheObjectWithoutAStep) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  const AtmosphereParams& p = luts.params();
  viewer::SceneContent content = test_content(p);
  content.albedo = viewer::AlbedoMap{2, 2, std::vector<float>(12, 0.0f)};
  viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, 0, 0, viewer::SceneMethod::lut, true, &content);
  const viewer::CpuScene scene(content, p.bottom_radius);
  const ViewPreset view = shadow_view(p);
  std::vector<viewer::ScenePixel> cpu;
  const ParityFigures f = object_parity(luts, renderer, view, scene, "shadow", &cpu);
  const viewer::LinearImage on = renderer.render(view, kWidth, kHeight);
  renderer.set_shadows(false);
  const viewer::LinearImage off = renderer.render(view, kWidth, kHeight);
  renderer.set_shadows(true);
  int behind = 0, darker = 0, unshadowed_changed = 0;
  double darkening = 0.0, worst_darkening = 0.0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const viewer::ScenePixel& c = cpu[size_t(y) * kWidth + size_t(x)];
      if (c.object || image_alpha(on, x, y) > 1.5f) continue;
      const double l_on = luminance(luts, image_pixel(on, x, y)), l_off = luminance(luts, image_pixel(off, x, y));
      if (c.shadowed_m > 0.0) {
        ++behind;
        darker += l_on < l_off;
        darkening += 1.0 - l_on / l_off;
        worst_darkening = std::max(worst_darkening, 1.0 - l_on / l_off);
      } else {
        unshadowed_changed += std::abs(l_on - l_off) > 1e-4 * l_off;
      }
    }
  std::printf("shadow: %d haze pixels behind the mountain in its shadow, %d darker, by %.1f %% on average "
              "(at most %.1f %%); %d unshadowed pixels changed by more than 1e-4\n",
              behind, darker, 100.0 * darkening / std::max(behind, 1), 100.0 * worst_darkening, unshadowed_changed);
  EXPECT_GT(behind, 50);
  EXPECT_GE(darker, behind - behind / 20);
  EXPECT_GT(darkening / std::max(behind, 1), 0.03);
  EXPECT_LE(unshadowed_changed, kWidth * kHeight / 200);
  // Measured: the shadowed views p99 6.3e-4, surfaces 1.5e-4, 2 of 67 surface shadow-edge pixels off by 1 %.
  EXPECT_LE(f.shadowed_p99, 2e-3);
  EXPECT_LE(f.surface_p99, 5e-4);
  EXPECT_LE(f.edge_off, f.surface_shadow_edge / 10 + 1);

  // Rows across the shadow's far edge at twice the resolution, each from the mountain's
  // silhouette (three pixels clear of it) to the frame's right edge: the largest step between
  // neighbouring pixels at the edge (the steps into, across and out of it) against the largest
  // elsewhere in the row, k, for the GL frame and for the CPU's exact shadow. Measured: row 52
  // k = 1.05 (exact 1.05); rows 46 to 58 k = 0.99 to 5.0, each within 4 % of the exact shadow's
  // step at the edge (row 46's edge is sharp in the exact image too: the shadow's tip meets the
  // ground there). Bounded: k <= 1.25 on row 52, and on every row the GL's step at the edge
  // within 1.1 times the exact's.
  const int w = 2 * kWidth, h = 2 * kHeight;
  const viewer::LinearImage fine = renderer.render(view, w, h);
  for (int row = 46; row <= 58; row += 2) {
    int start = 0;
    for (int x = 0; x < w; ++x)
      if (image_alpha(fine, x, row) > 1.5f) start = x + 3;
    std::vector<double> gl_row, cpu_row, shadow_m;
    for (int x = start; x < w; ++x) {
      const viewer::ScenePixel c = viewer::cpu_pixel(luts, view, w, h, x, row, viewer::SceneMethod::lut, true, &scene);
      gl_row.push_back(luminance(luts, image_pixel(fine, x, row)));
      cpu_row.push_back(luminance(luts, c.radiance));
      shadow_m.push_back(c.shadowed_m);
    }
    // The edge: the last shadowed pixel of the run that starts at the silhouette.
    size_t edge = 0;
    while (edge + 1 < shadow_m.size() && shadow_m[edge + 1] > 0.0) ++edge;
    ASSERT_GT(edge, 4u) << row;
    ASSERT_LT(edge + 6, shadow_m.size()) << row;
    const auto steps = [&](const std::vector<double>& l, double& at_edge, double& elsewhere) {
      at_edge = elsewhere = 0.0;
      for (size_t x = 0; x + 1 < l.size(); ++x) {
        const double step = std::abs(l[x + 1] - l[x]);
        if (x + 2 >= edge && x <= edge + 1) at_edge = std::max(at_edge, step);
        else elsewhere = std::max(elsewhere, step);
      }
    };
    double gl_edge, gl_elsewhere, cpu_edge, cpu_elsewhere;
    steps(gl_row, gl_edge, gl_elsewhere);
    steps(cpu_row, cpu_edge, cpu_elsewhere);
    double row_error = 0.0;
    for (size_t x = 0; x < gl_row.size(); ++x) row_error = std::max(row_error, std::abs(gl_row[x] / cpu_row[x] - 1.0));
    std::printf("shadow row %d of %dx%d, columns %d to %d, edge at %d: the largest step at the edge %.2e, elsewhere "
                "%.2e (k = %.2f; the CPU's exact shadow: %.2e, %.2e, k = %.2f); GL against CPU along it, max %.2e\n",
                row, w, h, start, w - 1, start + int(edge), gl_edge, gl_elsewhere, gl_edge / gl_elsewhere, cpu_edge,
                cpu_elsewhere, cpu_edge / cpu_elsewhere, row_error);
    if (row == 52) {
      EXPECT_LE(gl_edge, 1.25 * gl_elsewhere);  // k = 1.25
    }
    EXPECT_LE(gl_edge, 1.1 * cpu_edge) << row;
    EXPECT_LE(row_error, 2e-3) << row;
  }
  gl::check_gl_error("the objects shadow test");
}

// The sky-view mode (a per-frame table, 192 x 108) with the objects: their pixels take the
// per-pixel segment cut at their distance, the shadowed views their shadow's part per pixel;
// the rest reads the table (its own interpolation error, test_viewer.cpp's bound).
TEST(ViewerObjectsGl, SkyViewModeKeepsTheObjectsAndTheirShadow) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  const viewer::SceneContent& content = test_content(luts.params());
  viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, 192, 108, viewer::SceneMethod::lut, true, &content);
  const viewer::CpuScene scene(content, luts.params().bottom_radius);
  for (const ViewPreset& view : {view_preset("sunset", luts.params()), shadow_view(luts.params())}) {
    const ParityFigures f = object_parity(luts, renderer, view, scene, view.name + "+sky-view");
    // Measured: objects p99 4.2e-4 (sunset) and 1.3e-4, surfaces 2.9e-3 and 1.7e-3.
    EXPECT_LE(f.object_p99, 1e-3) << view.name;
    EXPECT_LE(f.surface_p99, 8e-3) << view.name;
  }
  gl::check_gl_error("the objects sky-view test");
}

}  // namespace
}  // namespace atmolut
