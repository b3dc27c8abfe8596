#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "atmolut/lut_set.h"
#include "half_float.h"
#include "scattering_bake.h"

namespace atmolut {

namespace {

// The full-shell grid the orders of scattering run on (exact), or that the irradiance is taken
// from (fast, none: it needs little); test_multiple measures what it costs and buys. The orders'
// grid and the stored table (kMultipleTableGrid) have 64 sun texels, because in twilight the
// sun's cosine sweeps along a ray across texels over which the light falls by decades, and 128
// view texels for the horizon band (docs/parametrizations.md section 7).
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

// Rounds the in-scatter tables to half floats exactly as the files will hold them (a
// power-of-two scale per quantity), so a set in memory and the same set loaded back evaluate
// identically.
void round_tables_to_half(InScatterTables& tables) {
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
  Atmosphere atmosphere(params, bake_optical_depth_lut(params, options));
  tables.record.optical_depth_seconds = seconds_since(t0);
  if (!params.rayleigh && !params.mie) return LutSet(std::move(atmosphere), std::move(tables));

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
  tables.record.multiple_scattering = scene.multiple_scattering;
  switch (scene.multiple_scattering) {
    case MultipleScattering::none:
      tables.record.orders = 1;
      break;
    case MultipleScattering::fast:
      tables.record.orders = 0;
      tables.multiple_transfer = detail::bake_multiple_transfer(atmosphere, transfer_mu_s, transfer_r, options);
      break;
    case MultipleScattering::exact: {
      int done = 1;
      SunAngleTable transfer;
      aux_table = detail::bake_orders_of_scattering(atmosphere, aux, aux_sizes, scene.orders, options, done, &transfer,
                                                    transfer_mu_s, transfer_r);
      tables.multiple_transfer = std::move(transfer);
      tables.record.orders = done;
      break;
    }
  }
  if (aux_table) {
    // The orders resampled onto the declared cameras and suns at multiple_table_sizes, in a table
    // of their own: the scattering table's 4 nu x 16 mu_s texels cannot follow the twilight, where
    // the light of the orders falls by decades over a few degrees of sun.
    detail::MultipleSource orders;
    orders.table = &*aux_table;
    tables.multiple = detail::bake_scattering(atmosphere, fine, multiple_table_sizes(params, fine.r_min == fine.r_max), orders,
                                              options, "multiple scattering", false);
  }
  tables.record.multiple_seconds = seconds_since(t0);
  t0 = clock::now();
  detail::MultipleSource source;
  if (!aux_table && tables.multiple_transfer) source.transfer = &*tables.multiple_transfer;
  tables.scattering = detail::bake_scattering(atmosphere, fine, fine_sizes, source, options, "scattering");
  tables.record.single_seconds = seconds_since(t0);
  t0 = clock::now();
  const bool whole_shell = fine.r_min == R_g && fine.r_max == R_t;
  if (!whole_shell && !aux_table)
    aux_table = detail::bake_scattering(atmosphere, aux, aux_sizes, source, options, "scattering (irradiance grid)");
  LutSet luts(std::move(atmosphere), std::move(tables));
  InScatterTables& baked = luts.tables_;
  if (whole_shell) {
    // The sky as the evaluation sees it (the 4D table, and twilight integrated directly).
    baked.irradiance = detail::bake_sky_irradiance(
        luts,
        [&](double r, double mu, double mu_s, double nu) {
          AirSegment seg;
          seg.in_air = true;
          seg.r = r;
          seg.mu = mu;
          seg.mu_s = mu_s;
          seg.nu = nu;
          seg.length = distance_to_top_boundary(r, mu, R_t);
          return luts.radiance_along(seg).radiance / params.solar_irradiance;
        },
        aux.mu_s_min, params.luts.irradiance_mu_s, params.luts.irradiance_r, options);
  } else {
    // The stored table covers only the declared cameras: the irradiance of the whole shell comes
    // from a coarse full-shell table.
    baked.irradiance = detail::bake_sky_irradiance(luts, *aux_table, aux.mu_s_min, params.luts.irradiance_mu_s,
                                                   params.luts.irradiance_r, options);
  }
  baked.record.irradiance_seconds = seconds_since(t0);
  if (params.luts.format == StorageFormat::float16) round_tables_to_half(baked);
  return luts;
}

}  // namespace atmolut
