// The optical-depth LUT: parametrization, determinism, cancellation, vacuum; the lookups' exp
// (unit tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include <atmolut/error.h>
#include <atmolut/geometry.h>
#include <atmolut/lut_set.h>
#include <atmolut/parametrization.h>

#include "../lib/fast_exp.h"
#include "../lib/quadrature.h"
#include "../lib/scattering_bake.h"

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

// ---- the fast mode's last scattering through the light's shape

TEST(PhaseMoments, MatchClosedForms) {
  Component c;
  c.phase = PhaseKind::rayleigh;
  PhaseMoments m = phase_moments(c);
  EXPECT_NEAR(m.chi1, 0.0, 1e-12);
  EXPECT_NEAR(m.chi2, 0.1, 1e-12);  // 3/(16 pi) (1 + nu^2) = (1 + P_2 / 2) / (4 pi)
  // Henyey-Greenstein's Legendre moments are g^l, also for a forward peak 0.6 degrees wide.
  c.phase = PhaseKind::henyey_greenstein;
  for (double g : {0.0, 0.5, 0.85, 0.99}) {
    c.g = g;
    m = phase_moments(c);
    EXPECT_NEAR(m.chi1, g, 1e-9) << g;
    EXPECT_NEAR(m.chi2, g * g, 1e-9) << g;
  }
  // The higher moments too, where the kernels' series take them.
  for (double g : {0.5, 0.85, 0.99}) {
    c.g = g;
    const std::vector<double> all = legendre_moments(c, 64);
    for (int l = 0; l <= 64; ++l) EXPECT_NEAR(all[l], std::pow(g, l), 1e-9) << g << " l " << l;
  }
  // Cornette-Shanks against a plain midpoint rule of 2e6 steps in nu.
  c.phase = PhaseKind::cornette_shanks;
  c.g = 0.8;
  double chi1 = 0.0, chi2 = 0.0;
  const int n = 2000000;
  for (int i = 0; i < n; ++i) {
    const double nu = -1.0 + (i + 0.5) * 2.0 / n;
    const double w = 2.0 * std::numbers::pi * cornette_shanks_phase(nu, 0.8) * 2.0 / n;
    chi1 += w * nu;
    chi2 += w * 0.5 * (3.0 * nu * nu - 1.0);
  }
  m = phase_moments(c);
  EXPECT_NEAR(m.chi1, chi1, 1e-7);
  EXPECT_NEAR(m.chi2, chi2, 1e-7);
}

namespace {
// A light field over the directions w = (w_z, w_h, w_y) it comes from (z up, h towards the sun
// horizontally), even in w_y, and the six sphere means a transfer texel holds for it.
struct Field {
  double mu_s;
  int harmonics;  // 2: only l <= 2 (a quadratic form); else a sun-ward peak too
  double operator()(double w_z, double w_h, double /*w_y*/) const {
    const double s_h = std::sqrt(1.0 - mu_s * mu_s), ws = w_z * mu_s + w_h * s_h;
    double l = 1.0 + 0.4 * w_z + 0.3 * w_z * w_z - 0.2 * w_h * w_z + 0.25 * w_h;
    if (harmonics != 2) l += 2.0 * std::exp(8.0 * (ws - 1.0)) + 0.5 * std::max(w_z, 0.0);
    return l;
  }
};
template <class F>
void over_sphere(F&& f) {  // Gauss-Legendre in w_z (400 nodes) times 720 azimuths
  static const detail::GaussLegendre rule(400);
  for (size_t i = 0; i < rule.nodes.size(); ++i) {
    const double w_z = rule.nodes[i], s = std::sqrt(1.0 - w_z * w_z);
    for (int k = 0; k < 720; ++k) {
      const double phi = (k + 0.5) * 2.0 * std::numbers::pi / 720;
      f(w_z, s * std::cos(phi), s * std::sin(phi), rule.weights[i] * 2.0 * std::numbers::pi / 720);
    }
  }
}
}  // namespace

