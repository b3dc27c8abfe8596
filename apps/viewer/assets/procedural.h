#pragma once
// The viewer's generated assets (no texture or model is downloaded): a continents-and-oceans
// albedo map from hashed value noise on the sphere, and the meshes of a mountain and a sphere.
// Deterministic: the same arguments give the same bits on every machine.
#include <cstdint>

#include "albedo_map.h"
#include "objects.h"

namespace atmolut::viewer {

// An equirectangular map (albedo_map.h's rule) of continents and oceans, every channel within
// [0.05, 0.4]: ocean 0.05-0.09, forest, grass and desert by a second noise and the latitude, ice
// poleward of about 70 degrees. Land is kept at latitude 0, longitude 0, under the presets'
// horizon cameras.
AlbedoMap continents_albedo(int width, int height, std::uint32_t seed = 1);

// A UV sphere of `radius` about `center`: `rings` bands of latitude (>= 2), `segments` of
// longitude (>= 3), its vertices on the sphere, normals radial, counter-clockwise outside.
Mesh sphere_mesh(double radius, int rings, int segments, const glm::dvec3& center = glm::dvec3(0.0));
// The facets' sag: every point x = sum w_i v_i of a triangle (|v_i| = R, sum w_i = 1) has
// |x|^2 = R^2 - sum_{i<j} w_i w_j |v_i - v_j|^2 >= R^2 - D^2 / 3, D its longest chord,
// 2 R sin(delta / 2) with delta <= pi / rings + 2 pi / segments (a quad's diagonal, by the
// triangle inequality). The inner radius R sqrt(1 - 4/3 sin^2(delta / 2)).
double sphere_inner_radius(double radius, int rings, int segments);

// A mountain on the plane y = 0 about the origin: a peak of `height` over a base of `radius`,
// its profile (1 - rho)^1.3 broken by ridges and hashed value noise that fade towards the foot,
// on `rings` x `segments` quads of a polar grid, with a skirt that goes `skirt_m` below y = 0
// at the foot (the ground sphere falls away from the tangent plane: 2 m at 5 km on Earth).
Mesh mountain_mesh(double radius, double height, int rings, int segments, double skirt_m, std::uint32_t seed = 7);

}  // namespace atmolut::viewer
