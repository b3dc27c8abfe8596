#pragma once
// What the sources of atmolut::exr share (not installed): the names and axes of the files
// (exr_format.cpp), writing the tables (exr_table_write.cpp), reading them
// (exr_table_read.cpp), the manifest (exr_manifest.cpp) and staging under temporary names
// (exr_staging.cpp). `atmolut info` (exr_info.cpp) reads through these too.
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <half.h>
#include <nlohmann/json_fwd.hpp>

#include "atmolut/exr.h"

namespace atmolut::exr_detail {

namespace fs = std::filesystem;
using nlohmann::json;

// Header attributes of every atmolut EXR file; the others are doubles "atmolut.<name>".
inline constexpr const char* kAttrVersion = "atmolut.format_version";
inline constexpr const char* kAttrKind = "atmolut.kind";
inline constexpr const char* kAttrAxes = "atmolut.axes";
inline constexpr const char* kAttrHash = "atmolut.params_hash";
inline constexpr const char* kAttrPrefix = "atmolut.";

// The kinds of table (header attribute atmolut.kind, the manifest's "kind").
inline constexpr const char* kKindOpticalDepth = "optical_depth";
inline constexpr const char* kKindScattering = "scattering";
inline constexpr const char* kKindMultiple = "multiple";  // exact sets: orders >= 2, the scattering layout
inline constexpr const char* kKindIrradiance = "irradiance";
inline constexpr const char* kKindMultipleTransfer = "multiple_transfer";

// ------------------------------------------------------------------------------ exr_format.cpp

[[noreturn]] void fail(const std::string& path, const std::string& what);
std::string describe_exception(const std::exception& e);
std::string join(const std::vector<std::string>& items, const char* sep = ", ");
std::string format_double(double v);
const char* format_name(StorageFormat f);

std::string channel_name(ComponentId id);  // "<component>.column"
std::vector<std::string> channel_names(const std::vector<ComponentId>& ids);

// The axes of each kind, in the order of the header's atmolut.axes (the width axes first).
const std::vector<std::string>& axis_names(const std::string& kind);
using Axes = std::vector<std::pair<std::string, int>>;
// "nu=8,mu_s=32,mu=128,r=32".
std::string axes_text(const Axes& axes);
// Parses axes_text's form; nullopt unless it is exactly `names` with positive sizes, in order.
std::optional<Axes> parse_axes(const std::string& text, const std::vector<std::string>& names);
Axes scattering_axes(const ScatteringSizes& s);
Axes sun_angle_axes(int mu_s_texels, int r_texels);

std::vector<std::string> rgb_channels(const std::string& quantity);
std::vector<std::string> quantity_channels(const std::vector<std::string>& quantities);
std::vector<std::string> quantity_names(const std::vector<ScatteringQuantity>& quantities);
// A 2D table's quantities, in texel order: its kind's, then a transfer table's shape.
// With the Mie peak, that light's six after them.
std::vector<std::string> sun_angle_quantities(SunAngleTableKind kind, bool with_shape, bool with_peak = false);
std::vector<std::string> sun_angle_quantities(const SunAngleTable& table);
const char* table_file(SunAngleTableKind kind);  // its name inside a baked folder

// `what` begins the message: "baked" or "refusing to write a ... table".
void check_radii(double bottom_radius, double top_radius, const AtmosphereParams& params, const std::string& path,
                 const std::string& what);
// The quantity of `quantities` that a multiple table (orders >= 2 only) cannot hold, if any.
std::optional<ScatteringQuantity> not_an_order(const std::vector<ScatteringQuantity>& quantities);
// The sizes the parameters ask for of a 4D table of `kind` ("scattering" or "multiple"); r is 1
// for a table of one altitude.
ScatteringSizes expected_scattering_sizes(const AtmosphereParams& params, bool one_altitude, const std::string& kind);

// ------------------------------------------------------------------------------ exr_table_write.cpp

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

// An in-scatter table ready to write: its image, and for float16 the scaled, rounded values.
struct PreparedTable {
  std::string file;  // name inside a baked folder
  std::vector<std::string> quantities;
  std::vector<double> scales;         // float16 only, one per quantity
  std::vector<Imath::half> stored;    // float16 only: value * scale of its quantity, as a half
  ExrImage image;
  size_t value_count = 0;
};
// unique_ptr: an image points into its table, which must not move.
using PreparedTables = std::vector<std::unique_ptr<PreparedTable>>;

// Writes the EXR to `file` (no renaming).
void write_image_to(const fs::path& file, const ExrImage& image, const AtmosphereParams& params);
void write_exr_to(const fs::path& file, const OpticalDepthLut& lut, const AtmosphereParams& params);
// Throw unless the table is what the parameters ask for and holds only values >= 0.
void check_lut_matches(const OpticalDepthLut& lut, const AtmosphereParams& params, const std::string& path);
void check_scattering_matches(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path,
                              const std::string& kind = kKindScattering);
void check_sun_angle_matches(const SunAngleTable& t, const AtmosphereParams& params, const std::string& path);
// `t` must stay where it is while its image is in use (image.values may point into it).
void prepare_scattering(PreparedTable& t, const ScatteringLut& lut, const AtmosphereParams& params,
                        const std::string& kind = kKindScattering);
void prepare_sun_angle(PreparedTable& t, const SunAngleTable& table, const AtmosphereParams& params);

// ------------------------------------------------------------------------------ exr_table_read.cpp

// read_scattering_exr and read_multiple_exr: a 4D table of `kind`.
ScatteringLut read_4d_exr(const std::string& path, const AtmosphereParams& params, const std::string& kind);

// ------------------------------------------------------------------------------ exr_manifest.cpp

// The manifest's JSON, checked to be an object; errors name `path`.
json read_manifest_json(const std::string& path);
// manifest.json's text for `luts`: the files are written already, the optical-depth table's of
// `od_disk_bytes`, those of `tables` of `table_disk_bytes` (in the same order).
std::string manifest_text(const LutSet& luts, const BakeReport& report, const PreparedTables& tables,
                          std::uintmax_t od_disk_bytes, const std::vector<std::uintmax_t>& table_disk_bytes);

// ------------------------------------------------------------------------------ exr_staging.cpp

// A file written under a temporary name and renamed onto its final one by commit(); removed
// if never committed.
class StagedFile {
 public:
  explicit StagedFile(fs::path final_path);
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile();
  const fs::path& tmp() const { return tmp_; }
  const fs::path& final_path() const { return final_; }

  // Throws unless a rename onto the final name can work (it is not a folder, say).
  void check_target() const;
  void commit();

 private:
  fs::path final_, tmp_;
  bool committed_ = false;
};

// Writes one file through a StagedFile: `write` fills the temporary name, which then replaces
// `path`. Errors other than atmolut::Error become "cannot write".
void write_staged(const std::string& path, const std::function<void(const fs::path& tmp)>& write);

}  // namespace atmolut::exr_detail
