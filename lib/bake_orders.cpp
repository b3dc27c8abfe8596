// The exact mode's orders of scattering (bake_orders_of_scattering): order 1 into a 4D table,
// then order by order the density J_n (orders_density.h) and its integral along every texel's
// ray, L_n, summed until an order adds little; on the side, the transfer table Psi_ms.
#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "atmolut/geometry.h"
#include "atmolut/parametrization.h"
#include "bake_grid.h"
#include "orders_density.h"
#include "parallel.h"
#include "scattering_bake.h"
#include "transfer_sums.h"

namespace atmolut::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// E_0: direct sunlight on the ground (point sun), by ground_mu_s.
std::vector<Rgb> direct_ground_irradiance(const Atmosphere& atmosphere) {
  const double R_g = atmosphere.params().bottom_radius;
  std::vector<Rgb> e(kGroundMuS);
  for (int j = 0; j < kGroundMuS; ++j)
    e[j] = atmosphere.transmittance_to_point_sun(R_g, ground_mu_s(j)) * std::max(ground_mu_s(j), 0.0);
  return e;
}

// Radiance of order 1 summed over the texels, for the stopping rule.
Rgb order_one_total(const AtmosphereParams& p, const ScatteringLut& single, const ScatteringDomain& domain,
                    const ScatteringSizes& sizes) {
  Rgb total(0.0);
  for (size_t y = 0; y < size_t(sizes.r) * sizes.mu; ++y) {
    const TableRow row = table_row(domain, sizes, int(y));
    for (int nu_i = 0; nu_i < sizes.nu; ++nu_i)
      for (int mu_s_i = 0; mu_s_i < sizes.mu_s; ++mu_s_i) {
        const double mu_s = table_mu_s(domain, sizes, mu_s_i);
        total += table_radiance(p, single, row.r, row.mu, mu_s, table_nu(sizes, row.mu, mu_s, nu_i), row.hits_ground) * row.scale;
      }
  }
  return total;
}

// The transfer table's sums over the orders (bake_orders_of_scattering's transfer): Psi, the
// last order's part of it, and the light's shape, as in the fast bake.
struct TransferOrders {
  int mu_s_texels, r_texels;
  double mu_s_min;
  std::vector<float> psi, psi_last;
  std::vector<double> shaped;

  TransferOrders(const AtmosphereParams& p, bool wanted, int mu_s_count, int r_count)
      : mu_s_texels(mu_s_count), r_texels(r_count), mu_s_min(transfer_mu_s_min(p)),
        psi(wanted ? size_t(mu_s_count) * r_count * 3 : 0, 0.0f), psi_last(psi.size(), 0.0f),
        shaped(wanted ? psi.size() * kTransferQuantities : 0, 0.0) {}

  // The mean over the sphere of the light of order n - 1 (and the ground's reflection of order
  // n - 2): J_n averaged over view directions is sigma_s times this.
  void add_order(const Atmosphere& atmosphere, const IncomingLight& incoming, const BakeOptions& options,
                 const std::string& stage) {
    const AtmosphereParams& p = atmosphere.params();
    const double R_g = p.bottom_radius, R_t = p.top_radius;
    parallel_for(r_texels, options, stage, [&](int ri) {
      std::vector<Direction> dirs;
      for (int mi = 0; mi < mu_s_texels; ++mi) {
        double r, mu_s;
        sun_angle_r_mu_s_from_index(R_g, R_t, mu_s_min, {double(mi), double(ri)}, mu_s_texels, r_texels, r, mu_s);
        sphere_directions(r, R_g, 8, kDensityAzimuths, false, true, dirs);
        Rgb mean(0.0);
        double* sums = &shaped[(size_t(ri) * mu_s_texels + mi) * kTransferQuantities * 3];
        for (const Direction& dir : dirs) {
          const Rgb l = incoming(r, mu_s, dir) * (dir.weight / (4.0 * kPi));
          mean += l;
          add_shaped_light(sums, l, dir.mu, dir.sin_theta * dir.cos_phi);
        }
        for (int c = 0; c < 3; ++c) {
          psi[(size_t(ri) * mu_s_texels + mi) * 3 + c] += static_cast<float>(mean[c]);
          psi_last[(size_t(ri) * mu_s_texels + mi) * 3 + c] = static_cast<float>(mean[c]);
        }
      }
    });
  }

  SunAngleTable table(const AtmosphereParams& p) const {
    return SunAngleTable(SunAngleTableKind::multiple_transfer, p.bottom_radius, p.top_radius, mu_s_min, mu_s_texels, r_texels,
                         shaped_texels(std::vector<double>(psi.begin(), psi.end()), shaped), kTransferQuantities);
  }
};

