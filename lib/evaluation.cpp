#include "evaluation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "atmolut/geometry.h"
#include "ray_partition.h"

namespace atmolut::detail {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

const GaussLegendre& ray_rule() {
  static const GaussLegendre rule(kRayNodes);
  return rule;
}

Rgb scattering_coefficient(const AtmosphereParams& params, const Columns& densities) {
  Rgb s(0.0);
  if (params.rayleigh) s += params.rayleigh->scattering * densities[ComponentId::rayleigh];
  if (params.mie) s += params.mie->scattering * densities[ComponentId::mie];
  return s;
}

void cache_ray_nodes(const Atmosphere& atmosphere, double r, double mu, double d, bool hits, std::vector<CachedNode>& out) {
  const AtmosphereParams& p = atmosphere.params();
  thread_local std::vector<RayNode> nodes;
  nodes.clear();
  out.clear();
  add_graded_ray_nodes(p, r, mu, 0.0, d, ray_rule(), nodes, true);
  const OpticalDepthLut& od = atmosphere.optical_depth();
  const Columns start = od.ray_start_column(r, mu, hits);
  for (const RayNode& n : nodes) {
    const double r_t = radius_at(r, mu, n.t);
    const Columns densities = densities_at_altitude(p, r_t - p.bottom_radius);
    out.push_back({n.t, n.weight, r_t, scattering_coefficient(p, densities),
                   atmosphere.transmittance_of(od.column_along_from(start, r, mu, n.t, hits)), densities});
  }
}

bool near_shadow(double r, double mu, double mu_s, double nu, double d, double r_end) {
  // The band: the sun's cosine below 0.15 (8.6 degrees above the local horizontal) at the start,
  // the end or the closest approach of the segment. There a 4D table cannot follow the light: it
  // falls by decades as the sun sets and the shadow's edge sweeps along the ray. (Any point
  // behind the terminator is inside: r mu_s + t nu, the sun's height times r_t, is linear in t,
  // so it is negative somewhere on the segment only if it is at an end. The cylinder test this
  // used to make as well could never decide.)
  double min_mu_s = std::min(mu_s, mu_s_at(r, mu_s, nu, d, r_end >= 0.0 ? r_end : radius_at(r, mu, d)));
  const double t_c = -r * mu;
  if (t_c > 0.0 && t_c < d) min_mu_s = std::min(min_mu_s, mu_s_at(r, mu_s, nu, t_c, radius_at(r, mu, t_c)));
  return min_mu_s < kTwilightMuS;
}

SingleSource single_source(double r, double mu, double mu_s, double nu, double length, double full,
                           bool ray_hits_ground, double bottom_radius, double top_radius) {
  if (length < full * (1.0 - 1e-9)) return SingleSource::direct_segment;
  return near_shadow(r, mu, mu_s, nu, full, ray_hits_ground ? bottom_radius : top_radius) ? SingleSource::direct_twilight
                                                                                        : SingleSource::table;
}

Rgb with_phase_functions(const AtmosphereParams& params, const PhaseFreeSingle& single, double nu) {
  Rgb out(0.0);
  if (params.rayleigh) out += single.rayleigh * rayleigh_phase(nu);
  if (params.mie) out += single.mie * component_phase(*params.mie, nu);
  return out;
}

void quantity_weights(const AtmosphereParams& params, const ScatteringLut& table, double nu, bool single, bool multiple,
                      float (&weights)[4], const MieMieKernel* mie_mie) {
  const auto& quantities = table.quantities();
  for (size_t i = 0; i < quantities.size(); ++i) {
    double w = 0.0;
    switch (quantities[i]) {
      case ScatteringQuantity::rayleigh: w = single ? rayleigh_phase(nu) : 0.0; break;
      case ScatteringQuantity::mie: w = single ? component_phase(*params.mie, nu) : 0.0; break;
      case ScatteringQuantity::multiple: w = multiple ? 1.0 : 0.0; break;
      case ScatteringQuantity::multiple_mie:
        w = multiple ? (mie_mie ? (*mie_mie)(nu) : mie_mie_kernel(*params.mie, nu)) : 0.0;
        break;
    }
    weights[i] = static_cast<float>(w);
  }
}

Rgb table_radiance(const AtmosphereParams& params, const ScatteringLut& table, double r, double mu, double mu_s,
                   double nu, bool ray_hits_ground) {
  float w[4];
  quantity_weights(params, table, nu, true, true, w);
  return table.lookup_weighted(table.ray_weights(r, mu, ray_hits_ground), table.sun_weights(mu_s), mu_s, nu, w);
}

PhaseFreeSingle phase_free_single_scattering(const Atmosphere& atmosphere, double r, double mu, double mu_s, double nu, double d,
                                             bool ray_hits_ground, bool share_at_kinks) {
  PhaseFreeSingle out;
  const AtmosphereParams& p = atmosphere.params();
  if (!(d > 0.0) || (!p.rayleigh && !p.mie)) return out;
  const double R_g = p.bottom_radius;
  thread_local std::vector<double> cuts;
  thread_local std::vector<RayNode> nodes;
  cuts.assign({0.0, d});
  // Integrate only the lit pieces: a quadrature across the shadow's edge would smear the step.
  add_shadow_crossings(R_g, r, mu, mu_s, nu, d, cuts);
  std::sort(cuts.begin(), cuts.end());
  const OpticalDepthLut& od = atmosphere.optical_depth();
  const Columns start = od.ray_start_column(r, mu, ray_hits_ground);
  Rgb sr(0.0), sm(0.0);
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    const double tm = 0.5 * (a + b);
    const double r_m = radius_at(r, mu, tm);
    if (ray_intersects_ground(clamp_radius(r_m, R_g, p.top_radius), mu_s_at(r, mu_s, nu, tm, r_m), R_g)) continue;
    nodes.clear();
    add_graded_ray_nodes(p, r, mu, a, b, ray_rule(), nodes, share_at_kinks);
    for (const RayNode& n : nodes) {
      const double r_t = radius_at(r, mu, n.t);
      const double r_c = clamp_radius(r_t, R_g, p.top_radius);
      const double mu_s_t = mu_s_at(r, mu_s, nu, n.t, r_t);
      if (ray_intersects_ground(r_c, mu_s_t, R_g)) continue;
      const Columns path = od.column_to_top(r_c, mu_s_t) + od.column_along_from(start, r, mu, n.t, ray_hits_ground);
      const Rgb t = atmosphere.transmittance_of(path) * n.weight;
      const Columns dens = densities_at_altitude(p, r_t - R_g);
      sr += t * dens[ComponentId::rayleigh];
      sm += t * dens[ComponentId::mie];
    }
  }
  if (p.rayleigh) out.rayleigh = sr * p.rayleigh->scattering;
  if (p.mie) out.mie = sm * p.mie->scattering;
  return out;
}

