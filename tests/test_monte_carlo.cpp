// The Monte Carlo reference for multiple scattering: its single-scattering limit against the
// deterministic reference, energy conservation where geometry makes it exact, the sky
// irradiance against a hemisphere of radiance and a closed form, the hard cases, and
// reproducibility. Built twice: the CI suite (atmolut_accuracy_tests) and, with
// ATMOLUT_LONG_TESTS, tighter versions (atmolut_long_tests, label `long`).
//
// Statistical bounds are stated as k standard errors of the estimate (and, where a quadrature
// over directions enters, plus its measured quadrature error). The seeds are fixed, so every
// outcome is reproducible; the measured deviations are given at each test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <atmolut/error.h>
#include <atmolut/monte_carlo.h>
#include <atmolut/reference.h>

#include "../lib/quadrature.h"
#include "hard_cases.h"
#include "test_scenes.h"

using namespace atmolut;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

ViewRay ray_at(const AtmosphereParams& p, double altitude_m, double view_zenith_deg, double sun_zenith_deg,
               double azimuth_deg, double max_distance = -1.0) {
  return view_ray_from_angles(p.bottom_radius, altitude_m, view_zenith_deg * kDeg, sun_zenith_deg * kDeg,
                              azimuth_deg * kDeg, max_distance);
}

MonteCarloOptions mc_options(std::uint64_t paths, std::uint64_t seed, int max_events = 0, int threads = 0) {
  MonteCarloOptions o;
  o.paths = paths;
  o.seed = seed;
  o.max_scattering_events = max_events;
  o.threads = threads;
  return o;
}

// A sum of estimates with independent errors: value and variance per channel.
struct Sum {
  Rgb value{0.0}, variance{0.0};
  void add(double weight, const Rgb& v, const Rgb& se) {
    value += weight * v;
    variance += weight * weight * se * se;
  }
  Rgb sigma() const { return glm::sqrt(variance); }
};

// 2 pi * integral over mu in (0, 1) of L(mu) mu, by n-point Gauss-Legendre in mu (an azimuthally
// symmetric radiance). radiance(mu, node) returns the estimate for the node.
template <class F>
Sum hemisphere_flux(int n, F&& radiance) {
  const detail::GaussLegendre rule(n);
  Sum s;
  for (int i = 0; i < n; ++i) {
    const double mu = 0.5 * (rule.nodes[i] + 1.0);
    const MonteCarloEstimate e = radiance(mu, i);
    s.add(2.0 * kPi * 0.5 * rule.weights[i] * mu, e.radiance, e.standard_error);
  }
  return s;
}

// The same with a deterministic radiance (the single-scattering reference, to measure the
// quadrature error of an n-point rule on an integrand of the same shape) is
// test::hemisphere_flux_of, and the energy scene test::conservative_plane_parallel (test_scenes.h).

// A thin uniform slab (1 km over a 1e9 m planet) of an isotropic scatterer (Henyey-Greenstein,
// g = 0), optical depth 0.01, nothing absorbs, black ground.
AtmosphereParams thin_isotropic_slab() {
  AtmosphereParams p = preset("earth");
  p.bottom_radius = 1e9;
  p.top_radius = 1e9 + 1e3;
  p.rayleigh.reset();
  p.ozone.reset();
  p.mie->scattering = Rgb(1e-5);
  p.mie->absorption = Rgb(0.0);
  p.mie->density.scale_height = 1e300;
  p.mie->phase = PhaseKind::henyey_greenstein;
  p.mie->g = 0.0;
  p.ground_albedo = Rgb(0.0);
  return p;
}

