// atmolut-viewer's interactive camera (apps/viewer/camera.h), GL-free: it starts at its view
// preset, stays above the ground, keeps its distance in orbit, and has a frame (no NaN) when it
// looks along the local zenith.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <atmolut/views.h>

#include "camera.h"

namespace atmolut::viewer {
namespace {

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// A valid frame: finite, unit forward and up, orthogonal; the sun where the camera keeps it.
void expect_sound(const Camera& c) {
  const ViewPreset& v = c.view();
  ASSERT_TRUE(finite(v.position) && finite(v.forward) && finite(v.up));
  ASSERT_TRUE(std::isfinite(v.sun_zenith_deg) && std::isfinite(v.sun_azimuth_deg));
  EXPECT_NEAR(glm::length(v.forward), 1.0, 1e-12);
  EXPECT_NEAR(glm::length(v.up), 1.0, 1e-12);
  EXPECT_NEAR(glm::dot(v.forward, v.up), 0.0, 1e-12);
  EXPECT_LT(glm::length(sun_direction(v) - c.sun_direction_world()), 1e-9);
  EXPECT_GT(c.altitude_m(), 0.0);
}

void expect_same_view(const ViewPreset& a, const ViewPreset& b, double tolerance) {
  EXPECT_LE(glm::length(a.position - b.position), tolerance * glm::length(b.position));
  EXPECT_LE(glm::length(a.forward - b.forward), tolerance);
  EXPECT_LE(glm::length(a.up - b.up), tolerance);
  EXPECT_EQ(a.vertical_fov_deg, b.vertical_fov_deg);
  EXPECT_NEAR(a.sun_zenith_deg, b.sun_zenith_deg, tolerance * 180.0);
  EXPECT_NEAR(a.sun_azimuth_deg, b.sun_azimuth_deg, tolerance * 180.0);
}

CameraInput drag(double x_px, double y_px) {
  CameraInput in;
  in.drag_x_px = x_px;
  in.drag_y_px = y_px;
  return in;
}

TEST(ViewerCamera, ItsViewIsThePresetItStartedFrom) {
  for (const char* atmosphere : {"earth", "seed"}) {
    const AtmosphereParams p = preset(atmosphere);
    for (const std::string& name : view_preset_names()) {
      SCOPED_TRACE(std::string(atmosphere) + " " + name);
      const ViewPreset start = view_preset(name, p);
      Camera c(start, p.bottom_radius, p.top_radius);
      c.update(CameraInput{});  // no input: no change
      const ViewPreset& v = c.view();
      EXPECT_EQ(v.name, start.name);
      EXPECT_EQ(v.position, start.position);
      EXPECT_EQ(v.forward, start.forward);
      EXPECT_EQ(v.up, start.up);
      EXPECT_EQ(v.vertical_fov_deg, start.vertical_fov_deg);
      EXPECT_EQ(v.sun_zenith_deg, start.sun_zenith_deg);
      EXPECT_EQ(v.sun_azimuth_deg, start.sun_azimuth_deg);
      EXPECT_EQ(c.sun_direction_world(), sun_direction(start));
      // Its own state (heading, pitch, world sun) gives the preset back: a turn there and back
      // (up first: `space` looks straight down, where pitching further down is clamped).
      c.update(drag(3.0, -2.0));
      c.update(drag(0.0, 2.0));
      c.update(drag(-3.0, 0.0));
      expect_same_view(c.view(), start, 1e-12);
      c.reset(start);
      EXPECT_EQ(c.view().forward, start.forward);
    }
  }
}

TEST(ViewerCamera, MovingDownOrIntoTheGroundKeepsTheAltitudePositive) {
  const AtmosphereParams p = preset("earth");
  Camera c(view_preset("ground-noon", p), p.bottom_radius, p.top_radius);
  CameraInput down;
  down.dt_s = 0.5;
  down.move_up = -1.0;
  down.speed_factor = 10.0;
  for (int k = 0; k < 50; ++k) c.update(down);
  expect_sound(c);
  EXPECT_NEAR(c.altitude_m(), c.min_altitude_m(), 1e-6);
  // Straight down along the view, and one step far longer than the way to the ground.
  c.update(drag(0.0, 1e5));
  CameraInput ahead;
  ahead.dt_s = 1e6;
  ahead.move_forward = 1.0;
  c.update(ahead);
  expect_sound(c);
  EXPECT_GE(c.altitude_m(), 0.5 * c.min_altitude_m());
  // And out: never beyond the far limit.
  CameraInput up;
  up.dt_s = 1e3;
  up.move_up = 1.0;
  up.speed_factor = 10.0;
  for (int k = 0; k < 20; ++k) c.update(up);
  expect_sound(c);
  EXPECT_LE(c.distance_m(), c.max_distance_m() * (1.0 + 1e-12));
}

TEST(ViewerCamera, FlightSpeedScalesWithAltitude) {
  const AtmosphereParams p = preset("earth");
  const Camera low(view_preset("ground-noon", p), p.bottom_radius, p.top_radius);
  const Camera high(view_preset("space", p), p.bottom_radius, p.top_radius);
  EXPECT_GT(low.flight_speed_m_per_s(), 0.5);
  EXPECT_LT(low.flight_speed_m_per_s(), 20.0);
  EXPECT_GT(high.flight_speed_m_per_s(), 1e6);
}

TEST(ViewerCamera, OrbitKeepsTheDistanceAndZoomsByAltitude) {
  const AtmosphereParams p = preset("earth");
  for (const char* name : {"orbit-400km", "space", "ground-noon"}) {
    SCOPED_TRACE(name);
    Camera c(view_preset(name, p), p.bottom_radius, p.top_radius);
    c.set_mode(CameraMode::orbit);
    const double distance = c.distance_m();
    const glm::dvec3 start = c.view().position;
    for (int k = 0; k < 40; ++k) c.update(drag(37.0 * std::sin(k), 23.0 * std::cos(0.7 * k)));
    expect_sound(c);
    EXPECT_NEAR(c.distance_m(), distance, 1e-12 * distance);
    EXPECT_GT(glm::length(c.view().position - start), 0.0);  // it moved over the sphere
    // The wheel: 0.8 of the altitude a step in, the far limit out.
    const double altitude = c.altitude_m();
    CameraInput wheel;
    wheel.wheel_steps = 1.0;
    c.update(wheel);
    EXPECT_NEAR(c.altitude_m(), 0.8 * altitude, 1e-6 * altitude);
    wheel.wheel_steps = 500.0;
    c.update(wheel);
    expect_sound(c);
    wheel.wheel_steps = -500.0;
    c.update(wheel);
    expect_sound(c);
    EXPECT_NEAR(c.distance_m(), c.max_distance_m(), 1e-9 * c.max_distance_m());
  }
}

TEST(ViewerCamera, LookingAlongTheZenithHasAFrame) {
  const AtmosphereParams p = preset("earth");
  // `space` looks down the zenith at the +z pole; ground-noon pitched straight up looks along it.
  Camera space(view_preset("space", p), p.bottom_radius, p.top_radius);
  Camera up(view_preset("ground-noon", p), p.bottom_radius, p.top_radius);
  up.update(drag(0.0, -1e6));
  EXPECT_NEAR(glm::dot(up.view().forward, glm::normalize(up.view().position)), 1.0, 1e-12);
  for (Camera* c : {&space, &up}) {
    expect_sound(*c);
    c->update(drag(0.0, 1e6 * (c == &space ? 1.0 : -1.0)));  // further past the pole: clamped
    expect_sound(*c);
    c->update(drag(150.0, 0.0));  // turning about the view
    expect_sound(*c);
    CameraInput move;
    move.dt_s = 0.1;
    move.move_forward = 1.0;
    move.move_right = 1.0;
    move.move_up = 1.0;
    c->update(move);
    expect_sound(*c);
    c->set_mode(CameraMode::orbit);
    c->update(drag(40.0, -30.0));
    expect_sound(*c);
  }
}

TEST(ViewerCamera, TheSunStaysFixedInTheWorld) {
  const AtmosphereParams p = preset("earth");
  Camera c(view_preset("flight-10km", p), p.bottom_radius, p.top_radius);
  c.set_sun(80.0, -30.0);
  EXPECT_EQ(c.view().sun_zenith_deg, 80.0);
  EXPECT_EQ(c.view().sun_azimuth_deg, -30.0);
  const glm::dvec3 sun = c.sun_direction_world();
  c.update(drag(200.0, 50.0));
  EXPECT_NE(c.view().sun_azimuth_deg, -30.0);  // the camera turned under it
  c.set_mode(CameraMode::orbit);
  c.update(drag(500.0, 300.0));
  expect_sound(c);
  EXPECT_EQ(c.sun_direction_world(), sun);
}

}  // namespace
}  // namespace atmolut::viewer
