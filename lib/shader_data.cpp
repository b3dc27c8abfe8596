#include "atmolut/shader_data.h"

#include <cmath>

#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "atmolut/physics.h"
#include "phase_kernels.h"
#include "ray_partition.h"

namespace atmolut {

namespace {

// GL's guaranteed minimum of GL_MAX_3D_TEXTURE_SIZE (GL 4.1: 2048 here on llvmpipe too) and of
// GL_MAX_TEXTURE_SIZE (16384).
constexpr int kMax3dTexels = 2048, kMax2dTexels = 16384;
// ATMO_LOG_ZERO of atmolut_common.glsl: the log of a zero column.
constexpr float kLogZero = -1.0e30f;
constexpr int kMaxKinks = 9;  // ATMO_MAX_KINKS

class UniformList {
 public:
  explicit UniformList(std::vector<ShaderUniform>& out) : out_(out) {}
  void f(const std::string& name, double v) { out_.push_back({"atmo." + name, false, {float(v)}, {}}); }
  void v3(const std::string& name, const Rgb& v) {
    out_.push_back({"atmo." + name, false, {float(v.x), float(v.y), float(v.z)}, {}});
  }
  void v4(const std::string& name, double a, double b, double c, double d) {
    out_.push_back({"atmo." + name, false, {float(a), float(b), float(c), float(d)}, {}});
  }
  void i(const std::string& name, int v) { out_.push_back({"atmo." + name, true, {}, {v}}); }

