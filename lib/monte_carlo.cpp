#include "atmolut/monte_carlo.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <glm/geometric.hpp>

#include "atmolut/error.h"
#include "atmolut/reference.h"
#include "parallel.h"
#include "quadrature.h"
#include "ray_partition.h"

namespace atmolut {

namespace {

constexpr double kPi = std::numbers::pi;
// Tolerance, in optical depth (absolute, and relative to the integral), of the deterministic
// column integrals towards the sun: a relative bias of at most ~1e-9 (1 + tau) on a transmittance.
constexpr double kColumnTolerance = 1e-9;
// Optical depth beyond which the transmittance to the sun is taken as 0 (exp(-100) ~ 4e-44).
constexpr double kOpaque = 100.0;
// Paths per accumulation block: fixed, so the sums are merged in the same order for any thread count.
constexpr std::uint64_t kBlockPaths = 256;
// Events after which every further event survives Russian roulette with probability 0.99.
constexpr int kLongPathEvents = 512;
constexpr double kLongPathSurvival = 0.99;

double max3(const Rgb& v) { return std::max({v[0], v[1], v[2]}); }
double min3(const Rgb& v) { return std::min({v[0], v[1], v[2]}); }
double sum3(const Rgb& v) { return v[0] + v[1] + v[2]; }

// ------------------------------------------------------------------------------------ random numbers

std::uint64_t splitmix64_next(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// xoshiro256** seeded by splitmix64 from (seed, path index): path i draws the same numbers
// whichever thread traces it.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t path) {
    std::uint64_t h = seed;
    std::uint64_t counter = splitmix64_next(h) + path * 4u * 0x9E3779B97F4A7C15ull;  // disjoint counters per path
    for (auto& s : s_) s = splitmix64_next(counter);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5u, 7) * 9u;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Exponential with unit mean.
  double exponential() { return -std::log1p(-uniform()); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> s_{};
};

// ------------------------------------------------------------------------------------ directions

// Unit vector with cosine `cos_theta` to the unit axis n and azimuth phi around it (Duff et al.'s
// branchless orthonormal basis).
glm::dvec3 around(const glm::dvec3& n, double cos_theta, double phi) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z);
  const double b = n.x * n.y * a;
  const glm::dvec3 t(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const glm::dvec3 s(b, sign + n.y * n.y * a, -n.y);
  const double sin_theta = safe_sqrt((1.0 - cos_theta) * (1.0 + cos_theta));
  return glm::normalize(t * (sin_theta * std::cos(phi)) + s * (sin_theta * std::sin(phi)) + n * cos_theta);
}

// Cosine of the scattering angle drawn from the Rayleigh phase function (inverse CDF: the real
// root of u^3 + 3u - (8 xi - 4) = 0, by Cardano).
double sample_rayleigh_cosine(double xi) {
  const double z = 4.0 * xi - 2.0;
  const double a = std::cbrt(z + std::sqrt(z * z + 1.0));
  return clamp_cosine(a - 1.0 / a);
}

// Below this |g| the Henyey-Greenstein sampler draws uniform directions (its inverse CDF cancels).
constexpr double kIsotropicG = 1e-3;

double sample_hg_cosine(double xi, double g) {
  if (std::abs(g) < kIsotropicG) return clamp_cosine(2.0 * xi - 1.0);
  const double s = (1.0 - g * g) / (1.0 - g + 2.0 * g * xi);
  return clamp_cosine((1.0 + g * g - s * s) / (2.0 * g));
}

double hg_sampling_pdf(double cos_theta, double g) {
  if (std::abs(g) < kIsotropicG) return 1.0 / (4.0 * kPi);
  return henyey_greenstein_phase(cos_theta, g);
}

// ------------------------------------------------------------------------------------ the medium

// Altitude along the ray (r, mu) as a function of distance without the rounding noise of
// sqrt(t^2 + 2 r mu t + r^2) - R_g (of the size of r * 1e-16, which an adaptive quadrature on a
// steep density would chase): from the start, h0 + t (t + 2 r mu) / (r(t) + r) while the ray
// rises (no cancellation for mu >= 0); around the lowest point, h_min + s^2 / (r(t) + r_min)
// with s = t + r mu and r_min = r sqrt(1 - mu^2), when it first descends.
struct RayAltitude {
  RayAltitude(double r, double mu, double bottom_radius)
      : r0(r), mu0(mu), b(r * mu), h0(r - bottom_radius), descends(mu < 0.0),
        r_min(r * safe_sqrt((1.0 - mu) * (1.0 + mu))),
        h_min(((r - bottom_radius) * (r + bottom_radius) - b * b) / (r_min + bottom_radius)) {}
  double operator()(double t) const {
    if (!descends) return h0 + t * (t + 2.0 * b) / (radius_at(r0, mu0, t) + r0);
    const double s = t + b;
    const double denominator = std::sqrt(r_min * r_min + s * s) + r_min;
    return denominator > 0.0 ? h_min + s * s / denominator : h_min;
  }
  double r0, mu0, b, h0;
  bool descends;
  double r_min, h_min;
};

struct PointCoefficients {
  std::array<Rgb, kComponentCount> scattering{};  // per component, at this point
  Rgb sigma_s{0.0}, sigma_t{0.0};
};

struct MediumComponent {
  Rgb scattering{0.0};  // 0 for a component without a phase function (it only absorbs)
  Rgb extinction{0.0};
  DensityProfile density;
  PhaseKind phase = PhaseKind::none;
  double g = 0.0;
  bool scatters = false;
};

// Everything a path needs, set up once per call and shared read-only by the threads.
class Medium {
 public:
  Medium(const AtmosphereParams& params, const glm::dvec3& sun)
      : params_(params), extinction_(params), Rg_(params.bottom_radius), Rt_(params.top_radius),
        thickness_(params.thickness()), sun_(sun) {
    for (int i = 0; i < kComponentCount; ++i) {
      const auto& c = params.component(static_cast<ComponentId>(i));
      if (!c) continue;
      MediumComponent& m = components_[count_++];
      m.scatters = c->phase != PhaseKind::none && max3(c->scattering) > 0.0;
      m.scattering = m.scatters ? c->scattering : Rgb(0.0);
      m.extinction = c->extinction();
      m.density = c->density;
      m.phase = c->phase;
      m.g = c->g;
      max_extinction_[i] = max3(m.extinction);
      any_scatterer_ = any_scatterer_ || m.scatters;
    }
    density_scale_ = detail::density_altitude_scale(params);
    build_layers();
  }

