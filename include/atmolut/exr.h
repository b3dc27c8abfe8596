#pragma once
// Baked files (target atmolut::exr): one OpenEXR file per LUT plus DIR/manifest.json, as
// docs/file-format.md lays them out. The optical-depth table is always float32; the
// in-scatter tables are float32 or float16 as params.luts.format says. A float16 file stores
// each quantity multiplied by a power of two (header attribute atmolut.scale.<quantity>, also in
// the manifest) that keeps it in the half range; loading divides it out again, and gives back
// exactly the table that detail::round_quantities_to_half (lib/half_float.h) makes in memory.
// Float16 files are ZIP-compressed; float32 files are stored raw: ZIP barely shrinks float32
// texels and slows the write (docs/file-format.md section 5).
// Every write goes to a temporary name in the same folder and is renamed when whole, so an
// interrupted bake never leaves a file that loads and never harms an older good one. Loading
// checks the kind, dimensions, format version and parameter hash and throws atmolut::Error
// naming the file and what is wrong.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "atmolut/lut_set.h"

namespace atmolut {

// 2: the sun-angle tables' mu_s axis affine in mu_s / (1 + |mu_s|) (1: affine in mu_s).
inline constexpr int kFileFormatVersion = 2;

// The search that sized the tables to an error budget (bake_to_error_budget, size_search.h),
// recorded in the manifest's "size_search"; max_error 0: the sizes were given, no search.
struct SizeSearchReport {
  double max_error = 0.0;
  double radiance_p99 = 0.0;        // single-scattering radiance p99 of the set on the search's probes
  double radiance_p99_worst_part = 0.0;  // the search's measure, <= max_error (search_measure, size_search.h)
  int probe_views = 0;
  int bakes = 0;              // every bake of the search, the final one included
  double seconds = 0.0;       // the search's wall time, the final bake included
  std::uint64_t bytes = 0, default_bytes = 0;  // lut_set_bytes at the chosen and the given sizes
};

// What a bake measured, recorded in the manifest.
struct BakeReport {
  double optical_depth_bake_seconds = 0.0;
  // Transmittance error of the optical-depth LUT against the reference (docs/accuracy.md measures),
  // over `error_rays` rays; negative when not measured.
  double transmittance_error_p50 = -1.0, transmittance_error_p99 = -1.0, transmittance_error_max = -1.0;
  int error_rays = 0;
  SizeSearchReport size_search;
};

// The header of one atmolut EXR file, read without its pixels.
struct LutFileInfo {
  std::string path;
  int format_version = 0;
  std::string kind;                   // "optical_depth", "scattering", "multiple", "irradiance", "multiple_transfer"
  std::string axes;                   // e.g. "mu=256,r=256", "nu=8,mu_s=32,mu=128,r=32"
  std::string params_hash;            // 16 hex digits
  int width = 0, height = 0;
  std::vector<std::string> channels;  // e.g. "rayleigh.column", "mie.R"
  std::string format;                 // pixel type of the channels: "float32", "float16" or "mixed"
  // The header's double attributes "atmolut.<name>" by name: the domain ("r_min", "r_max",
  // "mu_s_min", "bottom_radius", "top_radius") and the float16 scales ("scale.<quantity>").
  std::map<std::string, double> values;
};

// File names inside a baked folder.
inline constexpr const char* kOpticalDepthFile = "optical_depth.exr";
inline constexpr const char* kScatteringFile = "scattering.exr";
inline constexpr const char* kMultipleFile = "multiple.exr";  // exact sets: orders >= 2 (multiple_table_sizes)
inline constexpr const char* kIrradianceFile = "irradiance.exr";
inline constexpr const char* kMultipleTransferFile = "multiple_transfer.exr";
inline constexpr const char* kManifestFile = "manifest.json";

// Writes one optical-depth EXR (float32, one channel "<component>.column" per modelled
// component, width = mu texels, height = r texels, scanline 0 = r texel 0) with the header
// attributes atmolut.format_version, atmolut.kind, atmolut.axes, atmolut.params_hash.
void write_optical_depth_exr(const OpticalDepthLut& lut, const AtmosphereParams& params, const std::string& path);
// Reads it back and checks it against `params` (kind, version, sizes, channels, hash).
OpticalDepthLut read_optical_depth_exr(const std::string& path, const AtmosphereParams& params);
LutFileInfo read_lut_file_info(const std::string& path);

// Writes one 4D scattering EXR (kind "scattering", axes "nu=..,mu_s=..,mu=..,r=..", width =
// nu * mu_s, height = r * mu, x = nu_i * N_mu_s + mu_s_i, y = r_i * N_mu + mu_i; channels
// "<quantity>.R/G/B" per held quantity; the domain as double attributes atmolut.bottom_radius,
// atmolut.top_radius, atmolut.r_min, atmolut.r_max, atmolut.mu_s_min). Refuses a table whose
// sizes or radii differ from `params` (r is 1 for a table of one altitude) or holds a value that
// is not finite and >= 0.
void write_scattering_exr(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path);
// Reads it back and checks it against `params` (kind, version, axes, channels, pixel type, hash,
// radii). The quantities are those the file holds; r must be params.luts.scattering_r, or 1 when
// the file's domain is one altitude.
ScatteringLut read_scattering_exr(const std::string& path, const AtmosphereParams& params);
// An exact set's multiple-scattering table (kind "multiple"): the scattering table's layout and
// parametrization, quantities multiple and multiple_mie, sizes multiple_table_sizes(params).
void write_multiple_exr(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path);
ScatteringLut read_multiple_exr(const std::string& path, const AtmosphereParams& params);

// Writes one 2D table over (r, mu_s) (kind "irradiance" or "multiple_transfer" as table.kind()
// says; axes "mu_s=..,r=..", width = mu_s texels, height = r texels; channels "<kind>.R/G/B";
// double attributes atmolut.bottom_radius, atmolut.top_radius, atmolut.mu_s_min). An irradiance
// table must have params.luts.irradiance_{mu_s,r} texels.
void write_sun_angle_exr(const SunAngleTable& table, const AtmosphereParams& params, const std::string& path);
// Reads it back and checks it against `params` and `kind`. Irradiance sizes must be
// params.luts.irradiance_{mu_s,r}; a multiple_transfer table's come from its file (the
// parameters have no size for it; load_lut_set checks them against the manifest).
SunAngleTable read_sun_angle_exr(const std::string& path, const AtmosphereParams& params, SunAngleTableKind kind);

// Checks, before any bake, that write_lut_set could write into `dir`: it is a writable folder,
// or it can be created (its nearest existing ancestor is a writable folder). Throws Error
// naming the path and what is wrong.
void check_lut_set_folder(const std::string& dir);
// An exclusive lock on a set's folder (flock on the folder itself: the kernel releases it when
// the process dies) for a bake that will write it: a second bake into the same folder fails at
// once with Error instead of both writing. Creates the folder if missing. POSIX only (a no-op
// elsewhere).
class LutSetFolderLock {
 public:
  explicit LutSetFolderLock(const std::string& dir);
  ~LutSetFolderLock();
  LutSetFolderLock(const LutSetFolderLock&) = delete;
  LutSetFolderLock& operator=(const LutSetFolderLock&) = delete;

 private:
  int fd_ = -1;
};

// Writes every LUT of the set and manifest.json into `dir` (created if missing). Table files of
// earlier bakes that this set does not hold are removed once the new manifest is in place.
void write_lut_set(const LutSet& luts, const std::string& dir, const BakeReport& report = {});
// Loads a folder written by write_lut_set; the parameters come from its manifest, the in-scatter
// tables (those it lists) and the BakeRecord too. Each table file is checked against the
// parameters and against its manifest entry (kind, axes, channels, format, domain).
LutSet load_lut_set(const std::string& dir);
// The same, and throws unless the folder was baked for exactly `expected`.
LutSet load_lut_set(const std::string& dir, const AtmosphereParams& expected);

// Worker threads that compress and decompress the files' blocks while the calling thread does
// the file I/O; 0 (OpenEXR's default) does all of it on the calling thread. OpenEXR keeps one
// pool for the whole process, so this sets it for every OpenEXR user there. Throws for < 0.
void set_file_threads(int workers);

// Hex form of params_hash, as stored in headers and the manifest.
std::string params_hash_hex(const AtmosphereParams& params);

// A human-readable description of a baked folder or one EXR file (`atmolut info`).
std::string describe_baked(const std::string& file_or_dir);

}  // namespace atmolut
