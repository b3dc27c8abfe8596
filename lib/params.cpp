#include "atmolut/params.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "atmolut/error.h"
#include "atmolut/names.h"

namespace atmolut {

using nlohmann::json;

const char* component_name(ComponentId id) { return name_of(id); }

const std::optional<Component>& AtmosphereParams::component(ComponentId id) const {
  switch (id) {
    case ComponentId::rayleigh: return rayleigh;
    case ComponentId::mie: return mie;
    case ComponentId::ozone: break;
  }
  return ozone;
}
std::optional<Component>& AtmosphereParams::component(ComponentId id) {
  return const_cast<std::optional<Component>&>(std::as_const(*this).component(id));
}

std::vector<ComponentId> AtmosphereParams::modelled_components() const {
  std::vector<ComponentId> ids;
  for (int i = 0; i < kComponentCount; ++i)
    if (component(static_cast<ComponentId>(i))) ids.push_back(static_cast<ComponentId>(i));
  return ids;
}

// ---------------------------------------------------------------------------- presets

static Component exponential_component(Rgb scattering, Rgb absorption, double scale_height,
                                       PhaseKind phase, double g) {
  Component c;
  c.scattering = scattering;
  c.absorption = absorption;
  c.density.kind = DensityKind::exponential;
  c.density.scale_height = scale_height;
  c.phase = phase;
  c.g = g;
  return c;
}

// Bruneton 2017 demo (demo.cc); docs/physics.md, section 9, lists every preset.
static AtmosphereParams earth_preset() {
  AtmosphereParams p;
  p.bottom_radius = 6360e3;
  p.top_radius = 6420e3;
  p.solar_irradiance = Rgb(1.474, 1.8504, 1.91198);
  p.wavelengths_nm = Rgb(680.0, 550.0, 440.0);
  p.sun_angular_radius = 0.004675;
  p.ground_albedo = Rgb(0.1);
  p.rayleigh = exponential_component(Rgb(5.802e-6, 13.558e-6, 33.1e-6), Rgb(0.0), 8000.0,
                                     PhaseKind::rayleigh, 0.0);
  p.mie = exponential_component(Rgb(3.996e-6), Rgb(4.440e-6 - 3.996e-6), 1200.0,
                                PhaseKind::cornette_shanks, 0.8);
  Component ozone;
  ozone.absorption = Rgb(0.650e-6, 1.881e-6, 0.085e-6);
  ozone.density.kind = DensityKind::tent;
  ozone.density.center = 25000.0;
  ozone.density.width = 30000.0;
  ozone.phase = PhaseKind::none;
  p.ozone = ozone;
  p.scene.max_sun_zenith_deg = 102.0;
  return p;
}

// The KTH paper's scene (harits-dev branch): a planet of radius 8 in a shell to 12, Rayleigh
// only, beta = 18 (400 / lambda)^4 at 700, 530, 440 nm, density exp(-4 x)(1 - x).
static AtmosphereParams seed_preset() {
  AtmosphereParams p = earth_preset();
  p.bottom_radius = 8.0;
  p.top_radius = 12.0;
  p.solar_irradiance = Rgb(1.0);
  p.wavelengths_nm = Rgb(700.0, 530.0, 440.0);
  p.ground_albedo = Rgb(0.0);
  p.sun_angular_radius = 0.004675;
  Component rayleigh;
  for (int c = 0; c < 3; ++c) rayleigh.scattering[c] = 18.0 * std::pow(400.0 / p.wavelengths_nm[c], 4.0);
  rayleigh.density.kind = DensityKind::seed;
  rayleigh.density.falloff = 4.0;
  rayleigh.phase = PhaseKind::rayleigh;
  p.rayleigh = rayleigh;
  p.mie.reset();
  p.ozone.reset();
  p.scene.max_sun_zenith_deg = 180.0;
  return p;
}

// OpenSpace mars/atmosphere.asset (Mie scattering 53.6e-6 as written, extinction = it / 0.98979).
static AtmosphereParams mars_preset() {
  AtmosphereParams p = earth_preset();
  p.bottom_radius = 3386.19e3;
  p.top_radius = 3463.17e3;
  p.solar_irradiance = Rgb(1.0);
  p.ground_albedo = Rgb(0.1);
  p.rayleigh = exponential_component(Rgb(19.918e-6, 13.57e-6, 5.75e-6), Rgb(0.0), 10440.0,
                                     PhaseKind::rayleigh, 0.0);
  const double mie_scattering = 53.6e-6;
  p.mie = exponential_component(Rgb(mie_scattering), Rgb(mie_scattering / 0.98979 - mie_scattering),
                                3095.0, PhaseKind::cornette_shanks, 0.85);
  p.ozone.reset();
  p.scene.max_sun_zenith_deg = 102.0;
  return p;
}

std::vector<std::string> preset_names() { return {"earth", "seed", "mars"}; }

AtmosphereParams preset(std::string_view name) {
  if (name == "earth") return earth_preset();
  if (name == "seed") return seed_preset();
  if (name == "mars") return mars_preset();
  throw Error("preset: unknown preset \"" + std::string(name) + "\" (known: earth, seed, mars)");
}

// ---------------------------------------------------------------------------- JSON reading

namespace {

constexpr const char* kErrorBudgetRange =
    "expected a relative error in (0, 1) such as 0.005, or a percentage in (0 %, 100 %) such as \"0.5%\"";

}  // namespace

double parse_error_budget(std::string_view text, const std::string& field) {
  std::string s(text);
  auto trim = [&s] {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(s.begin());
  };
  trim();
  const bool is_percent = !s.empty() && s.back() == '%';
  if (is_percent) s.pop_back();
  trim();
  // strtod reads "nan" and "inf" too; the range check below rejects them.
  char* end = nullptr;
  double value = s.empty() ? std::nan("") : std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) value = std::nan("");
  if (is_percent) value /= 100.0;
  if (!(std::isfinite(value) && value > 0.0 && value < 1.0))
    throw Error(field + ": " + kErrorBudgetRange + ", got \"" + std::string(text) + "\"");
  return value;
}

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw Error(field + ": " + what);
}

