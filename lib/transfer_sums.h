#pragma once
// The sums a multiple-scattering transfer table is made of (internal header), for both bakers of
// Psi_ms (the fast mode's bake_multiple_transfer and the exact mode's orders of scattering):
// the light arriving from each direction into Psi and its shape, and the table's texels from
// those sums.
#include <algorithm>
#include <vector>

#include "atmolut/scattering_lut.h"

namespace atmolut::detail {

// Adds light l (already times its direction's weight over 4 pi) that arrives from the direction
// with components w_z (up) and w_h (towards the sun) to a texel's kTransferQuantities sums, in
// SunAngleTable's order: Psi, then the five weighted means of LightShape's definition.
inline void add_shaped_light(double* sums, const Rgb& l, double w_z, double w_h) {
  double weight[kTransferQuantities];
  transfer_weights(w_z, w_h, weight);
  for (int q = 0; q < kTransferQuantities; ++q)
    for (int c = 0; c < 3; ++c) sums[q * 3 + c] += std::max(l[c], 0.0) * weight[q];
}

// A transfer table's texels: Psi (RGB a texel, with any geometric tail) and the shape's five
// means, each Psi times its ratio in the sums over the orders computed (`shaped`:
// kTransferQuantities RGB sums a texel; isotropic where they are 0); with mie_peak (order 1's
// Mie light's sums), the same six of that light after them.
std::vector<float> shaped_texels(const std::vector<double>& psi, const std::vector<double>& shaped,
                                 const std::vector<double>* mie_peak = nullptr);

}  // namespace atmolut::detail
