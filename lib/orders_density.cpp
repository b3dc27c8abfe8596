#include "orders_density.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <glm/common.hpp>

#include "atmolut/geometry.h"
#include "atmolut/parametrization.h"
#include "parallel.h"

namespace atmolut::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// The Rayleigh-weighted mean of a light over directions, sum_k w_k L_k (1 + c_k^2) / sum_k w_k
// (1 + c_k^2) with c_k = omega_k . v, from moments (see the density's Rayleigh part).
// extra (if given) multiplies every weight.
class RayleighMoments {
 public:
  RayleighMoments() { light_.fill(Rgb(0.0)); }
  template <class Directions>
  RayleighMoments(const std::vector<double>& ox, const std::vector<double>& oy, const std::vector<double>& oz,
                  const Directions& dirs, const std::vector<Rgb>& light, const std::vector<double>* extra) {
    light_.fill(Rgb(0.0));
    weight_.fill(0.0);
    for (size_t k = 0; k < light.size(); ++k) {
      const double w = dirs[k].weight * (extra ? (*extra)[k] : 1.0);
      const double o[7] = {1.0, ox[k] * ox[k], oy[k] * oy[k], oz[k] * oz[k], ox[k] * oy[k], ox[k] * oz[k], oy[k] * oz[k]};
      const Rgb wl = light[k] * w;
      for (int i = 0; i < 7; ++i) {
        light_[i] += wl * o[i];
        weight_[i] += w * o[i];
      }
    }
  }
  Rgb mean(double vx, double vy, double vz) const {
    const double v[7] = {1.0, vx * vx, vy * vy, vz * vz, 2.0 * vx * vy, 2.0 * vx * vz, 2.0 * vy * vz};
    Rgb light = light_[0];
    double norm = weight_[0];
    for (int i = 1; i < 7; ++i) {
      light += light_[i] * v[i];
      norm += weight_[i] * v[i];
    }
    return norm > 0.0 ? light / norm : Rgb(0.0);
  }

 private:
  std::array<Rgb, 7> light_;      // 1 (for the constant term), xx, yy, zz, xy, xz, yz
  std::array<double, 7> weight_{};
};

// cos(m phi_k), m < harmonics, on `count` uniform azimuths phi_k = (k + 1/2) 2 pi / count.
std::vector<double> cosine_table(int harmonics, int count) {
  std::vector<double> t(size_t(harmonics) * count);
  for (int m = 0; m < harmonics; ++m)
    for (int k = 0; k < count; ++k) t[size_t(m) * count + k] = std::cos(m * (k + 0.5) * 2.0 * kPi / count);
  return t;
}

// Directions omega = (sin cos phi, sin sin phi, mu) in the frame with the sun in the x-z plane.
void unit_vectors(const std::vector<Direction>& d, std::vector<double>& x, std::vector<double>& y, std::vector<double>& z) {
  x.resize(d.size());
  y.resize(d.size());
  z.resize(d.size());
  for (size_t k = 0; k < d.size(); ++k) {
    x[k] = d[k].sin_theta * d[k].cos_phi;
    y[k] = d[k].sin_theta * d[k].sin_phi;
    z[k] = d[k].mu;
  }
}

// The scattering coefficients at radius r, and their inverses (0 where the coefficient is): the
// texels hold the density per unit scattering coefficient (see where they are written).
struct PointSigma {
  Rgb sigma_r, sigma_m, per_sigma{0.0}, per_sigma_m{0.0};
};
PointSigma point_sigma(const AtmosphereParams& p, double r) {
  const Columns dens = densities_at_altitude(p, r - p.bottom_radius);
  PointSigma s;
  s.sigma_r = p.rayleigh ? p.rayleigh->scattering * dens[ComponentId::rayleigh] : Rgb(0.0);
  s.sigma_m = p.mie ? p.mie->scattering * dens[ComponentId::mie] : Rgb(0.0);
  for (int c = 0; c < 3; ++c) {
    if (s.sigma_r[c] + s.sigma_m[c] > 0.0) s.per_sigma[c] = 1.0 / (s.sigma_r[c] + s.sigma_m[c]);
    if (s.sigma_m[c] > 0.0) s.per_sigma_m[c] = 1.0 / s.sigma_m[c];
  }
  return s;
}

