#pragma once
// `atmolut query`: rays in (CSV on stdin), radiance and transmittance out (CSV on stdout).
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include <atmolut/methods.h>
#include <atmolut/params.h>
#include <atmolut/shader_data.h>

namespace atmolut::cli {

enum class Method { lut, raymarch, seed, reference, glsl };
Method parse_method(const std::string& name);

struct QueryOptions {
  AtmosphereParams params;
  std::optional<std::string> luts_dir;  // baked folder, for lut, glsl and raymarch
  bool params_given = false;            // --preset/--config given: check the folder against them
  Method method = Method::reference;
  bool multiple_scattering = false;
  int in_scatter_samples = 30;          // --samples N_in[,N_od]
  int optical_depth_samples = 20;
  std::uint64_t monte_carlo_paths = 16384;  // --samples N for --method reference --scattering multiple
  std::uint64_t seed = 1;                   // --seed: of those Monte Carlo paths
  int threads = 0;
  ShaderTextureFormat gl_format = ShaderTextureFormat::float32;  // --gl-format, for glsl
};

// The ray of a --method glsl row as atmo_view() takes it: the camera's altitude, and the zenith
// cosines and view . sun there, computed as clip_to_atmosphere() does (a camera below the ground
// stands on it) but not moved to the atmosphere's entry: the shader does that itself.
struct CameraRay {
  double altitude_m = 0.0, mu = 1.0, mu_s = 1.0, nu = 1.0;
  double max_distance_m = -1.0;  // from the camera; < 0: to the top or the ground
  double sin_mu = 0.0;           // |p x dir| / r: the view's sine, kept where mu is near -1
  double sun_across = 0.0;       // (mu_s - mu nu) / sin_mu, from vectors (atmo_segment's input)
};
CameraRay camera_ray(double bottom_radius, double altitude_m, double view_zenith_rad, double sun_zenith_rad,
                     double azimuth_rad, double max_distance_m);

// The whole text as an integer in [lo, hi], written as digits only (no sign, no space, no
// exponent); nullopt otherwise. The options' one integer parser.
std::optional<std::uint64_t> parse_integer(const std::string& text, std::uint64_t lo, std::uint64_t hi);
// The whole text as a finite number; nullopt otherwise.
std::optional<double> parse_finite(const std::string& text);

// Parses "N_in" or "N_in,N_od" (each 1 to 1000000; N_od defaults to 20); throws Error naming --samples.
SeedSamples parse_sample_counts(const std::string& text);
// Parses a Monte Carlo path count, 1 to 1e9; throws Error naming --samples.
std::uint64_t parse_path_count(const std::string& text);

// Reads the whole CSV, evaluates every row, then writes the output. On a malformed row it
// throws Error naming the line (the header is line 1) before anything is written.
void run_query(std::istream& in, std::ostream& out, std::ostream& err, const QueryOptions& options);

}  // namespace atmolut::cli