// Single-scattered sky irradiance at the bottom of thin_isotropic_slab with the sun at the
// zenith, in closed form up to a 1-D integral: L(mu) = E beta/(4 pi) e^(-tau) (1 - e^(-tau (1 -
// mu)/mu)) / (beta (1 - mu)), so E_sky = E/2 e^(-tau) * integral_0^1 mu (1 - e^(-tau(1-mu)/mu))/(1-mu).
double thin_slab_sky_irradiance(double tau, double E) {
  const detail::GaussLegendre rule(64);
  double s = 0.0;
  for (size_t i = 0; i < rule.nodes.size(); ++i) {
    const double mu = 0.5 * (rule.nodes[i] + 1.0);
    const double x = tau * (1.0 - mu) / mu;
    s += 0.5 * rule.weights[i] * mu * tau / mu * (x > 1e-8 ? -std::expm1(-x) / x : 1.0 - 0.5 * x);
  }
  return 0.5 * E * std::exp(-tau) * s;
}

// A ray per camera (ground, mid-shell, space looking at the limb) for the single-scattering test.
std::vector<ViewRay> single_scattering_rays(const AtmosphereParams& p, double sun_zenith_deg) {
  const double H = p.thickness();
  const double r_space = p.bottom_radius + 2.0 * H;
  // From space, the view that grazes the shell at 0.3 of its thickness.
  const double limb_zenith_deg = 180.0 - std::asin((p.bottom_radius + 0.3 * H) / r_space) / kDeg;
  return {ray_at(p, 0.0, 70.0, sun_zenith_deg, 40.0), ray_at(p, 0.5 * H, 100.0, sun_zenith_deg, 150.0),
          ray_at(p, 2.0 * H, limb_zenith_deg, sun_zenith_deg, 60.0)};
}

struct Deviation {
  double worst_z = 0.0, sum_z2 = 0.0, min_rel_se = 1.0, max_rel_se = 0.0;
  int count = 0;
  void add(double z, double rel_se) {
    min_rel_se = std::min(min_rel_se, rel_se);
    max_rel_se = std::max(max_rel_se, rel_se);
    worst_z = std::max(worst_z, std::abs(z));
    sum_z2 += z * z;
    ++count;
  }
};

// Compares the Monte Carlo limited to one event with reference_single_scattering on 9 rays per
// preset; every channel within k standard errors, and each standard error below max_rel of the
// value (so the comparison is tight).
Deviation check_single_scattering_limit(std::uint64_t paths, double k, double max_rel) {
  Deviation dev;
  for (const char* name : {"earth", "mars", "seed"}) {
    const AtmosphereParams p = preset(name);
    const double set_zenith = std::string(name) == "seed" ? 120.0 : 96.0;
    for (double sun : {20.0, 85.0, set_zenith}) {
      const std::vector<ViewRay> rays = single_scattering_rays(p, sun);
      for (size_t i = 0; i < rays.size(); ++i) {
        const MonteCarloEstimate mc = monte_carlo_radiance(p, rays[i], mc_options(paths, 11 + i, 1));
        const RadianceTransmittance ref = reference_single_scattering(p, rays[i]);
        for (int c = 0; c < 3; ++c) {
          SCOPED_TRACE(std::string(name) + " sun " + std::to_string(sun) + " ray " + std::to_string(i) + " channel " +
                       std::to_string(c));
          EXPECT_NEAR(mc.transmittance[c], ref.transmittance[c], 1e-9 * ref.transmittance[c] + 1e-300);
          if (ref.radiance[c] == 0.0) {
            EXPECT_EQ(mc.radiance[c], 0.0);
            continue;
          }
          EXPECT_LE(std::abs(mc.radiance[c] - ref.radiance[c]), k * mc.standard_error[c])
              << mc.radiance[c] << " vs " << ref.radiance[c] << " se " << mc.standard_error[c];
          EXPECT_LT(mc.standard_error[c], max_rel * ref.radiance[c]);
          dev.add((mc.radiance[c] - ref.radiance[c]) / mc.standard_error[c], mc.standard_error[c] / ref.radiance[c]);
        }
      }
    }
  }
  std::printf("single-scattering limit: %d channel values, max |z| %.2f, mean z^2 %.2f, standard errors %.2g-%.2g of "
              "the value\n",
              dev.count, dev.worst_z, dev.sum_z2 / dev.count, dev.min_rel_se, dev.max_rel_se);
  return dev;
}

