#pragma once
// The optical-depth LUT: column density of each modelled component from (r, mu) to the top of
// the atmosphere, over the transmittance parametrization (parametrization.h), one float32
// channel per component. Transmittance for any coefficients is exp(-sum beta * column), so a
// user can recolour the sky without re-baking.
#include <vector>

#include "atmolut/bake.h"
#include "atmolut/parametrization.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"

namespace atmolut {

class OpticalDepthLut {
 public:
  OpticalDepthLut() = default;
  // texels: row r_i (height), column mu_i (width), then channel: ((r_i * mu_texels + mu_i) *
  // channels + c). Throws Error if the sizes do not match.
  OpticalDepthLut(double bottom_radius, double top_radius, int mu_texels, int r_texels,
                  std::vector<ComponentId> channels, std::vector<float> texels);

  int mu_texels() const { return mu_texels_; }
  int r_texels() const { return r_texels_; }
  double bottom_radius() const { return bottom_radius_; }
  double top_radius() const { return top_radius_; }
  const std::vector<ComponentId>& channels() const { return channels_; }
  const std::vector<float>& texels() const { return texels_; }
  // What a lookup blends: the log of each texel, -inf where the column is 0, then 4 floats of
  // padding (the shaders' texture holds the same, docs/shaders.md).
  const std::vector<float>& log_texels() const { return log_texels_; }

  // Column densities from (r, mu) to the top: the four texels around (u, v) in GL's texel
  // convention (centres at (i + 0.5) / n, clamp to edge), blended bilinearly in log(column)
  // (linearly where a corner is 0); a mu below the horizon is taken at the horizon.
  Columns column_to_top(double r, double mu) const;
  // The same in two steps, for many lookups at one radius (the nodes of a bake's rays): the
  // radius part once, then any number of mu.
  struct RadiusRow {
    double r = 0.0, rho = 0.0;
    TransmittanceMuAxis mu_axis;
    int y0 = 0, y1 = 0;
    float fy = 0.0f;
  };
  RadiusRow radius_row(double r) const;
  Columns column_to_top(const RadiusRow& row, double mu) const;
  // The same from the ray's distance to the top (distance_to_top_boundary), where the caller has
  // it: no square root.
  Columns column_to_top_at_distance(const RadiusRow& row, double d) const;
  // Its columns as floats in the order of channels() (lanes past them 0), as the texels hold
  // them: for a transmittance taken straight from them (LutSet), without doubles in between.
  void channel_columns_to_top_at_distance(const RadiusRow& row, double d, float (&columns)[4]) const;
  // Column densities over the first d metres of the ray (r, mu). A ray that hits the ground is
  // looked up in reverse, from each end upwards, so both lookups are rays that reach the top.
  Columns column_along(double r, double mu, double d, bool ray_hits_ground) const;
  // The same split in two, so a march along one ray looks up its start only once:
  // ray_start_column is the lookup at the ray's start, column_along_from the rest.
  Columns ray_start_column(double r, double mu, bool ray_hits_ground) const;
  Columns column_along_from(const Columns& start_column, double r, double mu, double d, bool ray_hits_ground) const;

 private:
  double bottom_radius_ = 0.0, top_radius_ = 0.0, shell_h_ = 0.0;
  int mu_texels_ = 0, r_texels_ = 0;
  std::vector<ComponentId> channels_;
  std::vector<float> texels_;
  std::vector<float> log_texels_;  // log of each texel (where > 0), kept so a lookup takes no log
  // At a texel-index position along mu: as Columns, and as channel_columns_to_top_at_distance's lanes.
  Columns column_at(const RadiusRow& row, double mu_position) const;
  void channel_columns_at(const RadiusRow& row, double mu_position, float (&columns)[4]) const;
};

// Bakes the table at params.luts.transmittance_{mu,r}.
OpticalDepthLut bake_optical_depth_lut(const AtmosphereParams& params, const BakeOptions& options = {});

// Column densities from (r, mu) over d metres by the bake's fixed quadrature (Gauss-Legendre in a
// variable graded from the densest point); accurate to ~1e-7 relative, much cheaper than the
// reference. Exposed for tests and benchmarks.
Columns baked_columns(const AtmosphereParams& params, double r, double mu, double d);

}  // namespace atmolut
