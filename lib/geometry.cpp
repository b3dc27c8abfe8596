#include "atmolut/geometry.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace atmolut {

SphereHits intersect_sphere(const glm::dvec3& origin, const glm::dvec3& dir,
                            const glm::dvec3& center, double radius) {
  // Haines et al.: the discriminant from the centre-to-line offset l, not from (o.d)^2 - (o.o - R^2),
  // which cancels when |o| >> R; the two roots as c/q and q so neither subtracts close values.
  const glm::dvec3 o = origin - center;
  const double b = -glm::dot(o, dir);
  const glm::dvec3 l = o + b * dir;
  const double l_len = glm::length(l);
  const double discriminant = (radius - l_len) * (radius + l_len);
  SphereHits hits;
  if (discriminant < 0.0) return hits;
  const double o_len = glm::length(o);
  const double c = (o_len - radius) * (o_len + radius);
  const double q = b + std::copysign(std::sqrt(discriminant), b);  // copysign(., +0) is +: no 0/0
  double t0 = q != 0.0 ? c / q : 0.0;
  double t1 = q;
  if (t0 > t1) std::swap(t0, t1);
  hits.hit = true;
  hits.t_near = t0;
  hits.t_far = t1;
  return hits;
}

void stand_on_ground(glm::dvec3& p, double& r, double bottom_radius) {
  if (r >= bottom_radius) return;
  p = r > 0.0 ? p * (bottom_radius / r) : glm::dvec3(0.0, 0.0, bottom_radius);
  r = bottom_radius;
}

AirSegment whole_ray_from(const glm::dvec3& p, double r, const glm::dvec3& dir, const glm::dvec3& sun,
                          double bottom_radius, double top_radius) {
  AirSegment seg;
  seg.r = r;
  seg.mu = clamp_cosine(glm::dot(p, dir) / r);
  seg.mu_s = clamp_cosine(glm::dot(p, sun) / r);
  seg.nu = clamp_cosine(glm::dot(dir, sun));
  seg.ray_hits_ground = seg.ends_on_ground = ray_intersects_ground(r, seg.mu, bottom_radius);
  seg.length = distance_to_nearest_boundary(r, seg.mu, bottom_radius, top_radius, seg.ray_hits_ground);
  seg.in_air = seg.length > 0.0;
  return seg;
}

AirSegment clip_to_atmosphere(const ViewRay& ray, const glm::dvec3& planet_center,
                              double bottom_radius, double top_radius) {
  const glm::dvec3 dir = glm::normalize(ray.direction);
  const glm::dvec3 sun = glm::normalize(ray.sun_direction);
  glm::dvec3 p = ray.origin - planet_center;
  double r = glm::length(p);
  stand_on_ground(p, r, bottom_radius);
  double start_distance = 0.0;
  if (r > top_radius) {
    const SphereHits hits = intersect_sphere(p, dir, glm::dvec3(0.0), top_radius);
    if (!hits.hit || hits.t_far <= 0.0) return AirSegment{};  // misses the atmosphere
    start_distance = std::max(hits.t_near, 0.0);
    p += start_distance * dir;
    r = top_radius;  // the entry point lies on the top sphere; |p| carries rounding only
  }
  AirSegment seg = whole_ray_from(p, r, dir, sun, bottom_radius, top_radius);
  seg.start_distance = start_distance;
  if (ray.max_distance >= 0.0) {
    const double remaining = ray.max_distance - start_distance;
    if (remaining < seg.length) {
      seg.length = std::max(remaining, 0.0);
      seg.ends_on_ground = false;
      seg.in_air = seg.length > 0.0;
    }
  }
  return seg;
}

ViewRay view_ray_from_angles(double bottom_radius, double altitude_m, double view_zenith_rad,
                             double sun_zenith_rad, double azimuth_rad, double max_distance_m) {
  ViewRay ray;
  ray.origin = glm::dvec3(0.0, 0.0, bottom_radius + altitude_m);
  const double sv = std::sin(view_zenith_rad);
  ray.direction = glm::dvec3(sv * std::cos(azimuth_rad), sv * std::sin(azimuth_rad), std::cos(view_zenith_rad));
  ray.sun_direction = glm::dvec3(std::sin(sun_zenith_rad), 0.0, std::cos(sun_zenith_rad));
  ray.max_distance = max_distance_m;
  return ray;
}

}  // namespace atmolut
