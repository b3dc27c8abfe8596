// The fast mode's multiple-scattering transfer table (bake_multiple_transfer): order 1's light
// summed about every texel, then the later orders, each gathered from the last across the table.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <glm/common.hpp>

#include "atmolut/geometry.h"
#include "atmolut/parametrization.h"
#include "bake_grid.h"
#include "parallel.h"
#include "scattering_bake.h"
#include "transfer_sums.h"

namespace atmolut::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// The later orders' gather: zenith nodes above and below the horizon, azimuths. Their light is
// smooth in azimuth, less so in zenith (brightest at the horizon), so the directions go to the
// zenith rather than to the azimuths.
constexpr int kGatherZenith = 8, kGatherAzimuths = 6;

// What one texel x = (r, mu_s) gathers from the light of the order before: at the nodes y of
// its directions' rays, that light (Psi and its shape there) scattered towards x, weighted by
// (w_dir / 4 pi) sigma_c(y) T(x, y) w_y per component (ShapedNode), and where a direction
// meets the ground, the light the ground reflects there (Node: weighted by (w_dir / 4 pi)
// T(x, g) albedo / pi, times the ground's irradiance at the sun's mu_s there).
struct Node {
  SunAngleTable::RadiusWeights at_r;
  float mu_s;
  float weight[3];
};
// A node y on a direction's ray, where the last order's light, with its shape, scatters
// towards x: Rayleigh's and Mie's weights (w_dir / 4 pi) sigma_c(y) T(x, y) w_y, and the
// direction back to x in y's frame (shape_factors' view).
struct ShapedNode {
  SunAngleTable::RadiusWeights at_r;
  float mu_s;
  float weight[2][3];
  float v_z, v_h, v_y2;
};
struct GatherDirection {
  float w_z, w_h;        // the direction's components up and towards the sun
  uint32_t nodes_end;    // its nodes end here in `nodes` (they begin where the last direction's end)
  int ground;            // its entry in `ground`, or -1 where it reaches the top
};
struct Gather {
  std::vector<GatherDirection> directions;
  std::vector<ShapedNode> nodes;
  std::vector<Node> ground;            // at_r unused: the ground's irradiance is one row
  std::vector<ShapedNode> irradiance;  // r = R_g only: the same rays, weighted w_dir mu for the irradiance
};

// What the orders carry over the table, texel by texel (index ri * mu_s_texels + mi).
struct TransferState {
  int mu_s_texels, r_texels;
  size_t texel_count;
  double mu_s_min;
  std::vector<Gather> gather;
  std::vector<float> psi;  // the last order's Psi; after order 1's sums, order 2: L_2 with the ground's first reflection
  // Order 1's Mie light alone, kept apart (LightShape::mie_peak) where Mie's phase function has
  // harmonics past l = 2 for the shape to miss: its kTransferQuantities sums, as `shaped` below.
  bool keep_peak;
  std::vector<double> mie_peak;
  // The irradiance on the ground of the light that Psi of the last order averages, by mu_s, as
  // a table of two equal rows: the last order's light reflected is the next order's (order 2's:
  // of the single-scattered sky; the sun's own is in order 2 already).
  std::vector<float> ground;
  // Psi and the light's shape, summed over the orders (kTransferQuantities RGB sums a texel).
  std::vector<double> shaped;

  TransferState(const AtmosphereParams& p, int mu_s_count, int r_count)
      : mu_s_texels(mu_s_count), r_texels(r_count), texel_count(size_t(mu_s_count) * r_count),
        mu_s_min(transfer_mu_s_min(p)), gather(texel_count), psi(texel_count * 3),
        keep_peak(p.mie && std::abs(legendre_moments(*p.mie, 3)[3]) > 1e-3),
        mie_peak(keep_peak ? texel_count * kTransferQuantities * 3 : 0, 0.0), ground(size_t(mu_s_count) * 2 * 3, 0.0f),
        shaped(texel_count * kTransferQuantities * 3, 0.0) {}
};

// Order 1's Mie light on a ring: cos(m phi) on the made (mirrored) azimuths of the grid, for
// its cosine series (m < made), and on those of kPeakedAzimuths, to sum the series there.
struct PeakAzimuths {
  int light_phi, fine_phi, made, fine_made;
  std::vector<double> cos_coarse, cos_fine;

