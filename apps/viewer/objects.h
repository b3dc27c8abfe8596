#pragma once
// atmolut-viewer's objects, GL-free: meshes from glTF files (tinygltf), placed on the ground
// sphere in double, and the CPU's exact geometry against them (ray-mesh hits, shadow rays, the
// shadowed intervals of a view ray), which the parity tests hold the GL path to.
//
// Frames. An object's mesh is in its own frame, metres, glTF's axes (+y up). Placed on the
// ground, its +x points east, +y up (the local zenith) and +z south, turned by the heading
// about the zenith. World space is planet-centred (views.h); the ground's latitude and
// longitude take +y as the pole: the ground point of (latitude, longitude) is
// (cos lat sin lon, sin lat, cos lat cos lon) times the radius, so (0, 0) is (0, 0, R_g), under
// the presets' horizon cameras, and longitude grows along their view (+x).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <atmolut/params.h>

#include "albedo_map.h"

namespace atmolut::viewer {

// One triangle mesh in its object's frame: float, as a GPU takes it and the CPU reads it back.
struct Mesh {
  std::string name;
  std::vector<glm::vec3> positions;  // metres
  std::vector<glm::vec3> normals;    // unit, one per position
  std::vector<glm::vec2> uvs;        // one per position (0 where the file has none)
  std::vector<std::uint32_t> indices;  // three per triangle
  Rgb albedo{0.3};                   // the material's base colour (linear), a Lambertian albedo
};

// A model: its meshes with every node's transform applied (in double, then rounded to float).
struct Model {
  std::vector<Mesh> meshes;
  glm::dvec3 bounds_min{0.0}, bounds_max{0.0};  // of every position, in the object's frame
};

// Loads a .gltf (with its .bin or data URIs) or .glb: triangles of every mesh of the default
// scene (or of every root node without one), POSITION, NORMAL (area-weighted vertex normals
// where the file has none), TEXCOORD_0, and baseColorFactor as the albedo. Throws Error.
Model load_gltf(const std::string& path);
// Writes a .gltf with its buffer in `path` less the extension + ".bin" (tinygltf's writer):
// one node and one material per mesh. Throws Error.
void write_gltf(const std::string& path, const Model& model, const std::string& generator = "atmolut-make-assets");

// Area-weighted vertex normals of the mesh's triangles (what load_gltf gives a mesh without).
void compute_normals(Mesh& mesh);
// bounds_min, bounds_max from the meshes' positions.
void update_bounds(Model& model);

// Where a model stands: the ground point of (latitude, longitude) (the frame above), raised by
// height_m along the zenith, turned by heading_deg about it (from east towards north) and scaled.
struct Placement {
  double latitude_deg = 0.0, longitude_deg = 0.0;
  double height_m = 0.0;
  double heading_deg = 0.0;
  double scale = 1.0;
};
// The unit ground direction of (latitude, longitude), the frame's east and north there.
glm::dvec3 ground_direction(double latitude_deg, double longitude_deg);
// Object frame to world, in double: rotation and scale, then the translation to the placed origin.
glm::dmat4 object_to_world(const Placement& placement, double bottom_radius);

// A model standing on the ground.
struct PlacedModel {
  std::shared_ptr<const Model> model;
  Placement placement;
};

// What the viewer draws besides the atmosphere and the bare ground sphere: the objects, and the
// ground's albedo map (empty: the atmosphere's ground_albedo everywhere).
struct SceneContent {
  std::vector<PlacedModel> objects;
  AlbedoMap albedo;
  bool empty() const { return objects.empty() && albedo.empty(); }
};

// Where the viewer stands its default object: 28 km ahead of the presets' horizon cameras and
// 11 km to their left (latitude 0.1 degrees, longitude 0.25 on Earth), so that a sun ahead
// throws its shadow past the camera's left; distances and the object's size shrink with the
// air on a planet whose shell is thinner than 60 km, as the presets' altitudes do (views.md).
Placement default_placement(const AtmosphereParams& params);
// The default scene (or the given files): the model at default_placement, the albedo map.
// Empty paths take nothing of that kind. Throws Error.
SceneContent load_scene_content(const AtmosphereParams& params, const std::string& model_path,
                                const std::string& albedo_path);

// The world-space surface hit of a ray.
struct ObjectHit {
  double distance = -1.0;   // from the ray's origin (< 0: none)
  glm::dvec3 normal{0.0};   // unit, world space: the vertex normals interpolated (the shading normal)
  glm::dvec3 face_normal{0.0};  // unit, the triangle's own, towards the ray's side
  bool front_face = true;       // the ray sees the triangle's counter-clockwise side (GL's front)
  Rgb albedo{0.0};
};

// An interval [begin, end] of distances along a ray.
struct Interval {
  double begin = 0.0, end = 0.0;
};

// Every placed object's triangles in world space (double) for the CPU: brute force over the
// triangles behind a bounding sphere per mesh, exact in double.
class ObjectGeometry {
 public:
  ObjectGeometry() = default;
  ObjectGeometry(const std::vector<PlacedModel>& objects, double bottom_radius);

  bool empty() const { return meshes_.empty(); }
  // The nearest hit along the unit direction from origin within (0, max_distance).
  ObjectHit intersect(const glm::dvec3& origin, const glm::dvec3& direction, double max_distance) const;
  // Whether anything lies along the unit direction from origin (a shadow ray towards the sun).
  bool occluded(const glm::dvec3& origin, const glm::dvec3& direction) const;
  // The parts of [0, max_distance] along the unit direction from origin whose ray towards the
  // sun (unit) crosses an object: per triangle, the points that project along the sun into it
  // and lie behind it, an interval of the ray (linear conditions); their union, sorted, merged.
  std::vector<Interval> shadowed_intervals(const glm::dvec3& origin, const glm::dvec3& direction, double max_distance,
                                           const glm::dvec3& sun) const;
  // The world bounding sphere of every object.
  glm::dvec3 bounds_center() const { return center_; }
  double bounds_radius() const { return radius_; }

 private:
  struct WorldMesh {
    std::vector<glm::dvec3> positions, normals;
    std::vector<std::uint32_t> indices;
    Rgb albedo{0.0};
    glm::dvec3 center{0.0};
    double radius = 0.0;
  };
  std::vector<WorldMesh> meshes_;
  glm::dvec3 center_{0.0};
  double radius_ = 0.0;
};

}  // namespace atmolut::viewer
