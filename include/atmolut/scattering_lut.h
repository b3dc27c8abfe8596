#pragma once
// The in-scatter tables: the 4D scattering table over (r, mu, mu_s, nu), stored as a 3D texture of
// stacked slices, and the small 2D tables over (r, mu_s) (sky irradiance, the multiple-scattering
// transfer of the fast mode). Values are for unit solar irradiance; the parametrizations are in
// parametrization.h (the one written specification the shaders follow).
#include <string>
#include <vector>

#include "atmolut/parametrization.h"

#include "atmolut/params.h"

namespace atmolut {

// What a 4D table holds, per texel and colour channel:
//   rayleigh, mie: single-scattered light of that component without its phase function (applied
//                  per pixel, so the Mie forward peak stays sharp);
//   multiple:      orders >= 2 (with ground-reflected light), angular dependence included, except:
//   multiple_mie:  order 2's Mie-by-Mie light without its kernel K(nu) = int P_mie(omega . v)
//                  P_mie(omega . s) d omega (mie_mie_kernel in lut_set.h), applied per pixel like
//                  the single-scattering phase functions: the order-2 aureole about the sun is
//                  too sharp for the table's sun and azimuth axes.
enum class ScatteringQuantity { rayleigh = 0, mie = 1, multiple = 2, multiple_mie = 3 };
// "rayleigh", "mie", "multiple", "multiple_mie": the EXR channel prefix.
const char* quantity_name(ScatteringQuantity q);

// The part of the shell and the suns a 4D table covers (docs/configuration.md, "scene"): radii [r_min, r_max]
// (equal: one altitude, a 3D table) and sun cosines down to mu_s_min.
struct ScatteringDomain {
  double bottom_radius = 0.0, top_radius = 0.0;
  double r_min = 0.0, r_max = 0.0;
  double mu_s_min = -0.2;
};

struct ScatteringSizes {
  int nu = 4, mu_s = 16, mu = 256, r = 64;
};

class ScatteringLut {
 public:
  ScatteringLut() = default;
  // texels: value index ((y * width + x) * quantities + q) * 3 + c, with x = nu_i * N_mu_s + mu_s_i
  // and y = r_i * N_mu + mu_i (docs/file-format.md, section 2). Throws Error if the sizes do not match.
  // normalized: texels hold light divided by ray_length_factor() of their ray, which lookup()
  // multiplies back (true for every radiance table; false for the bake's scattering-density
  // tables).
  ScatteringLut(ScatteringDomain domain, ScatteringSizes sizes, std::vector<ScatteringQuantity> quantities,
                std::vector<float> texels, bool normalized = true);

  const ScatteringDomain& domain() const { return domain_; }
  const ScatteringSizes& sizes() const { return sizes_; }
  const std::vector<ScatteringQuantity>& quantities() const { return quantities_; }
  const std::vector<float>& texels() const { return texels_; }
  // What a lookup blends: the log of each value, floored at 1e-12 of its channel's maximum, in
  // texels()'s order, then 4 floats of padding (the shaders' textures hold the same).
  const std::vector<float>& log_texels() const { return log_texels_; }
  int width() const { return sizes_.nu * sizes_.mu_s; }
  int height() const { return sizes_.r * sizes_.mu; }
  // Index of a quantity in the texel, or -1 when the table does not hold it.
  int quantity_index(ScatteringQuantity q) const;
  bool normalized() const { return normalized_; }