  explicit PeakAzimuths(int azimuths)
      : light_phi(azimuths), fine_phi(kPeakedAzimuths), made(light_phi / 2), fine_made(fine_phi / 2) {
    if (light_phi % 2 != 0 || made < 2 || made > fine_made) throw Error("transfer grid: an even 4 to 96 azimuths");
    cos_coarse.resize(size_t(made) * made);
    cos_fine.resize(size_t(made) * fine_made);
    for (int m = 0; m < made; ++m) {
      for (int j = 0; j < made; ++j) cos_coarse[size_t(m) * made + j] = std::cos(m * (j + 0.5) * 2.0 * kPi / light_phi);
      for (int q = 0; q < fine_made; ++q) cos_fine[size_t(q) * made + m] = std::cos(m * (q + 0.5) * 2.0 * kPi / fine_phi);
    }
  }
};

// Where a texel's order 1 light goes: Psi of order 2 (l2), the shape's sums, and at the lowest
// radius the ground's irradiance (both rows of its table).
struct OrderOneSums {
  Rgb l2{0.0};
  double* sums;
  double* peak_sums;    // order 1's Mie light's own sums, where kept (else nullptr)
  float* ground_row0;   // the texel's entries in the ground's two rows; nullptr above the ground
  float* ground_row1;

  // Light from direction (mu, w_h) of weight dir_weight (over 4 pi steradians) into Psi, the
  // shape's sums and the ground's irradiance.
  void add(const Rgb& lf, double mu, double w_h, double dir_weight, bool hits_ground) {
    const double w = dir_weight / (4.0 * kPi);
    l2 += lf * w;
    if (ground_row0 && !hits_ground)
      for (int c = 0; c < 3; ++c) {
        const float e = float(lf[c] * dir_weight * mu);
        ground_row0[c] += e;
        ground_row1[c] += e;
      }
    add_shaped_light(sums, lf * w, mu, w_h);
  }
};

// Order 1's Mie light on one of kPeakedAzimuths' directions of a ring.
struct FineLight {
  double mu, w_h, weight, phase;
  Rgb pf;
  bool hits;
};

// A row's scratch, reused from texel to texel.
struct RowScratch {
  std::vector<Direction> dirs;
  std::vector<CachedNode> cached;
  std::vector<FineLight> fine;
  std::vector<Rgb> series, pf_mie;  // a ring's cosine series; Mie's phase-free light per direction
};

// Order 1's Rayleigh light (its phase function normalised over `dirs`) and the sun's light off
// the ground, from every direction of `dirs`; Mie's phase-free light per direction into pf_mie.
void add_order_one_rayleigh_and_ground(const Atmosphere& atmosphere, double r, double mu_s, const std::vector<Direction>& dirs,
                                       std::vector<Rgb>& pf_mie, OrderOneSums& sums) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  double norm_r = 0.0;
  for (const Direction& dir : dirs) {
    const double nu = sun_nu(dir.mu, dir.sin_theta, dir.cos_phi, mu_s);
    if (p.rayleigh) norm_r += dir.weight * component_phase(*p.rayleigh, nu);
  }
  pf_mie.resize(dirs.size());
  for (size_t k = 0; k < dirs.size(); ++k) {
    const Direction& dir = dirs[k];
    const double nu = sun_nu(dir.mu, dir.sin_theta, dir.cos_phi, mu_s);
    const double d = distance_to_nearest_boundary(r, dir.mu, R_g, R_t, dir.hits_ground);
    const PhaseFreeSingle single = phase_free_single_scattering(atmosphere, r, dir.mu, mu_s, nu, d, dir.hits_ground, true);
    pf_mie[k] = single.mie;
    Rgb lf(0.0);
    if (p.rayleigh && norm_r > 0.0) lf += single.rayleigh * (component_phase(*p.rayleigh, nu) / norm_r);
    if (dir.hits_ground) {
      const double mu_s_g = mu_s_at(r, mu_s, nu, d, R_g);
      lf += atmosphere.transmittance_along(r, dir.mu, d, true) * atmosphere.transmittance_to_point_sun(R_g, mu_s_g) *
            (std::max(mu_s_g, 0.0) / kPi) * p.ground_albedo;
    }
    sums.add(lf, dir.mu, dir.sin_theta * dir.cos_phi, dir.weight, dir.hits_ground);
  }
}

