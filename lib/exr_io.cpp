// Baked files: OpenEXR tables and DIR/manifest.json (design.md, "Baked files").
#include "atmolut/exr.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <nlohmann/json.hpp>

#include "atmolut/error.h"
#include "half_float.h"

#if defined(_WIN32)
#include <process.h>
#else
#include <fcntl.h>
#include <unistd.h>
#endif

namespace atmolut {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kAttrVersion = "atmolut.format_version";
constexpr const char* kAttrKind = "atmolut.kind";
constexpr const char* kAttrAxes = "atmolut.axes";
constexpr const char* kAttrHash = "atmolut.params_hash";
constexpr const char* kAttrPrefix = "atmolut.";
constexpr const char* kKindOpticalDepth = "optical_depth";
constexpr const char* kKindScattering = "scattering";
constexpr const char* kKindMultiple = "multiple";  // exact sets: orders >= 2, the scattering layout
constexpr const char* kKindIrradiance = "irradiance";
constexpr const char* kKindMultipleTransfer = "multiple_transfer";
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

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(path + ": " + what); }

std::string hex16(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string channel_name(ComponentId id) { return std::string(component_name(id)) + ".column"; }

std::vector<std::string> channel_names(const std::vector<ComponentId>& ids) {
  std::vector<std::string> names;
  for (ComponentId id : ids) names.push_back(channel_name(id));
  return names;
}

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string axes_string(int mu_texels, int r_texels) {
  return "mu=" + std::to_string(mu_texels) + ",r=" + std::to_string(r_texels);
}

std::string format_double(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

long process_id() {
#if defined(_WIN32)
  return static_cast<long>(_getpid());
#else
  return static_cast<long>(::getpid());
#endif
}

// A name next to `final_path` that no other writer (process or thread) uses.
fs::path temporary_name(const fs::path& final_path) {
  static std::atomic<unsigned> counter{0};
  const unsigned n = counter.fetch_add(1);
  std::string suffix = ".tmp-" + std::to_string(process_id());
  if (n) suffix += "-" + std::to_string(n);
  fs::path tmp = final_path;
  tmp += suffix;
  return tmp;
}

// Flushes a file (or folder) to disk so that a rename never publishes a file whose data is not
// there yet. Best effort: failures to open are ignored, failures to sync are reported.
void sync_path(const fs::path& path, bool must_succeed) {
#if defined(_WIN32)
  (void)path;
  (void)must_succeed;
#else
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0 && must_succeed) fail(path.string(), "cannot flush to disk");
#endif
}

// A file written under a temporary name and renamed onto its final one by commit(); removed
// if never committed.
class StagedFile {
 public:
  explicit StagedFile(fs::path final_path) : final_(std::move(final_path)), tmp_(temporary_name(final_)) {}
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile() {
    if (!committed_) {
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  const fs::path& tmp() const { return tmp_; }
  const fs::path& final_path() const { return final_; }

  // Throws unless a rename onto the final name can work (it is not a folder, say).
  void check_target() const {
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(final_, ec);
    if (fs::exists(st) && fs::is_directory(st))
      fail(final_.string(), "cannot replace: it is a folder");
  }
  void commit() {
    sync_path(tmp_, true);
    std::error_code ec;
    fs::rename(tmp_, final_, ec);
    if (ec) fail(final_.string(), "cannot rename " + tmp_.filename().string() + " onto it: " + ec.message());
    committed_ = true;
  }

 private:
  fs::path final_, tmp_;
  bool committed_ = false;
};

std::string describe_exception(const std::exception& e) {
  std::string what = e.what();
  if (what.empty()) what = "unknown error";
  return what;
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

using Axes = std::vector<std::pair<std::string, int>>;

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

std::string axes_form(const std::vector<std::string>& names) {
  std::vector<std::string> parts;
  for (const std::string& n : names) parts.push_back(n + "=N");
  return join(parts, ",");
}

Axes scattering_axes(const ScatteringSizes& s) { return {{"nu", s.nu}, {"mu_s", s.mu_s}, {"mu", s.mu}, {"r", s.r}}; }
Axes sun_angle_axes(int mu_s_texels, int r_texels) { return {{"mu_s", mu_s_texels}, {"r", r_texels}}; }

json axes_json(const Axes& axes) {
  json j = json::object();
  for (const auto& [name, size] : axes) j[name] = size;
  return j;
}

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
std::vector<std::string> sun_angle_quantities(SunAngleTableKind kind, bool with_shape, bool with_peak = false) {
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

constexpr ScatteringQuantity kAllQuantities[] = {ScatteringQuantity::rayleigh, ScatteringQuantity::mie,
                                                 ScatteringQuantity::multiple, ScatteringQuantity::multiple_mie};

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

const char* table_file(SunAngleTableKind kind) {
  return kind == SunAngleTableKind::sky_irradiance ? kIrradianceFile : kMultipleTransferFile;
}

// A float16 storage scale as the power of two it is ("2^15"), anything else as a number.
std::string format_scale(double scale) {
  int e = 0;
  if (std::frexp(scale, &e) == 0.5) return "2^" + std::to_string(e - 1);
  return format_double(scale);
}

double zenith_deg(double mu) { return std::acos(std::clamp(mu, -1.0, 1.0)) * 180.0 / 3.14159265358979323846; }

// ------------------------------------------------------------------------------ writing

// One EXR image as atmolut writes it: named channels interleaved per texel, value index
// (y * width + x) * channels.size() + c, from `values` (float32 channels) or `halves` (float16).
struct ExrImage {
  std::string kind, axes;
  int width = 0, height = 0;
  std::vector<std::string> channels;
  const float* values = nullptr;
  const Imath::half* halves = nullptr;
  std::vector<std::pair<std::string, double>> doubles;  // header attributes "atmolut.<name>"
};

// Writes the EXR to `file` (no renaming); the stream is checked after OpenEXR closes it, since
// OutputFile's destructor swallows errors writing the line-offset table.
void write_image_to(const fs::path& file, const ExrImage& image, const AtmosphereParams& params) {
  const size_t nc = image.channels.size();
  Imf::Header header(image.width, image.height);
  // Half floats deflate to about half their size (earth's default table: 25.4 MB to 13.9 MB).
  // Float32 texels barely do (50.6 MB to 45.8 MB) at five times the write time (1.25 s against
  // 0.31 s) and no faster a load: stored raw.
  header.compression() = image.halves ? Imf::ZIP_COMPRESSION : Imf::NO_COMPRESSION;
  header.lineOrder() = Imf::INCREASING_Y;
  const Imf::PixelType type = image.halves ? Imf::HALF : Imf::FLOAT;
  for (const std::string& c : image.channels) header.channels().insert(c, Imf::Channel(type));
  header.insert(kAttrVersion, Imf::IntAttribute(kFileFormatVersion));
  header.insert(kAttrKind, Imf::StringAttribute(image.kind));
  header.insert(kAttrAxes, Imf::StringAttribute(image.axes));
  header.insert(kAttrHash, Imf::StringAttribute(params_hash_hex(params)));
  for (const auto& [name, value] : image.doubles) header.insert(kAttrPrefix + name, Imf::DoubleAttribute(value));

  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) fail(file.string(), "cannot create");
  {
    Imf::StdOFStream stream(os, file.string().c_str());
    Imf::OutputFile out(stream, header);
    Imf::FrameBuffer fb;
    // OpenEXR writes a channel only from a frame buffer of the channel's own type.
    for (size_t c = 0; c < nc; ++c) {
      if (image.halves) {
        const size_t x_stride = nc * sizeof(Imath::half), y_stride = size_t(image.width) * x_stride;
        fb.insert(image.channels[c],
                  Imf::Slice::Make(Imf::HALF, image.halves + c, header.dataWindow(), x_stride, y_stride));
      } else {
        const size_t x_stride = nc * sizeof(float), y_stride = size_t(image.width) * x_stride;
        fb.insert(image.channels[c],
                  Imf::Slice::Make(Imf::FLOAT, image.values + c, header.dataWindow(), x_stride, y_stride));
      }
    }
    out.setFrameBuffer(fb);
    out.writePixels(image.height);
  }
  os.flush();
  os.close();
  if (os.fail()) fail(file.string(), "write failed (disk full?)");
}

void check_lut_matches(const OpticalDepthLut& lut, const AtmosphereParams& params, const std::string& path) {
  if (lut.mu_texels() != params.luts.transmittance_mu || lut.r_texels() != params.luts.transmittance_r)
    fail(path, "refusing to write a " + std::to_string(lut.mu_texels()) + " x " + std::to_string(lut.r_texels()) +
                   " table for parameters that ask for " + std::to_string(params.luts.transmittance_mu) + " x " +
                   std::to_string(params.luts.transmittance_r));
  if (lut.channels() != params.modelled_components())
    fail(path, "refusing to write channels {" + join(channel_names(lut.channels())) +
                   "} for parameters that model {" + join(channel_names(params.modelled_components())) + "}");
  for (float v : lut.texels())
    if (!std::isfinite(v) || v < 0.0f) fail(path, "refusing to write a non-finite or negative column density");
}

void write_exr_to(const fs::path& file, const OpticalDepthLut& lut, const AtmosphereParams& params) {
  ExrImage image;
  image.kind = kKindOpticalDepth;
  image.width = lut.mu_texels();
  image.height = lut.r_texels();
  image.axes = axes_string(image.width, image.height);
  image.channels = channel_names(lut.channels());
  image.values = lut.texels().data();
  write_image_to(file, image, params);
}

// `what` begins the message: "baked" or "refusing to write a ... table".
void check_radii(double bottom_radius, double top_radius, const AtmosphereParams& params, const std::string& path,
                 const std::string& what) {
  if (bottom_radius != params.bottom_radius || top_radius != params.top_radius)
    fail(path, what + " for radii [" + format_double(bottom_radius) + ", " + format_double(top_radius) +
                   "] m, but the parameters have [" + format_double(params.bottom_radius) + ", " +
                   format_double(params.top_radius) + "] m");
}

void check_writable_values(const std::vector<float>& texels, const std::string& path) {
  for (float v : texels)
    if (!std::isfinite(v) || v < 0.0f) fail(path, "refusing to write a value that is not finite and >= 0");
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

void check_scattering_matches(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path,
                              const std::string& kind = kKindScattering) {
  const ScatteringDomain& d = lut.domain();
  const Axes want = scattering_axes(expected_scattering_sizes(params, d.r_min == d.r_max, kind));
  if (scattering_axes(lut.sizes()) != want)
    fail(path, "refusing to write axes " + axes_text(scattering_axes(lut.sizes())) +
                   " for parameters that ask for " + axes_text(want));
  check_radii(d.bottom_radius, d.top_radius, params, path, "refusing to write a " + kind + " table");
  if (lut.quantities().empty()) fail(path, "refusing to write a " + kind + " table that holds no quantity");
  if (kind == kKindMultiple)
    if (const auto q = not_an_order(lut.quantities()))
      fail(path, std::string("refusing to write quantity ") + quantity_name(*q) +
                     " into a multiple table (it holds multiple and multiple_mie)");
  for (size_t i = 1; i < lut.quantities().size(); ++i)
    if (!(lut.quantities()[i - 1] < lut.quantities()[i]))
      fail(path, "refusing to write quantities {" + join(quantity_names(lut.quantities())) +
                     "}: they must be distinct and in the order rayleigh, mie, multiple, multiple_mie");
  check_writable_values(lut.texels(), path);
}

void check_sun_angle_matches(const SunAngleTable& t, const AtmosphereParams& params, const std::string& path) {
  const char* kind = table_kind_name(t.kind());
  check_radii(t.bottom_radius(), t.top_radius(), params, path, std::string("refusing to write a ") + kind + " table");
  if (t.kind() == SunAngleTableKind::sky_irradiance) {
    const Axes want = sun_angle_axes(params.luts.irradiance_mu_s, params.luts.irradiance_r);
    if (sun_angle_axes(t.mu_s_texels(), t.r_texels()) != want)
      fail(path, "refusing to write axes " + axes_text(sun_angle_axes(t.mu_s_texels(), t.r_texels())) +
                     " for parameters that ask for " + axes_text(want));
  }
  check_writable_values(t.texels(), path);
}

// An in-scatter table ready to write: its image, and for float16 the scaled, rounded values.
struct PreparedTable {
  std::string file;  // name inside a baked folder
  std::vector<std::string> quantities;
  std::vector<double> scales;         // float16 only, one per quantity
  std::vector<Imath::half> stored;    // float16 only: value * scale of its quantity, as a half
  ExrImage image;
  size_t value_count = 0;
};

// Fills image.channels/values/type (and the float16 scales) from texels laid out (texel, quantity, RGB).
void prepare_storage(PreparedTable& t, const std::vector<float>& texels, StorageFormat format) {
  t.image.channels = quantity_channels(t.quantities);
  t.value_count = texels.size();
  if (format == StorageFormat::float32) {
    t.image.values = texels.data();
    return;
  }
  const int nq = static_cast<int>(t.quantities.size());
  t.scales = detail::half_quantity_scales(texels, nq);
  t.stored.resize(texels.size());
  const size_t group = size_t(nq) * 3;
  // half_stored_value has rounded already (as Imath::half does, bit for bit): the conversion is exact.
  for (size_t i = 0; i < texels.size(); ++i)
    t.stored[i] = Imath::half(detail::half_stored_value(texels[i], t.scales[(i % group) / 3]));
  t.image.halves = t.stored.data();
  for (size_t q = 0; q < t.quantities.size(); ++q) t.image.doubles.emplace_back("scale." + t.quantities[q], t.scales[q]);
}

// `t` must stay where it is while its image is in use (image.values may point into it).
void prepare_scattering(PreparedTable& t, const ScatteringLut& lut, const AtmosphereParams& params,
                        const std::string& kind = kKindScattering) {
  const ScatteringDomain& d = lut.domain();
  t.file = kind == kKindMultiple ? kMultipleFile : kScatteringFile;
  t.quantities = quantity_names(lut.quantities());
  t.image.kind = kind;
  t.image.axes = axes_text(scattering_axes(lut.sizes()));
  t.image.width = lut.width();
  t.image.height = lut.height();
  t.image.doubles = {{"bottom_radius", d.bottom_radius},
                     {"top_radius", d.top_radius},
                     {"r_min", d.r_min},
                     {"r_max", d.r_max},
                     {"mu_s_min", d.mu_s_min}};
  prepare_storage(t, lut.texels(), params.luts.format);
}

void prepare_sun_angle(PreparedTable& t, const SunAngleTable& table, const AtmosphereParams& params) {
  t.file = table_file(table.kind());
  t.quantities = sun_angle_quantities(table);
  t.image.kind = table_kind_name(table.kind());
  t.image.axes = axes_text(sun_angle_axes(table.mu_s_texels(), table.r_texels()));
  t.image.width = table.mu_s_texels();
  t.image.height = table.r_texels();
  t.image.doubles = {{"bottom_radius", table.bottom_radius()},
                     {"top_radius", table.top_radius()},
                     {"mu_s_min", table.mu_s_min()}};
  prepare_storage(t, table.texels(), params.luts.format);
}

void write_prepared(const PreparedTable& t, const AtmosphereParams& params, const std::string& path) {
  try {
    StagedFile staged{fs::path(path)};
    staged.check_target();
    write_image_to(staged.tmp(), t.image, params);
    staged.commit();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "cannot write: " + describe_exception(e));
  }
}

void write_text_to(const fs::path& file, const std::string& text) {
  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) fail(file.string(), "cannot create");
  os.write(text.data(), static_cast<std::streamsize>(text.size()));
  os.flush();
  os.close();
  if (os.fail()) fail(file.string(), "write failed (disk full?)");
}

// ------------------------------------------------------------------------------ reading

void check_exists(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "file not found");
  if (fs::is_directory(st)) fail(path, "is a folder, not an EXR file");
}

// The atmolut attributes and layout of a header; throws "not an atmolut file" without them.
LutFileInfo info_from_header(const Imf::Header& header, const std::string& path) {
  LutFileInfo info;
  info.path = path;
  const auto* version = header.findTypedAttribute<Imf::IntAttribute>(kAttrVersion);
  const auto* kind = header.findTypedAttribute<Imf::StringAttribute>(kAttrKind);
  const auto* axes = header.findTypedAttribute<Imf::StringAttribute>(kAttrAxes);
  const auto* hash = header.findTypedAttribute<Imf::StringAttribute>(kAttrHash);
  std::vector<std::string> missing;
  if (!version) missing.push_back(std::string(kAttrVersion) + " (int)");
  if (!kind) missing.push_back(std::string(kAttrKind) + " (string)");
  if (!axes) missing.push_back(std::string(kAttrAxes) + " (string)");
  if (!hash) missing.push_back(std::string(kAttrHash) + " (string)");
  if (!missing.empty()) fail(path, "not an atmolut file: missing header attribute " + join(missing));
  info.format_version = version->value();
  info.kind = kind->value();
  info.axes = axes->value();
  info.params_hash = hash->value();
  const Imath::Box2i& dw = header.dataWindow();
  info.width = dw.max.x - dw.min.x + 1;
  info.height = dw.max.y - dw.min.y + 1;
  bool any_float = false, any_half = false, any_other = false;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    info.channels.emplace_back(it.name());
    const Imf::PixelType t = it.channel().type;
    (t == Imf::FLOAT ? any_float : t == Imf::HALF ? any_half : any_other) = true;
  }
  info.format = any_other || (any_float && any_half) ? "mixed" : any_half ? "float16" : "float32";
  const std::string prefix = kAttrPrefix;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string name = it.name();
    if (name.rfind(prefix, 0) != 0) continue;
    if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&it.attribute()))
      info.values[name.substr(prefix.size())] = d->value();
  }
  return info;
}

