// glTF objects for the viewer: loading and writing through tinygltf, placement on the ground
// sphere, and the CPU's exact ray geometry against the placed triangles.
#include "objects.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/matrix.hpp>

#include <tiny_gltf.h>

#include <atmolut/error.h>

namespace atmolut::viewer {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool has_suffix(const std::string& path, const char* suffix) {
  const size_t n = std::strlen(suffix);
  if (path.size() < n) return false;
  for (size_t k = 0; k < n; ++k)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - n + k])) != suffix[k]) return false;
  return true;
}

// Component k of element i of an accessor as a double: float, or an integer type (normalized
// to [0, 1] or [-1, 1] where the accessor says so, as glTF defines it).
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& m, int index, const std::string& what) {
    if (index < 0 || size_t(index) >= m.accessors.size()) throw Error(what + ": no such accessor");
    a_ = &m.accessors[size_t(index)];
    if (a_->sparse.isSparse) throw Error(what + ": sparse accessors are not supported");
    if (a_->bufferView < 0) throw Error(what + ": an accessor without a buffer view");
    const tinygltf::BufferView& view = m.bufferViews[size_t(a_->bufferView)];
    const tinygltf::Buffer& buffer = m.buffers[size_t(view.buffer)];
    components_ = tinygltf::GetNumComponentsInType(uint32_t(a_->type));
    size_ = tinygltf::GetComponentSizeInBytes(uint32_t(a_->componentType));
    const int stride = a_->ByteStride(view);
    if (components_ <= 0 || size_ <= 0 || stride <= 0) throw Error(what + ": an accessor of unknown layout");
    stride_ = size_t(stride);
    offset_ = view.byteOffset + a_->byteOffset;
    const size_t last = a_->count == 0 ? 0 : offset_ + (a_->count - 1) * stride_ + size_t(components_ * size_);
    if (last > buffer.data.size() || last > view.byteOffset + view.byteLength) throw Error(what + ": the accessor runs past its buffer");
    data_ = buffer.data.data();
  }
  size_t count() const { return a_->count; }
  int components() const { return components_; }
  double get(size_t i, int k) const {
    const unsigned char* p = data_ + offset_ + i * stride_ + size_t(k * size_);
    const auto read = [p](auto value) {
      std::memcpy(&value, p, sizeof(value));
      return value;
    };
    switch (a_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: return read(float{});
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return scale(read(std::uint8_t{}), 255.0);
      case TINYGLTF_COMPONENT_TYPE_BYTE: return std::max(scale(read(std::int8_t{}), 127.0), -1.0);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return scale(read(std::uint16_t{}), 65535.0);
      case TINYGLTF_COMPONENT_TYPE_SHORT: return std::max(scale(read(std::int16_t{}), 32767.0), -1.0);
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return double(read(std::uint32_t{}));
      default: throw Error("glTF: an accessor of an unsupported component type");
    }
  }

 private:
  double scale(double v, double max) const { return a_->normalized ? v / max : v; }
  const tinygltf::Accessor* a_ = nullptr;
  const unsigned char* data_ = nullptr;
  int components_ = 0, size_ = 0;
  size_t stride_ = 0, offset_ = 0;
};

glm::dmat4 node_matrix(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) return glm::make_mat4(node.matrix.data());  // column-major, as glTF stores it
  glm::dmat4 m(1.0);
  if (node.translation.size() == 3) m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)  // glTF: x, y, z, w
    m = m * glm::mat4_cast(glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  if (node.scale.size() == 3) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  return m;
}