// Order 1's Mie light. Mie's peak is sharper in azimuth than the grid's azimuths: on each ring,
// the phase-free light (smooth, pf_mie on `dirs`) from its cosine series times the phase
// function itself, on kPeakedAzimuths, normalised over those directions.
void add_order_one_mie(const AtmosphereParams& p, const PeakAzimuths& az, double mu_s, const std::vector<Direction>& dirs,
                       const std::vector<Rgb>& pf_mie, RowScratch& scratch, OrderOneSums& sums) {
  const int made = az.made, fine_made = az.fine_made, light_phi = az.light_phi, fine_phi = az.fine_phi;
  std::vector<FineLight>& fine = scratch.fine;
  std::vector<Rgb>& series = scratch.series;
  double norm_m = 0.0;
  fine.clear();
  series.resize(made);
  for (size_t ring = 0; ring * made < dirs.size(); ++ring) {
    const Direction& d0 = dirs[ring * made];
    for (int m = 0; m < made; ++m) {
      series[m] = Rgb(0.0);
      for (int j = 0; j < made; ++j) series[m] += pf_mie[ring * made + j] * az.cos_coarse[size_t(m) * made + j];
      series[m] *= (m == 0 ? 2.0 : 4.0) / light_phi;
    }
    for (int q = 0; q < fine_made; ++q) {
      const double* cos_m = &az.cos_fine[size_t(q) * made];
      const double cos_phi = cos_m[1];
      Rgb pf(0.0);
      for (int m = 0; m < made; ++m) pf += series[m] * cos_m[m];
      const double phase = component_phase(*p.mie, sun_nu(d0.mu, d0.sin_theta, cos_phi, mu_s));
      const double weight = d0.weight * light_phi / fine_phi;
      norm_m += weight * phase;
      fine.push_back({d0.mu, d0.sin_theta * cos_phi, weight, phase, glm::max(pf, Rgb(0.0)), d0.hits_ground});
    }
  }
  for (const FineLight& f : fine) {
    if (!(norm_m > 0.0)) break;
    const Rgb l_mie = f.pf * (f.phase / norm_m);
    sums.add(l_mie, f.mu, f.w_h, f.weight, f.hits);
    if (sums.peak_sums) add_shaped_light(sums.peak_sums, l_mie * (f.weight / (4.0 * kPi)), f.mu, f.w_h);
  }
}

// The later orders' gather of texel (r, mu_s) into g: for each of its directions, the nodes of
// its ray (and at the ground's radius, with_irradiance, their weights for the irradiance) and
// where it meets the ground, the ground's node.
void make_gather(const Atmosphere& atmosphere, const SunAngleTable& layout, double r, double mu_s, bool with_irradiance,
                 RowScratch& scratch, Gather& g) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  std::vector<Direction>& dirs = scratch.dirs;
  std::vector<CachedNode>& cached = scratch.cached;
  sphere_directions(r, R_g, kGatherZenith, kGatherAzimuths, false, true, dirs);
  for (const Direction& dir : dirs) {
    const double nu = sun_nu(dir.mu, dir.sin_theta, dir.cos_phi, mu_s);
    const double d = distance_to_nearest_boundary(r, dir.mu, R_g, R_t, dir.hits_ground);
    const double w = dir.weight / (4.0 * kPi), w_h = dir.sin_theta * dir.cos_phi;
    if (dir.hits_ground) {
      const Rgb wg = atmosphere.transmittance_along(r, dir.mu, d, true) * (w / kPi) * p.ground_albedo;
      g.ground.push_back({{}, float(mu_s_at(r, mu_s, nu, d, R_g)), {float(wg.r), float(wg.g), float(wg.b)}});
    }
    const int ground_entry = dir.hits_ground ? int(g.ground.size()) - 1 : -1;
    cache_ray_nodes(atmosphere, r, dir.mu, d, dir.hits_ground, cached);
    for (const CachedNode& n : cached) {
      const double mu_s_n = mu_s_at(r, mu_s, nu, n.t, n.r_t);
      const TransferPoint at = transfer_point(atmosphere, n.densities, mu_at(r, dir.mu, n.t, n.r_t));
      ShapedNode sn{layout.radius_weights(n.r_t), float(mu_s_n), {}, at.v_z, 0.0f, 0.0f};
      view_in_frame(at.v_z, at.v_sin, mu_s_n, nu, sn.v_h, sn.v_y2);
      ShapedNode se = sn;
      for (int i = 0; i < 2; ++i) {
        const Rgb wn = at.sigma[i] * n.to_start * (n.weight * w), we = wn * (4.0 * kPi * dir.mu);
        for (int c = 0; c < 3; ++c) {
          sn.weight[i][c] = float(wn[c]);
          se.weight[i][c] = float(we[c]);
        }
      }
      g.nodes.push_back(sn);
      if (with_irradiance && !dir.hits_ground) g.irradiance.push_back(se);
    }
    g.directions.push_back({float(dir.mu), float(w_h), uint32_t(g.nodes.size()), ground_entry});
  }
}