// The five weights' sphere means for uniform light are kTransferIsotropicMeans, and a table of
// them decodes to the isotropic shape: all zero, so the source is sigma Psi.
TEST(TransferSource, UniformLightHasTheIsotropicShape) {
  double means[kTransferQuantities] = {};
  over_sphere([&](double w_z, double w_h, double, double w) {
    double weights[kTransferQuantities];
    transfer_weights(w_z, w_h, weights);
    for (int q = 0; q < kTransferQuantities; ++q) means[q] += weights[q] * w / (4.0 * std::numbers::pi);
  });
  std::vector<float> texels;
  for (int q = 0; q < kTransferQuantities; ++q) EXPECT_NEAR(means[q], kTransferIsotropicMeans[q], 1e-12) << q;
  for (int t = 0; t < 4; ++t)
    for (int q = 0; q < kTransferQuantities; ++q)
      for (int ch = 0; ch < 3; ++ch) texels.push_back(float(2.0 * kTransferIsotropicMeans[q]));
  const SunAngleTable table(SunAngleTableKind::multiple_transfer, 6360e3, 6420e3, -1.0, 2, 2, texels, kTransferQuantities);
  LightShape shape;
  EXPECT_NEAR(table.lookup(table.radius_weights(6380e3), 0.4, &shape).g, 2.0, 2e-6);
  for (float v : shape.v) EXPECT_NEAR(v, 0.0f, 1e-7f);
}

// Rayleigh's phase function has harmonics up to l = 2 only, so its last scattering through the
// light's shape is exact for any light; a Henyey-Greenstein component's is exact for light of
// harmonics up to 2. Both against the direct integral of sigma P(v . w) L(w) over the sphere,
// for views up, down, along the horizon towards and away from the sun and across.
TEST(TransferSource, ExactWhereThePhaseOrTheLightStopsAtL2) {
  for (int kind = 0; kind < 2; ++kind) {
    AtmosphereParams p = preset("earth");
    p.ozone.reset();
    p.luts.transmittance_mu = 32;
    p.luts.transmittance_r = 8;
    Component c;
    c.scattering = Rgb(1.0, 2.0, 3.0);
    c.phase = kind == 0 ? PhaseKind::rayleigh : PhaseKind::henyey_greenstein;
    c.g = 0.7;
    p.rayleigh.reset();
    p.mie.reset();
    (kind == 0 ? p.rayleigh : p.mie) = c;
    const Field field{0.3, kind == 0 ? 0 : 2};
    double means[6] = {};
    over_sphere([&](double w_z, double w_h, double w_y, double w) {
      const double l = field(w_z, w_h, w_y) * w / (4.0 * std::numbers::pi);
      double weights[kTransferQuantities];
      transfer_weights(w_z, w_h, weights);
      for (int q = 0; q < 6; ++q) means[q] += l * weights[q];
    });
    std::vector<float> texels;
    for (int t = 0; t < 4; ++t)
      for (int q = 0; q < kTransferQuantities; ++q)
        for (int ch = 0; ch < 3; ++ch) texels.push_back(float(means[q]));
    InScatterTables tables;
    tables.multiple_transfer =
        SunAngleTable(SunAngleTableKind::multiple_transfer, p.bottom_radius, p.top_radius, -1.0, 2, 2, texels, kTransferQuantities);
    const LutSet luts(p, bake_optical_depth_lut(p), tables);
    LightShape shape;
    const Rgb psi = luts.multiple_transfer()->lookup(luts.multiple_transfer()->radius_weights(p.bottom_radius), 0.3, &shape);
    EXPECT_NEAR(psi.r, means[0], 1e-6 * means[0]);
    Columns density;
    density[kind == 0 ? ComponentId::rayleigh : ComponentId::mie] = 1.0;
    const double s_h = std::sqrt(1.0 - 0.09);
    const double views[][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0.6, 0.48, 0.64}, {-0.3, -0.8, 0.5196152422706632}};  // unit vectors
    for (const auto& v : views) {
      double direct = 0.0;
      over_sphere([&](double w_z, double w_h, double w_y, double w) {
        direct += component_phase(c, v[0] * w_z + v[1] * w_h + v[2] * w_y) * field(w_z, w_h, w_y) * w;
      });
      const double nu = v[0] * 0.3 + v[1] * s_h;
      const Rgb j = detail::transfer_source(luts, psi, &shape, density, v[0], 0.3, nu);
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(j[ch], c.scattering[ch] * direct, 2e-6 * c.scattering[ch] * direct)
            << (kind == 0 ? "rayleigh" : "hg") << " view " << v[0] << " " << v[1] << " " << v[2];
      // Without the shape: isotropic, sigma Psi.
      EXPECT_NEAR(detail::transfer_source(luts, psi, nullptr, density, v[0], 0.3, nu).g, c.scattering.g * psi.g, 1e-12);
    }
  }
}

