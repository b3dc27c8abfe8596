#pragma once
// Kernels of the phase functions (internal header), from their Legendre moments
// (legendre_moments, physics.h): the integral of the product of two over the sphere (Funk-Hecke), and the Mie-by-Mie kernel the evaluation applies
// to the multiple_mie quantity.
#include <vector>

#include "atmolut/params.h"

namespace atmolut::detail {

// The integral over the sphere of the product of two phase functions, K(x) = int P_a(omega . v)
// P_b(omega . s) d omega with x = v . s, by Funk-Hecke from their Legendre moments p_l:
// K(x) = sum_l (2l + 1) / (4 pi) p_l^a p_l^b P_l(x). The series converges like (g_a g_b)^l;
// converged() is false past 2000 terms (g above about 0.99). For two Henyey-Greenstein
// functions it is Henyey-Greenstein with g_a g_b. With more factors, the kernel of a chain of
// scatterings: K_abc is the integral of P_a against K_bc.
class PhaseProductKernel {
 public:
  PhaseProductKernel() = default;
  PhaseProductKernel(const Component& a, const Component& b) : PhaseProductKernel(std::vector<const Component*>{&a, &b}) {}
  explicit PhaseProductKernel(const std::vector<const Component*>& factors);
  bool converged() const { return converged_; }
  double operator()(double x) const;

 private:
  std::vector<double> coefficients_;
  bool converged_ = false;
};

// K(nu) of PhaseProductKernel(mie, mie), from a table of 1025 samples in sin(theta / 2) built
// once per phase function (the evaluation multiplies the multiple_mie quantity by it).
struct MieMieKernel {
  static constexpr int kIntervals = 1024;
  PhaseKind kind = PhaseKind::none;
  double g = 0.0;
  std::vector<double> k;  // kIntervals + 1 samples
  double operator()(double nu) const;
};
// The table of this phase function, built on first use and never freed (references stay valid).
const MieMieKernel& mie_mie_kernel_table(const Component& mie);
double mie_mie_kernel(const Component& mie, double nu);

}  // namespace atmolut::detail
