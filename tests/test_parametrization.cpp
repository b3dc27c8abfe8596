// The optical-depth and sun-angle tables' parametrizations: texel centres at the domain's ends,
// inverses, the sun-angle axis's density (unit tests).
#include <gtest/gtest.h>

#include <atmolut/geometry.h>
#include <atmolut/parametrization.h>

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

// The sun-angle tables' mu_s axis: its ends at mu_s_min and 1, its inverse, and texels 4 times
// closer at the horizon than at the zenith (affine in mu_s they were as close everywhere).
TEST(Parametrization, SunAngleAxisIsDenserAtTheHorizon) {
  const double Rg = 6360e3, Rt = 6420e3;
  for (double mu_s_min : {-1.0, -0.46, -0.27, 0.2}) {
    EXPECT_NEAR(sun_angle_mu_s_index(mu_s_min, mu_s_min, 64), 0.0, 1e-12) << mu_s_min;
    EXPECT_NEAR(sun_angle_mu_s_index(mu_s_min, 1.0, 64), 63.0, 1e-12) << mu_s_min;
    if (mu_s_min > -1.0) {
      EXPECT_LT(sun_angle_x_mu_s(mu_s_min, mu_s_min - 0.01), 0.0) << mu_s_min;  // unclamped below
    }
    for (int i = 0; i < 64; ++i) {
      double r, mu_s;
      sun_angle_r_mu_s_from_index(Rg, Rt, mu_s_min, {double(i), 5.0}, 64, 16, r, mu_s);
      EXPECT_NEAR(sun_angle_mu_s_index(mu_s_min, mu_s, 64), double(i), 1e-9) << mu_s_min << " " << i;
      EXPECT_NEAR(sun_angle_r_index(Rg, Rt, r, 16), 5.0, 1e-9);
    }
  }
  const double h = 1e-6;
  const auto density = [&](double mu_s) {
    return (sun_angle_x_mu_s(-1.0, mu_s + h) - sun_angle_x_mu_s(-1.0, mu_s - h)) / (2.0 * h);
  };
  EXPECT_NEAR(density(0.0) / density(1.0 - h), 4.0, 1e-4);
  EXPECT_NEAR(density(0.0) / density(-1.0 + h), 4.0, 1e-4);
  EXPECT_GT(density(-0.1), 1.5 * density(0.5));
}
