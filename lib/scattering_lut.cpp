#include "atmolut/scattering_lut.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/exponential.hpp>

#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "atmolut/names.h"
#include "atmolut/parametrization.h"
#include "fast_exp.h"

namespace atmolut {

namespace {
// Log of every value, floored at 1e-12 of the maximum of its channel (values interleaved with
// stride `channels`): a fully shadowed texel blends as "a trillion times darker", not as -inf.
std::vector<float> floored_logs(const std::vector<float>& values, size_t channels) {
  std::vector<float> floor(channels, 0.0f);
  for (size_t i = 0; i < values.size(); ++i) floor[i % channels] = std::max(floor[i % channels], values[i]);
  for (float& f : floor) f = std::max(f * 1e-12f, 1e-37f);
  std::vector<float> logs(values.size());
  for (size_t i = 0; i < values.size(); ++i) logs[i] = std::log(std::max(values[i], floor[i % channels]));
  return logs;
}
}  // namespace

const char* quantity_name(ScatteringQuantity q) { return name_of(q); }

const char* table_kind_name(SunAngleTableKind kind) { return name_of(kind); }

ScatteringLut::ScatteringLut(ScatteringDomain domain, ScatteringSizes sizes, std::vector<ScatteringQuantity> quantities,
                             std::vector<float> texels, bool normalized)
    : domain_(domain),
      sizes_(sizes),
      quantities_(std::move(quantities)),
      texels_(std::move(texels)),
      normalized_(normalized) {
  if (sizes_.nu < 2 || sizes_.mu_s < 2 || sizes_.mu < 4 || sizes_.mu % 2 != 0 || sizes_.r < 1)
    throw Error("scattering LUT: axes need nu >= 2, mu_s >= 2, an even mu >= 4 and r >= 1 texels");
  if (!(domain_.r_min >= domain_.bottom_radius && domain_.r_max <= domain_.top_radius && domain_.r_min <= domain_.r_max))
    throw Error("scattering LUT: radius range outside the shell");
  if ((domain_.r_min == domain_.r_max) != (sizes_.r == 1))
    throw Error("scattering LUT: one r texel exactly when the table covers one altitude");
  const size_t expected = size_t(width()) * height() * quantities_.size() * 3;
  if (texels_.size() != expected)
    throw Error("scattering LUT: " + std::to_string(texels_.size()) + " values, expected " + std::to_string(expected));
  if (quantities_.empty() || quantities_.size() > 4) throw Error("scattering LUT: 1 to 4 quantities");
  log_texels_ = floored_logs(texels_, quantities_.size() * 3);
  log_texels_.resize(log_texels_.size() + 4, 0.0f);  // padding for the lookup's four-wide loads
  mu_s_axis_ = scattering_mu_s_axis(domain_.bottom_radius, domain_.top_radius, domain_.mu_s_min);
  const double R_g = domain_.bottom_radius;
  rho_min_ = horizon_distance(domain_.r_min, R_g);
  rho_max_ = horizon_distance(domain_.r_max, R_g);
  shell_h_ = horizon_distance(domain_.top_radius, R_g);
}

int ScatteringLut::quantity_index(ScatteringQuantity q) const {
  for (size_t i = 0; i < quantities_.size(); ++i)
    if (quantities_[i] == q) return static_cast<int>(i);
  return -1;
}

namespace {
// Lower texel and weight of a texel-index position, clamped to [first, last].
struct AxisWeight {
  int i0, i1;
  double w;  // weight of i1
};
AxisWeight axis_weight(double index, int first, int last) {
  index = std::clamp(index, double(first), double(last));
  const int i0 = std::min(static_cast<int>(std::floor(index)), last);
  const int i1 = std::min(i0 + 1, last);
  return {i0, i1, index - i0};
}
}  // namespace

ScatteringLut::RadiusWeights ScatteringLut::radius_weights(double r) const {
  const double R_g = domain_.bottom_radius;
  // A camera outside the covered radii is looked up at the nearest covered one (the query says
  // how many rows were clamped); the geometry of mu is taken at that radius too, so a ray never
  // changes halves.
  RadiusWeights out;
  out.r = clamp_radius(r, domain_.r_min, domain_.r_max);
  out.rho = horizon_distance(out.r, R_g);
  out.mu_h = scattering_horizon_mu(R_g, out.r, out.rho);
  const AxisWeight wr = axis_weight(scattering_x_r_from_rho(out.rho, rho_min_, rho_max_) * (sizes_.r - 1), 0, sizes_.r - 1);
  out.r0 = wr.i0;
  out.r1 = wr.i1;
  out.wr = static_cast<float>(wr.w);
  return out;
}

ScatteringLut::RayWeights ScatteringLut::ray_weights(double r, double mu, bool ray_hits_ground) const {
  return ray_weights(radius_weights(r), mu, ray_hits_ground);
}

ScatteringLut::RayWeights ScatteringLut::ray_weights(const RadiusWeights& at, double mu, bool ray_hits_ground,
                                                     double distance) const {
  const double R_g = domain_.bottom_radius, R_t = domain_.top_radius;
  // The ray's mu clamped to its half at the horizon, and its distance to the boundary it reaches:
  // both the mu axis and the length factor take them. A mu inside its half keeps the caller's
  // distance (scattering_ray would give the same).
  const bool inside_half = mu >= -1.0 && mu <= 1.0 && (ray_hits_ground ? mu <= at.mu_h : mu >= at.mu_h);
  const ScatteringRay ray = distance >= 0.0 && inside_half ? ScatteringRay{mu, distance}
                                                            : scattering_ray(R_g, R_t, at.r, at.rho, mu, ray_hits_ground);
  RayWeights out;
  out.mu = ray.mu;
  const int half = sizes_.mu / 2;
  const double mu_index =
      scattering_mu_index_from_distance(R_g, R_t, at.r, at.rho, shell_h_, ray.d, ray_hits_ground, sizes_.mu);
  const AxisWeight wm = ray_hits_ground ? axis_weight(mu_index, 0, half - 1) : axis_weight(mu_index, half, sizes_.mu - 1);
  out.r0 = at.r0;
  out.r1 = at.r1;
  out.wr = at.wr;
  out.mu0 = wm.i0;
  out.mu1 = wm.i1;
  out.wmu = static_cast<float>(wm.w);
  if (normalized_) out.factor = ray_length_factor(R_g, R_t, ray.d);
  return out;
}

ScatteringLut::SunWeights ScatteringLut::sun_weights(double mu_s) const {
  const AxisWeight ws = axis_weight(mu_s_axis_.x(mu_s) * (sizes_.mu_s - 1), 0, sizes_.mu_s - 1);
  return {ws.i0, ws.i1, static_cast<float>(ws.w)};
}

void ScatteringLut::lookup(double r, double mu, double mu_s, double nu, bool ray_hits_ground, Rgb* out) const {
  lookup(ray_weights(r, mu, ray_hits_ground), mu_s, nu, out);
}

namespace {
// The 16-texel blend in log space of NV values per texel (3 per quantity), four at a time: the
// loads run up to 3 values past a texel's own (into the next texel, or the table's padding) and
// those lanes are dropped. The two mu_s neighbours of each (r, mu, nu) corner are `ds` values
// apart; corners of zero weight (an axis exactly on a texel, a one-altitude table) are skipped.
template <int NV>
void blend_logs(const float* logs, const size_t (&corner)[8], const float (&weight)[8], size_t ds, float f_s1,
                detail::Float4* acc) {
  constexpr int kVectors = (NV + 3) / 4;
  const float f_s0 = 1.0f - f_s1;
  for (int j = 0; j < 8; ++j) {
    if (weight[j] == 0.0f) continue;
    const float* t = logs + corner[j];
    const float w0 = weight[j] * f_s0, w1 = weight[j] * f_s1;
    for (int v = 0; v < kVectors; ++v) {
      detail::Float4 a, b;
      std::memcpy(&a, t + 4 * v, sizeof a);
      std::memcpy(&b, t + ds + 4 * v, sizeof b);
      acc[v] += w0 * a + w1 * b;
    }
  }
}

// The same for N texels without mu_s pairs (a Slice's).
template <int NV, int N>
void blend_logs(const float* logs, const size_t (&corner)[N], const float (&weight)[N], detail::Float4* acc) {
  constexpr int kVectors = (NV + 3) / 4;
  for (int j = 0; j < N; ++j) {
    const float* t = logs + corner[j];
    for (int v = 0; v < kVectors; ++v) {
      detail::Float4 a;
      std::memcpy(&a, t + 4 * v, sizeof a);
      acc[v] += weight[j] * a;
    }
  }
}

// exp of the blended logs, each quantity's colour with its weight summed, times the ray's factor.
// The values lie (q0 r, g, b, q1 r | q1 g, b, q2 r, g | q2 b, q3 r, g, b): each vector is weighted
// lane by lane, and the channels gathered after. Lanes past the quantities (the next texel's
// logs, or 0) are finite, and their weight is 0.
Rgb weighted_sum_of_exps(const detail::Float4 (&acc)[3], size_t quantities, const float (&weights)[4], double factor) {
  float w[4] = {};
  for (size_t q = 0; q < quantities; ++q) w[q] = weights[q];
  const detail::Float4 lane_weights[3] = {{w[0], w[0], w[0], w[1]}, {w[1], w[1], w[2], w[2]}, {w[2], w[3], w[3], w[3]}};
  detail::Float4 p[3] = {};
  for (size_t v = 0; v < (quantities * 3 + 3) / 4; ++v) p[v] = detail::exp4(acc[v]) * lane_weights[v];
  return Rgb(p[0][0] + p[0][3] + p[1][2] + p[2][1], p[0][1] + p[1][0] + p[1][3] + p[2][2],
             p[0][2] + p[1][1] + p[2][0] + p[2][3]) *
         factor;
}

// Slice's blend: per (mu, nu) texel the 4 (r, mu_s) corners of NV values each (blend_logs; only
// NV values are stored).
template <int NV>
void blend_slice(const float* logs, const ScatteringSizes& sizes, const int (&r_i)[2], const int (&s_i)[2],
                 const float (&w)[4], float* out) {
  constexpr int kVectors = (NV + 3) / 4;
  const size_t width = size_t(sizes.nu) * sizes.mu_s;
  for (int mu = 0; mu < sizes.mu; ++mu)
    for (int nu = 0; nu < sizes.nu; ++nu) {
      size_t corner[4];
      for (int j = 0; j < 4; ++j)
        corner[j] = ((size_t(r_i[j >> 1]) * sizes.mu + mu) * width + size_t(nu) * sizes.mu_s + s_i[j & 1]) * NV;
      detail::Float4 acc[kVectors] = {};
      blend_logs<NV, 4>(logs, corner, w, acc);
      std::memcpy(out + (size_t(mu) * sizes.nu + nu) * NV, acc, NV * sizeof(float));
    }
}
}  // namespace

ScatteringLut::Slice ScatteringLut::slice(const RadiusWeights& at, const SunWeights& sun) const {
  const size_t stride = quantities_.size() * 3;
  Slice out;
  out.logs.assign(size_t(sizes_.mu) * sizes_.nu * stride + 4, 0.0f);
  const float w[4] = {(1.0f - at.wr) * (1.0f - sun.w), (1.0f - at.wr) * sun.w, at.wr * (1.0f - sun.w), at.wr * sun.w};
  const int r_i[2] = {at.r0, at.r1}, s_i[2] = {sun.i0, sun.i1};
  switch (stride) {
    case 3: blend_slice<3>(log_texels_.data(), sizes_, r_i, s_i, w, out.logs.data()); break;
    case 6: blend_slice<6>(log_texels_.data(), sizes_, r_i, s_i, w, out.logs.data()); break;
    case 9: blend_slice<9>(log_texels_.data(), sizes_, r_i, s_i, w, out.logs.data()); break;
    default: blend_slice<12>(log_texels_.data(), sizes_, r_i, s_i, w, out.logs.data()); break;
  }
  return out;
}

Rgb ScatteringLut::lookup_weighted(const Slice& slice, const RayWeights& ray, double mu_s, double nu,
                                   const float (&weights)[4]) const {
  const size_t stride = quantities_.size() * 3;
  const AxisWeight wn = axis_weight(scattering_x_nu(ray.mu, mu_s, nu) * (sizes_.nu - 1), 0, sizes_.nu - 1);
  const float fn1 = static_cast<float>(wn.w);
  size_t corner[4];
  float weight[4];
  for (int j = 0; j < 4; ++j) {
    const bool b = j & 2, c = j & 1;
    corner[j] = (size_t(b ? ray.mu1 : ray.mu0) * sizes_.nu + size_t(c ? wn.i1 : wn.i0)) * stride;
    weight[j] = (b ? ray.wmu : 1.0f - ray.wmu) * (c ? fn1 : 1.0f - fn1);
  }
  detail::Float4 acc[3] = {};
  switch (stride) {
    case 3: blend_logs<3, 4>(slice.logs.data(), corner, weight, acc); break;
    case 6: blend_logs<6, 4>(slice.logs.data(), corner, weight, acc); break;
    case 9: blend_logs<9, 4>(slice.logs.data(), corner, weight, acc); break;
    default: blend_logs<12, 4>(slice.logs.data(), corner, weight, acc); break;
  }
  return weighted_sum_of_exps(acc, quantities_.size(), weights, ray.factor);
}

void ScatteringLut::lookup(const RayWeights& ray, double mu_s, double nu, Rgb* out) const {
  lookup(ray, sun_weights(mu_s), mu_s, nu, out);
}

void ScatteringLut::lookup(const RayWeights& ray, const SunWeights& ws, double mu_s, double nu, Rgb* out) const {
  float logs[12];
  blend(ray, ws, mu_s, nu, logs);
  detail::Float4 acc[3];
  std::memcpy(acc, logs, sizeof acc);
  float values[12];
  for (size_t v = 0; v < (quantities_.size() * 3 + 3) / 4; ++v) {
    const detail::Float4 e = detail::exp4(acc[v]);
    for (int i = 0; i < 4; ++i) values[4 * v + i] = e[i];
  }
  for (size_t q = 0; q < quantities_.size(); ++q)
    out[q] = Rgb(values[3 * q], values[3 * q + 1], values[3 * q + 2]) * ray.factor;
}

Rgb ScatteringLut::lookup_weighted(const RayWeights& ray, const SunWeights& ws, double mu_s, double nu,
                                   const float (&weights)[4]) const {
  float logs[12];
  blend(ray, ws, mu_s, nu, logs);
  detail::Float4 acc[3];
  std::memcpy(acc, logs, sizeof acc);
  return weighted_sum_of_exps(acc, quantities_.size(), weights, ray.factor);
}

void ScatteringLut::blend(const RayWeights& ray, const SunWeights& ws, double mu_s, double nu, float (&logs)[12]) const {
  const size_t nq = quantities_.size(), stride = nq * 3;
  const AxisWeight wn = axis_weight(scattering_x_nu(ray.mu, mu_s, nu) * (sizes_.nu - 1), 0, sizes_.nu - 1);
  // The 8 (r, mu, nu) corners: offset of their lower mu_s texel, and weight.
  size_t corner[8];
  float weight[8];
  const float fn1 = static_cast<float>(wn.w);
  const int w = width();
  for (int j = 0; j < 8; ++j) {
    const bool a = j & 4, b = j & 2, c = j & 1;
    const size_t texel = size_t((a ? ray.r1 : ray.r0) * sizes_.mu + (b ? ray.mu1 : ray.mu0)) * w +
                         size_t(c ? wn.i1 : wn.i0) * sizes_.mu_s + ws.i0;
    corner[j] = texel * stride;
    weight[j] = (a ? ray.wr : 1.0f - ray.wr) * (b ? ray.wmu : 1.0f - ray.wmu) * (c ? fn1 : 1.0f - fn1);
  }
  const size_t ds = size_t(ws.i1 - ws.i0) * stride;
  const float fs1 = ws.w;
  // Accumulated in float (the texels are float): up to 4 quantities, 12 values.
  detail::Float4 acc[3] = {};
  switch (stride) {
    case 3: blend_logs<3>(log_texels_.data(), corner, weight, ds, fs1, acc); break;
    case 6: blend_logs<6>(log_texels_.data(), corner, weight, ds, fs1, acc); break;
    case 9: blend_logs<9>(log_texels_.data(), corner, weight, ds, fs1, acc); break;
    default: blend_logs<12>(log_texels_.data(), corner, weight, ds, fs1, acc); break;
  }
  std::memcpy(logs, acc, sizeof logs);
}

SunAngleTable::RadiusWeights SunAngleTable::radius_weights(double r) const {
  const AxisWeight wy = axis_weight(sun_angle_r_index(bottom_radius_, top_radius_, r, r_texels_), 0, r_texels_ - 1);
  return {wy.i0, wy.i1, static_cast<float>(wy.w)};
}

namespace {
// The first N four-float vectors of each of 4 texels (`stride` floats apart), blended.
template <int N>
void blend_vectors(const float* texels, const size_t (&corner)[4], int stride, const float (&w)[4], detail::Float4* acc) {
  for (int j = 0; j < 4; ++j) {
    const float* t = texels + corner[j] * stride;
    for (int v = 0; v < N; ++v) {
      detail::Float4 a;
      std::memcpy(&a, t + 4 * v, sizeof a);
      acc[v] += w[j] * a;
    }
  }
}
}  // namespace

Rgb SunAngleTable::lookup(const RadiusWeights& wy, double mu_s, LightShape* shape) const {
  const double x_mu_s = mu_s_axis_.x(mu_s);
  const AxisWeight wx = axis_weight(x_mu_s * (mu_s_texels_ - 1), 0, mu_s_texels_ - 1);
  const float fx = static_cast<float>(wx.w);
  const float w[4] = {(1.0f - fx) * (1.0f - wy.w), fx * (1.0f - wy.w), (1.0f - fx) * wy.w, fx * wy.w};
  const size_t corner[4] = {size_t(wy.i0) * mu_s_texels_ + wx.i0, size_t(wy.i0) * mu_s_texels_ + wx.i1,
                            size_t(wy.i1) * mu_s_texels_ + wx.i0, size_t(wy.i1) * mu_s_texels_ + wx.i1};
  // Psi's logs (4 floats, the last unused), then with the shape its 15 ratios (and one unused).
  detail::Float4 acc[5] = {};
  if (shape && has_mie_peak()) {
    detail::Float4 all[10] = {};
    blend_vectors<10>(blend_texels_.data(), corner, blend_stride_, w, all);
    acc[0] = all[0];
    std::memcpy(shape->v, &all[1], sizeof shape->v);  // all[1..4] are contiguous: 16 floats, 15 used
    std::memcpy(shape->mie_peak, &all[5], sizeof shape->mie_peak);
    std::memcpy(shape->peak_v, &all[6], sizeof shape->peak_v);
  } else if (shape && has_shape()) {
    blend_vectors<5>(blend_texels_.data(), corner, blend_stride_, w, acc);
    std::memcpy(shape->v, &acc[1], sizeof shape->v);  // acc[1..4] are contiguous: 16 floats, 15 used
    std::fill(shape->mie_peak, shape->mie_peak + 3, 0.0f);
  } else {
    blend_vectors<1>(blend_texels_.data(), corner, blend_stride_, w, acc);
    if (shape) *shape = LightShape{};
  }
  // Below a transfer table's lowest sun (twice the top's horizon dip, deep in the planet's
  // shadow) the light keeps falling as it does between the first two texels, log-linearly,
  // rather than holding the edge texel's value, which would light the night sky.
  if (kind_ == SunAngleTableKind::multiple_transfer && mu_s < mu_s_min_) {
    const float below = static_cast<float>(x_mu_s * (mu_s_texels_ - 1));  // < 0, in texels
    const float* t = blend_texels_.data();
    const size_t s = size_t(blend_stride_), c00 = corner[0] * s, c01 = (corner[0] + 1) * s, c10 = corner[2] * s,
                 c11 = (corner[2] + 1) * s;
    for (int c = 0; c < 3; ++c) {
      const float l0 = (1.0f - wy.w) * t[c00 + c] + wy.w * t[c10 + c], l1 = (1.0f - wy.w) * t[c01 + c] + wy.w * t[c11 + c];
      acc[0][c] = l0 + below * std::max(l1 - l0, 0.0f);
    }
  }
  const detail::Float4 e = detail::exp4(acc[0]);
  return Rgb(e[0], e[1], e[2]);
}

Rgb SunAngleTable::lookup(double r, double mu_s) const { return lookup(radius_weights(r), mu_s); }

SunAngleTable::SunAngleTable(SunAngleTableKind kind, double bottom_radius, double top_radius, double mu_s_min,
                             int mu_s_texels, int r_texels, std::vector<float> texels, int quantities)
    : kind_(kind),
      bottom_radius_(bottom_radius),
      top_radius_(top_radius),
      mu_s_min_(mu_s_min),
      mu_s_axis_(sun_angle_mu_s_axis(mu_s_min)),
      mu_s_texels_(mu_s_texels),
      r_texels_(r_texels),
      quantities_(quantities),
      texels_(std::move(texels)) {
  const std::string name = table_kind_name(kind);
  if (mu_s_texels_ < 2 || r_texels_ < 2) throw Error(name + " LUT: each axis needs at least 2 texels");
  if (!(mu_s_min_ >= -1.0 && mu_s_min_ < 1.0)) throw Error(name + " LUT: mu_s_min outside [-1, 1)");
  if (quantities_ != 1 && !(kind_ == SunAngleTableKind::multiple_transfer &&
                            (quantities_ == kTransferQuantities || quantities_ == kTransferQuantitiesWithPeak)))
    throw Error(name + " LUT: " + std::to_string(quantities_) + " quantities (1, or for a multiple_transfer table " +
                std::to_string(kTransferQuantities) + " with the light's shape or " +
                std::to_string(kTransferQuantitiesWithPeak) + " with its Mie peak too)");
  const size_t count = size_t(mu_s_texels_) * r_texels_;
  if (texels_.size() != count * 3 * quantities_)
    throw Error(name + " LUT: " + std::to_string(texels_.size()) + " values for " + std::to_string(mu_s_texels_) + " x " +
                std::to_string(r_texels_) + " texels of " + std::to_string(quantities_) + " RGB quantities");
  std::vector<float> first(count * 3);
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) first[i * 3 + c] = texels_[i * 3 * quantities_ + c];
  const std::vector<float> logs = floored_logs(first, 3);
  blend_stride_ = has_mie_peak() ? 40 : has_shape() ? 20 : 4;
  blend_texels_.assign(count * blend_stride_, 0.0f);
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) blend_texels_[i * blend_stride_ + c] = logs[i * 3 + c];
  if (!has_shape()) return;
  // The five weighted means as ratios to their light's mean, turned into LightShape's moments;
  // a texel without light (the night side) takes the isotropic shape, all zero. Each weight is
  // in [0, 1] and w_z^2 + w_h^2 <= 1, so are the ratios of any light; clamped there, so that half
  // floats rounding a dim texel's values apart, or a hand-made file, cannot make a shape no
  // light has.
  const auto moments = [](const float* q, float* out, int c) {  // q: the light's mean, channel c
    const double mean = q[0];
    if (!(mean > 0.0)) return;
    const auto ratio = [&](int k) { return std::clamp(double(q[3 * k]) / mean, 0.0, 1.0); };
    const double up = ratio(1), sunward = ratio(2), zz = ratio(3), hh = std::min(ratio(4), 1.0 - zz), zh = ratio(5);
    out[0 * 3 + c] = float(2.0 * up - 1.0);
    out[1 * 3 + c] = float(2.0 * sunward - 1.0);
    out[2 * 3 + c] = float(zz - 1.0 / 3.0);
    out[3 * 3 + c] = float(hh - 1.0 / 3.0);
    out[4 * 3 + c] = float(zh - 0.5 * (zz + hh));
  };
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) {
      const float* q = &texels_[i * 3 * quantities_ + c];
      float* out = &blend_texels_[i * blend_stride_];
      moments(q, out + 4, c);
      if (!has_mie_peak()) continue;
      // Order 1's Mie light: its part of Psi (at most all of it), then its own shape.
      const double psi = q[0], peak = q[3 * kTransferQuantities];
      out[20 + c] = psi > 0.0 ? float(std::clamp(peak / psi, 0.0, 1.0)) : 0.0f;
      moments(q + 3 * kTransferQuantities, out + 24, c);
    }
}

}  // namespace atmolut
