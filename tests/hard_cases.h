#pragma once
// The hard cases (docs/physics.md, section 8) as view rays, shared by the test suites.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include <atmolut/geometry.h>
#include <atmolut/params.h>

namespace atmolut::test {

struct HardCase {
  std::string name;
  ViewRay ray;
};

inline glm::dvec3 direction_from_mu(double mu) {
  return glm::dvec3(std::sqrt(std::max(0.0, 1.0 - mu * mu)), 0.0, mu);
}

// Cameras, views, suns and segments that break naive code; the camera sits on +z of a planet
// centred at the origin unless the case says otherwise.
inline std::vector<HardCase> hard_cases(const AtmosphereParams& p) {
  const double Rg = p.bottom_radius, Rt = p.top_radius;
  std::vector<HardCase> cases;
  const glm::dvec3 sun_zenith(0, 0, 1), sun_horizon(1, 0, 0);
  const glm::dvec3 sun_below = glm::normalize(glm::dvec3(1.0, 0.0, -0.35));  // 110 degrees
  const glm::dvec3 suns[] = {sun_zenith, sun_horizon, sun_below, glm::dvec3(-1, 0, 0)};
  const double altitudes[] = {0.0, -1e-3, p.thickness(), p.thickness() + 1.0, 1e4 + p.thickness(), 1e7, 1e11};
  for (double alt : altitudes) {
    const double r = Rg + alt;
    const double muh = horizon_mu(std::min(std::max(r, Rg), Rt), Rg);
    const double views[] = {1.0, -1.0, 0.0, -0.5, muh + 1e-7, muh - 1e-7, muh};
    for (double mu : views)
      for (const glm::dvec3& s : suns)
        cases.push_back({"alt " + std::to_string(alt) + " mu " + std::to_string(mu),
                         ViewRay{glm::dvec3(0, 0, r), direction_from_mu(mu), s, -1.0}});
  }
  // Tangent to the top from outside: missing by 1 m and hitting by 1 m, camera 1e7 m out.
  for (double b : {Rt + 1.0, Rt - 1.0}) {
    const double z = Rt + 1e7;
    const glm::dvec3 d = glm::normalize(glm::dvec3(b, 0.0, -std::sqrt(z * z - b * b)));
    for (const glm::dvec3& s : suns) cases.push_back({"tangent to top b " + std::to_string(b), ViewRay{glm::dvec3(0, 0, z), d, s, -1.0}});
  }
  // Segments of 1 mm and 1e6 m, ν = ±1.
  for (double dist : {1e-3, 1e6}) {
    cases.push_back({"segment " + std::to_string(dist), ViewRay{glm::dvec3(0, 0, Rg + 10.0), direction_from_mu(0.01), sun_horizon, dist}});
    cases.push_back({"nu=+1 segment", ViewRay{glm::dvec3(0, 0, Rg + 10.0), sun_horizon, sun_horizon, dist}});
    cases.push_back({"nu=-1 segment", ViewRay{glm::dvec3(0, 0, Rg + 10.0), -sun_horizon, sun_horizon, dist}});
  }
  return cases;
}

}  // namespace atmolut::test
