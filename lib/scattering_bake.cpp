#include "scattering_bake.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>

#include <glm/common.hpp>

#include "atmolut/geometry.h"
#include "atmolut/parametrization.h"
#include "bake_grid.h"
#include "parallel.h"
#include "quadrature.h"
#include "ray_partition.h"
#include "transfer_sums.h"

namespace atmolut::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// The orders of scattering's zenith nodes above and below the horizon about each point
// (bake_orders_of_scattering; its azimuths: kDensityAzimuths).
constexpr int kDensityZenithSky = 12, kDensityZenithGround = 16;

// The Rayleigh-weighted mean of a light over directions, sum_k w_k L_k (1 + c_k^2) / sum_k w_k
// (1 + c_k^2) with c_k = omega_k . v, from moments (see the orders of scattering' density).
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


ScatteringLut bake_orders_of_scattering(const Atmosphere& atmosphere, const ScatteringDomain& domain,
                                        const ScatteringSizes& sizes, int orders, const BakeOptions& options,
                                        int& orders_done, SunAngleTable* transfer, int transfer_mu_s,
                                        int transfer_r) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  const ScatteringLut single = bake_scattering(atmosphere, domain, sizes, {}, options, "orders of scattering: order 1");
  const int max_order = orders > 0 ? orders : 16;
  const size_t texel_count = size_t(sizes.nu) * sizes.mu_s * sizes.mu * sizes.r;
  const int width = sizes.nu * sizes.mu_s;
  std::vector<float> sum(texel_count * 3, 0.0f);
  orders_done = 1;
  if (max_order < 2) return single;

  // E_0: direct sunlight on the ground (point sun); E_1: the single-scattered sky's.
  std::vector<Rgb> e_prev2(kGroundMuS), e_prev1;
  for (int j = 0; j < kGroundMuS; ++j)
    e_prev2[j] = atmosphere.transmittance_to_point_sun(R_g, ground_mu_s(j)) * std::max(ground_mu_s(j), 0.0);
  // Order 1 as the orders above read it: the table, except in the twilight band, where a 4D
  // table cannot follow the light (radiance_along integrates it directly there too): the
  // earth views' p95 against the Monte Carlo 3.8 % -> 3.5 %, max 6.5 % -> 5.7 %.
  const int single_rayleigh = single.quantity_index(ScatteringQuantity::rayleigh);
  const int single_mie = single.quantity_index(ScatteringQuantity::mie);
  auto single_parts = [&](double r, double mu, double mu_s, double nu, bool hits) {
    const double d = distance_to_nearest_boundary(r, mu, R_g, R_t, hits);
    if (single_source(r, mu, mu_s, nu, d, d, hits, R_g, R_t) != SingleSource::table)
      return phase_free_single_scattering(atmosphere, r, mu, mu_s, nu, d, hits, true);
    Rgb q[3];
    single.lookup(r, mu, mu_s, nu, hits, q);
    PhaseFreeSingle s;
    if (single_rayleigh >= 0) s.rayleigh = q[single_rayleigh];
    if (single_mie >= 0) s.mie = q[single_mie];
    return s;
  };
  auto single_light = [&](double r, double mu, double mu_s, double nu, bool hits) {
    return with_phase_functions(p, single_parts(r, mu, mu_s, nu, hits), nu);
  };
  const PhaseProductKernel mie_mie = p.mie ? PhaseProductKernel(*p.mie, *p.mie) : PhaseProductKernel();
  const PhaseProductKernel rayleigh_mie =
      p.mie && p.rayleigh ? PhaseProductKernel(*p.rayleigh, *p.mie) : PhaseProductKernel();
  // Order 3's: the view's phase function against order 2's Mie-by-Mie kernel.
  const PhaseProductKernel mie_mie_mie =
      p.mie ? PhaseProductKernel({&*p.mie, &*p.mie, &*p.mie}) : PhaseProductKernel();
  const PhaseProductKernel rayleigh_mie_mie =
      p.mie && p.rayleigh ? PhaseProductKernel({&*p.rayleigh, &*p.mie, &*p.mie}) : PhaseProductKernel();
  // Order 2 keeps the Mie single scattering's phase apart when the kernels converge (g up to
  // about 0.99): see the density below.
  const bool split_mie = p.mie && mie_mie.converged();
  e_prev1 = ground_irradiance(R_g, [&](double mu, double mu_s, double nu) { return single_light(R_g, mu, mu_s, nu, false); });

  // Radiance of order 1 per texel, for the stopping rule.
  Rgb total(0.0);
  for (size_t y = 0; y < size_t(sizes.r) * sizes.mu; ++y) {
    const TableRow row = table_row(domain, sizes, int(y));
    for (int nu_i = 0; nu_i < sizes.nu; ++nu_i)
      for (int mu_s_i = 0; mu_s_i < sizes.mu_s; ++mu_s_i) {
        const double mu_s = table_mu_s(domain, sizes, mu_s_i);
        total += table_radiance(p, single, row.r, row.mu, mu_s, table_nu(sizes, row.mu, mu_s, nu_i), row.hits_ground) * row.scale;
      }
  }

  ScatteringLut previous;  // L_{n-1} for n > 2: multiple, and for n = 3 multiple_mie (kernel-free)
  auto previous_light = [&](double r, double mu, double mu_s, double nu, bool hits) {
    Rgb q[2];
    previous.lookup(r, mu, mu_s, nu, hits, q);
    return previous.quantities().size() > 1 ? q[0] + q[1] * mie_mie_kernel(*p.mie, nu) : q[0];
  };
  // The density's directions at each radius of the table, and the Mie phase function between
  // their rings and the table's views there (the same for every order).
  // 12 zenith nodes above the horizon, 16 below, 24 azimuths. The Mie forward peak of the light
  // arriving at a point (mars's dust: g = 0.85, some 10 degrees wide) against the view's phase
  // function needs the azimuths: with 16, the orders 2..3 of a horizontal view at mars's ground
  // towards the sun came out 3.6 % low (7.5 % with the sun set 6 degrees), with 24 2.0 % (3.1 %).
  // The sky's 12: from a point in the planet's shadow, the light of order 1 arrives in a ring
  // about a degree thick just above the horizon towards the sun; with 8, mars's worst view (12.8
  // km, 7 degrees down towards a sun set 6 degrees) was 8 % too bright in blue, with 12 under 3 %.
  // The ground's 16: from a point in the shadow the light from just below the horizon comes from
  // the lit air and ground near the terminator, as sharp in zenith. Mars's nadir view from 12.8
  // km with the sun 6 degrees down, orders 1 + 2 over a black ground, against a converged direct
  // quadrature: 8 nodes +3.5 % in blue, 12 +1.1 %, 16 +0.5 %, 24 and 32 +0.3 % (48 in the sky
  // instead: +3.1 %). On the 72 mars views (Monte Carlo at 0.5 %, the two darkest nadir views at
  // 0.15 %) p95 1.50 % -> 1.28 %, max 2.03 % -> 1.66 % (with kMultipleTableGrid's 64 sun texels, 1.25 %
  // and 1.50 %; the two took earth's 4-order bake from 15.2 s to 16.7 s, medians of 3).
  // cos(m phi_k) on the density's azimuths and on the peaked light's: the same for every texel.
  auto cosine_table = [](int harmonics, int count) {
    std::vector<double> t(size_t(harmonics) * count);
    for (int m = 0; m < harmonics; ++m)
      for (int k = 0; k < count; ++k) t[size_t(m) * count + k] = std::cos(m * (k + 0.5) * 2.0 * kPi / count);
    return t;
  };
  const std::vector<double> cos_mk = cosine_table(kDensityAzimuths / 2, kDensityAzimuths);
  const std::vector<double> cos_fine = cosine_table(kPeakedAzimuths / 2, kPeakedAzimuths);
  std::vector<double> sin_fine(kPeakedAzimuths);
  for (int j = 0; j < kPeakedAzimuths; ++j) sin_fine[j] = std::sin((j + 0.5) * 2.0 * kPi / kPeakedAzimuths);
  auto density_directions = [&](double r, std::vector<Direction>& dirs) {
    sphere_directions(r, R_g, kDensityZenithSky, kDensityAzimuths, false, false, dirs, kDensityZenithGround);
  };
  std::vector<std::optional<MieAzimuthKernel>> mie_kernels(sizes.r);
  if (p.mie)
    parallel_for(sizes.r, options, "orders of scattering: phase kernels", [&](int r_i) {
      const double r = table_r(domain, sizes, r_i);
      std::vector<Direction> dirs;
      density_directions(r, dirs);
      std::vector<double> ring_mu, view_mu;
      for (size_t k = 0; k < dirs.size(); k += kDensityAzimuths) ring_mu.push_back(dirs[k].mu);
      for (int mu_i = 0; mu_i < sizes.mu; ++mu_i) {
        bool hits;
        view_mu.push_back(scattering_mu_from_index(R_g, R_t, r, mu_i, sizes.mu, hits));
      }
      mie_kernels[r_i].emplace(*p.mie, ring_mu, view_mu, split_mie ? kPeakedAzimuths : kDensityAzimuths);
    });
  std::vector<float> sum_mie;  // order 2's Mie-by-Mie light without its kernel (split_mie)
  std::vector<float> psi(transfer ? size_t(transfer_mu_s) * transfer_r * 3 : 0, 0.0f);
  std::vector<float> psi_last(psi.size(), 0.0f);  // the last order's part of psi
  std::vector<double> shaped(transfer ? psi.size() * kTransferQuantities : 0, 0.0);  // the light's shape, as in the fast bake
  Rgb added_before(0.0);
  for (int n = 2; n <= max_order; ++n) {
    // The light of order n - 1 arriving at radius r from direction dir (looking along it), and,
    // from below, the ground's reflection of the irradiance of order n - 2.
    // split: order 2's Mie single scattering apart, without its phase function, in *mie_free
    // (then the return value holds the rest).
    auto incoming_light = [&](double r, double mu_s, const Direction& dir, Rgb* mie_free = nullptr) {
      const double nu = sun_nu(dir.mu, dir.sin_theta, dir.cos_phi, mu_s);
      Rgb l(0.0);
      if (n == 2 && mie_free) {
        const PhaseFreeSingle s = single_parts(r, dir.mu, mu_s, nu, dir.hits_ground);
        if (p.rayleigh) l = s.rayleigh * rayleigh_phase(nu);
        *mie_free = s.mie;
      } else if (n == 2) {
        l = single_light(r, dir.mu, mu_s, nu, dir.hits_ground);
      } else if (mie_free && previous.quantities().size() > 1) {
        Rgb q[2];
        previous.lookup(r, dir.mu, mu_s, nu, dir.hits_ground, q);
        l = q[0];
        *mie_free = q[1];
      } else {
        l = previous_light(r, dir.mu, mu_s, nu, dir.hits_ground);
      }
      if (dir.hits_ground) {
        const double d = distance_to_bottom_boundary(r, dir.mu, R_g);
        const double mu_s_g = mu_s_at(r, mu_s, nu, d, R_g);
        l += atmosphere.transmittance_along(r, dir.mu, d, true) * (p.ground_albedo / kPi) * ground_lookup(e_prev2, mu_s_g);
      }
      return l;
    };
    // Scattering density J_n: the light of order n - 1 arriving from every
    // direction (and, from below, the ground's reflection of the irradiance of order n - 2),
    // scattered once more towards the view.
    // Over the same grid as L: a coarser mu axis for J (it is continuous across the horizon)
    // lost 4 % of order 2 at sun zenith 80 degrees, where Mie scattering forwards the bright
    // horizon band into near-horizontal views.
    // Order 2's Mie-by-Mie term is kept without its kernel K(nu_v) in a second quantity (and so
    // in the orders' tables and the stored table: multiple_mie): K is too sharp about the sun
    // for the tables' sun and azimuth axes (with it folded in, mars's zenith 25 degrees from a
    // high sun was 10 % too bright), the rest is smooth.
    const bool keep_kernel_free = n == 2 && split_mie;
    const size_t nq_order = keep_kernel_free ? 2 : 1;
    std::vector<float> density(texel_count * 3 * nq_order);
    const std::string stage_j = "orders of scattering: density of order " + std::to_string(n);
    parallel_for(sizes.r * sizes.mu_s, options, stage_j, [&](int job) {
      const int r_i = job / sizes.mu_s, mu_s_i = job % sizes.mu_s;
      const double r = table_r(domain, sizes, r_i);
      const double mu_s = table_mu_s(domain, sizes, mu_s_i);
      const double sin_s = std::sqrt(std::max(0.0, 1.0 - mu_s * mu_s));
      std::vector<Direction> dirs;
      density_directions(r, dirs);
      // incoming[k]: the light from direction k whose angular structure the directions resolve;
      // peaked[k]: order 2's Mie single scattering without its phase function (split_mie).
      // Order 3 likewise: order 2's Mie-by-Mie light, sharp about the sun by K_mm(nu), kept apart
      // with that kernel as its weight, and scaled by the three-fold kernel.
      const bool split = (n == 2 || n == 3) && split_mie;
      const PhaseProductKernel& view_mie = n == 2 ? mie_mie : mie_mie_mie;
      const PhaseProductKernel& view_rayleigh = n == 2 ? rayleigh_mie : rayleigh_mie_mie;
      std::vector<Rgb> incoming(dirs.size()), peaked(split ? dirs.size() : 0);
      for (size_t k = 0; k < dirs.size(); ++k) incoming[k] = incoming_light(r, mu_s, dirs[k], split ? &peaked[k] : nullptr);
      const Columns dens = densities_at_altitude(p, r - R_g);
      const Rgb sigma_r = p.rayleigh ? p.rayleigh->scattering * dens[ComponentId::rayleigh] : Rgb(0.0);
      const Rgb sigma_m = p.mie ? p.mie->scattering * dens[ComponentId::mie] : Rgb(0.0);
      // The texels hold the density per unit scattering coefficient (see where they are written).
      Rgb per_sigma(0.0), per_sigma_m(0.0);
      for (int c = 0; c < 3; ++c) {
        if (sigma_r[c] + sigma_m[c] > 0.0) per_sigma[c] = 1.0 / (sigma_r[c] + sigma_m[c]);
        if (sigma_m[c] > 0.0) per_sigma_m[c] = 1.0 / sigma_m[c];
      }
      auto unit_vectors = [](const std::vector<Direction>& d, std::vector<double>& x, std::vector<double>& y,
                             std::vector<double>& z) {
        x.resize(d.size());
        y.resize(d.size());
        z.resize(d.size());
        for (size_t k = 0; k < d.size(); ++k) {
          x[k] = d[k].sin_theta * d[k].cos_phi;
          y[k] = d[k].sin_theta * d[k].sin_phi;
          z[k] = d[k].mu;
        }
      };
      std::vector<double> ox, oy, oz;
      unit_vectors(dirs, ox, oy, oz);
      // Rayleigh's phase is 1 + c^2 up to a constant, quadratic in the view direction v: its
      // weighted sums over the directions are moments taken once per (r, mu_s),
      //   sum_k w_k L_k (1 + (omega_k . v)^2) = S + v^T M v,
      // exactly the direct sum at a fraction of its cost. Directions omega = (sin cos phi,
      // sin sin phi, mu) in the frame with the sun in the x-z plane.
      const RayleighMoments smooth_r(ox, oy, oz, dirs, incoming, nullptr);
      // The lights' azimuthal cosine series on each ring (MieAzimuthKernel), times the ring's
      // zenith weight (a direction's weight is that times 2 pi / N).
      const int azimuths = kDensityAzimuths, rings = int(dirs.size()) / azimuths;
      const int smooth_harmonics = azimuths / 2, peaked_harmonics = split ? kPeakedAzimuths / 2 : 0;
      std::vector<double> ring_weight(rings);
      for (int ring = 0; ring < rings; ++ring)
        ring_weight[ring] = dirs[size_t(ring) * azimuths].weight * azimuths / (2.0 * kPi);
      auto cosine_series = [&](const Rgb* light, Rgb* out) {
        for (int m = 0; m < smooth_harmonics; ++m) {
          Rgb a(0.0);
          for (int k = 0; k < azimuths; ++k) a += light[k] * cos_mk[size_t(m) * azimuths + k];
          out[m] = a * ((m == 0 ? 1.0 : 2.0) / azimuths);
        }
      };
      std::vector<Rgb> ring_series(p.mie ? size_t(rings) * smooth_harmonics : 0);
      for (size_t ring = 0; ring < ring_series.size() / std::max(smooth_harmonics, 1); ++ring) {
        cosine_series(&incoming[ring * azimuths], &ring_series[ring * smooth_harmonics]);
        for (int m = 0; m < smooth_harmonics; ++m) ring_series[ring * smooth_harmonics + m] *= ring_weight[ring];
      }
      // Order 2's (3's) peaked light is the phase-free light times the sun's phase function
      // (kernel), which is as sharp in azimuth as the view's: on kPeakedAzimuths azimuths, the
      // phase-free light from its series and the sun's phase function itself; from those, the
      // Rayleigh moments and the Mie series (to kPeakedAzimuths / 2) of the product and of the
      // sun's phase function alone (the normalisation).
      std::vector<Rgb> peaked_series(size_t(rings) * peaked_harmonics, Rgb(0.0));
      std::vector<double> sun_series(size_t(rings) * peaked_harmonics, 0.0);
      RayleighMoments peaked_r;
      if (split) {
        const int fine = kPeakedAzimuths;
        std::vector<double> fine_phase;
        std::vector<Direction> fine_dirs;
        std::vector<Rgb> fine_light, b(smooth_harmonics);
        for (int ring = 0; ring < rings; ++ring) {
          const Direction& d0 = dirs[size_t(ring) * azimuths];
          cosine_series(&peaked[size_t(ring) * azimuths], b.data());
          Rgb* f = &peaked_series[size_t(ring) * peaked_harmonics];
          double* g = &sun_series[size_t(ring) * peaked_harmonics];
          for (int j = 0; j < fine; ++j) {
            const double cos_phi = cos_fine[size_t(1) * fine + j], sin_phi = sin_fine[j];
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
        peaked_r = RayleighMoments(fx, fy, fz, fine_dirs, fine_light, &fine_phase);
      }
      std::vector<double> cos_m(std::max(smooth_harmonics, peaked_harmonics));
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
          // Each sum over the directions is normalised by the same sum of its weights and scaled
          // by the weights' exact integral: 1 for one phase function (so the Mie forward peak,
          // which falls between the directions, neither gains nor loses energy), and for order
          // 2's Mie single scattering, sharp about the sun, the product kernel K(nu_v) of the two
          // phase functions. Facing a low sun, the two peaks overlap where only a few of the
          // directions lie, and order 2 was 10 % low in red.
          Rgb j(0.0), j_free(0.0);
          if (p.rayleigh) {
            j += sigma_r * smooth_r.mean(vx, vy, vz);
            if (split) j += sigma_r * peaked_r.mean(vx, vy, vz) * view_rayleigh(nu_v);
          }
          if (p.mie) {
            // The lights by the rings' series (MieAzimuthKernel).
            const int harmonics = int(cos_m.size());
            if (harmonics > 0) cos_m[0] = 1.0;
            if (harmonics > 1) cos_m[1] = cos_phi_v;
            for (int m = 2; m < harmonics; ++m) cos_m[m] = 2.0 * cos_phi_v * cos_m[m - 1] - cos_m[m - 2];
            Rgb sum_m(0.0), sum_p(0.0);
            double norm_m = 0.0, norm_p = 0.0;
            for (int ring = 0; ring < rings; ++ring) {
              const double* c = mie_kernels[r_i]->at(mu_i, ring);
              const Rgb* a = &ring_series[size_t(ring) * smooth_harmonics];
              norm_m += ring_weight[ring] * c[0];
              for (int m = 0; m < smooth_harmonics; ++m) sum_m += a[m] * (c[m] * cos_m[m]);
              if (!split) continue;
              const Rgb* f = &peaked_series[size_t(ring) * peaked_harmonics];
              const double* g = &sun_series[size_t(ring) * peaked_harmonics];
              for (int m = 0; m < peaked_harmonics; ++m) {
                const double cm = c[m] * cos_m[m];
                sum_p += f[m] * cm;
                norm_p += g[m] * cm;
              }
            }
            // Each term clamped at 0 by itself: a series' ringing must not eat the Rayleigh part.
            if (norm_m > 0.0) j += sigma_m * glm::max(sum_m / norm_m, Rgb(0.0));
            if (norm_p > 0.0) {
              const Rgb peaked_mean = glm::max(sum_p / norm_p, Rgb(0.0));
              // Order 3's three-fold kernel is broad enough for the tables: folded in.
              if (keep_kernel_free) j_free = sigma_m * peaked_mean;
              else j += sigma_m * peaked_mean * view_mie(nu_v);
            }
          }
          // Stored per unit scattering coefficient (J / sigma_s, and the kernel-free part per
          // unit of Mie's), which the ray integral multiplies back at each node's own altitude:
          // J itself falls exponentially with altitude, quadratically in the table's rho axis,
          // so its blend between r texels came out low (earth's Mie: by up to 1.3 %).
          float* out = &density[(size_t(r_i * sizes.mu + mu_i) * width + nu_i * sizes.mu_s + mu_s_i) * 3 * nq_order];
          for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(std::max(j[c], 0.0) * per_sigma[c]);
          if (keep_kernel_free)
            for (int c = 0; c < 3; ++c) out[3 + c] = static_cast<float>(std::max(j_free[c], 0.0) * per_sigma_m[c]);
        }
      }
    });
    std::vector<ScatteringQuantity> order_quantities = {ScatteringQuantity::multiple};
    if (keep_kernel_free) order_quantities.push_back(ScatteringQuantity::multiple_mie);
    const ScatteringLut density_table(domain, sizes, order_quantities, std::move(density), false);
    if (transfer) {
      // The mean over the sphere of the light of order n - 1 (and the ground's reflection of
      // order n - 2): J_n averaged over view directions is sigma_s times this.
      parallel_for(transfer_r, options, stage_j, [&](int ri) {
        std::vector<Direction> dirs;
        for (int mi = 0; mi < transfer_mu_s; ++mi) {
          double r, mu_s;
          sun_angle_r_mu_s_from_index(R_g, R_t, transfer_mu_s_min(p), {double(mi), double(ri)}, transfer_mu_s, transfer_r, r, mu_s);
          sphere_directions(r, R_g, 8, kDensityAzimuths, false, true, dirs);
          Rgb mean(0.0);
          double* sums = &shaped[(size_t(ri) * transfer_mu_s + mi) * kTransferQuantities * 3];
          for (const Direction& dir : dirs) {
            const Rgb l = incoming_light(r, mu_s, dir) * (dir.weight / (4.0 * kPi));
            mean += l;
            add_shaped_light(sums, l, dir.mu, dir.sin_theta * dir.cos_phi);
          }
          for (int c = 0; c < 3; ++c) {
            psi[(size_t(ri) * transfer_mu_s + mi) * 3 + c] += static_cast<float>(mean[c]);
            psi_last[(size_t(ri) * transfer_mu_s + mi) * 3 + c] = static_cast<float>(mean[c]);
          }
        }
      });
    }

    // L_n: the density integrated along every texel's ray.
    std::vector<float> order(texel_count * 3 * nq_order);
    const std::string stage_l = "orders of scattering: order " + std::to_string(n);
    parallel_for(sizes.r * sizes.mu, options, stage_l, [&](int y) {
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
    });
    // The stopping rule adds the kernel-free part as is (K is about 1 on average over the sphere).
    Rgb added(0.0);
    if (keep_kernel_free) sum_mie.assign(texel_count * 3, 0.0f);
    for (size_t i = 0; i < texel_count; ++i)
      for (int c = 0; c < 3; ++c) {
        sum[i * 3 + c] += order[i * 3 * nq_order + c];
        added[c] += order[i * 3 * nq_order + c];
        if (keep_kernel_free) {
          sum_mie[i * 3 + c] = order[i * 6 + 3 + c];
          added[c] += order[i * 6 + 3 + c];
        }
      }
    total += added;
    previous = ScatteringLut(domain, sizes, order_quantities, std::move(order));
    orders_done = n;
    bool small = true;
    for (int c = 0; c < 3; ++c)
      if (added[c] > 1e-3 * total[c]) small = false;
    if (orders == 0 && small) break;
    if (orders == 0 && n == max_order && n > 3) {
      // auto did not converge by the cap (an optically thick atmosphere): the rest as a
      // geometric series of the last order (Hillaire's series, late).
      for (int c = 0; c < 3; ++c) {
        const double tail = geometric_tail_factor(added[c], added_before[c]);
        for (size_t i = 0; i < texel_count; ++i) sum[i * 3 + c] += float(tail * previous.texels()[i * 3 * previous.quantities().size() + c]);
        for (size_t i = 0; i < psi.size() / 3; ++i) psi[i * 3 + c] += float(tail * psi_last[i * 3 + c]);
      }
    }
    added_before = added;
    if (n == max_order) break;
    // Ground irradiance of this order, for the reflection in order n + 2.
    std::vector<Rgb> e_n =
        ground_irradiance(R_g, [&](double mu, double mu_s, double nu) { return previous_light(R_g, mu, mu_s, nu, false); });
    e_prev2 = std::move(e_prev1);
    e_prev1 = std::move(e_n);
  }

  if (transfer)
    *transfer = SunAngleTable(SunAngleTableKind::multiple_transfer, R_g, R_t, transfer_mu_s_min(p), transfer_mu_s, transfer_r,
                              shaped_texels(std::vector<double>(psi.begin(), psi.end()), shaped), kTransferQuantities);
  // The returned table: single scattering per component and the sum of orders >= 2.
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

}  // namespace atmolut::detail