// Energy balance of conservative_plane_parallel: upward flux at the top plus the downward flux
// at the ground (direct + sky) equals E. Returns the residual / E per channel after checking it
// within k combined standard errors plus 2x the quadrature error of the n-node rule, measured on
// the single-scattered part (against 64 nodes).
void check_energy_conservation(int n, std::uint64_t paths, double k) {
  const AtmosphereParams p = test::conservative_plane_parallel();
  const Rgb E = p.solar_irradiance;
  const Sum up = hemisphere_flux(n, [&](double mu, int i) {
    return monte_carlo_radiance(p, ray_at(p, p.thickness(), std::acos(-mu) / kDeg, 0.0, 0.0), mc_options(paths, 1000 + i));
  });
  const Sum down = hemisphere_flux(n, [&](double mu, int i) {
    return monte_carlo_radiance(p, ray_at(p, 0.0, std::acos(mu) / kDeg, 0.0, 0.0), mc_options(paths, 2000 + i));
  });
  const Rgb direct = E * reference_transmittance_to_point_sun(p, p.bottom_radius, 1.0);
  auto single_up = [&](int nodes) {
    return test::hemisphere_flux_of(nodes, [&](double mu) {
      return reference_single_scattering(p, ray_at(p, p.thickness(), std::acos(-mu) / kDeg, 0.0, 0.0)).radiance;
    });
  };
  auto single_down = [&](int nodes) {
    return test::hemisphere_flux_of(nodes, [&](double mu) {
      return reference_single_scattering(p, ray_at(p, 0.0, std::acos(mu) / kDeg, 0.0, 0.0)).radiance;
    });
  };
  const Rgb quadrature_error = glm::abs(single_up(n) - single_up(64)) + glm::abs(single_down(n) - single_down(64));
  for (int c = 0; c < 3; ++c) {
    const double residual = up.value[c] + down.value[c] + direct[c] - E[c];
    const double sigma = std::sqrt(up.variance[c] + down.variance[c]);
    std::printf("energy channel %d (%d nodes, %llu paths): up %.6f sky down %.6f direct %.6f (of E); residual %+.2e E,"
                " sigma %.2e E (z %+.2f), quadrature error %.1e E\n",
                c, n, static_cast<unsigned long long>(paths), up.value[c] / E[c], down.value[c] / E[c], direct[c] / E[c],
                residual / E[c], sigma / E[c], residual / sigma, quadrature_error[c] / E[c]);
    EXPECT_LE(std::abs(residual), k * sigma + 2.0 * quadrature_error[c]) << "channel " << c;
    // The check is tight: well below the scattered flux E (1 - T).
    EXPECT_LT(k * sigma + 2.0 * quadrature_error[c], 0.01 * (E[c] - direct[c])) << "channel " << c;
  }
}

