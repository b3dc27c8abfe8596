#include "transfer_sums.h"

#include "scattering_bake.h"

namespace atmolut::detail {

namespace {

// Psi and the shape's five means from their kTransferQuantities RGB sums a texel (isotropic
// where the sums are 0), into the texel's quantities q0.. (stride nq RGB quantities).
void put_shaped(const std::vector<double>& psi, const std::vector<double>& sums, int nq, int q0, std::vector<float>& texels) {
  const size_t count = psi.size() / 3;
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < 3; ++c) {
      const double* sum = &sums[i * kTransferQuantities * 3];
      float* out = &texels[(i * nq + q0) * 3];
      out[c] = static_cast<float>(psi[i * 3 + c]);
      for (int q = 1; q < kTransferQuantities; ++q)
        out[q * 3 + c] = static_cast<float>(psi[i * 3 + c] * (sum[c] > 0.0 ? sum[q * 3 + c] / sum[c] : kTransferIsotropicMeans[q]));
    }
}

}  // namespace

std::vector<float> shaped_texels(const std::vector<double>& psi, const std::vector<double>& shaped,
                                 const std::vector<double>* mie_peak) {
  const int nq = mie_peak ? kTransferQuantitiesWithPeak : kTransferQuantities;
  std::vector<float> texels(psi.size() * nq);
  put_shaped(psi, shaped, nq, 0, texels);
  if (mie_peak) {
    std::vector<double> peak_mean(psi.size());
    for (size_t i = 0; i < psi.size(); ++i) peak_mean[i] = std::min((*mie_peak)[(i / 3) * kTransferQuantities * 3 + i % 3], psi[i]);
    put_shaped(peak_mean, *mie_peak, nq, kTransferQuantities, texels);
  }
  return texels;
}

double geometric_tail_factor(double last_sum, double before_sum) {
  const double q = before_sum > 0.0 ? std::clamp(last_sum / before_sum, 0.0, 0.99) : 0.0;
  return q / (1.0 - q);
}

}  // namespace atmolut::detail