  const AtmosphereParams& params() const { return params_; }
  double bottom_radius() const { return Rg_; }
  double top_radius() const { return Rt_; }
  const glm::dvec3& sun() const { return sun_; }
  bool any_scatterer() const { return any_scatterer_; }
  int component_count() const { return count_; }
  const MediumComponent& component(int i) const { return components_[i]; }
  const Extinction& extinction() const { return extinction_; }

  PointCoefficients at_radius(double radius) const {
    PointCoefficients out;
    const double h = radius - Rg_;
    for (int i = 0; i < count_; ++i) {
      const MediumComponent& c = components_[i];
      const double rho = density_at_altitude(c.density, h, thickness_);
      out.scattering[i] = c.scattering * rho;
      out.sigma_s += out.scattering[i];
      out.sigma_t += c.extinction * rho;
    }
    return out;
  }

  // Sum over components of scattering coefficient times phase function, per channel.
  Rgb scattering_phase(const PointCoefficients& pc, double nu) const {
    Rgb f(0.0);
    for (int i = 0; i < count_; ++i)
      if (components_[i].scatters) {
        const MediumComponent& c = components_[i];
        f += pc.scattering[i] * phase_function(c.phase, c.g, nu);
      }
    return f;
  }

  // Transmittance from radius r towards the point sun at zenith cosine mu_s, to the top; 0 in the
  // planet's shadow. Where the first stretch of the way is already opaque, 0 without the full integral.
  Rgb transmittance_to_sun(double r, double mu_s) const {
    r = clamp_radius(r, Rg_, Rt_);
    if (ray_intersects_ground(r, mu_s, Rg_)) return Rgb(0.0);
    const double d = distance_to_top_boundary(r, mu_s, Rt_);
    if (!(d > 0.0)) return Rgb(1.0);
    const double sigma_here = min3(at_radius(r).sigma_t);
    if (sigma_here > 0.0 && sigma_here * d > 4.0 * kOpaque) {
      const double prefix = 2.0 * kOpaque / sigma_here;
      const Rgb tau = extinction_.optical_depth(columns_along(r, mu_s, {0.0, prefix}, 1e-3 * kOpaque, 1e-3));
      if (min3(tau) > kOpaque) return Rgb(0.0);
    }
    return extinction_.transmittance(
        columns_along(r, mu_s, detail::ray_panel_edges(params_, r, mu_s, d), kColumnTolerance, kColumnTolerance));
  }
  Rgb transmittance_to_sun(const glm::dvec3& x) const {
    const double len = glm::length(x);
    return transmittance_to_sun(len, clamp_cosine(glm::dot(x, sun_) / len));
  }

  // Optical depth an error in columns can make, at most, in any channel.
  double tau_norm(const Columns& c) const {
    double n = 0.0;
    for (int i = 0; i < kComponentCount; ++i) n += max_extinction_[i] * std::abs(c.m[i]);
    return n;
  }

  // Column densities along the ray (r, mu) over the panels between consecutive `edges` (sorted;
  // the integrand smooth inside each), by Gauss-Kronrod 7/15 bisected locally until the estimated
  // optical-depth error is below max(abs_tol, rel_tol * optical depth) in every channel.
  Columns columns_along(double r, double mu, const std::vector<double>& edges, double abs_tol, double rel_tol) const {
    const RayAltitude altitude(r, mu, Rg_);
    auto density = [&](double t) { return densities_at_altitude(params_, altitude(t)); };
    auto norm = [&](const Columns& c) { return tau_norm(c); };
    std::array<detail::Panel<Columns>, 64> first{};
    std::vector<detail::Panel<Columns>> more;
    const size_t n = edges.size() < 2 ? 0 : edges.size() - 1;
    auto panel = [&](size_t i) -> detail::Panel<Columns>& { return i < first.size() ? first[i] : more[i - first.size()]; };
    if (n > first.size()) more.resize(n - first.size());
    RefineState st;
    Columns total{};
    for (size_t i = 0; i < n; ++i) {
      if (!(edges[i + 1] > edges[i])) {
        panel(i) = {edges[i], edges[i], Columns{}, 0.0};
        continue;
      }
      panel(i) = detail::kronrod_panel<Columns>(density, edges[i], edges[i + 1], norm, st.max_abs_f);
      total += panel(i).value;
    }
    const double span = n ? edges[n] - edges[0] : 0.0;
    if (!(span > 0.0)) return total;
    const double tol = std::max(abs_tol, rel_tol * tau_norm(total));
    // Altitudes carry rounding of about 4e-16 (r + t); relative to the steepest density scale
    // that is the noise level of the integrand.
    st.floor = 1e-14 + 4e-16 * (r + std::abs(edges[n])) / density_scale_;
    Columns sum{};
    for (size_t i = 0; i < n; ++i) {
      const detail::Panel<Columns>& p = panel(i);
      sum += refine(density, norm, p, tol * (p.b - p.a) / span, st);
    }
    return sum;
  }

