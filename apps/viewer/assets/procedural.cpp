#include "procedural.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include <atmolut/error.h>

namespace atmolut::viewer {

namespace {

constexpr double kPi = std::numbers::pi;

// An integer lattice point's value in [-1, 1]: the three coordinates spread by large odd
// multipliers, then murmur3's finaliser mixes every bit into every other.
double lattice_value(int x, int y, int z, std::uint32_t seed) {
  std::uint32_t h = std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^ std::uint32_t(z) * 83492791u ^
                    seed * 2654435761u;
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return double(h) / 4294967295.0 * 2.0 - 1.0;
}

// Value noise: the lattice values blended trilinearly with the quintic fade (C2 across cells).
double value_noise(const glm::dvec3& p, std::uint32_t seed) {
  const glm::dvec3 cell = glm::floor(p);
  const glm::dvec3 f = p - cell;
  const glm::dvec3 w = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
  const int x = int(cell.x), y = int(cell.y), z = int(cell.z);
  double sum = 0.0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
    const double weight = (dx ? w.x : 1.0 - w.x) * (dy ? w.y : 1.0 - w.y) * (dz ? w.z : 1.0 - w.z);
    sum += weight * lattice_value(x + dx, y + dy, z + dz, seed);
  }
  return sum;
}

// Fractal sum of `octaves` of value noise, each twice the frequency and half the amplitude,
// normalised to [-1, 1].
double fbm(const glm::dvec3& p, int octaves, std::uint32_t seed) {
  double sum = 0.0, amplitude = 1.0, total = 0.0, frequency = 1.0;
  for (int k = 0; k < octaves; ++k) {
    sum += amplitude * value_noise(p * frequency, seed + std::uint32_t(k) * 101u);
    total += amplitude;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / total;
}

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

Rgb mix(const Rgb& a, const Rgb& b, double t) { return a * (1.0 - t) + b * t; }

}  // namespace

AlbedoMap continents_albedo(int width, int height, std::uint32_t seed) {
  if (width < 2 || height < 2) throw Error("continents_albedo: the map needs at least 2 x 2 texels");
  // Linear albedos (typical broadband values): ocean 0.05-0.09, forest ~0.1, grass ~0.15-0.2,
  // desert 0.3-0.35, snow and ice capped at 0.4 (fresh snow is brighter; old ice and its
  // mixture with rock are not).
  const Rgb deep(0.05, 0.06, 0.09), shallow(0.06, 0.09, 0.12), forest(0.06, 0.11, 0.05), grass(0.13, 0.17, 0.07),
      desert(0.36, 0.30, 0.20), ice(0.40, 0.40, 0.40);
  AlbedoMap map;
  map.width = width;
  map.height = height;
  map.rgb.resize(size_t(width) * size_t(height) * 3);
  const glm::dvec3 home(0.0, 0.0, 1.0);  // latitude 0, longitude 0
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      // The texel centre's direction, by the inverse of the map's rule.
      const double longitude = ((i + 0.5) / width - 0.5) * 2.0 * kPi, latitude = (0.5 - (j + 0.5) / height) * kPi;
      const glm::dvec3 n(std::cos(latitude) * std::sin(longitude), std::sin(latitude), std::cos(latitude) * std::cos(longitude));
      const glm::dvec3 d = n - home;
      const double land = fbm(n * 1.7 + glm::dvec3(3.1, 7.7, 1.3), 7, seed) + 0.35 * std::exp(-glm::dot(d, d) / 0.05) - 0.03;
      const double moisture = fbm(n * 3.3 + glm::dvec3(11.0, 5.0, 2.0), 5, seed + 17u);
      const double polar = std::abs(latitude) * 180.0 / kPi + 6.0 * fbm(n * 6.0, 3, seed + 29u);
      Rgb ground = mix(grass, forest, smoothstep(0.0, 0.2, moisture));
      ground = mix(ground, desert, smoothstep(-0.05, -0.25, moisture) * smoothstep(45.0, 25.0, polar));
      const Rgb ocean = mix(shallow, deep, smoothstep(0.0, 0.12, -land));
      Rgb albedo = mix(ocean, ground, smoothstep(-0.01, 0.01, land));
      albedo = mix(albedo, ice, smoothstep(68.0, 74.0, polar));
      float* p = &map.rgb[(size_t(j) * size_t(width) + size_t(i)) * 3];
      for (int c = 0; c < 3; ++c) p[c] = float(std::clamp(albedo[c], 0.05, 0.4));
    }
  return map;
}

