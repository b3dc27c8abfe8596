#include "phase_kernels.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>

#include "atmolut/physics.h"
#include "quadrature.h"

namespace atmolut::detail {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

PhaseProductKernel::PhaseProductKernel(const std::vector<const Component*>& factors) {
  constexpr int kMaxOrder = 2000;
  std::vector<double> product(kMaxOrder + 1, 1.0);
  for (const Component* f : factors) {
    const std::vector<double> m = legendre_moments(*f, kMaxOrder);
    for (int l = 0; l <= kMaxOrder; ++l) product[l] *= m[l];
  }
  for (int l = 0; l <= kMaxOrder; ++l) {
    const double c = (2.0 * l + 1.0) / (4.0 * kPi) * product[l];
    coefficients_.push_back(c);
    if (l > 2 && std::abs(c) < 1e-9 * coefficients_[0]) {
      converged_ = true;
      break;
    }
  }
}

double PhaseProductKernel::operator()(double x) const {
  double p0 = 1.0, p1 = x, k = coefficients_.empty() ? 0.0 : coefficients_[0];
  if (coefficients_.size() > 1) k += coefficients_[1] * x;
  for (size_t i = 1; i + 1 < coefficients_.size(); ++i) {
    const double l = static_cast<double>(i);
    const double p2 = ((2.0 * l + 1.0) * x * p1 - l * p0) / (l + 1.0);
    k += coefficients_[i + 1] * p2;
    p0 = p1;
    p1 = p2;
  }
  return std::max(k, 0.0);
}

const MieMieKernel& mie_mie_kernel_table(const Component& mie) {
  // One table per phase function, kept for the program's life: a LutSet holds a pointer to its
  // own, and a lookup then skips this search and its lock.
  static std::mutex mutex;
  static std::vector<std::unique_ptr<MieMieKernel>> tables;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& t : tables)
    if (t->kind == mie.phase && t->g == mie.g) return *t;
  auto t = std::make_unique<MieMieKernel>();
  t->kind = mie.phase;
  t->g = mie.g;
  const PhaseProductKernel kernel(mie, mie);
  for (int i = 0; i <= MieMieKernel::kIntervals; ++i) {
    const double s = double(i) / MieMieKernel::kIntervals;
    t->k.push_back(kernel(1.0 - 2.0 * s * s));
  }
  tables.push_back(std::move(t));
  return *tables.back();
}

double MieMieKernel::operator()(double nu) const {
  const double x = std::clamp(std::sqrt(std::max(0.0, 0.5 * (1.0 - nu))), 0.0, 1.0) * kIntervals;
  const int i0 = std::min(static_cast<int>(x), kIntervals - 1);
  const double w = x - i0;
  return k[i0] * (1.0 - w) + k[i0 + 1] * w;
}

double mie_mie_kernel(const Component& mie, double nu) {
  thread_local const MieMieKernel* last = nullptr;
  if (!last || last->kind != mie.phase || last->g != mie.g) last = &mie_mie_kernel_table(mie);
  return (*last)(nu);
}

}  // namespace atmolut::detail
