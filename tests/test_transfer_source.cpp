// The fast mode's last scattering through the light's shape (detail::transfer_source) against
// direct integrals over the sphere (unit tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <atmolut/lut_set.h>

#include "../lib/quadrature.h"
#include "../lib/scattering_bake.h"

using namespace atmolut;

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
