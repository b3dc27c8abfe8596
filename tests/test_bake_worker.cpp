// atmolut-viewer's re-bake on a worker thread (apps/viewer/bake_worker.h) and the panel's
// atmosphere edits (atmosphere_edits.h), GL-free.
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include <atmolut/atmolut.h>

#include "atmosphere_edits.h"
#include "bake_worker.h"

namespace atmolut::viewer {
namespace {

// Earth with tables small enough to bake in a fraction of a second.
AtmosphereParams small_earth() {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = 32;
  p.luts.transmittance_r = 16;
  p.luts.scattering_nu = 2;
  p.luts.scattering_mu_s = 4;
  p.luts.scattering_mu = 16;
  p.luts.scattering_r = 4;
  p.luts.irradiance_mu_s = 8;
  p.luts.irradiance_r = 4;
  return p;
}

BakeWorker::Result wait_for(BakeWorker& worker) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::optional<BakeWorker::Result> r = worker.take()) return std::move(*r);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ADD_FAILURE() << "no bake result in 5 minutes";
  return {};
}

// Until the newest request reports a stage: its bake is running.
void wait_until_baking(const BakeWorker& worker) {
  while (worker.progress().stage.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST(ViewerBakeWorker, BakesARequestOnItsThread) {
  BakeWorker worker(1);
  const AtmosphereParams p = small_earth();
  const std::uint64_t number = worker.request(p);
  EXPECT_EQ(number, 1u);
  EXPECT_TRUE(worker.progress().busy);
  const BakeWorker::Result r = wait_for(worker);
  EXPECT_EQ(r.request, 1u);
  ASSERT_TRUE(r.luts) << r.error;
  EXPECT_EQ(params_hash(r.luts->params()), params_hash(p));
  EXPECT_GT(r.seconds, 0.0);
  EXPECT_FALSE(worker.progress().busy);
  EXPECT_FALSE(worker.take());  // once
}

TEST(ViewerBakeWorker, ANewerRequestCancelsTheRunningBake) {
  BakeWorker worker(1);
  worker.request(preset("earth"));  // seconds of work
  wait_until_baking(worker);
  AtmosphereParams second = small_earth();
  second.ground_albedo = Rgb(0.3);
  const std::uint64_t number = worker.request(second);
  const BakeWorker::Result r = wait_for(worker);
  EXPECT_EQ(r.request, number);
  ASSERT_TRUE(r.luts) << r.error;
  EXPECT_EQ(r.luts->params().ground_albedo, Rgb(0.3));
  EXPECT_EQ(worker.cancelled_count(), 1);
}

TEST(ViewerBakeWorker, InvalidParametersEndAsAnError) {
  BakeWorker worker(1);
  AtmosphereParams p = small_earth();
  p.mie->g = 1.5;
  worker.request(p);
  const BakeWorker::Result r = wait_for(worker);
  EXPECT_FALSE(r.luts);
  EXPECT_NE(r.error.find("mie.g"), std::string::npos) << r.error;
}

TEST(ViewerBakeWorker, ItsDestructorStopsABake) {
  const auto start = std::chrono::steady_clock::now();
  {
    BakeWorker worker(1);
    worker.request(preset("earth"));
    wait_until_baking(worker);
  }
  // A whole earth bake on one thread takes far longer than its cancellation.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
}

TEST(ViewerAtmosphereEdits, NoEditIsTheBaseAndEachEditChangesItsField) {
  for (const char* name : {"earth", "seed", "mars"}) {
    SCOPED_TRACE(name);
    const AtmosphereParams base = preset(name);
    EXPECT_EQ(canonical_json(apply_edits(base, edits_from(base))), canonical_json(base));
    AtmosphereEdits e = edits_from(base);
    e.rayleigh_scattering_scale = 2.0;
    e.mie_scattering_scale = 0.5;
    e.ground_albedo = Rgb(0.25);
    const AtmosphereParams p = apply_edits(base, e);
    if (base.rayleigh) {
      EXPECT_EQ(p.rayleigh->scattering, 2.0 * base.rayleigh->scattering);
    }
    if (base.mie) {
      EXPECT_EQ(p.mie->scattering, 0.5 * base.mie->scattering);
      EXPECT_EQ(p.mie->absorption, 0.5 * base.mie->absorption);
    }
    EXPECT_EQ(p.ground_albedo, Rgb(0.25));
    validate(p);
  }
  const AtmosphereParams earth = preset("earth");
  AtmosphereEdits e = edits_from(earth);
  e.rayleigh_scale_height_m = 9000.0;
  e.mie_scale_height_m = 2000.0;
  e.mie_g = 0.5;
  const AtmosphereParams p = apply_edits(earth, e);
  EXPECT_EQ(p.rayleigh->density.scale_height, 9000.0);
  EXPECT_EQ(p.mie->density.scale_height, 2000.0);
  EXPECT_EQ(p.mie->g, 0.5);
}

}  // namespace
}  // namespace atmolut::viewer