  // Every quantity at (r, mu, mu_s, nu), interpolated (parametrization.h); ray_hits_ground is
  // decided once by the caller and picks the half of the mu axis. out has quantities().size()
  // entries. Arguments outside the domain are clamped to its edge.
  //
  //
  // Two departures from a plain multilinear blend (parametrization.h, "atmolut-scattering-v1";
  // docs/parametrizations.md section 3): the texels are blended in log space, so that twilight
  // light, which falls exponentially as the sun sets, does not leak into the planet's shadow; and
  // the light is stored divided by ray_length_factor, because short rays (to the ground just
  // below, to the top just above) carry light in proportion to their length, which the r axis
  // does not resolve.
  void lookup(double r, double mu, double mu_s, double nu, bool ray_hits_ground, Rgb* out) const;
  // The same in two steps, for many lookups along one (r, mu) with different suns (the nodes of
  // a bake's rays): the r and mu parts (and the ray-length factor) are taken once.
  struct RayWeights {
    int r0 = 0, r1 = 0, mu0 = 0, mu1 = 0;
    float wr = 0.0f, wmu = 0.0f;
    double mu = 0.0;       // clamped to the half of the mu axis the ray uses
    double factor = 1.0;   // ray_length_factor, or 1 when the table is not normalized
  };
  RayWeights ray_weights(double r, double mu, bool ray_hits_ground) const;
  void lookup(const RayWeights& ray, double mu_s, double nu, Rgb* out) const;
  // Finer steps, for many lookups from one camera under one sun (LutSet::SkyPass): the radius's
  // part of ray_weights (its texels and weight, and the radius, clamped to the domain, and rho
  // the mu axis is taken at) and the sun's part of lookup (its mu_s texels and weight).
  // distance: the ray's length from at_radius.r to the boundary it reaches
  // (distance_to_nearest_boundary), where the caller has it (negative: taken here).
  struct RadiusWeights {
    double r = 0.0, rho = 0.0, mu_h = 0.0;  // mu_h: the horizon's cosine there
    int r0 = 0, r1 = 0;
    float wr = 0.0f;
  };
  RadiusWeights radius_weights(double r) const;
  RayWeights ray_weights(const RadiusWeights& at_radius, double mu, bool ray_hits_ground, double distance = -1.0) const;
  struct SunWeights {
    int i0 = 0, i1 = 0;
    float w = 0.0f;
  };
  SunWeights sun_weights(double mu_s) const;
  void lookup(const RayWeights& ray, const SunWeights& sun, double mu_s, double nu, Rgb* out) const;
  // The quantities' sum with a weight each (their phase functions at nu, say), in float like the
  // texels: one colour instead of one per quantity.
  Rgb lookup_weighted(const RayWeights& ray, const SunWeights& sun, double mu_s, double nu,
                      const float (&weights)[4]) const;
  // A 2D slice over (mu, nu) at one radius under one sun: the blend of the radius's and the sun's
  // texels (in log space, as lookup blends them) taken once, so that a lookup in it blends 4
  // texels instead of 16. What a sky pass from one camera needs (LutSet::SkyPass); its lookups
  // equal lookup_weighted's within float rounding (the same sums, in another order).
  struct Slice {
    std::vector<float> logs;  // (mu_i * nu texels + nu_i) * 3 per quantity, padded by 4
  };
  Slice slice(const RadiusWeights& at_radius, const SunWeights& sun) const;
  // ray's r texels are not read (the slice has blended them).
  Rgb lookup_weighted(const Slice& slice, const RayWeights& ray, double mu_s, double nu, const float (&weights)[4]) const;

