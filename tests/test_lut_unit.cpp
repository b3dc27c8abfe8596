// The optical-depth LUT: parametrization, determinism, cancellation, vacuum; the lookups' exp
// (unit tests).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <atmolut/error.h>
#include <atmolut/geometry.h>
#include <atmolut/lut_set.h>
#include <atmolut/parametrization.h>

#include "../lib/fast_exp.h"

using namespace atmolut;

TEST(Parametrization, TexelCentresHitTheDomainEnds) {
  EXPECT_DOUBLE_EQ(texcoord_from_unit_range(0.0, 256), 0.5 / 256);
  EXPECT_DOUBLE_EQ(texcoord_from_unit_range(1.0, 256), 1.0 - 0.5 / 256);
  const double Rg = 6360e3, Rt = 6420e3;
  // Ground, horizontal: the last mu texel; ground, straight up: the first.
  EXPECT_NEAR(transmittance_uv_from_r_mu(Rg, Rt, Rg, 0.0, 256, 64).x, 1.0 - 0.5 / 256, 1e-12);
  EXPECT_NEAR(transmittance_uv_from_r_mu(Rg, Rt, Rg, 1.0, 256, 64).x, 0.5 / 256, 1e-12);
  EXPECT_NEAR(transmittance_uv_from_r_mu(Rg, Rt, Rt, 0.3, 256, 64).y, 1.0 - 0.5 / 64, 1e-12);
}

TEST(Parametrization, InverseRoundTrips) {
  const double Rg = 6360e3, Rt = 6420e3;
  for (double alt : {0.0, 10.0, 1e3, 3e4, 59999.0}) {
    const double r = Rg + alt;
    const double muh = horizon_mu(r, Rg);
    for (double mu : {1.0, 0.5, 0.01, muh + 1e-3, muh + 1e-9}) {
      if (mu < muh) continue;
      const glm::dvec2 uv = transmittance_uv_from_r_mu(Rg, Rt, r, mu, 256, 64);
      double r2, mu2;
      transmittance_r_mu_from_uv(Rg, Rt, uv, 256, 64, r2, mu2);
      EXPECT_NEAR(r2, r, 1e-6 * Rt) << alt << " " << mu;
      EXPECT_NEAR(mu2, mu, 2e-6) << alt << " " << mu;
    }
  }
}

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


// The lookups' four-wide exp (lib/fast_exp.h) against libm's double exp: within 3e-7 relative over
// float's normal range, exact at 0 (a vacuum's transmittance is 1), 0 below it and for NaN, never
// inf.
TEST(FastExp, MatchesLibmAndClampsTheEnds) {
  double worst = 0.0;
  int n = 0;
  for (double x = -87.0; x <= 88.0; x += 3.1e-4, ++n) {
    const float xf = static_cast<float>(x);
    const detail::Float4 e = detail::exp4(detail::Float4{xf, -xf * 0.5f, xf * 1e-3f, 0.0f});
    worst = std::max(worst, std::abs(e[0] / std::exp(double(xf)) - 1.0));
    worst = std::max(worst, std::abs(e[1] / std::exp(double(-xf * 0.5f)) - 1.0));
    worst = std::max(worst, std::abs(e[2] / std::exp(double(xf * 1e-3f)) - 1.0));
    ASSERT_EQ(e[3], 1.0f);
  }
  EXPECT_GT(n, 500000);
  EXPECT_LT(worst, 3e-7);
  const float inf = std::numeric_limits<float>::infinity();
  const detail::Float4 ends = detail::exp4(detail::Float4{-87.5f, -inf, 88.7f, 1e30f});
  EXPECT_EQ(ends[0], 0.0f);
  EXPECT_EQ(ends[1], 0.0f);
  EXPECT_EQ(detail::exp4(detail::Float4{std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 0.0f})[0], 0.0f);
  for (int i : {2, 3}) {
    EXPECT_TRUE(std::isfinite(ends[i]));
    EXPECT_GT(ends[i], 1e38f);
  }
}
