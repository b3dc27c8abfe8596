#pragma once
// The GLSL compiled as C++ (glsl_emulation.h) given a ShaderData: its uniforms set on the `atmo`
// struct by name, its textures bound to the samplers. Include in one translation unit.
#include <map>
#include <string>

#include "glsl_emulation.h"

namespace atmolut::glsl {

// Every field of the GLSL's `atmo` struct by its uniform name.
struct Fields {
  std::map<std::string, float*> floats;
  std::map<std::string, int*> ints;
  void f(const std::string& n, float* p, int count = 1) {
    for (int k = 0; k < count; ++k) {
      std::string name = "atmo.";
      name += n;
      if (count > 1) {
        name += '#';
        name += std::to_string(k);
      }
      floats[name] = p + k;
    }
  }
  void i(const std::string& n, int* p) {
    std::string name = "atmo.";
    name += n;
    ints[name] = p;
  }
};
inline void table_4d_fields(Fields& fl, const std::string& n, AtmoTable4D& t) {
  fl.i(n + ".present", &t.present);
  fl.i(n + ".nu", &t.nu);
  fl.i(n + ".mu_s", &t.mu_s);
  fl.i(n + ".mu", &t.mu);
  fl.i(n + ".r", &t.r);
  fl.i(n + ".quantities", &t.quantities);
  fl.i(n + ".quantity0", &t.quantity0);
  fl.i(n + ".quantity1", &t.quantity1);
  fl.i(n + ".quantity2", &t.quantity2);
  fl.i(n + ".quantity3", &t.quantity3);
  fl.i(n + ".normalized", &t.normalized);
  fl.f(n + ".altitude_min", &t.altitude_min);
  fl.f(n + ".altitude_max", &t.altitude_max);
  fl.f(n + ".rho_min", &t.rho_min);
  fl.f(n + ".rho_max", &t.rho_max);
  fl.f(n + ".mu_s_d_min", &t.mu_s_d_min);
  fl.f(n + ".mu_s_per_metre", &t.mu_s_per_metre);
  fl.f(n + ".mu_s_per_a_min", &t.mu_s_per_a_min);
}
inline void table_2d_fields(Fields& fl, const std::string& n, AtmoTable2D& t) {
  fl.i(n + ".present", &t.present);
  fl.i(n + ".mu_s", &t.mu_s);
  fl.i(n + ".r", &t.r);
  fl.i(n + ".layers", &t.layers);
  fl.i(n + ".extrapolate", &t.extrapolate);
  fl.f(n + ".mu_s_min", &t.mu_s_min);
  fl.f(n + ".s_min", &t.s_min);
  fl.f(n + ".per_s", &t.per_s);
}
inline Fields atmo_fields() {
  AtmosphereParameters& a = atmo;
  Fields fl;
  fl.f("bottom_radius", &a.bottom_radius);
  fl.f("top_radius", &a.top_radius);
  fl.f("thickness", &a.thickness);
  fl.f("shell_h", &a.shell_h);
  fl.f("solar_irradiance", &a.solar_irradiance.x, 3);
  fl.f("sun_angular_radius", &a.sun_angular_radius);
  fl.f("sun_limb_darkening", &a.sun_limb_darkening.x, 3);
  fl.i("od_mu", &a.od_mu);
  fl.i("od_r", &a.od_r);
  fl.i("od_channels", &a.od_channels);
  for (int k = 0; k < 4; ++k) fl.f("channel_extinction[" + std::to_string(k) + "]", &a.channel_extinction[k].x, 3);
  for (const char* c : {"rayleigh", "mie"}) {
    const bool r = std::string(c) == "rayleigh";
    const std::string n = c;
    fl.i("has_" + n, r ? &a.has_rayleigh : &a.has_mie);
    fl.f(n + "_scattering", r ? &a.rayleigh_scattering.x : &a.mie_scattering.x, 3);
    fl.i(n + "_density_kind", r ? &a.rayleigh_density_kind : &a.mie_density_kind);
    fl.f(n + "_density", r ? &a.rayleigh_density.x : &a.mie_density.x, 4);
    fl.i(n + "_phase_kind", r ? &a.rayleigh_phase_kind : &a.mie_phase_kind);
    fl.f(n + "_g", r ? &a.rayleigh_g : &a.mie_g);
    fl.f(n + "_gain1", r ? &a.rayleigh_gain1 : &a.mie_gain1);
    fl.f(n + "_gain2", r ? &a.rayleigh_gain2 : &a.mie_gain2);
  }
  fl.f("density_scale_m", &a.density_scale_m);
  fl.i("kink_count", &a.kink_count);
  for (int k = 0; k < ATMO_MAX_KINKS; ++k) fl.f("kink_altitude[" + std::to_string(k) + "]", &a.kink_altitude[k]);
  table_4d_fields(fl, "scattering", a.scattering);
  table_4d_fields(fl, "multiple", a.multiple);
  table_2d_fields(fl, "irradiance", a.irradiance);
  table_2d_fields(fl, "transfer", a.transfer);
  fl.i("has_mie_mie_kernel", &a.has_mie_mie_kernel);
  return fl;
}

// Sets the GLSL's uniforms and samplers from the data (which must outlive their use); every
// uniform of the data must name a field and every field must be set.
// Returns what is wrong, or "" when every uniform found its field and every field was set.
inline std::string bind(const ShaderData& data) {
  Fields fl = atmo_fields();
  size_t set = 0;
  for (const ShaderUniform& u : data.uniforms) {
    if (u.is_int) {
      if (!fl.ints.count(u.name) || u.i.size() != 1) return "no int field " + u.name;
      *fl.ints[u.name] = u.i[0];
      ++set;
    } else if (u.f.size() == 1) {
      if (!fl.floats.count(u.name)) return "no float field " + u.name;
      *fl.floats[u.name] = u.f[0];
      ++set;
    } else {
      for (size_t k = 0; k < u.f.size(); ++k) {
        std::string n = u.name;
        n += '#';
        n += std::to_string(k);
        if (!fl.floats.count(n)) return "no vector field " + n;
        *fl.floats[n] = u.f[k];
        ++set;
      }
    }
  }
  if (set != fl.floats.size() + fl.ints.size()) return "a field of the GLSL's atmo struct has no uniform";
  const std::map<std::string, Texture*> samplers = {
      {"atmo_optical_depth", &atmo_optical_depth}, {"atmo_scattering0", &atmo_scattering0},
      {"atmo_scattering1", &atmo_scattering1},     {"atmo_scattering2", &atmo_scattering2},
      {"atmo_multiple0", &atmo_multiple0},         {"atmo_multiple1", &atmo_multiple1},
      {"atmo_multiple2", &atmo_multiple2},         {"atmo_irradiance", &atmo_irradiance},
      {"atmo_transfer", &atmo_transfer},           {"atmo_mie_mie_kernel", &atmo_mie_mie_kernel}};
  if (data.textures.size() != samplers.size()) return "the data's textures are not the GLSL's samplers";
  for (const ShaderTexture& t : data.textures) {
    if (!samplers.count(t.name)) return "no sampler " + t.name;
    samplers.at(t.name)->bind(t);
  }
  return "";
}

}  // namespace atmolut::glsl