// Opens `path` as an EXR, converting every OpenEXR failure to Error.
std::unique_ptr<Imf::InputFile> open_exr(const std::string& path) {
  check_exists(path);
  try {
    return std::make_unique<Imf::InputFile>(path.c_str());
  } catch (const std::exception& e) {
    fail(path, "cannot read (not an OpenEXR file, or truncated or corrupted): " + describe_exception(e));
  }
}

void check_version_and_kind(const LutFileInfo& info, const std::string& kind, const std::string& path) {
  if (info.format_version != kFileFormatVersion)
    fail(path, "format version " + std::to_string(info.format_version) + ", but this build reads version " +
                   std::to_string(kFileFormatVersion) + " (re-bake it)");
  if (info.kind != kind)
    fail(path, "wrong kind of LUT: the file holds \"" + info.kind + "\", expected \"" + kind + "\"");
}

void check_hash(const LutFileInfo& info, const AtmosphereParams& params, const std::string& path) {
  if (info.params_hash != params_hash_hex(params))
    fail(path, "baked for other parameters (file params_hash " + info.params_hash + ", the parameters hash to " +
                   params_hash_hex(params) + ")");
}

// The header's atmolut.axes, which must name the kind's axes in order; sizes as written.
Axes checked_axes(const LutFileInfo& info, const std::string& path) {
  const std::vector<std::string>& names = axis_names(info.kind);
  const std::optional<Axes> axes = parse_axes(info.axes, names);
  if (!axes)
    fail(path, "header attribute " + std::string(kAttrAxes) + " is \"" + info.axes + "\", not of the form " +
                   axes_form(names));
  return *axes;
}

