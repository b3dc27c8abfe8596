// The multiple_transfer table's sun axis: its lowest sun, and its light below it (unit tests).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <atmolut/lut_set.h>
#include <atmolut/parametrization.h>

#include "../lib/scattering_bake.h"

using namespace atmolut;

// The transfer table's lowest sun is twice the top's horizon dip below the horizon; the dip is
// acos(R_g / R_t), the angle between the top's horizontal and the tangent to the ground.
TEST(TransferTable, LowestSunIsTwiceTheTopsDip) {
  for (const char* name : {"earth", "mars", "seed"}) {
    const AtmosphereParams p = preset(name);
    const double dip = std::acos(p.bottom_radius / p.top_radius);
    const double expected = 2.0 * dip >= 0.5 * std::numbers::pi ? -1.0 : std::cos(0.5 * std::numbers::pi + 2.0 * dip);
    EXPECT_NEAR(detail::transfer_mu_s_min(p), expected, 1e-12) << name;
  }
  EXPECT_NEAR(detail::transfer_mu_s_min(preset("earth")), -0.2702, 1e-4);
  EXPECT_EQ(detail::transfer_mu_s_min(preset("seed")), -1.0);
}

// Below a transfer table's lowest sun its light falls on log-linearly along the table's axis
// (x_mu_s, parametrization.h) at the first two texels' slope, never rising; an irradiance table
// keeps clamping to its edge.
TEST(TransferTable, LightFallsOnBelowTheLowestSun) {
  constexpr int kMuS = 5, kR = 2;
  constexpr double kMin = -0.3;
  const double slope[3] = {20.0, 10.0, -5.0};  // log(Psi) per unit x_mu_s; the last rises towards the night
  std::vector<float> texels;
  for (int ri = 0; ri < kR; ++ri)
    for (int mi = 0; mi < kMuS; ++mi) {
      const double x = double(mi) / (kMuS - 1);
      for (int c = 0; c < 3; ++c) texels.push_back(float(std::exp(-3.0 + slope[c] * x)));
    }
  const SunAngleTable transfer(SunAngleTableKind::multiple_transfer, 6360e3, 6420e3, kMin, kMuS, kR, texels);
  const SunAngleTable irradiance(SunAngleTableKind::sky_irradiance, 6360e3, 6420e3, kMin, kMuS, kR, texels);
  for (double mu_s : {-0.31, -0.5, -1.0}) {
    const Rgb t = transfer.lookup(6390e3, mu_s), e = irradiance.lookup(6390e3, mu_s);
    const double x = sun_angle_x_mu_s(kMin, mu_s);
    ASSERT_LT(x, 0.0);
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(std::log(t[c]), -3.0 + slope[c] * x, 1e-4) << mu_s;
    EXPECT_NEAR(t[2], std::exp(-3.0), 1e-6 * std::exp(-3.0)) << mu_s;  // held, not raised
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e[c], std::exp(-3.0), 1e-6 * std::exp(-3.0)) << mu_s;
  }
  // At and above the edge both tables read the same.
  for (double mu_s : {kMin, 0.1, 1.0}) {
    const Rgb t = transfer.lookup(6390e3, mu_s), e = irradiance.lookup(6390e3, mu_s);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(t[c], e[c]) << mu_s;
  }
}