double read_number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "expected a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(field, "must be finite");
  return v;
}

Rgb read_rgb(const json& j, const std::string& field) {
  if (j.is_number()) return Rgb(read_number(j, field));
  if (!j.is_array() || j.size() != 3)
    fail(field, "expected a number or an array of 3 numbers, got " +
                    (j.is_array() ? "an array of " + std::to_string(j.size()) : std::string(j.type_name())));
  return Rgb(read_number(j[0], field + "[0]"), read_number(j[1], field + "[1]"),
             read_number(j[2], field + "[2]"));
}

int read_int(const json& j, const std::string& field) {
  const double v = read_number(j, field);
  if (v != std::floor(v) || v < 0 || v > 1e9) fail(field, "expected a non-negative integer");
  return static_cast<int>(v);
}

std::string read_string(const json& j, const std::string& field) {
  if (!j.is_string()) fail(field, "expected a string, got " + std::string(j.type_name()));
  return j.get<std::string>();
}

// An enumeration's value by its name (names.h); what names the error lists.
template <class E>
E read_name(const json& j, const std::string& field, const char* what) {
  const std::string name = read_string(j, field);
  const std::optional<E> value = from_name<E>(name);
  if (!value) fail(field, "unknown " + std::string(what) + " \"" + name + "\" (" + names_list<E>() + ")");
  return *value;
}

void require_object(const json& j, const std::string& field) {
  if (!j.is_object()) fail(field, "expected an object, got " + std::string(j.type_name()));
}

void check_keys(const json& j, const std::string& prefix, std::initializer_list<const char*> allowed) {
  for (const auto& item : j.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || item.key() == a;
    if (!ok) fail(prefix.empty() ? item.key() : prefix + "." + item.key(), "unknown key");
  }
}