  // ---- radial layers with a constant majorant of the extinction (the largest channel) in each
  int layer_of(double radius) const {
    const auto it = std::upper_bound(layer_radius_.begin(), layer_radius_.end(), radius);
    const int i = static_cast<int>(it - layer_radius_.begin()) - 1;
    return std::clamp(i, 0, layer_count() - 1);
  }
  int layer_count() const { return static_cast<int>(layer_majorant_.size()); }
  // Index of the largest layer boundary below `radius` (-1 if none), of the smallest above it
  // (layer_count() + 1 if none).
  int boundary_below(double radius) const {
    return static_cast<int>(std::lower_bound(layer_radius_.begin(), layer_radius_.end(), radius) - layer_radius_.begin()) - 1;
  }
  int boundary_above(double radius) const {
    return static_cast<int>(std::upper_bound(layer_radius_.begin(), layer_radius_.end(), radius) - layer_radius_.begin());
  }
  double layer_radius(int i) const { return layer_radius_[i]; }
  // A majorant of the extinction over the radii [lo, hi] (each layer's holds a margin of `eps_`
  // beyond its ends, so a segment whose ends lie on layer boundaries takes only its own layer).
  double majorant(double lo, double hi) const {
    double a = lo + eps_, b = hi - eps_;
    if (a > b) a = b = 0.5 * (lo + hi);
    const int i0 = layer_of(a), i1 = layer_of(b);
    double m = 0.0;
    for (int i = i0; i <= i1; ++i) m = std::max(m, layer_majorant_[i]);
    return m;
  }

 private:
  // Bisects a panel until its error estimate meets its share of the tolerance or the rounding
  // level of the integrand (`floor` times its largest value times the panel's length), within a
  // budget of panels per integral.
  struct RefineState {
    double max_abs_f = 0.0;
    double floor = 0.0;
    int budget = 20000;
  };
  template <class F, class N>
  static Columns refine(F& f, N& norm, const detail::Panel<Columns>& p, double tol, RefineState& st) {
    const double m = 0.5 * (p.a + p.b);
    if (p.error <= std::max(tol, st.floor * st.max_abs_f * (p.b - p.a)) || st.budget <= 0 || !(m > p.a && m < p.b))
      return p.value;
    st.budget -= 2;
    const auto left = detail::kronrod_panel<Columns>(f, p.a, m, norm, st.max_abs_f);
    const auto right = detail::kronrod_panel<Columns>(f, m, p.b, norm, st.max_abs_f);
    return refine(f, norm, left, 0.5 * tol, st) + refine(f, norm, right, 0.5 * tol, st);
  }

  // Largest and smallest density of a component over altitudes [h0, h1] (every profile is
  // monotone or, for the tent, unimodal).
  double max_density(const MediumComponent& c, double h0, double h1) const {
    const double peak = c.density.kind == DensityKind::tent ? c.density.center : 0.0;
    return density_at_altitude(c.density, std::clamp(peak, h0, h1), thickness_);
  }
  double min_density(const MediumComponent& c, double h0, double h1) const {
    return std::min(density_at_altitude(c.density, h0, thickness_), density_at_altitude(c.density, h1, thickness_));
  }
  double bound(double h0, double h1, bool upper) const {
    Rgb s(0.0);
    for (int i = 0; i < count_; ++i)
      s += components_[i].extinction * (upper ? max_density(components_[i], h0, h1) : min_density(components_[i], h0, h1));
    return max3(s);
  }

  // Bisects the shell until each layer's majorant wastes little (within a factor 1.3 of the
  // extinction everywhere in it) or the layer is too thin optically to matter (majorant times its
  // longest chord below 0.25).
  void build_layers() {
    eps_ = 1e-12 * Rt_ + 1e-9 * thickness_;
    layer_radius_.assign(1, Rg_);
    layer_majorant_.clear();
    split_layer(0.0, thickness_, 0);
    layer_radius_.back() = Rt_;
  }
  void split_layer(double h0, double h1, int depth) {
    const double upper = bound(h0, h1, true);
    const double r0 = Rg_ + h0, r1 = Rg_ + h1;
    const double chord = 2.0 * safe_sqrt((r1 - r0) * (r1 + r0));
    const bool wasteful = upper * chord > 0.25 && upper > 1.3 * bound(h0, h1, false);
    if (wasteful && depth < 48 && layer_majorant_.size() < 4096 && h1 - h0 > 1e-7 * thickness_) {
      const double hm = 0.5 * (h0 + h1);
      split_layer(h0, hm, depth + 1);
      split_layer(hm, h1, depth + 1);
      return;
    }
    layer_radius_.push_back(Rg_ + h1);
    layer_majorant_.push_back(bound(std::max(h0 - 2.0 * eps_, 0.0), std::min(h1 + 2.0 * eps_, thickness_), true) *
                              (1.0 + 1e-12));
  }

