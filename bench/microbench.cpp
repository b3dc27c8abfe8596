// Microbenchmarks (Google Benchmark): bake and lookup costs. The user-facing speed-versus-error
// report is `atmolut bench`, which also measures the error of each configuration.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <atmolut/atmolut.h>
#include <atmolut/references.h>

using namespace atmolut;

static void BM_BakeOpticalDepth(benchmark::State& state) {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = static_cast<int>(state.range(0));
  p.luts.transmittance_r = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(bake_optical_depth_lut(p, BakeOptions{static_cast<int>(state.range(2)), {}}));
}
BENCHMARK(BM_BakeOpticalDepth)->Args({256, 64, 1})->Args({256, 64, 2})->Args({384, 256, 1})->Args({384, 256, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_TransmittanceAlong(benchmark::State& state) {
  const AtmosphereParams p = preset("earth");
  const LutSet luts(p, bake_optical_depth_lut(p));
  double mu = -0.05;
  for (auto _ : state) {
    mu = mu > 0.9 ? -0.05 : mu + 1e-4;
    benchmark::DoNotOptimize(luts.transmittance_along(6361e3, mu, 2e4, false));
  }
}
BENCHMARK(BM_TransmittanceAlong);

static void BM_Method(benchmark::State& state) {
  const AtmosphereParams p = preset("earth");
  const LutSet luts = bake(p);
  const AirSegment seg = clip_to_atmosphere(view_ray_from_angles(p.bottom_radius, 100.0, 1.4, 1.2, 0.5, -1.0),
                                            glm::dvec3(0.0), p.bottom_radius, p.top_radius);
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0: benchmark::DoNotOptimize(seed_single_scattering(p, seg)); break;
      case 1: benchmark::DoNotOptimize(raymarch_single_scattering(luts, seg, 30)); break;
      case 2: benchmark::DoNotOptimize(luts.radiance_along(seg)); break;
      default: benchmark::DoNotOptimize(reference_single_scattering(p, seg)); break;
    }
  }
}
BENCHMARK(BM_Method)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

// The 4D table's evaluation along whole view rays in daylight (the table path), one thread:
// 64 views spread over the sky, cycled.
static void BM_LutSky(benchmark::State& state) {
  const AtmosphereParams p = preset("earth");
  const LutSet luts = bake(p);
  std::vector<AirSegment> segs;
  for (int i = 0; i < 64; ++i)
    segs.push_back(clip_to_atmosphere(view_ray_from_angles(p.bottom_radius, 10.0 * i, 0.02 * i + 0.1, 0.7, 0.05 * i, -1.0),
                                      glm::dvec3(0.0), p.bottom_radius, p.top_radius));
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(luts.radiance_along(segs[k++ % segs.size()]));
}
BENCHMARK(BM_LutSky)->Unit(benchmark::kNanosecond);

// A sky pass through LutSet::SkyPass (one camera 1 m up, the sun 45 degrees from the zenith, a
// 64 x 64 grid over the upper hemisphere, cycled): per direction, the pass set up once; and the
// set-up alone (what each pass adds, spread over its pixels).
static std::vector<glm::dvec3> sky_pass_directions() {
  std::vector<glm::dvec3> dirs;
  for (int row = 0; row < 64; ++row)
    for (int col = 0; col < 64; ++col) {
      const double zenith = (row + 0.5) / 64.0 * 0.5 * std::numbers::pi, azimuth = (col + 0.5) / 64.0 * 2.0 * std::numbers::pi;
      dirs.push_back(glm::dvec3(std::sin(zenith) * std::cos(azimuth), std::sin(zenith) * std::sin(azimuth), std::cos(zenith)));
    }
  return dirs;
}
static void BM_SkyPass(benchmark::State& state) {
  const AtmosphereParams p = preset("earth");
  const LutSet luts = bake(p);
  const std::vector<glm::dvec3> dirs = sky_pass_directions();
  const glm::dvec3 camera(0.0, 0.0, p.bottom_radius + 1.0), sun(std::sqrt(0.5), 0.0, std::sqrt(0.5));
  const LutSet::SkyPass pass = luts.sky_pass(camera, sun);
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pass.radiance(dirs[k++ % dirs.size()]));
}
BENCHMARK(BM_SkyPass)->Unit(benchmark::kNanosecond);
static void BM_SkyPassSetUp(benchmark::State& state) {
  const AtmosphereParams p = preset("earth");
  const LutSet luts = bake(p);
  const glm::dvec3 camera(0.0, 0.0, p.bottom_radius + 1.0), sun(std::sqrt(0.5), 0.0, std::sqrt(0.5));
  for (auto _ : state) benchmark::DoNotOptimize(luts.sky_pass(camera, sun));
}
BENCHMARK(BM_SkyPassSetUp)->Unit(benchmark::kMicrosecond);

static void BM_BakeInScatter(benchmark::State& state) {
  AtmosphereParams p = preset("earth");
  p.scene.multiple_scattering = static_cast<MultipleScattering>(state.range(0));
  p.scene.orders = 4;
  for (auto _ : state) benchmark::DoNotOptimize(bake(p, BakeOptions{2, {}}));
}
BENCHMARK(BM_BakeInScatter)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

BENCHMARK_MAIN();
