#include "atmolut/lut_set.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <numbers>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "fast_exp.h"
#include "half_float.h"
#include "scattering_bake.h"
#include "quadrature.h"
#include "sun_disk.h"

namespace atmolut {

LutSet::LutSet(AtmosphereParams params, OpticalDepthLut optical_depth, InScatterTables tables)
    : params_(std::move(params)), optical_depth_(std::move(optical_depth)), extinction_(params_), tables_(std::move(tables)) {
  // The orders live in one table: the evaluation adds the multiple table's to the scattering
  // table's radiance, so orders in both would be counted twice.
  if (tables_.multiple && tables_.scattering &&
      (tables_.scattering->quantity_index(ScatteringQuantity::multiple) >= 0 ||
       tables_.scattering->quantity_index(ScatteringQuantity::multiple_mie) >= 0))
    throw Error("LUT set: multiple scattering both in the scattering table and in the multiple table");
  for (int i = 0; i < kComponentCount; ++i)
    for (int c = 0; c < 3; ++c) extinction_lanes_[i][c] = static_cast<float>(extinction_.per_component[i][c]);
  const std::vector<ComponentId>& channels = optical_depth_.channels();
  for (size_t k = 0; k < channels.size(); ++k)
    std::memcpy(channel_extinction_lanes_[k], extinction_lanes_[static_cast<int>(channels[k])], sizeof channel_extinction_lanes_[k]);
  if (params_.rayleigh) phase_moments_[int(ComponentId::rayleigh)] = atmolut::phase_moments(*params_.rayleigh);
  if (params_.mie) phase_moments_[int(ComponentId::mie)] = atmolut::phase_moments(*params_.mie);
  for (const auto* t : {&tables_.scattering, &tables_.multiple})
    if (*t && (*t)->quantity_index(ScatteringQuantity::multiple_mie) >= 0) {
      if (!params_.mie) throw Error("LUT set: a table holds multiple_mie but the atmosphere has no Mie component");
      mie_mie_ = &detail::mie_mie_kernel_table(*params_.mie);
    }
}

namespace {
// exp(-optical depth), the depth capped at 1e4 (exp4 gives 0 from 87 on anyway).
Rgb transmittance_of_depth(const detail::Float4& tau) {
  const detail::Float4 t = detail::exp4(detail::Float4{} - detail::min4(tau, detail::Float4{1e4f, 1e4f, 1e4f, 1e4f}));
  return Rgb(t[0], t[1], t[2]);
}
}  // namespace

Rgb LutSet::transmittance_of(const Columns& columns) const {
  // Optical depth sum_c extinction_c max(column_c, 0) in float, like the texels the columns come
  // from. Each column is clamped to [0, 1e30] before its conversion (a finite double past float's
  // range would be undefined behaviour).
  detail::Float4 tau{};
  for (int i = 0; i < kComponentCount; ++i) {
    detail::Float4 e;
    std::memcpy(&e, extinction_lanes_[i], sizeof e);
    tau += static_cast<float>(std::clamp(columns.m[i], 0.0, 1e30)) * e;
  }
  return transmittance_of_depth(tau);
}

Rgb LutSet::transmittance_to_top_at_distance(const OpticalDepthLut::RadiusRow& row, double d) const {
  // transmittance_of's sum, channel by channel (the others add 0 there), in the same order.
  float columns[4];
  optical_depth_.channel_columns_to_top_at_distance(row, d, columns);
  detail::Float4 tau{};
  for (size_t k = 0; k < optical_depth_.channels().size(); ++k) {
    detail::Float4 e;
    std::memcpy(&e, channel_extinction_lanes_[k], sizeof e);
    tau += std::min(columns[k], 1e30f) * e;
  }
  return transmittance_of_depth(tau);
}

Rgb LutSet::transmittance_to_top(double r, double mu) const {
  return transmittance_of(optical_depth_.column_to_top(r, mu));
}

Rgb LutSet::transmittance_along(double r, double mu, double d, bool ray_hits_ground) const {
  return transmittance_of(optical_depth_.column_along(r, mu, d, ray_hits_ground));
}

Rgb LutSet::transmittance_to_point_sun(double r, double mu_s) const {
  r = clamp_radius(r, params_.bottom_radius, params_.top_radius);
  if (ray_intersects_ground(r, mu_s, params_.bottom_radius)) return Rgb(0.0);
  return transmittance_to_top(r, mu_s);
}

Rgb LutSet::transmittance_to_sun(double r, double mu_s) const {
  // Eight chords: across a disk cut by the horizon the transmittance spans decades; 4 chords
  // missed the converged average by 5 %, 8 by 0.05 % (test_lut.cpp, sun-disk test).
  static const detail::GaussLegendre rule(8);
  r = clamp_radius(r, params_.bottom_radius, params_.top_radius);
  return detail::sun_disk_average<Rgb>(r, mu_s, params_.bottom_radius, params_.sun_angular_radius, rule,
                                       [&](double mu) { return transmittance_to_top(r, mu); });
}

bool LutSet::in_scattering_domain(double r, double mu_s) const {
  if (!tables_.scattering) return false;
  const ScatteringDomain& d = tables_.scattering->domain();
  const double tol = 1e-9 * params_.top_radius;
  return r >= d.r_min - tol && r <= d.r_max + tol && mu_s >= d.mu_s_min - 1e-12;
}

void LutSet::quantity_weights(const ScatteringLut& table, double nu, bool single, bool multiple,
                              float (&weights)[4]) const {
  detail::quantity_weights(params_, table, nu, single, multiple, weights, mie_mie_);
}

namespace {
// A table's ray weights at its radius weights `at` for a ray from r of length `distance`: the
// length is passed on where the table covers r (a camera outside its radii is looked up at the
// nearest one it covers, where the ray's length differs).
ScatteringLut::RayWeights table_ray(const ScatteringLut& table, const ScatteringLut::RadiusWeights& at, double r,
                                    double mu, bool ray_hits_ground, double distance) {
  return table.ray_weights(at, mu, ray_hits_ground, at.r == r ? distance : -1.0);
}
ScatteringLut::RayWeights table_ray(const ScatteringLut& table, double r, double mu, bool ray_hits_ground, double distance) {
  return table_ray(table, table.radius_weights(r), r, mu, ray_hits_ground, distance);
}
}  // namespace

Rgb LutSet::table_multiple(double r, double mu, double mu_s, double nu, bool ray_hits_ground, double distance) const {
  const std::optional<ScatteringLut>& table = tables_.multiple ? tables_.multiple : tables_.scattering;
  if (!table) return Rgb(0.0);
  float w[4];
  quantity_weights(*table, nu, false, true, w);
  return table->lookup_weighted(table_ray(*table, r, mu, ray_hits_ground, distance), table->sun_weights(mu_s), mu_s, nu, w);
}

Rgb LutSet::table_radiance(double r, double mu, double mu_s, double nu, bool ray_hits_ground, bool include_multiple,
                           double distance) const {
  if (!tables_.scattering) return Rgb(0.0);
  const ScatteringLut& table = *tables_.scattering;
  // Order 1 alone from a fast table is its single-scattering quantities (no subtraction).
  float w[4];
  quantity_weights(table, nu, true, include_multiple, w);
  Rgb out = table.lookup_weighted(table_ray(table, r, mu, ray_hits_ground, distance), table.sun_weights(mu_s), mu_s, nu, w);
  if (include_multiple && tables_.multiple) out += table_multiple(r, mu, mu_s, nu, ray_hits_ground, distance);
  return out;
}

namespace {

// In-scattered light (unit solar irradiance) over [0, d] of a ray by direct integration of its
// sources: single scattering exactly (lit pieces only), multiple scattering from the transfer
// table (detail::transfer_source), or none.
Rgb integrate_single(const LutSet& luts, double r, double mu, double mu_s, double nu, double d, bool hits) {
  return detail::with_phase_functions(luts.params(), detail::phase_free_single_scattering(luts, r, mu, mu_s, nu, d, hits), nu);
}

Rgb integrate_sources(const LutSet& luts, double r, double mu, double mu_s, double nu, double d, bool hits) {
  Rgb out = integrate_single(luts, r, mu, mu_s, nu, d, hits);
  if (luts.multiple_transfer()) out += detail::integrate_multiple_transfer(luts, *luts.multiple_transfer(), r, mu, mu_s, nu, d, hits);
  return out;
}

}  // namespace

bool LutSet::uses_direct_single(const AirSegment& seg) const {
  if (!seg.in_air) return false;
  const double R_g = params_.bottom_radius, R_t = params_.top_radius;
  const double r = clamp_radius(seg.r, R_g, R_t);
  const double full = distance_to_nearest_boundary(r, seg.mu, R_g, R_t, seg.ray_hits_ground);
  if (seg.length < full * (1.0 - 1e-9)) return true;
  return detail::near_shadow(r, seg.mu, seg.mu_s, seg.nu, full, seg.ray_hits_ground ? R_g : R_t);
}

RadianceTransmittance LutSet::radiance_along(const AirSegment& seg, bool include_multiple) const {
  RadianceTransmittance out;
  if (!seg.in_air || !(seg.length > 0.0)) return out;
  const double R_g = params_.bottom_radius, R_t = params_.top_radius;
  const double r = clamp_radius(seg.r, R_g, R_t);
  const double full = distance_to_nearest_boundary(r, seg.mu, R_g, R_t, seg.ray_hits_ground);
  const double d = std::min(seg.length, full);
  // A whole ray to the top is one lookup (at its length, which spares the lookup a square root);
  // any other segment is the difference of two.
  out.transmittance =
      d >= full && !seg.ray_hits_ground
          ? transmittance_to_top_at_distance(optical_depth_.radius_row(r), full)
          : transmittance_along(r, seg.mu, d, seg.ray_hits_ground);
  if (!tables_.scattering) return out;
  if (d >= full * (1.0 - 1e-9)) {
    // (A whole ray ends on the ground or the top: its end radius is known.)
    if (detail::near_shadow(r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground ? R_g : R_t)) {
      // Twilight: the table's single scattering is replaced by a direct integration.
      Rgb l = integrate_single(*this, r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground);
      if (include_multiple) l += table_multiple(r, seg.mu, seg.mu_s, seg.nu, seg.ray_hits_ground, full);
      out.radiance = l * params_.solar_irradiance;
      return out;
    }
    out.radiance =
        table_radiance(r, seg.mu, seg.mu_s, seg.nu, seg.ray_hits_ground, include_multiple, full) * params_.solar_irradiance;
    return out;
  }
  // Aerial perspective: the sources integrated along the segment. The difference of two table
  // lookups, S(x) - T(x, x0) S(x0), cancels near the horizon and on short segments (a white
  // stripe, negative light: Bruneton issue #26); the integration costs ~20 transmittance
  // lookups but is never negative and continuous across the horizon.
  out.radiance = (include_multiple ? integrate_sources(*this, r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground)
                                   : integrate_single(*this, r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground)) *
                 params_.solar_irradiance;
  return out;
}

RadianceTransmittance LutSet::sky(const ViewRay& ray, const glm::dvec3& planet_center, bool include_multiple) const {
  return radiance_along(clip_to_atmosphere(ray, planet_center, params_.bottom_radius, params_.top_radius),
                        include_multiple);
}

LutSet::SkyPass::SkyPass(const LutSet& luts, const glm::dvec3& camera, const glm::dvec3& sun_direction,
                         const glm::dvec3& planet_center)
    : luts_(&luts), camera_(camera), sun_given_(sun_direction), sun_(glm::normalize(sun_direction)), center_(planet_center) {
  // The camera's and the sun's parts of clip_to_atmosphere and radiance_along, in their order.
  const double R_g = luts.params_.bottom_radius, R_t = luts.params_.top_radius;
  p_ = camera - planet_center;
  r_ = glm::length(p_);
  stand_on_ground(p_, r_, R_g);
  inside_ = r_ <= R_t;
  if (!inside_) return;
  mu_s_ = clamp_cosine(glm::dot(p_, sun_) / r_);
  row_ = luts.optical_depth_.radius_row(r_);
  if (const auto& t = luts.tables_.scattering) {
    scattering_r_ = t->radius_weights(r_);
    scattering_slice_ = t->slice(scattering_r_, t->sun_weights(mu_s_));
  }
  if (const auto& t = luts.tables_.multiple) {
    multiple_r_ = t->radius_weights(r_);
    multiple_slice_ = t->slice(multiple_r_, t->sun_weights(mu_s_));
  }
}

RadianceTransmittance LutSet::SkyPass::radiance(const glm::dvec3& direction, bool include_multiple) const {
  const LutSet& luts = *luts_;
  if (!inside_) return luts.sky(ViewRay{camera_, direction, sun_given_, -1.0}, center_, include_multiple);
  const double R_g = luts.params_.bottom_radius, R_t = luts.params_.top_radius;
  const AirSegment seg = whole_ray_from(p_, r_, glm::normalize(direction), sun_, R_g, R_t);
  // What the table cannot answer (no air, twilight, no table) takes radiance_along's own path.
  if (!seg.in_air || !luts.tables_.scattering ||
      detail::near_shadow(r_, seg.mu, seg.mu_s, seg.nu, seg.length, seg.ray_hits_ground ? R_g : R_t))
    return luts.radiance_along(seg, include_multiple);
  RadianceTransmittance out;
  out.transmittance = seg.ray_hits_ground
                          ? luts.transmittance_along(r_, seg.mu, seg.length, true)
                          : luts.transmittance_to_top_at_distance(row_, seg.length);
  const ScatteringLut& table = *luts.tables_.scattering;
  float w[4];
  luts.quantity_weights(table, seg.nu, true, include_multiple, w);
  Rgb l = table.lookup_weighted(scattering_slice_, table_ray(table, scattering_r_, r_, seg.mu, seg.ray_hits_ground, seg.length),
                                seg.mu_s, seg.nu, w);
  if (include_multiple && luts.tables_.multiple) {
    const ScatteringLut& m = *luts.tables_.multiple;
    luts.quantity_weights(m, seg.nu, false, true, w);
    l += m.lookup_weighted(multiple_slice_, table_ray(m, multiple_r_, r_, seg.mu, seg.ray_hits_ground, seg.length),
                           seg.mu_s, seg.nu, w);
  }
  out.radiance = l * luts.params_.solar_irradiance;
  return out;
}

Rgb LutSet::sun_irradiance(double r, double mu_s) const {
  // Average of max(cos, 0) over the disk (Bruneton 2017's smooth form): 0 below -alpha, mu_s above alpha.
  const double alpha = params_.sun_angular_radius;
  const double cos_factor = mu_s < -alpha ? 0.0 : (mu_s > alpha ? mu_s : (mu_s + alpha) * (mu_s + alpha) / (4.0 * alpha));
  return params_.solar_irradiance * transmittance_to_sun(r, mu_s) * cos_factor;
}

Rgb LutSet::sky_irradiance(double r, double mu_s) const {
  if (!tables_.irradiance) return Rgb(0.0);
  return params_.solar_irradiance * tables_.irradiance->lookup(r, mu_s);
}

namespace {

// The full-shell grid the orders of scattering run on (exact), or that the irradiance is taken
// from (fast, none: it needs little). test_multiple measures what it costs and buys. The orders'
// sun axis has 64 texels: each order's ray integral reads the last one's density along the ray,
// where in twilight the sun's cosine sweeps across texels over which the light falls by
// decades; with 32, earth's 72 Monte Carlo views measured p95 1.3 %, max 2.8 %, with 64 0.85 %
// and 1.7 % (mars 4.1 and 4.8 %, 2.1 and 7.0 %), measured before the density's azimuthal
// series. The stored table (kMultipleTableGrid) keeps the 64: at 32 its own interpolation,
// against the same orders stored on 128 x 256 (mu_s x mu), measured p95 0.65 %, p99 1.2 %, max
// 2.4 % of the sky on 6000 mars views (a third in the horizon band, a third in twilight), at 64
// 0.14 %, 0.34 % and 0.97 % (48: 0.23 %, 0.53 %, 1.2 %); order 2 of a mars ground view 3 degrees
// above the horizon, sun 30 degrees, was 1.2 % lower at 32 than at 64. 64 view texels instead of 128 (the same bytes) measured p99
// 3.2 %, max 9.4 % there: the horizon band needs them.
constexpr ScatteringSizes kOrdersGrid{8, 64, 128, 32};
constexpr ScatteringSizes kMultipleTableGrid{8, 64, 128, 32};
constexpr ScatteringSizes kIrradianceGrid{8, 16, 64, 16};
constexpr int kTransferMuS = 32, kTransferR = 32;

// Never more than 4 times finer than the stored table along an axis (small test bakes stay small).
ScatteringSizes aux_grid_sizes(const ScatteringSizes& grid, const LutSizes& ls) {
  return {std::min(grid.nu, 4 * ls.scattering_nu), std::min(grid.mu_s, 4 * ls.scattering_mu_s),
          std::min(grid.mu, 4 * ls.scattering_mu), std::min(grid.r, std::max(4 * ls.scattering_r, 2))};
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ScatteringSizes multiple_table_sizes(const AtmosphereParams& params, bool one_altitude) {
  ScatteringSizes s = aux_grid_sizes(kMultipleTableGrid, params.luts);
  if (one_altitude) s.r = 1;
  return s;
}

LutSet bake(const AtmosphereParams& params, const BakeOptions& options) {
  validate(params);
  using clock = std::chrono::steady_clock;
  InScatterTables tables;
  auto t0 = clock::now();
  OpticalDepthLut od = bake_optical_depth_lut(params, options);
  tables.record.optical_depth_seconds = seconds_since(t0);
  const LutSet base(params, od);
  if (!params.rayleigh && !params.mie) return LutSet(params, std::move(od), std::move(tables));

  const double R_g = params.bottom_radius, R_t = params.top_radius, thickness = params.thickness();
  const SceneNeeds& scene = params.scene;
  // The stored 4D table covers the declared cameras and suns only.
  ScatteringDomain fine;
  fine.bottom_radius = R_g;
  fine.top_radius = R_t;
  fine.r_min = R_g + std::clamp(scene.camera_altitude_min_m, 0.0, thickness);
  fine.r_max = R_g + std::clamp(scene.camera_altitude_max_m, 0.0, thickness);
  fine.mu_s_min = std::cos(scene.max_sun_zenith_deg * std::numbers::pi / 180.0);
  ScatteringSizes fine_sizes{params.luts.scattering_nu, params.luts.scattering_mu_s, params.luts.scattering_mu,
                             fine.r_min == fine.r_max ? 1 : params.luts.scattering_r};
  // What other tables need stays whole: the whole shell, and suns down to the lowest one seen
  // anywhere a ray from a declared camera can reach (2 acos(R_g / R_t) further round the planet).
  ScatteringDomain aux = fine;
  aux.r_min = R_g;
  aux.r_max = R_t;
  const double reach_deg = 2.0 * std::acos(R_g / R_t) * 180.0 / std::numbers::pi;
  aux.mu_s_min = std::cos(std::min(180.0, scene.max_sun_zenith_deg + reach_deg) * std::numbers::pi / 180.0);
  // Coarser than the stored table (multiple scattering is smooth), and never more than 4 times
  // finer than it along an axis (small test bakes stay small).
  const ScatteringSizes aux_sizes =
      aux_grid_sizes(scene.multiple_scattering == MultipleScattering::exact ? kOrdersGrid : kIrradianceGrid, params.luts);
  const int transfer_mu_s = std::min(kTransferMuS, 2 * params.luts.scattering_mu_s);
  const int transfer_r = std::min(kTransferR, 2 * params.luts.scattering_r);

  std::optional<ScatteringLut> aux_table;
  t0 = clock::now();
  switch (scene.multiple_scattering) {
    case MultipleScattering::none:
      tables.record.multiple_scattering = "none";
      tables.record.orders = 1;
      break;
    case MultipleScattering::fast:
      tables.record.multiple_scattering = "fast";
      tables.record.orders = 0;
      tables.multiple_transfer = detail::bake_multiple_transfer(base, transfer_mu_s, transfer_r, options);
      break;
    case MultipleScattering::exact: {
      tables.record.multiple_scattering = "exact";
      int done = 1;
      SunAngleTable transfer;
      aux_table = detail::bake_orders_of_scattering(base, aux, aux_sizes, scene.orders, options, done, &transfer,
                                                    transfer_mu_s, transfer_r);
      tables.multiple_transfer = std::move(transfer);
      tables.record.orders = done;
      break;
    }
  }
  if (aux_table) {
    // The orders resampled onto the declared cameras and suns at multiple_table_sizes: folded
    // into the scattering table's 4 nu x 16 mu_s texels, the twilight (where the light of the
    // orders falls by decades over a few degrees of sun) lost up to 5.5 % on earth's 72 Monte
    // Carlo views; at 8 x 32, 2.8 % (orders on 32 mu_s texels; 1.7 % on 64).
    detail::MultipleSource orders;
    orders.table = &*aux_table;
    tables.multiple = detail::bake_scattering(base, fine, multiple_table_sizes(params, fine.r_min == fine.r_max), orders,
                                              options, "multiple scattering", false);
  }
  tables.record.multiple_seconds = seconds_since(t0);
  t0 = clock::now();
  detail::MultipleSource source;
  if (!aux_table && tables.multiple_transfer) source.transfer = &*tables.multiple_transfer;
  tables.scattering = detail::bake_scattering(base, fine, fine_sizes, source, options, "scattering");
  tables.record.single_seconds = seconds_since(t0);
  t0 = clock::now();
  if (fine.r_min == R_g && fine.r_max == R_t) {
    // The sky as the evaluation sees it (the 4D table, and twilight integrated directly).
    const LutSet partial(params, od, tables);
    tables.irradiance = detail::bake_sky_irradiance(
        base,
        [&](double r, double mu, double mu_s, double nu) {
          AirSegment seg;
          seg.in_air = true;
          seg.r = r;
          seg.mu = mu;
          seg.mu_s = mu_s;
          seg.nu = nu;
          seg.length = distance_to_top_boundary(r, mu, R_t);
          return partial.radiance_along(seg).radiance / params.solar_irradiance;
        },
        aux.mu_s_min, params.luts.irradiance_mu_s, params.luts.irradiance_r, options);
  } else {
    // The stored table covers only the declared cameras: the irradiance of the whole shell comes
    // from a coarse full-shell table.
    if (!aux_table) aux_table = detail::bake_scattering(base, aux, aux_sizes, source, options, "scattering (irradiance grid)");
    tables.irradiance = detail::bake_sky_irradiance(base, *aux_table, aux.mu_s_min, params.luts.irradiance_mu_s,
                                                    params.luts.irradiance_r, options);
  }
  tables.record.irradiance_seconds = seconds_since(t0);
  if (params.luts.format == StorageFormat::float16) {
    // Rounded here exactly as the file will hold them (power-of-two scale per quantity), so a
    // set in memory and the same set loaded back evaluate identically.
    std::vector<double> scales;
    for (std::optional<ScatteringLut>* t : {&tables.scattering, &tables.multiple}) {
      if (!*t) continue;
      std::vector<float> texels = (*t)->texels();
      detail::round_quantities_to_half(texels, int((*t)->quantities().size()), scales);
      **t = ScatteringLut((*t)->domain(), (*t)->sizes(), (*t)->quantities(), std::move(texels));
    }
    for (std::optional<SunAngleTable>* t : {&tables.irradiance, &tables.multiple_transfer}) {
      if (!*t) continue;
      std::vector<float> v = (*t)->texels();
      detail::round_quantities_to_half(v, (*t)->quantities(), scales);
      **t = SunAngleTable((*t)->kind(), (*t)->bottom_radius(), (*t)->top_radius(), (*t)->mu_s_min(), (*t)->mu_s_texels(),
                          (*t)->r_texels(), std::move(v), (*t)->quantities());
    }
  }
  return LutSet(params, std::move(od), std::move(tables));
}

}  // namespace atmolut
