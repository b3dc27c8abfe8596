// DIR/manifest.json (docs/file-format.md): reading and checking it, loading the set it
// lists (each table file checked against its entry), and the text write_lut_set writes.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "atmolut/names.h"
#include "atmolut/error.h"
#include "exr_internal.h"
#include "phase_kernels.h"

namespace atmolut {

namespace exr_detail {

namespace {

constexpr const char* kOpticalDepthParametrization =
    "bruneton2017-transmittance: x_r = rho/H, x_mu = (d - d_min)/(d_max - d_min), texel-centre rule; "
    "log-bilinear blend";
constexpr const char* kScatteringParametrization =
    "atmolut-scattering-v1: r from rho over [r_min, r_max]; mu Bruneton 2017 halves (ground/sky); "
    "mu_s Bruneton 2017 with mu_s_min; nu as the azimuth, x = (1 - cos phi) / 2; texel-centre rule; texels hold "
    "light / (1 - exp(-8 d / (R_t - R_g))), d the ray's length; blended in log space (see parametrization.h)";
constexpr const char* kSunAngleParametrization =
    "x_r = rho / H over the shell, x_mu_s affine in mu_s / (1 + |mu_s|) over [mu_s_min, 1], texel-centre rule; blended in "
    "log space";
constexpr const char* kScatteringLayout =
    "x = nu_i * N_mu_s + mu_s_i (width nu * mu_s), y = r_i * N_mu + mu_i (height r * mu); scanline 0 = y 0";
constexpr const char* kSunAngleLayout = "x = mu_s_i (width), y = r_i (height); scanline 0 = r texel 0";

bool holds_multiple_mie(const LutSet& luts) {
  for (const auto* t : {&luts.scattering(), &luts.multiple()})
    if (*t && (*t)->quantity_index(ScatteringQuantity::multiple_mie) >= 0) return luts.params().mie.has_value();
  return false;
}

json axes_json(const Axes& axes) {
  json j = json::object();
  for (const auto& [name, size] : axes) j[name] = size;
  return j;
}

const char* quantity_meaning(const std::string& quantity) {
  if (quantity == "rayleigh")
    return "single-scattered Rayleigh light without its phase function, unit solar irradiance, per sr";
  if (quantity == "mie") return "single-scattered Mie light without its phase function, unit solar irradiance, per sr";
  if (quantity == "multiple") return "orders >= 2 including ground-reflected light, unit solar irradiance, per sr";
  if (quantity == "multiple_mie")
    return "order 2's Mie-by-Mie light without its kernel (multiply by the integral over the sphere of the product of two Mie "
           "phase functions at the view-sun cosine), unit solar irradiance, per sr";
  if (quantity == kKindIrradiance)
    return "sky irradiance on a horizontal surface (no direct sun), unit solar irradiance";
  if (quantity == kKindMultipleTransfer)
    return "Hillaire 2020 Psi_ms: the mean over the sphere of the light of the orders, per unit scattering coefficient";
  if (quantity == "transfer_up") return "the mean of that light times (1 + w_z) / 2, w_z its direction's upward component";
  if (quantity == "transfer_sunward")
    return "the mean of that light times (1 + w_h) / 2, w_h its direction's horizontal component towards the sun";
  if (quantity == "transfer_zz") return "the mean of that light times w_z^2";
  if (quantity == "transfer_hh") return "the mean of that light times w_h^2";
  if (quantity == "transfer_zh") return "the mean of that light times (w_z + w_h)^2 / 2";
  if (quantity == "transfer_mie")
    return "the part of Psi_ms that is single-scattered Mie light (peaked about the sun; scattered again through the "
           "Mie-by-Mie kernel)";
  if (quantity.rfind("transfer_mie_", 0) == 0) return "the same weighted mean as the transfer_ quantity of that name, of that Mie light";
  return "?";
}

double zenith_deg(double mu) { return std::acos(std::clamp(mu, -1.0, 1.0)) * 180.0 / 3.14159265358979323846; }

// ------------------------------------------------------------------------------ reading

struct ManifestLut {
  std::string file, kind;
  std::string where;  // "luts[i]." for messages
  json entry;
};

struct Manifest {
  std::string path;
  json j;
  AtmosphereParams params;
  std::string params_hash;
  std::vector<ManifestLut> luts;
};

const json& require_key(const json& j, const char* key, const std::string& path, const std::string& where = "") {
  if (!j.is_object() || !j.contains(key)) fail(path, "missing key \"" + where + key + "\"");
  return j[key];
}

Manifest read_manifest(const fs::path& dir) {
  Manifest m;
  m.path = (dir / kManifestFile).string();
  m.j = read_manifest_json(m.path);
  const json& version = require_key(m.j, "format_version", m.path);
  if (!version.is_number_integer()) fail(m.path, "\"format_version\" must be an integer");
  if (version.get<long long>() != kFileFormatVersion)
    fail(m.path, "format version " + version.dump() + ", but this build reads version " +
                     std::to_string(kFileFormatVersion) + " (re-bake the folder)");
  const json& parameters = require_key(m.j, "parameters", m.path);
  const json& hash = require_key(m.j, "params_hash", m.path);
  const json& luts = require_key(m.j, "luts", m.path);
  if (!parameters.is_object()) fail(m.path, "\"parameters\" must be an object");
  if (!hash.is_string()) fail(m.path, "\"params_hash\" must be a string");
  if (!luts.is_array()) fail(m.path, "\"luts\" must be an array");
  try {
    m.params = params_from_json(parameters.dump());
  } catch (const Error& e) {
    fail(m.path, std::string("invalid \"parameters\": ") + e.what());
  }
  m.params_hash = hash.get<std::string>();
  const std::string actual = params_hash_hex(m.params);
  if (m.params_hash != actual)
    fail(m.path, "params_hash " + m.params_hash + " does not match its \"parameters\" (which hash to " + actual +
                     "): the manifest was edited or damaged");
  for (size_t i = 0; i < luts.size(); ++i) {
    const std::string where = "luts[" + std::to_string(i) + "].";
    const json& entry = luts[i];
    if (!entry.is_object()) fail(m.path, "\"luts[" + std::to_string(i) + "]\" must be an object");
    const json& file = require_key(entry, "file", m.path, where);
    const json& kind = require_key(entry, "kind", m.path, where);
    if (!file.is_string() || !kind.is_string()) fail(m.path, "\"" + where + "file\" and \"kind\" must be strings");
    const fs::path rel(file.get<std::string>());
    bool inside = !rel.empty() && rel.is_relative() && !rel.has_root_name();
    for (const fs::path& part : rel)
      if (part == "..") inside = false;
    if (!inside) fail(m.path, "\"" + where + "file\" must name a file inside the folder, not " + file.dump());
    m.luts.push_back({file.get<std::string>(), kind.get<std::string>(), where, entry});
  }
  return m;
}

// What an in-scatter table's manifest entry says about its file.
struct EntryExpectation {
  Axes axes;
  std::vector<std::string> channels;
  std::string format;
  std::vector<std::pair<std::string, double>> domain;  // r_min, r_max, mu_s_min (sun tables: mu_s_min)
};

double entry_number(const json& j, const char* key, const std::string& path, const std::string& where) {
  const json& v = require_key(j, key, path, where);
  if (!v.is_number()) fail(path, "\"" + where + key + "\" must be a number");
  return v.get<double>();
}

EntryExpectation parse_entry(const Manifest& m, const ManifestLut& l) {
  EntryExpectation e;
  const json& axes = require_key(l.entry, "axes", m.path, l.where);
  if (!axes.is_object()) fail(m.path, "\"" + l.where + "axes\" must be an object");
  const std::vector<std::string>& names = axis_names(l.kind);
  for (const std::string& name : names) {
    const json& v = require_key(axes, name.c_str(), m.path, l.where + "axes.");
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1000000000)
      fail(m.path, "\"" + l.where + "axes." + name + "\" must be a positive integer");
    e.axes.emplace_back(name, v.get<int>());
  }
  if (axes.size() != names.size())
    fail(m.path, "\"" + l.where + "axes\" must hold exactly the axes " + join(names));
  const json& channels = require_key(l.entry, "channels", m.path, l.where);
  if (!channels.is_array()) fail(m.path, "\"" + l.where + "channels\" must be an array");
  for (const json& c : channels) {
    const json& name = c.is_object() ? require_key(c, "name", m.path, l.where + "channels[].") : c;
    if (!name.is_string()) fail(m.path, "\"" + l.where + "channels\" must name each channel with a string");
    e.channels.push_back(name.get<std::string>());
  }
  const json& format = require_key(l.entry, "format", m.path, l.where);
  if (!format.is_string()) fail(m.path, "\"" + l.where + "format\" must be a string");
  e.format = format.get<std::string>();
  if (l.kind == kKindScattering || l.kind == kKindMultiple) {
    const json& d = require_key(l.entry, "domain", m.path, l.where);
    for (const char* key : {"r_min", "r_max", "mu_s_min"})
      e.domain.emplace_back(key, entry_number(d, key, m.path, l.where + "domain."));
  } else {
    e.domain.emplace_back("mu_s_min", entry_number(l.entry, "mu_s_min", m.path, l.where));
  }
  return e;
}

// Checks a loaded table's file against its manifest entry; errors name the table's file.
void check_against_entry(const EntryExpectation& e, const Axes& axes, const std::vector<std::string>& channels,
                         StorageFormat format, const std::vector<std::pair<std::string, double>>& domain,
                         const std::string& path) {
  if (axes != e.axes) fail(path, "axes " + axes_text(axes) + ", but the manifest lists " + axes_text(e.axes));
  const std::set<std::string> in_file(channels.begin(), channels.end()), listed(e.channels.begin(), e.channels.end());
  std::vector<std::string> missing, extra;
  std::set_difference(listed.begin(), listed.end(), in_file.begin(), in_file.end(), std::back_inserter(missing));
  std::set_difference(in_file.begin(), in_file.end(), listed.begin(), listed.end(), std::back_inserter(extra));
  if (!missing.empty()) fail(path, "missing channel " + join(missing) + " that the manifest lists");
  if (!extra.empty()) fail(path, "channel " + join(extra) + " is not listed in the manifest");
  if (e.format != format_name(format))
    fail(path, std::string("stored as ") + format_name(format) + ", but the manifest says " + e.format);
  for (size_t i = 0; i < domain.size() && i < e.domain.size(); ++i)
    if (domain[i].second != e.domain[i].second)
      fail(path, "domain " + domain[i].first + " " + format_double(domain[i].second) + ", but the manifest lists " +
                     format_double(e.domain[i].second));
}

// What the bake modelled and cost, from "modelled" and "bake_seconds" (a folder of an earlier
// atmolut without them gets the defaults).
BakeRecord record_from_manifest(const Manifest& m) {
  BakeRecord record;
  if (m.j.contains("modelled")) {
    const json& modelled = m.j["modelled"];
    if (!modelled.is_object()) fail(m.path, "\"modelled\" must be an object");
    if (modelled.contains("multiple_scattering")) {
      const std::string where = "modelled.multiple_scattering.";
      const json& ms = modelled["multiple_scattering"];
      const json& mode = require_key(ms, "mode", m.path, where);
      const json& orders = require_key(ms, "orders", m.path, where);
      const std::optional<MultipleScattering> mode_value =
          mode.is_string() ? from_name<MultipleScattering>(mode.get<std::string>()) : std::nullopt;
      if (!mode_value) fail(m.path, "\"" + where + "mode\" must be one of " + names_list<MultipleScattering>());
      if (!orders.is_number_integer() || orders.get<long long>() < 0 || orders.get<long long>() > 1000000)
        fail(m.path, "\"" + where + "orders\" must be an integer >= 0");
      record.multiple_scattering = *mode_value;
      record.orders = orders.get<int>();
    }
  }
  if (m.j.contains("bake_seconds")) {
    const json& s = m.j["bake_seconds"];
    if (!s.is_object()) fail(m.path, "\"bake_seconds\" must be an object");
    const std::pair<const char*, double*> fields[] = {{"optical_depth", &record.optical_depth_seconds},
                                                      {"single_scattering", &record.single_seconds},
                                                      {"multiple_scattering", &record.multiple_seconds},
                                                      {"irradiance", &record.irradiance_seconds}};
    for (const auto& [key, out] : fields)
      if (s.contains(key)) *out = entry_number(s, key, m.path, "bake_seconds.");
  } else {
    for (const ManifestLut& l : m.luts)
      if (l.kind == kKindOpticalDepth && l.entry.contains("bake_seconds") && l.entry["bake_seconds"].is_number())
        record.optical_depth_seconds = l.entry["bake_seconds"].get<double>();
  }
  return record;
}

std::vector<std::pair<std::string, double>> scattering_domain_values(const ScatteringDomain& d) {
  return {{"r_min", d.r_min}, {"r_max", d.r_max}, {"mu_s_min", d.mu_s_min}};
}

// The kernel a set's manifest stores must be the one its parameters give (a shader reads it
// from the manifest, the library from the parameters).
void check_mie_mie_kernel(const Manifest& m, const LutSet& luts) {
  const auto it = m.j.find("mie_mie_kernel");
  if (!holds_multiple_mie(luts)) return;
  if (it == m.j.end()) fail(m.path, "lists no \"mie_mie_kernel\", which its multiple_mie quantity needs");
  const detail::MieMieKernel& k = detail::mie_mie_kernel_table(*luts.params().mie);
  const json& samples = require_key(*it, "samples", m.path, "mie_mie_kernel");
  if (!samples.is_array() || samples.size() != k.k.size())
    fail(m.path, "mie_mie_kernel.samples: expected " + std::to_string(k.k.size()) + " numbers");
  for (size_t i = 0; i < k.k.size(); ++i)
    if (!samples[i].is_number() || std::abs(samples[i].get<double>() - k.k[i]) > 1e-9 * std::abs(k.k[i]))
      fail(m.path, "mie_mie_kernel.samples[" + std::to_string(i) + "] is not the kernel of the parameters' Mie phase function");
}

LutSet load_from_manifest(const fs::path& dir, const Manifest& m) {
  const auto it = std::find_if(m.luts.begin(), m.luts.end(),
                               [](const ManifestLut& l) { return l.kind == kKindOpticalDepth; });
  if (it == m.luts.end()) fail(m.path, "lists no \"optical_depth\" LUT");
  OpticalDepthLut lut = read_optical_depth_exr((dir / it->file).string(), m.params);

  InScatterTables tables;
  std::set<std::string> seen;
  for (const ManifestLut& l : m.luts) {
    const bool scattering = l.kind == kKindScattering || l.kind == kKindMultiple;
    const bool irradiance = l.kind == kKindIrradiance, transfer = l.kind == kKindMultipleTransfer;
    if (!scattering && !irradiance && !transfer) continue;  // a kind this build does not know
    if (!seen.insert(l.kind).second) fail(m.path, "lists more than one \"" + l.kind + "\" LUT");
    const EntryExpectation expected = parse_entry(m, l);
    const std::string path = (dir / l.file).string();
    if (scattering) {
      ScatteringLut table = read_4d_exr(path, m.params, l.kind);
      check_against_entry(expected, scattering_axes(table.sizes()),
                          quantity_channels(quantity_names(table.quantities())), m.params.luts.format,
                          scattering_domain_values(table.domain()), path);
      (l.kind == kKindMultiple ? tables.multiple : tables.scattering) = std::move(table);
    } else {
      const SunAngleTableKind kind = irradiance ? SunAngleTableKind::sky_irradiance : SunAngleTableKind::multiple_transfer;
      SunAngleTable table = read_sun_angle_exr(path, m.params, kind);
      check_against_entry(expected, sun_angle_axes(table.mu_s_texels(), table.r_texels()),
                          quantity_channels(sun_angle_quantities(table)), m.params.luts.format,
                          {{"mu_s_min", table.mu_s_min()}}, path);
      (irradiance ? tables.irradiance : tables.multiple_transfer) = std::move(table);
    }
  }
  tables.record = record_from_manifest(m);
  LutSet luts(m.params, std::move(lut), std::move(tables));
  check_mie_mie_kernel(m, luts);
  return luts;
}

// ------------------------------------------------------------------------------ writing

// The manifest entry of an in-scatter table (the fields every kind has).
json table_entry(const PreparedTable& t, const AtmosphereParams& params, const char* parametrization,
                 const char* layout, std::uintmax_t disk_bytes) {
  static const char* const kRgb[] = {"R", "G", "B"};
  json channels = json::array();
  for (const std::string& q : t.quantities)
    for (int c = 0; c < 3; ++c)
      channels.push_back({{"name", q + "." + kRgb[c]},
                          {"meaning", quantity_meaning(q)},
                          {"wavelength_nm", params.wavelengths_nm[c]}});
  const std::vector<std::string>& names = axis_names(t.image.kind);
  const std::optional<Axes> axes = parse_axes(t.image.axes, names);
  json entry = {
      {"file", t.file},
      {"kind", t.image.kind},
      {"parametrization", parametrization},
      {"axes", axes_json(axes.value_or(Axes{}))},
      {"axes_order", names},
      {"layout", layout},
      {"width", t.image.width},
      {"height", t.image.height},
      {"channels", channels},
      {"format", format_name(params.luts.format)},
      {"bytes", std::uint64_t(t.value_count) * sizeof(float)},
      {"bytes_on_disk", std::uint64_t(disk_bytes)},
  };
  if (!t.scales.empty()) {
    json scale = json::object();
    for (size_t q = 0; q < t.quantities.size(); ++q) scale[t.quantities[q]] = t.scales[q];
    entry["scale"] = scale;
  }
  return entry;
}

// The optical-depth table's entry; its file is of `disk_bytes`.
json optical_depth_entry(const OpticalDepthLut& lut, const BakeReport& report, double od_seconds,
                         std::uintmax_t disk_bytes) {
  json channels = json::array();
  for (ComponentId id : lut.channels())
    channels.push_back({{"name", channel_name(id)},
                        {"meaning", std::string("column density of ") + component_name(id) +
                                        " from (r, mu) to the top of the atmosphere, metres at peak density"}});
  json od_entry = {
      {"file", kOpticalDepthFile},
      {"kind", kKindOpticalDepth},
      {"parametrization", kOpticalDepthParametrization},
      {"axes", json::object()},
      {"width", lut.mu_texels()},
      {"height", lut.r_texels()},
      {"channels", channels},
      {"format", "float32"},
      {"bytes", std::uint64_t(lut.mu_texels()) * std::uint64_t(lut.r_texels()) * lut.channels().size() * 4u},
      {"bytes_on_disk", std::uint64_t(disk_bytes)},
      {"bake_seconds", od_seconds},
  };
  // Insertion order is lost in nlohmann's sorted objects; "mu" (the width axis) sorts first.
  od_entry["axes"]["mu"] = lut.mu_texels();
  od_entry["axes"]["r"] = lut.r_texels();
  if (report.error_rays > 0)
    od_entry["measured_error"] = {{"transmittance_p50", report.transmittance_error_p50},
                                  {"transmittance_p99", report.transmittance_error_p99},
                                  {"transmittance_max", report.transmittance_error_max},
                                  {"rays", report.error_rays}};
  return od_entry;
}

// An in-scatter table's entry; its file is of `disk` bytes.
json in_scatter_entry(const PreparedTable& t, const LutSet& luts, std::uintmax_t disk) {
  const AtmosphereParams& params = luts.params();
  const BakeRecord& record = luts.record();
  json entry;
  if (t.image.kind == kKindScattering || t.image.kind == kKindMultiple) {
    const bool multiple = t.image.kind == kKindMultiple;
    const ScatteringLut& s = multiple ? *luts.multiple() : *luts.scattering();
    const ScatteringDomain& d = s.domain();
    entry = table_entry(t, params, kScatteringParametrization, kScatteringLayout, disk);
    entry["domain"] = {{"r_min", d.r_min}, {"r_max", d.r_max}, {"mu_s_min", d.mu_s_min}};
    entry["bake_seconds"] = multiple ? record.multiple_seconds : record.single_seconds;
    if (!multiple && s.quantity_index(ScatteringQuantity::multiple) >= 0)
      entry["multiple_bake_seconds"] = record.multiple_seconds;
  } else {
    const bool irradiance = t.image.kind == kKindIrradiance;
    const SunAngleTable& s = irradiance ? *luts.irradiance() : *luts.multiple_transfer();
    entry = table_entry(t, params, kSunAngleParametrization, kSunAngleLayout, disk);
    entry["mu_s_min"] = s.mu_s_min();
    entry["max_sun_zenith_deg"] = zenith_deg(s.mu_s_min());
    entry["bake_seconds"] = irradiance ? record.irradiance_seconds : record.multiple_seconds;
  }
  return entry;
}

// What the set models: its components, multiple scattering, each table's axes, the scattering
// table's domain.
json modelled_json(const LutSet& luts, const json& lut_sizes) {
  const BakeRecord& record = luts.record();
  json components = json::array();
  for (ComponentId id : luts.params().modelled_components()) components.push_back(component_name(id));
  json modelled = {
      {"components", components},
      {"multiple_scattering", {{"mode", name_of(record.multiple_scattering)}, {"orders", record.orders}}},
      {"lut_sizes", lut_sizes},
  };
  if (luts.scattering()) {
    const ScatteringDomain& d = luts.scattering()->domain();
    modelled["scattering_domain"] = {{"bottom_radius", d.bottom_radius},
                                     {"top_radius", d.top_radius},
                                     {"r_min", d.r_min},
                                     {"r_max", d.r_max},
                                     {"camera_altitude_min_m", d.r_min - d.bottom_radius},
                                     {"camera_altitude_max_m", d.r_max - d.bottom_radius},
                                     {"mu_s_min", d.mu_s_min},
                                     {"max_sun_zenith_deg", zenith_deg(d.mu_s_min)}};
  }
  return modelled;
}

}  // namespace

json read_manifest_json(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "not found (not a folder written by atmolut bake?)");
  require_regular_file(path, "a manifest");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) fail(path, "cannot read");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    fail(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(path, "not an atmolut manifest: the top level is not a JSON object");
  return j;
}

