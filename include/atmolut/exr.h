#pragma once
// Baked files (target atmolut::exr): one OpenEXR file per LUT plus DIR/manifest.json, as
// design.md ("Baked files") lays them out. Every write goes to a temporary name in the same
// folder and is renamed when whole, so an interrupted bake never leaves a file that loads and
// never harms an older good one. Loading checks the kind, dimensions, format version and
// parameter hash and throws atmolut::Error naming the file and what is wrong.
#include <cstdint>
#include <string>
#include <vector>

#include "atmolut/lut_set.h"

namespace atmolut {

inline constexpr int kFileFormatVersion = 1;

// What a bake measured, recorded in the manifest.
struct BakeReport {
  double optical_depth_bake_seconds = 0.0;
  // Transmittance error of the optical-depth LUT against the reference (design.md measures),
  // over `error_rays` rays; negative when not measured.
  double transmittance_error_p50 = -1.0, transmittance_error_p99 = -1.0, transmittance_error_max = -1.0;
  int error_rays = 0;
};

// The header of one atmolut EXR file, read without its pixels.
struct LutFileInfo {
  std::string path;
  int format_version = 0;
  std::string kind;                   // "optical_depth"
  std::string axes;                   // e.g. "mu=256,r=256"
  std::string params_hash;            // 16 hex digits
  int width = 0, height = 0;
  std::vector<std::string> channels;  // e.g. "rayleigh.column"
};

// File names inside a baked folder.
inline constexpr const char* kOpticalDepthFile = "optical_depth.exr";
inline constexpr const char* kManifestFile = "manifest.json";

// Writes one optical-depth EXR (float32, one channel "<component>.column" per modelled
// component, width = mu texels, height = r texels, scanline 0 = r texel 0) with the header
// attributes atmolut.format_version, atmolut.kind, atmolut.axes, atmolut.params_hash.
void write_optical_depth_exr(const OpticalDepthLut& lut, const AtmosphereParams& params, const std::string& path);
// Reads it back and checks it against `params` (kind, version, sizes, channels, hash).
OpticalDepthLut read_optical_depth_exr(const std::string& path, const AtmosphereParams& params);
LutFileInfo read_lut_file_info(const std::string& path);

// Writes every LUT of the set and manifest.json into `dir` (created if missing).
void write_lut_set(const LutSet& luts, const std::string& dir, const BakeReport& report = {});
// Loads a folder written by write_lut_set; the parameters come from its manifest.
LutSet load_lut_set(const std::string& dir);
// The same, and throws unless the folder was baked for exactly `expected`.
LutSet load_lut_set(const std::string& dir, const AtmosphereParams& expected);

// Hex form of params_hash, as stored in headers and the manifest.
std::string params_hash_hex(const AtmosphereParams& params);

// A human-readable description of a baked folder or one EXR file (`atmolut info`).
std::string describe_baked(const std::string& file_or_dir);

}  // namespace atmolut
