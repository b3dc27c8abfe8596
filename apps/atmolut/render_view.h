#pragma once
// What `atmolut render` shows in each pixel, by any method, GL-free: the light of the air along
// the pixel's ray, the ground seen through it, the sun's disk.
#include <cstdint>
#include <string>

#include <atmolut/lut_set.h>
#include <atmolut/methods.h>
#include <atmolut/views.h>

namespace atmolut::cli {

enum class RenderMethod { lut, raymarch, seed, reference };
RenderMethod render_method(const std::string& name);  // Error naming --method otherwise
const char* name_of(RenderMethod method);

struct RenderSettings {
  RenderMethod method = RenderMethod::lut;
  bool all_orders = false;                 // --scattering multiple: lut (every baked order) or the Monte Carlo
  SeedSamples samples{30, 20};             // seed: both counts; raymarch: in_scatter
  std::uint64_t monte_carlo_paths = 4096;  // per pixel, reference with all orders (air and ground's sky light each)
  std::uint64_t seed = 1;                  // of those paths; pixel k uses seed + k
};

struct PixelLight {
  Rgb radiance{0.0};        // in the set's units (solar irradiance applied)
  Rgb standard_error{0.0};  // of the Monte Carlo's part (reference, all orders); 0 otherwise
  bool clamped = false;     // lut: the ray starts outside the tables' baked domain (read at its edge)
};

// A pixel's light along a view ray (planet at the origin), by the method:
// - the air's in-scattered light to the top or the ground, and its transmittance T;
// - where the ray ends on the ground: T times the Lambertian ground (ground_albedo / pi) lit by
//   the sun (solar irradiance x the disk-averaged transmittance to the sun x the disk-averaged
//   cosine) and, with all orders only, by the sky (single scattering has no sky light on the
//   ground: that light has scattered twice);
// - on the sky: T times the sun's limb-darkened disk (sun_disk_radiance).
// The transmittances to the sun are the tables' for lut and raymarch, the reference's for seed
// and reference; the sky's light on the ground is the irradiance table's (lut) or the Monte
// Carlo's (reference). `luts` is needed by lut and raymarch only.
class PixelShader {
 public:
  PixelShader(const AtmosphereParams& params, const LutSet* luts, const RenderSettings& settings);
  PixelLight shade(const ViewRay& ray, std::uint64_t pixel_index) const;

 private:
  const AtmosphereParams& params_;
  const LutSet* luts_;
  RenderSettings settings_;
};

// The equidistant fisheye looking up from altitude_m above (0, 0, R_g): the zenith at the image's
// centre, the horizon on the inscribed circle, +x (the sun's side at azimuth 0) to the right.
// False outside the circle (the pixel stays black).
bool sky_fisheye_ray(const AtmosphereParams& params, double altitude_m, const glm::dvec3& sun, int width, int height,
                     int px, int py, ViewRay& ray);

}  // namespace atmolut::cli
