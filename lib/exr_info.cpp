// The text of `atmolut info`: a baked folder's manifest, and the header of each of its files
// (or of one file).
#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "atmolut/error.h"
#include "exr_internal.h"

namespace atmolut {

using namespace exr_detail;

namespace {

// A float16 storage scale as the power of two it is ("2^15"), anything else as a number.
std::string format_scale(double scale) {
  int e = 0;
  if (std::frexp(scale, &e) == 0.5) return "2^" + std::to_string(e - 1);
  return format_double(scale);
}

std::string describe_header(const LutFileInfo& info, const std::string& indent) {
  std::ostringstream s;
  s << indent << "kind: " << info.kind << "\n";
  s << indent << "format version: " << info.format_version
    << (info.format_version == kFileFormatVersion ? "" : " (this build reads " + std::to_string(kFileFormatVersion) + ")")
    << "\n";
  s << indent << "axes: " << info.axes << "\n";
  s << indent << "size: " << info.width << " x " << info.height << "\n";
  s << indent << "channels: " << join(info.channels) << "\n";
  s << indent << "format: " << info.format << "\n";
  std::vector<std::string> scales, domain;
  for (const auto& [name, value] : info.values)
    if (name.rfind("scale.", 0) == 0)
      scales.push_back(name.substr(6) + " " + format_scale(value));
    else
      domain.push_back(name + " " + format_double(value));
  if (!domain.empty()) s << indent << "domain: " << join(domain) << "\n";
  if (!scales.empty()) s << indent << "float16 scales: " << join(scales) << "\n";
  s << indent << "params hash: " << info.params_hash << "\n";
  return s.str();
}

// A manifest value as text (strings without their quotes), and a number of `o` or "?".
std::string str(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
std::string num(const json& o, const char* key) {
  return o.is_object() && o.contains(key) && o[key].is_number() ? format_double(o[key].get<double>())
                                                                : std::string("?");
}

// What the manifest `j` says of the whole set.
void describe_set(std::ostream& s, const fs::path& dir, const json& j) {
  s << dir.string() << ": atmolut LUT set (" << kManifestFile << ")\n";
  s << "  format version: " << (j.contains("format_version") ? str(j["format_version"]) : "(missing)") << "\n";
  if (j.contains("generator")) s << "  generator: " << str(j["generator"]) << "\n";
  s << "  params hash: " << (j.contains("params_hash") ? str(j["params_hash"]) : "(missing)");
  if (j.contains("parameters") && j["parameters"].is_object() && j.contains("params_hash")) {
    try {
      const std::string actual = params_hash_hex(params_from_json(j["parameters"].dump()));
      s << (actual == str(j["params_hash"]) ? " (matches the parameters)"
                                             : " (DOES NOT match the parameters, which hash to " + actual + ")");
    } catch (const Error& e) {
      s << " (the parameters are invalid: " << e.what() << ")";
    }
  }
  s << "\n";
  if (j.contains("modelled") && j["modelled"].is_object()) {
    const json& mod = j["modelled"];
    if (mod.contains("components") && mod["components"].is_array()) {
      std::vector<std::string> names;
      for (const json& c : mod["components"]) names.push_back(str(c));
      s << "  components: " << (names.empty() ? std::string("none (vacuum)") : join(names)) << "\n";
    }
    if (mod.contains("multiple_scattering") && mod["multiple_scattering"].is_object()) {
      const json& ms = mod["multiple_scattering"];
      s << "  multiple scattering: " << (ms.contains("mode") ? str(ms["mode"]) : "?") << ", orders "
        << (ms.contains("orders") ? str(ms["orders"]) : "?") << "\n";
    }
    if (mod.contains("scattering_domain") && mod["scattering_domain"].is_object()) {
      const json& d = mod["scattering_domain"];
      s << "  scattering domain: camera radii [" << num(d, "r_min") << ", " << num(d, "r_max")
        << "] m (altitudes " << num(d, "camera_altitude_min_m") << " to " << num(d, "camera_altitude_max_m")
        << " m), lowest sun at zenith " << num(d, "max_sun_zenith_deg") << " deg (mu_s_min " << num(d, "mu_s_min")
        << ")\n";
    }
  }
  if (j.contains("size_search") && j["size_search"].is_object()) {
    const json& z = j["size_search"];
    s << "  size search: max_error " << num(z, "max_error") << ", single-scattering radiance p99 "
      << num(z, "radiance_p99") << " (worst part " << num(z, "radiance_p99_worst_part") << ") on " << num(z, "probe_views")
      << " probe views, " << num(z, "bakes")
      << " bakes in " << num(z, "seconds") << " s; " << num(z, "bytes") << " bytes (the given sizes: "
      << num(z, "default_bytes") << ")\n";
  }
}

// One entry `l` of the manifest's "luts", and the header of its file.
void describe_entry(std::ostream& s, const fs::path& dir, const json& l) {
  const std::string file = l.contains("file") ? str(l["file"]) : "(no file)";
  s << "  " << file << "\n";
  if (l.contains("kind")) s << "    kind: " << str(l["kind"]) << "\n";
  if (l.contains("parametrization")) s << "    parametrization: " << str(l["parametrization"]) << "\n";
  if (l.contains("axes") && l["axes"].is_object()) {
    // The file's order (width axes first) where the entry or its kind gives it.
    std::vector<std::string> order;
    if (l.contains("axes_order") && l["axes_order"].is_array())
      for (const json& a : l["axes_order"]) order.push_back(str(a));
    else if (l.contains("kind"))
      order = axis_names(str(l["kind"]));
    std::vector<std::string> axes;
    for (const std::string& name : order)
      if (l["axes"].contains(name)) axes.push_back(name + "=" + str(l["axes"][name]));
    for (const auto& [k, v] : l["axes"].items())
      if (std::find(order.begin(), order.end(), k) == order.end()) axes.push_back(k + "=" + str(v));
    s << "    axes: " << join(axes);
    if (l.contains("width") && l.contains("height"))
      s << " (width " << str(l["width"]) << ", height " << str(l["height"]) << ")";
    s << "\n";
  }
  if (l.contains("channels") && l["channels"].is_array()) {
    s << "    channels:\n";
    for (const json& c : l["channels"]) {
      if (c.is_object())
        s << "      " << (c.contains("name") ? str(c["name"]) : "?")
          << (c.contains("meaning") ? ": " + str(c["meaning"]) : "") << "\n";
      else
        s << "      " << str(c) << "\n";
    }
  }
  if (l.contains("bytes") && l.contains("bytes_on_disk")) {
    // In memory every table is float32; the file holds the entry's format.
    s << "    bytes: " << str(l["bytes"]) << " in memory (float32), " << str(l["bytes_on_disk"]) << " on disk"
      << (l.contains("format") ? " (" + str(l["format"]) + ")" : "") << "\n";
  } else if (l.contains("bytes")) {
    s << "    bytes: " << str(l["bytes"]) << (l.contains("format") ? " (" + str(l["format"]) + ")" : "") << "\n";
  }
  if (l.contains("scale") && l["scale"].is_object()) {
    std::vector<std::string> scales;
    for (const auto& [k, v] : l["scale"].items())
      scales.push_back(k + " " + (v.is_number() ? format_scale(v.get<double>()) : str(v)));
    s << "    float16 scales: " << join(scales) << "\n";
  }
  if (l.contains("domain") && l["domain"].is_object())
    s << "    domain: r [" << num(l["domain"], "r_min") << ", " << num(l["domain"], "r_max") << "] m, mu_s_min "
      << num(l["domain"], "mu_s_min") << "\n";
  else if (l.contains("mu_s_min"))
    s << "    mu_s_min: " << num(l, "mu_s_min") << "\n";
  if (l.contains("bake_seconds") && l["bake_seconds"].is_number())
    s << "    bake time: " << format_double(l["bake_seconds"].get<double>()) << " s\n";
  if (l.contains("multiple_bake_seconds") && l["multiple_bake_seconds"].is_number())
    s << "    multiple-scattering bake time: " << format_double(l["multiple_bake_seconds"].get<double>()) << " s\n";
  if (l.contains("measured_error") && l["measured_error"].is_object()) {
    const json& e = l["measured_error"];
    s << "    measured transmittance error: p50 " << num(e, "transmittance_p50") << ", p99 "
      << num(e, "transmittance_p99") << ", max " << num(e, "transmittance_max") << " over "
      << (e.contains("rays") ? str(e["rays"]) : "?") << " rays\n";
  } else {
    s << "    measured error: not measured\n";
  }
  s << "    header of " << (dir / file).string() << ":\n";
  try {
    s << describe_header(read_lut_file_info((dir / file).string()), "      ");
  } catch (const Error& e) {
    s << "      error: " << e.what() << "\n";
  }
}

std::string describe_folder(const fs::path& dir) {
  const std::string path = (dir / kManifestFile).string();
  const json j = read_manifest_json(path);
  std::ostringstream s;
  describe_set(s, dir, j);
  if (!j.contains("luts") || !j["luts"].is_array()) {
    s << "  luts: (missing)\n";
    return s.str();
  }
  for (const json& l : j["luts"]) {
    if (!l.is_object()) continue;
    describe_entry(s, dir, l);
  }
  return s.str();
}

}  // namespace

std::string describe_baked(const std::string& file_or_dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(file_or_dir, ec);
  if (!fs::exists(st)) fail(file_or_dir, "not found");
  if (fs::is_directory(st)) return describe_folder(fs::path(file_or_dir));
  const LutFileInfo info = read_lut_file_info(file_or_dir);
  return file_or_dir + ": atmolut EXR file\n" + describe_header(info, "  ");
}

}  // namespace atmolut
