// atmolut-viewer's objects, GL-free: the glTF loader and writer, the placement on the ground, the
// CPU's ray-mesh geometry against the closed forms of a sphere, and the generated albedo map.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <atmolut/atmolut.h>

#include "assets/procedural.h"
#include "objects.h"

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

}  // namespace
}  // namespace atmolut
