// Multiple scattering (fast and exact) against the Monte Carlo reference, on 72 views per preset:
// cameras on the ground, at 1/6 and 5/6 of the shell and in space, sun high, low and set.
//
// CI (label accuracy): the Monte Carlo runs with fixed seeds to about 2 % standard error, and the
// bounds include that noise. ATMOLUT_LONG_TESTS (label long): 0.3 % standard error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <utility>

#include <atmolut/accuracy.h>
#include <atmolut/geometry.h>
#include <atmolut/lut_set.h>
#include <atmolut/names.h>
#include <atmolut/monte_carlo.h>
#include <atmolut/reference.h>

#include "../lib/quadrature.h"
#include "../lib/scattering_bake.h"
#include "test_scenes.h"

using namespace atmolut;

namespace {

// The first check of the error target comes after kMinPaths (MonteCarloOptions::min_paths):
// where rare paths carry the light, a run stopped on its own standard error comes out low. On
// mars, nadir from 64 km with the sun 6 degrees down (no ground), 65536 paths stopped at a
// stated 0.5 % came out 2.0 % low in blue against a run to 0.15 % (125 s).
#ifdef ATMOLUT_LONG_TESTS
constexpr double kMonteCarloError = 0.003;
constexpr std::uint64_t kMinPaths = std::uint64_t(1) << 20;
#else
constexpr double kMonteCarloError = 0.02;
constexpr std::uint64_t kMinPaths = 65536;
#endif

struct Reference {
  std::vector<ViewAngles> views;
  std::vector<RadianceTransmittance> values;
  double worst_relative_error = 0.0;  // standard error / max(L, 1e-3 P90), over views and channels
};

// The error measure divides by max(L_ref, 1e-3 P90): a view darker than that floor needs the
// Monte Carlo's standard error small against the floor only. A first pass of 4096 paths a view
// estimates P90; the second runs each view until its standard error is kMonteCarloError of
// max(L, 1e-3 P90) (so deep-twilight views no longer run to the path cap).
Reference monte_carlo(const AtmosphereParams& p, size_t view_stride = 1) {
  Reference ref;
  const std::vector<ViewAngles> all = multiple_scattering_test_views(p);
  for (size_t i = 0; i < all.size(); i += view_stride) ref.views.push_back(all[i]);
  std::vector<Rgb> rough;
  for (size_t i = 0; i < ref.views.size(); ++i) {
    MonteCarloOptions o;
    o.paths = 4096;
    o.threads = 0;
    o.seed = 5000 + i;
    const MonteCarloEstimate e = monte_carlo_radiance(p, ref.views[i].ray(p), o);
    rough.push_back(e.radiance);
  }
  const Rgb floor = 1e-3 * radiance_p90(rough);
  for (size_t i = 0; i < ref.views.size(); ++i) {
    MonteCarloOptions o;
    o.paths = std::uint64_t(1) << 24;
    o.target_relative_error = kMonteCarloError;
    o.target_absolute_error = kMonteCarloError * floor;
    o.min_paths = kMinPaths;  // see MonteCarloOptions::min_paths: twilight needs the rare paths
    o.threads = 0;
    o.seed = 1000 + i;
    const MonteCarloEstimate e = monte_carlo_radiance(p, ref.views[i].ray(p), o);
    ref.values.push_back({e.radiance, e.transmittance});
    for (int c = 0; c < 3; ++c)
      ref.worst_relative_error =
          std::max(ref.worst_relative_error, e.standard_error[c] / std::max(e.radiance[c], floor[c]));
  }
  return ref;
}

struct Quantiles {
  double p50, p95, max;
};
Quantiles quantiles_of(std::vector<double> e) {
  std::sort(e.begin(), e.end());
  return {e[e.size() / 2], e[size_t(0.95 * double(e.size()))], e.back()};
}
Quantiles errors_against(const LutSet& luts, const Reference& ref) {
  std::vector<RadianceTransmittance> v;
  for (const ViewAngles& view : ref.views) v.push_back(luts.sky(view.ray(luts.params())));
  std::vector<double> e = compare_radiance(v, ref.values).per_row;
  if (std::getenv("ATMOLUT_TEST_VERBOSE"))
    for (size_t i = 0; i < e.size(); ++i)
      std::printf("  %s alt %.4g vz %.2f sz %.1f az %.0f: mc %.4e %.4e %.4e lut %.4e %.4e %.4e err %.3f\n",
                  name_of(luts.record().multiple_scattering), ref.views[i].altitude_m, ref.views[i].view_zenith * 57.29578,
                  ref.views[i].sun_zenith * 57.29578, ref.views[i].azimuth * 57.29578, ref.values[i].radiance[0],
                  ref.values[i].radiance[1], ref.values[i].radiance[2], v[i].radiance[0], v[i].radiance[1],
                  v[i].radiance[2], e[i]);
  return quantiles_of(std::move(e));
}

AtmosphereParams with_mode(AtmosphereParams p, MultipleScattering mode, int orders) {
  p.scene.multiple_scattering = mode;
  p.scene.orders = orders;
  return p;
}

struct Bounds {
  const char* name;
  double exact_p95, exact_max, fast_p95, fast_max;  // just above what was measured (docs/accuracy.md section 8.1)
};
// GetParam() as the preset, not as raw bytes.
void PrintTo(const Bounds& b, std::ostream* os) { *os << b.name; }

}  // namespace