// The lights' azimuthal cosine series on each ring (MieAzimuthKernel), times the ring's zenith
// weight (a direction's weight is that times 2 pi / N).
struct RingSeries {
  int azimuths, rings, smooth_harmonics, peaked_harmonics;
  std::vector<double> ring_weight;
  std::vector<Rgb> smooth;  // the smooth light's (rings x smooth_harmonics; none without Mie)

  RingSeries(const std::vector<Direction>& dirs, bool split)
      : azimuths(kDensityAzimuths), rings(int(dirs.size()) / azimuths), smooth_harmonics(azimuths / 2),
        peaked_harmonics(split ? kPeakedAzimuths / 2 : 0), ring_weight(rings) {
    for (int ring = 0; ring < rings; ++ring)
      ring_weight[ring] = dirs[size_t(ring) * azimuths].weight * azimuths / (2.0 * kPi);
  }
  // A ring's light on its azimuths -> its series a_0 .. a_{smooth_harmonics - 1}.
  void cosine_series(const std::vector<double>& cos_mk, const Rgb* light, Rgb* out) const {
    for (int m = 0; m < smooth_harmonics; ++m) {
      Rgb a(0.0);
      for (int k = 0; k < azimuths; ++k) a += light[k] * cos_mk[size_t(m) * azimuths + k];
      out[m] = a * ((m == 0 ? 1.0 : 2.0) / azimuths);
    }
  }
  void make_smooth(const AtmosphereParams& p, const std::vector<double>& cos_mk, const std::vector<Rgb>& incoming) {
    smooth.resize(p.mie ? size_t(rings) * smooth_harmonics : 0);
    for (size_t ring = 0; ring < smooth.size() / std::max(smooth_harmonics, 1); ++ring) {
      cosine_series(cos_mk, &incoming[ring * azimuths], &smooth[ring * smooth_harmonics]);
      for (int m = 0; m < smooth_harmonics; ++m) smooth[ring * smooth_harmonics + m] *= ring_weight[ring];
    }
  }
};

// Order 2's (3's) peaked light is the phase-free light times the sun's phase function (kernel),
// which is as sharp in azimuth as the view's: on kPeakedAzimuths azimuths, the phase-free light
// from its series and the sun's phase function itself; from those, the Rayleigh moments and the
// Mie series (to kPeakedAzimuths / 2) of the product and of the sun's phase function alone (the
// normalisation).
struct PeakedRings {
  std::vector<Rgb> series;          // the product's (rings x peaked_harmonics)
  std::vector<double> sun_series;   // the sun's phase function's
  RayleighMoments rayleigh;
};
PeakedRings peaked_rings(const AtmosphereParams& p, int n, double mu_s, const std::vector<Direction>& dirs,
                         const std::vector<Rgb>& peaked, const RingSeries& rs, const DensityGrid& grid, bool split) {
  const int rings = rs.rings, azimuths = rs.azimuths, smooth_harmonics = rs.smooth_harmonics;
  const int peaked_harmonics = rs.peaked_harmonics;
  const std::vector<double>& ring_weight = rs.ring_weight;
  const std::vector<double>& cos_fine = grid.cos_fine;
  PeakedRings out{std::vector<Rgb>(size_t(rings) * peaked_harmonics, Rgb(0.0)),
                  std::vector<double>(size_t(rings) * peaked_harmonics, 0.0), RayleighMoments()};
  if (!split) return out;
  const int fine = kPeakedAzimuths;
  std::vector<double> fine_phase;
  std::vector<Direction> fine_dirs;
  std::vector<Rgb> fine_light, b(smooth_harmonics);
  for (int ring = 0; ring < rings; ++ring) {
    const Direction& d0 = dirs[size_t(ring) * azimuths];
    rs.cosine_series(grid.cos_mk, &peaked[size_t(ring) * azimuths], b.data());
    Rgb* f = &out.series[size_t(ring) * peaked_harmonics];
    double* g = &out.sun_series[size_t(ring) * peaked_harmonics];
    for (int j = 0; j < fine; ++j) {
      const double cos_phi = cos_fine[size_t(1) * fine + j], sin_phi = grid.sin_fine[j];
      Rgb light(0.0);
      for (int m = 0; m < smooth_harmonics; ++m) light += b[m] * cos_fine[size_t(m) * fine + j];
      light = glm::max(light, Rgb(0.0));  // the interpolant can ring below 0 next to sharp light
      const double nu_k = sun_nu(d0.mu, d0.sin_theta, cos_phi, mu_s);
      const double phase = n == 2 ? component_phase(*p.mie, nu_k) : mie_mie_kernel(*p.mie, nu_k);
      for (int m = 0; m < peaked_harmonics; ++m) {
        const double c = cos_fine[size_t(m) * fine + j] * (m == 0 ? 1.0 : 2.0) / fine * ring_weight[ring];
        f[m] += light * (phase * c);
        g[m] += phase * c;
      }
      fine_dirs.push_back({d0.mu, d0.sin_theta, cos_phi, sin_phi, ring_weight[ring] * 2.0 * kPi / fine, d0.hits_ground});
      fine_light.push_back(light);
      fine_phase.push_back(phase);
    }
  }
  std::vector<double> fx, fy, fz;
  unit_vectors(fine_dirs, fx, fy, fz);
  out.rayleigh = RayleighMoments(fx, fy, fz, fine_dirs, fine_light, &fine_phase);
  return out;
}