  const AtmosphereParams& params_;
  Extinction extinction_;
  double Rg_, Rt_, thickness_;
  glm::dvec3 sun_;
  std::array<MediumComponent, kComponentCount> components_{};
  std::array<double, kComponentCount> max_extinction_{};  // by ComponentId
  double density_scale_ = 1.0;
  int count_ = 0;
  bool any_scatterer_ = false;
  std::vector<double> layer_radius_;    // layer i spans [layer_radius_[i], layer_radius_[i + 1]]
  std::vector<double> layer_majorant_;  // per layer
  double eps_ = 0.0;
};

// ------------------------------------------------------------------------------------ free flights

// Breakpoints of a straight flight from (r0, mu0) where it crosses a layer boundary (and its
// lowest point), in increasing order, ending with the flight's length d.
class LayerWalker {
 public:
  LayerWalker(const Medium& m, double r0, double mu0, double d) : m_(m), r0_(r0), mu0_(mu0), d_(d) {
    inward_ = mu0 < 0.0;
    t_turn_ = inward_ ? -r0 * mu0 : 0.0;
    // The next boundary to cross: inward the largest below r0, outward the smallest above it.
    k_ = inward_ ? m.boundary_below(r0) : m.boundary_above(r0);
  }
  double turning_distance() const { return mu0_ < 0.0 ? -r0_ * mu0_ : -1.0; }
  double next(double t_prev) {
    double t = d_;
    if (inward_) {
      if (k_ >= 0 && ray_intersects_ground(r0_, mu0_, m_.layer_radius(k_))) {
        t = distance_to_bottom_boundary(r0_, mu0_, m_.layer_radius(k_));
        --k_;
      } else {
        inward_ = false;
        ++k_;
        t = t_turn_;
      }
    } else if (k_ <= m_.layer_count()) {
      t = distance_to_top_boundary(r0_, mu0_, m_.layer_radius(k_));
      ++k_;
    }
    return std::min(std::max(t, t_prev), d_);
  }