class MultipleScatteringMonteCarlo : public ::testing::TestWithParam<Bounds> {};

TEST_P(MultipleScatteringMonteCarlo, ExactAndFastAgainstMonteCarlo) {
  const Bounds b = GetParam();
  const AtmosphereParams p = preset(b.name);
  const Reference ref = monte_carlo(p);
  const LutSet exact = bake(with_mode(p, MultipleScattering::exact, 0));
  const LutSet exact4 = bake(with_mode(p, MultipleScattering::exact, 4));
  const LutSet fast = bake(with_mode(p, MultipleScattering::fast, 0));
  const Quantiles e = errors_against(exact, ref), e4 = errors_against(exact4, ref), f = errors_against(fast, ref);
  // Truncation at 4 orders, measured against the converged orders (no Monte Carlo noise).
  std::vector<RadianceTransmittance> a, c;
  for (const ViewAngles& view : ref.views) {
    a.push_back(exact4.sky(view.ray(p)));
    c.push_back(exact.sky(view.ray(p)));
  }
  const RadianceErrors truncation = compare_radiance(a, c);
  std::printf("%s: %zu views, Monte Carlo standard error <= %.3f\n", b.name, ref.views.size(), ref.worst_relative_error);
  std::printf("%s: exact (%d orders) p50 %.3e p95 %.3e max %.3e\n", b.name, exact.record().orders, e.p50, e.p95, e.max);
  std::printf("%s: exact (4 orders) p50 %.3e p95 %.3e max %.3e; truncation at 4 orders p50 %.3e p99 %.3e max %.3e\n",
              b.name, e4.p50, e4.p95, e4.max, truncation.radiance.p50, truncation.radiance.p99, truncation.radiance.max);
  std::printf("%s: fast p50 %.3e p95 %.3e max %.3e\n", b.name, f.p50, f.p95, f.max);
  EXPECT_LE(e.p95, b.exact_p95);
  EXPECT_LE(e.max, b.exact_max);
  EXPECT_LE(f.p95, b.fast_p95);
  EXPECT_LE(f.max, b.fast_max);
}

#ifdef ATMOLUT_LONG_TESTS
// fast's bounds: its figures against cached 0.5 % (earth) and 1 % (mars) runs, p95 3.1 % and
// 23.9 %, max 17.2 % and 49.8 %, plus that noise.
// exact's: against 0.5 % runs (at least 2^20 paths; mars's two darkest nadir views to 0.15 %),
// earth p95 0.74 %, max 1.4 %, mars 1.25 % and 1.5 % (docs/accuracy.md section 8.1). These
// runs predate the present code; mars's bounds leave room, as its darkest views can come out low.
INSTANTIATE_TEST_SUITE_P(Presets, MultipleScatteringMonteCarlo,
                         ::testing::Values(Bounds{"earth", 0.011, 0.021, 0.035, 0.18}, Bounds{"mars", 0.019, 0.025, 0.25, 0.52},
                                           Bounds{"seed", 1.0, 1.0, 1.0, 1.0}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });
#else
// Measured with the Monte Carlo at <= 2 % standard error (the figures include that noise):
// earth exact p95 2.3e-2, max 4.8e-2; fast 4.36e-2 and 0.173; mars exact 3.0e-2 and 6.0e-2; fast
// 0.228 and 0.505. The targets (exact 1 % p95, 2 % max; fast 5 % p95) need the long label's
// tight runs (docs/accuracy.md section 8.1). fast's orders scatter the light to l = 2 only
// (order 1's Mie peak apart), too little for the forward peak of mars's dust and of twilight.
INSTANTIATE_TEST_SUITE_P(Presets, MultipleScatteringMonteCarlo,
                         ::testing::Values(Bounds{"earth", 0.026, 0.05, 0.046, 0.18}, Bounds{"mars", 0.031, 0.062, 0.235, 0.53}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });
#endif

// With one isotropically scattering component (earth's Rayleigh coefficients and profile, no
// ozone) the fast mode's isotropic model is exact: a point's light of orders >= 2 is a function
// of (r, mu_s) alone and scatters the same way into every view. What is left is its numerics
// (the 32 x 32 transfer table, order 1 on 16 + 8 zenith x 8 azimuths and the later orders on
// 8 + 8 x 6, the 4D table), so this bounds them without the phase-function approximation. In CI
// (2 %, 36 views): fast p95 3.6 %, max 3.8 %, exact 3.0 % and 3.6 %: within the Monte Carlo's
// noise.
static AtmosphereParams isotropic_earth() {
  AtmosphereParams p = preset("earth");
  Component iso = *p.rayleigh;
  iso.phase = PhaseKind::henyey_greenstein;
  iso.g = 0.0;
  p.mie = iso;
  p.rayleigh.reset();
  p.ozone.reset();
  return p;
}

TEST(MultipleScatteringIsotropic, FastModelIsExactButForItsGrids) {
  const AtmosphereParams p = isotropic_earth();
  const Reference ref = monte_carlo(p, 2);
  const Quantiles f = errors_against(bake(with_mode(p, MultipleScattering::fast, 0)), ref);
  const Quantiles e = errors_against(bake(with_mode(p, MultipleScattering::exact, 0)), ref);
  std::printf("isotropic: %zu views, Monte Carlo standard error <= %.3f\n", ref.views.size(), ref.worst_relative_error);
  std::printf("isotropic: fast p50 %.3e p95 %.3e max %.3e; exact p50 %.3e p95 %.3e max %.3e\n", f.p50, f.p95, f.max,
              e.p50, e.p95, e.max);
  EXPECT_LE(f.p95, 0.038);
  EXPECT_LE(f.max, 0.039);
  EXPECT_LE(e.max, 0.042);
}

// fast against exact (no Monte Carlo) on the 72 views.
static Quantiles fast_against_exact(const AtmosphereParams& p, const char* name) {
  const LutSet f = bake(with_mode(p, MultipleScattering::fast, 0)), e = bake(with_mode(p, MultipleScattering::exact, 0));
  std::vector<RadianceTransmittance> fast, exact;
  for (const ViewAngles& view : multiple_scattering_test_views(p)) {
    fast.push_back(f.sky(view.ray(p)));
    exact.push_back(e.sky(view.ray(p)));
  }
  const Quantiles q = quantiles_of(compare_radiance(fast, exact).per_row);
  std::printf("%s: fast against exact p50 %.3e p95 %.3e max %.3e\n", name, q.p50, q.p95, q.max);
  return q;
}

// The same atmosphere over a bright ground (albedo 0.8), fast against exact on the 72 views, no
// Monte Carlo: most of the light of orders >= 2 near the ground has been reflected there, so
// this checks which order each reflection of the fast mode's transfer belongs to. Measured p50
// 1.4e-3, p95 2.1e-2 (max 4.0e-2, deep twilight).
TEST(MultipleScatteringIsotropic, FastReflectsEachOrderOnceOverABrightGround) {
  AtmosphereParams p = isotropic_earth();
  p.ground_albedo = Rgb(0.8);
  const Quantiles q = fast_against_exact(p, "bright ground");
  EXPECT_LE(q.p50, 0.0016);
  EXPECT_LE(q.p95, 0.022);
}