// Light that is a constant times the Mie phase about the sun (order 1's Mie light where its
// phase-free part varies slowly) scatters by Mie through the whole Mie-by-Mie kernel; held apart
// (a kTransferQuantitiesWithPeak table), the l <= 2 sum takes only the rest of the light, so a
// rest with harmonics up to 2 makes the last scattering exact but for the kernel's table
// (measured 2e-6, float). Held in the shape instead, the l <= 2 sum of a Henyey-Greenstein
// g = 0.8 phase misses the peak: up to 60 % off over the 7 views.
TEST(TransferSource, MiePeakScattersThroughTheWholeKernel) {
  AtmosphereParams p = preset("earth");
  p.ozone.reset();
  p.rayleigh.reset();
  p.luts.transmittance_mu = 32;
  p.luts.transmittance_r = 8;
  Component c;
  c.scattering = Rgb(1.0, 2.0, 3.0);
  c.phase = PhaseKind::henyey_greenstein;
  c.g = 0.8;
  p.mie = c;
  constexpr double kMuS = 0.3;
  const double s_h = std::sqrt(1.0 - kMuS * kMuS);
  const Field rest{kMuS, 2};
  auto peak = [&](double w_z, double w_h) { return 0.7 * 4.0 * std::numbers::pi * component_phase(c, w_z * kMuS + w_h * s_h); };
  double means[2][kTransferQuantities] = {};  // all of the light, then the peak alone
  over_sphere([&](double w_z, double w_h, double w_y, double w) {
    double weights[kTransferQuantities];
    transfer_weights(w_z, w_h, weights);
    const double l_peak = peak(w_z, w_h) * w / (4.0 * std::numbers::pi), l = rest(w_z, w_h, w_y) * w / (4.0 * std::numbers::pi) + l_peak;
    for (int q = 0; q < kTransferQuantities; ++q) {
      means[0][q] += l * weights[q];
      means[1][q] += l_peak * weights[q];
    }
  });
  for (int held = 0; held < 2; ++held) {
    const int nq = held ? kTransferQuantitiesWithPeak : kTransferQuantities;
    std::vector<float> texels;
    for (int t = 0; t < 4; ++t)
      for (int q = 0; q < nq; ++q)
        for (int ch = 0; ch < 3; ++ch) texels.push_back(float(means[q / kTransferQuantities][q % kTransferQuantities]));
    InScatterTables tables;
    tables.multiple_transfer = SunAngleTable(SunAngleTableKind::multiple_transfer, p.bottom_radius, p.top_radius, -1.0, 2, 2, texels, nq);
    const LutSet luts(p, bake_optical_depth_lut(p), tables);
    EXPECT_EQ(luts.multiple_transfer()->has_mie_peak(), held == 1);
    LightShape shape;
    const Rgb psi = luts.multiple_transfer()->lookup(luts.multiple_transfer()->radius_weights(p.bottom_radius), kMuS, &shape);
    Columns density;
    density[ComponentId::mie] = 1.0;
    const double views[][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0.6, 0.48, 0.64}, {-0.3, -0.8, 0.5196152422706632}};
    double worst = 0.0;
    for (const auto& v : views) {
      double direct = 0.0;
      over_sphere([&](double w_z, double w_h, double w_y, double w) {
        direct += component_phase(c, v[0] * w_z + v[1] * w_h + v[2] * w_y) * (rest(w_z, w_h, w_y) + peak(w_z, w_h)) * w;
      });
      const double nu = v[0] * kMuS + v[1] * s_h;
      Rgb kernel_free;  // set by transfer_source: sequenced before it is read
      Rgb j = detail::transfer_source(luts, psi, &shape, density, v[0], kMuS, nu, &kernel_free);
      j += kernel_free * detail::mie_mie_kernel(c, nu);
      if (!held) {
        EXPECT_EQ(kernel_free.g, 0.0);
      }
      for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(j[ch] / (c.scattering[ch] * direct) - 1.0));
    }
    if (held) {
      EXPECT_LT(worst, 1e-4);
    } else {
      EXPECT_GT(worst, 0.2);
    }
    std::printf("mie peak %s: worst relative error %.2e over 7 views\n", held ? "held apart" : "in the shape", worst);
  }
}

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