 private:
  const Medium& m_;
  double r0_, mu0_, d_;
  bool inward_ = false;
  double t_turn_ = 0.0;
  int k_ = 0;
};

enum class FlightEnd { scattered, ground, escaped, absorbed };

struct FlightResult {
  FlightEnd end = FlightEnd::escaped;
  double distance = 0.0;
  PointCoefficients coefficients;  // at a scattering event
};

// Spectral delta tracking (null collisions under the layered majorant; the event is chosen with
// probabilities from the throughput-weighted coefficients of all three channels, absorption is
// a weight). On a scattering event `w` becomes the throughput before the scattering coefficient
// (w / (majorant * P_scatter)); the vertex then applies the coefficients.
// With force_collision the first tentative collision of a thin flight that would otherwise
// escape is drawn within it (from the majorant's exponential truncated to the flight, weight
// 1 - exp(-majorant optical depth)): fewer paths are lost to space, more reach the thin, sunlit
// air above a shadow (twilight), and an irradiance path always gets its first event.
FlightResult fly(const Medium& m, const glm::dvec3& origin, const glm::dvec3& dir, Rgb& w, Rng& rng,
                 bool start_on_ground = false, bool force_collision = false) {
  const double Rg = m.bottom_radius(), Rt = m.top_radius();
  const double len = glm::length(origin);
  const double r0 = start_on_ground ? Rg : clamp_radius(len, Rg, Rt);
  const double mu0 = clamp_cosine(glm::dot(origin, dir) / len);
  const bool hits_ground = ray_intersects_ground(r0, mu0, Rg);
  const double d = distance_to_nearest_boundary(r0, mu0, Rg, Rt, hits_ground);
  FlightResult result;
  LayerWalker walker(m, r0, mu0, d);
  const double t_turn = walker.turning_distance();
  const double r_turn = r0 * safe_sqrt((1.0 - mu0) * (1.0 + mu0));

  // Pieces of the flight between layer crossings, each with its majorant, made as needed.
  struct Piece {
    double a, b, majorant;
  };
  thread_local std::vector<Piece> pieces;
  pieces.clear();
  double made_to = 0.0;
  auto make_piece = [&]() {
    if (!(made_to < d)) return false;
    const double a = made_to, b = walker.next(a);
    const double ra = radius_at(r0, mu0, a), rb = radius_at(r0, mu0, b);
    double lo = std::min(ra, rb);
    const double hi = std::max(ra, rb);
    if (t_turn > a && t_turn < b) lo = std::min(lo, r_turn);
    pieces.push_back({a, b, b > a ? m.majorant(lo, hi) : 0.0});
    made_to = b;
    return true;
  };
  // A tentative collision at t: true when the flight ends there (scattered or absorbed).
  auto collide = [&](double t, double majorant) {
    const PointCoefficients pc = m.at_radius(radius_at(r0, mu0, t));
    Rgb sigma_n;
    for (int c = 0; c < 3; ++c) sigma_n[c] = std::max(majorant - pc.sigma_t[c], 0.0);
    const double scatter = sum3(w * pc.sigma_s), null = sum3(w * sigma_n);
    if (!(scatter + null > 0.0)) {
      result.end = FlightEnd::absorbed;
      return true;
    }
    if (rng.uniform() * (scatter + null) < scatter) {
      w = w / (majorant * (scatter / (scatter + null)));
      result.end = FlightEnd::scattered;
      result.distance = t;
      result.coefficients = pc;
      return true;
    }
    w = w * sigma_n / (majorant * (null / (scatter + null)));
    return false;
  };

  size_t k = 0;     // current piece
  double t = 0.0;   // current distance
  // Forcing pays where the flight is optically thin; past a majorant optical depth of 3 (a
  // collision is 95 % sure anyway) the flight is tracked as usual. A flight towards the ground is
  // never forced: its ground branch must keep its chance.
  double tau = 0.0;
  if (force_collision && !hits_ground)
    while (tau < 3.0 && make_piece()) tau += pieces.back().majorant * (pieces.back().b - pieces.back().a);
  force_collision = force_collision && !hits_ground && !(made_to < d) && tau < 3.0;
  if (force_collision) {
    if (tau > 0.0) {
      const double hit_probability = -std::expm1(-tau);
      w = w * hit_probability;
      double rest = -std::log1p(-rng.uniform() * hit_probability);  // in [0, tau)
      size_t last = 0;
      for (k = 0; k < pieces.size(); ++k) {
        const double piece_tau = pieces[k].majorant * (pieces[k].b - pieces[k].a);
        if (piece_tau > 0.0) last = k;
        if (piece_tau > rest) break;
        rest -= piece_tau;
      }
      if (k == pieces.size()) {  // rounding: the end of the last piece with any majorant
        k = last;
        rest = pieces[k].majorant * (pieces[k].b - pieces[k].a);
      }
      t = std::min(pieces[k].a + rest / pieces[k].majorant, pieces[k].b);
      if (collide(t, pieces[k].majorant)) return result;
    } else {
      k = pieces.size();
    }
  }
  for (bool resume = force_collision; ; resume = false) {
    if (k >= pieces.size() && !make_piece()) break;
    const Piece p = pieces[k];
    if (!resume) t = p.a;  // exponential steps are memoryless: each piece starts afresh
    if (p.majorant > 0.0)
      for (t += rng.exponential() / p.majorant; t < p.b; t += rng.exponential() / p.majorant)
        if (collide(t, p.majorant)) return result;
    ++k;
  }
  result.end = hits_ground ? FlightEnd::ground : FlightEnd::escaped;
  result.distance = d;
  return result;
}

// ------------------------------------------------------------------------------------ paths

struct Vertex {
  bool in_air = true;
  glm::dvec3 x{0.0};
  glm::dvec3 d_in{0.0};  // direction of travel (away from the camera) that reached x
  Rgb w{0.0};            // air: throughput before the scattering coefficients; ground: arriving throughput
  PointCoefficients coefficients;
};

// Samples the next direction at an air vertex from the mixture of the components' phase
// functions (weights from the throughput-weighted scattering coefficients) and turns v.w into
// the throughput after scattering. False when nothing scatters.
bool scatter_direction(const Medium& m, const Vertex& v, Rng& rng, glm::dvec3& dir, Rgb& w) {
  std::array<double, kComponentCount> q{};
  double total = 0.0;
  for (int i = 0; i < m.component_count(); ++i) {
    q[i] = m.component(i).scatters ? sum3(v.w * v.coefficients.scattering[i]) : 0.0;
    total += q[i];
  }
  if (!(total > 0.0)) return false;
  double pick = rng.uniform() * total;
  int k = 0;
  while (k + 1 < m.component_count() && (pick >= q[k] || q[k] == 0.0)) {
    pick -= q[k];
    ++k;
  }
  if (q[k] == 0.0) return false;  // unreachable: rounding guard
  const MediumComponent& chosen = m.component(k);
  const double xi = rng.uniform();
  const double cos_theta = chosen.phase == PhaseKind::rayleigh ? sample_rayleigh_cosine(xi) : sample_hg_cosine(xi, chosen.g);
  dir = around(v.d_in, cos_theta, 2.0 * kPi * rng.uniform());
  const double nu = clamp_cosine(glm::dot(dir, v.d_in));
  double pdf = 0.0;
  for (int i = 0; i < m.component_count(); ++i)
    if (q[i] > 0.0)
      pdf += q[i] / total *
             (m.component(i).phase == PhaseKind::rayleigh ? rayleigh_phase(nu) : hg_sampling_pdf(nu, m.component(i).g));
  if (!(pdf > 0.0)) return false;
  w = v.w * m.scattering_phase(v.coefficients, nu) / pdf;
  return true;
}

// Traces a path from its first air scattering event; returns its radiance contribution (units
// of solar irradiance per sr) of orders first_event..max_events.
Rgb trace(const Medium& m, Vertex v, Rng& rng, int max_events, int events = 1) {
  const AtmosphereParams& p = m.params();
  const Rgb E = p.solar_irradiance, albedo = p.ground_albedo;
  const bool reflective = max3(albedo) > 0.0;
  Rgb radiance(0.0);
  double w_ref = -1.0;
  for (;;) {
    glm::dvec3 dir;
    Rgb w;
    bool on_ground = false;
    if (v.in_air) {
      const Rgb t_sun = m.transmittance_to_sun(v.x);
      if (max3(t_sun) > 0.0)
        radiance += v.w * m.scattering_phase(v.coefficients, clamp_cosine(glm::dot(m.sun(), v.d_in))) * t_sun * E;
      if (max_events > 0 && events >= max_events) break;
      if (!scatter_direction(m, v, rng, dir, w)) break;
    } else {
      on_ground = true;
      const glm::dvec3 n = v.x / p.bottom_radius;
      const double mu_s = clamp_cosine(glm::dot(n, m.sun()));
      if (mu_s > 0.0 && reflective) {
        const Rgb t_sun = m.transmittance_to_sun(p.bottom_radius, mu_s);
        radiance += v.w * albedo * (mu_s / kPi) * t_sun * E;
      }
      if (max_events > 0 && events >= max_events) break;
      if (!reflective) break;
      const double u = rng.uniform();
      dir = around(n, std::sqrt(u), 2.0 * kPi * rng.uniform());
      w = v.w * albedo;  // Lambertian BRDF a/pi times cos over the cosine-weighted pdf cos/pi
    }
    // Russian roulette against the throughput of the first bounce.
    const double level = max3(w);
    if (!(level > 0.0)) break;
    if (w_ref < 0.0) w_ref = level;
    if (level < 0.1 * w_ref) {
      const double survive = level / (0.1 * w_ref);
      if (rng.uniform() >= survive) break;
      w = w / survive;
    }
    // Paths that wander for very long (a random walk deep in optically thick air: its return
    // time is heavy-tailed) end after on average 100 more events; unbiased, and never reached
    // by the presets (seed: 3 paths in 1e5 pass 300 events).
    if (events > kLongPathEvents) {
      if (rng.uniform() >= kLongPathSurvival) break;
      w = w / kLongPathSurvival;
    }
    const FlightResult f = fly(m, v.x, dir, w, rng, on_ground, true);
    if (f.end == FlightEnd::scattered) {
      v.in_air = true;
      v.x = v.x + dir * f.distance;
      v.coefficients = f.coefficients;
    } else if (f.end == FlightEnd::ground) {
      v.in_air = false;
      const glm::dvec3 g = v.x + dir * f.distance;
      v.x = g * (p.bottom_radius / glm::length(g));
    } else {
      break;
    }
    v.d_in = dir;
    v.w = w;
    ++events;
  }
  return radiance;
}

// ------------------------------------------------------------------------------------ first vertex

// Where the first scattering event of a path falls on the view segment: a piecewise-constant
// density over cells (fine in optical depth), a mixture of "transmittance times scattering
// coefficient" and "single-scattering integrand" per channel, plus a little uniform density so
// that every point of air can be drawn. Cumulative columns at the cell edges give the exact
// transmittance to the camera at the drawn point (with the rest of the cell integrated then).
class SegmentSampler {
 public:
  SegmentSampler(const Medium& m, double r, double mu, double length, const glm::dvec3& p0, const glm::dvec3& v)
      : m_(m), r_(r), mu_(mu), length_(length) {
    const AtmosphereParams& p = m.params();
    std::vector<double> edges = detail::ray_panel_edges(p, r, mu, length);
    add_shadow_edges(p, glm::dot(p0, m.sun()) / r, glm::dot(v, m.sun()), edges);
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    const int panels = static_cast<int>(edges.size()) - 1;
    const int per_panel = std::max(1, (256 + panels - 1) / panels);
    const Extinction& ext = m.extinction();
    const double nu = clamp_cosine(glm::dot(v, m.sun()));
    Columns cum{};
    std::vector<Rgb> a_weight, b_weight;
    edge_.push_back(0.0);
    cum_.push_back(cum);
    for (int i = 0; i < panels; ++i)
      for (int j = 0; j < per_panel; ++j) {
        const double a = edges[i] + (edges[i + 1] - edges[i]) * j / per_panel;
        const double b = j + 1 == per_panel ? edges[i + 1] : edges[i] + (edges[i + 1] - edges[i]) * (j + 1) / per_panel;
        if (!(b > a)) continue;
        // Sunlight at the coarse cell's middle, for the single-scattering part of the density.
        const double t_mid = 0.5 * (a + b);
        const Rgb t_sun = m.transmittance_to_sun(p0 + v * t_mid);
        refine(a, b, m.columns_along(r, mu, {a, b}, 1e-12, 1e-12), cum, t_sun, nu, ext, a_weight, b_weight, 0);
      }
    // Normalise each channel's two densities and mix them.
    Rgb a_total(0.0), b_total(0.0);
    for (size_t i = 0; i < a_weight.size(); ++i) {
      a_total += a_weight[i];
      b_total += b_weight[i];
    }
    int na = 0, nb = 0;
    for (int c = 0; c < 3; ++c) {
      na += a_total[c] > 0.0;
      nb += b_total[c] > 0.0;
    }
    const double wa = na ? (nb ? 0.5 : 1.0) : 0.0, wb = nb ? 0.5 : 0.0, wu = (na || nb) ? 1e-3 : 1.0;
    const size_t n = a_weight.size();
    cdf_.assign(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) {
      double pi = wu * (edge_[i + 1] - edge_[i]) / length_;
      for (int c = 0; c < 3; ++c) {
        if (a_total[c] > 0.0) pi += wa / na * a_weight[i][c] / a_total[c];
        if (b_total[c] > 0.0) pi += wb / nb * b_weight[i][c] / b_total[c];
      }
      cdf_[i + 1] = cdf_[i] + pi;
    }
    const double total = cdf_[n];
    for (double& c : cdf_) c /= total;
    cdf_[n] = 1.0;
  }

