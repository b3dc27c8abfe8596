#include "atmolut/size_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "atmolut/error.h"
#include "atmolut/reference.h"
#include "parallel.h"

namespace atmolut {

namespace {

// The highest camera scattering_test_views draws: 10^3.22 shell thicknesses (earth 1e8 m).
constexpr double kHighestProbeThicknesses = 1659.6;
// The reference's tolerance, the tests' (tests/test_scattering.cpp).
constexpr ReferenceOptions kProbeReference{1e-7, 1};
// GL 4.1's guaranteed texture sizes (lib/shader_data.cpp): the 4D table is a 3D texture of
// width nu x mu_s, height mu, depth r; the optical depth a 2D array of mu x r.
constexpr int kMax3dTexels = 2048, kMax2dTexels = 16384;
constexpr std::uint64_t kMaxSetBytes = std::uint64_t(1) << 30;  // validate()'s cap
constexpr int kMaxBakes = 9;
// A probe bake moves one axis by this factor (coarser; finer where the axis cannot coarsen).
constexpr double kProbeFactor = 1.6;
// Candidates aim below the budget, so that the p99's scatter about the model does not miss it.
constexpr double kFirstAim = 0.95, kRetryAim = 0.92;

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g %%", 100.0 * fraction);
  return text;
}

}  // namespace

std::vector<ViewAngles> scene_probe_views(const AtmosphereParams& params, int count, std::uint64_t seed) {
  const SceneNeeds& scene = params.scene;
  const double R_g = params.bottom_radius, R_t = params.top_radius;
  const double highest = kHighestProbeThicknesses * params.thickness();
  const double lo = std::clamp(scene.camera_altitude_min_m, 0.0, highest);
  const double hi = std::clamp(scene.camera_altitude_max_m, lo, highest);
  std::mt19937_64 rng(seed ^ 0x5ca1ab1eull);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double half_degree = 0.5 * std::numbers::pi / 180.0;
  std::vector<ViewAngles> kept;
  kept.reserve(count);
  // Batches of scattering_test_views (seed, seed + 1, ...) until `count` views reach the air.
  for (std::uint64_t batch = 0; int(kept.size()) < count && batch < 64; ++batch) {
    const std::vector<ViewAngles> views = scattering_test_views(params, count, seed + batch, scene.max_sun_zenith_deg);
    for (size_t i = 0; i < views.size() && int(kept.size()) < count; ++i) {
      ViewAngles v = views[i];
      if (v.altitude_m < lo || v.altitude_m > hi) {
        // A camera outside the declared range would read the table at its edge: redraw it inside
        // (a quarter at the lowest camera, the rest biased low over 4 decades of the range), and
        // keep a view near the horizon as near the new horizon.
        const double old_horizon = std::acos(horizon_mu(R_g + v.altitude_m, R_g));
        const double offset = v.view_zenith - old_horizon;
        const double u = uniform(rng);
        v.altitude_m = u < 0.25 ? lo : lo + (hi - lo) * std::pow(10.0, -4.0 * uniform(rng));
        if (std::abs(offset) <= half_degree * (1.0 + 1e-9))
          v.view_zenith = std::clamp(std::acos(horizon_mu(R_g + v.altitude_m, R_g)) + offset, 0.0, std::numbers::pi);
      }
      const AirSegment whole = clip_to_atmosphere(v.ray(params), glm::dvec3(0.0), R_g, R_t);
      if (!whole.in_air) continue;
      if (kept.size() % 2 == 1) v.distance_m = whole.start_distance + (0.02 + 0.96 * uniform(rng)) * whole.length;
      kept.push_back(v);
    }
  }
  return kept;
}

RadianceProbes make_radiance_probes(const AtmosphereParams& params, const std::vector<ViewAngles>& views, int threads) {
  RadianceProbes probes;
  for (const ViewAngles& v : views) {
    const AirSegment s = clip_to_atmosphere(v.ray(params), glm::dvec3(0.0), params.bottom_radius, params.top_radius);
    if (!s.in_air) continue;
    probes.segments.push_back(s);
    probes.cut.push_back(v.distance_m >= 0.0);
  }
  probes.reference.resize(probes.segments.size());
  detail::parallel_for(int(probes.segments.size()), BakeOptions{threads, {}}, "reference", [&](int i) {
    probes.reference[i] = reference_single_scattering(params, probes.segments[i], kProbeReference).radiance;
  });
  probes.p90 = radiance_p90(probes.reference);
  return probes;
}