// The density's parts at one point (r, mu_s) that do not depend on the view.
struct PointLight {
  const AtmosphereParams& p;
  bool split, keep_kernel_free;
  const PhaseProductKernel& view_mie;       // the view's phase function against the peaked light's kernel
  const PhaseProductKernel& view_rayleigh;
  const MieAzimuthKernel* mie_kernel;       // at the point's radius; nullptr without Mie
  PointSigma sigma;
  RayleighMoments smooth_r;
  RingSeries rings;
  PeakedRings peaked;

  // J towards the view v = (vx, vy, vz) (index mu_i of the kernel's views, azimuth cos_phi_v
  // from the sun's vertical plane, nu_v to the sun): the smooth and peaked light into j, and
  // with keep_kernel_free order 2's peaked Mie light, kernel-free, into j_free. cos_m: scratch.
  void at_view(int mu_i, double nu_v, double cos_phi_v, double vx, double vy, double vz, std::vector<double>& cos_m, Rgb& j,
               Rgb& j_free) const {
    // Each sum over the directions is normalised by the same sum of its weights and scaled by
    // the weights' exact integral: 1 for one phase function (so the Mie forward peak, which
    // falls between the directions, neither gains nor loses energy), and for order 2's Mie
    // single scattering, sharp about the sun, the product kernel K(nu_v) of the two phase
    // functions. Facing a low sun, the two peaks overlap where only a few of the directions lie.
    if (p.rayleigh) {
      j += sigma.sigma_r * smooth_r.mean(vx, vy, vz);
      if (split) j += sigma.sigma_r * peaked.rayleigh.mean(vx, vy, vz) * view_rayleigh(nu_v);
    }
    if (!p.mie) return;
    // The lights by the rings' series (MieAzimuthKernel).
    const int harmonics = int(cos_m.size());
    if (harmonics > 0) cos_m[0] = 1.0;
    if (harmonics > 1) cos_m[1] = cos_phi_v;
    for (int m = 2; m < harmonics; ++m) cos_m[m] = 2.0 * cos_phi_v * cos_m[m - 1] - cos_m[m - 2];
    const int smooth_harmonics = rings.smooth_harmonics, peaked_harmonics = rings.peaked_harmonics;
    Rgb sum_m(0.0), sum_p(0.0);
    double norm_m = 0.0, norm_p = 0.0;
    for (int ring = 0; ring < rings.rings; ++ring) {
      const double* c = mie_kernel->at(mu_i, ring);
      const Rgb* a = &rings.smooth[size_t(ring) * smooth_harmonics];
      norm_m += rings.ring_weight[ring] * c[0];
      for (int m = 0; m < smooth_harmonics; ++m) sum_m += a[m] * (c[m] * cos_m[m]);
      if (!split) continue;
      const Rgb* f = &peaked.series[size_t(ring) * peaked_harmonics];
      const double* g = &peaked.sun_series[size_t(ring) * peaked_harmonics];
      for (int m = 0; m < peaked_harmonics; ++m) {
        const double cm = c[m] * cos_m[m];
        sum_p += f[m] * cm;
        norm_p += g[m] * cm;
      }
    }
    // Each term clamped at 0 by itself: a series' ringing must not eat the Rayleigh part.
    if (norm_m > 0.0) j += sigma.sigma_m * glm::max(sum_m / norm_m, Rgb(0.0));
    if (norm_p > 0.0) {
      const Rgb peaked_mean = glm::max(sum_p / norm_p, Rgb(0.0));
      // Order 3's three-fold kernel is broad enough for the tables: folded in.
      if (keep_kernel_free) j_free = sigma.sigma_m * peaked_mean;
      else j += sigma.sigma_m * peaked_mean * view_mie(nu_v);
    }
  }
};

