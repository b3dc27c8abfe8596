#pragma once
// The in-scatter bakers (internal header): single scattering into the 4D table, the fast mode's
// transfer table, the orders of scattering of the exact mode, and the sky irradiance.
#include <functional>
#include <vector>

#include "atmolut/atmosphere.h"
#include "atmolut/scattering_lut.h"
#include "evaluation.h"

namespace atmolut::detail {


// The lowest sun of a transfer table: twice as far below the horizon as the sun that sets for the
// top of the atmosphere (earth: 15.7 degrees, mu_s -0.27; mars -0.41; a shell as thick as the
// seed's: -1). Past that dip all of the shell is in the planet's shadow and the light of the
// orders falls by decades within it; below it the light falls on (SunAngleTable::lookup). The
// texels then lie close where twilight needs them (docs/parametrizations.md section 7).
double transfer_mu_s_min(const AtmosphereParams& params);

// Hillaire 2020's multiple-scattering transfer Psi_ms(r, mu_s): the sphere mean of the light that
// makes orders >= 2 (per unit scattering coefficient), over the whole shell and suns down to
// transfer_mu_s_min, with the light's shape (LightShape): order 1's light with its true phase
// functions and the ground's first reflection, the orders after it each gathered from the last
// across the table (scattered there through the last order's shape, as transfer_source does,
// with the ground's reflection of the last order's light) instead of Hillaire's L_2 / (1 - f_ms).
// Order 1's light is summed on zenith nodes above and below the horizon (crowded towards it)
// and azimuths, finer than the later orders' gather: the Mie peak times the light along each
// direction is sharp (TransferTable.OrderOneLightConvergedOnItsGrid bounds it against a finer
// grid; docs/accuracy.md section 8.2).
struct TransferGrid {
  int zenith_sky = 16, zenith_ground = 8, azimuths = 8;
};
SunAngleTable bake_multiple_transfer(const Atmosphere& atmosphere, int mu_s_texels, int r_texels, const BakeOptions& options,
                                     const TransferGrid& grid = {});


// Where the multiple-scattering quantity of a 4D bake comes from.
struct MultipleSource {
  const SunAngleTable* transfer = nullptr;  // fast: integrate transfer_source along the ray
  const ScatteringLut* table = nullptr;     // exact: resample this table's `multiple`
};

// The 4D table over `domain` at `sizes`: rayleigh and mie where modelled (unless !with_single),
// multiple (and multiple_mie) where a source is given.
ScatteringLut bake_scattering(const Atmosphere& atmosphere, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                              const MultipleSource& multiple, const BakeOptions& options, const char* stage,
                              bool with_single = true);

// Orders of scattering 2..: returns a table on `domain`/`sizes` holding rayleigh, mie and
// multiple (the sum of orders >= 2). orders = 0: until an order adds < 0.1 % of the total
// (at most 16; past those, the rest as geometric_tail_factor times the 16th). orders_done reports the highest order computed. transfer (if not null) receives
// the direction-averaged source of orders >= 2 per unit scattering coefficient over (r, mu_s),
// the exact counterpart of Hillaire's Psi_ms, on a table of transfer_mu_s x transfer_r texels.
ScatteringLut bake_orders_of_scattering(const Atmosphere& atmosphere, const ScatteringDomain& domain,
                                        const ScatteringSizes& sizes, int orders, const BakeOptions& options,
                                        int& orders_done, SunAngleTable* transfer = nullptr, int transfer_mu_s = 32,
                                        int transfer_r = 32);

// Sky irradiance on a horizontal surface over (r, mu_s) from the radiance of every upward
// direction (unit solar irradiance), or from a 4D table covering the shell.
using SkyRadiance = std::function<Rgb(double r, double mu, double mu_s, double nu)>;
SunAngleTable bake_sky_irradiance(const Atmosphere& atmosphere, const SkyRadiance& radiance, double mu_s_min, int mu_s_texels,
                                  int r_texels, const BakeOptions& options);
SunAngleTable bake_sky_irradiance(const Atmosphere& atmosphere, const ScatteringLut& table, double mu_s_min, int mu_s_texels,
                                  int r_texels, const BakeOptions& options);



// The Mie phase function between rings of directions and views, as azimuthal Fourier
// coefficients, for the orders of scattering's density. On a ring (zenith cosine mu_k) a light
// known at N uniform azimuths (phi = (k + 1/2) 2 pi / N) and even in azimuth (one sun in the
// x-z plane) is interpolated by L(phi) = sum_m a_m cos(m phi), m < N / 2. Against it the phase
// function integrates exactly (to the quadrature of C_m, converged for g up to 0.99):
//   integral over phi of P(omega . v) L(phi) = sum_m a_m C_m(mu_k, mu_v) cos(m phi_v),
//   C_m = integral over [0, 2 pi) of P(mu_k mu_v + sin_k sin_v cos delta) cos(m delta) d delta,
// where a sum over the N directions sees the Mie peak (mars's dust: some 10 degrees wide, less
// than 24 azimuths' 15 degrees at the horizon) only where it falls on one. C_m depends on the
// rings' and the views' mu, not on the sun: the bake takes it once per radius of its table, to
// m < azimuths / 2.
class MieAzimuthKernel {
 public:
  MieAzimuthKernel(const Component& mie, const std::vector<double>& ring_mu, const std::vector<double>& view_mu,
                   int azimuths);
  int harmonics() const { return harmonics_; }
  // C_0 .. C_{harmonics - 1} for view `view` (index into view_mu) and ring `ring`.
  const double* at(int view, int ring) const { return &c_[(size_t(view) * rings_ + ring) * harmonics_]; }

 private:
  int rings_, harmonics_;
  std::vector<double> c_;
};

// The rest of a series of orders past the last computed one, as a geometric series: the factor
// q / (1 - q) that multiplies the last order, q the ratio of the last two orders' light summed
// over a table (by then the transfer's leading eigenvalue; a single texel's ratio can exceed 1
// where light is still arriving), capped at 0.99.
double geometric_tail_factor(double last_sum, double before_sum);




}  // namespace atmolut::detail
