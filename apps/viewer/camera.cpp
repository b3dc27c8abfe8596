#include "camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace atmolut::viewer {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHalfPi = std::numbers::pi / 2.0;
// Below this length a vector's horizontal part has no direction (views.cpp's own threshold).
constexpr double kDegenerate = 1e-9;

glm::dvec3 horizontal(const glm::dvec3& v, const glm::dvec3& zenith) { return v - glm::dot(v, zenith) * zenith; }

// A unit vector orthogonal to the unit `z`: the last resort of a frame with no other hint.
glm::dvec3 any_orthogonal(const glm::dvec3& z) {
  const glm::dvec3 axis = std::abs(z.x) < 0.9 ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 1.0, 0.0);
  return glm::normalize(horizontal(axis, z));
}

// Rotates v by `angle` about the unit `axis` (Rodrigues).
glm::dvec3 rotate(const glm::dvec3& v, const glm::dvec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + glm::cross(axis, v) * s + axis * glm::dot(axis, v) * (1.0 - c);
}

// The angle between two unit vectors, accurate near 0 and pi.
double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

}  // namespace

const char* camera_mode_name(CameraMode mode) { return mode == CameraMode::orbit ? "orbit" : "free flight"; }

Camera::Camera(const ViewPreset& start, double bottom_radius_m, double top_radius_m)
    : bottom_radius_m_(bottom_radius_m),
      // 6 cm and 6 m on Earth's 60 km shell; the seed planet's 4 m shell scales them down.
      min_altitude_m_(1e-6 * (top_radius_m - bottom_radius_m)),
      max_distance_m_(100.0 * top_radius_m),
      speed_floor_m_(1e-4 * (top_radius_m - bottom_radius_m)) {
  reset(start);
}

void Camera::reset(const ViewPreset& start) {
  view_ = start;
  position_ = start.position;
  const glm::dvec3 z = zenith();
  const double up_part = glm::dot(start.forward, z);
  const glm::dvec3 ahead = horizontal(start.forward, z);
  if (glm::length(ahead) > kDegenerate) {
    heading_ = glm::normalize(ahead);
  } else {
    // Forward along the zenith: the image's up is -sin(pitch) heading.
    const glm::dvec3 up_ahead = horizontal(start.up, z);
    heading_ = glm::length(up_ahead) > kDegenerate ? glm::normalize(up_ahead) * (up_part < 0.0 ? 1.0 : -1.0)
                                                   : any_orthogonal(z);
  }
  pitch_rad_ = std::atan2(up_part, glm::length(ahead));
  sun_ = atmolut::sun_direction(start);
}

void Camera::toggle_mode() {
  mode_ = mode_ == CameraMode::free_flight ? CameraMode::orbit : CameraMode::free_flight;
}

glm::dvec3 Camera::zenith() const { return glm::normalize(position_); }

glm::dvec3 Camera::forward() const {
  return std::cos(pitch_rad_) * heading_ + std::sin(pitch_rad_) * zenith();
}

glm::dvec3 Camera::right() const { return glm::normalize(glm::cross(heading_, zenith())); }

double Camera::distance_m() const { return glm::length(position_); }

double Camera::altitude_m() const { return distance_m() - bottom_radius_m_; }

double Camera::flight_speed_m_per_s() const {
  return 0.5 * std::max(altitude_m(), speed_floor_m_) * speed_scale_;
}

void Camera::update(const CameraInput& input) {
  if (mode_ == CameraMode::free_flight)
    fly(input);
  else
    orbit(input);
}

void Camera::fly(const CameraInput& in) {
  bool changed = false;
  // Looking around: a drag of the image's height turns by the vertical field, towards the drag.
  const double rad_per_px = view_.vertical_fov_deg * kDeg / std::max(in.viewport_height_px, 1);
  if (in.drag_x_px != 0.0) {
    const double yaw = in.drag_x_px * rad_per_px;
    heading_ = glm::normalize(std::cos(yaw) * heading_ + std::sin(yaw) * right());
    changed = true;
  }
  if (in.drag_y_px != 0.0) {
    pitch_rad_ = std::clamp(pitch_rad_ - in.drag_y_px * rad_per_px, -kHalfPi, kHalfPi);
    changed = true;
  }
  if (in.wheel_steps != 0.0) speed_scale_ = std::clamp(speed_scale_ * std::pow(1.25, in.wheel_steps), 1e-3, 1e3);
  if (in.dt_s > 0.0 && (in.move_forward != 0.0 || in.move_right != 0.0 || in.move_up != 0.0)) {
    const double step_m = flight_speed_m_per_s() * in.speed_factor * in.dt_s;
    const glm::dvec3 direction = in.move_forward * forward() + in.move_right * right() + in.move_up * zenith();
    settle(position_ + step_m * direction);
    changed = true;
  }
  if (changed) rebuild_view();
}