// The density of order n over one (r, mu_s) job of the table: every view (mu, nu) there.
void density_of_job(const Atmosphere& atmosphere, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                    const DensityGrid& grid, const OrderKernels& kernels, const IncomingLight& incoming, bool keep_kernel_free,
                    int job, std::vector<float>& density) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  const int n = incoming.n;
  const size_t nq_order = keep_kernel_free ? 2 : 1;
  const int width = sizes.nu * sizes.mu_s;
  const int r_i = job / sizes.mu_s, mu_s_i = job % sizes.mu_s;
  const double r = table_r(domain, sizes, r_i);
  const double mu_s = table_mu_s(domain, sizes, mu_s_i);
  const double sin_s = std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s));
  std::vector<Direction> dirs;
  density_directions(r, R_g, dirs);
  // incoming[k]: the light from direction k whose angular structure the directions resolve;
  // peaked[k]: order 2's Mie single scattering without its phase function (split_mie).
  // Order 3 likewise: order 2's Mie-by-Mie light, sharp about the sun by K_mm(nu), kept apart
  // with that kernel as its weight, and scaled by the three-fold kernel.
  const bool split = (n == 2 || n == 3) && kernels.split_mie;
  std::vector<Rgb> light(dirs.size()), peaked(split ? dirs.size() : 0);
  for (size_t k = 0; k < dirs.size(); ++k) light[k] = incoming(r, mu_s, dirs[k], split ? &peaked[k] : nullptr);
  std::vector<double> ox, oy, oz;
  unit_vectors(dirs, ox, oy, oz);
  // Rayleigh's phase is 1 + c^2 up to a constant, quadratic in the view direction v: its
  // weighted sums over the directions are moments taken once per (r, mu_s),
  //   sum_k w_k L_k (1 + (omega_k . v)^2) = S + v^T M v,
  // exactly the direct sum at a fraction of its cost.
  PointLight point{p,
                   split,
                   keep_kernel_free,
                   n == 2 ? kernels.mie_mie : kernels.mie_mie_mie,
                   n == 2 ? kernels.rayleigh_mie : kernels.rayleigh_mie_mie,
                   p.mie ? &*grid.mie_kernels[r_i] : nullptr,
                   point_sigma(p, r),
                   RayleighMoments(ox, oy, oz, dirs, light, nullptr),
                   RingSeries(dirs, split),
                   {}};
  point.rings.make_smooth(p, grid.cos_mk, light);
  point.peaked = peaked_rings(p, n, mu_s, dirs, peaked, point.rings, grid, split);
  std::vector<double> cos_m(std::max(point.rings.smooth_harmonics, point.rings.peaked_harmonics));
  for (int mu_i = 0; mu_i < sizes.mu; ++mu_i) {
    bool hits;
    const double mu_v = scattering_mu_from_index(R_g, R_t, r, mu_i, sizes.mu, hits);
    const double sin_v = std::sqrt(std::max(0.0, 1.0 - mu_v * mu_v));
    for (int nu_i = 0; nu_i < sizes.nu; ++nu_i) {
      const double nu_v = table_nu(sizes, mu_v, mu_s, nu_i);
      const double denom = sin_v * sin_s;
      const double cos_phi_v = denom > 1e-12 ? std::clamp((nu_v - mu_v * mu_s) / denom, -1.0, 1.0) : 1.0;
      const double sin_phi_v = std::sqrt(std::max(0.0, 1.0 - cos_phi_v * cos_phi_v));
      const double vx = sin_v * cos_phi_v, vy = sin_v * sin_phi_v, vz = mu_v;
      Rgb j(0.0), j_free(0.0);
      point.at_view(mu_i, nu_v, cos_phi_v, vx, vy, vz, cos_m, j, j_free);
      // Stored per unit scattering coefficient (J / sigma_s, and the kernel-free part per unit
      // of Mie's), which the ray integral multiplies back at each node's own altitude: J itself
      // falls exponentially with altitude, quadratically in the table's rho axis, so its blend
      // between r texels would come out low.
      float* out = &density[(size_t(r_i * sizes.mu + mu_i) * width + nu_i * sizes.mu_s + mu_s_i) * 3 * nq_order];
      for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(std::max(j[c], 0.0) * point.sigma.per_sigma[c]);
      if (keep_kernel_free)
        for (int c = 0; c < 3; ++c) out[3 + c] = static_cast<float>(std::max(j_free[c], 0.0) * point.sigma.per_sigma_m[c]);
    }
  }
}

}  // namespace

