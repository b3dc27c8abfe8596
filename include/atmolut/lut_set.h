#pragma once
// A baked set of LUTs with the atmosphere they were made for, and the evaluation functions that
// read them (the same formulas the shaders use).
#include <optional>

#include "atmolut/atmosphere.h"
#include "atmolut/bake.h"
#include "atmolut/geometry.h"
#include "atmolut/scattering_lut.h"

namespace atmolut {

// The in-scatter tables of a set; which are present follows what the scene declared.
struct InScatterTables {
  std::optional<ScatteringLut> scattering;              // single (rayleigh, mie), and fast's multiple, 4D
  // exact mode: orders >= 2 (multiple, multiple_mie), 4D over the same domain at
  // multiple_table_sizes, finer in nu and mu_s than `scattering`, which twilight needs.
  std::optional<ScatteringLut> multiple;
  std::optional<SunAngleTable> irradiance;              // sky irradiance on a horizontal surface
  std::optional<SunAngleTable> multiple_transfer;       // Psi_ms over (r, mu_s), and the light's shape (LightShape)
  BakeRecord record;
};

// The sizes of an exact set's multiple-scattering table: 8 (nu) x 64 (mu_s) x 128 (mu) x 32 (r),
// the orders' own grid, never more than 4 times the scattering table's along an axis (small test
// bakes stay small); r is 1 for a table of one altitude.
ScatteringSizes multiple_table_sizes(const AtmosphereParams& params, bool one_altitude);

namespace detail {
struct MieMieKernel;
}

class LutSet;
// Bakes every table the parameters' scene needs (lib/bake.cpp).
LutSet bake(const AtmosphereParams& params, const BakeOptions& options = {});

// The atmosphere's transmittance (Atmosphere) with the in-scatter tables baked for it.
class LutSet : public Atmosphere {
 public:
  LutSet(AtmosphereParams params, OpticalDepthLut optical_depth, InScatterTables tables = {});
  LutSet(Atmosphere atmosphere, InScatterTables tables = {});

  const std::optional<ScatteringLut>& scattering() const { return tables_.scattering; }
  const std::optional<ScatteringLut>& multiple() const { return tables_.multiple; }
  const std::optional<SunAngleTable>& irradiance() const { return tables_.irradiance; }
  const std::optional<SunAngleTable>& multiple_transfer() const { return tables_.multiple_transfer; }
  const BakeRecord& record() const { return tables_.record; }
  BakeRecord& mutable_record() { return tables_.record; }

  // In-scattered radiance (all baked orders) and transmittance along an air segment: to the top
  // or the ground from the 4D table, or to a point on the ray (aerial perspective). A segment cut
  // short is the difference of two table lookups where that is well conditioned and a short
  // integration of the in-scatter sources (single scattering exactly, with the planet's shadow;
  // multiple scattering from the baked sources) where it is not, so it is never negative and has
  // no stripe at the horizon.
  // include_multiple = false gives order 1 alone.
  RadianceTransmittance radiance_along(const AirSegment& segment, bool include_multiple = true) const;
  // The same for a world-space view ray: a camera on the ground, in the air or in space (a ray
  // that misses the atmosphere gives radiance 0, transmittance 1).
  RadianceTransmittance sky(const ViewRay& ray, const glm::dvec3& planet_center = glm::dvec3(0.0),
                            bool include_multiple = true) const;
  // Skylight on a horizontal surface at radius r (all baked orders).
  Rgb sky_irradiance(double r, double mu_s) const;
  // Whether radiance_along integrates this segment's single scattering directly (twilight, or a
  // segment cut short) instead of reading the 4D table.
  bool uses_direct_single(const AirSegment& segment) const;
  // Whether (r, mu_s) lies inside what the 4D table covers; outside, lookups are clamped to its edge.
  bool in_scattering_domain(double r, double mu_s) const;
  // Radiance for unit solar irradiance from the 4D table for a whole ray (phase functions applied).
  // distance: the ray's length (distance_to_nearest_boundary), where the caller has it (spares a
  // square root; negative: taken here).
  Rgb table_radiance(double r, double mu, double mu_s, double nu, bool ray_hits_ground, bool include_multiple = true,
                     double distance = -1.0) const;
  // The table's multiple scattering (orders >= 2) alone, unit solar irradiance.
  Rgb table_multiple(double r, double mu, double mu_s, double nu, bool ray_hits_ground, double distance = -1.0) const;

  // One camera and one sun, many view directions: a sky pass, a cube-map face, a probe. What
  // depends on the camera's radius and the sun's angle alone is taken once: the optical-depth
  // row, and each 4D table's 2D slice over (mu, nu) there (ScatteringLut::Slice: 4 texels a
  // lookup instead of 16). Each direction then costs only its own part of radiance_along, and
  // its result equals sky()'s within float rounding (the same blend, summed in another order;
  // the geometry and every decision along it are the same to the last bit). A camera in space
  // takes sky()'s path (its rays enter the atmosphere at different radii). The set must outlive
  // the pass.
  class SkyPass {
   public:
    SkyPass(const LutSet& luts, const glm::dvec3& camera, const glm::dvec3& sun_direction,
            const glm::dvec3& planet_center = glm::dvec3(0.0));
    // The whole ray from the camera along `direction` (any length but 0) to the top or the ground.
    RadianceTransmittance radiance(const glm::dvec3& direction, bool include_multiple = true) const;

   private:
    const LutSet* luts_;
    glm::dvec3 camera_, sun_given_, sun_, center_;  // sun_: sun_given_ normalized
    glm::dvec3 p_{0.0};         // the camera relative to the centre, on the ground if it was below
    double r_ = 0.0, mu_s_ = 0.0;
    bool inside_ = false;       // the camera is in the atmosphere (or on the ground)
    OpticalDepthLut::RadiusRow row_;
    ScatteringLut::RadiusWeights scattering_r_, multiple_r_;
    ScatteringLut::Slice scattering_slice_, multiple_slice_;  // each table at the camera's radius and sun
  };
  SkyPass sky_pass(const glm::dvec3& camera, const glm::dvec3& sun_direction,
                   const glm::dvec3& planet_center = glm::dvec3(0.0)) const {
    return SkyPass(*this, camera, sun_direction, planet_center);
  }

 private:
  friend LutSet bake(const AtmosphereParams& params, const BakeOptions& options);
  // The weights of a 4D table's quantities for lookup_weighted: their phase functions at nu for
  // its single scattering, its multiple scattering, or both (0 for the others).
  void quantity_weights(const ScatteringLut& table, double nu, bool single, bool multiple, float (&weights)[4]) const;

  InScatterTables tables_;
  const detail::MieMieKernel* mie_mie_ = nullptr;  // the multiple_mie quantity's kernel, where a table holds it
};

}  // namespace atmolut
