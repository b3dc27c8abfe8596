#include "atmolut/optical_depth_lut.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "atmolut/parametrization.h"
#include "fast_exp.h"
#include "parallel.h"
#include "quadrature.h"
#include "ray_partition.h"

namespace atmolut {

OpticalDepthLut::OpticalDepthLut(double bottom_radius, double top_radius, int mu_texels, int r_texels,
                                 std::vector<ComponentId> channels, std::vector<float> texels)
    : bottom_radius_(bottom_radius),
      top_radius_(top_radius),
      mu_texels_(mu_texels),
      r_texels_(r_texels),
      channels_(std::move(channels)),
      texels_(std::move(texels)) {
  shell_h_ = horizon_distance(top_radius_, bottom_radius_);
  if (mu_texels_ < 2 || r_texels_ < 2) throw Error("optical-depth LUT: each axis needs at least 2 texels");
  if (channels_.size() > size_t(kComponentCount))
    throw Error("optical-depth LUT: " + std::to_string(channels_.size()) + " channels, at most one per component (" +
                std::to_string(kComponentCount) + ")");
  if (texels_.size() != size_t(mu_texels_) * r_texels_ * channels_.size())
    throw Error("optical-depth LUT: " + std::to_string(texels_.size()) + " values for " +
                std::to_string(mu_texels_) + " x " + std::to_string(r_texels_) + " texels x " +
                std::to_string(channels_.size()) + " channels");
  log_texels_.resize(texels_.size());
  // A zero column (a ray that misses the ozone layer, say) is -inf: a lookup sees it in the
  // same cache line as the others and blends that corner linearly instead.
  for (size_t i = 0; i < texels_.size(); ++i)
    log_texels_[i] = texels_[i] > 0.0f ? std::log(texels_[i]) : -std::numeric_limits<float>::infinity();
  log_texels_.resize(texels_.size() + 4, 0.0f);  // padding for the lookup's four-wide loads
}

OpticalDepthLut::RadiusRow OpticalDepthLut::radius_row(double r) const {
  RadiusRow row;
  row.r = clamp_radius(r, bottom_radius_, top_radius_);
  row.rho = horizon_distance(row.r, bottom_radius_);
  row.mu_axis = transmittance_mu_axis(top_radius_, row.r, row.rho, shell_h_, mu_texels_);
  const double v = transmittance_v_from_rho(row.rho, shell_h_, r_texels_);
  // GL bilinear filtering with clamp-to-edge: texel i's centre is at (i + 0.5) / n.
  const double y = v * r_texels_ - 0.5, fy0 = std::floor(y);
  row.fy = static_cast<float>(y - fy0);
  row.y0 = std::clamp(static_cast<int>(fy0), 0, r_texels_ - 1);
  row.y1 = std::min(row.y0 + 1, r_texels_ - 1);
  return row;
}

Columns OpticalDepthLut::column_to_top(double r, double mu) const { return column_to_top(radius_row(r), mu); }

Columns OpticalDepthLut::column_to_top(const RadiusRow& row, double mu) const {
  return column_at(row, row.mu_axis.position(mu));
}

Columns OpticalDepthLut::column_to_top_at_distance(const RadiusRow& row, double d) const {
  return column_at(row, row.mu_axis.position_at_distance(d));
}

void OpticalDepthLut::channel_columns_to_top_at_distance(const RadiusRow& row, double d, float (&columns)[4]) const {
  channel_columns_at(row, row.mu_axis.position_at_distance(d), columns);
}

Columns OpticalDepthLut::column_at(const RadiusRow& row, double x) const {
  Columns out;
  float columns[4];
  channel_columns_at(row, x, columns);
  for (size_t k = 0; k < channels_.size(); ++k) out[channels_[k]] = columns[k];
  return out;
}

void OpticalDepthLut::channel_columns_at(const RadiusRow& row, double x, float (&out)[4]) const {
  for (float& c : out) c = 0.0f;
  if (channels_.empty()) return;
  // GL bilinear filtering with clamp-to-edge: the position is in [0, n - 1], so no clamp.
  const int x0 = std::min(static_cast<int>(x), mu_texels_ - 2), x1 = x0 + 1;
  const double fx = x - x0;
  const int y0 = row.y0, y1 = row.y1;
  const double fy = row.fy;
  const size_t nc = channels_.size();
  const size_t i00 = (size_t(y0) * mu_texels_ + x0) * nc, i01 = (size_t(y0) * mu_texels_ + x1) * nc;
  const size_t i10 = (size_t(y1) * mu_texels_ + x0) * nc, i11 = (size_t(y1) * mu_texels_ + x1) * nc;
  const float *l00 = &log_texels_[i00], *l01 = &log_texels_[i01], *l10 = &log_texels_[i10], *l11 = &log_texels_[i11];
  // Bilinear in log(column): columns vary exponentially with the lowest altitude a ray reaches,
  // which a linear blend across the horizon band gets wrong; the log blend is exact for one
  // exponential layer along mu. Where a corner is 0 (-inf here; the ozone column of a ray that
  // stays above the layer) that channel blends linearly instead. Single precision: the texels
  // are floats. All channels at once, four wide: the loads run past the texel's channels into
  // the next texel (or the padding), and those lanes are dropped.
  const float gx = static_cast<float>(fx), gy = static_cast<float>(fy);
  detail::Float4 a, b, c, d;
  std::memcpy(&a, l00, sizeof a);
  std::memcpy(&b, l01, sizeof b);
  std::memcpy(&c, l10, sizeof c);
  std::memcpy(&d, l11, sizeof d);
  const detail::Float4 row0 = a + gx * (b - a), row1 = c + gx * (d - c);
  detail::Float4 columns = detail::exp4(row0 + gy * (row1 - row0));
  const detail::Float4 lowest = detail::min4(detail::min4(a, b), detail::min4(c, d));  // per channel
  bool all_positive = true;
  for (size_t k = 0; k < nc; ++k) all_positive &= lowest[static_cast<int>(k)] > -std::numeric_limits<float>::infinity();
  if (!all_positive) {
    const detail::Float4 ea = detail::exp4(a), eb = detail::exp4(b), ec = detail::exp4(c), ed = detail::exp4(d);
    const detail::Float4 lin0 = ea + gx * (eb - ea), lin1 = ec + gx * (ed - ec);
    columns = detail::where_above_minus_inf(lowest, columns, lin0 + gy * (lin1 - lin0));
  }
  for (size_t k = 0; k < nc; ++k) out[k] = columns[static_cast<int>(k)];
}

Columns OpticalDepthLut::ray_start_column(double r, double mu, bool ray_hits_ground) const {
  return column_to_top(clamp_radius(r, bottom_radius_, top_radius_), ray_hits_ground ? -mu : mu);
}

Columns OpticalDepthLut::column_along_from(const Columns& start_column, double r, double mu, double d,
                                           bool ray_hits_ground) const {
  r = clamp_radius(r, bottom_radius_, top_radius_);
  const double r_d = clamp_radius(radius_at(r, mu, d), bottom_radius_, top_radius_);
  const double mu_d = mu_at(r, mu, d, r_d);
  Columns c = ray_hits_ground ? column_to_top(r_d, -mu_d) - start_column : start_column - column_to_top(r_d, mu_d);
  for (double& v : c.m) v = std::max(v, 0.0);
  return c;
}

Columns OpticalDepthLut::column_along(double r, double mu, double d, bool ray_hits_ground) const {
  return column_along_from(ray_start_column(r, mu, ray_hits_ground), r, mu, d, ray_hits_ground);
}

Columns baked_columns(const AtmosphereParams& params, double r, double mu, double d) {
  // 10 nodes a piece: about 1e-7 relative against the reference, far below the table's
  // interpolation error.
  static const detail::GaussLegendre rule(10);
  Columns total;
  if (!(d > 0.0)) return total;
  // Reused per thread: a bake calls this once per texel, and allocation would dominate.
  thread_local std::vector<detail::RayNode> nodes;
  nodes.clear();
  detail::add_graded_ray_nodes(params, r, mu, 0.0, d, rule, nodes);
  for (const detail::RayNode& n : nodes)
    total += densities_at_altitude(params, radius_at(r, mu, n.t) - params.bottom_radius) * n.weight;
  return total;
}

OpticalDepthLut bake_optical_depth_lut(const AtmosphereParams& params, const BakeOptions& options) {
  const int nmu = params.luts.transmittance_mu, nr = params.luts.transmittance_r;
  const std::vector<ComponentId> channels = params.modelled_components();
  const size_t nc = channels.size();
  std::vector<float> texels(size_t(nmu) * nr * nc);
  detail::parallel_for(nr, options, "optical depth", [&](int ri) {
    for (int mi = 0; mi < nmu; ++mi) {
      double r, mu;
      transmittance_r_mu_from_uv(params.bottom_radius, params.top_radius,
                                 {(mi + 0.5) / nmu, (ri + 0.5) / nr}, nmu, nr, r, mu);
      const Columns c = baked_columns(params, r, mu, distance_to_top_boundary(r, mu, params.top_radius));
      for (size_t k = 0; k < nc; ++k) texels[(size_t(ri) * nmu + mi) * nc + k] = static_cast<float>(c[channels[k]]);
    }
  });
  return OpticalDepthLut(params.bottom_radius, params.top_radius, nmu, nr, channels, std::move(texels));
}

}  // namespace atmolut
