#pragma once
// The evaluation's integrals along a ray (internal header): what LutSet computes where its 4D
// table cannot answer (twilight, segments cut short), and the bakes reuse. Reads only an
// Atmosphere (the optical-depth table) and the tables passed in; never a bake.
#include <vector>

#include "atmolut/atmosphere.h"
#include "atmolut/scattering_lut.h"
#include "phase_kernels.h"
#include "quadrature.h"

namespace atmolut::detail {

// Gauss-Legendre points per monotone piece of a ray. Single scattering is cut at the shadow's
// edges and the closest approach, so each piece's integrand is smooth; 8 points per piece keep
// the quadrature well below the table's interpolation error (test_scattering).
constexpr int kRayNodes = 8;
const GaussLegendre& ray_rule();

// Scattering coefficient of the scattering components at these densities (per metre).
Rgb scattering_coefficient(const AtmosphereParams& params, const Columns& densities);

// Nodes over the whole ray with what does not depend on the sun: radius, scattering
// coefficient and transmittance back to the start.
struct CachedNode {
  double t, weight, r_t;
  Rgb scattering, to_start;
  Columns densities;
};
void cache_ray_nodes(const Atmosphere& atmosphere, double r, double mu, double d, bool hits, std::vector<CachedNode>& out);

// Phase-free single scattering of the whole segment [0, d] of the ray (r, mu), sun at mu_s, nu:
// beta_c * integral of rho_c T(camera, p) T(p, sun) over the lit part (point sun), unit solar
// irradiance. Transmittances come from the optical-depth table of `atmosphere`. share_at_kinks: fewer
// nodes across the ozone layer (add_graded_ray_nodes), for the bakes; the evaluation keeps the
// full rule (the direct twilight path sets the single-scattering maximum error).
struct PhaseFreeSingle {
  Rgb rayleigh{0.0}, mie{0.0};
};
// The light itself: each component times its phase function at nu.
Rgb with_phase_functions(const AtmosphereParams& params, const PhaseFreeSingle& single, double nu);
PhaseFreeSingle phase_free_single_scattering(const Atmosphere& atmosphere, double r, double mu, double mu_s, double nu, double d,
                                             bool ray_hits_ground, bool share_at_kinks = false);

// The twilight band's edge: ATMO_TWILIGHT_MU_S of the shaders (a test holds them equal).
constexpr double kTwilightMuS = 0.15;
// Whether the segment [0, d] of the ray passes within the twilight band: the sun's cosine below
// 0.15 at its start, end or closest approach (every point behind the terminator is inside).
// r_end: the radius at d where the caller knows it (a whole ray ends on the top or the ground;
// negative: taken here).
bool near_shadow(double r, double mu, double mu_s, double nu, double d, double r_end = -1.0);

// Where a segment's single scattering comes from: the 4D table answers a whole ray (to the top or
// the ground) outside the twilight band; a ray in the band, or a segment cut short, is integrated
// directly. The one place that decides it, for the evaluation and the bakes alike.
enum class SingleSource { table, direct_twilight, direct_segment };
// length: the segment's; full: the whole ray's (distance_to_nearest_boundary).
SingleSource single_source(double r, double mu, double mu_s, double nu, double length, double full,
                           bool ray_hits_ground, double bottom_radius, double top_radius);

// transfer_source's parts that depend on the point only (taken once per node of a bake's ray).
struct TransferPoint {
  Rgb sigma[2];                 // Rayleigh's and Mie's scattering coefficients there (0 where unmodelled)
  float gain1[2], gain2[2];     // 3 chi_1 and 15/2 chi_2 of each: the factors of the l = 1 and 2 terms
  float v_z, v_sin;             // the view's cosine to the zenith there, and its sine
};
TransferPoint transfer_point(const Atmosphere& atmosphere, const Columns& densities, double mu_v);
// The view's horizontal component towards the sun, v_h, and the square of the rest, v_y^2, in
// the point's frame: z up, h horizontal towards the sun (any horizontal where the sun is at the
// zenith or nadir: the light is symmetric about z there), y the rest. In float, like the table's
// texels.
void view_in_frame(float v_z, float v_sin, double mu_s, double nu, float& v_h, float& v_y2);
// Per channel, what Rayleigh (f[0]) and Mie (f[1]) scatter of light with `shape` towards the
// view (v_z, v_h, v_y2), per unit Psi and scattering coefficient: max(1 + gain1 m.v + gain2 v.T.v, 0).
// With without_peak, Mie's is that of the light less order 1's Mie light (shape.mie_peak of Psi,
// with its own shape shape.peak_v): the same sum of that light, times its part, comes off
// before the clamp.
void shape_factors(const float (&gain1)[2], const float (&gain2)[2], float v_z, float v_h, float v_y2,
                   const LightShape& shape, float (&f)[2][3], bool without_peak = false);
// transfer_source at a point whose parts are taken (transfer_point).
Rgb transfer_source_at(const TransferPoint& t, const Rgb& psi, const LightShape* shape, double mu_s, double nu,
                       Rgb* mie_peak);

// The light of the orders that a point scatters towards a view (the fast mode's last
// scattering, per unit solar irradiance and metre): sum over the scattering components of
// sigma_c Psi [1 + 3 chi1_c m.v + 15/2 chi2_c v.T.v], clamped at 0 per component, with m and T
// the light's shape (LightShape) and v the view in the frame (z, h, y) at the point: its
// harmonics up to l = 2 through each phase function (Funk-Hecke), exact for Rayleigh, whose
// phase has none above. Without a shape (nullptr), sigma_s Psi: isotropic (Hillaire 2020).
// The phase moments are atmosphere.phase_moments().
// With mie_peak and a shape holding order 1's Mie light (LightShape::mie_peak), that light's Mie
// scattering goes to *mie_peak instead, phase-free: to be multiplied by mie_mie_kernel(nu).
Rgb transfer_source(const Atmosphere& atmosphere, const Rgb& psi, const LightShape* shape, const Columns& densities, double mu_v,
                    double mu_s, double nu, Rgb* mie_peak = nullptr);

// Multiple scattering over [0, d] of a ray from the transfer table: the integral of T times
// transfer_source, unit solar irradiance.
Rgb integrate_multiple_transfer(const Atmosphere& atmosphere, const SunAngleTable& transfer, double r, double mu, double mu_s,
                                double nu, double d, bool ray_hits_ground);

// The weights of a 4D table's quantities for ScatteringLut::lookup_weighted: their phase
// functions at nu for its single scattering, its multiple scattering, or both (0 for the
// others). mie_mie: the kernel's table where the caller holds it (else looked up).
void quantity_weights(const AtmosphereParams& params, const ScatteringLut& table, double nu, bool single, bool multiple,
                      float (&weights)[4], const MieMieKernel* mie_mie = nullptr);
// Radiance of the 4D table for a view: phase functions applied, unit solar irradiance.
Rgb table_radiance(const AtmosphereParams& params, const ScatteringLut& table, double r, double mu, double mu_s,
                   double nu, bool ray_hits_ground);

}  // namespace atmolut::detail