// Sky irradiance at the ground of earth with the sun at the zenith against 2 pi * integral of
// L mu over a Gauss-Legendre rule in mu, within k combined standard errors plus 2x the rule's
// quadrature error measured on the single-scattered part.
void check_sky_irradiance_symmetric(int n, std::uint64_t radiance_paths, std::uint64_t irradiance_paths, double k) {
  const AtmosphereParams p = preset("earth");
  const Sum quad = hemisphere_flux(n, [&](double mu, int i) {
    return monte_carlo_radiance(p, ray_at(p, 0.0, std::acos(mu) / kDeg, 0.0, 0.0), mc_options(radiance_paths, 300 + i));
  });
  auto single = [&](int nodes) {
    return test::hemisphere_flux_of(
        nodes, [&](double mu) { return reference_single_scattering(p, ray_at(p, 0.0, std::acos(mu) / kDeg, 0.0, 0.0)).radiance; });
  };
  const Rgb quadrature_error = glm::abs(single(n) - single(64));
  const MonteCarloEstimate irr = monte_carlo_sky_irradiance(p, p.bottom_radius, 1.0, mc_options(irradiance_paths, 5));
  for (int c = 0; c < 3; ++c) {
    const double sigma = std::sqrt(quad.variance[c] + irr.standard_error[c] * irr.standard_error[c]);
    const double d = irr.radiance[c] - quad.value[c];
    std::printf("sky irradiance (sun at zenith) channel %d: MC %.6f quadrature %.6f, difference %+.2e (z %+.2f), "
                "quadrature error %.1e\n",
                c, irr.radiance[c], quad.value[c], d, d / sigma, quadrature_error[c]);
    EXPECT_LE(std::abs(d), k * sigma + 2.0 * quadrature_error[c]) << "channel " << c;
    EXPECT_LT(k * sigma + 2.0 * quadrature_error[c], 0.03 * quad.value[c]) << "channel " << c;
  }
}

// The same with the sun at 60 degrees and the camera 1 km up: a product rule, Gauss-Legendre in
// mu (n) and in the azimuth over [0, pi] (n, the radiance is symmetric about the sun's plane).
void check_sky_irradiance_oblique(int n, std::uint64_t radiance_paths, std::uint64_t irradiance_paths, double k) {
  const AtmosphereParams p = preset("earth");
  const double altitude = 1000.0, sun = 60.0;
  auto quadrature = [&](int nodes, auto&& radiance) {
    const detail::GaussLegendre rule(nodes);
    Sum s;
    for (int i = 0; i < nodes; ++i)
      for (int j = 0; j < nodes; ++j) {
        const double mu = 0.5 * (rule.nodes[i] + 1.0), phi = 0.5 * kPi * (rule.nodes[j] + 1.0);
        const double w = 0.5 * rule.weights[i] * 0.5 * kPi * rule.weights[j] * 2.0 * mu;
        const ViewRay ray = ray_at(p, altitude, std::acos(mu) / kDeg, sun, phi / kDeg);
        const MonteCarloEstimate e = radiance(ray, i * nodes + j);
        s.add(w, e.radiance, e.standard_error);
      }
    return s;
  };
  const Sum quad = quadrature(n, [&](const ViewRay& ray, int i) {
    return monte_carlo_radiance(p, ray, mc_options(radiance_paths, 5000 + static_cast<std::uint64_t>(i)));
  });
  auto single = [&](int nodes) {
    return quadrature(nodes, [&](const ViewRay& ray, int) {
             MonteCarloEstimate e;
             e.radiance = reference_single_scattering(p, ray, {1e-7, 1}).radiance;
             return e;
           })
        .value;
  };
  const Rgb quadrature_error = glm::abs(single(n) - single(2 * n));
  const MonteCarloEstimate irr =
      monte_carlo_sky_irradiance(p, p.bottom_radius + altitude, std::cos(sun * kDeg), mc_options(irradiance_paths, 6));
  for (int c = 0; c < 3; ++c) {
    const double sigma = std::sqrt(quad.variance[c] + irr.standard_error[c] * irr.standard_error[c]);
    const double d = irr.radiance[c] - quad.value[c];
    std::printf("sky irradiance (sun at 60 deg, 1 km) channel %d: MC %.6f quadrature %.6f, difference %+.2e (z %+.2f), "
                "quadrature error %.1e\n",
                c, irr.radiance[c], quad.value[c], d, d / sigma, quadrature_error[c]);
    EXPECT_LE(std::abs(d), k * sigma + 2.0 * quadrature_error[c]) << "channel " << c;
    EXPECT_LT(k * sigma + 2.0 * quadrature_error[c], 0.05 * quad.value[c]) << "channel " << c;
  }
}