ErrorSummary single_scattering_error(const LutSet& luts, const RadianceProbes& probes, int threads) {
  std::vector<double> errors(probes.segments.size());
  detail::parallel_for(int(errors.size()), BakeOptions{threads, {}}, "probes", [&](int i) {
    const Rgb value = luts.radiance_along(probes.segments[i], /*include_multiple=*/false).radiance;
    errors[i] = radiance_error(value, probes.reference[i], probes.p90);
  });
  return summarize_errors(std::move(errors));
}

double search_measure(const LutSet& luts, const RadianceProbes& probes, int threads) {
  std::vector<double> errors(probes.segments.size());
  detail::parallel_for(int(errors.size()), BakeOptions{threads, {}}, "probes", [&](int i) {
    const Rgb value = luts.radiance_along(probes.segments[i], /*include_multiple=*/false).radiance;
    errors[i] = radiance_error(value, probes.reference[i], probes.p90);
  });
  double worst = 0.0;
  for (int part = 0; part < 2; ++part) {
    std::vector<double> mine;
    for (size_t i = 0; i < errors.size(); ++i)
      if (int(probes.cut[i]) == part) mine.push_back(errors[i]);
    if (mine.empty()) continue;
    const ErrorSummary e = summarize_errors(std::move(mine));
    worst = std::max(worst, e.non_finite > 0 ? std::numeric_limits<double>::infinity() : e.p99);
  }
  return worst;
}

// ------------------------------------------------------------------------------ the search