  // Draws the first scattering point: distance t along the segment and throughput
  // T(camera, t) / pdf(t). False where the drawn cell has no probability (never in practice).
  bool sample(Rng& rng, double& t, Rgb& w) const {
    const double u = rng.uniform();
    const size_t n = cdf_.size() - 1;
    size_t i = static_cast<size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
    i = std::clamp<size_t>(i, 1, n) - 1;
    const double prob = cdf_[i + 1] - cdf_[i];
    const double a = edge_[i], b = edge_[i + 1];
    if (!(prob > 0.0) || !(b > a)) return false;
    t = a + (b - a) * rng.uniform();
    const Columns columns = cum_[i] + m_.columns_along(r_, mu_, {a, t}, 1e-11, 1e-11);
    w = m_.extinction().transmittance(columns) / (prob / (b - a));
    return true;
  }

  size_t cells() const { return edge_.size() - 1; }

 private:
  // Shadow boundary: where the view ray crosses the cylinder of radius R_g behind the planet.
  void add_shadow_edges(const AtmosphereParams& p, double mu_s, double nu, std::vector<double>& edges) const {
    const double a = (1.0 - nu) * (1.0 + nu);
    const double b = r_ * (mu_ - mu_s * nu);
    const double c = r_ * r_ * (1.0 - mu_s) * (1.0 + mu_s) - p.bottom_radius * p.bottom_radius;
    const double disc = b * b - a * c;
    if (a > 0.0 && disc >= 0.0) {
      const double q = -b - std::copysign(std::sqrt(disc), b);
      for (double t : {q / a, q != 0.0 ? c / q : 0.0})
        if (t > 0.0 && t < length_) edges.push_back(t);
    }
  }