// Rayleigh's phase function has no harmonic above l = 2, so the fast mode's orders, each scattered
// into the next through the light's first two moments, scatter as the true phase function does:
// in an atmosphere of Rayleigh alone (no Mie, no ozone) fast against exact measures p50 1.7e-3,
// p95 9.4e-3 (max 3.9e-2, twilight). Hillaire 2020 scatters the intermediate orders
// isotropically; that would not be exact here.
TEST(MultipleScatteringRayleigh, FastOrdersScatterAsRayleighDoes) {
  AtmosphereParams p = preset("earth");
  p.mie.reset();
  p.ozone.reset();
  const Quantiles q = fast_against_exact(p, "rayleigh only");
  EXPECT_LE(q.p50, 0.0018);
  EXPECT_LE(q.p95, 0.0105);
}

// The orders' density on half the radii (16 instead of 32: the orders' grid follows the stored
// table's r axis, here 4 against 8 texels), earth with 2 orders, its light of order 2 on the 72
// views (the difference of the sky with and without multiple scattering): the density is kept
// per unit scattering coefficient, whose blend across radii has no bias, where the density
// itself falls exponentially with altitude, quadratically along the rho axis, and its blend came
// out low. Measured p50 1.0e-3, p95 1.5e-2 (max 2.4e-2).
TEST(OrdersOfScattering, DensityBlendsAcrossRadiiWithoutBias) {
  AtmosphereParams p = with_mode(preset("earth"), MultipleScattering::exact, 2);
  std::vector<std::vector<RadianceTransmittance>> order2(2);
  for (int k = 0; k < 2; ++k) {
    AtmosphereParams q = p;
    q.luts.scattering_r = k == 0 ? 4 : 8;
    const LutSet luts = bake(q);
    for (const ViewAngles& view : multiple_scattering_test_views(p)) {
      const AirSegment seg = clip_to_atmosphere(view.ray(p), glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      RadianceTransmittance all = luts.radiance_along(seg, true);
      all.radiance -= luts.radiance_along(seg, false).radiance;
      order2[k].push_back(all);
    }
  }
  const Quantiles q = quantiles_of(compare_radiance(order2[0], order2[1]).per_row);
  std::printf("order 2 on 16 against 32 radii: p50 %.3e p95 %.3e max %.3e\n", q.p50, q.p95, q.max);
  EXPECT_LE(q.p50, 0.002);
  EXPECT_LE(q.p95, 0.016);
}

// The energy-conservation scene of test_monte_carlo.cpp: a 1e9 m planet (plane-parallel in
// effect), sun at the zenith, no absorption, black ground, exact multiple scattering.
static const LutSet& plane_parallel_luts() {
  static const LutSet luts = [] {
    AtmosphereParams p = test::conservative_plane_parallel();
    p.scene.multiple_scattering = MultipleScattering::exact;
    p.scene.orders = 0;
    p.luts.scattering_mu = 128;
    p.luts.scattering_r = 32;
    return bake(p);
  }();
  return luts;
}

// Energy is conserved exactly there: the flux leaving through the top plus the sky's flux on
// the ground equals the scattered flux E (1 - T). Both fluxes from the LUT's radiance (all
// orders) by a 48-node Gauss-Legendre rule in mu (the radiance is azimuth-symmetric). Exact,
// no Monte Carlo: it tests the orders of scattering as a whole. Measured residuals +0.24 %,
// +0.24 %, +0.25 % of the scattered flux (R, G, B) at these sizes (docs/accuracy.md section 8.3).
TEST(MultipleScatteringMonteCarlo, LutConservesEnergyInAPlaneParallelAtmosphere) {
  const LutSet& luts = plane_parallel_luts();
  const AtmosphereParams& p = luts.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  const Rgb down = test::hemisphere_flux_of(48, [&](double mu) {
    AirSegment s;  // on the ground looking up; the sun at the zenith, so nu = mu
    s.in_air = true;
    s.r = R_g;
    s.mu = mu;
    s.mu_s = 1.0;
    s.nu = mu;
    s.length = distance_to_top_boundary(R_g, mu, R_t);
    return luts.radiance_along(s).radiance;
  });
  const Rgb up = test::hemisphere_flux_of(48, [&](double mu) {
    AirSegment t;  // at the top looking down
    t.in_air = true;
    t.r = R_t;
    t.mu = -mu;
    t.mu_s = 1.0;
    t.nu = -mu;
    t.ray_hits_ground = ray_intersects_ground(R_t, -mu, R_g);
    t.length = distance_to_nearest_boundary(R_t, -mu, R_g, R_t, t.ray_hits_ground);
    return luts.radiance_along(t).radiance;
  });
  const Rgb transmitted = reference_transmittance(p, R_g, 1.0, p.thickness());
  for (int c = 0; c < 3; ++c) {
    const double scattered = 1.0 - transmitted[c];
    const double residual = (up[c] + down[c]) / p.solar_irradiance[c] - scattered;
    std::printf("energy channel %d: up %.5f down %.5f scattered %.5f (of E), residual %+.3f %% of the scattered\n", c,
                up[c] / p.solar_irradiance[c], down[c] / p.solar_irradiance[c], scattered, 100.0 * residual / scattered);
    EXPECT_LT(std::abs(residual), 0.005 * scattered) << "channel " << c;
  }
}

// The irradiance LUT's ground irradiance, direct and sky, against the Monte Carlo's and the
// reference's, in the same scene.
TEST(MultipleScatteringMonteCarlo, IrradianceLutAgreesWithGroundIrradiance) {
  const LutSet& luts = plane_parallel_luts();
  const AtmosphereParams& p = luts.params();
  MonteCarloOptions o;
  o.paths = std::uint64_t(1) << 22;
  o.target_relative_error = kMonteCarloError / 2.0;
  o.threads = 0;
  const MonteCarloEstimate mc = monte_carlo_sky_irradiance(p, p.bottom_radius, 1.0, o);
  const Rgb sky = luts.sky_irradiance(p.bottom_radius, 1.0);
  const Rgb direct = luts.sun_irradiance(p.bottom_radius, 1.0);
  const Rgb t = reference_transmittance(p, p.bottom_radius, 1.0, p.thickness());
  for (int c = 0; c < 3; ++c) {
    const double e = p.solar_irradiance[c];
    std::printf("ground irradiance channel %d: sky lut %.5f mc %.5f (+- %.5f), direct lut %.5f reference %.5f (of E)\n", c,
                sky[c] / e, mc.radiance[c] / e, mc.standard_error[c] / e, direct[c] / e, t[c]);
    // Measured: the LUT's sky irradiance is within 0.1 % of the Monte Carlo's (R, G, B;
    // standard error 0.8-1 %).
    EXPECT_NEAR(sky[c], mc.radiance[c], 3.0 * mc.standard_error[c] + 0.005 * mc.radiance[c]);
    EXPECT_NEAR(direct[c] / e, t[c], 1e-3 * t[c]);
  }
}

#ifdef ATMOLUT_LONG_TESTS
// Order 2 alone (albedo 0) against an independent direct quadrature: the converged
// single-scattering reference integrated over the sphere of directions at every node of the
// view ray (16 + 16 Gauss-Legendre zenith nodes split at the horizon, 32 azimuths, 16 ray
// nodes), and against the Monte Carlo limited to two events. Measured (R, G, B):
//   ground, view 75 deg, sun 30 deg, az 180: Monte Carlo within 0.4 % of the quadrature, LUT
//     2.8 %, 2.7 %, 2.1 % low;
//   ground, view 87 deg, sun 80 deg, facing the sun: Monte Carlo within 1 %, LUT 2.1 %, 1.5 %,
//     1.2 % low;
//   10 km, view 5 deg, sun 96 deg (twilight; the quadrature converges slowly there, 24 + 24 x 48
//     x 24 moves it up to 3 %): Monte Carlo within 1.3 standard errors (4-6 % each), LUT -3.7 %,
//     -4.5 %, +6.0 %.
TEST(LongMultipleScattering, OrderTwoAgainstDirectQuadrature) {
  AtmosphereParams p = preset("earth");
  p.ground_albedo = Rgb(0.0);
  AtmosphereParams q = p;
  q.scene.multiple_scattering = MultipleScattering::exact;
  q.scene.orders = 2;
  const LutSet luts = bake(q);
  const double R_g = p.bottom_radius, R_t = p.top_radius, deg = std::numbers::pi / 180.0;
  struct Case {
    double altitude_m, view_deg, sun_deg, azimuth_deg, lut_tolerance, monte_carlo_tolerance;
  };
  for (const Case& c : {Case{0.0, 75.0, 30.0, 180.0, 0.04, 0.02}, Case{0.0, 87.0, 80.0, 0.0, 0.04, 0.03},
                        Case{1e4, 5.0, 96.0, 0.0, 0.08, 0.08}}) {
    const ViewRay ray = view_ray_from_angles(R_g, c.altitude_m, c.view_deg * deg, c.sun_deg * deg, c.azimuth_deg * deg, -1.0);
    const AirSegment seg = clip_to_atmosphere(ray, glm::dvec3(0.0), R_g, R_t);
    const detail::GaussLegendre along(16), zenith(16);
    const int azimuths = 32;
    Rgb quadrature(0.0);
    for (size_t it = 0; it < along.nodes.size(); ++it) {
      const double t = 0.5 * seg.length * (1.0 + along.nodes[it]), wt = 0.5 * seg.length * along.weights[it];
      const double r = radius_at(seg.r, seg.mu, t), mu_v = mu_at(seg.r, seg.mu, t, r);
      const double mu_s = mu_s_at(seg.r, seg.mu_s, seg.nu, t, r);
      const double sin_v = std::sqrt(std::max(0.0, 1.0 - mu_v * mu_v)), sin_s = std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s));
      const double phi_v = std::acos(sin_v * sin_s > 1e-12 ? std::clamp((seg.nu - mu_v * mu_s) / (sin_v * sin_s), -1.0, 1.0) : 1.0);
      const Columns dens = densities_at_altitude(p, r - R_g);
      const Rgb sigma_r = p.rayleigh->scattering * dens[ComponentId::rayleigh];
      const Rgb sigma_m = p.mie->scattering * dens[ComponentId::mie];
      const double mu_h = horizon_mu(r, R_g);
      Rgb j(0.0);  // scattering density towards the camera, per unit solar irradiance
      for (int part = 0; part < 2; ++part) {
        const double lo = part ? mu_h : -1.0, hi = part ? 1.0 : mu_h;
        for (size_t im = 0; im < zenith.nodes.size(); ++im) {
          const double mu = 0.5 * (lo + hi) + 0.5 * (hi - lo) * zenith.nodes[im], w_mu = 0.5 * (hi - lo) * zenith.weights[im];
          const double sin_mu = std::sqrt(std::max(0.0, 1.0 - mu * mu));
          for (int ip = 0; ip < azimuths; ++ip) {
            const double phi = (ip + 0.5) * 2.0 * std::numbers::pi / azimuths;
            AirSegment in;  // looking along the direction the light arrives from
            in.in_air = true;
            in.r = r;
            in.mu = mu;
            in.mu_s = mu_s;
            in.nu = clamp_cosine(mu * mu_s + sin_mu * sin_s * std::cos(phi));
            in.ray_hits_ground = part == 0;
            in.length = distance_to_nearest_boundary(r, mu, R_g, R_t, in.ray_hits_ground);
            const Rgb l1 = reference_single_scattering(p, in).radiance / p.solar_irradiance;
            const double cos_angle = clamp_cosine(mu * mu_v + sin_mu * sin_v * std::cos(phi - phi_v));
            j += l1 * (sigma_r * rayleigh_phase(cos_angle) + sigma_m * component_phase(*p.mie, cos_angle)) *
                 (w_mu * 2.0 * std::numbers::pi / azimuths);
          }
        }
      }
      quadrature += reference_transmittance(p, seg.r, seg.mu, t) * j * wt;
    }
    const Rgb lut = (luts.sky(ray).radiance - luts.sky(ray, glm::dvec3(0.0), false).radiance) / p.solar_irradiance;
    MonteCarloOptions o;
    o.paths = std::uint64_t(1) << 20;
    o.max_scattering_events = 2;
    o.threads = 0;
    const MonteCarloEstimate mc = monte_carlo_radiance(p, ray, o);
    const Rgb single = reference_single_scattering(p, ray).radiance;
    for (int ch = 0; ch < 3; ++ch) {
      const double e = p.solar_irradiance[ch];
      const double mc2 = (mc.radiance[ch] - single[ch]) / e, se = mc.standard_error[ch] / e;
      std::printf("order 2, %g m, view %g, sun %g, az %g, channel %d: quadrature %.4e lut %.4e (%+.1f %%) mc %.4e +- %.1e\n",
                  c.altitude_m, c.view_deg, c.sun_deg, c.azimuth_deg, ch, quadrature[ch], lut[ch],
                  100.0 * (lut[ch] / quadrature[ch] - 1.0), mc2, se);
      EXPECT_NEAR(lut[ch], quadrature[ch], c.lut_tolerance * quadrature[ch]);
      EXPECT_NEAR(mc2, quadrature[ch], 3.0 * se + c.monte_carlo_tolerance * quadrature[ch]);
    }
  }
}
#endif