double required_value(const LutFileInfo& info, const std::string& name, const std::string& path) {
  const auto it = info.values.find(name);
  if (it == info.values.end()) fail(path, "missing header attribute " + std::string(kAttrPrefix) + name + " (double)");
  if (!std::isfinite(it->second)) fail(path, "header attribute " + std::string(kAttrPrefix) + name + " is not finite");
  return it->second;
}

// Every channel must be stored as `format` says (which the parameters' hash also covers).
void check_pixel_type(const Imf::Header& header, StorageFormat format, const std::string& path) {
  const Imf::PixelType want = format == StorageFormat::float16 ? Imf::HALF : Imf::FLOAT;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    const Imf::PixelType t = it.channel().type;
    if (t != want)
      fail(path, std::string("channel ") + it.name() + " is " +
                     (t == Imf::HALF ? "float16" : t == Imf::FLOAT ? "float32" : "uint32") +
                     ", but the parameters ask for " + format_name(format));
  }
}

// The float16 scale of each quantity (1 for float32 files).
std::vector<double> read_scales(const LutFileInfo& info, const std::vector<std::string>& quantities,
                                StorageFormat format, const std::string& path) {
  std::vector<double> scales(quantities.size(), 1.0);
  if (format != StorageFormat::float16) return scales;
  for (size_t q = 0; q < quantities.size(); ++q) {
    scales[q] = required_value(info, "scale." + quantities[q], path);
    if (!(scales[q] > 0.0))
      fail(path, "header attribute " + std::string(kAttrPrefix) + "scale." + quantities[q] + " must be > 0");
  }
  return scales;
}