void check_thin_slab_irradiance(std::uint64_t paths, double k) {
  const AtmosphereParams p = thin_isotropic_slab();
  const double tau = 1e-5 * p.thickness();
  const MonteCarloEstimate irr = monte_carlo_sky_irradiance(p, p.bottom_radius, 1.0, mc_options(paths, 9, 1));
  for (int c = 0; c < 3; ++c) {
    const double expected = thin_slab_sky_irradiance(tau, p.solar_irradiance[c]);
    std::printf("thin slab sky irradiance channel %d: MC %.7e closed form %.7e, z %+.2f (se %.2e relative)\n", c,
                irr.radiance[c], expected, (irr.radiance[c] - expected) / irr.standard_error[c],
                irr.standard_error[c] / expected);
    EXPECT_LE(std::abs(irr.radiance[c] - expected), k * irr.standard_error[c]) << "channel " << c;
    EXPECT_LT(irr.standard_error[c], 0.02 * expected) << "channel " << c;
  }
}

}  // namespace

#ifndef ATMOLUT_LONG_TESTS

// ---------------------------------------------------------------------------------------- CI

TEST(MonteCarlo, SingleScatteringLimitMatchesTheReference) {
  // 27 rays (earth, mars, seed; camera at the ground, mid-shell, in space at the limb; sun at
  // 20, 85 and 96 degrees, 120 for seed), 8192 paths, one event. Measured: max |z| 1.87 over
  // the 78 nonzero channel values (one seed ray lies wholly in the shadow: 0 in both), mean
  // z^2 0.59; standard errors 0.015-1.6 % of the value (bound: 3 %).
  const Deviation dev = check_single_scattering_limit(8192, 3.0, 0.03);
  EXPECT_GT(dev.count, 70);
}

TEST(MonteCarlo, EnergyIsConservedInAPlaneParallelAtmosphere) {
  // 16 Gauss-Legendre nodes per hemisphere, 8192 paths each. Measured residuals (of E, per
  // channel): -0.8e-5, -4.0e-5, -1.45e-4 with sigma 3.1e-5, 7.2e-5, 2.6e-4 (z -0.28, -0.56,
  // -0.56); quadrature error of 16 nodes on the single-scattered flux 1.6e-5, 1.5e-5, 0.9e-5
  // (8 nodes would be 1.4e-4: the horizon). The bound (3 sigma + 2x quadrature) is 0.2-0.4 % of
  // the scattered flux E (1 - T).
  check_energy_conservation(16, 8192, 3.0);
}

TEST(MonteCarlo, SkyIrradianceMatchesAHemisphereOfRadiance) {
  // Sun at the zenith, ground: 16 nodes x 4096 paths against 65536 irradiance paths, measured
  // z +0.43, +0.39, +0.55 (quadrature error 2e-6); sun at 60 degrees, 1 km up: 10 x 10 nodes x
  // 1024 paths against 65536 paths, z -0.16, +0.72, +1.00 (quadrature error 5e-6).
  check_sky_irradiance_symmetric(16, 4096, 65536, 3.0);
  check_sky_irradiance_oblique(10, 1024, 65536, 3.0);
}

TEST(MonteCarlo, SkyIrradianceOfAThinIsotropicSlabIsAnalytic) {
  // Single scattering, optical depth 0.01: measured z -0.39 in each channel (the channels share
  // the paths and differ only in E), standard error 0.43 % of the value. Its integrand L cos is
  // nearly uniform over the hemisphere, the closest this model comes to a uniform sky.
  check_thin_slab_irradiance(65536, 3.0);
}