void read_density(const json& j, const std::string& field, DensityProfile& d) {
  require_object(j, field);
  check_keys(j, field, {"type", "scale_height", "center", "width", "falloff"});
  if (j.contains("type")) {
    d.kind = read_name<DensityKind>(j["type"], field + ".type", "density");
  }
  if (j.contains("scale_height")) d.scale_height = read_number(j["scale_height"], field + ".scale_height");
  if (j.contains("center")) d.center = read_number(j["center"], field + ".center");
  if (j.contains("width")) d.width = read_number(j["width"], field + ".width");
  if (j.contains("falloff")) d.falloff = read_number(j["falloff"], field + ".falloff");
}

void read_component(const json& j, ComponentId id, Component& c) {
  const std::string name = component_name(id);
  require_object(j, name);
  if (id == ComponentId::mie) {
    check_keys(j, name, {"scattering", "extinction", "density", "phase", "g"});
    Rgb extinction = c.extinction();
    if (j.contains("scattering")) c.scattering = read_rgb(j["scattering"], name + ".scattering");
    if (j.contains("extinction")) extinction = read_rgb(j["extinction"], name + ".extinction");
    for (int k = 0; k < 3; ++k)
      if (extinction[k] < c.scattering[k])
        fail(name + ".extinction", "must be >= scattering (extinction = scattering + absorption)");
    c.absorption = extinction - c.scattering;
    if (j.contains("phase")) {
      const std::string phase = read_string(j["phase"], name + ".phase");
      const std::optional<PhaseKind> kind = from_name<PhaseKind>(phase);
      if (kind != PhaseKind::cornette_shanks && kind != PhaseKind::henyey_greenstein)
        fail(name + ".phase", "unknown phase \"" + phase + "\" (" + name_of(PhaseKind::cornette_shanks) + ", " +
                                  name_of(PhaseKind::henyey_greenstein) + ")");
      c.phase = *kind;
    }
    if (j.contains("g")) c.g = read_number(j["g"], name + ".g");
  } else if (id == ComponentId::rayleigh) {
    check_keys(j, name, {"scattering", "absorption", "density"});
    if (j.contains("scattering")) c.scattering = read_rgb(j["scattering"], name + ".scattering");
    if (j.contains("absorption")) c.absorption = read_rgb(j["absorption"], name + ".absorption");
    c.phase = PhaseKind::rayleigh;
  } else {
    check_keys(j, name, {"absorption", "density"});
    if (j.contains("absorption")) c.absorption = read_rgb(j["absorption"], name + ".absorption");
    c.scattering = Rgb(0.0);
    c.phase = PhaseKind::none;
  }
  if (j.contains("density")) read_density(j["density"], name + ".density", c.density);
}

void read_scene(const json& j, SceneNeeds& s) {
  require_object(j, "scene");
  check_keys(j, "scene", {"camera_altitude_m", "max_sun_zenith_deg", "multiple_scattering", "orders", "max_error"});
  if (j.contains("camera_altitude_m")) {
    const json& a = j["camera_altitude_m"];
    if (!a.is_array() || a.size() != 2) fail("scene.camera_altitude_m", "expected [min, max]");
    s.camera_altitude_min_m = read_number(a[0], "scene.camera_altitude_m[0]");
    s.camera_altitude_max_m = read_number(a[1], "scene.camera_altitude_m[1]");
  }
  if (j.contains("max_sun_zenith_deg"))
    s.max_sun_zenith_deg = read_number(j["max_sun_zenith_deg"], "scene.max_sun_zenith_deg");
  if (j.contains("multiple_scattering")) {
    s.multiple_scattering = read_name<MultipleScattering>(j["multiple_scattering"], "scene.multiple_scattering", "mode");
  }
  if (j.contains("orders")) {
    const json& o = j["orders"];
    if (o.is_string() && o.get<std::string>() == "auto") s.orders = 0;
    else {
      s.orders = read_int(o, "scene.orders");
      if (s.orders < 1 || s.orders > 16) fail("scene.orders", "must be \"auto\" or 1 to 16");
    }
  }
  if (j.contains("max_error")) {
    const json& e = j["max_error"];
    if (e.is_string()) s.max_error = parse_error_budget(e.get<std::string>(), "scene.max_error");
    else if (e.is_null()) s.max_error = 0.0;
    else {
      s.max_error = read_number(e, "scene.max_error");
      if (!(s.max_error > 0.0 && s.max_error < 1.0)) fail("scene.max_error", kErrorBudgetRange);
    }
  }
}