// Reads `channels` as float32, interleaved per texel: value index (y * width + x) * n + c.
std::vector<float> read_pixels(Imf::InputFile& in, const std::string& path, const std::vector<std::string>& channels) {
  if (!in.isComplete()) fail(path, "incomplete: the file is truncated or corrupted");
  const Imath::Box2i& dw = in.header().dataWindow();
  const size_t width = size_t(dw.max.x - dw.min.x + 1), height = size_t(dw.max.y - dw.min.y + 1);
  const size_t nc = channels.size();
  std::vector<float> values(width * height * nc, 0.0f);
  const size_t x_stride = nc * sizeof(float), y_stride = width * x_stride;
  // Slice::Make maps the data window's corner (which need not be (0, 0)) onto values[0]; a
  // float16 channel is converted to float32 exactly.
  Imf::FrameBuffer fb;
  for (size_t c = 0; c < nc; ++c)
    fb.insert(channels[c], Imf::Slice::Make(Imf::FLOAT, values.data() + c, dw, x_stride, y_stride));
  in.setFrameBuffer(fb);
  try {
    in.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    fail(path, "cannot read the pixels (the file is truncated or corrupted): " + describe_exception(e));
  }
  return values;
}

// Divides the float16 scales out of values laid out (texel, quantity, RGB) and checks that each
// is finite and >= 0; `where(texel)` names a texel's position for the message.
void unscale_and_check(std::vector<float>& values, const std::vector<std::string>& quantities,
                       const std::vector<double>& scales, bool half, const std::string& path,
                       const std::function<std::string(size_t)>& where) {
  const size_t group = quantities.size() * 3;
  for (size_t i = 0; i < values.size(); ++i) {
    const size_t q = (i % group) / 3;
    float v = values[i];
    if (half) v = detail::value_from_half_stored(v, scales[q]);
    values[i] = v;
    if (!std::isfinite(v) || v < 0.0f)
      fail(path, "corrupted: " + rgb_channels(quantities[q])[i % 3] + " at (" + where(i / group) + ") is " +
                     format_double(double(v)) + ", not a finite value >= 0");
  }
}

