// The baked files' names and axes, the text of their messages, and the sizes the parameters ask
// for (shared by the writers, the readers, the manifest and `atmolut info`).
#include <cstdio>
#include <optional>
#include <sstream>

#include "atmolut/error.h"
#include "exr_internal.h"

namespace atmolut {

namespace {

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::string params_hash_hex(const AtmosphereParams& params) { return hex16(params_hash(params)); }

namespace exr_detail {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(path + ": " + what); }

std::string describe_exception(const std::exception& e) {
  std::string what = e.what();
  if (what.empty()) what = "unknown error";
  return what;
}

std::string channel_name(ComponentId id) { return std::string(component_name(id)) + ".column"; }

std::vector<std::string> channel_names(const std::vector<ComponentId>& ids) {
  std::vector<std::string> names;
  for (ComponentId id : ids) names.push_back(channel_name(id));
  return names;
}

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string format_double(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// ------------------------------------------------------------------------------ names and axes

const char* format_name(StorageFormat f) { return f == StorageFormat::float16 ? "float16" : "float32"; }

// The axes of each kind, in the order of the header's atmolut.axes (the width axes first).
const std::vector<std::string>& axis_names(const std::string& kind) {
  static const std::vector<std::string> optical_depth{"mu", "r"}, scattering{"nu", "mu_s", "mu", "r"},
      sun_angle{"mu_s", "r"}, none;
  if (kind == kKindOpticalDepth) return optical_depth;
  if (kind == kKindScattering || kind == kKindMultiple) return scattering;
  if (kind == kKindIrradiance || kind == kKindMultipleTransfer) return sun_angle;
  return none;
}

// "nu=8,mu_s=32,mu=128,r=32".
std::string axes_text(const Axes& axes) {
  std::string out;
  for (size_t i = 0; i < axes.size(); ++i) out += (i ? "," : "") + axes[i].first + "=" + std::to_string(axes[i].second);
  return out;
}

// Parses axes_text's form; nullopt unless it is exactly `names` with positive sizes, in order.
std::optional<Axes> parse_axes(const std::string& text, const std::vector<std::string>& names) {
  Axes axes;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq + 1 >= item.size()) return std::nullopt;
    const std::string digits = item.substr(eq + 1);
    if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    axes.emplace_back(item.substr(0, eq), std::stoi(digits));
  }
  if (axes.size() != names.size()) return std::nullopt;
  for (size_t i = 0; i < axes.size(); ++i)
    if (axes[i].first != names[i] || axes[i].second < 1) return std::nullopt;
  return axes;
}

Axes scattering_axes(const ScatteringSizes& s) { return {{"nu", s.nu}, {"mu_s", s.mu_s}, {"mu", s.mu}, {"r", s.r}}; }
Axes sun_angle_axes(int mu_s_texels, int r_texels) { return {{"mu_s", mu_s_texels}, {"r", r_texels}}; }

std::vector<std::string> rgb_channels(const std::string& quantity) {
  return {quantity + ".R", quantity + ".G", quantity + ".B"};
}

std::vector<std::string> quantity_channels(const std::vector<std::string>& quantities) {
  std::vector<std::string> out;
  for (const std::string& q : quantities)
    for (std::string& c : rgb_channels(q)) out.push_back(std::move(c));
  return out;
}

std::vector<std::string> quantity_names(const std::vector<ScatteringQuantity>& quantities) {
  std::vector<std::string> out;
  for (ScatteringQuantity q : quantities) out.emplace_back(quantity_name(q));
  return out;
}

// A 2D table's quantities, in texel order: its kind's, then a transfer table's shape.
// With the Mie peak, that light's six after them.
std::vector<std::string> sun_angle_quantities(SunAngleTableKind kind, bool with_shape, bool with_peak) {
  std::vector<std::string> out{table_kind_name(kind)};
  if (with_shape)
    for (const char* name : kTransferMomentNames) out.emplace_back(name);
  if (with_shape && with_peak)
    for (const char* name : kTransferPeakNames) out.emplace_back(name);
  return out;
}
std::vector<std::string> sun_angle_quantities(const SunAngleTable& table) {
  return sun_angle_quantities(table.kind(), table.has_shape(), table.has_mie_peak());
}

const char* table_file(SunAngleTableKind kind) {
  return kind == SunAngleTableKind::sky_irradiance ? kIrradianceFile : kMultipleTransferFile;
}

// ------------------------------------------------------------------------------ what the parameters ask for

// `what` begins the message: "baked" or "refusing to write a ... table".
void check_radii(double bottom_radius, double top_radius, const AtmosphereParams& params, const std::string& path,
                 const std::string& what) {
  if (bottom_radius != params.bottom_radius || top_radius != params.top_radius)
    fail(path, what + " for radii [" + format_double(bottom_radius) + ", " + format_double(top_radius) +
                   "] m, but the parameters have [" + format_double(params.bottom_radius) + ", " +
                   format_double(params.top_radius) + "] m");
}

// The quantity of `quantities` that a multiple table (orders >= 2 only) cannot hold, if any.
std::optional<ScatteringQuantity> not_an_order(const std::vector<ScatteringQuantity>& quantities) {
  for (ScatteringQuantity q : quantities)
    if (q != ScatteringQuantity::multiple && q != ScatteringQuantity::multiple_mie) return q;
  return std::nullopt;
}

// The sizes the parameters ask for of a 4D table of `kind` ("scattering" or "multiple"); r is 1
// for a table of one altitude.
ScatteringSizes expected_scattering_sizes(const AtmosphereParams& params, bool one_altitude, const std::string& kind) {
  if (kind == kKindMultiple) return multiple_table_sizes(params, one_altitude);
  return {params.luts.scattering_nu, params.luts.scattering_mu_s, params.luts.scattering_mu,
          one_altitude ? 1 : params.luts.scattering_r};
}

}  // namespace exr_detail
}  // namespace atmolut