void read_luts(const json& j, LutSizes& l) {
  require_object(j, "luts");
  check_keys(j, "luts", {"transmittance", "scattering", "irradiance", "format"});
  auto axes = [&](const char* table, std::initializer_list<std::pair<const char*, int*>> list) {
    if (!j.contains(table)) return;
    const std::string prefix = std::string("luts.") + table;
    const json& t = j[table];
    require_object(t, prefix);
    for (const auto& item : t.items()) {
      bool known = false;
      for (const auto& [axis, target] : list)
        if (item.key() == axis) {
          *target = read_int(item.value(), prefix + "." + axis);
          known = true;
        }
      if (!known) fail(prefix + "." + item.key(), "unknown axis");
    }
  };
  axes("transmittance", {{"mu", &l.transmittance_mu}, {"r", &l.transmittance_r}});
  axes("scattering", {{"nu", &l.scattering_nu}, {"mu_s", &l.scattering_mu_s},
                      {"mu", &l.scattering_mu}, {"r", &l.scattering_r}});
  axes("irradiance", {{"mu_s", &l.irradiance_mu_s}, {"r", &l.irradiance_r}});
  if (j.contains("format")) {
    l.format = read_name<StorageFormat>(j["format"], "luts.format", "format");
  }
}

}  // namespace

AtmosphereParams params_from_json(std::string_view json_text) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::exception& e) {
    throw Error(std::string("configuration: not valid JSON: ") + e.what());
  }
  require_object(j, "configuration");
  check_keys(j, "", {"preset", "bottom_radius", "top_radius", "solar_irradiance", "wavelengths_nm",
                     "sun_angular_radius", "ground_albedo", "rayleigh", "mie", "ozone", "scene", "luts"});
  const AtmosphereParams earth = earth_preset();
  AtmosphereParams p;
  if (j.contains("preset")) {
    p = preset(read_string(j["preset"], "preset"));
  } else {
    // A whole atmosphere: only the components it lists; scalars default to earth's.
    p = earth;
    p.rayleigh.reset();
    p.mie.reset();
    p.ozone.reset();
  }
  if (j.contains("bottom_radius")) p.bottom_radius = read_number(j["bottom_radius"], "bottom_radius");
  if (j.contains("top_radius")) p.top_radius = read_number(j["top_radius"], "top_radius");
  if (j.contains("solar_irradiance")) p.solar_irradiance = read_rgb(j["solar_irradiance"], "solar_irradiance");
  if (j.contains("wavelengths_nm")) p.wavelengths_nm = read_rgb(j["wavelengths_nm"], "wavelengths_nm");
  if (j.contains("sun_angular_radius"))
    p.sun_angular_radius = read_number(j["sun_angular_radius"], "sun_angular_radius");
  if (j.contains("ground_albedo")) p.ground_albedo = read_rgb(j["ground_albedo"], "ground_albedo");
  for (int i = 0; i < kComponentCount; ++i) {
    const auto id = static_cast<ComponentId>(i);
    const char* name = component_name(id);
    if (!j.contains(name)) continue;
    if (j[name].is_null()) {
      p.component(id).reset();
      continue;
    }
    // Fields a component lacks come from the preset's component, else earth's.
    Component c = p.component(id) ? *p.component(id) : *earth.component(id);
    read_component(j[name], id, c);
    p.component(id) = c;
  }
  if (j.contains("scene")) read_scene(j["scene"], p.scene);
  if (j.contains("luts")) read_luts(j["luts"], p.luts);
  validate(p);
  return p;
}