// The quantities whose .R, .G and .B channels the file holds, in the order rayleigh, mie, multiple,
// multiple_mie.
std::vector<ScatteringQuantity> quantities_from_channels(const LutFileInfo& info, const std::string& path) {
  std::set<std::string> left(info.channels.begin(), info.channels.end());
  std::vector<ScatteringQuantity> quantities;
  for (ScatteringQuantity q : kAllQuantities) {
    std::vector<std::string> missing;
    for (const std::string& c : rgb_channels(quantity_name(q)))
      if (!left.erase(c)) missing.push_back(c);
    if (missing.size() == 3) continue;
    if (!missing.empty())
      fail(path, "missing channel " + join(missing) + " (each quantity needs .R, .G and .B)");
    quantities.push_back(q);
  }
  if (!left.empty())
    fail(path, "unexpected channel " + join(std::vector<std::string>(left.begin(), left.end())) +
                   " (a scattering table holds rayleigh, mie, multiple and multiple_mie .R/.G/.B)");
  if (quantities.empty()) fail(path, "holds no rayleigh, mie or multiple channels");
  return quantities;
}

// The file's quantities: its kind's, and for a multiple_transfer table the light's shape, all
// five or none (a set baked before the shape existed evaluates its orders isotropically), and
// with the shape order 1's Mie light, all six or none (without them the Mie peak is in the
// shape, as baked before it was kept apart).
std::vector<std::string> check_sun_angle_channels(const LutFileInfo& info, SunAngleTableKind kind, const std::string& path) {
  const std::string kind_name = table_kind_name(kind);
  std::set<std::string> left(info.channels.begin(), info.channels.end());
  std::vector<std::string> missing;
  for (const std::string& c : rgb_channels(kind_name))
    if (!left.erase(c)) missing.push_back(c);
  if (!missing.empty()) fail(path, "missing channel " + join(missing));
  const bool shape_channels =
      std::any_of(left.begin(), left.end(), [](const std::string& c) { return c.rfind("transfer_", 0) == 0; });
  if (kind == SunAngleTableKind::multiple_transfer && shape_channels) {
    for (const std::string& c : quantity_channels(sun_angle_quantities(kind, true)))
      if (c.rfind(kind_name + ".", 0) != 0 && !left.erase(c)) missing.push_back(c);
    if (!missing.empty()) fail(path, "holds part of the light's shape: missing channel " + join(missing));
    if (left.empty()) return sun_angle_quantities(kind, true);
    const std::vector<std::string> with_peak = sun_angle_quantities(kind, true, true);
    for (size_t q = kTransferQuantities; q < with_peak.size(); ++q)
      for (const std::string& c : rgb_channels(with_peak[q]))
        if (!left.erase(c)) missing.push_back(c);
    if (missing.size() < 3 * kTransferQuantities && !missing.empty())
      fail(path, "holds part of the Mie peak: missing channel " + join(missing));
    if (missing.empty() && left.empty()) return with_peak;
  }
  if (!left.empty())
    fail(path, "unexpected channel " + join(std::vector<std::string>(left.begin(), left.end())) + " (a " + kind_name +
                   " table holds " + kind_name + ".R/.G/.B" +
                   (kind == SunAngleTableKind::multiple_transfer ? ", and optionally transfer_up, transfer_sunward, "
                                                                  "transfer_zz, transfer_hh and transfer_zh .R/.G/.B, "
                                                                  "and with them the same six of transfer_mie)"
                                                                : ")"));
  return sun_angle_quantities(kind, false);
}

