#pragma once
// The window panel's atmosphere controls, GL-free: a few parameters relative to the atmosphere
// the viewer started with (the base), turned back into a full AtmosphereParams to bake.
#include <atmolut/params.h>

namespace atmolut::viewer {

struct AtmosphereEdits {
  double rayleigh_scattering_scale = 1.0;  // times the base's Rayleigh scattering
  // Times the base's Mie scattering and absorption together: more or less haze of the same
  // kind (its single-scattering albedo kept).
  double mie_scattering_scale = 1.0;
  double mie_g = 0.0;                      // used where Mie's phase function has a g
  double rayleigh_scale_height_m = 0.0;    // used where the density is exponential
  double mie_scale_height_m = 0.0;
  Rgb ground_albedo{0.1};
};

// The edits that leave `base` as it is: scales 1, the base's own g, scale heights and albedo.
AtmosphereEdits edits_from(const AtmosphereParams& base);

// `base` with the edits applied; apply_edits(base, edits_from(base)) is `base` exactly. A field
// the base's component does not have (no Mie, a tent profile) is left alone. Not validated.
AtmosphereParams apply_edits(const AtmosphereParams& base, const AtmosphereEdits& edits);

// Whether the panel has the control: the component is modelled, its density is exponential,
// its phase function takes g.
bool has_scale_height(const AtmosphereParams& base, ComponentId id);
bool has_mie_g(const AtmosphereParams& base);

}  // namespace atmolut::viewer
