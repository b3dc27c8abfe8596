// Ray-sphere geometry: closed forms, hit/miss decisions, and the far / offset camera.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include <atmolut/geometry.h>
#include <atmolut/params.h>

#include "hard_cases.h"

using namespace atmolut;

TEST(Geometry, DistancesMatchClosedForms) {
  const double Rg = 6360e3, Rt = 6420e3;
  EXPECT_DOUBLE_EQ(distance_to_top_boundary(Rg, 1.0, Rt), Rt - Rg);
  EXPECT_NEAR(distance_to_top_boundary(Rg, 0.0, Rt), std::sqrt(Rt * Rt - Rg * Rg), 1e-6);
  EXPECT_NEAR(distance_to_bottom_boundary(Rg + 1000.0, -1.0, Rg), 1000.0, 1e-9);
  // At the top looking down at mu = -0.5 without hitting the ground: chord 2 R_t |mu|.
  EXPECT_NEAR(distance_to_top_boundary(Rt, -0.05, Rt), 2.0 * Rt * 0.05, 1e-6);
  EXPECT_EQ(distance_to_top_boundary(Rt, 0.5, Rt), 0.0);
  EXPECT_TRUE(ray_intersects_ground(Rt, -0.5, Rg));
  EXPECT_FALSE(ray_intersects_ground(Rg, 0.0, Rg));
  EXPECT_TRUE(ray_intersects_ground(Rg, -1e-12, Rg));
}

TEST(Geometry, HorizonDecisionIsExactOnBothSides) {
  for (double alt : {1.0, 100.0, 1e4, 6e4}) {
    const double r = 6360e3 + alt;
    const double muh = horizon_mu(r, 6360e3);
    EXPECT_TRUE(ray_intersects_ground(r, muh - 1e-7, 6360e3)) << alt;
    EXPECT_FALSE(ray_intersects_ground(r, muh + 1e-7, 6360e3)) << alt;
    // Just below the horizon the ray grazes the ground after the tangent distance.
    const double d = distance_to_bottom_boundary(r, muh - 1e-7, 6360e3);
    EXPECT_NEAR(d, std::sqrt(r * r - 6360e3 * 6360e3), 0.02 * std::sqrt(r * r - 6360e3 * 6360e3)) << alt;
  }
}

TEST(Geometry, FarCameraAndOffsetPlanetGiveTheSameSegment) {
  const double Rg = 6360e3, Rt = 6420e3;
  const glm::dvec3 centre(1e7, -3e6, 2e6);
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, 0.5, 0.8));
  const glm::dvec3 side = glm::normalize(glm::cross(axis, glm::dvec3(0, 0, 1)));
  const glm::dvec3 sun = glm::normalize(glm::dvec3(1, 1, 0));
  for (double b : {0.0, 3e6, 6.37e6, 6.41e6, Rt - 1.0}) {
    // The line at impact parameter b, seen from 3 R_t and from 1e11 m.
    const glm::dvec3 closest = centre + b * side;
    const glm::dvec3 dir = -axis;
    const ViewRay near{closest + 3.0 * Rt * axis, dir, sun, -1.0};
    const ViewRay far{closest + 1e11 * axis, dir, sun, -1.0};
    const ViewRay origin_near{b * side + 3.0 * Rt * axis, dir, sun, -1.0};
    const AirSegment a = clip_to_atmosphere(near, centre, Rg, Rt);
    const AirSegment f = clip_to_atmosphere(far, centre, Rg, Rt);
    const AirSegment o = clip_to_atmosphere(origin_near, glm::dvec3(0.0), Rg, Rt);
    ASSERT_TRUE(a.in_air && f.in_air && o.in_air) << b;
    EXPECT_EQ(a.ray_hits_ground, f.ray_hits_ground) << b;
    EXPECT_EQ(a.ray_hits_ground, b < Rg) << b;
    // A grazing chord amplifies the rounding of the camera's own coordinates (one ulp of 1e11 m
    // is 1.5e-5 m) by d(chord)/db = 2b / sqrt(R_t^2 - b^2): allow 4 ulps of the input times that.
    const double condition = 1.0 + 2.0 * b / std::sqrt(Rt * Rt - b * b);
    const double ulp_far = std::nextafter(1e11, 2e11) - 1e11, ulp_near = std::nextafter(3e7, 4e7) - 3e7;
    EXPECT_NEAR(f.length, a.length, 1e-6 + 4.0 * condition * ulp_far) << b;
    EXPECT_NEAR(o.length, a.length, 1e-6 + 4.0 * condition * ulp_near) << b;
    EXPECT_NEAR(f.mu, a.mu, 1e-9) << b;
    EXPECT_NEAR(f.start_distance - a.start_distance, 1e11 - 3.0 * Rt, 1e-6 + 4.0 * condition * ulp_far) << b;
    // Closed form of the chord through the shell.
    const double chord = b < Rg ? std::sqrt(Rt * Rt - b * b) - std::sqrt(Rg * Rg - b * b) : 2.0 * std::sqrt(Rt * Rt - b * b);
    EXPECT_NEAR(a.length, chord, 1e-6 * chord + 1e-6) << b;
  }
}

TEST(Geometry, TangentToTheTopFromOutside) {
  const double Rg = 6360e3, Rt = 6420e3, z = Rt + 1e7;
  for (double b : {Rt + 1.0, Rt - 1.0}) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(b, 0.0, -std::sqrt(z * z - b * b)));
    const AirSegment s = clip_to_atmosphere(ViewRay{glm::dvec3(0, 0, z), d, glm::dvec3(0, 0, 1), -1.0}, glm::dvec3(0.0), Rg, Rt);
    if (b > Rt) {
      EXPECT_FALSE(s.in_air);
    } else {
      ASSERT_TRUE(s.in_air);
      EXPECT_NEAR(s.length, 2.0 * std::sqrt(Rt * Rt - b * b), 0.5);
    }
  }
}

TEST(Geometry, HardCasesAreFinite) {
  for (const char* name : {"earth", "seed", "mars"}) {
    const AtmosphereParams p = preset(name);
    for (const auto& c : test::hard_cases(p)) {
      const AirSegment s = clip_to_atmosphere(c.ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      EXPECT_TRUE(std::isfinite(s.r) && std::isfinite(s.mu) && std::isfinite(s.mu_s) && std::isfinite(s.length))
          << name << " " << c.name;
      EXPECT_GE(s.length, 0.0) << c.name;
      if (s.in_air) {
        EXPECT_GE(s.r, p.bottom_radius) << c.name;
        EXPECT_LE(s.r, p.top_radius) << c.name;
      }
    }
  }
}

TEST(Geometry, CameraBelowGroundStandsOnIt) {
  const AirSegment s = clip_to_atmosphere(ViewRay{glm::dvec3(0, 0, 6360e3 - 1e-3), glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1), -1.0},
                                          glm::dvec3(0.0), 6360e3, 6420e3);
  EXPECT_EQ(s.r, 6360e3);
  EXPECT_NEAR(s.length, 60e3, 1e-6);
  const AirSegment down = clip_to_atmosphere(ViewRay{glm::dvec3(0, 0, 6360e3), glm::dvec3(0, 0, -1), glm::dvec3(0, 0, 1), -1.0},
                                             glm::dvec3(0.0), 6360e3, 6420e3);
  EXPECT_FALSE(down.in_air);
}