void Camera::orbit(const CameraInput& in) {
  bool changed = false;
  if (in.drag_x_px != 0.0 || in.drag_y_px != 0.0) {
    // The planet follows the mouse: the camera moves the other way over the sphere, by the
    // drag's angle in the image scaled by altitude / distance (the ground under the cursor
    // keeps up from space; near the ground a drag moves a few altitudes).
    const glm::dvec3 z = zenith();
    const glm::dvec3 travel = -in.drag_x_px * right() + in.drag_y_px * heading_;
    const double rad_per_px = view_.vertical_fov_deg * kDeg / std::max(in.viewport_height_px, 1);
    const double angle = glm::length(travel) * rad_per_px * altitude_m() / distance_m();
    const glm::dvec3 axis = glm::cross(z, glm::normalize(travel));
    if (angle > 0.0 && glm::length(axis) > kDegenerate) {
      const glm::dvec3 unit_axis = glm::normalize(axis);
      const double distance = distance_m();
      // Position and heading turn rigidly about the centre; the distance is kept exactly.
      position_ = glm::normalize(rotate(position_, unit_axis, angle)) * distance;
      heading_ = rotate(heading_, unit_axis, angle);
      settle(position_);
      changed = true;
    }
  }
  if (in.wheel_steps != 0.0) {
    // Zoom: the altitude by a factor per step, so both 1 m and 1e8 m take a few steps.
    const double altitude = altitude_m() * std::pow(0.8, in.wheel_steps);
    settle(zenith() * (bottom_radius_m_ + altitude));
    changed = true;
  }
  if (changed) rebuild_view();
}

void Camera::settle(const glm::dvec3& new_position) {
  const double r = glm::length(new_position);
  const double r_min = bottom_radius_m_ + min_altitude_m_;
  if (!(r > 0.0) || !std::isfinite(r)) return;  // keeps the old position
  position_ = new_position * (std::clamp(r, r_min, max_distance_m_) / r);
  // The heading moves with the local zenith (its tilt out of the new horizontal removed).
  const glm::dvec3 z = zenith();
  glm::dvec3 h = horizontal(heading_, z);
  if (glm::length(h) <= kDegenerate) h = horizontal(view_.up, z);
  heading_ = glm::length(h) > kDegenerate ? glm::normalize(h) : any_orthogonal(z);
}

void Camera::set_sun(double zenith_deg, double azimuth_deg) {
  view_.sun_zenith_deg = zenith_deg;
  view_.sun_azimuth_deg = azimuth_deg;
  sun_ = atmolut::sun_direction(view_);
}

void Camera::rebuild_view() {
  const glm::dvec3 z = zenith();
  view_.position = position_;
  view_.forward = glm::normalize(forward());
  view_.up = glm::normalize(-std::sin(pitch_rad_) * heading_ + std::cos(pitch_rad_) * z);
  // The world sun in this frame's angles, with views.cpp's azimuth reference (forward's
  // horizontal part, or up's where forward is vertical), so sun_direction(view_) gives it back.
  glm::dvec3 ahead = horizontal(view_.forward, z);
  if (glm::length(ahead) < kDegenerate) ahead = horizontal(view_.up, z);
  ahead = glm::normalize(ahead);
  const glm::dvec3 across = glm::cross(ahead, z);
  view_.sun_zenith_deg = angle_between(sun_, z) / kDeg;
  view_.sun_azimuth_deg = std::atan2(glm::dot(sun_, across), glm::dot(sun_, ahead)) / kDeg;
}

}  // namespace atmolut::viewer