TransferPoint transfer_point(const Atmosphere& atmosphere, const Columns& densities, double mu_v) {
  const AtmosphereParams& p = atmosphere.params();
  TransferPoint t{};
  const ComponentId ids[2] = {ComponentId::rayleigh, ComponentId::mie};
  for (int i = 0; i < 2; ++i) {
    const std::optional<Component>& c = i == 0 ? p.rayleigh : p.mie;
    t.sigma[i] = c ? c->scattering * densities[ids[i]] : Rgb(0.0);
    t.gain1[i] = float(3.0 * atmosphere.phase_moments(ids[i]).chi1);
    t.gain2[i] = float(7.5 * atmosphere.phase_moments(ids[i]).chi2);
  }
  const double v_z = clamp_cosine(mu_v);
  t.v_z = float(v_z);
  t.v_sin = float(std::sqrt(std::max(1.0 - v_z * v_z, 0.0)));
  return t;
}
void view_in_frame(float v_z, float v_sin, double mu_s, double nu, float& v_h, float& v_y2) {
  const float sun_horizontal2 = float(1.0 - mu_s * mu_s);
  v_h = 0.0f;
  if (sun_horizontal2 > 1e-12f) v_h = std::clamp(float(nu - v_z * mu_s) / std::sqrt(sun_horizontal2), -v_sin, v_sin);
  v_y2 = std::max(v_sin * v_sin - v_h * v_h, 0.0f);
}
void shape_factors(const float (&gain1)[2], const float (&gain2)[2], float v_z, float v_h, float v_y2,
                   const LightShape& shape, float (&f)[2][3], bool without_peak) {
  const float zz = v_z * v_z - v_y2, hh = v_h * v_h - v_y2, zh = 2.0f * v_z * v_h;
  // LightShape's layout: m_z, m_h, t_zz, t_hh, t_zh, 3 channels each; v.T.v with T traceless.
  const auto m_v = [&](const float* s, int ch) { return s[ch] * v_z + s[3 + ch] * v_h; };
  const auto t_vv = [&](const float* s, int ch) { return s[6 + ch] * zz + s[9 + ch] * hh + s[12 + ch] * zh; };
  for (int ch = 0; ch < 3; ++ch) {
    const float m = m_v(shape.v, ch), t = t_vv(shape.v, ch);
    f[0][ch] = std::max(1.0f + gain1[0] * m + gain2[0] * t, 0.0f);
    const float rho = without_peak ? shape.mie_peak[ch] : 0.0f;
    const float m_rest = without_peak ? m - rho * m_v(shape.peak_v, ch) : m;
    const float t_rest = without_peak ? t - rho * t_vv(shape.peak_v, ch) : t;
    f[1][ch] = std::max(1.0f - rho + gain1[1] * m_rest + gain2[1] * t_rest, 0.0f);
  }
}
Rgb transfer_source_at(const TransferPoint& t, const Rgb& psi, const LightShape* shape, double mu_s, double nu,
                       Rgb* mie_peak) {
  if (mie_peak) *mie_peak = Rgb(0.0);
  if (!shape) return (t.sigma[0] + t.sigma[1]) * psi;
  float v_h, v_y2, f[2][3];
  view_in_frame(t.v_z, t.v_sin, mu_s, nu, v_h, v_y2);
  // Order 1's Mie light, held apart (LightShape::mie_peak), scatters by Mie through the whole
  // Mie-by-Mie kernel K(nu), applied by the caller (as if that light were a constant times the
  // Mie phase about the sun); the l <= 2 sum takes Mie's scattering of the rest of the light.
  const bool peaked = mie_peak && (shape->mie_peak[0] > 0.0f || shape->mie_peak[1] > 0.0f || shape->mie_peak[2] > 0.0f);
  shape_factors(t.gain1, t.gain2, t.v_z, v_h, v_y2, *shape, f, peaked);
  Rgb out(0.0);
  for (int ch = 0; ch < 3; ++ch) out[ch] = psi[ch] * (t.sigma[0][ch] * f[0][ch] + t.sigma[1][ch] * f[1][ch]);
  // Phase-free, per unit K (per steradian): 4 pi times the peak's sphere mean.
  if (peaked)
    for (int ch = 0; ch < 3; ++ch) (*mie_peak)[ch] = 4.0 * kPi * psi[ch] * shape->mie_peak[ch] * t.sigma[1][ch];
  return out;
}