// One triangle primitive of a node, its transform applied.
Mesh read_primitive(const tinygltf::Model& m, const tinygltf::Primitive& prim, const glm::dmat4& transform,
                    const std::string& name) {
  Mesh mesh;
  mesh.name = name;
  const auto attribute = [&](const char* key) {
    const auto it = prim.attributes.find(key);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  if (attribute("POSITION") < 0) throw Error(name + ": a primitive without POSITION");
  const AccessorReader pos(m, attribute("POSITION"), name + " POSITION");
  if (pos.components() != 3) throw Error(name + ": POSITION is not a vec3");
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(transform)));
  for (size_t i = 0; i < pos.count(); ++i)
    mesh.positions.emplace_back(glm::dvec3(transform * glm::dvec4(pos.get(i, 0), pos.get(i, 1), pos.get(i, 2), 1.0)));
  if (attribute("NORMAL") >= 0) {
    const AccessorReader n(m, attribute("NORMAL"), name + " NORMAL");
    if (n.components() != 3 || n.count() != pos.count()) throw Error(name + ": NORMAL does not match POSITION");
    for (size_t i = 0; i < n.count(); ++i)
      mesh.normals.emplace_back(glm::normalize(normal_matrix * glm::dvec3(n.get(i, 0), n.get(i, 1), n.get(i, 2))));
  }
  if (attribute("TEXCOORD_0") >= 0) {
    const AccessorReader t(m, attribute("TEXCOORD_0"), name + " TEXCOORD_0");
    if (t.components() != 2 || t.count() != pos.count()) throw Error(name + ": TEXCOORD_0 does not match POSITION");
    for (size_t i = 0; i < t.count(); ++i) mesh.uvs.emplace_back(float(t.get(i, 0)), float(t.get(i, 1)));
  } else {
    mesh.uvs.assign(mesh.positions.size(), glm::vec2(0.0f));
  }
  if (prim.indices >= 0) {
    const AccessorReader idx(m, prim.indices, name + " indices");
    for (size_t i = 0; i < idx.count(); ++i) {
      const double v = idx.get(i, 0);
      if (v < 0.0 || v >= double(pos.count())) throw Error(name + ": an index past the vertices");
      mesh.indices.push_back(std::uint32_t(v));
    }
  } else {
    for (size_t i = 0; i < pos.count(); ++i) mesh.indices.push_back(std::uint32_t(i));
  }
  if (mesh.indices.size() % 3 != 0) throw Error(name + ": the triangle list's length is not a multiple of 3");
  // A mirroring transform turns the winding over; keep it counter-clockwise from outside.
  if (glm::determinant(glm::dmat3(transform)) < 0.0)
    for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) std::swap(mesh.indices[k + 1], mesh.indices[k + 2]);
  if (mesh.normals.empty()) compute_normals(mesh);
  if (prim.material >= 0 && size_t(prim.material) < m.materials.size()) {
    const std::vector<double>& c = m.materials[size_t(prim.material)].pbrMetallicRoughness.baseColorFactor;
    if (c.size() >= 3) mesh.albedo = Rgb(c[0], c[1], c[2]);
  }
  return mesh;
}

void append_bytes(std::vector<unsigned char>& data, const void* bytes, size_t n) {
  const auto* p = static_cast<const unsigned char*>(bytes);
  data.insert(data.end(), p, p + n);
  while (data.size() % 4 != 0) data.push_back(0);
}

// Adds a buffer view and an accessor over `count` elements just appended at `offset`.
int add_accessor(tinygltf::Model& m, size_t offset, size_t bytes, size_t count, int type, int component, int target,
                 std::vector<double> min = {}, std::vector<double> max = {}) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  m.bufferViews.push_back(view);
  tinygltf::Accessor a;
  a.bufferView = int(m.bufferViews.size()) - 1;
  a.componentType = component;
  a.count = count;
  a.type = type;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  m.accessors.push_back(a);
  return int(m.accessors.size()) - 1;
}

}  // namespace

void compute_normals(Mesh& mesh) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
    const glm::dvec3 a(mesh.positions[mesh.indices[k]]), b(mesh.positions[mesh.indices[k + 1]]),
        c(mesh.positions[mesh.indices[k + 2]]);
    const glm::dvec3 n = glm::cross(b - a, c - a);  // twice the area, along the face normal
    for (int j = 0; j < 3; ++j) sum[mesh.indices[k + size_t(j)]] += n;
  }
  mesh.normals.resize(mesh.positions.size());
  for (size_t i = 0; i < sum.size(); ++i) {
    const double len = glm::length(sum[i]);
    mesh.normals[i] = len > 0.0 ? glm::vec3(sum[i] / len) : glm::vec3(0.0f, 1.0f, 0.0f);
  }
}

