// Microbenchmarks (Google Benchmark): bake and lookup costs. The user-facing speed-versus-error
// report is `atmolut bench`, which also measures the error of each configuration.
#include <benchmark/benchmark.h>

#include <atmolut/atmolut.h>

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
  const LutSet luts = bake(preset("earth"));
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
      default: benchmark::DoNotOptimize(reference_single_scattering(p, seg)); break;
    }
  }
}
BENCHMARK(BM_Method)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