// Runs `body`, turning OpenEXR's exceptions into Error naming the file.
template <typename F>
auto reading(const std::string& path, F&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "cannot read (truncated or corrupted): " + describe_exception(e));
  }
}

// ------------------------------------------------------------------------------ the manifest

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

json read_manifest_json(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "not found (not a folder written by atmolut bake?)");
  if (!fs::is_regular_file(st)) fail(path, "is not a file");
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
      if (!mode.is_string()) fail(m.path, "\"" + where + "mode\" must be a string");
      if (!orders.is_number_integer() || orders.get<long long>() < 0 || orders.get<long long>() > 1000000)
        fail(m.path, "\"" + where + "orders\" must be an integer >= 0");
      record.multiple_scattering = mode.get<std::string>();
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

ScatteringLut read_4d_exr(const std::string& path, const AtmosphereParams& params, const std::string& kind);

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
  return LutSet(m.params, std::move(lut), std::move(tables));
}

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

// ------------------------------------------------------------------------------ describing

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

std::string describe_folder(const fs::path& dir) {
  const std::string path = (dir / kManifestFile).string();
  const json j = read_manifest_json(path);
  std::ostringstream s;
  s << dir.string() << ": atmolut LUT set (" << kManifestFile << ")\n";
  const auto str = [](const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
  const auto num = [](const json& o, const char* key) {
    return o.is_object() && o.contains(key) && o[key].is_number() ? format_double(o[key].get<double>())
                                                                  : std::string("?");
  };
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
  if (!j.contains("luts") || !j["luts"].is_array()) {
    s << "  luts: (missing)\n";
    return s.str();
  }
  for (const json& l : j["luts"]) {
    if (!l.is_object()) continue;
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
  return s.str();
}

}  // namespace

std::string params_hash_hex(const AtmosphereParams& params) { return hex16(params_hash(params)); }

void set_file_threads(int workers) {
  if (workers < 0) throw Error("set_file_threads: " + std::to_string(workers) + " worker threads (0 or more)");
  Imf::setGlobalThreadCount(workers);
}

void write_optical_depth_exr(const OpticalDepthLut& lut, const AtmosphereParams& params, const std::string& path) {
  check_lut_matches(lut, params, path);
  try {
    StagedFile staged{fs::path(path)};
    staged.check_target();
    write_exr_to(staged.tmp(), lut, params);
    staged.commit();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "cannot write: " + describe_exception(e));
  }
}

LutFileInfo read_lut_file_info(const std::string& path) {
  const std::unique_ptr<Imf::InputFile> in = open_exr(path);
  try {
    return info_from_header(in->header(), path);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "cannot read the header (truncated or corrupted): " + describe_exception(e));
  }
}

OpticalDepthLut read_optical_depth_exr(const std::string& path, const AtmosphereParams& params) {
  const std::unique_ptr<Imf::InputFile> in = open_exr(path);
  return reading(path, [&] {
    const LutFileInfo info = info_from_header(in->header(), path);
    check_version_and_kind(info, kKindOpticalDepth, path);
    const int width = params.luts.transmittance_mu, height = params.luts.transmittance_r;
    if (info.width != width || info.height != height)
      fail(path, "dimensions " + std::to_string(info.width) + " x " + std::to_string(info.height) +
                     " (mu x r), but the parameters ask for " + std::to_string(width) + " x " +
                     std::to_string(height));
    const std::vector<ComponentId> ids = params.modelled_components();
    std::vector<std::string> expected = channel_names(ids), actual = info.channels;
    std::sort(expected.begin(), expected.end());
    std::sort(actual.begin(), actual.end());
    if (expected != actual)
      fail(path, "channels {" + join(info.channels) + "}, but the parameters model {" + join(channel_names(ids)) +
                     "}");
    // Always float32, whatever params.luts.format says.
    for (auto it = in->header().channels().begin(); it != in->header().channels().end(); ++it)
      if (it.channel().type != Imf::FLOAT) fail(path, std::string("channel ") + it.name() + " is not float32");
    check_hash(info, params, path);

    const size_t nc = ids.size();
    std::vector<float> texels = read_pixels(*in, path, channel_names(ids));
    for (size_t i = 0; i < texels.size(); ++i) {
      const float v = texels[i];
      if (!std::isfinite(v) || v < 0.0f) {
        const size_t texel = i / nc;
        fail(path, "corrupted: " + channel_name(ids[i % nc]) + " at (mu " + std::to_string(texel % size_t(width)) +
                       ", r " + std::to_string(texel / size_t(width)) + ") is " + format_double(double(v)) +
                       ", not a finite column density >= 0");
      }
    }
    return OpticalDepthLut(params.bottom_radius, params.top_radius, width, height, ids, std::move(texels));
  });
}

