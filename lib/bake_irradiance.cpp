// The sky irradiance table (bake_sky_irradiance): the irradiance on a horizontal surface over
// (r, mu_s) from the sky's radiance over the upper hemisphere.
#include <algorithm>
#include <vector>

#include "atmolut/parametrization.h"
#include "bake_grid.h"
#include "parallel.h"
#include "scattering_bake.h"

namespace atmolut::detail {

SunAngleTable bake_sky_irradiance(const Atmosphere& atmosphere, const SkyRadiance& radiance, double mu_s_min, int mu_s_texels,
                                  int r_texels, const BakeOptions& options) {
  const AtmosphereParams& p = atmosphere.params();
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  std::vector<float> texels(size_t(mu_s_texels) * r_texels * 3);
  parallel_for(r_texels, options, "sky irradiance", [&](int ri) {
    std::vector<Direction> dirs;
    for (int mi = 0; mi < mu_s_texels; ++mi) {
      double r, mu_s;
      sun_angle_r_mu_s_from_index(R_g, R_t, mu_s_min, {double(mi), double(ri)}, mu_s_texels, r_texels, r, mu_s);
      // 16 Gauss-Legendre zenith nodes over the upper hemisphere (dense at the bright horizon),
      // 16 azimuths.
      sphere_directions(r, R_g, 16, 16, true, true, dirs);
      const Rgb e = hemisphere_irradiance(mu_s, dirs, [&](double mu, double nu) { return radiance(r, mu, mu_s, nu); });
      for (int c = 0; c < 3; ++c) texels[(size_t(ri) * mu_s_texels + mi) * 3 + c] = static_cast<float>(std::max(e[c], 0.0));
    }
  });
  return SunAngleTable(SunAngleTableKind::sky_irradiance, R_g, R_t, mu_s_min, mu_s_texels, r_texels, std::move(texels));
}

SunAngleTable bake_sky_irradiance(const Atmosphere& atmosphere, const ScatteringLut& table, double mu_s_min, int mu_s_texels,
                                  int r_texels, const BakeOptions& options) {
  const AtmosphereParams& p = atmosphere.params();
  return bake_sky_irradiance(
      atmosphere, [&](double r, double mu, double mu_s, double nu) { return table_radiance(p, table, r, mu, mu_s, nu, false); },
      mu_s_min, mu_s_texels, r_texels, options);
}

}  // namespace atmolut::detail
