#pragma once
// Ray-sphere geometry in one place. Every root is taken in the form that does not cancel
// (Haines et al., Ray Tracing Gems ch. 7; docs/physics.md, section 8), square roots are of max(x, 0),
// cosines are clamped to [-1, 1] and distances to >= 0, so no input gives NaN.
//
// Two vocabularies: (r, mu) for a ray that starts at radius r with zenith cosine mu, as the LUT
// parametrizations use it; and world-space rays (origin, unit direction, sphere centre) for a
// camera anywhere, including 1e11 m away from a planet whose centre is off the origin.
#include <algorithm>
#include <cmath>

#include <glm/vec3.hpp>

namespace atmolut {

// clamp_cosine, safe_sqrt (of max(x, 0)), clamp_radius (to [bottom_radius, top_radius]).
// horizon_mu: zenith cosine of the horizon seen from radius r >= bottom_radius (<= 0).
// ray_intersects_ground: whether the ray (r, mu) hits the sphere of radius bottom_radius
//   (r >= bottom_radius). Decide this once per ray and pass it down: near the horizon a
//   recomputation can flip.
// distance_to_top_boundary: from (r, mu), r <= top_radius, to where the ray leaves the sphere
//   top_radius. distance_to_bottom_boundary: from (r, mu) to the ground along a ray that hits it.
// distance_to_nearest_boundary: to where the ray ends in the atmosphere, the ground if it hits
//   it, else the top (r within [bottom_radius, top_radius]).
// radius_at, mu_at, mu_s_at: radius and zenith cosines at distance d along the ray (r, mu),
//   with the sun at mu_s and nu = view . sun (Bruneton 2017's formulas for points along a ray).
// Inline: these run per node of every ray integral in a bake and per lookup in an evaluation.
inline double clamp_cosine(double mu) { return std::clamp(mu, -1.0, 1.0); }
inline double safe_sqrt(double x) { return std::sqrt(std::max(x, 0.0)); }
inline double clamp_radius(double r, double bottom_radius, double top_radius) {
  return std::clamp(r, bottom_radius, top_radius);
}

// Distance from radius r to the horizon of the sphere of radius `radius`, sqrt(r^2 - radius^2)
// with the difference of squares factored (0 inside it): Bruneton 2017's rho at the ground, and
// H, the horizon distance of the top seen from the ground, for (top_radius, bottom_radius).
inline double horizon_distance(double r, double radius) { return safe_sqrt((r - radius) * (r + radius)); }

inline double horizon_mu(double r, double bottom_radius) {
  if (r <= bottom_radius) return 0.0;
  return -horizon_distance(r, bottom_radius) / r;
}

// Discriminant of the ground intersection, r^2 mu^2 - (r^2 - R^2), with the difference of squares
// factored so that it does not cancel for a ray near the horizon.
namespace detail {
inline double ground_discriminant(double r, double mu, double bottom_radius) {
  return r * r * mu * mu - (r - bottom_radius) * (r + bottom_radius);
}
}  // namespace detail

inline bool ray_intersects_ground(double r, double mu, double bottom_radius) {
  return mu < 0.0 && detail::ground_discriminant(r, mu, bottom_radius) >= 0.0;
}

inline double distance_to_top_boundary(double r, double mu, double top_radius) {
  const double discriminant = (top_radius - r) * (top_radius + r) + r * r * mu * mu;
  const double root = safe_sqrt(discriminant);
  // For mu > 0 the root -r mu + sqrt(...) cancels; use its conjugate (R^2 - r^2)/(r mu + sqrt).
  const double d = mu > 0.0 ? (top_radius - r) * (top_radius + r) / (r * mu + root) : -r * mu + root;
  return std::max(d, 0.0);
}

inline double distance_to_bottom_boundary(double r, double mu, double bottom_radius) {
  const double root = safe_sqrt(detail::ground_discriminant(r, mu, bottom_radius));
  const double denominator = -r * mu + root;  // > 0 on a ray that hits the ground
  if (!(denominator > 0.0)) return 0.0;
  // -r mu - sqrt(...) cancels near the horizon; (r^2 - R^2)/(-r mu + sqrt) does not.
  return std::max((r - bottom_radius) * (r + bottom_radius) / denominator, 0.0);
}

inline double distance_to_nearest_boundary(double r, double mu, double bottom_radius, double top_radius,
                                    bool ray_hits_ground) {
  return ray_hits_ground ? distance_to_bottom_boundary(r, mu, bottom_radius)
                         : distance_to_top_boundary(r, mu, top_radius);
}

inline double radius_at(double r, double mu, double d) { return safe_sqrt(d * d + 2.0 * r * mu * d + r * r); }

inline double mu_at(double r, double mu, double d, double r_d) {
  return r_d > 0.0 ? clamp_cosine((r * mu + d) / r_d) : 1.0;
}

inline double mu_s_at(double r, double mu_s, double nu, double d, double r_d) {
  return r_d > 0.0 ? clamp_cosine((r * mu_s + d * nu) / r_d) : mu_s;
}

// World-space ray against a sphere: entry and exit distances along the ray (t_near may be < 0
// when the origin is inside). `dir` must be unit length.
struct SphereHits {
  bool hit = false;
  double t_near = 0.0;
  double t_far = 0.0;
};
SphereHits intersect_sphere(const glm::dvec3& origin, const glm::dvec3& dir,
                            const glm::dvec3& center, double radius);

// The part of a view ray that lies in the air: the origin moved to the entry point for a camera
// in space, clipped at the ground and at max_distance. A camera below the ground stands on it.
struct AirSegment {
  bool in_air = false;      // false: no path through air (radiance 0, transmittance 1)
  double r = 0.0;           // radius at the segment's start
  double mu = 0.0;          // view zenith cosine there
  double mu_s = 0.0;        // sun zenith cosine there
  double nu = 0.0;          // view . sun
  double length = 0.0;      // metres of air along the ray
  bool ray_hits_ground = false;  // decided once, at the start
  bool ends_on_ground = false;   // the segment stops at the ground (not cut by max_distance)
  double start_distance = 0.0;   // distance from the camera to the start (entry from space)
};

struct ViewRay {
  glm::dvec3 origin{0.0};        // camera, world space
  glm::dvec3 direction{0.0, 0.0, 1.0};
  glm::dvec3 sun_direction{0.0, 0.0, 1.0};
  double max_distance = -1.0;    // from the camera; < 0: to the top or the ground
};

// clip_to_atmosphere's two steps for a camera that is not in space (LutSet::SkyPass takes the
// first once per camera): a camera below the ground stands on it (p and r moved there; straight
// up where it is the centre itself), and the whole ray from p (|p| = r in the shell) along the
// unit direction dir, the sun along the unit direction sun.
void stand_on_ground(glm::dvec3& p, double& r, double bottom_radius);
AirSegment whole_ray_from(const glm::dvec3& p, double r, const glm::dvec3& dir, const glm::dvec3& sun,
                          double bottom_radius, double top_radius);

AirSegment clip_to_atmosphere(const ViewRay& ray, const glm::dvec3& planet_center,
                              double bottom_radius, double top_radius);

// The ray of a `query` row: camera at altitude_m above the ground on the +z axis of a planet
// centred at the origin; view and sun zenith angles and the view azimuth relative to the sun.
ViewRay view_ray_from_angles(double bottom_radius, double altitude_m, double view_zenith_rad,
                             double sun_zenith_rad, double azimuth_rad, double max_distance_m);

}  // namespace atmolut