void write_scattering_exr(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path) {
  check_scattering_matches(lut, params, path);
  PreparedTable t;
  prepare_scattering(t, lut, params);
  write_prepared(t, params, path);
}

namespace {

ScatteringLut read_4d_exr(const std::string& path, const AtmosphereParams& params, const std::string& kind) {
  const std::unique_ptr<Imf::InputFile> in = open_exr(path);
  return reading(path, [&] {
    const LutFileInfo info = info_from_header(in->header(), path);
    check_version_and_kind(info, kind, path);
    const Axes axes = checked_axes(info, path);
    const ScatteringSizes sizes{axes[0].second, axes[1].second, axes[2].second, axes[3].second};
    if (std::int64_t(sizes.nu) * sizes.mu_s != info.width || std::int64_t(sizes.r) * sizes.mu != info.height)
      fail(path, "axes " + info.axes + " do not match the image size " + std::to_string(info.width) + " x " +
                     std::to_string(info.height) + " (width nu * mu_s, height r * mu)");
    ScatteringDomain domain;
    domain.bottom_radius = required_value(info, "bottom_radius", path);
    domain.top_radius = required_value(info, "top_radius", path);
    domain.r_min = required_value(info, "r_min", path);
    domain.r_max = required_value(info, "r_max", path);
    domain.mu_s_min = required_value(info, "mu_s_min", path);
    const Axes want = scattering_axes(expected_scattering_sizes(params, domain.r_min == domain.r_max, kind));
    if (axes != want) fail(path, "axes " + info.axes + ", but the parameters ask for " + axes_text(want));
    const std::vector<ScatteringQuantity> quantities = quantities_from_channels(info, path);
    if (kind == kKindMultiple)
      if (const auto q = not_an_order(quantities))
        fail(path, std::string("channel ") + quantity_name(*q) + ".R in a multiple table (it holds multiple and multiple_mie)");
    const std::vector<std::string> names = quantity_names(quantities);
    check_pixel_type(in->header(), params.luts.format, path);
    check_hash(info, params, path);
    check_radii(domain.bottom_radius, domain.top_radius, params, path, "baked");
    const std::vector<double> scales = read_scales(info, names, params.luts.format, path);

    std::vector<float> texels = read_pixels(*in, path, quantity_channels(names));
    const size_t width = size_t(info.width);
    unscale_and_check(texels, names, scales, params.luts.format == StorageFormat::float16, path, [&](size_t t) {
      const size_t x = t % width, y = t / width;
      return "nu " + std::to_string(x / size_t(sizes.mu_s)) + ", mu_s " + std::to_string(x % size_t(sizes.mu_s)) +
             ", mu " + std::to_string(y % size_t(sizes.mu)) + ", r " + std::to_string(y / size_t(sizes.mu));
    });
    try {
      return ScatteringLut(domain, sizes, quantities, std::move(texels));
    } catch (const Error& e) {
      fail(path, e.what());
    }
  });
}

}  // namespace

ScatteringLut read_scattering_exr(const std::string& path, const AtmosphereParams& params) {
  return read_4d_exr(path, params, kKindScattering);
}

void write_multiple_exr(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path) {
  check_scattering_matches(lut, params, path, kKindMultiple);
  PreparedTable t;
  prepare_scattering(t, lut, params, kKindMultiple);
  write_prepared(t, params, path);
}

ScatteringLut read_multiple_exr(const std::string& path, const AtmosphereParams& params) {
  return read_4d_exr(path, params, kKindMultiple);
}

void write_sun_angle_exr(const SunAngleTable& table, const AtmosphereParams& params, const std::string& path) {
  check_sun_angle_matches(table, params, path);
  PreparedTable t;
  prepare_sun_angle(t, table, params);
  write_prepared(t, params, path);
}

SunAngleTable read_sun_angle_exr(const std::string& path, const AtmosphereParams& params, SunAngleTableKind kind) {
  const std::unique_ptr<Imf::InputFile> in = open_exr(path);
  return reading(path, [&] {
    const std::string kind_name = table_kind_name(kind);
    const LutFileInfo info = info_from_header(in->header(), path);
    check_version_and_kind(info, kind_name, path);
    const Axes axes = checked_axes(info, path);
    if (axes[0].second != info.width || axes[1].second != info.height)
      fail(path, "axes " + info.axes + " do not match the image size " + std::to_string(info.width) + " x " +
                     std::to_string(info.height) + " (width mu_s, height r)");
    if (kind == SunAngleTableKind::sky_irradiance) {
      const Axes want = sun_angle_axes(params.luts.irradiance_mu_s, params.luts.irradiance_r);
      if (axes != want) fail(path, "axes " + info.axes + ", but the parameters ask for " + axes_text(want));
    }
    const std::vector<std::string> names = check_sun_angle_channels(info, kind, path);
    check_pixel_type(in->header(), params.luts.format, path);
    check_hash(info, params, path);
    const double bottom_radius = required_value(info, "bottom_radius", path);
    const double top_radius = required_value(info, "top_radius", path);
    const double mu_s_min = required_value(info, "mu_s_min", path);
    check_radii(bottom_radius, top_radius, params, path, "baked");
    const std::vector<double> scales = read_scales(info, names, params.luts.format, path);

    std::vector<float> texels = read_pixels(*in, path, quantity_channels(names));
    const size_t width = size_t(info.width);
    unscale_and_check(texels, names, scales, params.luts.format == StorageFormat::float16, path, [&](size_t t) {
      return "mu_s " + std::to_string(t % width) + ", r " + std::to_string(t / width);
    });
    try {
      return SunAngleTable(kind, bottom_radius, top_radius, mu_s_min, info.width, info.height, std::move(texels),
                           int(names.size()));
    } catch (const Error& e) {
      fail(path, e.what());
    }
  });
}

