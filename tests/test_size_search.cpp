// Bakes sized to an error budget (size_search.h): the budget is met on a second probe set the
// search never saw, in fewer than 10 bakes; an unreachable budget is an Error with the best p99.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "atmolut/error.h"
#include "atmolut/size_search.h"

using namespace atmolut;

namespace {

// Earth, single scattering, with every searched axis a quarter to a half of the defaults' (the
// search then bakes in about a second a set and the test stays short).
AtmosphereParams small_earth() {
  AtmosphereParams p = preset("earth");
  p.scene.multiple_scattering = MultipleScattering::none;
  p.luts.transmittance_mu = 128;
  p.luts.transmittance_r = 64;
  p.luts.scattering_nu = 4;
  p.luts.scattering_mu_s = 8;
  p.luts.scattering_mu = 96;
  p.luts.scattering_r = 24;
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A probe set the search does not use: scattering_test_views with another seed, and every
// third view cut at a random fraction of its air (the search cuts every other one, from another
// stream), cameras clamped into the declared range (the search redraws them inside it); `count`
// views that reach the air.
RadianceProbes second_probe_set(const AtmosphereParams& p, int count) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<ViewAngles> views;
  for (std::uint64_t seed = 8128; int(views.size()) < count; ++seed)
    for (ViewAngles v : scattering_test_views(p, count, seed, p.scene.max_sun_zenith_deg)) {
      v.altitude_m = std::clamp(v.altitude_m, p.scene.camera_altitude_min_m, p.scene.camera_altitude_max_m);
      const AirSegment s = clip_to_atmosphere(v.ray(p), glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      if (!s.in_air || int(views.size()) >= count) continue;
      if (views.size() % 3 == 0) v.distance_m = s.start_distance + uniform(rng) * s.length;
      views.push_back(v);
    }
  return make_radiance_probes(p, views);
}

void expect_within_limits(const LutSizes& s) {
  EXPECT_GE(s.transmittance_mu, 2);
  EXPECT_GE(s.transmittance_r, 2);
  EXPECT_LE(s.transmittance_mu, 16384);
  EXPECT_LE(s.transmittance_r, 16384);
  EXPECT_GE(s.scattering_nu, 2);
  EXPECT_GE(s.scattering_mu_s, 2);
  EXPECT_GE(s.scattering_mu, 4);
  EXPECT_EQ(s.scattering_mu % 2, 0);
  EXPECT_LE(s.scattering_nu * s.scattering_mu_s, 2048);
  EXPECT_LE(s.scattering_mu, 2048);
  EXPECT_LE(s.scattering_r, 2048);
}

// The search's result: its set bakes at its sizes in the scene's mode, its record adds up, and
// its p99 holds on the second probe set.
void check_search(const AtmosphereParams& p, const SizeSearchResult& r, const RadianceProbes& second,
                  double budget) {
  ASSERT_TRUE(r.luts.has_value());
  EXPECT_LE(r.p99, budget);
  EXPECT_LT(r.bakes, 10);
  EXPECT_EQ(size_t(r.bakes), r.steps.size());
  expect_within_limits(r.sizes);
  const LutSizes& baked = r.luts->params().luts;
  EXPECT_EQ(baked.transmittance_mu, r.sizes.transmittance_mu);
  EXPECT_EQ(baked.scattering_mu, r.sizes.scattering_mu);
  EXPECT_EQ(baked.scattering_mu_s, r.sizes.scattering_mu_s);
  EXPECT_EQ(r.luts->record().multiple_scattering, p.scene.multiple_scattering);
  // The kept set is a candidate's (the last, or the one before a smaller one that missed).
  bool found = false;
  for (const SizeSearchStep& s : r.steps)
    found = found || (s.role == "candidate" && s.p99 == r.p99 && s.sizes.scattering_mu == r.sizes.scattering_mu &&
                      s.sizes.transmittance_r == r.sizes.transmittance_r && s.p99 <= budget);
  EXPECT_TRUE(found);
  // The searched p99 is the one the kept set measures on the search's own probes.
  const RadianceProbes own = make_radiance_probes(p, scene_probe_views(p, 3000, 19));
  EXPECT_DOUBLE_EQ(search_measure(*r.luts, own), r.p99);
  EXPECT_DOUBLE_EQ(single_scattering_error(*r.luts, own).p99, r.plain_p99);
  EXPECT_LE(r.plain_p99, r.p99);
  const ErrorSummary e = single_scattering_error(*r.luts, second);
  for (const SizeSearchStep& s : r.steps)
    std::printf("  %s: %d x %d, %dx%dx%dx%d, %llu bytes: p99 %.4g\n", s.role.c_str(), s.sizes.transmittance_mu,
                s.sizes.transmittance_r, s.sizes.scattering_nu, s.sizes.scattering_mu_s, s.sizes.scattering_mu,
                s.sizes.scattering_r, (unsigned long long)s.bytes, s.p99);
  std::printf("budget %.3g: sizes %d x %d, %dx%dx%dx%d, %llu bytes (given %llu); p99 %.4g (worst part %.4g) on the search's %d probes, "
              "%.4g on %zu others; %d bakes, %.1f s\n",
              budget, r.sizes.transmittance_mu, r.sizes.transmittance_r, r.sizes.scattering_nu, r.sizes.scattering_mu_s,
              r.sizes.scattering_mu, r.sizes.scattering_r, (unsigned long long)r.bytes,
              (unsigned long long)r.default_bytes, r.plain_p99, r.p99, r.probe_views, e.p99, e.count, r.bakes, r.seconds);
  EXPECT_EQ(e.non_finite, 0u);
  EXPECT_LE(e.p99, budget);
}

}  // namespace

TEST(SizeSearch, MeetsTheBudgetOnAnotherProbeSet) {
  const AtmosphereParams p = small_earth();
  SizeSearchOptions options;
  options.max_error = 0.02;  // the given sizes measure about 3 %
  const SizeSearchResult r = bake_to_error_budget(p, options);
  check_search(p, r, second_probe_set(p, 3000), options.max_error);
  // The given sizes do not meet it: the search had to change them.
  EXPECT_GT(r.steps.front().p99, options.max_error);
}

// One camera altitude: the scattering table's r axis collapses to 1 texel and stays so; the
// probes stay on the ground (cameras above would read the table at its edge).
TEST(SizeSearch, KeepsAnAxisTheSceneCollapses) {
  AtmosphereParams p = small_earth();
  p.scene.camera_altitude_min_m = p.scene.camera_altitude_max_m = 0.0;
  for (const ViewAngles& v : scene_probe_views(p, 500, 3)) ASSERT_EQ(v.altitude_m, 0.0);
  SizeSearchOptions options;
  options.max_error = 0.02;
  const SizeSearchResult r = bake_to_error_budget(p, options);
  EXPECT_EQ(r.sizes.scattering_r, p.luts.scattering_r);
  EXPECT_EQ(r.luts->scattering()->sizes().r, 1);
  for (const SizeSearchStep& s : r.steps) EXPECT_EQ(s.sizes.scattering_r, p.luts.scattering_r);
  check_search(p, r, second_probe_set(p, 3000), options.max_error);
}

TEST(SizeSearch, AnUnreachableBudgetIsAnErrorWithTheBestP99) {
  const AtmosphereParams p = small_earth();
  SizeSearchOptions options;
  options.max_error = 1e-7;
  options.probe_views = 1000;
  try {
    bake_to_error_budget(p, options);
    FAIL() << "a budget of 1e-7 was met";
  } catch (const Error& e) {
    const std::string m = e.what();
    const std::string key = "the best single-scattering radiance p99 measured was ";
    const size_t at = m.find(key);
    ASSERT_NE(at, std::string::npos) << m;
    const double best_percent = std::atof(m.c_str() + at + key.size());
    EXPECT_GT(best_percent, 1e-5) << m;  // 1e-7 is 1e-5 %
    EXPECT_NE(m.find("optical depth "), std::string::npos) << m;
    EXPECT_NE(m.find("scattering "), std::string::npos) << m;
    EXPECT_NE(m.find(" bakes)"), std::string::npos) << m;
  }
}

TEST(SizeSearch, RejectsABudgetOutsideZeroToOne) {
  const AtmosphereParams p = small_earth();
  for (double bad : {0.0, -0.01, 1.0, 2.0, std::nan(""), HUGE_VAL}) {
    SizeSearchOptions options;
    options.max_error = bad;
    EXPECT_THROW(bake_to_error_budget(p, options), Error) << bad;
  }
}

// The figures of docs/accuracy.md: ATMOLUT_SIZE_SEARCH="earth:0.01,earth:0.005" runs the search
// on those presets at their given sizes (minutes on two cores), with the second probe set.
TEST(SizeSearch, DISABLED_PresetFigures) {
  const char* list = std::getenv("ATMOLUT_SIZE_SEARCH");
  std::string items = list ? list : "earth:0.01,earth:0.005,earth:0.002";
  size_t start = 0;
  while (start < items.size()) {
    const size_t end = std::min(items.find(',', start), items.size());
    const std::string item = items.substr(start, end - start);
    start = end + 1;
    const size_t colon = item.find(':');
    const AtmosphereParams p = preset(item.substr(0, colon));
    SizeSearchOptions options;
    options.max_error = std::atof(item.c_str() + colon + 1);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      const SizeSearchResult r = bake_to_error_budget(p, options);
      std::printf("%s (search %.1f s)\n", item.c_str(), seconds_since(t0));
      check_search(p, r, second_probe_set(p, 3000), options.max_error);
    } catch (const Error& e) {
      std::printf("%s: %s\n", item.c_str(), e.what());
    }
  }
}
