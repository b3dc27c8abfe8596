// The 4D table (bake_scattering): single scattering along every texel's ray, and the orders'
// light from a transfer table (fast) or resampled from another 4D table (exact).
#include <algorithm>
#include <vector>

#include "atmolut/geometry.h"
#include "atmolut/optical_depth_lut.h"
#include "bake_grid.h"
#include "parallel.h"
#include "ray_partition.h"
#include "scattering_bake.h"

namespace atmolut::detail {

namespace {

// What every row of one bake_scattering shares: the sources and the quantities it writes.
struct ScatteringBake {
  const Atmosphere& atmosphere;
  const ScatteringDomain& domain;
  const ScatteringSizes& sizes;
  const MultipleSource& multiple;
  bool with_single, with_multiple;
  bool transfer_mie;        // the transfer table's Mie peak, kept without its kernel
  int source_multiple, source_mie;  // the quantities' indices in multiple.table (-1: none)
  size_t nq;                // quantities a texel
  int width;
};

// A row's ray nodes, densities and columns back to the camera, which do not depend on the sun.
// (A table that only resamples the orders integrates nothing along the ray: no nodes.)
struct RowNodes {
  std::vector<RayNode> nodes;
  std::vector<double> r_t;
  std::vector<Columns> to_start, dens;
  std::vector<OpticalDepthLut::RadiusRow> od_rows;
};
RowNodes row_nodes(const ScatteringBake& b, const TableRow& row) {
  const AtmosphereParams& p = b.atmosphere.params();
  const OpticalDepthLut& od = b.atmosphere.optical_depth();
  RowNodes n;
  if (b.with_single || b.multiple.transfer) add_graded_ray_nodes(p, row.r, row.mu, 0.0, row.d, ray_rule(), n.nodes, true);
  const Columns start = od.ray_start_column(row.r, row.mu, row.hits_ground);
  n.r_t.resize(n.nodes.size());
  n.to_start.resize(n.nodes.size());
  n.dens.resize(n.nodes.size());
  n.od_rows.resize(n.nodes.size());
  for (size_t k = 0; k < n.nodes.size(); ++k) {
    n.r_t[k] = radius_at(row.r, row.mu, n.nodes[k].t);
    n.to_start[k] = od.column_along_from(start, row.r, row.mu, n.nodes[k].t, row.hits_ground);
    n.dens[k] = densities_at_altitude(p, n.r_t[k] - p.bottom_radius);
    n.od_rows[k] = od.radius_row(n.r_t[k]);
  }
  return n;
}

// The row's suns, texel by texel (j = nu_i * N_mu_s + mu_s_i), and which of their rays cross the
// shadow's edge behind the terminator's plane (integrated piece by piece).
struct RowSuns {
  std::vector<double> mu_s_of, nu_of;
  std::vector<char> edge_inside;
};
RowSuns row_suns(const ScatteringBake& b, const TableRow& row) {
  const int texel_count = b.width;
  RowSuns s{std::vector<double>(texel_count), std::vector<double>(texel_count), std::vector<char>(texel_count, 0)};
  std::vector<double> crossings;
  for (int j = 0; j < texel_count; ++j) {
    const int nu_i = j / b.sizes.mu_s, mu_s_i = j % b.sizes.mu_s;
    s.mu_s_of[j] = table_mu_s(b.domain, b.sizes, mu_s_i);
    s.nu_of[j] = table_nu(b.sizes, row.mu, s.mu_s_of[j], nu_i);
    if (!b.with_single) continue;  // only single scattering is cut at the shadow's edge
    crossings.clear();
    add_shadow_crossings(b.atmosphere.params().bottom_radius, row.r, row.mu, s.mu_s_of[j], s.nu_of[j], row.d, crossings);
    for (double t : crossings)
      if (row.r * s.mu_s_of[j] + t * s.nu_of[j] < 0.0) s.edge_inside[j] = 1;  // behind the terminator's plane
  }
  return s;
}

// The row's sums, texel by texel: single scattering's phase-free Rayleigh and Mie integrals (sr,
// sm, per unit scattering coefficient), the orders' light (ms) and the transfer's Mie peak.
struct RowLight {
  std::vector<Rgb> sr, sm, ms, ms_peak;
  explicit RowLight(int texel_count)
      : sr(texel_count, Rgb(0.0)), sm(texel_count, Rgb(0.0)), ms(texel_count, Rgb(0.0)), ms_peak(texel_count, Rgb(0.0)) {}
};

// Single scattering at the shared nodes, node by node over all of the row's suns: a node's sun
// lookups all fall in the two rows of the optical-depth table at its radius (6 KB, in L1 cache),
// where texel by texel they jumped across the table. Same sums, in another order.
void add_single_by_node(const ScatteringBake& b, const TableRow& row, const RowNodes& n, const RowSuns& s, RowLight& light) {
  const double R_g = b.atmosphere.params().bottom_radius;
  const OpticalDepthLut& od = b.atmosphere.optical_depth();
  const int texel_count = b.width;
  for (size_t k = 0; k < n.nodes.size(); ++k) {
    const double w_r = n.nodes[k].weight * n.dens[k][ComponentId::rayleigh];
    const double w_m = n.nodes[k].weight * n.dens[k][ComponentId::mie];
    for (int j = 0; j < texel_count && b.with_single; ++j) {
      if (s.edge_inside[j]) continue;
      const double mu_s_t = mu_s_at(row.r, s.mu_s_of[j], s.nu_of[j], n.nodes[k].t, n.r_t[k]);
      if (ray_intersects_ground(n.od_rows[k].r, mu_s_t, R_g)) continue;
      const Rgb t = b.atmosphere.transmittance_of(od.column_to_top(n.od_rows[k], mu_s_t) + n.to_start[k]);
      light.sr[j] += t * w_r;
      light.sm[j] += t * w_m;
    }
  }
}

// The orders' light at the same nodes: Psi_ms(r, mu_s) (Hillaire 2020) scattered towards the
// view through the light's shape (transfer_source). The rule's 8 nodes a piece (ray_rule) keep
// the seed's optically thick blue.
void add_transfer_by_node(const ScatteringBake& b, const TableRow& row, const RowNodes& n, const RowSuns& s, RowLight& light) {
  struct MsNode {
    Rgb weight;  // T(camera, node) times the rule's weight
    TransferPoint point;
    SunAngleTable::RadiusWeights at_r;
  };
  const SunAngleTable& transfer = *b.multiple.transfer;
  std::vector<MsNode> ms_nodes;
  for (size_t k = 0; k < n.nodes.size(); ++k)
    ms_nodes.push_back({b.atmosphere.transmittance_of(n.to_start[k]) * n.nodes[k].weight,
                        transfer_point(b.atmosphere, n.dens[k], mu_at(row.r, row.mu, n.nodes[k].t, n.r_t[k])),
                        transfer.radius_weights(n.r_t[k])});
  const int texel_count = b.width;
  const bool with_shape = transfer.has_shape();
  LightShape shape;
  for (size_t k = 0; k < ms_nodes.size(); ++k) {
    const MsNode& m = ms_nodes[k];
    for (int j = 0; j < texel_count; ++j) {
      const double mu_s_t = mu_s_at(row.r, s.mu_s_of[j], s.nu_of[j], n.nodes[k].t, n.r_t[k]);
      const Rgb psi = transfer.lookup(m.at_r, mu_s_t, with_shape ? &shape : nullptr);
      Rgb peak;
      light.ms[j] += m.weight * transfer_source_at(m.point, psi, with_shape ? &shape : nullptr, mu_s_t, s.nu_of[j],
                                                   b.transfer_mie ? &peak : nullptr);
      if (b.transfer_mie) light.ms_peak[j] += m.weight * peak;
    }
  }
}

// The row's texels from its sums (single scattering of a ray across the shadow's edge
// integrated piece by piece here), or the orders resampled from multiple.table.
void put_row_texels(const ScatteringBake& b, const TableRow& row, int y, const RowSuns& s, RowLight& light,
                    std::vector<float>& texels) {
  const AtmosphereParams& p = b.atmosphere.params();
  const ScatteringLut::RayWeights source_row =
      b.multiple.table ? b.multiple.table->ray_weights(row.r, row.mu, row.hits_ground) : ScatteringLut::RayWeights{};
  const int texel_count = b.width;
  for (int j = 0; j < texel_count; ++j) {
    const double mu_s = s.mu_s_of[j], nu = s.nu_of[j];
    float* out = &texels[(size_t(y) * b.width + j) * b.nq * 3];
    PhaseFreeSingle single;
    if (b.with_single && s.edge_inside[j]) {
      single = phase_free_single_scattering(b.atmosphere, row.r, row.mu, mu_s, nu, row.d, row.hits_ground, true);
    } else if (b.with_single) {
      if (p.rayleigh) single.rayleigh = light.sr[j] * p.rayleigh->scattering;
      if (p.mie) single.mie = light.sm[j] * p.mie->scattering;
    }
    Rgb ms_mie = light.ms_peak[j];
    if (b.multiple.table && b.source_multiple >= 0) {
      Rgb q[4];
      b.multiple.table->lookup(source_row, mu_s, nu, q);
      light.ms[j] = q[b.source_multiple];
      if (b.source_mie >= 0) ms_mie = q[b.source_mie];
    }
    size_t q = 0;
    auto put = [&](const Rgb& v) {
      for (int c = 0; c < 3; ++c) out[q * 3 + c] = static_cast<float>(std::max(v[c] * row.scale, 0.0));
      ++q;
    };
    if (b.with_single && p.rayleigh) put(single.rayleigh);
    if (b.with_single && p.mie) put(single.mie);
    if (b.with_multiple) put(light.ms[j]);
    if (b.source_mie >= 0 || b.transfer_mie) put(ms_mie);
  }
}

}  // namespace

ScatteringLut bake_scattering(const Atmosphere& atmosphere, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                              const MultipleSource& multiple, const BakeOptions& options, const char* stage,
                              bool with_single) {
  const AtmosphereParams& p = atmosphere.params();
  std::vector<ScatteringQuantity> quantities;
  if (with_single && p.rayleigh) quantities.push_back(ScatteringQuantity::rayleigh);
  if (with_single && p.mie) quantities.push_back(ScatteringQuantity::mie);
  const bool with_multiple = multiple.transfer || multiple.table;
  if (with_multiple) quantities.push_back(ScatteringQuantity::multiple);
  const int source_mie = multiple.table ? multiple.table->quantity_index(ScatteringQuantity::multiple_mie) : -1;
  // The fast mode's Mie peak (order 1's Mie light scattered again by Mie) is kept without its
  // kernel, like the orders' order 2.
  const bool transfer_mie = multiple.transfer && multiple.transfer->has_mie_peak() && p.mie;
  if (source_mie >= 0 || transfer_mie) quantities.push_back(ScatteringQuantity::multiple_mie);
  const int source_multiple = multiple.table ? multiple.table->quantity_index(ScatteringQuantity::multiple) : -1;
  const ScatteringBake b{atmosphere,   domain,       sizes,      multiple,          with_single,
                         with_multiple, transfer_mie, source_multiple, source_mie, quantities.size(),
                         sizes.nu * sizes.mu_s};
  std::vector<float> texels(size_t(b.width) * sizes.r * sizes.mu * b.nq * 3);
  parallel_for(sizes.r * sizes.mu, options, stage, [&](int y) {
    // The ray's nodes are taken once per row; the row's texels, sun by sun: those whose ray
    // crosses the shadow's edge are integrated piece by piece, the rest share the row's nodes.
    const TableRow row = table_row(domain, sizes, y);
    const RowNodes nodes = row_nodes(b, row);
    const RowSuns suns = row_suns(b, row);
    RowLight light(b.width);
    add_single_by_node(b, row, nodes, suns, light);
    if (multiple.transfer) add_transfer_by_node(b, row, nodes, suns, light);
    put_row_texels(b, row, y, suns, light, texels);
  });
  return ScatteringLut(domain, sizes, std::move(quantities), std::move(texels));
}

}  // namespace atmolut::detail
