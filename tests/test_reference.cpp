// The reference integrators against closed forms, and their convergence.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/geometric.hpp>

#include <atmolut/reference.h>

#include "../lib/quadrature.h"

using namespace atmolut;

namespace {

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

AtmosphereParams uniform_shell() {
  // Scale height 1e300: exp(-h/H) is 1 to the last bit, a uniform shell.
  AtmosphereParams p = preset("earth");
  p.mie.reset();
  p.ozone.reset();
  p.rayleigh->density.scale_height = 1e300;
  return p;
}

}  // namespace

TEST(Quadrature, KronrodIsExactForPolynomialsOfDegree22) {
  double dummy = 0.0;
  auto norm = [](double v) { return std::abs(v); };
  for (int n : {0, 5, 13, 22}) {
    auto f = [n](double x) { return std::pow(x, n); };
    const auto panel = detail::kronrod_panel<double>(f, 0.0, 1.0, norm, dummy);
    EXPECT_NEAR(panel.value, 1.0 / (n + 1), 1e-15) << n;
    if (n <= 13) {
      EXPECT_LT(panel.error, 1e-15) << n;  // the embedded Gauss 7 is exact too
    }
  }
  const detail::GaussLegendre gl(10);
  double sum = 0.0;
  for (int i = 0; i < 10; ++i) sum += gl.weights[i] * std::pow(gl.nodes[i], 18);
  EXPECT_NEAR(sum, 2.0 / 19.0, 1e-15);
}

TEST(Reference, VerticalExponentialLayerIsAnalytic) {
  for (const char* name : {"earth", "mars"}) {
    const AtmosphereParams p = preset(name);
    const Columns c = reference_columns(p, p.bottom_radius, 1.0, p.thickness());
    for (ComponentId id : {ComponentId::rayleigh, ComponentId::mie}) {
      const double H = p.component(id)->density.scale_height;
      EXPECT_LT(rel(c[id], H * -std::expm1(-p.thickness() / H)), 1e-9) << name;
    }
  }
  // A scale height of 1 m and one larger than the shell.
  for (double H : {1.0, 1e6}) {
    AtmosphereParams p = preset("earth");
    p.rayleigh->density.scale_height = H;
    const Columns c = reference_columns(p, p.bottom_radius, 1.0, p.thickness());
    EXPECT_LT(rel(c[ComponentId::rayleigh], H * -std::expm1(-p.thickness() / H)), 1e-9) << H;
  }
}

TEST(Reference, VerticalOzoneTentIsHalfItsWidth) {
  const AtmosphereParams p = preset("earth");
  const Columns c = reference_columns(p, p.bottom_radius, 1.0, p.thickness());
  EXPECT_LT(rel(c[ComponentId::ozone], 0.5 * p.ozone->density.width), 1e-9);
  // From inside the layer (at 25 km, its peak) upwards: the upper half, w/4.
  const Columns upper = reference_columns(p, p.bottom_radius + 25e3, 1.0, p.thickness() - 25e3);
  EXPECT_LT(rel(upper[ComponentId::ozone], 0.25 * p.ozone->density.width), 1e-9);
}

TEST(Reference, SeedDensityIsAnalytic) {
  // Integral of exp(-f x)(1 - x) over x in [0, 1] times the thickness.
  const AtmosphereParams p = preset("seed");
  const double f = 4.0;
  const double exact = p.thickness() * ((1.0 - std::exp(-f)) / f - (1.0 - (1.0 + f) * std::exp(-f)) / (f * f));
  const Columns c = reference_columns(p, p.bottom_radius, 1.0, p.thickness());
  EXPECT_LT(rel(c[ComponentId::rayleigh], exact), 1e-9);
}