// Order 1's light about each texel of row ri (into Psi of order 2, the shape's sums and the
// ground's irradiance), and the texel's gather for the later orders.
void bake_order_one_row(const Atmosphere& atmosphere, const TransferGrid& grid, const PeakAzimuths& az,
                        const SunAngleTable& layout, TransferState& s, int ri) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  const int mu_s_texels = s.mu_s_texels;
  RowScratch scratch;
  for (int mi = 0; mi < mu_s_texels; ++mi) {
    double r, mu_s;
    sun_angle_r_mu_s_from_index(R_g, R_t, s.mu_s_min, {double(mi), double(ri)}, mu_s_texels, s.r_texels, r, mu_s);
    const size_t texel = size_t(ri) * mu_s_texels + mi;
    // Order 1's light (sun -> scatter -> x, and the sun's light off the ground) arrives with
    // its true phase functions (Hillaire 2020, eq. 6, takes them isotropic), each normalised
    // over the directions that sum it, so that its sphere mean keeps the light's energy where
    // the Mie peak falls between them. It is summed on a finer grid than the later orders:
    // the peak times the light along each direction (a product the normalisation cannot keep)
    // is sharp.
    sphere_directions(r, R_g, grid.zenith_sky, grid.azimuths, false, true, scratch.dirs, grid.zenith_ground);
    OrderOneSums sums{Rgb(0.0), &s.shaped[texel * kTransferQuantities * 3],
                      s.keep_peak ? &s.mie_peak[texel * kTransferQuantities * 3] : nullptr,
                      ri == 0 ? &s.ground[size_t(mi) * 3] : nullptr,
                      ri == 0 ? &s.ground[(size_t(mu_s_texels) + mi) * 3] : nullptr};
    add_order_one_rayleigh_and_ground(atmosphere, r, mu_s, scratch.dirs, scratch.pf_mie, sums);
    if (p.mie) add_order_one_mie(p, az, mu_s, scratch.dirs, scratch.pf_mie, scratch, sums);
    make_gather(atmosphere, layout, r, mu_s, ri == 0, scratch, s.gather[texel]);
    for (int c = 0; c < 3; ++c) s.psi[texel * 3 + c] = static_cast<float>(sums.l2[c]);
  }
}

// The factors of the l = 1 and 2 terms of the light's shape (transfer_point's gains; they do not
// depend on the point).
struct ShapeGains {
  float gain1[2], gain2[2];
  explicit ShapeGains(const Atmosphere& atmosphere) {
    const TransferPoint any = transfer_point(atmosphere, Columns{}, 1.0);
    std::copy(any.gain1, any.gain1 + 2, gain1);
    std::copy(any.gain2, any.gain2 + 2, gain2);
  }
};

// The last order's light, with its shape, scattered at a gather's node towards its texel.
struct LastOrderLight {
  const SunAngleTable& last;
  const ShapeGains& gains;

  Rgb operator()(const ShapedNode& n) const {
    LightShape shape;
    const Rgb l = last.lookup(n.at_r, n.mu_s, &shape);
    float f[2][3];
    shape_factors(gains.gain1, gains.gain2, n.v_z, n.v_h, n.v_y2, shape, f);
    Rgb out(0.0);
    for (int c = 0; c < 3; ++c) out[c] = l[c] * (n.weight[0][c] * f[0][c] + n.weight[1][c] * f[1][c]);
    return out;
  }
  Rgb gathered(const std::vector<ShapedNode>& nodes) const {
    Rgb sum(0.0);
    for (const ShapedNode& n : nodes) sum += (*this)(n);
    return sum;
  }
};

