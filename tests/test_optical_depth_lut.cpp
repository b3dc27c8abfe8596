// The optical-depth LUT's bake: determinism, cancellation, vacuum (unit tests).
#include <gtest/gtest.h>

#include <string_view>

#include <atmolut/error.h>
#include <atmolut/lut_set.h>

using namespace atmolut;

TEST(OpticalDepthLut, BakeIsBitIdenticalForAnyThreadCount) {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = 64;
  p.luts.transmittance_r = 32;
  const OpticalDepthLut one = bake_optical_depth_lut(p, BakeOptions{1, {}});
  const OpticalDepthLut two = bake_optical_depth_lut(p, BakeOptions{2, {}});
  const OpticalDepthLut five = bake_optical_depth_lut(p, BakeOptions{5, {}});
  ASSERT_EQ(one.texels().size(), size_t(64) * 32 * 3);
  EXPECT_EQ(one.texels(), two.texels());
  EXPECT_EQ(one.texels(), five.texels());
}

TEST(OpticalDepthLut, ProgressCallbackCancels) {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = 64;
  p.luts.transmittance_r = 64;
  p.luts.scattering_nu = 2;
  p.luts.scattering_mu_s = 4;
  p.luts.scattering_mu = 8;
  p.luts.scattering_r = 4;
  int calls_after_cancel = 0;
  bool cancelled = false;
  double last_fraction = -1.0;
  BakeOptions options{2, [&](std::string_view stage, double fraction) {
                        EXPECT_EQ(stage, "optical depth");
                        EXPECT_GE(fraction, last_fraction);
                        last_fraction = fraction;
                        if (cancelled) ++calls_after_cancel;
                        if (fraction >= 0.3) cancelled = true;
                        return !cancelled;
                      }};
  EXPECT_THROW(bake(p, options), Cancelled);
  EXPECT_TRUE(cancelled);
  EXPECT_EQ(calls_after_cancel, 0);
  // A callback that lets it finish sees 0 and 1.
  double first = -1.0, last = -1.0;
  bake(p, BakeOptions{1, [&](std::string_view, double f) {
                        if (first < 0.0) first = f;
                        last = f;
                        return true;
                      }});
  EXPECT_EQ(first, 0.0);
  EXPECT_EQ(last, 1.0);
}

TEST(OpticalDepthLut, VacuumAndZeroDensityGiveUnitTransmittance) {
  AtmosphereParams vacuum = params_from_json("{}");
  vacuum.luts.transmittance_mu = 16;
  vacuum.luts.transmittance_r = 8;
  const LutSet luts = bake(vacuum);
  EXPECT_TRUE(luts.optical_depth().channels().empty());
  EXPECT_EQ(luts.transmittance_along(vacuum.bottom_radius, 0.1, 1e5, false), Rgb(1.0));
  AtmosphereParams zero = preset("earth");
  zero.rayleigh->scattering = Rgb(0.0);
  zero.mie->scattering = zero.mie->absorption = Rgb(0.0);
  zero.ozone->absorption = Rgb(0.0);
  zero.luts.transmittance_mu = 16;
  zero.luts.transmittance_r = 8;
  zero.luts.scattering_nu = 2;
  zero.luts.scattering_mu_s = 4;
  zero.luts.scattering_mu = 8;
  zero.luts.scattering_r = 4;
  EXPECT_EQ(bake(zero).transmittance_to_top(zero.bottom_radius, 0.0), Rgb(1.0));
}
