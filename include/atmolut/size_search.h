#pragma once
// Bakes sized to an error budget (docs/accuracy.md, "Table sizes from an error budget"): the
// table sizes of fewest bytes whose single-scattering radiance p99 on a fixed probe set meets a
// budget. Part of atmolut::reference: the measure needs the reference integrator.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "atmolut/accuracy.h"
#include "atmolut/bake.h"
#include "atmolut/lut_set.h"
#include "atmolut/params.h"

namespace atmolut {

// `count` probe views that reach the air, inside the declared scene: scattering_test_views' mix
// (random, near the horizon, twilight) with cameras drawn inside params.scene's altitude range
// and suns down to its lowest; every other view cut short at a random fraction of its length
// (those take the direct integration, which reads the optical-depth table). Views whose ray
// misses the air are left out (their error is 0 by construction) and more are drawn (seeds
// seed + 1, ...) in their place.
std::vector<ViewAngles> scene_probe_views(const AtmosphereParams& params, int count, std::uint64_t seed);

// A fixed probe set with its converged single-scattering reference, computed once.
struct RadianceProbes {
  std::vector<AirSegment> segments;
  std::vector<Rgb> reference;  // single-scattering radiance of each segment
  std::vector<bool> cut;       // the view was cut short (distance_m >= 0)
  Rgb p90{0.0};                // radiance_p90 of the reference
};
RadianceProbes make_radiance_probes(const AtmosphereParams& params, const std::vector<ViewAngles>& views,
                                    int threads = 0);
// radiance_error per probe of luts.radiance_along(segment, /*include_multiple=*/false), summarized.
ErrorSummary single_scattering_error(const LutSet& luts, const RadianceProbes& probes, int threads = 0);
// The search's measure: the larger of that p99 over the whole rays and over the cut segments.
// Where both parts have at most 1 % of their errors above a value, so has any mix of them: the
// budget then holds for probe sets that cut more or fewer rays than these.
double search_measure(const LutSet& luts, const RadianceProbes& probes, int threads = 0);

struct SizeSearchOptions {
  double max_error = 0.005;  // the budget on the p99
  int probe_views = 3000;    // that reach the air
  std::uint64_t seed = 19;
  BakeOptions bake;          // threads and progress of every bake
};

// One bake of the search: its sizes, the p99 it measured (search_measure) and its bytes.
struct SizeSearchStep {
  LutSizes sizes;
  double p99 = 0.0;
  std::uint64_t bytes = 0;
  std::string role;  // "defaults", "probe <axis>", "candidate"
};

struct SizeSearchResult {
  std::optional<LutSet> luts;  // the bake at the chosen sizes, in the scene's own mode
  LutSizes sizes;
  double max_error = 0.0;
  double p99 = 0.0;            // search_measure of `luts` on the probes (<= max_error)
  double plain_p99 = 0.0;      // single_scattering_error's p99 of `luts` over all the probes
  int probe_views = 0;
  int bakes = 0;               // every bake of the search, the final one included
  double seconds = 0.0;        // the whole search's wall time
  std::uint64_t bytes = 0, default_bytes = 0;
  std::vector<SizeSearchStep> steps;
};

// Searches the sizes of params.luts' optical-depth (mu, r) and scattering (nu, mu_s, mu, r) axes
// and bakes the set: at most 9 bakes, the probes single scattering only, the candidates in the
// scene's own mode (the one kept is the set returned). Axes the scene collapses (one camera
// altitude: r = 1) stay as they are; the others stay within validate()'s ranges and GL 4.1's
// texture limits (nu x mu_s, mu and r <= 2048; the optical depth's <= 16384). Throws Error with
// the best p99 measured and its
// sizes when the budget cannot be met.
SizeSearchResult bake_to_error_budget(const AtmosphereParams& params, const SizeSearchOptions& options);

}  // namespace atmolut