TEST(MonteCarlo, RadianceIsAdditiveAlongTheViewRay) {
  // L(0..D) = L(0..d) + T(0, d) L(d..D) holds for every order (the in-scattering integral is
  // additive); it exercises the first-event sampler on cut segments and a camera mid-air.
  for (const char* name : {"earth", "seed"}) {
    const AtmosphereParams p = preset(name);
    const double H = p.thickness();
    const ViewRay full = ray_at(p, 0.1 * H, 80.0, 70.0, 30.0);
    const AirSegment seg = clip_to_atmosphere(full, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
    const double d = 0.3 * seg.length;
    ViewRay near = full, far = full;
    near.max_distance = d;
    far.origin = full.origin + d * full.direction;
    const MonteCarloEstimate a = monte_carlo_radiance(p, full, mc_options(16384, 21));
    const MonteCarloEstimate b = monte_carlo_radiance(p, near, mc_options(16384, 22));
    const MonteCarloEstimate c = monte_carlo_radiance(p, far, mc_options(16384, 23));
    for (int k = 0; k < 3; ++k) {
      const double sum = b.radiance[k] + b.transmittance[k] * c.radiance[k];
      const double sigma = std::sqrt(a.standard_error[k] * a.standard_error[k] + b.standard_error[k] * b.standard_error[k] +
                                     std::pow(b.transmittance[k] * c.standard_error[k], 2));
      EXPECT_NEAR(a.radiance[k], sum, 3.0 * sigma) << name << " channel " << k;
      EXPECT_NEAR(a.transmittance[k], b.transmittance[k] * c.transmittance[k], 1e-9) << name;
    }
  }
}

TEST(MonteCarlo, OrdersAddUp) {
  // Path i draws the same numbers whatever the limit, so each path's sum over orders 1..n only
  // grows with n: exactly, not only in expectation. Light the ground reflects enters at order 2.
  AtmosphereParams p = preset("earth");
  p.ground_albedo = Rgb(0.3);
  const ViewRay ray = ray_at(p, 0.0, 80.0, 60.0, 120.0);
  Rgb previous(0.0);
  for (int n : {1, 2, 3, 0}) {
    const MonteCarloEstimate e = monte_carlo_radiance(p, ray, mc_options(2048, 3, n));
    for (int c = 0; c < 3; ++c) EXPECT_GE(e.radiance[c], previous[c]) << "max events " << n;
    if (n == 2) {
      for (int c = 0; c < 3; ++c) EXPECT_GT(e.radiance[c], 1.05 * previous[c]);  // order 2 adds > 5 %
    }
    previous = e.radiance;
  }
  // A brighter ground gives a brighter sky (orders >= 2 only).
  const MonteCarloEstimate dark = monte_carlo_radiance(preset("earth"), ray, mc_options(2048, 3));
  const MonteCarloEstimate bright = monte_carlo_radiance(p, ray, mc_options(2048, 3));
  for (int c = 0; c < 3; ++c) EXPECT_GT(bright.radiance[c], dark.radiance[c]);
}

TEST(MonteCarlo, HardCasesStayFiniteAndNonNegative) {
  std::vector<AtmosphereParams> atmospheres = {preset("earth"), preset("mars"), preset("seed")};
  for (const AtmosphereParams& p : test::extreme_atmospheres()) atmospheres.push_back(p);
  {
    AtmosphereParams p = preset("earth");  // a vacuum: valid, radiance 0
    p.rayleigh.reset();
    p.mie.reset();
    p.ozone.reset();
    atmospheres.push_back(p);
  }
  auto check = [](const MonteCarloEstimate& e, const std::string& what) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(std::isfinite(e.radiance[k]) && e.radiance[k] >= 0.0) << what << " " << e.radiance[k];
      ASSERT_TRUE(std::isfinite(e.standard_error[k]) && e.standard_error[k] >= 0.0) << what;
      ASSERT_TRUE(e.transmittance[k] >= 0.0 && e.transmittance[k] <= 1.0) << what;
    }
  };
  for (const AtmosphereParams& p : atmospheres) {
    validate(p);
    const std::string planet = "R=" + std::to_string(p.bottom_radius) + " ";
    for (const auto& c : test::hard_cases(p)) {
      const MonteCarloEstimate e = monte_carlo_radiance(p, c.ray, mc_options(16, 1));
      check(e, planet + c.name);
      const AirSegment s = clip_to_atmosphere(c.ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      if (!s.in_air) {
        EXPECT_EQ(e.radiance, Rgb(0.0)) << c.name;
        EXPECT_EQ(e.transmittance, Rgb(1.0)) << c.name;
      }
    }
    for (double r : {p.bottom_radius - 1e-3, p.bottom_radius, 0.5 * (p.bottom_radius + p.top_radius), p.top_radius,
                     p.top_radius + 1.0})
      for (double mu_s : {1.0, 0.0, -0.2, -1.0}) check(monte_carlo_sky_irradiance(p, r, mu_s, mc_options(16, 1)), planet + "irradiance");
  }
}