 private:
  std::vector<ShaderUniform>& out_;
};

void check_axis(const std::string& texture, const char* axis, int texels, int limit) {
  if (texels > limit)
    throw Error("shader data: texture " + texture + " has " + std::to_string(texels) + " texels along " + axis +
                ", more than the " + std::to_string(limit) + " every GL 4.1 driver supports");
}

// 4 lanes per texel from `stride` values per texel: texture k takes values 4k .. 4k + 3.
std::vector<float> lanes(const std::vector<float>& values, size_t texels, size_t stride, size_t k) {
  std::vector<float> out(texels * 4, 0.0f);
  for (size_t t = 0; t < texels; ++t)
    for (size_t j = 0; j < 4; ++j)
      if (4 * k + j < stride) out[t * 4 + j] = values[t * stride + 4 * k + j];
  return out;
}

void add_table_4d(const std::optional<ScatteringLut>& table, const std::string& prefix, const std::string& sampler,
                  const AtmosphereParams& p, ShaderData& data) {
  UniformList u(data.uniforms);
  const int count = table ? int((table->quantities().size() * 3 + 3) / 4) : 0;
  for (int k = 0; k < 3; ++k) {
    ShaderTexture t;
    t.name = sampler + std::to_string(k);
    t.kind = ShaderTextureKind::texture_3d;
    t.present = k < count;
    if (t.present) {
      const ScatteringSizes& s = table->sizes();
      t.width = s.nu * s.mu_s;
      t.height = s.mu;
      t.depth = s.r;
      check_axis(t.name, "nu x mu_s", t.width, kMax3dTexels);
      check_axis(t.name, "mu", t.height, kMax3dTexels);
      check_axis(t.name, "r", t.depth, kMax3dTexels);
      t.texels = lanes(table->log_texels(), size_t(t.width) * t.height * t.depth, table->quantities().size() * 3, k);
    } else {
      t.texels.assign(4, 0.0f);
    }
    data.textures.push_back(std::move(t));
  }
  u.i(prefix + ".present", table ? 1 : 0);
  const ScatteringSizes s = table ? table->sizes() : ScatteringSizes{2, 2, 4, 1};
  u.i(prefix + ".nu", s.nu);
  u.i(prefix + ".mu_s", s.mu_s);
  u.i(prefix + ".mu", s.mu);
  u.i(prefix + ".r", s.r);
  const size_t nq = table ? table->quantities().size() : 1;
  u.i(prefix + ".quantities", int(nq));
  for (int q = 0; q < 4; ++q)
    u.i(prefix + ".quantity" + std::to_string(q), table && size_t(q) < nq ? int(table->quantities()[q]) : -1);
  u.i(prefix + ".normalized", table && table->normalized() ? 1 : 0);
  const ScatteringDomain d = table ? table->domain() : ScatteringDomain{p.bottom_radius, p.top_radius, p.bottom_radius,
                                                                          p.bottom_radius, -0.2};
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  u.f(prefix + ".altitude_min", d.r_min - R_g);
  u.f(prefix + ".altitude_max", d.r_max - R_g);
  u.f(prefix + ".rho_min", horizon_distance(d.r_min, R_g));
  u.f(prefix + ".rho_max", horizon_distance(d.r_max, R_g));
  const ScatteringMuSAxis axis = scattering_mu_s_axis(R_g, R_t, d.mu_s_min);
  u.f(prefix + ".mu_s_d_min", axis.d_min);
  u.f(prefix + ".mu_s_per_metre", axis.per_metre);
  u.f(prefix + ".mu_s_per_a_min", axis.per_a_min);
}

void add_table_2d(const std::optional<SunAngleTable>& table, const std::string& prefix, const std::string& sampler,
                  ShaderData& data) {
  UniformList u(data.uniforms);
  ShaderTexture t;
  t.name = sampler;
  t.kind = ShaderTextureKind::texture_2d_array;
  t.present = table.has_value();
  if (table) {
    const int stride = table->blend_stride();
    t.width = table->mu_s_texels();
    t.height = table->r_texels();
    t.depth = stride / 4;
    check_axis(t.name, "mu_s", t.width, kMax2dTexels);
    check_axis(t.name, "r", t.height, kMax2dTexels);
    const size_t texels = size_t(t.width) * t.height;
    t.texels.resize(texels * 4 * t.depth);
    for (int layer = 0; layer < t.depth; ++layer) {
      const std::vector<float> l = lanes(table->blend_texels(), texels, size_t(stride), size_t(layer));
      std::copy(l.begin(), l.end(), t.texels.begin() + std::ptrdiff_t(layer * texels * 4));
    }
  } else {
    t.texels.assign(4, 0.0f);
  }
  u.i(prefix + ".present", table ? 1 : 0);
  u.i(prefix + ".mu_s", table ? table->mu_s_texels() : 2);
  u.i(prefix + ".r", table ? table->r_texels() : 2);
  u.i(prefix + ".layers", t.depth);
  u.i(prefix + ".extrapolate", table && table->kind() == SunAngleTableKind::multiple_transfer ? 1 : 0);
  const double mu_s_min = table ? table->mu_s_min() : -1.0;
  const SunAngleMuSAxis axis = sun_angle_mu_s_axis(mu_s_min);
  u.f(prefix + ".mu_s_min", mu_s_min);
  u.f(prefix + ".s_min", axis.s_min);
  u.f(prefix + ".per_s", axis.per_s);
  data.textures.push_back(std::move(t));
}

void add_component(UniformList& u, const std::string& name, const std::optional<Component>& c,
                   const PhaseMoments& moments) {
  const Component none;
  const Component& k = c ? *c : none;
  u.i("has_" + name, c ? 1 : 0);
  u.v3(name + "_scattering", k.scattering);
  u.i(name + "_density_kind", int(k.density.kind));
  u.v4(name + "_density", k.density.scale_height, k.density.center, k.density.width, k.density.falloff);
  u.i(name + "_phase_kind", int(k.phase));
  u.f(name + "_g", k.g);
  u.f(name + "_gain1", 3.0 * moments.chi1);
  u.f(name + "_gain2", 7.5 * moments.chi2);
}

}  // namespace

ShaderData shader_data(const LutSet& luts) {
  const AtmosphereParams& p = luts.params();
  ShaderData data;
  UniformList u(data.uniforms);
  const double R_g = p.bottom_radius, R_t = p.top_radius;
  u.f("bottom_radius", R_g);
  u.f("top_radius", R_t);
  u.f("thickness", p.thickness());
  u.f("shell_h", horizon_distance(R_t, R_g));
  u.v3("solar_irradiance", p.solar_irradiance);
  u.f("sun_angular_radius", p.sun_angular_radius);
  u.v3("sun_limb_darkening", sun_limb_darkening_exponent(p.wavelengths_nm));

  // The optical-depth table: its logs, a zero column as kLogZero.
  const OpticalDepthLut& od = luts.optical_depth();
  const size_t nc = od.channels().size();
  ShaderTexture odt;
  odt.name = "atmo_optical_depth";
  odt.kind = ShaderTextureKind::texture_2d_array;
  odt.depth = 2;
  odt.always_float32 = true;
  odt.width = od.mu_texels();
  odt.height = od.r_texels();
  check_axis(odt.name, "mu", odt.width, kMax2dTexels);
  check_axis(odt.name, "r", odt.height, kMax2dTexels);
  const size_t texels = size_t(odt.width) * odt.height;
  odt.texels.assign(texels * 4 * 2, 0.0f);
  for (size_t t = 0; t < texels; ++t)
    for (size_t k = 0; k < nc; ++k) {
      const float l = od.log_texels()[t * nc + k];
      odt.texels[t * 4 + k] = std::isinf(l) ? kLogZero : l;
      odt.texels[(texels + t) * 4 + k] = od.texels()[t * nc + k];
    }
  data.textures.push_back(std::move(odt));
  u.i("od_mu", od.mu_texels());
  u.i("od_r", od.r_texels());
  u.i("od_channels", int(nc));
  for (size_t k = 0; k < 4; ++k)
    u.v3("channel_extinction[" + std::to_string(k) + "]",
         k < nc ? luts.extinction().per_component[int(od.channels()[k])] : Rgb(0.0));

  add_component(u, "rayleigh", p.rayleigh, luts.phase_moments(ComponentId::rayleigh));
  add_component(u, "mie", p.mie, luts.phase_moments(ComponentId::mie));
  u.f("density_scale_m", detail::density_altitude_scale(p));
  std::vector<double> kinks;
  for (int i = 0; i < kComponentCount; ++i) {
    const auto& c = p.component(static_cast<ComponentId>(i));
    if (!c || c->density.kind != DensityKind::tent) continue;
    const DensityProfile& d = c->density;
    for (double h : {d.center - 0.5 * d.width, d.center, d.center + 0.5 * d.width})
      if (h > 0.0 && h < p.thickness()) kinks.push_back(h);
  }
  u.i("kink_count", int(kinks.size()));
  for (int k = 0; k < kMaxKinks; ++k)
    u.f("kink_altitude[" + std::to_string(k) + "]", size_t(k) < kinks.size() ? kinks[size_t(k)] : 0.0);

  add_table_4d(luts.scattering(), "scattering", "atmo_scattering", p, data);
  add_table_4d(luts.multiple(), "multiple", "atmo_multiple", p, data);
  add_table_2d(luts.irradiance(), "irradiance", "atmo_irradiance", data);
  add_table_2d(luts.multiple_transfer(), "transfer", "atmo_transfer", data);

  // The Mie-by-Mie kernel where a table holds the multiple_mie quantity.
  ShaderTexture kt;
  kt.name = "atmo_mie_mie_kernel";
  kt.channels = 1;
  bool kernel = false;
  for (const auto* t : {&luts.scattering(), &luts.multiple()})
    kernel |= *t && (*t)->quantity_index(ScatteringQuantity::multiple_mie) >= 0;
  kt.present = kernel && p.mie;
  if (kt.present) {
    const detail::MieMieKernel& k = detail::mie_mie_kernel_table(*p.mie);
    kt.width = int(k.k.size());
    for (double v : k.k) kt.texels.push_back(float(v));
  } else {
    kt.texels.assign(1, 0.0f);
  }
  u.i("has_mie_mie_kernel", kt.present ? 1 : 0);
  const auto define = [&](const char* name, bool value) {
    data.defines += std::string("#define ") + name + (value ? " true\n" : " false\n");
  };
  define("ATMO_HAS_MULTIPLE_TABLE", luts.multiple().has_value());
  define("ATMO_HAS_TRANSFER", luts.multiple_transfer().has_value());
  define("ATMO_HAS_MIE_MIE_KERNEL", kt.present);
  data.textures.push_back(std::move(kt));
  return data;
}

const ShaderTexture& ShaderData::texture(const std::string& name) const {
  for (const ShaderTexture& t : textures)
    if (t.name == name) return t;
  throw Error("shader data: no texture " + name);
}

const ShaderUniform& ShaderData::uniform(const std::string& name) const {
  for (const ShaderUniform& u : uniforms)
    if (u.name == name) return u;
  throw Error("shader data: no uniform " + name);
}

std::size_t ShaderData::texture_bytes(ShaderTextureFormat format) const {
  std::size_t bytes = 0;
  for (const ShaderTexture& t : textures)
    if (t.present) bytes += t.texels.size() * (format == ShaderTextureFormat::float32 || t.always_float32 ? 4 : 2);
  return bytes;
}

std::string shader_library_source() {
  std::string all;
  for (const ShaderSource& s : shader_sources()) {
    all += "// ---- ";
    all += s.file;
    all += "\n";
    all += s.text;
    all += "\n";
  }
  return all;
}

}  // namespace atmolut
