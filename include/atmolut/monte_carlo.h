#pragma once
// Monte Carlo reference for multiple scattering: path tracing through the spherical shell of air
// (docs/physics.md) in double precision, with no LUT and no approximation of the model:
// a point sun (a point is lit or in the planet's shadow), every modelled component with its own
// phase function, a Lambertian ground of albedo `ground_albedo`, all orders of scattering.
//
// Each path starts with an air scattering event on the view segment (so light reflected by the
// surface the view ray ends on is excluded, as is the sun disk), sampled from a per-segment
// table with the exact transmittance to the camera; it then walks through the whole atmosphere:
// free flights by spectral delta tracking under a radially piecewise-constant majorant (a thin
// flight that would escape to space is forced to collide, with the matching weight), phase
// sampling (Rayleigh exactly, Cornette-Shanks through Henyey-Greenstein and a weight),
// cosine-weighted ground bounces, next-event estimation towards the sun at every air scattering
// event and every ground bounce (transmittance to the sun from converged quadrature), Russian
// roulette on low throughput. Unbiased up to the quadrature tolerance of the transmittances
// (1e-9 in optical depth) and the sun transmittance being taken as 0 where its optical depth
// exceeds 100 (exp(-100) ~ 4e-44).
#include <cstdint>

#include "atmolut/geometry.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"  // Rgb, RadianceTransmittance

namespace atmolut {

struct MonteCarloOptions {
  std::uint64_t paths = 4096;     // paths per view ray (>= 1)
  std::uint64_t seed = 1;         // fixed seed: results are reproducible and independent of the thread count
  int max_scattering_events = 0;  // 0: unlimited (Russian roulette ends paths without bias); 1: single scattering
                                  // only; n: orders 1..n. A ground reflection counts as an event (Bruneton's orders).
  int threads = 1;                // 0 = all cores
  // > 0: stop early, once the standard error of every channel is at most this fraction of its
  // mean (checked after min_paths, then after rounds sized from the errors so far, each adding a
  // quarter to all of the paths done; `paths` is the most traced).
  // (A channel that got no light at all meets it.) 0: trace exactly `paths`.
  double target_relative_error = 0.0;
  // > 0 per channel: a channel also meets the target once its standard error is at most this
  // (units of the radiance), e.g. 1e-3 of a typical radiance, so that a nearly dark channel
  // (deep twilight) does not run to `paths`. Alone (relative target 0) it is the only criterion.
  Rgb target_absolute_error{0.0};
  // The targets are first checked after this many paths (at most `paths`): where rare paths
  // carry the light (deep twilight: few reach the sunlit air), the standard error of a few
  // thousand paths is itself too small, and stopping on it biases the mean low (docs/accuracy.md
  // section 2).
  std::uint64_t min_paths = 16384;
};

struct MonteCarloEstimate {
  Rgb radiance{0.0};        // mean in-scattered radiance (units of solar_irradiance per sr), all orders 1..max
  Rgb standard_error{0.0};  // standard error of that mean, per channel (infinite for a single path)
  Rgb transmittance{1.0};   // of the segment (converged deterministic reference)
  std::uint64_t paths = 0;  // paths traced (0 where nothing can scatter light into the segment)
};

// In-scattered radiance along the air segment of a view ray, all orders of scattering.
// Throws Error for paths == 0, max_scattering_events < 0, threads < 0 or a negative target.
MonteCarloEstimate monte_carlo_radiance(const AtmosphereParams& params, const AirSegment& segment,
                                        const MonteCarloOptions& options = {});
// The same for a world-space view ray; the planet is centred at the origin.
MonteCarloEstimate monte_carlo_radiance(const AtmosphereParams& params, const ViewRay& ray,
                                        const MonteCarloOptions& options = {});
// Irradiance of the sky (no direct sun) on a horizontal surface at radius r with the sun at mu_s:
// the integral of L cos over the upper hemisphere, in units of solar_irradiance. Returned in
// `radiance` (and its standard error); `transmittance` is 1. r is clamped up to bottom_radius;
// above top_radius the upper hemisphere sees no air and the irradiance is 0.
MonteCarloEstimate monte_carlo_sky_irradiance(const AtmosphereParams& params, double r, double mu_s,
                                              const MonteCarloOptions& options = {});

}  // namespace atmolut