TEST(MonteCarlo, ThreadCountDoesNotChangeTheResult) {
  // 3000 paths: eleven full blocks and a partial one.
  const AtmosphereParams seed = preset("seed"), earth = preset("earth");
  const ViewRay seed_ray = ray_at(seed, 0.5, 80.0, 70.0, 30.0), earth_ray = ray_at(earth, 0.0, 85.0, 80.0, 10.0);
  for (int threads : {2, 0}) {
    for (const auto& [p, ray] : {std::pair{seed, seed_ray}, std::pair{earth, earth_ray}}) {
      const MonteCarloEstimate a = monte_carlo_radiance(p, ray, mc_options(3000, 4, 0, 1));
      const MonteCarloEstimate b = monte_carlo_radiance(p, ray, mc_options(3000, 4, 0, threads));
      EXPECT_EQ(a.radiance, b.radiance);
      EXPECT_EQ(a.standard_error, b.standard_error);
      EXPECT_EQ(a.paths, b.paths);
      MonteCarloOptions o = mc_options(1 << 20, 4, 0, 1);
      o.target_relative_error = 0.05;
      const MonteCarloEstimate c = monte_carlo_radiance(p, ray, o);
      o.threads = threads;
      const MonteCarloEstimate d = monte_carlo_radiance(p, ray, o);
      EXPECT_EQ(c.radiance, d.radiance);
      EXPECT_EQ(c.paths, d.paths);
    }
    const MonteCarloEstimate a = monte_carlo_sky_irradiance(earth, earth.bottom_radius, 0.5, mc_options(3000, 4, 0, 1));
    const MonteCarloEstimate b = monte_carlo_sky_irradiance(earth, earth.bottom_radius, 0.5, mc_options(3000, 4, 0, threads));
    EXPECT_EQ(a.radiance, b.radiance);
    EXPECT_EQ(a.standard_error, b.standard_error);
  }
  // ... while another seed gives other numbers.
  EXPECT_NE(monte_carlo_radiance(seed, seed_ray, mc_options(3000, 4)).radiance,
            monte_carlo_radiance(seed, seed_ray, mc_options(3000, 5)).radiance);
}

TEST(MonteCarlo, TargetRelativeErrorStopsEarly) {
  const AtmosphereParams p = preset("earth");
  MonteCarloOptions o = mc_options(1 << 22, 1);
  o.target_relative_error = 0.01;
  const MonteCarloEstimate e = monte_carlo_radiance(p, ray_at(p, 0.0, 60.0, 30.0, 90.0), o);
  EXPECT_GE(e.paths, o.min_paths);
  EXPECT_LT(e.paths, o.paths);
  for (int c = 0; c < 3; ++c) EXPECT_LE(e.standard_error[c], 0.01 * e.radiance[c]);
  // A target met at once still traces min_paths.
  o.target_relative_error = 0.5;
  EXPECT_EQ(monte_carlo_radiance(p, ray_at(p, 0.0, 60.0, 30.0, 90.0), o).paths, o.min_paths);
  // An absolute target alone: standard errors below 2e-4 (radiance here 0.012-0.08).
  o.target_relative_error = 0.0;
  o.target_absolute_error = Rgb(2e-4);
  o.min_paths = 1024;
  const MonteCarloEstimate f = monte_carlo_radiance(p, ray_at(p, 0.0, 60.0, 30.0, 90.0), o);
  EXPECT_LT(f.paths, o.paths);
  for (int c = 0; c < 3; ++c) EXPECT_LE(f.standard_error[c], 2e-4);
  EXPECT_GT(f.standard_error[2], 0.5 * 2e-4);  // and no far lower: it stopped early
}