// L_n on row y of the table: the density integrated along the row's ray for each of its suns,
// into `order` (nq_order quantities a texel, as density_table's).
void integrate_density_row(const Atmosphere& atmosphere, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                           const ScatteringLut& density_table, size_t nq_order, int y, std::vector<float>& order) {
  const AtmosphereParams& p = atmosphere.params();
  const int width = sizes.nu * sizes.mu_s;
  const TableRow row = table_row(domain, sizes, y);
  std::vector<CachedNode> cached;
  cache_ray_nodes(atmosphere, row.r, row.mu, row.d, row.hits_ground, cached);
  std::vector<ScatteringLut::RayWeights> at_node(cached.size());
  for (size_t k = 0; k < cached.size(); ++k)
    at_node[k] = density_table.ray_weights(cached[k].r_t, mu_at(row.r, row.mu, cached[k].t, cached[k].r_t), row.hits_ground);
  // The density's scattering coefficients back at each node (see the density's texels).
  std::vector<Rgb> node_scale[2];
  for (size_t i = 0; i < nq_order; ++i)
    for (const CachedNode& node : cached) {
      const Rgb sigma = i == 0 ? node.scattering : p.mie->scattering * node.densities[ComponentId::mie];
      node_scale[i].push_back(sigma * node.to_start * node.weight);
    }
  for (int nu_i = 0; nu_i < sizes.nu; ++nu_i) {
    for (int mu_s_i = 0; mu_s_i < sizes.mu_s; ++mu_s_i) {
      const double mu_s = table_mu_s(domain, sizes, mu_s_i);
      const double nu = table_nu(sizes, row.mu, mu_s, nu_i);
      Rgb l[2] = {Rgb(0.0), Rgb(0.0)};
      for (size_t k = 0; k < cached.size(); ++k) {
        const CachedNode& node = cached[k];
        Rgb q[2];
        density_table.lookup(at_node[k], mu_s_at(row.r, mu_s, nu, node.t, node.r_t), nu, q);
        for (size_t i = 0; i < nq_order; ++i) l[i] += q[i] * node_scale[i][k];
      }
      float* out = &order[(size_t(y) * width + nu_i * sizes.mu_s + mu_s_i) * 3 * nq_order];
      for (size_t i = 0; i < nq_order; ++i)
        for (int c = 0; c < 3; ++c) out[i * 3 + c] = static_cast<float>(std::max(l[i][c] * row.scale, 0.0));
    }
  }
}

// Adds order n's light (nq_order quantities a texel) to the sum of the orders; with sum_mie
// (order 2, keep_kernel_free), its kernel-free part goes there instead. Returns the light the
// order adds over the table, for the stopping rule, which adds the kernel-free part as is (K is
// about 1 on average over the sphere).
Rgb add_order(const std::vector<float>& order, size_t nq_order, std::vector<float>& sum, std::vector<float>* sum_mie) {
  const size_t texel_count = sum.size() / 3;
  Rgb added(0.0);
  if (sum_mie) sum_mie->assign(texel_count * 3, 0.0f);
  for (size_t i = 0; i < texel_count; ++i)
    for (int c = 0; c < 3; ++c) {
      sum[i * 3 + c] += order[i * 3 * nq_order + c];
      added[c] += order[i * 3 * nq_order + c];
      if (sum_mie) {
        (*sum_mie)[i * 3 + c] = order[i * 6 + 3 + c];
        added[c] += order[i * 6 + 3 + c];
      }
    }
  return added;
}

// Whether the order added less than 0.1 % of the light so far in every channel.
bool order_is_small(const Rgb& added, const Rgb& total) {
  bool small = true;
  for (int c = 0; c < 3; ++c)
    if (added[c] > 1e-3 * total[c]) small = false;
  return small;
}

// Past the cap on the orders (an optically thick atmosphere, where auto did not converge): the
// rest as a geometric series of the last order `last` (Hillaire's series, late), into the sum of
// the orders and the transfer's Psi.
void add_orders_tail(const Rgb& added, const Rgb& added_before, const ScatteringLut& last, std::vector<float>& sum,
                     TransferOrders& transfer) {
  const size_t texel_count = sum.size() / 3;
  for (int c = 0; c < 3; ++c) {
    const double tail = geometric_tail_factor(added[c], added_before[c]);
    for (size_t i = 0; i < texel_count; ++i) sum[i * 3 + c] += float(tail * last.texels()[i * 3 * last.quantities().size() + c]);
    for (size_t i = 0; i < transfer.psi.size() / 3; ++i) transfer.psi[i * 3 + c] += float(tail * transfer.psi_last[i * 3 + c]);
  }
}

