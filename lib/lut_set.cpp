#include "atmolut/lut_set.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <numbers>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "evaluation.h"

namespace atmolut {

LutSet::LutSet(AtmosphereParams params, OpticalDepthLut optical_depth, InScatterTables tables)
    : LutSet(Atmosphere(std::move(params), std::move(optical_depth)), std::move(tables)) {}

LutSet::LutSet(Atmosphere atmosphere, InScatterTables tables)
    : Atmosphere(std::move(atmosphere)), tables_(std::move(tables)) {
  // The orders live in one table: the evaluation adds the multiple table's to the scattering
  // table's radiance, so orders in both would be counted twice.
  if (tables_.multiple && tables_.scattering &&
      (tables_.scattering->quantity_index(ScatteringQuantity::multiple) >= 0 ||
       tables_.scattering->quantity_index(ScatteringQuantity::multiple_mie) >= 0))
    throw Error("LUT set: multiple scattering both in the scattering table and in the multiple table");
  for (const auto* t : {&tables_.scattering, &tables_.multiple})
    if (*t && (*t)->quantity_index(ScatteringQuantity::multiple_mie) >= 0) {
      if (!params().mie) throw Error("LUT set: a table holds multiple_mie but the atmosphere has no Mie component");
      mie_mie_ = &detail::mie_mie_kernel_table(*params().mie);
    }
}

bool LutSet::in_scattering_domain(double r, double mu_s) const {
  if (!tables_.scattering) return false;
  const ScatteringDomain& d = tables_.scattering->domain();
  const double tol = 1e-9 * params().top_radius;
  return r >= d.r_min - tol && r <= d.r_max + tol && mu_s >= d.mu_s_min - 1e-12;
}

void LutSet::quantity_weights(const ScatteringLut& table, double nu, bool single, bool multiple,
                              float (&weights)[4]) const {
  detail::quantity_weights(params(), table, nu, single, multiple, weights, mie_mie_);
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
  const double R_g = params().bottom_radius, R_t = params().top_radius;
  const double r = clamp_radius(seg.r, R_g, R_t);
  const double full = distance_to_nearest_boundary(r, seg.mu, R_g, R_t, seg.ray_hits_ground);
  return detail::single_source(r, seg.mu, seg.mu_s, seg.nu, seg.length, full, seg.ray_hits_ground, R_g, R_t) !=
         detail::SingleSource::table;
}

RadianceTransmittance LutSet::radiance_along(const AirSegment& seg, bool include_multiple) const {
  RadianceTransmittance out;
  if (!seg.in_air || !(seg.length > 0.0)) return out;
  const double R_g = params().bottom_radius, R_t = params().top_radius;
  const double r = clamp_radius(seg.r, R_g, R_t);
  const double full = distance_to_nearest_boundary(r, seg.mu, R_g, R_t, seg.ray_hits_ground);
  const double d = std::min(seg.length, full);
  // A whole ray to the top is one lookup (at its length, which spares the lookup a square root);
  // any other segment is the difference of two.
  out.transmittance =
      d >= full && !seg.ray_hits_ground
          ? transmittance_to_top_at_distance(optical_depth().radius_row(r), full)
          : transmittance_along(r, seg.mu, d, seg.ray_hits_ground);
  if (!tables_.scattering) return out;
  Rgb l(0.0);
  switch (detail::single_source(r, seg.mu, seg.mu_s, seg.nu, d, full, seg.ray_hits_ground, R_g, R_t)) {
    case detail::SingleSource::table:
      l = table_radiance(r, seg.mu, seg.mu_s, seg.nu, seg.ray_hits_ground, include_multiple, full);
      break;
    case detail::SingleSource::direct_twilight:
      // The table's single scattering replaced by a direct integration; its multiple kept.
      l = integrate_single(*this, r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground);
      if (include_multiple) l += table_multiple(r, seg.mu, seg.mu_s, seg.nu, seg.ray_hits_ground, full);
      break;
    case detail::SingleSource::direct_segment:
      // Aerial perspective: the sources integrated along the segment. The difference of two
      // table lookups, S(x) - T(x, x0) S(x0), cancels near the horizon and on short segments (a
      // white stripe, negative light: Bruneton issue #26); the integration costs ~20
      // transmittance lookups but is never negative and continuous across the horizon.
      l = include_multiple ? integrate_sources(*this, r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground)
                           : integrate_single(*this, r, seg.mu, seg.mu_s, seg.nu, d, seg.ray_hits_ground);
      break;
  }
  out.radiance = l * params().solar_irradiance;
  return out;
}

RadianceTransmittance LutSet::sky(const ViewRay& ray, const glm::dvec3& planet_center, bool include_multiple) const {
  return radiance_along(clip_to_atmosphere(ray, planet_center, params().bottom_radius, params().top_radius),
                        include_multiple);
}

LutSet::SkyPass::SkyPass(const LutSet& luts, const glm::dvec3& camera, const glm::dvec3& sun_direction,
                         const glm::dvec3& planet_center)
    : luts_(&luts), camera_(camera), sun_given_(sun_direction), sun_(glm::normalize(sun_direction)), center_(planet_center) {
  // The camera's and the sun's parts of clip_to_atmosphere and radiance_along, in their order.
  const double R_g = luts.params().bottom_radius, R_t = luts.params().top_radius;
  p_ = camera - planet_center;
  r_ = glm::length(p_);
  stand_on_ground(p_, r_, R_g);
  inside_ = r_ <= R_t;
  if (!inside_) return;
  mu_s_ = clamp_cosine(glm::dot(p_, sun_) / r_);
  row_ = luts.optical_depth().radius_row(r_);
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
  const double R_g = luts.params().bottom_radius, R_t = luts.params().top_radius;
  const AirSegment seg = whole_ray_from(p_, r_, glm::normalize(direction), sun_, R_g, R_t);
  // What the table cannot answer (no air, twilight, no table) takes radiance_along's own path.
  if (!seg.in_air || !luts.tables_.scattering ||
      detail::single_source(r_, seg.mu, seg.mu_s, seg.nu, seg.length, seg.length, seg.ray_hits_ground, R_g, R_t) !=
          detail::SingleSource::table)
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
  out.radiance = l * luts.params().solar_irradiance;
  return out;
}

Rgb LutSet::sky_irradiance(double r, double mu_s) const {
  if (!tables_.irradiance) return Rgb(0.0);
  return params().solar_irradiance * tables_.irradiance->lookup(r, mu_s);
}

}  // namespace atmolut