TEST(MonteCarlo, OptionsAreChecked) {
  const AtmosphereParams p = preset("earth");
  const ViewRay ray = ray_at(p, 0.0, 60.0, 30.0, 0.0);
  MonteCarloOptions o;
  o.paths = 0;
  EXPECT_THROW(monte_carlo_radiance(p, ray, o), Error);
  o = {};
  o.max_scattering_events = -1;
  EXPECT_THROW(monte_carlo_radiance(p, ray, o), Error);
  o = {};
  o.threads = -2;
  EXPECT_THROW(monte_carlo_sky_irradiance(p, p.bottom_radius, 1.0, o), Error);
  o = {};
  o.target_relative_error = std::nan("");
  EXPECT_THROW(monte_carlo_radiance(p, ray, o), Error);
  o = {};
  o.target_absolute_error = Rgb(0.0, -1.0, 0.0);
  EXPECT_THROW(monte_carlo_radiance(p, ray, o), Error);
  o = {};
  o.paths = 1;
  const MonteCarloEstimate one = monte_carlo_radiance(p, ray, o);
  EXPECT_EQ(one.paths, 1u);
  EXPECT_TRUE(std::isinf(one.standard_error[0]));  // one path says nothing about its spread
}

#else

// ---------------------------------------------------------------------------------------- long

TEST(LongMonteCarlo, SingleScatteringLimitIsTight) {
  // 262144 paths: standard errors 0.003-0.28 % of the value. Measured max |z| 2.67 over 78
  // values, mean z^2 1.35.
  const Deviation dev = check_single_scattering_limit(1 << 18, 3.5, 0.003);
  EXPECT_LT(dev.sum_z2 / dev.count, 2.0);
}

TEST(LongMonteCarlo, EnergyIsConservedInAPlaneParallelAtmosphere) {
  // 32 nodes x 131072 paths. Measured residuals (of E): -4.2e-6, -1.0e-5, -0.8e-5 with sigma
  // 5.5e-6, 1.3e-5, 4.7e-5 (z -0.77, -0.78, -0.18); quadrature error 5.1e-6, 1.1e-6, 2.6e-6.
  check_energy_conservation(32, 1 << 17, 3.0);
}

TEST(LongMonteCarlo, SkyIrradianceMatchesAHemisphereOfRadiance) {
  // 4 sigma: six comparisons whose three channels share their paths. Measured z -2.15, -2.59,
  // -1.82 (sun at the zenith: these 1e6 irradiance paths, seed 5, came out low, also in an
  // earlier version, -3.2 at worst; 2e6 paths of seed 41 against 24 x 131072 radiance paths
  // give +0.74, +0.12, +0.92, and the radiance quadrature agrees between 24 and 48 nodes
  // within its noise, 1e-4) and -0.43, +0.31, +0.35 (sun at 60 degrees).
  check_sky_irradiance_symmetric(24, 1 << 15, 1 << 20, 4.0);
  check_sky_irradiance_oblique(16, 1 << 13, 1 << 20, 4.0);
}

TEST(LongMonteCarlo, SkyIrradianceOfAThinIsotropicSlabIsAnalytic) {
  // 4.2e6 paths: measured z -1.89, standard error 0.053 % of the value.
  check_thin_slab_irradiance(1 << 22, 3.0);
}

#endif