// This order's light on the ground (both rows of its table), which the next order reflects.
// (Reflected in this order instead, the single-scattered sky's reflection would be left out of
// every order.)
void put_ground_irradiance(const LastOrderLight& from_last, const std::vector<Gather>& gather, int mu_s_texels,
                           std::vector<float>& ground) {
  for (int mi = 0; mi < mu_s_texels; ++mi) {
    const Rgb e = from_last.gathered(gather[mi].irradiance);
    for (int c = 0; c < 3; ++c) ground[size_t(mi) * 3 + c] = ground[(size_t(mu_s_texels) + mi) * 3 + c] = float(std::max(e[c], 0.0));
  }
}

// One order after order 2 over a row of texels: each texel's light gathered from the last order
// and, from below, from the ground's reflection of the last order's irradiance.
struct NextOrder {
  const std::vector<Gather>& gather;
  const LastOrderLight& from_last;
  const SunAngleTable& ground_table;
  SunAngleTable::RadiusWeights at_ground;
  const double (&floor)[3];
  std::vector<double>& shaped;       // Psi and the shape summed over the orders
  std::vector<double>& next_shaped;  // this order's alone
  std::vector<float>& next;          // this order's Psi
  std::vector<double>& total;        // Psi summed over the orders

  // Row ri's texels; returns the row's largest step (this order over the total, per channel).
  double row(int ri, int mu_s_texels) const {
    double step = 0.0;
    for (size_t i = size_t(ri) * mu_s_texels; i < size_t(ri + 1) * mu_s_texels; ++i) {
      // Direction by direction, for the light's shape.
      const Gather& g = gather[i];
      Rgb v(0.0);
      uint32_t begin = 0;
      for (const GatherDirection& dir : g.directions) {
        Rgb l(0.0);
        for (uint32_t k = begin; k < dir.nodes_end; ++k) l += from_last(g.nodes[k]);
        begin = dir.nodes_end;
        if (dir.ground >= 0) {
          const Node& n = g.ground[dir.ground];
          l += Rgb(n.weight[0], n.weight[1], n.weight[2]) * ground_table.lookup(at_ground, n.mu_s);
        }
        v += l;
        add_shaped_light(&shaped[i * kTransferQuantities * 3], l, dir.w_z, dir.w_h);
        add_shaped_light(&next_shaped[i * kTransferQuantities * 3], l, dir.w_z, dir.w_h);
      }
      for (int c = 0; c < 3; ++c) {
        next[i * 3 + c] = float(std::max(v[c], 0.0));
        total[i * 3 + c] += next[i * 3 + c];
        if (total[i * 3 + c] > 0.0) step = std::max(step, next[i * 3 + c] / std::max(total[i * 3 + c], floor[c]));
      }
    }
    return step;
  }
};

// Past the cap on the orders: the rest as a geometric series of the last two orders' ratio
// (psi the last, previous the one before), into total.
void add_transfer_tail(const std::vector<float>& psi, const std::vector<float>& previous, std::vector<double>& total) {
  double sum_last[3] = {0.0, 0.0, 0.0}, sum_before[3] = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < psi.size(); ++i) {
    sum_last[i % 3] += psi[i];
    sum_before[i % 3] += previous[i];
  }
  for (size_t i = 0; i < psi.size(); ++i) total[i] += psi[i] * geometric_tail_factor(sum_last[i % 3], sum_before[i % 3]);
}