void write_lut_set(const LutSet& luts, const std::string& dir, const BakeReport& report) {
  const AtmosphereParams& params = luts.params();
  const OpticalDepthLut& lut = luts.optical_depth();
  const BakeRecord& record = luts.record();
  const fs::path folder(dir);
  const fs::path exr_path = folder / kOpticalDepthFile;
  check_lut_matches(lut, params, exr_path.string());

  // The in-scatter tables, checked and prepared (float16: scaled and rounded) before anything
  // is written. unique_ptr: an image points into its table, which must not move.
  std::vector<std::unique_ptr<PreparedTable>> tables;
  if (luts.scattering()) {
    check_scattering_matches(*luts.scattering(), params, (folder / kScatteringFile).string());
    tables.push_back(std::make_unique<PreparedTable>());
    prepare_scattering(*tables.back(), *luts.scattering(), params);
  }
  if (luts.multiple()) {
    check_scattering_matches(*luts.multiple(), params, (folder / kMultipleFile).string(), kKindMultiple);
    tables.push_back(std::make_unique<PreparedTable>());
    prepare_scattering(*tables.back(), *luts.multiple(), params, kKindMultiple);
  }
  const std::pair<const std::optional<SunAngleTable>*, SunAngleTableKind> sun_tables[] = {
      {&luts.irradiance(), SunAngleTableKind::sky_irradiance},
      {&luts.multiple_transfer(), SunAngleTableKind::multiple_transfer}};
  for (const auto& [table, kind] : sun_tables) {
    if (!*table) continue;
    const std::string path = (folder / table_file(kind)).string();
    if ((*table)->kind() != kind)
      fail(path, std::string("refusing to write a \"") + table_kind_name((*table)->kind()) + "\" table as the \"" +
                     table_kind_name(kind) + "\" table of the set");
    check_sun_angle_matches(**table, params, path);
    tables.push_back(std::make_unique<PreparedTable>());
    prepare_sun_angle(*tables.back(), **table, params);
  }

  try {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) fail(dir, "cannot create the folder" + (ec ? ": " + ec.message() : ""));
    // Everything is written under temporary names first and renamed only when all of it is
    // whole, the manifest last: a failure before the renames leaves an older set untouched.
    StagedFile exr{exr_path};
    std::vector<std::unique_ptr<StagedFile>> staged;
    for (const auto& t : tables) staged.push_back(std::make_unique<StagedFile>(folder / t->file));
    StagedFile man{folder / kManifestFile};
    exr.check_target();
    for (const auto& s : staged) s->check_target();
    man.check_target();
    write_exr_to(exr.tmp(), lut, params);
    for (size_t i = 0; i < tables.size(); ++i) write_image_to(staged[i]->tmp(), tables[i]->image, params);

    // ---- the manifest
    const double od_seconds =
        report.optical_depth_bake_seconds > 0.0 ? report.optical_depth_bake_seconds : record.optical_depth_seconds;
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
        {"bytes_on_disk", std::uint64_t(fs::file_size(exr.tmp()))},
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
    json entries = json::array({od_entry});
    json lut_sizes = {{"optical_depth", od_entry["axes"]}};
    for (size_t i = 0; i < tables.size(); ++i) {
      const PreparedTable& t = *tables[i];
      const std::uintmax_t disk = fs::file_size(staged[i]->tmp());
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
      lut_sizes[t.image.kind] = entry["axes"];
      entries.push_back(entry);
    }
    json components = json::array();
    for (ComponentId id : params.modelled_components()) components.push_back(component_name(id));
    json modelled = {
        {"components", components},
        {"multiple_scattering", {{"mode", record.multiple_scattering}, {"orders", record.orders}}},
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
    const json manifest = {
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
    write_text_to(man.tmp(), manifest.dump(2) + "\n");

    exr.commit();
    for (const auto& s : staged) s->commit();
    man.commit();
    // Tables of an earlier bake that this set lacks: the manifest no longer lists them.
    for (const char* name : {kScatteringFile, kMultipleFile, kIrradianceFile, kMultipleTransferFile}) {
      if (std::any_of(tables.begin(), tables.end(), [&](const auto& t) { return t->file == name; })) continue;
      const fs::path stale = folder / name;
      if (fs::is_regular_file(fs::symlink_status(stale, ec))) fs::remove(stale, ec);
    }
    sync_path(folder, false);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(dir, "cannot write the LUT set: " + describe_exception(e));
  }
}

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

std::string describe_baked(const std::string& file_or_dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(file_or_dir, ec);
  if (!fs::exists(st)) fail(file_or_dir, "not found");
  if (fs::is_directory(st)) return describe_folder(fs::path(file_or_dir));
  const LutFileInfo info = read_lut_file_info(file_or_dir);
  return file_or_dir + ": atmolut EXR file\n" + describe_header(info, "  ");
}

}  // namespace atmolut