TEST(Reference, ChordThroughUniformShell) {
  const AtmosphereParams p = uniform_shell();
  const double Rg = p.bottom_radius, Rt = p.top_radius;
  for (double b : {0.0, 5e6, Rg - 1.0, Rg + 1.0, 6.4e6, Rt - 10.0}) {
    const double z = 2.0 * Rt;
    const glm::dvec3 d = glm::normalize(glm::dvec3(b, 0.0, -std::sqrt(z * z - b * b)));
    const AirSegment s = clip_to_atmosphere(ViewRay{glm::dvec3(0, 0, z), d, glm::dvec3(0, 0, 1), -1.0}, glm::dvec3(0.0), Rg, Rt);
    ASSERT_TRUE(s.in_air);
    const double chord = b < Rg ? std::sqrt(Rt * Rt - b * b) - std::sqrt(Rg * Rg - b * b) : 2.0 * std::sqrt(Rt * Rt - b * b);
    const Columns c = reference_columns(p, s.r, s.mu, s.length);
    EXPECT_LT(rel(c[ComponentId::rayleigh], chord), 1e-9) << b;
  }
}

TEST(Reference, HalvingTheStepChangesLessThanTheTolerance) {
  const AtmosphereParams p = preset("earth");
  const ReferenceOptions base{1e-10, 1}, halved{1e-10, 2}, tighter{1e-12, 1};
  for (double mu : {1.0, 0.2, 0.01, -0.01, -0.1, -0.5}) {
    for (double alt : {0.0, 1500.0, 30e3}) {
      const double r = p.bottom_radius + alt;
      const bool g = ray_intersects_ground(r, mu, p.bottom_radius);
      const double d = distance_to_nearest_boundary(r, mu, p.bottom_radius, p.top_radius, g);
      const Columns a = reference_columns(p, r, mu, d, base), b = reference_columns(p, r, mu, d, halved),
                    c = reference_columns(p, r, mu, d, tighter);
      for (int k = 0; k < 3; ++k) {
        EXPECT_LE(std::abs(a.m[k] - b.m[k]), 1e-10 * a.m[k] + 1e-12) << mu << " " << alt;
        EXPECT_LE(std::abs(a.m[k] - c.m[k]), 1e-10 * a.m[k] + 1e-12) << mu << " " << alt;
      }
    }
  }
  // Single scattering, tolerance 1e-9 relative on the radiance (outer integral at 10 x rel_tol).
  for (double sun_deg : {30.0, 89.0, 95.0}) {
    const ViewRay ray = view_ray_from_angles(p.bottom_radius, 500.0, 1.5, sun_deg * 3.14159265358979 / 180.0, 0.7, -1.0);
    const RadianceTransmittance a = reference_single_scattering(p, ray, base);
    const RadianceTransmittance b = reference_single_scattering(p, ray, halved);
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(a.radiance[k] - b.radiance[k]), 1e-9 * a.radiance[k] + 1e-15) << sun_deg;
  }
}

TEST(Reference, SingleScatteringOfAThinUniformSlabIsAnalytic) {
  // Optically thin limit: a vertical ray up from the ground through a uniform shell with
  // extinction so small that transmittance is 1 - O(1e-9): L = E beta P(nu) thickness.
  AtmosphereParams p = uniform_shell();
  p.rayleigh->scattering = Rgb(1e-14);
  const ViewRay ray{glm::dvec3(0, 0, p.bottom_radius), glm::dvec3(0, 0, 1), glm::dvec3(0, 0, 1), -1.0};
  const RadianceTransmittance r = reference_single_scattering(p, ray);
  const double expected = 1e-14 * rayleigh_phase(1.0) * p.thickness();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.radiance[c] / p.solar_irradiance[c], expected, 1e-8 * expected);
}

TEST(Reference, SunDiskAverage) {
  const AtmosphereParams p = preset("earth");
  // Sun high: the average equals the centre's transmittance to second order in the radius.
  const Rgb centre = reference_transmittance_to_point_sun(p, p.bottom_radius, 0.8);
  const Rgb disk = reference_transmittance_to_sun(p, p.bottom_radius, 0.8);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(disk[c], centre[c], 1e-4 * centre[c]);
  // Sun centred on the ground's horizon: half the disk is hidden.
  AtmosphereParams vacuum = p;
  vacuum.rayleigh.reset();
  vacuum.mie.reset();
  vacuum.ozone.reset();
  const Rgb half = reference_transmittance_to_sun(vacuum, p.bottom_radius, 0.0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(half[c], 0.5, 1e-12);
  const Rgb set = reference_transmittance_to_sun(vacuum, p.bottom_radius, -0.01);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(set[c], 0.0);
}