 private:
  ScatteringDomain domain_;
  ScatteringSizes sizes_;
  std::vector<ScatteringQuantity> quantities_;
  std::vector<float> texels_;
  std::vector<float> log_texels_;  // log of each value floored at 1e-12 of its channel's maximum
  bool normalized_ = true;
  // The blended logs of the values (3 per quantity).
  void blend(const RayWeights& ray, const SunWeights& sun, double mu_s, double nu, float (&logs)[12]) const;
  ScatteringMuSAxis mu_s_axis_;  // its constants kept: a lookup would take two square roots and two divisions for them
  double rho_min_ = 0.0, rho_max_ = 0.0, shell_h_ = 0.0;  // rho at r_min and r_max, and H: square roots kept
};

// What a 2D table over (r, mu_s) holds.
enum class SunAngleTableKind {
  sky_irradiance,          // irradiance of the sky (all modelled orders) on a horizontal surface
  multiple_transfer,       // Psi_ms (Hillaire 2020), per unit scattering coefficient, and the light's shape
};
const char* table_kind_name(SunAngleTableKind kind);  // "irradiance", "multiple_transfer"

// The angular shape of the light of the orders at a point, which a multiple_transfer table may
// hold besides its mean Psi (the fast mode's last scattering takes the phase functions through
// it). In the frame of the local zenith z, the horizontal h towards the sun and y = z x h (the
// light is even in y), five more sphere means of the light L(w) over the directions w it comes
// from, each with a weight in [0, 1] so that they stay light (positive, and blended like it):
//   up <L (1 + w_z) / 2>, sunward <L (1 + w_h) / 2>, zz <L w_z^2>, hh <L w_h^2>,
//   zh <L (w_z + w_h)^2 / 2>.
// A table holding them has kTransferQuantities quantities: Psi, then these five.
inline constexpr int kTransferQuantities = 6;
// Each quantity's weight for light from a direction with components w_z and w_h (1 for Psi).
inline void transfer_weights(double w_z, double w_h, double (&weights)[kTransferQuantities]) {
  weights[0] = 1.0;
  weights[1] = 0.5 * (1.0 + w_z);
  weights[2] = 0.5 * (1.0 + w_h);
  weights[3] = w_z * w_z;
  weights[4] = w_h * w_h;
  weights[5] = 0.5 * (w_z + w_h) * (w_z + w_h);
}
// Their sphere means for light the same from every direction (the isotropic shape, all zero).
inline constexpr double kTransferIsotropicMeans[kTransferQuantities] = {1.0, 0.5, 0.5, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
inline constexpr const char* kTransferMomentNames[5] = {"transfer_up", "transfer_sunward", "transfer_zz",
                                                        "transfer_hh", "transfer_zh"};
// A transfer table may hold as many quantities again (kTransferQuantitiesWithPeak): the same six
// of order 1's Mie light alone, which is peaked about the sun, too sharply for an l <= 2 shape
// (mars's dust, g = 0.85: the l <= 2 sum of its phase scatters none of it sideways). The last
// Mie scattering takes that part through the Mie-by-Mie kernel instead (transfer_source).
inline constexpr int kTransferQuantitiesWithPeak = 2 * kTransferQuantities;
inline constexpr const char* kTransferPeakNames[kTransferQuantities] = {
    "transfer_mie", "transfer_mie_up", "transfer_mie_sunward", "transfer_mie_zz", "transfer_mie_hh", "transfer_mie_zh"};
// The shape relative to Psi, per channel c (index k * 3 + c): k = 0, 1 the first moment
// <L w> / Psi along z and h; k = 2, 3, 4 the traceless second moment <L w w^T> / Psi - I / 3 as
// zz, hh and zh (yy = -zz - hh). mie_peak: order 1's Mie light's part of Psi (0 where the
// table does not hold it), and peak_v that light's own shape, laid out as v.
struct LightShape {
  float v[15] = {};
  float mie_peak[3] = {};
  float peak_v[15] = {};
};

// RGB over (r, mu_s), width = mu_s texels, height = r texels (parametrization.h: rho-uniform in r
// over the whole shell, affine in mu_s over [mu_s_min, 1], texel-centre rule), blended in log
// space: twilight light falls by decades across a few texels. (The light's shape, when held, is
// blended linearly as ratios to Psi.)
class SunAngleTable {
 public:
  SunAngleTable() = default;
  // texels: (((r_i * mu_s_texels + mu_s_i) * quantities + q) * 3 + c). quantities is 1, or for
  // a multiple_transfer table kTransferQuantities (the light's shape) or
  // kTransferQuantitiesWithPeak (and order 1's Mie part). Throws Error if the sizes do not match.
  SunAngleTable(SunAngleTableKind kind, double bottom_radius, double top_radius, double mu_s_min, int mu_s_texels,
                int r_texels, std::vector<float> texels, int quantities = 1);

  SunAngleTableKind kind() const { return kind_; }
  double bottom_radius() const { return bottom_radius_; }
  double top_radius() const { return top_radius_; }
  double mu_s_min() const { return mu_s_min_; }
  int mu_s_texels() const { return mu_s_texels_; }
  int r_texels() const { return r_texels_; }
  const std::vector<float>& texels() const { return texels_; }
  int quantities() const { return quantities_; }
  bool has_shape() const { return quantities_ >= kTransferQuantities; }
  bool has_mie_peak() const { return quantities_ == kTransferQuantitiesWithPeak; }
  // What a lookup blends, blend_stride() floats per texel (4, 20 or 40; texel r_i * mu_s_texels
  // + mu_s_i): the light's floored logs (3 and one unused), then with a shape its 15 moments
  // (LightShape::v, and one unused), then with the Mie peak its part of Psi (3 and one unused)
  // and its 15 moments (and one unused). The shaders' array texture holds the same, a layer per
  // 4 floats.
  const std::vector<float>& blend_texels() const { return blend_texels_; }
  int blend_stride() const { return blend_stride_; }

  // Bilinear lookup (in log space) of the first quantity, clamped to the table's edges; but below
  // a multiple_transfer table's lowest sun the light falls on log-linearly at the slope of its
  // first two texels (never rising), as it does deeper into the planet's shadow.
  Rgb lookup(double r, double mu_s) const;
  // The same in two steps, for many lookups at one radius (the nodes of a bake's rays).
  struct RadiusWeights {
    int i0 = 0, i1 = 0;
    float w = 0.0f;
  };
  RadiusWeights radius_weights(double r) const;
  // With `shape`, also the light's shape there (all zero, isotropic, unless has_shape()): each
  // texel's ratios to its Psi, blended linearly (ratios are smooth where the light itself falls
  // by decades).
  Rgb lookup(const RadiusWeights& at_radius, double mu_s, LightShape* shape = nullptr) const;

 private:
  SunAngleTableKind kind_ = SunAngleTableKind::sky_irradiance;
  double bottom_radius_ = 0.0, top_radius_ = 0.0, mu_s_min_ = -1.0;
  SunAngleMuSAxis mu_s_axis_ = sun_angle_mu_s_axis(-1.0);
  int mu_s_texels_ = 0, r_texels_ = 0, quantities_ = 1;
  std::vector<float> texels_;
  // Per texel, what a lookup blends: the first quantity's log (floored at 1e-12 of its
  // channel's maximum), padded to 4 floats, then with a shape its LightShape's moments, padded
  // to 16, then with the Mie peak its ratio to Psi, padded to 4.
  std::vector<float> blend_texels_;
  int blend_stride_ = 4;
};

// What a bake modelled and what it cost, for the manifest.
struct BakeRecord {
  MultipleScattering multiple_scattering = MultipleScattering::none;
  int orders = 1;  // scattering orders in the tables (fast, iterated transfer: 0)
  double optical_depth_seconds = 0.0, single_seconds = 0.0, multiple_seconds = 0.0, irradiance_seconds = 0.0;
};

}  // namespace atmolut