  // Splits [a, b] until each cell spans at most 0.05 of optical depth (in the largest channel),
  // except where the air before it is already opaque; appends the cells and their weights.
  void refine(double a, double b, const Columns& columns, Columns& cum, const Rgb& t_sun, double nu,
              const Extinction& ext, std::vector<Rgb>& a_weight, std::vector<Rgb>& b_weight, int depth) {
    const double dtau = max3(ext.optical_depth(columns));
    const double tau_before = min3(ext.optical_depth(cum));
    if (dtau > 0.05 && tau_before < 50.0 && depth < 8 && edge_.size() < (1u << 15)) {
      const int pieces = static_cast<int>(std::min(16.0, std::ceil(dtau / 0.05)));
      for (int k = 0; k < pieces; ++k) {
        const double a1 = a + (b - a) * k / pieces, b1 = k + 1 == pieces ? b : a + (b - a) * (k + 1) / pieces;
        if (b1 > a1) refine(a1, b1, m_.columns_along(r_, mu_, {a1, b1}, 1e-12, 1e-12), cum, t_sun, nu, ext, a_weight, b_weight, depth + 1);
      }
      return;
    }
    const double t_mid = 0.5 * (a + b);
    const PointCoefficients pc = m_.at_radius(radius_at(r_, mu_, t_mid));
    const Rgb t_cam = ext.transmittance(cum + columns * 0.5);
    const Rgb aw = t_cam * pc.sigma_s * (b - a);
    a_weight.push_back(aw);
    b_weight.push_back(t_cam * m_.scattering_phase(pc, nu) * t_sun * m_.params().solar_irradiance * (b - a));
    cum += columns;
    edge_.push_back(b);
    cum_.push_back(cum);
  }