namespace {

// One searched axis: its field in LutSizes, its table and its limits.
struct Axis {
  const char* name;     // as in the configuration: "scattering.mu"
  int LutSizes::*field;
  bool optical_depth;   // which table's bytes it multiplies
  int lo, hi;
  int step = 1;         // sizes are multiples of it (the scattering table's mu: an even count)
  double c = 0.0;       // the error model's coefficient: this axis adds c / n^2 to the p99
  int floor_texels = 2; // the model is not extrapolated below this
};

// The model: p99 ~ floor + sum_i c_i / n_i^2, linear interpolation's h^2 per axis.
struct ErrorModel {
  std::vector<Axis> axes;
  double floor = 0.0;
  double predict(const LutSizes& s) const {
    double e = floor;
    for (const Axis& a : axes) e += a.c / (double(s.*a.field) * double(s.*a.field));
    return e;
  }
};

// The bytes the set takes with these sizes, as baked (a collapsed r axis holds 1 texel).
std::uint64_t set_bytes(const AtmosphereParams& params, const LutSizes& sizes) {
  LutSizes s = sizes;
  if (params.scene.camera_altitude_min_m == params.scene.camera_altitude_max_m) s.scattering_r = 1;
  if (!params.rayleigh && !params.mie) s.scattering_nu = s.scattering_mu_s = s.scattering_mu = s.scattering_r = 0;
  return lut_set_bytes(s, int(params.modelled_components().size()));
}

std::string sizes_text(const LutSizes& s, bool with_scattering) {
  char text[160];
  if (with_scattering)
    std::snprintf(text, sizeof text, "optical depth %d x %d (mu, r), scattering %dx%dx%dx%d (nu, mu_s, mu, r)",
                  s.transmittance_mu, s.transmittance_r, s.scattering_nu, s.scattering_mu_s, s.scattering_mu,
                  s.scattering_r);
  else
    std::snprintf(text, sizeof text, "optical depth %d x %d (mu, r)", s.transmittance_mu, s.transmittance_r);
  return text;
}

// The axes the search sizes: the optical depth's two, and the scattering table's four where the
// atmosphere scatters (r only where the scene has more than one camera altitude).
std::vector<Axis> searched_axes(const AtmosphereParams& params) {
  std::vector<Axis> axes = {{"transmittance.mu", &LutSizes::transmittance_mu, true, 2, kMax2dTexels},
                            {"transmittance.r", &LutSizes::transmittance_r, true, 2, kMax2dTexels}};
  if (!params.rayleigh && !params.mie) return axes;
  axes.push_back({"scattering.nu", &LutSizes::scattering_nu, false, 2, kMax3dTexels / 2});
  axes.push_back({"scattering.mu_s", &LutSizes::scattering_mu_s, false, 2, kMax3dTexels / 2});
  // mu: an even count >= 4, half for rays to the ground, half for rays to the sky.
  axes.push_back({"scattering.mu", &LutSizes::scattering_mu, false, 4, kMax3dTexels, 2});
  if (params.scene.camera_altitude_min_m != params.scene.camera_altitude_max_m)
    axes.push_back({"scattering.r", &LutSizes::scattering_r, false, 2, kMax3dTexels});
  return axes;
}

int lowest_size(const Axis& a) { return std::max(a.lo, a.floor_texels); }

// nu x mu_s, one texture's width, held to 2048 (the larger of the two gives way).
void hold_texture_width(LutSizes& s) {
  while (s.scattering_nu * s.scattering_mu_s > kMax3dTexels)
    (s.scattering_nu > s.scattering_mu_s ? s.scattering_nu : s.scattering_mu_s) -= 1;
}

// The sizes for one split of the error `room`: od_part to the optical depth's axes, the rest to
// the scattering table's, an equal share c_i / n_i^2 to each axis of a table. An axis its limits
// hold (at its lowest size, or its largest) adds what it adds there and the other axes of its
// table share the rest; a table with no free axis leaves its part to the other.
std::optional<LutSizes> sizes_for_split(const ErrorModel& m, const LutSizes& base, double room, double od_part) {
  const size_t k = m.axes.size();
  std::vector<int> held(k, 0);  // 0: free
  for (size_t i = 0; i < k; ++i)
    if (m.axes[i].c <= 0.0) held[i] = lowest_size(m.axes[i]);
  std::vector<double> share(k, 0.0);
  for (size_t pass = 0; pass <= k; ++pass) {
    double part[2] = {od_part * room, (1.0 - od_part) * room};  // optical depth, scattering
    int free_axes[2] = {0, 0};
    for (size_t i = 0; i < k; ++i) {
      const int t = m.axes[i].optical_depth ? 0 : 1;
      if (held[i]) part[t] -= m.axes[i].c / (double(held[i]) * held[i]);
      else ++free_axes[t];
    }
    for (int t = 0; t < 2; ++t)
      if (free_axes[t] == 0) part[1 - t] += part[t], part[t] = 0.0;
    bool changed = false;
    for (size_t i = 0; i < k; ++i) {
      if (held[i]) continue;
      const Axis& a = m.axes[i];
      const int t = a.optical_depth ? 0 : 1;
      share[i] = part[t] / free_axes[t];
      if (!(share[i] > 0.0)) return std::nullopt;
      const double n = std::sqrt(a.c / share[i]);
      if (n < lowest_size(a)) held[i] = lowest_size(a), changed = true;
      else if (n > a.hi) held[i] = a.hi, changed = true;
    }
    if (!changed) break;
  }
  LutSizes s = base;
  for (size_t i = 0; i < k; ++i) {
    const Axis& a = m.axes[i];
    const int n = held[i] ? held[i] : int(std::ceil(std::sqrt(a.c / share[i]) / a.step)) * a.step;
    s.*a.field = std::clamp(n, lowest_size(a), a.hi);
  }
  hold_texture_width(s);
  return s;
}

// The byte-minimal sizes whose modelled p99 is <= target. With the bytes a product of texels per
// table, the optimum gives every axis of a table an equal share of the error (Lagrange: each
// term c_i / n_i^2 is proportional to its table's bytes); the split between the two tables is
// scanned. Where rounding or the texture width leaves a split above the target, its room shrinks.
std::optional<LutSizes> solve_sizes(const ErrorModel& m, const AtmosphereParams& params, double target) {
  const double room = target - m.floor;
  if (!(room > 0.0)) return std::nullopt;
  std::optional<LutSizes> best;
  std::uint64_t best_bytes = 0;
  for (int step = 1; step < 100; ++step) {
    std::optional<LutSizes> feasible;
    for (double scale = 1.0; scale > 0.5; scale *= 0.98) {
      const std::optional<LutSizes> s = sizes_for_split(m, params.luts, scale * room, step / 100.0);
      if (s && m.predict(*s) <= target) {
        feasible = s;
        break;
      }
    }
    if (!feasible) continue;
    const std::uint64_t bytes = set_bytes(params, *feasible);
    if (bytes > kMaxSetBytes) continue;
    if (!best || bytes < best_bytes) best = feasible, best_bytes = bytes;
  }
  return best;
}

// The lowest p99 the model reaches within the limits (and 1 GiB): the lowest target that
// solve_sizes meets, by bisection in log between the floor and `reachable` (a p99 it meets).
double best_predicted(const ErrorModel& m, const AtmosphereParams& params, double reachable) {
  double lo = std::max(m.floor, 1e-12), hi = reachable;
  if (!solve_sizes(m, params, hi)) return hi;
  for (int i = 0; i < 30 && hi / lo > 1.001; ++i) {
    const double mid = std::sqrt(lo * hi);
    (solve_sizes(m, params, mid) ? hi : lo) = mid;
  }
  return hi;
}

class Search {
 public:
  Search(const AtmosphereParams& params, const SizeSearchOptions& options)
      : params_(params), options_(options) {}

