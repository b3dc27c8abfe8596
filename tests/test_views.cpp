// The view presets (include/atmolut/views.h, docs/views.md): their frames, the pixel-centre rule,
// the horizon of `sunset` mid-frame and the whole planet in `space`.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <atmolut/error.h>
#include <atmolut/views.h>

namespace atmolut {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double angle(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

TEST(Views, FramesAreOrthonormalAndTheSunIsWhereItIsNamed) {
  for (const char* atmosphere : {"earth", "seed", "mars"}) {
    const AtmosphereParams params = preset(atmosphere);
    for (const std::string& name : view_preset_names()) {
      SCOPED_TRACE(std::string(atmosphere) + " " + name);
      const ViewPreset v = view_preset(name, params);
      EXPECT_EQ(v.name, name);
      EXPECT_NEAR(glm::length(v.forward), 1.0, 1e-12);
      EXPECT_NEAR(glm::length(v.up), 1.0, 1e-12);
      EXPECT_NEAR(glm::dot(v.forward, v.up), 0.0, 1e-12);
      EXPECT_GE(glm::length(v.position), params.bottom_radius);
      const glm::dvec3 sun = sun_direction(v);
      EXPECT_NEAR(glm::length(sun), 1.0, 1e-12);
      EXPECT_NEAR(angle(sun, local_zenith(v)), v.sun_zenith_deg * kDeg, 1e-9);
    }
  }
}

TEST(Views, TheCentrePixelLooksAlongForwardAndRowZeroIsTheTop) {
  const AtmosphereParams params = preset("earth");
  for (const std::string& name : view_preset_names()) {
    SCOPED_TRACE(name);
    const ViewPreset v = view_preset(name, params);
    // An even size: the centre lies between pixels; an odd one: on the middle pixel's centre.
    EXPECT_LT(angle(pixel_ray(v, 1280, 720, 639.5, 359.5).direction, v.forward), 1e-12);
    EXPECT_LT(angle(pixel_ray(v, 97, 55, 48.0, 27.0).direction, v.forward), 1e-12);
    const ViewRay top = pixel_ray(v, 96, 54, 47.5, 0.0), bottom = pixel_ray(v, 96, 54, 47.5, 53.0);
    EXPECT_GT(glm::dot(top.direction, v.up), 0.0);
    EXPECT_LT(glm::dot(bottom.direction, v.up), 0.0);
    const ViewRay left = pixel_ray(v, 96, 54, 0.0, 26.5), right = pixel_ray(v, 96, 54, 95.0, 26.5);
    EXPECT_LT(glm::dot(left.direction, view_right(v)), 0.0);
    EXPECT_GT(glm::dot(right.direction, view_right(v)), 0.0);
    // The top edge of row 0 to the bottom edge of the last row spans the vertical field.
    const double span = angle(pixel_ray(v, 96, 54, 47.5, -0.5).direction, pixel_ray(v, 96, 54, 47.5, 53.5).direction);
    EXPECT_NEAR(span, v.vertical_fov_deg * kDeg, 1e-12);
    EXPECT_EQ(top.origin, v.position);
    EXPECT_EQ(top.sun_direction, sun_direction(v));
  }
}

TEST(Views, SunsetHasTheHorizonMidFrame) {
  for (const char* atmosphere : {"earth", "seed"}) {
    const AtmosphereParams params = preset(atmosphere);
    const ViewPreset v = view_preset("sunset", params);
    const double r = glm::length(v.position);
    const double horizon_elevation = std::asin(horizon_mu(r, params.bottom_radius));  // below 0
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{96, 54}, std::pair{97, 55}}) {
      SCOPED_TRACE(std::string(atmosphere) + " " + std::to_string(w) + "x" + std::to_string(h));
      const double pixel = v.vertical_fov_deg * kDeg / h;
      // The middle row: the frame's middle line (between two rows for an even height).
      const ViewRay mid = pixel_ray(v, w, h, 0.5 * w - 0.5, 0.5 * h - 0.5);
      const double elevation = std::asin(glm::dot(mid.direction, local_zenith(v)));
      EXPECT_LT(std::abs(elevation - horizon_elevation), 0.5 * pixel);
      // The ray just above grazes past the ground; the one just below hits it.
      const double mu_above = glm::dot(pixel_ray(v, w, h, 0.5 * w - 0.5, 0.5 * h - 1.0).direction, local_zenith(v));
      const double mu_below = glm::dot(pixel_ray(v, w, h, 0.5 * w - 0.5, 0.5 * h).direction, local_zenith(v));
      EXPECT_FALSE(ray_intersects_ground(r, mu_above, params.bottom_radius));
      EXPECT_TRUE(ray_intersects_ground(r, mu_below, params.bottom_radius));
    }
  }
}

TEST(Views, SpaceHoldsTheWholePlanet) {
  for (const char* atmosphere : {"earth", "seed", "mars"}) {
    const AtmosphereParams params = preset(atmosphere);
    const ViewPreset v = view_preset("space", params);
    for (auto [w, h] : {std::pair{1280, 720}, std::pair{96, 54}, std::pair{64, 64}}) {
      SCOPED_TRACE(std::string(atmosphere) + " " + std::to_string(w) + "x" + std::to_string(h));
      int hits = 0;
      // Every pixel on the image's border misses the atmosphere's top sphere.
      const auto hits_air = [&](int x, int y) {
        return intersect_sphere(v.position, pixel_ray(v, w, h, x, y).direction, {}, params.top_radius).hit;
      };
      for (int x = 0; x < w; ++x) hits += hits_air(x, 0) + hits_air(x, h - 1);
      for (int y = 0; y < h; ++y) hits += hits_air(0, y) + hits_air(w - 1, y);
      EXPECT_EQ(hits, 0);
      EXPECT_TRUE(intersect_sphere(v.position, v.forward, {}, params.bottom_radius).hit);
    }
  }
}

TEST(Views, AnUnknownNameThrowsWithTheList) {
  try {
    view_preset("noon", preset("earth"));
    FAIL() << "no exception";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("\"noon\""), std::string::npos) << message;
    for (const std::string& name : view_preset_names()) EXPECT_NE(message.find(name), std::string::npos) << message;
  }
  EXPECT_EQ(view_preset_names().size(), 7u);
  EXPECT_EQ(view_preset("seed-scene", preset("seed")).atmosphere, "seed");
}

}  // namespace
}  // namespace atmolut