// LutSet::SkyPass takes each 4D table's (mu, nu) slice at the camera's radius and sun once. Every
// direction must give sky()'s radiance within float rounding (the same log-space blend, summed in
// another order) and its transmittance exactly (the same lookups): fast and exact sets, a camera
// range that clamps the camera's radius, cameras below the ground, at the top and in space, suns
// from high to twilight (which takes sky()'s own path), directions through the horizon.
TEST(SkyPass, EqualsSkyWithinFloatRounding) {
  AtmosphereParams base = preset("earth");
  base.luts.transmittance_mu = 64;
  base.luts.transmittance_r = 32;
  base.luts.scattering_nu = 4;
  base.luts.scattering_mu_s = 8;
  base.luts.scattering_mu = 32;
  base.luts.scattering_r = 8;
  base.luts.irradiance_mu_s = 16;
  base.luts.irradiance_r = 4;
  std::vector<AtmosphereParams> sets(3, base);
  sets[1].scene.multiple_scattering = MultipleScattering::exact;
  sets[1].scene.orders = 2;
  sets[2].scene.camera_altitude_max_m = 2000.0;  // cameras above it read the table at 2 km
  const double deg = std::numbers::pi / 180.0;
  int compared = 0, differing = 0;
  double worst = 0.0;  // largest relative difference of the radiance
  for (const AtmosphereParams& p : sets) {
    const LutSet luts = bake(p);
    for (double alt : {-5.0, 0.0, 1500.0, 1e4, p.thickness() - 1.0, p.thickness(), 1e6})
      for (double sun_zenith : {20.0, 80.0, 88.0, 95.0}) {
        const glm::dvec3 camera(0.0, 0.0, p.bottom_radius + alt), sun(std::sin(sun_zenith * deg), 0.0, std::cos(sun_zenith * deg));
        const LutSet::SkyPass pass = luts.sky_pass(camera, sun);
        const double r = std::clamp(p.bottom_radius + alt, p.bottom_radius, p.top_radius);
        const double mu_h = horizon_mu(r, p.bottom_radius);
        std::vector<double> mus = {1.0, 0.7, 0.2, 0.02, 0.0, -0.3, -1.0};
        for (double dm : {-1e-3, -1e-6, 0.0, 1e-6, 1e-3}) mus.push_back(mu_h + dm);
        for (double mu : mus)
          for (int k = 0; k < 8; ++k) {
            const double phi = 2.0 * std::numbers::pi * (k + 0.25) / 8.0, s = std::sqrt(std::max(0.0, 1.0 - mu * mu));
            const glm::dvec3 dir(s * std::cos(phi), s * std::sin(phi), mu);
            const RadianceTransmittance a = luts.sky(ViewRay{camera, dir, sun, -1.0}), b = pass.radiance(dir);
            const RadianceTransmittance a1 = luts.sky(ViewRay{camera, dir, sun, -1.0}, glm::dvec3(0.0), false),
                                        b1 = pass.radiance(dir, false);
            for (int c = 0; c < 3; ++c) {
              EXPECT_EQ(a.transmittance[c], b.transmittance[c]) << alt << " " << sun_zenith << " " << mu;
              EXPECT_NEAR(b.radiance[c], a.radiance[c], 4e-6 * a.radiance[c] + 1e-30) << alt << " " << sun_zenith << " " << mu;
              EXPECT_NEAR(b1.radiance[c], a1.radiance[c], 4e-6 * a1.radiance[c] + 1e-30) << alt << " " << sun_zenith << " " << mu;
            }
            for (int c = 0; c < 3; ++c)
              if (a.radiance[c] > 0.0) worst = std::max(worst, std::abs(b.radiance[c] / a.radiance[c] - 1.0));
            ++compared;
            differing += a.radiance != b.radiance;
          }
      }
  }
  std::printf("SkyPass: %d directions, %d not bit-identical, largest relative difference %.2e\n", compared, differing, worst);
  // Most directions took the slice (a pass that only called sky() would differ nowhere).
  EXPECT_GT(differing, compared / 5) << compared;
}
