#include "atmosphere_edits.h"

namespace atmolut::viewer {

bool has_scale_height(const AtmosphereParams& base, ComponentId id) {
  const auto& c = base.component(id);
  return c && c->density.kind == DensityKind::exponential;
}

bool has_mie_g(const AtmosphereParams& base) {
  return base.mie && (base.mie->phase == PhaseKind::cornette_shanks || base.mie->phase == PhaseKind::henyey_greenstein);
}

AtmosphereEdits edits_from(const AtmosphereParams& base) {
  AtmosphereEdits e;
  if (base.rayleigh) e.rayleigh_scale_height_m = base.rayleigh->density.scale_height;
  if (base.mie) {
    e.mie_scale_height_m = base.mie->density.scale_height;
    e.mie_g = base.mie->g;
  }
  e.ground_albedo = base.ground_albedo;
  return e;
}

AtmosphereParams apply_edits(const AtmosphereParams& base, const AtmosphereEdits& e) {
  AtmosphereParams p = base;
  if (p.rayleigh) {
    p.rayleigh->scattering = base.rayleigh->scattering * e.rayleigh_scattering_scale;
    if (has_scale_height(base, ComponentId::rayleigh)) p.rayleigh->density.scale_height = e.rayleigh_scale_height_m;
  }
  if (p.mie) {
    p.mie->scattering = base.mie->scattering * e.mie_scattering_scale;
    p.mie->absorption = base.mie->absorption * e.mie_scattering_scale;
    if (has_scale_height(base, ComponentId::mie)) p.mie->density.scale_height = e.mie_scale_height_m;
    if (has_mie_g(base)) p.mie->g = e.mie_g;
  }
  p.ground_albedo = e.ground_albedo;
  return p;
}

}  // namespace atmolut::viewer