AtmosphereParams load_params_file(const std::string& path) {
  require_regular_file(path, "a configuration file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return params_from_json(ss.str());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

// ---------------------------------------------------------------------------- validation

namespace {

void check_finite(double v, const std::string& field) {
  if (!std::isfinite(v)) fail(field, "must be finite");
}
void check_positive(double v, const std::string& field) {
  check_finite(v, field);
  if (!(v > 0.0)) fail(field, "must be > 0");
}
void check_rgb_non_negative(const Rgb& v, const std::string& field) {
  for (int k = 0; k < 3; ++k) {
    check_finite(v[k], field);
    if (v[k] < 0.0) fail(field, "must be >= 0 (a negative coefficient)");
  }
}

}  // namespace

// a * b, saturated at 2^64 - 1: sizes up to INT_MAX per axis cannot wrap around the budget.
static std::uint64_t saturating_product(std::initializer_list<std::uint64_t> factors) {
  std::uint64_t product = 1;
  for (std::uint64_t f : factors) {
    if (f != 0 && product > std::numeric_limits<std::uint64_t>::max() / f) return std::numeric_limits<std::uint64_t>::max();
    product *= f;
  }
  return product;
}

std::uint64_t lut_set_bytes(const LutSizes& l, int channels_od) {
  auto u = [](int n) { return static_cast<std::uint64_t>(std::max(n, 0)); };
  const std::uint64_t value_bytes = l.format == StorageFormat::float16 ? 2 : 4;
  const std::uint64_t transmittance = saturating_product({u(l.transmittance_mu), u(l.transmittance_r), u(channels_od), 4});
  const std::uint64_t scattering = saturating_product(
      {u(l.scattering_nu), u(l.scattering_mu_s), u(l.scattering_mu), u(l.scattering_r), 6, value_bytes});
  const std::uint64_t irradiance = saturating_product({u(l.irradiance_mu_s), u(l.irradiance_r), 3, 4});
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  if (transmittance > max - scattering || transmittance + scattering > max - irradiance) return max;
  return transmittance + scattering + irradiance;
}

void validate(const AtmosphereParams& p) {
  check_positive(p.bottom_radius, "bottom_radius");
  check_positive(p.top_radius, "top_radius");
  if (!(p.bottom_radius >= kMinBottomRadius && p.bottom_radius <= kMaxBottomRadius))
    fail("bottom_radius", "must be in [1e-3, 1e10] metres");
  if (!(p.top_radius > p.bottom_radius)) fail("top_radius", "must be > bottom_radius");
  if (!(p.top_radius - p.bottom_radius >= kMinRelativeThickness * p.bottom_radius))
    fail("top_radius", "the shell must be at least 1e-7 bottom_radius thick (double precision on the sphere)");
  if (!(p.top_radius <= kMaxTopOverBottom * p.bottom_radius)) fail("top_radius", "must be at most 10 bottom_radius");
  check_rgb_non_negative(p.solar_irradiance, "solar_irradiance");
  for (int k = 0; k < 3; ++k)
    if (p.solar_irradiance[k] > 1e12) fail("solar_irradiance", "must be at most 1e12");
  for (int k = 0; k < 3; ++k) {
    check_positive(p.wavelengths_nm[k], "wavelengths_nm");
    // The limb darkening's exponent -0.023 + 0.292 / lambda[um] stays positive below 12.7 um.
    if (p.wavelengths_nm[k] < 100.0 || p.wavelengths_nm[k] > 10000.0)
      fail("wavelengths_nm", "must be in [100, 10000] nm");
  }
  check_finite(p.sun_angular_radius, "sun_angular_radius");
  if (!(p.sun_angular_radius > 0.0 && p.sun_angular_radius <= 0.1))
    fail("sun_angular_radius", "must be in (0, 0.1] radians");
  for (int k = 0; k < 3; ++k) {
    check_finite(p.ground_albedo[k], "ground_albedo");
    if (p.ground_albedo[k] < 0.0 || p.ground_albedo[k] > 1.0) fail("ground_albedo", "must be in [0, 1]");
  }
  for (int i = 0; i < kComponentCount; ++i) {
    const auto id = static_cast<ComponentId>(i);
    const auto& c = p.component(id);
    if (!c) continue;
    const std::string name = component_name(id);
    const std::string absorption_field = name + (id == ComponentId::mie ? ".extinction" : ".absorption");
    check_rgb_non_negative(c->scattering, name + ".scattering");
    check_rgb_non_negative(c->absorption, absorption_field);
    // The density is at most 1, so coefficient x thickness bounds the vertical optical depth.
    const double thickness = p.top_radius - p.bottom_radius;
    for (int k = 0; k < 3; ++k) {
      if (c->scattering[k] * thickness > kMaxOpticalDepth)
        fail(name + ".scattering", "scattering x (top_radius - bottom_radius) must be at most 1e5 (vertical optical depth)");
      if (c->absorption[k] * thickness > kMaxOpticalDepth)
        fail(absorption_field, "absorption x (top_radius - bottom_radius) must be at most 1e5 (vertical optical depth)");
    }
    const DensityProfile& d = c->density;
    if (d.kind == DensityKind::exponential) {
      check_positive(d.scale_height, name + ".density.scale_height");
      if (d.scale_height < 1e-6 * thickness || d.scale_height > 1e12)
        fail(name + ".density.scale_height", "must be in [1e-6 (top_radius - bottom_radius), 1e12] metres");
    }
    if (d.kind == DensityKind::tent) {
      check_finite(d.center, name + ".density.center");
      check_positive(d.width, name + ".density.width");
      if (std::abs(d.center) > 1e12 || d.width < 1e-6 * thickness || d.width > 1e12)
        fail(name + ".density", "center must be in [-1e12, 1e12] and width in [1e-6 (top_radius - bottom_radius), 1e12] metres");
    }
    if (d.kind == DensityKind::seed) {
      check_finite(d.falloff, name + ".density.falloff");
      if (d.falloff < 0.0 || d.falloff > 1e3) fail(name + ".density.falloff", "must be in [0, 1000]");
    }
    if (c->phase == PhaseKind::cornette_shanks || c->phase == PhaseKind::henyey_greenstein) {
      check_finite(c->g, name + ".g");
      if (!(std::abs(c->g) <= kMaxPhaseG)) fail(name + ".g", "|g| must be at most 0.999");
    }
  }
  const SceneNeeds& s = p.scene;
  check_finite(s.camera_altitude_min_m, "scene.camera_altitude_m");
  check_finite(s.camera_altitude_max_m, "scene.camera_altitude_m");
  if (s.camera_altitude_min_m < 0.0 || s.camera_altitude_max_m < s.camera_altitude_min_m)
    fail("scene.camera_altitude_m", "must be [min, max] with 0 <= min <= max");
  check_finite(s.max_sun_zenith_deg, "scene.max_sun_zenith_deg");
  if (s.max_sun_zenith_deg < 90.0 || s.max_sun_zenith_deg > 180.0)
    fail("scene.max_sun_zenith_deg", "must be in [90, 180]");
  if (s.orders < 0 || s.orders > 16) fail("scene.orders", "must be \"auto\" or 1 to 16");
  if (!(s.max_error == 0.0 || (s.max_error > 0.0 && s.max_error < 1.0))) fail("scene.max_error", kErrorBudgetRange);
  const LutSizes& l = p.luts;
  const std::pair<const char*, int> axes[] = {
      {"luts.transmittance.mu", l.transmittance_mu}, {"luts.transmittance.r", l.transmittance_r},
      {"luts.scattering.nu", l.scattering_nu},       {"luts.scattering.mu_s", l.scattering_mu_s},
      {"luts.scattering.mu", l.scattering_mu},       {"luts.scattering.r", l.scattering_r},
      {"luts.irradiance.mu_s", l.irradiance_mu_s},   {"luts.irradiance.r", l.irradiance_r}};
  for (const auto& [field, n] : axes) {
    if (n < 1) fail(field, "a LUT axis must have at least 1 texel");
    if (n < 2 && std::string(field) != "luts.scattering.r")
      fail(field, "a LUT axis must have at least 2 texels");
    if (n > kMaxLutAxis) fail(field, "a LUT axis may have at most 16384 texels");
  }
  if (l.scattering_mu < 4 || l.scattering_mu % 2 != 0)
    fail("luts.scattering.mu", "must be even and at least 4 (half the texels for rays to the ground)");
  if (lut_set_bytes(l, kComponentCount) > (std::uint64_t(1) << 30))
    fail("luts", "the LUT set would need more than 1 GiB");
}

// ---------------------------------------------------------------------------- canonical form

static json rgb_json(const Rgb& v) { return json::array({v[0], v[1], v[2]}); }

static json component_json(ComponentId id, const Component& c) {
  json j;
  j["scattering"] = rgb_json(c.scattering);
  if (id == ComponentId::mie) j["extinction"] = rgb_json(c.extinction());
  else j["absorption"] = rgb_json(c.absorption);
  json d;
  switch (c.density.kind) {
    case DensityKind::exponential: d = {{"scale_height", c.density.scale_height}}; break;
    case DensityKind::tent: d = {{"center", c.density.center}, {"width", c.density.width}}; break;
    case DensityKind::seed: d = {{"falloff", c.density.falloff}}; break;
  }
  d["type"] = name_of(c.density.kind);
  j["density"] = d;
  if (id == ComponentId::mie) {
    j["phase"] = name_of(c.phase);
    j["g"] = c.g;
  }
  if (id == ComponentId::ozone) j.erase("scattering");
  return j;
}

std::string canonical_json(const AtmosphereParams& p) {
  json j;
  j["bottom_radius"] = p.bottom_radius;
  j["top_radius"] = p.top_radius;
  j["solar_irradiance"] = rgb_json(p.solar_irradiance);
  j["wavelengths_nm"] = rgb_json(p.wavelengths_nm);
  j["sun_angular_radius"] = p.sun_angular_radius;
  j["ground_albedo"] = rgb_json(p.ground_albedo);
  for (int i = 0; i < kComponentCount; ++i) {
    const auto id = static_cast<ComponentId>(i);
    const auto& c = p.component(id);
    j[component_name(id)] = c ? component_json(id, *c) : json(nullptr);
  }
  j["scene"] = {{"camera_altitude_m", {p.scene.camera_altitude_min_m, p.scene.camera_altitude_max_m}},
                {"max_sun_zenith_deg", p.scene.max_sun_zenith_deg},
                {"multiple_scattering", name_of(p.scene.multiple_scattering)},
                {"orders", p.scene.orders == 0 ? json("auto") : json(p.scene.orders)}};
  // Written only when set, so that the parameters of a set baked before the field hash as before.
  if (p.scene.max_error > 0.0) j["scene"]["max_error"] = p.scene.max_error;
  const LutSizes& l = p.luts;
  j["luts"] = {{"transmittance", {{"mu", l.transmittance_mu}, {"r", l.transmittance_r}}},
               {"scattering", {{"nu", l.scattering_nu}, {"mu_s", l.scattering_mu_s},
                               {"mu", l.scattering_mu}, {"r", l.scattering_r}}},
               {"irradiance", {{"mu_s", l.irradiance_mu_s}, {"r", l.irradiance_r}}},
               {"format", name_of(l.format)}};
  return j.dump();
}

std::uint64_t fnv1a_64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t params_hash(const AtmosphereParams& params) { return fnv1a_64(canonical_json(params)); }

}  // namespace atmolut