// The returned table: single scattering per component and the sum of orders >= 2 (and order
// 2's kernel-free Mie-by-Mie light, where kept).
ScatteringLut orders_table(const ScatteringDomain& domain, const ScatteringSizes& sizes, const ScatteringLut& single,
                           const std::vector<float>& sum, const std::vector<float>& sum_mie) {
  const size_t texel_count = sum.size() / 3;
  const size_t nq_in = single.quantities().size();
  std::vector<ScatteringQuantity> quantities = single.quantities();
  quantities.push_back(ScatteringQuantity::multiple);
  if (!sum_mie.empty()) quantities.push_back(ScatteringQuantity::multiple_mie);
  const size_t nq = quantities.size();
  std::vector<float> texels(texel_count * nq * 3);
  for (size_t i = 0; i < texel_count; ++i) {
    for (size_t q = 0; q < nq_in; ++q)
      for (int c = 0; c < 3; ++c) texels[(i * nq + q) * 3 + c] = single.texels()[(i * nq_in + q) * 3 + c];
    for (int c = 0; c < 3; ++c) texels[(i * nq + nq_in) * 3 + c] = sum[i * 3 + c];
    if (!sum_mie.empty())
      for (int c = 0; c < 3; ++c) texels[(i * nq + nq_in + 1) * 3 + c] = sum_mie[i * 3 + c];
  }
  return ScatteringLut(domain, sizes, std::move(quantities), std::move(texels));
}

}  // namespace

ScatteringLut bake_orders_of_scattering(const Atmosphere& atmosphere, const ScatteringDomain& domain,
                                        const ScatteringSizes& sizes, int orders, const BakeOptions& options,
                                        int& orders_done, SunAngleTable* transfer, int transfer_mu_s,
                                        int transfer_r) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius;
  const ScatteringLut single = bake_scattering(atmosphere, domain, sizes, {}, options, "orders of scattering: order 1");
  const int max_order = orders > 0 ? orders : 16;
  const size_t texel_count = size_t(sizes.nu) * sizes.mu_s * sizes.mu * sizes.r;
  std::vector<float> sum(texel_count * 3, 0.0f);
  orders_done = 1;
  if (max_order < 2) return single;

  // E_0: direct sunlight on the ground (point sun); E_1: the single-scattered sky's.
  std::vector<Rgb> e_prev2 = direct_ground_irradiance(atmosphere), e_prev1;
  const OrderOne one(atmosphere, single);
  const OrderKernels kernels(p);
  e_prev1 = ground_irradiance(R_g, [&](double mu, double mu_s, double nu) { return one.light(R_g, mu, mu_s, nu, false); });
  Rgb total = order_one_total(p, single, domain, sizes);

  ScatteringLut previous;  // L_{n-1} for n > 2: multiple, and for n = 3 multiple_mie (kernel-free)
  const DensityGrid grid(p, domain, sizes, kernels.split_mie, options);
  std::vector<float> sum_mie;  // order 2's Mie-by-Mie light without its kernel (split_mie)
  TransferOrders transfer_sums(p, transfer != nullptr, transfer_mu_s, transfer_r);
  Rgb added_before(0.0);
  for (int n = 2; n <= max_order; ++n) {
    const IncomingLight incoming{n, one, previous, e_prev2};
    // J_n over the same grid as L: J is continuous across the horizon, but its mu axis must
    // resolve the bright horizon band that Mie scattering forwards into near-horizontal views
    // at a low sun.
    // Order 2's Mie-by-Mie term is kept without its kernel K(nu_v) in a second quantity (and so
    // in the orders' tables and the stored table: multiple_mie): K is too sharp about the sun
    // for the tables' sun and azimuth axes, the rest is smooth.
    const bool keep_kernel_free = n == 2 && kernels.split_mie;
    const size_t nq_order = keep_kernel_free ? 2 : 1;
    const std::string stage_j = "orders of scattering: density of order " + std::to_string(n);
    const ScatteringLut density_table =
        bake_density(atmosphere, domain, sizes, grid, kernels, incoming, keep_kernel_free, options, stage_j);
    if (transfer) transfer_sums.add_order(atmosphere, incoming, options, stage_j);

    // L_n: the density integrated along every texel's ray.
    std::vector<float> order(texel_count * 3 * nq_order);
    const std::string stage_l = "orders of scattering: order " + std::to_string(n);
    parallel_for(sizes.r * sizes.mu, options, stage_l,
                 [&](int y) { integrate_density_row(atmosphere, domain, sizes, density_table, nq_order, y, order); });
    const Rgb added = add_order(order, nq_order, sum, keep_kernel_free ? &sum_mie : nullptr);
    total += added;
    std::vector<ScatteringQuantity> order_quantities = {ScatteringQuantity::multiple};
    if (keep_kernel_free) order_quantities.push_back(ScatteringQuantity::multiple_mie);
    previous = ScatteringLut(domain, sizes, order_quantities, std::move(order));
    orders_done = n;
    if (orders == 0 && order_is_small(added, total)) break;
    if (orders == 0 && n == max_order && n > 3) add_orders_tail(added, added_before, previous, sum, transfer_sums);
    added_before = added;
    if (n == max_order) break;
    // Ground irradiance of this order, for the reflection in order n + 2.
    std::vector<Rgb> e_n = ground_irradiance(
        R_g, [&](double mu, double mu_s, double nu) { return previous_order_light(p, previous, R_g, mu, mu_s, nu, false); });
    e_prev2 = std::move(e_prev1);
    e_prev1 = std::move(e_n);
  }

  if (transfer) *transfer = transfer_sums.table(p);
  return orders_table(domain, sizes, single, sum, sum_mie);
}

}  // namespace atmolut::detail