Rgb transfer_source(const Atmosphere& atmosphere, const Rgb& psi, const LightShape* shape, const Columns& densities, double mu_v,
                    double mu_s, double nu, Rgb* mie_peak) {
  return transfer_source_at(transfer_point(atmosphere, densities, mu_v), psi, shape, mu_s, nu, mie_peak);
}

Rgb integrate_multiple_transfer(const Atmosphere& atmosphere, const SunAngleTable& transfer, double r, double mu, double mu_s,
                                double nu, double d, bool ray_hits_ground) {
  thread_local std::vector<CachedNode> cached;
  cache_ray_nodes(atmosphere, r, mu, d, ray_hits_ground, cached);
  Rgb ms(0.0);
  for (const CachedNode& n : cached) {
    const double mu_s_n = mu_s_at(r, mu_s, nu, n.t, n.r_t);
    LightShape shape;
    const Rgb psi = transfer.lookup(transfer.radius_weights(n.r_t), mu_s_n, &shape);
    Rgb peak;
    Rgb j = transfer_source(atmosphere, psi, transfer.has_shape() ? &shape : nullptr, n.densities, mu_at(r, mu, n.t, n.r_t),
                            mu_s_n, nu, &peak);
    if (atmosphere.params().mie) j += peak * mie_mie_kernel(*atmosphere.params().mie, nu);
    ms += j * n.to_start * n.weight;
  }
  return ms;
}

}  // namespace atmolut::detail
