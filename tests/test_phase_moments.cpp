// The phase functions' Legendre moments that the fast mode's last scattering uses (unit tests).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <atmolut/lut_set.h>

using namespace atmolut;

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