// The orders after order 2, each gathered from the last over the whole shell, so that a point in
// the planet's shadow takes its light from the lit air towards the sun. (Hillaire 2020 sums them
// as L_2 (1 + f + f^2 + ...) with f the transfer of x itself, as if x's neighbours were lit as x
// is.) Until an order adds less than 0.1 % of any texel's sum (floored at 1e-4 of the channel's
// brightest: the night side's light starts at 0 and would take dozens of orders to settle,
// unseen); past the cap, the rest as a geometric series of the last two orders' ratio, which by
// then has settled. Adds them (and order 2, s.psi on entry) into the returned sum of Psi, and
// their shapes into s.shaped.
std::vector<double> add_later_orders(const Atmosphere& atmosphere, const BakeOptions& options, TransferState& s) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  const int mu_s_texels = s.mu_s_texels, r_texels = s.r_texels;
  const size_t texel_count = s.texel_count;
  constexpr int kMaxOrder = 64;
  constexpr double kOrderTolerance = 1e-3;
  std::vector<double> total(s.psi.begin(), s.psi.end());
  std::vector<float> next(texel_count * 3), previous;
  // The last order's shape (its kTransferQuantities sums a texel): order 2's is all `shaped` holds so far.
  std::vector<double> last_shaped = s.shaped, next_shaped(s.shaped.size());
  const ShapeGains gains(atmosphere);
  for (int order = 3; order <= kMaxOrder; ++order) {
    // Each order scatters the last through its shape, as the fast mode's last scattering does
    // (transfer_source; Hillaire 2020 scatters orders 3 on isotropically). Where the l <= 2 sum
    // of a peaked phase function goes negative, shape_factors clamps it at 0, which adds a
    // little light each order.
    const SunAngleTable last(SunAngleTableKind::multiple_transfer, R_g, R_t, s.mu_s_min, mu_s_texels, r_texels,
                             shaped_texels(std::vector<double>(s.psi.begin(), s.psi.end()), last_shaped), kTransferQuantities);
    const LastOrderLight from_last{last, gains};
    std::fill(next_shaped.begin(), next_shaped.end(), 0.0);
    const SunAngleTable ground_table(SunAngleTableKind::sky_irradiance, R_g, R_t, s.mu_s_min, mu_s_texels, 2, s.ground);
    put_ground_irradiance(from_last, s.gather, mu_s_texels, s.ground);
    double floor[3] = {0.0, 0.0, 0.0};
    for (size_t i = 0; i < texel_count; ++i)
      for (int c = 0; c < 3; ++c) floor[c] = std::max(floor[c], 1e-4 * total[i * 3 + c]);
    const NextOrder next_order{s.gather, from_last, ground_table, ground_table.radius_weights(R_g), floor,
                               s.shaped,  next_shaped, next,         total};
    std::vector<double> row_step(r_texels, 0.0);
    parallel_for(r_texels, options, "multiple-scattering transfer",
                 [&](int ri) { row_step[ri] = next_order.row(ri, mu_s_texels); });
    previous.swap(s.psi);
    s.psi.swap(next);
    last_shaped.swap(next_shaped);
    next.resize(texel_count * 3);
    if (*std::max_element(row_step.begin(), row_step.end()) < kOrderTolerance) break;
    if (order == kMaxOrder) add_transfer_tail(s.psi, previous, total);
  }
  return total;
}

}  // namespace

double transfer_mu_s_min(const AtmosphereParams& params) {
  const double ratio = params.bottom_radius / params.top_radius;
  const double dip = std::asin(std::sqrt(std::max(0.0, 1.0 - ratio * ratio)));  // the top's horizon below its horizontal
  return 2.0 * dip >= 0.5 * kPi ? -1.0 : -std::sin(2.0 * dip);
}

SunAngleTable bake_multiple_transfer(const Atmosphere& atmosphere, int mu_s_texels, int r_texels, const BakeOptions& options,
                                     const TransferGrid& grid) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  TransferState s(p, mu_s_texels, r_texels);
  const SunAngleTable layout(SunAngleTableKind::multiple_transfer, R_g, R_t, s.mu_s_min, mu_s_texels, r_texels,
                             std::vector<float>(s.texel_count * 3, 1.0f));
  const PeakAzimuths az(grid.azimuths);
  parallel_for(r_texels, options, "multiple-scattering transfer",
               [&](int ri) { bake_order_one_row(atmosphere, grid, az, layout, s, ri); });
  const std::vector<double> total = add_later_orders(atmosphere, options, s);
  return SunAngleTable(SunAngleTableKind::multiple_transfer, R_g, R_t, s.mu_s_min, mu_s_texels, r_texels,
                       shaped_texels(total, s.shaped, s.keep_peak ? &s.mie_peak : nullptr),
                       s.keep_peak ? kTransferQuantitiesWithPeak : kTransferQuantities);
}

}  // namespace atmolut::detail