  SizeSearchResult run();

 private:
  // Bakes at `sizes` (single scattering only unless `scene_mode`) and measures the p99.
  double measure(const LutSizes& sizes, bool scene_mode, const std::string& role, std::optional<LutSet>* keep = nullptr);
  [[noreturn]] void fail_unreachable(const std::string& why) const;

  const AtmosphereParams& params_;
  const SizeSearchOptions& options_;
  RadianceProbes probes_;
  SizeSearchResult result_;
};

double Search::measure(const LutSizes& sizes, bool scene_mode, const std::string& role, std::optional<LutSet>* keep) {
  AtmosphereParams p = params_;
  p.luts = sizes;
  if (!scene_mode) p.scene.multiple_scattering = MultipleScattering::none;
  LutSet luts = bake(p, options_.bake);
  ++result_.bakes;
  const double p99 = search_measure(luts, probes_, options_.bake.threads);
  result_.steps.push_back({sizes, p99, set_bytes(params_, sizes), role});
  if (keep) keep->emplace(std::move(luts));
  return p99;
}

void Search::fail_unreachable(const std::string& why) const {
  const SizeSearchStep* best = nullptr;
  for (const SizeSearchStep& s : result_.steps)
    if (!best || s.p99 < best->p99) best = &s;
  const bool scatters = params_.rayleigh || params_.mie;
  std::string message = "max_error " + percent(options_.max_error) + " cannot be met: " + why;
  if (best)
    message += "; the best single-scattering radiance p99 measured was " + percent(best->p99) + " at " +
               sizes_text(best->sizes, scatters) + " (" + std::to_string(result_.bakes) + " bakes)";
  throw Error(message);
}

SizeSearchResult Search::run() {
  const auto t0 = std::chrono::steady_clock::now();
  validate(params_);
  result_.max_error = options_.max_error;
  probes_ = make_radiance_probes(params_, scene_probe_views(params_, options_.probe_views, options_.seed),
                                 options_.bake.threads);
  result_.probe_views = int(probes_.segments.size());
  const LutSizes base = params_.luts;
  result_.default_bytes = set_bytes(params_, base);

  // The defaults, then one bake per probe group with its axes alone moved by kProbeFactor: the
  // change in the p99 gives the axes' c (e_g - e_0 = sum_i c_i (1/m_i^2 - 1/n_i^2)). The optical
  // depth's two axes share one bake (a few percent of the bytes, and little of the error), each
  // then given an equal part of the change at the given sizes (c_i = q n_i^2); that leaves three
  // candidates within the 9 bakes.
  ErrorModel model;
  model.axes = searched_axes(params_);
  const double e0 = measure(base, false, "defaults");
  double explained = 0.0;
  for (size_t first = 0; first < model.axes.size();) {
    const size_t end = model.axes[first].optical_depth ? 2 : first + 1;
    LutSizes probe = base;
    std::string role = "probe";
    std::vector<int> moved;
    for (size_t i = first; i < end; ++i) {
      Axis& a = model.axes[i];
      const int n = base.*a.field;
      int m = int(std::lround(n / kProbeFactor / a.step)) * a.step;
      if (m < a.lo || m == n) m = std::min(a.hi, int(std::ceil(n * kProbeFactor / a.step)) * a.step);
      probe.*a.field = m;
      moved.push_back(m);
      role += std::string(" ") + a.name;
      // The h^2 model is trusted between the sizes measured and above them, never below the
      // coarsest: an axis of few texels (nu 4 -> 2) leaves the asymptotic range, where the
      // error grows faster than it predicts.
      a.floor_texels = std::min(m, n);
    }
    const double e = measure(probe, false, role);
    double weight = 0.0;
    for (size_t i = first; i < end; ++i) {
      const double n = base.*model.axes[i].field, m = moved[i - first];
      weight += n * n / (m * m) - 1.0;
    }
    const double q = std::max(0.0, (e - e0) / weight);
    for (size_t i = first; i < end; ++i) {
      const double n = base.*model.axes[i].field;
      model.axes[i].c = q * n * n;
      explained += q;
    }
    first = end;
  }
  // What the axes do not explain at the defaults (the direct integration's own error, the
  // p99 not being a sum) is a floor no size removes.
  model.floor = std::max(0.0, e0 - explained);

  // Candidates, in the scene's own mode. The model's prediction P and the p99 measured e of the
  // candidates so far map an aim onto the model's target: one candidate scales it (e / P), two
  // or more fit log e = a + b log P through the last two (the model is off by more at large
  // sizes than at small: the p99 is not a sum).
  const double budget = options_.max_error;
  std::vector<std::pair<double, double>> tried;  // (P, e)
  auto model_target = [&](double aim) {
    if (tried.empty()) return aim;
    const auto [p1, e1] = tried.back();
    double target = aim * p1 / e1;
    if (tried.size() >= 2) {
      const auto [p0, e0_] = tried[tried.size() - 2];
      const double slope = std::log(e1 / e0_) / std::log(p1 / p0);
      if (std::isfinite(slope) && slope > 0.2 && slope < 5.0) target = p1 * std::pow(aim / e1, 1.0 / slope);
    }
    return target;
  };
  std::optional<LutSet> kept;
  double kept_p99 = 0.0;
  LutSizes kept_sizes;
  while (result_.bakes < kMaxBakes) {
    const double aim = (tried.empty() || kept ? kFirstAim : kRetryAim) * budget;
    std::optional<LutSizes> sizes = solve_sizes(model, params_, model_target(aim));
    if (!sizes && tried.empty() && model.floor > 0.0) {
      // The floor is an estimate (the p99 of a sum is less than the sum of the p99s, so part of
      // it may be the model's): below it, one candidate without it tells.
      model.floor = 0.0;
      sizes = solve_sizes(model, params_, model_target(aim));
    }
    if (!sizes) {
      if (kept) break;
      const double ratio = tried.empty() ? 1.0 : tried.back().second / tried.back().first;
      char why[200];
      std::snprintf(why, sizeof why, "the error model (x %.2f from the candidates measured) predicts at best %s within "
                                     "the texture limits and 1 GiB",
                    ratio, percent(ratio * best_predicted(model, params_, e0)).c_str());
      fail_unreachable(why);
    }
    const std::uint64_t bytes = set_bytes(params_, *sizes);
    if (kept && bytes >= set_bytes(params_, kept_sizes)) break;
    bool seen = false;
    for (const SizeSearchStep& s : result_.steps) seen = seen || (s.role == "candidate" && set_bytes(params_, s.sizes) == bytes);
    if (seen) break;
    std::optional<LutSet> luts;
    const double p99 = measure(*sizes, true, "candidate", &luts);
    tried.emplace_back(model.predict(*sizes), std::max(p99, 1e-300));
    if (p99 <= budget) {
      kept = std::move(luts), kept_p99 = p99, kept_sizes = *sizes;
      if (p99 > 0.8 * budget) break;  // close enough: a smaller one would likely miss
    }
  }
  if (!kept) fail_unreachable("no candidate met it within " + std::to_string(kMaxBakes) + " bakes");
  result_.luts = std::move(kept);
  result_.sizes = kept_sizes;
  result_.p99 = kept_p99;
  result_.plain_p99 = single_scattering_error(*result_.luts, probes_, options_.bake.threads).p99;
  result_.bytes = set_bytes(params_, kept_sizes);
  result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::move(result_);
}

}  // namespace

SizeSearchResult bake_to_error_budget(const AtmosphereParams& params, const SizeSearchOptions& options) {
  if (!(options.max_error > 0.0 && options.max_error < 1.0))
    throw Error("max_error: must be in (0, 1), got " + std::to_string(options.max_error));
  if (options.probe_views < 100) throw Error("size search: at least 100 probe views");
  return Search(params, options).run();
}

}  // namespace atmolut
