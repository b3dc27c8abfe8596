#pragma once
// atmolut-viewer's interactive camera, GL-free: free flight and an orbit about the planet's
// centre, in double, planet-centred metres. Its output is a ViewPreset, so the window's frames
// go through the same frame_inputs and inverse_view_projection as a screenshot.
//
// The state: the position, a horizontal heading (unit, orthogonal to the local zenith) and the
// pitch of forward above the local horizontal. The image's up is in the vertical plane of
// forward (no roll), so looking straight up or down (pitch +-90 degrees, at a pole or anywhere)
// keeps a defined frame. The sun is fixed in world space; the ViewPreset's sun angles follow the
// camera.
#include <glm/vec3.hpp>

#include <atmolut/views.h>

namespace atmolut::viewer {

enum class CameraMode { free_flight, orbit };
const char* camera_mode_name(CameraMode mode);

// One frame's input, from any window system (window.cpp maps GLFW's keys and mouse to it).
struct CameraInput {
  double dt_s = 0.0;         // time since the last frame
  double move_forward = 0;   // -1 to 1 (free flight): W / S, along the view
  double move_right = 0;     // D / A
  double move_up = 0;        // E / Q, along the local zenith
  double speed_factor = 1;   // e.g. 10 with Shift, 0.1 with Ctrl
  // The mouse's travel in pixels while the drag button is held, x to the right, y down: looks
  // around in free flight, turns the planet under the camera in orbit.
  double drag_x_px = 0, drag_y_px = 0;
  double wheel_steps = 0;    // > 0 away from the user: orbit zooms in, free flight speeds up
  int viewport_height_px = 720;  // a drag of the image's height turns by its vertical field
};

class Camera {
 public:
  // Starts at `start`: view() equals it field by field until the first move or set_sun. The
  // camera stays between min_altitude_m() above the ground sphere (bottom_radius_m) and
  // max_distance_m() from the centre (scaled from the shell's thickness and top radius).
  Camera(const ViewPreset& start, double bottom_radius_m, double top_radius_m);

  // Back to `start` (the mode and the speed stay).
  void reset(const ViewPreset& start);

  const ViewPreset& view() const { return view_; }
  CameraMode mode() const { return mode_; }
  void set_mode(CameraMode mode) { mode_ = mode; }
  void toggle_mode();

  // Applies one frame's input in the current mode.
  void update(const CameraInput& input);

  // The sun at the camera, in the ViewPreset's angles (zenith from the local zenith, azimuth
  // from the view's forward azimuth towards its right); it then stays fixed in world space.
  void set_sun(double zenith_deg, double azimuth_deg);
  const glm::dvec3& sun_direction_world() const { return sun_; }

  double altitude_m() const;
  double distance_m() const;  // from the planet's centre
  // Free flight's speed at speed_factor 1: half the altitude per second (3 m/s at least on
  // Earth's shell), times the wheel's scale.
  double flight_speed_m_per_s() const;
  double speed_scale() const { return speed_scale_; }
  double min_altitude_m() const { return min_altitude_m_; }
  double max_distance_m() const { return max_distance_m_; }

 private:
  void fly(const CameraInput& input);
  void orbit(const CameraInput& input);
  // Keeps the position between the ground's and the far limit, and the heading horizontal
  // there (moved with the local zenith).
  void settle(const glm::dvec3& new_position);
  void rebuild_view();
  glm::dvec3 zenith() const;
  glm::dvec3 forward() const;
  glm::dvec3 right() const;  // forward x up = heading x zenith

  ViewPreset view_;
  glm::dvec3 position_{0.0}, heading_{1.0, 0.0, 0.0}, sun_{0.0, 0.0, 1.0};
  double pitch_rad_ = 0.0;
  double bottom_radius_m_, min_altitude_m_, max_distance_m_, speed_floor_m_;
  double speed_scale_ = 1.0;
  CameraMode mode_ = CameraMode::free_flight;
};

}  // namespace atmolut::viewer
