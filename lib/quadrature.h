#pragma once
// Quadrature used by the reference integrators and the bakers (internal header).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace atmolut::detail {

// Gauss-Legendre nodes and weights on [-1, 1], by Newton iteration on P_n.
struct GaussLegendre {
  std::vector<double> nodes, weights;
  explicit GaussLegendre(int n);
};

// Gauss-Kronrod 7/15 constants (QUADPACK qk15): Kronrod nodes in [0, 1], Kronrod weights, and
// the weights of the embedded 7-point Gauss rule at the odd-indexed Kronrod nodes.
inline constexpr std::array<double, 8> kKronrodNodes = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
inline constexpr std::array<double, 8> kKronrodWeights = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr std::array<double, 4> kGauss7Weights = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

template <class V>
struct Panel {
  double a, b;
  V value;
  double error;
};

// One 15-point Kronrod estimate of the integral of f over [a, b] and its error (|K15 - G7|).
template <class V, class F, class Norm>
Panel<V> kronrod_panel(F& f, double a, double b, Norm norm, double& max_abs_f) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  V fc = f(c);
  V kronrod = fc * kKronrodWeights[7];
  V gauss = fc * kGauss7Weights[3];
  max_abs_f = std::max(max_abs_f, norm(fc));
  for (int i = 0; i < 7; ++i) {
    const double dx = h * kKronrodNodes[i];
    V f1 = f(c - dx), f2 = f(c + dx);
    max_abs_f = std::max({max_abs_f, norm(f1), norm(f2)});
    V sum = f1 + f2;
    kronrod = kronrod + sum * kKronrodWeights[i];
    if (i % 2 == 1) gauss = gauss + sum * kGauss7Weights[i / 2];
  }
  Panel<V> p{a, b, kronrod * h, 0.0};
  p.error = norm((kronrod - gauss) * h);
  return p;
}

// Globally adaptive Gauss-Kronrod over the panels between consecutive `edges` (sorted): splits
// the panel of largest error until the summed error estimate is below rel_tol times the
// integral's norm (or an absolute floor far below any value that matters).
template <class V, class F, class Norm>
V integrate_adaptive(F&& f, const std::vector<double>& edges, double rel_tol, Norm norm,
                     int max_panels = 4000) {
  std::vector<Panel<V>> panels;
  double max_abs_f = 0.0;
  for (size_t i = 0; i + 1 < edges.size(); ++i)
    if (edges[i + 1] > edges[i]) panels.push_back(kronrod_panel<V>(f, edges[i], edges[i + 1], norm, max_abs_f));
  V total{};
  if (panels.empty()) return total;
  const double span = edges.back() - edges.front();
  auto sum = [&](double& error) {
    V s = panels[0].value;
    error = panels[0].error;
    for (size_t i = 1; i < panels.size(); ++i) {
      s = s + panels[i].value;
      error += panels[i].error;
    }
    return s;
  };
  double error = 0.0;
  total = sum(error);
  while (static_cast<int>(panels.size()) < max_panels) {
    const double tolerance = std::max(rel_tol * norm(total), 1e-15 * max_abs_f * span);
    if (error <= tolerance) break;
    size_t worst = 0;
    for (size_t i = 1; i < panels.size(); ++i)
      if (panels[i].error > panels[worst].error) worst = i;
    const Panel<V> p = panels[worst];
    const double m = 0.5 * (p.a + p.b);
    if (!(m > p.a && m < p.b)) break;  // panel at the resolution of doubles
    panels[worst] = kronrod_panel<V>(f, p.a, m, norm, max_abs_f);
    panels.push_back(kronrod_panel<V>(f, m, p.b, norm, max_abs_f));
    total = sum(error);
  }
  return total;
}

}  // namespace atmolut::detail