std::string manifest_text(const LutSet& luts, const BakeReport& report, const PreparedTables& tables,
                          std::uintmax_t od_disk_bytes, const std::vector<std::uintmax_t>& table_disk_bytes) {
  const AtmosphereParams& params = luts.params();
  const BakeRecord& record = luts.record();
  const double od_seconds =
      report.optical_depth_bake_seconds > 0.0 ? report.optical_depth_bake_seconds : record.optical_depth_seconds;
  json od_entry = optical_depth_entry(luts.optical_depth(), report, od_seconds, od_disk_bytes);
  json entries = json::array({od_entry});
  json lut_sizes = {{"optical_depth", od_entry["axes"]}};
  for (size_t i = 0; i < tables.size(); ++i) {
    const PreparedTable& t = *tables[i];
    json entry = in_scatter_entry(t, luts, table_disk_bytes[i]);
    lut_sizes[t.image.kind] = entry["axes"];
    entries.push_back(entry);
  }
  const json modelled = modelled_json(luts, lut_sizes);
  json manifest = {
      {"format_version", kFileFormatVersion},
      {"generator", "atmolut"},
      {"parameters", json::parse(canonical_json(params))},
      {"params_hash", params_hash_hex(params)},
      {"modelled", modelled},
      {"bake_seconds",
       {{"optical_depth", od_seconds},
        {"single_scattering", record.single_seconds},
        {"multiple_scattering", record.multiple_seconds},
        {"irradiance", record.irradiance_seconds}}},
      {"luts", entries},
  };
  if (report.size_search.max_error > 0.0) {
    const SizeSearchReport& z = report.size_search;
    const LutSizes& l = params.luts;
    manifest["size_search"] = {
        {"measure", "per probe view the single-scattering radiance error against the converged reference, the "
                    "largest over channels of |L - L_ref| / max(L_ref, 1e-3 p90_c); radiance_p99 its p99 over the "
                    "probes, radiance_p99_worst_part (<= max_error) the larger of "
                    "the p99s over the whole rays and over the cut ones"},
        {"max_error", z.max_error},
        {"radiance_p99", z.radiance_p99},
        {"radiance_p99_worst_part", z.radiance_p99_worst_part},
        {"probe_views", z.probe_views},
        {"bakes", z.bakes},
        {"seconds", z.seconds},
        {"sizes",
         {{"transmittance", {{"mu", l.transmittance_mu}, {"r", l.transmittance_r}}},
          {"scattering", {{"nu", l.scattering_nu}, {"mu_s", l.scattering_mu_s}, {"mu", l.scattering_mu},
                          {"r", l.scattering_r}}}}},
        {"bytes", z.bytes},
        {"default_bytes", z.default_bytes}};
  }
  if (holds_multiple_mie(luts)) {
    const detail::MieMieKernel& k = detail::mie_mie_kernel_table(*params.mie);
    manifest["mie_mie_kernel"] = {
        {"meaning", "K(nu), the integral over the sphere of P_mie(w . v) P_mie(w . s): the multiple_mie quantity's "
                    "weight, per steradian"},
        {"parametrization", "sample i at sin(theta / 2) = i / 1024, theta the scattering angle; linear between samples"},
        {"samples", k.k}};
  }
  return manifest.dump(2) + "\n";
}

}  // namespace exr_detail

using namespace exr_detail;

LutSet load_lut_set(const std::string& dir) {
  const fs::path folder(dir);
  const Manifest m = read_manifest(folder);
  return load_from_manifest(folder, m);
}

LutSet load_lut_set(const std::string& dir, const AtmosphereParams& expected) {
  const fs::path folder(dir);
  const Manifest m = read_manifest(folder);
  const std::string want = params_hash_hex(expected);
  if (m.params_hash != want)
    fail(m.path, "baked for other parameters than the configuration given (folder params_hash " + m.params_hash +
                     ", the configuration hashes to " + want + "): re-bake it");
  return load_from_manifest(folder, m);
}

}  // namespace atmolut