MieAzimuthKernel::MieAzimuthKernel(const Component& mie, const std::vector<double>& ring_mu,
                                   const std::vector<double>& view_mu, int azimuths)
    : rings_(int(ring_mu.size())), harmonics_(azimuths / 2), c_(size_t(view_mu.size()) * rings_ * harmonics_, 0.0) {
  // Midpoints over the period, spectrally accurate for a smooth periodic integrand: the error
  // goes as exp(-2 n (1 - g)), so n = 7 / (1 - g) steps in (0, pi) (doubled by symmetry), at
  // least 256 (0.7 degrees against mars's peak some 10 degrees wide), at most 2048.
  const double width = 1.0 - std::min(std::abs(mie.g), 0.999);
  const int samples = std::clamp(int(std::ceil(7.0 / width)), 256, 2048);
  std::vector<double> cos_table(size_t(samples) * harmonics_), cos_delta(samples);
  for (int j = 0; j < samples; ++j) {
    cos_delta[j] = std::cos((j + 0.5) * kPi / samples);
    for (int m = 0; m < harmonics_; ++m) cos_table[size_t(j) * harmonics_ + m] = std::cos(m * (j + 0.5) * kPi / samples);
  }
  for (size_t v = 0; v < view_mu.size(); ++v) {
    const double sin_v = safe_sqrt(1.0 - view_mu[v] * view_mu[v]);
    for (int k = 0; k < rings_; ++k) {
      const double a = ring_mu[k] * view_mu[v], b = safe_sqrt(1.0 - ring_mu[k] * ring_mu[k]) * sin_v;
      double* c = &c_[(v * rings_ + k) * harmonics_];
      for (int j = 0; j < samples; ++j) {
        const double ph = component_phase(mie, clamp_cosine(a + b * cos_delta[j]));
        for (int m = 0; m < harmonics_; ++m) c[m] += ph * cos_table[size_t(j) * harmonics_ + m];
      }
      for (int m = 0; m < harmonics_; ++m) c[m] *= 2.0 * kPi / samples;
    }
  }
}

void density_directions(double r, double bottom_radius, std::vector<Direction>& dirs) {
  sphere_directions(r, bottom_radius, kDensityZenithSky, kDensityAzimuths, false, false, dirs, kDensityZenithGround);
}

OrderOne::OrderOne(const Atmosphere& atmosphere_, const ScatteringLut& single_)
    : atmosphere(atmosphere_), single(single_), rayleigh_index(single_.quantity_index(ScatteringQuantity::rayleigh)),
      mie_index(single_.quantity_index(ScatteringQuantity::mie)) {}

PhaseFreeSingle OrderOne::parts(double r, double mu, double mu_s, double nu, bool hits) const {
  const double R_g = atmosphere.params().bottom_radius, R_t = atmosphere.params().top_radius;
  const double d = distance_to_nearest_boundary(r, mu, R_g, R_t, hits);
  if (single_source(r, mu, mu_s, nu, d, d, hits, R_g, R_t) != SingleSource::table)
    return phase_free_single_scattering(atmosphere, r, mu, mu_s, nu, d, hits, true);
  Rgb q[3];
  single.lookup(r, mu, mu_s, nu, hits, q);
  PhaseFreeSingle s;
  if (rayleigh_index >= 0) s.rayleigh = q[rayleigh_index];
  if (mie_index >= 0) s.mie = q[mie_index];
  return s;
}

Rgb OrderOne::light(double r, double mu, double mu_s, double nu, bool hits) const {
  return with_phase_functions(atmosphere.params(), parts(r, mu, mu_s, nu, hits), nu);
}

OrderKernels::OrderKernels(const AtmosphereParams& p)
    : mie_mie(p.mie ? PhaseProductKernel(*p.mie, *p.mie) : PhaseProductKernel()),
      rayleigh_mie(p.mie && p.rayleigh ? PhaseProductKernel(*p.rayleigh, *p.mie) : PhaseProductKernel()),
      mie_mie_mie(p.mie ? PhaseProductKernel({&*p.mie, &*p.mie, &*p.mie}) : PhaseProductKernel()),
      rayleigh_mie_mie(p.mie && p.rayleigh ? PhaseProductKernel({&*p.rayleigh, &*p.mie, &*p.mie}) : PhaseProductKernel()),
      split_mie(p.mie && mie_mie.converged()) {}