void update_bounds(Model& model) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const Mesh& mesh : model.meshes)
    for (const glm::vec3& p : mesh.positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
  model.bounds_min = lo.x <= hi.x ? lo : glm::dvec3(0.0);
  model.bounds_max = lo.x <= hi.x ? hi : glm::dvec3(0.0);
}

Model load_gltf(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model m;
  std::string err, warn;
  const bool ok = has_suffix(path, ".glb") ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                                           : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) throw Error(path + ": " + (err.empty() ? "cannot load this glTF file" : err));
  Model model;
  const std::function<void(int, const glm::dmat4&)> visit = [&](int index, const glm::dmat4& parent) {
    if (index < 0 || size_t(index) >= m.nodes.size()) throw Error(path + ": a node index past the nodes");
    const tinygltf::Node& node = m.nodes[size_t(index)];
    const glm::dmat4 transform = parent * node_matrix(node);
    if (node.mesh >= 0 && size_t(node.mesh) < m.meshes.size()) {
      const tinygltf::Mesh& mesh = m.meshes[size_t(node.mesh)];
      for (size_t k = 0; k < mesh.primitives.size(); ++k) {
        const tinygltf::Primitive& prim = mesh.primitives[k];
        if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES) continue;  // points, lines, strips: skipped
        model.meshes.push_back(read_primitive(m, prim, transform, path + " mesh \"" + mesh.name + "\" #" + std::to_string(k)));
      }
    }
    for (int child : node.children) visit(child, transform);
  };
  std::vector<int> roots;
  if (!m.scenes.empty()) {
    roots = m.scenes[size_t(std::clamp(m.defaultScene, 0, int(m.scenes.size()) - 1))].nodes;
  } else {
    std::vector<bool> child(m.nodes.size(), false);
    for (const tinygltf::Node& n : m.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
    for (size_t i = 0; i < m.nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  for (int root : roots) visit(root, glm::dmat4(1.0));
  if (model.meshes.empty()) throw Error(path + ": no triangle mesh in the scene");
  update_bounds(model);
  return model;
}

void write_gltf(const std::string& path, const Model& model, const std::string& generator) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = generator;
  tinygltf::Buffer buffer;
  std::string stem = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  if (has_suffix(stem, ".gltf")) stem.resize(stem.size() - 5);
  buffer.uri = stem + ".bin";
  tinygltf::Scene scene;
  for (const Mesh& mesh : model.meshes) {
    if (mesh.normals.size() != mesh.positions.size() || mesh.uvs.size() != mesh.positions.size())
      throw Error(path + ": mesh \"" + mesh.name + "\" needs a normal and a uv per position");
    std::vector<double> lo(3, std::numeric_limits<double>::max()), hi(3, -std::numeric_limits<double>::max());
    for (const glm::vec3& p : mesh.positions)
      for (int k = 0; k < 3; ++k) {
        lo[size_t(k)] = std::min(lo[size_t(k)], double(p[k]));
        hi[size_t(k)] = std::max(hi[size_t(k)], double(p[k]));
      }
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const size_t n = mesh.positions.size();
    size_t offset = buffer.data.size();
    append_bytes(buffer.data, mesh.positions.data(), n * sizeof(glm::vec3));
    prim.attributes["POSITION"] = add_accessor(m, offset, n * sizeof(glm::vec3), n, TINYGLTF_TYPE_VEC3,
                                               TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
    offset = buffer.data.size();
    append_bytes(buffer.data, mesh.normals.data(), n * sizeof(glm::vec3));
    prim.attributes["NORMAL"] = add_accessor(m, offset, n * sizeof(glm::vec3), n, TINYGLTF_TYPE_VEC3,
                                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
    offset = buffer.data.size();
    append_bytes(buffer.data, mesh.uvs.data(), n * sizeof(glm::vec2));
    prim.attributes["TEXCOORD_0"] = add_accessor(m, offset, n * sizeof(glm::vec2), n, TINYGLTF_TYPE_VEC2,
                                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
    offset = buffer.data.size();
    append_bytes(buffer.data, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    prim.indices = add_accessor(m, offset, mesh.indices.size() * sizeof(std::uint32_t), mesh.indices.size(),
                                TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Material material;
    material.name = mesh.name;
    material.pbrMetallicRoughness.baseColorFactor = {mesh.albedo.r, mesh.albedo.g, mesh.albedo.b, 1.0};
    material.pbrMetallicRoughness.metallicFactor = 0.0;  // a Lambertian (dielectric, rough) surface
    material.pbrMetallicRoughness.roughnessFactor = 1.0;
    m.materials.push_back(material);
    prim.material = int(m.materials.size()) - 1;
    tinygltf::Mesh out;
    out.name = mesh.name;
    out.primitives.push_back(prim);
    m.meshes.push_back(out);
    tinygltf::Node node;
    node.name = mesh.name;
    node.mesh = int(m.meshes.size()) - 1;
    m.nodes.push_back(node);
    scene.nodes.push_back(int(m.nodes.size()) - 1);
  }
  m.buffers.push_back(buffer);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&m, path, /*embedImages=*/false, /*embedBuffers=*/false, /*prettyPrint=*/true,
                                   /*writeBinary=*/false))
    throw Error(path + ": tinygltf could not write the file");
}

glm::dvec3 ground_direction(double latitude_deg, double longitude_deg) {
  const double lat = latitude_deg * kDeg, lon = longitude_deg * kDeg;
  return glm::dvec3(std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon));
}

glm::dmat4 object_to_world(const Placement& p, double bottom_radius) {
  const double lon = p.longitude_deg * kDeg, heading = p.heading_deg * kDeg;
  const glm::dvec3 up = ground_direction(p.latitude_deg, p.longitude_deg);
  const glm::dvec3 east(std::cos(lon), 0.0, -std::sin(lon));  // d(up)/d(lon), unit at every latitude
  const glm::dvec3 north = glm::cross(up, east);
  const glm::dvec3 x = std::cos(heading) * east + std::sin(heading) * north;  // the object's +x
  const glm::dvec3 z = -(std::cos(heading) * north - std::sin(heading) * east);  // its +z: south turned the same way
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(x * p.scale, 0.0);
  m[1] = glm::dvec4(up * p.scale, 0.0);
  m[2] = glm::dvec4(z * p.scale, 0.0);
  m[3] = glm::dvec4(up * (bottom_radius + p.height_m), 1.0);
  return m;
}

Placement default_placement(const AtmosphereParams& params) {
  const double scale = std::min(1.0, params.thickness() / 60e3);
  Placement p;
  p.longitude_deg = 28e3 * scale / params.bottom_radius / kDeg;
  p.latitude_deg = 11e3 * scale / params.bottom_radius / kDeg;
  p.scale = scale;
  return p;
}

SceneContent load_scene_content(const AtmosphereParams& params, const std::string& model_path,
                                const std::string& albedo_path) {
  SceneContent content;
  if (!model_path.empty()) content.objects.push_back({std::make_shared<const Model>(load_gltf(model_path)), default_placement(params)});
  if (!albedo_path.empty()) content.albedo = load_albedo_map(albedo_path);
  return content;
}

ObjectGeometry::ObjectGeometry(const std::vector<PlacedModel>& objects, double bottom_radius) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (const PlacedModel& object : objects) {
    const glm::dmat4 m = object_to_world(object.placement, bottom_radius);
    const glm::dmat3 rotation = glm::dmat3(m) / object.placement.scale;
    for (const Mesh& mesh : object.model->meshes) {
      WorldMesh w;
      w.indices = mesh.indices;
      w.albedo = mesh.albedo;
      for (const glm::vec3& p : mesh.positions) w.positions.push_back(glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
      for (const glm::vec3& n : mesh.normals) w.normals.push_back(glm::normalize(rotation * glm::dvec3(n)));
      glm::dvec3 mlo(std::numeric_limits<double>::max()), mhi(-std::numeric_limits<double>::max());
      for (const glm::dvec3& p : w.positions) {
        mlo = glm::min(mlo, p);
        mhi = glm::max(mhi, p);
      }
      if (w.positions.empty()) continue;
      w.center = 0.5 * (mlo + mhi);
      for (const glm::dvec3& p : w.positions) w.radius = std::max(w.radius, glm::length(p - w.center));
      lo = glm::min(lo, mlo);
      hi = glm::max(hi, mhi);
      meshes_.push_back(std::move(w));
    }
  }
  if (meshes_.empty()) return;
  center_ = 0.5 * (lo + hi);
  for (const WorldMesh& w : meshes_) radius_ = std::max(radius_, glm::length(w.center - center_) + w.radius);
}

namespace {

// Whether the ray passes within `radius` of `center` somewhere in [0, max_distance].
bool near_sphere(const glm::dvec3& origin, const glm::dvec3& dir, double max_distance, const glm::dvec3& center,
                 double radius) {
  const glm::dvec3 oc = center - origin;
  const double t = std::clamp(glm::dot(oc, dir), 0.0, max_distance);
  const glm::dvec3 closest = oc - t * dir;
  return glm::dot(closest, closest) <= radius * radius * (1.0 + 1e-9);
}

// Moller-Trumbore in double: the distance to the triangle (< 0: none), its barycentrics.
double hit_triangle(const glm::dvec3& origin, const glm::dvec3& dir, const glm::dvec3& a, const glm::dvec3& b,
                    const glm::dvec3& c, double& u, double& v) {
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 p = glm::cross(dir, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-300) return -1.0;
  const double inv = 1.0 / det;
  const glm::dvec3 s = origin - a;
  u = glm::dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const glm::dvec3 q = glm::cross(s, e1);
  v = glm::dot(dir, q) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  return glm::dot(e2, q) * inv;
}

}  // namespace

ObjectHit ObjectGeometry::intersect(const glm::dvec3& origin, const glm::dvec3& direction, double max_distance) const {
  ObjectHit best;
  double t_best = max_distance;
  for (const WorldMesh& w : meshes_) {
    if (!near_sphere(origin, direction, t_best, w.center, w.radius)) continue;
    for (size_t k = 0; k + 2 < w.indices.size(); k += 3) {
      const uint32_t i0 = w.indices[k], i1 = w.indices[k + 1], i2 = w.indices[k + 2];
      double u = 0.0, v = 0.0;
      const double t = hit_triangle(origin, direction, w.positions[i0], w.positions[i1], w.positions[i2], u, v);
      if (!(t > 0.0 && t < t_best)) continue;
      t_best = t;
      best.distance = t;
      best.normal = glm::normalize((1.0 - u - v) * w.normals[i0] + u * w.normals[i1] + v * w.normals[i2]);
      glm::dvec3 face = glm::normalize(glm::cross(w.positions[i1] - w.positions[i0], w.positions[i2] - w.positions[i0]));
      best.front_face = glm::dot(face, direction) < 0.0;
      best.face_normal = best.front_face ? face : -face;
      best.albedo = w.albedo;
    }
  }
  return best;
}

bool ObjectGeometry::occluded(const glm::dvec3& origin, const glm::dvec3& direction) const {
  const double far = std::numeric_limits<double>::max();
  for (const WorldMesh& w : meshes_) {
    if (!near_sphere(origin, direction, far, w.center, w.radius)) continue;
    for (size_t k = 0; k + 2 < w.indices.size(); k += 3) {
      double u = 0.0, v = 0.0;
      if (hit_triangle(origin, direction, w.positions[w.indices[k]], w.positions[w.indices[k + 1]],
                       w.positions[w.indices[k + 2]], u, v) > 0.0)
        return true;
    }
  }
  return false;
}

std::vector<Interval> ObjectGeometry::shadowed_intervals(const glm::dvec3& origin, const glm::dvec3& direction,
                                                         double max_distance, const glm::dvec3& sun) const {
  std::vector<Interval> parts;
  if (meshes_.empty() || !(max_distance > 0.0)) return parts;
  // A frame with the sun as its third axis: a point's (x, y) is where its sun ray crosses the
  // plane, z its height towards the sun. Camera-relative, so nothing large is subtracted twice.
  const glm::dvec3 s1 = glm::normalize(std::abs(sun.x) < 0.9 ? glm::cross(sun, glm::dvec3(1, 0, 0))
                                                              : glm::cross(sun, glm::dvec3(0, 1, 0)));
  const glm::dvec3 s2 = glm::cross(sun, s1);
  const auto to_frame = [&](const glm::dvec3& v) { return glm::dvec3(glm::dot(v, s1), glm::dot(v, s2), glm::dot(v, sun)); };
  const glm::dvec3 d = to_frame(direction);
  for (const WorldMesh& w : meshes_) {
    // The mesh's shadow lies in the cylinder of its bounding sphere along the sun: skip rays
    // that stay out of it.
    const glm::dvec3 c = to_frame(w.center - origin);
    {
      const double dd = d.x * d.x + d.y * d.y;
      const double t_c = dd > 0.0 ? std::clamp((c.x * d.x + c.y * d.y) / dd, 0.0, max_distance) : 0.0;
      const double ex = c.x - t_c * d.x, ey = c.y - t_c * d.y;
      if (ex * ex + ey * ey > w.radius * w.radius * (1.0 + 1e-9)) continue;
    }
    for (size_t k = 0; k + 2 < w.indices.size(); k += 3) {
      const glm::dvec3 a = to_frame(w.positions[w.indices[k]] - origin);
      const glm::dvec3 b = to_frame(w.positions[w.indices[k + 1]] - origin);
      const glm::dvec3 e = to_frame(w.positions[w.indices[k + 2]] - origin);
      // Signed twice-area in the plane; edge-on triangles cast no shadow of their own.
      const double area = (b.x - a.x) * (e.y - a.y) - (b.y - a.y) * (e.x - a.x);
      if (std::abs(area) < 1e-12 * (glm::dot(b - a, b - a) + glm::dot(e - a, e - a))) continue;
      double lo = 0.0, hi = max_distance;
      // Keep the t where alpha + beta t >= 0.
      const auto keep = [&](double alpha, double beta) {
        if (beta == 0.0) {
          if (alpha < 0.0) hi = -1.0;
        } else if (beta > 0.0) {
          lo = std::max(lo, -alpha / beta);
        } else {
          hi = std::min(hi, -alpha / beta);
        }
      };
      // Barycentric weight of vertex q2 opposite the edge q0 q1, linear in t: the signed area
      // of (q0, q1, p(t)) over the triangle's.
      const auto weight = [&](const glm::dvec3& q0, const glm::dvec3& q1, double& alpha, double& beta) {
        const double ex = q1.x - q0.x, ey = q1.y - q0.y;
        alpha = (ex * (-q0.y) - ey * (-q0.x)) / area;
        beta = (ex * d.y - ey * d.x) / area;
      };
      double wa0, wa1, wb0, wb1, we0, we1;
      weight(b, e, wa0, wa1);  // vertex a's weight
      weight(e, a, wb0, wb1);  // vertex b's
      weight(a, b, we0, we1);  // vertex e's
      keep(wa0, wa1);
      keep(wb0, wb1);
      keep(we0, we1);
      // Behind the triangle (further from the sun): its plane's height at the point's
      // projection, less the point's own height, is positive.
      keep(wa0 * a.z + wb0 * b.z + we0 * e.z, wa1 * a.z + wb1 * b.z + we1 * e.z - d.z);
      if (hi > lo) parts.push_back({lo, hi});
    }
  }
  std::sort(parts.begin(), parts.end(), [](const Interval& x, const Interval& y) { return x.begin < y.begin; });
  std::vector<Interval> merged;
  for (const Interval& p : parts) {
    if (!merged.empty() && p.begin <= merged.back().end) {
      merged.back().end = std::max(merged.back().end, p.end);
    } else {
      merged.push_back(p);
    }
  }
  return merged;
}

}  // namespace atmolut::viewer