  const Medium& m_;
  double r_, mu_, length_;
  std::vector<double> edge_;   // cell edges, from 0 to length
  std::vector<Columns> cum_;   // columns from the segment's start to each edge
  std::vector<double> cdf_;    // cumulative probability at each edge
};

// ------------------------------------------------------------------------------------ estimates

struct Accumulator {
  double n = 0.0;
  Rgb mean{0.0}, m2{0.0};
  void add(const Rgb& x) {
    n += 1.0;
    const Rgb delta = x - mean;
    mean += delta / n;
    m2 += delta * (x - mean);
  }
  void merge(const Accumulator& o) {
    if (o.n == 0.0) return;
    const double total = n + o.n;
    const Rgb delta = o.mean - mean;
    mean += delta * (o.n / total);
    m2 += o.m2 + delta * delta * (n * o.n / total);
    n = total;
  }
};

void check_options(const MonteCarloOptions& o) {
  if (o.paths == 0) throw Error("monte carlo: paths must be >= 1");
  if (o.max_scattering_events < 0) throw Error("monte carlo: max_scattering_events must be >= 0 (0 = unlimited)");
  if (o.threads < 0) throw Error("monte carlo: threads must be >= 0 (0 = all cores)");
  if (!(o.target_relative_error >= 0.0) || !std::isfinite(o.target_relative_error))
    throw Error("monte carlo: target_relative_error must be finite and >= 0 (0 = run all paths)");
  for (int c = 0; c < 3; ++c)
    if (!(o.target_absolute_error[c] >= 0.0) || !std::isfinite(o.target_absolute_error[c]))
      throw Error("monte carlo: target_absolute_error must be finite and >= 0");
  if ((o.paths - 1) / kBlockPaths >= static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw Error("monte carlo: too many paths");
}

// Runs path(rng) for every path index in fixed blocks and merges the blocks in order. With a
// target relative error, paths run in rounds (1024 first, then as many as the standard errors so
// far predict, at most doubling the total) until every channel meets it or `paths` is reached;
// the rounds depend only on the merged results, so the result is thread-independent too.
template <class Path>
void estimate(const MonteCarloOptions& o, MonteCarloEstimate& out, Path&& path) {
  Accumulator total;
  std::uint64_t done = 0;
  const bool targeted = o.target_relative_error > 0.0 || max3(o.target_absolute_error) > 0.0;
  std::uint64_t round = targeted ? std::min<std::uint64_t>(o.paths, std::max<std::uint64_t>(o.min_paths, 1)) : o.paths;
  auto standard_error = [&](int c) {
    return total.n > 1.0 ? std::sqrt(std::max(total.m2[c], 0.0) / (total.n * (total.n - 1.0)))
                         : std::numeric_limits<double>::infinity();
  };
  while (done < o.paths) {
    const std::uint64_t count = std::min(round, o.paths - done);
    const std::uint64_t blocks = (count + kBlockPaths - 1) / kBlockPaths;
    std::vector<Accumulator> partial(blocks);
    detail::parallel_for(static_cast<int>(blocks), BakeOptions{o.threads, {}}, "monte carlo", [&](int b) {
      const std::uint64_t begin = done + static_cast<std::uint64_t>(b) * kBlockPaths;
      const std::uint64_t end = std::min(done + count, begin + kBlockPaths);
      Accumulator acc;
      for (std::uint64_t i = begin; i < end; ++i) {
        Rng rng(o.seed, i);
        acc.add(path(rng));
      }
      partial[b] = acc;
    });
    for (const Accumulator& a : partial) total.merge(a);
    done += count;
    if (targeted) {
      // Paths the worst channel needs if its per-path spread holds (1/sqrt(n) law), 5 % more;
      // the next round adds between a quarter of and as many paths as are done.
      double ratio = 0.0;
      for (int c = 0; c < 3; ++c) {
        const double se = standard_error(c);
        const double goal = std::max(o.target_relative_error * total.mean[c], o.target_absolute_error[c]);
        if (se > goal) ratio = std::max(ratio, goal > 0.0 ? (se / goal) * (se / goal) : 4.0);
      }
      if (ratio == 0.0) break;
      const double wanted = std::clamp((1.05 * ratio - 1.0) * static_cast<double>(done), 0.25 * static_cast<double>(done),
                                       static_cast<double>(done));
      round = (static_cast<std::uint64_t>(wanted) + kBlockPaths - 1) / kBlockPaths * kBlockPaths;
    }
  }
  out.paths = done;
  out.radiance = glm::max(total.mean, Rgb(0.0));
  for (int c = 0; c < 3; ++c) out.standard_error[c] = standard_error(c);
}

}  // namespace

MonteCarloEstimate monte_carlo_radiance(const AtmosphereParams& params, const AirSegment& seg,
                                        const MonteCarloOptions& options) {
  check_options(options);
  MonteCarloEstimate out;
  if (!seg.in_air || !(seg.length > 0.0)) return out;
  const double r = clamp_radius(seg.r, params.bottom_radius, params.top_radius);
  const double mu = clamp_cosine(seg.mu), mu_s = clamp_cosine(seg.mu_s);
  out.transmittance = reference_transmittance(params, r, mu, seg.length);
  // A frame with the camera's segment start on +z and the view in the x-z plane.
  const double sin_v = safe_sqrt((1.0 - mu) * (1.0 + mu));
  const glm::dvec3 p0(0.0, 0.0, r), v(sin_v, 0.0, mu);
  const double sin_s = safe_sqrt((1.0 - mu_s) * (1.0 + mu_s));
  double sx = sin_s;
  if (sin_v > 1e-12) sx = std::clamp((clamp_cosine(seg.nu) - mu * mu_s) / sin_v, -sin_s, sin_s);
  const glm::dvec3 sun = glm::normalize(glm::dvec3(sx, safe_sqrt((sin_s - sx) * (sin_s + sx)), mu_s));
  const Medium medium(params, sun);
  if (!medium.any_scatterer()) return out;
  const SegmentSampler sampler(medium, r, mu, seg.length, p0, v);
  estimate(options, out, [&](Rng& rng) {
    double t = 0.0;
    Vertex first;
    if (!sampler.sample(rng, t, first.w)) return Rgb(0.0);
    first.x = p0 + v * t;
    first.d_in = v;
    first.coefficients = medium.at_radius(radius_at(r, mu, t));
    return trace(medium, first, rng, options.max_scattering_events);
  });
  return out;
}

MonteCarloEstimate monte_carlo_radiance(const AtmosphereParams& params, const ViewRay& ray,
                                        const MonteCarloOptions& options) {
  return monte_carlo_radiance(params, clip_to_atmosphere(ray, glm::dvec3(0.0), params.bottom_radius, params.top_radius),
                              options);
}

MonteCarloEstimate monte_carlo_sky_irradiance(const AtmosphereParams& params, double r, double mu_s,
                                              const MonteCarloOptions& options) {
  check_options(options);
  MonteCarloEstimate out;
  r = std::max(r, params.bottom_radius);
  if (!(r < params.top_radius)) return out;
  mu_s = clamp_cosine(mu_s);
  const glm::dvec3 sun(safe_sqrt((1.0 - mu_s) * (1.0 + mu_s)), 0.0, mu_s);
  const Medium medium(params, sun);
  if (!medium.any_scatterer()) return out;
  const glm::dvec3 p0(0.0, 0.0, r), up(0.0, 0.0, 1.0);
  const int max_events = options.max_scattering_events;
  estimate(options, out, [&](Rng& rng) {
    // A cosine-weighted view direction (pdf cos / pi), then the radiance along it by a path whose
    // first event is drawn by a forced free flight: irradiance = pi * radiance.
    const double u = rng.uniform();
    const glm::dvec3 dir = around(up, std::sqrt(u), 2.0 * kPi * rng.uniform());
    Vertex first;
    first.w = Rgb(1.0);
    const FlightResult f = fly(medium, p0, dir, first.w, rng, r == params.bottom_radius, true);
    if (f.end != FlightEnd::scattered) return Rgb(0.0);
    first.x = p0 + dir * f.distance;
    first.d_in = dir;
    first.coefficients = f.coefficients;
    return trace(medium, first, rng, max_events) * kPi;
  });
  return out;
}

}  // namespace atmolut
