#pragma once
// atmolut-viewer's objects on GL 4.1 core: each frame's G-buffer of the meshes (distance from the
// camera along the pixel's ray, world normal, albedo), the sun's shadow map of them, the ground's
// albedo map, and the GLSL the scene's fragment shader reads them with (objects_glsl()). Needs a
// current GlContext from construction to destruction.
//
// Float safety (docs/shaders.md section 3): every matrix is built in double on the CPU and
// rounded to float only after the camera (or the shadow box's centre) is subtracted, so the GPU
// sees camera-relative positions of the size of the scene, never planet-centred ones.
//
// The shadow: an orthographic depth map along the sun over the objects' bounding sphere, each
// texel the distance from the sphere's sun-facing tangent plane to the first surface (over the
// sphere's diameter, a float depth texture compared by the sampler). A view
// ray's shadowed interval is marched through it: the ray is clipped to the prism the map's
// square sweeps along the sun (and to its part behind the tangent plane, and to the view's
// surface), 64 steps sample the occlusion by a filtered comparison (the sampler's: four texels
// compared, then blended bilinearly; a function continuous across the shadow's edge), and a step whose two ends differ is refined by
// 8 midpoint samples. The marched occlusion o(t) gives the shadow's length L = integral o dt and
// its centroid c; the interval is [c - L/2, c + L/2]: exact for one hard-edged interval, and
// continuous where the ray leaves the shadow (L -> 0). Marched rather than analytic because the
// shadow casters are any glTF mesh (--model), not only the generated sphere, whose cylinder of
// shadow alone would have a closed form.
#include <memory>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <atmolut/gl.h>
#include <atmolut/views.h>

#include "objects.h"

namespace atmolut::viewer {

// The shadow map's frame: the objects' bounding sphere (centre, radius) with the sun as the
// third axis. Shadow coordinates of a world point p: u = (p - c).s1 / 2R + 1/2, v likewise with
// s2, and z = R - (p - c).sun, metres behind the sphere's sun-facing tangent plane.
struct ShadowFrame {
  glm::dvec3 center{0.0}, s1{1.0, 0.0, 0.0}, s2{0.0, 1.0, 0.0}, sun{0.0, 0.0, 1.0};
  double radius = 1.0;
  int size = 1024;  // texels along each side
  double texel_m() const { return 2.0 * radius / size; }
  glm::dvec3 coords(const glm::dvec3& world) const;  // (u, v, z)
};
ShadowFrame shadow_frame(const ObjectGeometry& geometry, const glm::dvec3& sun, int size);

// The scene shader's part for objects (after the shared GLSL, before the scene's main), with
// VIEWER_HAS_OBJECTS and VIEWER_HAS_ALBEDO_MAP defined as the content has them (the scene's
// defines, objects_defines()): the viewer_object_* samplers and uniforms;
// viewer_shadow_occlusion(s), viewer_shadow_coords(p), viewer_shadow_interval(view, t_end)
// (vec2(a, b), a >= b where the ray has no shadow) and viewer_ground_albedo(n, fallback)
// (albedo_map.h's rule).
const char* objects_glsl();
std::string objects_defines(const SceneContent& content);

class ObjectsGl {
 public:
  // The content must outlive this. shadow_size: the shadow map's texels along a side.
  ObjectsGl(const SceneContent& content, double bottom_radius, int shadow_size = 1024);
  ~ObjectsGl();
  ObjectsGl(const ObjectsGl&) = delete;
  ObjectsGl& operator=(const ObjectsGl&) = delete;

  bool has_objects() const { return !draws_.empty(); }
  const ObjectGeometry& geometry() const { return geometry_; }
  const ShadowFrame& frame() const { return frame_; }

  // Before each frame's scene pass: the shadow map (redrawn where the sun moved) and the
  // G-buffer at the frame's size. Restores the framebuffer binding and the viewport it found.
  void prepare(const ViewPreset& view, int width, int height);
  // Binds the G-buffer, the shadow map and the albedo map to units first_unit .. first_unit + 3
  // and sets the scene program's viewer_object_* and viewer_shadow_* uniforms for the view.
  // shadows = false: the objects are drawn but cast no shadow (what the tests compare against).
  void bind(unsigned program, int first_unit, const ViewPreset& view, bool shadows = true) const;
  // The G-buffer's geometry attachment read back (distance, normal), row 0 at the bottom.
  std::vector<float> read_geometry() const;

 private:
  struct Draw {
    unsigned vertex_array = 0, buffers[3] = {0, 0, 0};
    int index_count = 0;
    glm::vec3 albedo{0.0f};
    glm::dmat4 object_to_world{1.0};
  };
  void draw_shadow_map(const glm::dvec3& sun);
  void make_gbuffer(int width, int height);

  ObjectGeometry geometry_;
  std::vector<Draw> draws_;
  std::unique_ptr<gl::GlProgram> shadow_program_, gbuffer_program_;
  ShadowFrame frame_;
  bool shadow_valid_ = false;
  int shadow_size_;
  unsigned shadow_framebuffer_ = 0, shadow_texture_ = 0;
  unsigned gbuffer_ = 0, gbuffer_textures_[2] = {0, 0}, gbuffer_depth_ = 0;
  int gbuffer_width_ = 0, gbuffer_height_ = 0;
  unsigned albedo_texture_ = 0, empty_texture_ = 0;
};

}  // namespace atmolut::viewer
