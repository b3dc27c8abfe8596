#pragma once
// The orders of scattering's density (internal header, bake_orders_of_scattering): the light of
// the order before arriving at a point from every direction, and J_n, that light scattered once
// more towards every view of the 4D table, over one (r, mu_s) at a time.
#include <optional>
#include <string>
#include <vector>

#include "bake_grid.h"
#include "phase_kernels.h"
#include "scattering_bake.h"

namespace atmolut::detail {

// The density's directions about each point: kDensityZenithSky zenith nodes above the horizon,
// kDensityZenithGround below, kDensityAzimuths azimuths (sphere_directions, not mirrored: the
// views' phase functions are not even in azimuth).
// The azimuths resolve the Mie forward peak of the light arriving at a point (mars's dust:
// g = 0.85, some 10 degrees wide) against the view's phase function. The sky's 12: from a point
// in the planet's shadow, the light of order 1 arrives in a ring about a degree thick just above
// the horizon towards the sun. The ground's 16: from a point in the shadow the light from just
// below the horizon comes from the lit air and ground near the terminator, as sharp in zenith.
inline constexpr int kDensityZenithSky = 12, kDensityZenithGround = 16;
void density_directions(double r, double bottom_radius, std::vector<Direction>& dirs);

// Order 1 as the orders above read it: the table `single`, except in the twilight band, where a
// 4D table cannot follow the light (radiance_along integrates it directly there too).
struct OrderOne {
  const Atmosphere& atmosphere;
  const ScatteringLut& single;
  int rayleigh_index, mie_index;  // the quantities in `single` (-1 where unmodelled)

  OrderOne(const Atmosphere& atmosphere_, const ScatteringLut& single_);
  // Phase-free, per component; and with the phase functions at nu.
  PhaseFreeSingle parts(double r, double mu, double mu_s, double nu, bool hits) const;
  Rgb light(double r, double mu, double mu_s, double nu, bool hits) const;
};

// The products of phase functions the density's peaked light is weighted by.
struct OrderKernels {
  PhaseProductKernel mie_mie, rayleigh_mie;
  // Order 3's: the view's phase function against order 2's Mie-by-Mie kernel.
  PhaseProductKernel mie_mie_mie, rayleigh_mie_mie;
  // Order 2 keeps the Mie single scattering's phase apart when the kernels converge (g up to
  // about 0.99): see the density.
  bool split_mie;

  explicit OrderKernels(const AtmosphereParams& p);
};

// The light of order n - 1 > 1 from `previous` (multiple, and for order 2's table multiple_mie
// times its kernel) at (r, mu, mu_s, nu).
Rgb previous_order_light(const AtmosphereParams& p, const ScatteringLut& previous, double r, double mu, double mu_s, double nu,
                         bool hits);

// The light of order n - 1 arriving at radius r from direction dir (looking along it), and,
// from below, the ground's reflection of the irradiance of order n - 2 (ground_e, by
// ground_mu_s). With mie_free (orders 2 and 3): order 2's Mie single scattering (order 3: order
// 2's Mie-by-Mie light) apart, without its phase function (kernel), in *mie_free; then the
// returned light holds the rest.
struct IncomingLight {
  int n;
  const OrderOne& one;
  const ScatteringLut& previous;  // L_{n-1} for n > 2
  const std::vector<Rgb>& ground_e;

  Rgb operator()(double r, double mu_s, const Direction& dir, Rgb* mie_free = nullptr) const;
};

// What every order's density shares: cos(m phi_k) on the density's azimuths and on the peaked
// light's, and at each radius of the table the Mie phase function between the directions'
// rings and the table's views there (MieAzimuthKernel; none without Mie).
struct DensityGrid {
  std::vector<double> cos_mk, cos_fine, sin_fine;
  std::vector<std::optional<MieAzimuthKernel>> mie_kernels;

  DensityGrid(const AtmosphereParams& p, const ScatteringDomain& domain, const ScatteringSizes& sizes, bool split_mie,
              const BakeOptions& options);
};

// Scattering density J_n over the 4D table's grid: the light of order n - 1 arriving from every
// direction (and, from below, the ground's reflection of the irradiance of order n - 2),
// scattered once more towards the view; per unit scattering coefficient, with keep_kernel_free
// order 2's Mie-by-Mie part apart in a second quantity (multiple_mie).
ScatteringLut bake_density(const Atmosphere& atmosphere, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                           const DensityGrid& grid, const OrderKernels& kernels, const IncomingLight& incoming,
                           bool keep_kernel_free, const BakeOptions& options, const std::string& stage);

}  // namespace atmolut::detail