// The fast mode's order 1 light (the transfer's order 2 Psi and all that follows from it) on its
// grid, 16 + 8 zenith nodes x 8 azimuths with Mie's peak on 96, against 24 + 24 x 48: Psi over
// the transfer table measures p95 9.0e-3 (earth) and 2.3e-2 (mars), p99 2.3e-2 and 4.8e-2; the
// later orders' 8 + 8 x 6 grid 0.12 and 0.21 at p95. Relative to max(Psi, 1e-4 of the channel's
// brightest texel).
TEST(TransferTable, OrderOneLightConvergedOnItsGrid) {
  for (const char* name : {"earth", "mars"}) {
    AtmosphereParams p = preset(name);
    p.scene.multiple_scattering = MultipleScattering::none;
    const LutSet base = bake(p);
    const SunAngleTable fine = detail::bake_multiple_transfer(base, 32, 32, {}, {24, 24, 48});
    auto quantiles = [&](const SunAngleTable& t) {
      const int nq = t.quantities();
      const size_t count = t.texels().size() / (size_t(nq) * 3);
      double brightest[3] = {0.0, 0.0, 0.0};
      for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < 3; ++c) brightest[c] = std::max(brightest[c], double(fine.texels()[i * nq * 3 + c]));
      std::vector<double> errors;
      for (size_t i = 0; i < count; ++i) {
        double e = 0.0;
        for (int c = 0; c < 3; ++c) {
          const double a = fine.texels()[i * nq * 3 + c], b = t.texels()[i * nq * 3 + c];
          e = std::max(e, std::abs(b - a) / std::max(a, 1e-4 * brightest[c]));
        }
        errors.push_back(e);
      }
      std::sort(errors.begin(), errors.end());
      const double n = static_cast<double>(errors.size());
      return std::pair{errors[size_t(0.95 * n)], errors[size_t(0.99 * n)]};
    };
    const auto [p95, p99] = quantiles(detail::bake_multiple_transfer(base, 32, 32, {}));
    const auto [coarse_p95, coarse_p99] = quantiles(detail::bake_multiple_transfer(base, 32, 32, {}, {8, 8, 6}));
    std::printf("%s: transfer Psi against 24 + 24 x 48: p95 %.2e p99 %.2e (8 + 8 x 6: %.2e, %.2e)\n", name, p95, p99,
                coarse_p95, coarse_p99);
    const bool earth = std::string(name) == "earth";
    EXPECT_LE(p95, earth ? 0.0095 : 0.026) << name;
    EXPECT_LE(p99, earth ? 0.026 : 0.05) << name;
    EXPECT_GT(coarse_p95, 4.0 * p95) << name;
  }
}