Rgb previous_order_light(const AtmosphereParams& p, const ScatteringLut& previous, double r, double mu, double mu_s, double nu,
                         bool hits) {
  Rgb q[2];
  previous.lookup(r, mu, mu_s, nu, hits, q);
  return previous.quantities().size() > 1 ? q[0] + q[1] * mie_mie_kernel(*p.mie, nu) : q[0];
}

Rgb IncomingLight::operator()(double r, double mu_s, const Direction& dir, Rgb* mie_free) const {
  const Atmosphere& atmosphere = one.atmosphere;
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius;
  const double nu = sun_nu(dir.mu, dir.sin_theta, dir.cos_phi, mu_s);
  Rgb l(0.0);
  if (n == 2 && mie_free) {
    const PhaseFreeSingle s = one.parts(r, dir.mu, mu_s, nu, dir.hits_ground);
    if (p.rayleigh) l = s.rayleigh * rayleigh_phase(nu);
    *mie_free = s.mie;
  } else if (n == 2) {
    l = one.light(r, dir.mu, mu_s, nu, dir.hits_ground);
  } else if (mie_free && previous.quantities().size() > 1) {
    Rgb q[2];
    previous.lookup(r, dir.mu, mu_s, nu, dir.hits_ground, q);
    l = q[0];
    *mie_free = q[1];
  } else {
    l = previous_order_light(p, previous, r, dir.mu, mu_s, nu, dir.hits_ground);
  }
  if (dir.hits_ground) {
    const double d = distance_to_bottom_boundary(r, dir.mu, R_g);
    const double mu_s_g = mu_s_at(r, mu_s, nu, d, R_g);
    l += atmosphere.transmittance_along(r, dir.mu, d, true) * (p.ground_albedo / kPi) * ground_lookup(ground_e, mu_s_g);
  }
  return l;
}

DensityGrid::DensityGrid(const AtmosphereParams& p, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                         bool split_mie, const BakeOptions& options)
    : cos_mk(cosine_table(kDensityAzimuths / 2, kDensityAzimuths)),
      cos_fine(cosine_table(kPeakedAzimuths / 2, kPeakedAzimuths)),
      sin_fine(kPeakedAzimuths),
      mie_kernels(sizes.r) {
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  for (int j = 0; j < kPeakedAzimuths; ++j) sin_fine[j] = std::sin((j + 0.5) * 2.0 * kPi / kPeakedAzimuths);
  if (p.mie)
    parallel_for(sizes.r, options, "orders of scattering: phase kernels", [&](int r_i) {
      const double r = table_r(domain, sizes, r_i);
      std::vector<Direction> dirs;
      density_directions(r, R_g, dirs);
      std::vector<double> ring_mu, view_mu;
      for (size_t k = 0; k < dirs.size(); k += kDensityAzimuths) ring_mu.push_back(dirs[k].mu);
      for (int mu_i = 0; mu_i < sizes.mu; ++mu_i) {
        bool hits;
        view_mu.push_back(scattering_mu_from_index(R_g, R_t, r, mu_i, sizes.mu, hits));
      }
      mie_kernels[r_i].emplace(*p.mie, ring_mu, view_mu, split_mie ? kPeakedAzimuths : kDensityAzimuths);
    });
}

ScatteringLut bake_density(const Atmosphere& atmosphere, const ScatteringDomain& domain, const ScatteringSizes& sizes,
                           const DensityGrid& grid, const OrderKernels& kernels, const IncomingLight& incoming,
                           bool keep_kernel_free, const BakeOptions& options, const std::string& stage) {
  const size_t texel_count = size_t(sizes.nu) * sizes.mu_s * sizes.mu * sizes.r;
  const size_t nq_order = keep_kernel_free ? 2 : 1;
  std::vector<float> density(texel_count * 3 * nq_order);
  parallel_for(sizes.r * sizes.mu_s, options, stage, [&](int job) {
    density_of_job(atmosphere, domain, sizes, grid, kernels, incoming, keep_kernel_free, job, density);
  });
  std::vector<ScatteringQuantity> quantities = {ScatteringQuantity::multiple};
  if (keep_kernel_free) quantities.push_back(ScatteringQuantity::multiple_mie);
  return ScatteringLut(domain, sizes, quantities, std::move(density), false);
}

}  // namespace atmolut::detail