Mesh sphere_mesh(double radius, int rings, int segments, const glm::dvec3& center) {
  if (rings < 2 || segments < 3 || !(radius > 0.0)) throw Error("sphere_mesh: needs radius > 0, rings >= 2, segments >= 3");
  Mesh mesh;
  mesh.name = "sphere";
  mesh.albedo = Rgb(0.3, 0.3, 0.3);
  // (rings + 1) x (segments + 1) vertices: the seam's twice, for its uv.
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j <= segments; ++j) {
      const double theta = kPi * i / rings, phi = 2.0 * kPi * (j % segments) / segments;
      const glm::dvec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      mesh.positions.emplace_back(center + radius * n);
      mesh.normals.emplace_back(n);
      mesh.uvs.emplace_back(float(j) / float(segments), float(i) / float(rings));
    }
  const auto at = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      // (i, j) -> (i + 1, j) -> (i + 1, j + 1) turns counter-clockwise seen from outside.
      if (i != rings - 1) mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      if (i != 0) mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return mesh;
}

double sphere_inner_radius(double radius, int rings, int segments) {
  const double delta = kPi / rings + 2.0 * kPi / segments;
  const double s = std::sin(0.5 * std::min(delta, kPi));
  return radius * std::sqrt(std::max(1.0 - 4.0 / 3.0 * s * s, 0.0));
}

Mesh mountain_mesh(double radius, double height, int rings, int segments, double skirt_m, std::uint32_t seed) {
  if (rings < 2 || segments < 3 || !(radius > 0.0) || !(height > 0.0))
    throw Error("mountain_mesh: needs radius, height > 0, rings >= 2, segments >= 3");
  Mesh mesh;
  mesh.name = "mountain";
  mesh.albedo = Rgb(0.20, 0.17, 0.14);  // weathered rock
  const auto surface = [&](double rho, double phi) {
    const double x = rho * std::cos(phi), z = rho * std::sin(phi);
    const glm::dvec3 q(x * 2.2, z * 2.2, 0.37 * seed);
    // Ridges: a few spurs by azimuth, and the noise; both fade towards the foot and the summit.
    const double fade = rho * (1.0 - rho) * 4.0;
    const double ridges = 0.18 * std::sin(5.0 * phi + 4.0 * rho + 0.9 * fbm(q, 3, seed + 3u)) * fade;
    const double noise = 0.35 * fbm(q, 6, seed) * (1.0 - rho);
    const double h = height * std::pow(1.0 - rho, 1.3) * std::max(1.0 + ridges + noise, 0.1);
    return glm::dvec3(x * radius, h, z * radius);
  };
  mesh.positions.emplace_back(surface(0.0, 0.0));  // the summit
  for (int i = 1; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) mesh.positions.emplace_back(surface(double(i) / rings, 2.0 * kPi * j / segments));
  const auto at = [&](int i, int j) { return i == 0 ? 0u : std::uint32_t(1 + (i - 1) * segments + (j % segments)); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      // a = (i, j), b = (i, j + 1), c = (i + 1, j + 1), d = (i + 1, j): a b c and a c d face up.
      if (i > 0) mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  // The skirt: the foot's ring again (its own vertices: a crease) and the same ring skirt_m
  // lower, facing outwards.
  const std::uint32_t rim = std::uint32_t(mesh.positions.size());
  for (int j = 0; j < segments; ++j) mesh.positions.push_back(mesh.positions[at(rings, j)]);
  for (int j = 0; j < segments; ++j) mesh.positions.push_back(mesh.positions[at(rings, j)] - glm::vec3(0.0f, float(skirt_m), 0.0f));
  for (int j = 0; j < segments; ++j) {
    const std::uint32_t a = rim + std::uint32_t(j), b = rim + std::uint32_t((j + 1) % segments);
    const std::uint32_t c = b + std::uint32_t(segments), d = a + std::uint32_t(segments);
    mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
  }
  compute_normals(mesh);
  for (const glm::vec3& p : mesh.positions)
    mesh.uvs.emplace_back(float(p.x / (2.0 * radius) + 0.5), float(p.z / (2.0 * radius) + 0.5));
  return mesh;
}

}  // namespace atmolut::viewer
