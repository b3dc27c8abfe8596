// Baked files (atmolut::exr): round trips, the manifest, and every way loading must refuse a file
// (the in-scatter tables' are in test_in_scatter_exr.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <nlohmann/json.hpp>

#include "atmolut/error.h"
#include "atmolut/exr.h"
#include "atmolut/lut_set.h"
#include "atmolut/params.h"
#include "test_exr.h"

namespace atmolut {
namespace {

using namespace test;

const LutSet& seed_set() {
  static const LutSet set = optical_depth_set(small_params("seed"));
  return set;
}
const LutSet& other_set() {
  static const LutSet set = optical_depth_set(other_params());
  return set;
}

// An EXR written with OpenEXR directly, header attributes and values chosen by the test.
struct RawExr {
  int width = 32, height = 16;
  std::vector<std::string> channels{"mie.column", "ozone.column", "rayleigh.column"};
  std::optional<int> version = kFileFormatVersion;
  std::optional<std::string> kind = std::string("optical_depth");
  std::optional<std::string> axes = std::string("mu=32,r=16");
  std::optional<std::string> hash;
  std::function<float(int x, int y, int c)> value = [](int x, int y, int c) {
    return 1000.0f + float(x) + 100.0f * float(y) + 10000.0f * float(c);
  };

  void write(const fs::path& path) const {
    Imf::Header header(width, height);
    for (const std::string& c : channels) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    if (version) header.insert("atmolut.format_version", Imf::IntAttribute(*version));
    if (kind) header.insert("atmolut.kind", Imf::StringAttribute(*kind));
    if (axes) header.insert("atmolut.axes", Imf::StringAttribute(*axes));
    if (hash) header.insert("atmolut.params_hash", Imf::StringAttribute(*hash));
    std::vector<std::vector<float>> planes(channels.size(), std::vector<float>(size_t(width) * height));
    for (size_t c = 0; c < channels.size(); ++c)
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) planes[c][size_t(y) * width + x] = value(x, y, int(c));
    Imf::OutputFile out(path.string().c_str(), header);
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < channels.size(); ++c)
      fb.insert(channels[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes[c].data()), sizeof(float),
                                        sizeof(float) * size_t(width)));
    out.setFrameBuffer(fb);
    out.writePixels(height);
  }
};


// ------------------------------------------------------------------------------ round trips

TEST_F(ExrTest, RoundTripIsBitExact) {
  const fs::path d = dir_ / "earth";
  BakeReport report;
  report.optical_depth_bake_seconds = 0.25;
  report.transmittance_error_p50 = 1e-6;
  report.transmittance_error_p99 = 1e-5;
  report.transmittance_error_max = 1e-4;
  report.error_rays = 1000;
  write_lut_set(earth_set(), d.string(), report);
  EXPECT_TRUE(fs::is_regular_file(d / kOpticalDepthFile));
  EXPECT_TRUE(fs::is_regular_file(d / kManifestFile));
  EXPECT_TRUE(temporaries_in(d).empty());

  const LutSet loaded = load_lut_set(d.string());
  expect_same_set(earth_set(), loaded);
  EXPECT_EQ(loaded.optical_depth().channels().size(), 3u);
  const LutSet loaded2 = load_lut_set(d.string(), small_params("earth"));
  expect_same_set(earth_set(), loaded2);
  // The loaded set evaluates exactly as the baked one.
  const double r = 6361e3, mu = 0.3;
  EXPECT_EQ(loaded.transmittance_to_top(r, mu), earth_set().transmittance_to_top(r, mu));
}

TEST_F(ExrTest, RoundTripSeedPresetOneChannel) {
  const fs::path d = dir_ / "seed";
  write_lut_set(seed_set(), d.string());
  const LutSet loaded = load_lut_set(d.string());
  expect_same_set(seed_set(), loaded);
  EXPECT_EQ(loaded.optical_depth().channels().size(), seed_set().optical_depth().channels().size());
  const LutFileInfo info = read_lut_file_info((d / kOpticalDepthFile).string());
  EXPECT_EQ(info.channels.size(), seed_set().params().modelled_components().size());
}

TEST_F(ExrTest, SingleFileRoundTrip) {
  const fs::path f = dir_ / "od.exr";
  write_optical_depth_exr(earth_set().optical_depth(), earth_set().params(), f.string());
  const OpticalDepthLut lut = read_optical_depth_exr(f.string(), earth_set().params());
  EXPECT_TRUE(same_bits(lut.texels(), earth_set().optical_depth().texels()));
  EXPECT_EQ(lut.channels(), earth_set().optical_depth().channels());
  EXPECT_TRUE(temporaries_in(dir_).empty());
}

TEST_F(ExrTest, RewritingAFolderReplacesTheSet) {
  const fs::path d = good_set();
  write_lut_set(other_set(), d.string());
  expect_same_set(other_set(), load_lut_set(d.string()));
  EXPECT_TRUE(temporaries_in(d).empty());
}

TEST_F(ExrTest, WriteCreatesNestedFolders) {
  const fs::path d = dir_ / "a" / "b" / "c";
  write_lut_set(earth_set(), d.string());
  expect_same_set(earth_set(), load_lut_set(d.string()));
}

// ------------------------------------------------------------------------------ file layout

TEST_F(ExrTest, HeaderAttributesAndLayout) {
  const fs::path d = good_set();
  const std::string f = (d / kOpticalDepthFile).string();
  const LutFileInfo info = read_lut_file_info(f);
  EXPECT_EQ(info.path, f);
  EXPECT_EQ(info.format_version, kFileFormatVersion);
  EXPECT_EQ(info.kind, "optical_depth");
  EXPECT_EQ(info.axes, "mu=32,r=16");
  EXPECT_EQ(info.params_hash, params_hash_hex(earth_set().params()));
  EXPECT_EQ(info.width, 32);
  EXPECT_EQ(info.height, 16);
  EXPECT_EQ(std::set<std::string>(info.channels.begin(), info.channels.end()),
            (std::set<std::string>{"rayleigh.column", "mie.column", "ozone.column"}));

  // Row y of the EXR (scanline y, counted from the first) is r texel y; channels by name.
  Imf::InputFile in(f.c_str());
  EXPECT_EQ(in.header().typedAttribute<Imf::IntAttribute>("atmolut.format_version").value(), kFileFormatVersion);
  EXPECT_EQ(in.header().typedAttribute<Imf::StringAttribute>("atmolut.kind").value(), "optical_depth");
  const Imath::Box2i dw = in.header().dataWindow();
  EXPECT_EQ(dw.min.x, 0);
  EXPECT_EQ(dw.min.y, 0);
  EXPECT_EQ(in.header().lineOrder(), Imf::INCREASING_Y);
  const OpticalDepthLut& lut = earth_set().optical_depth();
  const size_t nc = lut.channels().size(), w = 32, h = 16;
  for (size_t c = 0; c < nc; ++c) {
    const std::string name = std::string(component_name(lut.channels()[c])) + ".column";
    ASSERT_NE(in.header().channels().findChannel(name), nullptr) << name;
    EXPECT_EQ(in.header().channels().findChannel(name)->type, Imf::FLOAT);
    std::vector<float> plane(w * h, -1.0f);
    Imf::FrameBuffer fb;
    fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.data()), sizeof(float), sizeof(float) * w));
    in.setFrameBuffer(fb);
    in.readPixels(0, int(h) - 1);
    for (size_t y = 0; y < h; ++y)
      for (size_t x = 0; x < w; ++x)
        ASSERT_EQ(plane[y * w + x], lut.texels()[(y * w + x) * nc + c]) << name << " x " << x << " y " << y;
  }
}

TEST_F(ExrTest, ManifestContents) {
  const fs::path d = dir_ / "m";
  BakeReport report;
  report.optical_depth_bake_seconds = 1.5;
  report.transmittance_error_p50 = 2e-6;
  report.transmittance_error_p99 = 3e-5;
  report.transmittance_error_max = 4e-4;
  report.error_rays = 4096;
  write_lut_set(earth_set(), d.string(), report);
  const json m = read_json(d / kManifestFile);
  EXPECT_EQ(m["format_version"], kFileFormatVersion);
  EXPECT_EQ(m["generator"], "atmolut");
  EXPECT_EQ(m["parameters"].dump(), canonical_json(earth_set().params()));
  EXPECT_EQ(m["params_hash"], params_hash_hex(earth_set().params()));
  ASSERT_TRUE(m["luts"].is_array());
  ASSERT_EQ(m["luts"].size(), 1u);
  const json& l = m["luts"][0];
  EXPECT_EQ(l["file"], kOpticalDepthFile);
  EXPECT_EQ(l["kind"], "optical_depth");
  EXPECT_EQ(l["parametrization"].get<std::string>().rfind("bruneton2017-transmittance", 0), 0u);
  EXPECT_EQ(l["axes"]["mu"], 32);
  EXPECT_EQ(l["axes"]["r"], 16);
  EXPECT_EQ(l["axes"].begin().key(), "mu");  // the width axis first
  EXPECT_EQ(l["width"], 32);
  EXPECT_EQ(l["height"], 16);
  EXPECT_EQ(l["format"], "float32");
  EXPECT_EQ(l["bytes"], 32 * 16 * 3 * 4);
  EXPECT_EQ(l["bake_seconds"], 1.5);
  ASSERT_EQ(l["channels"].size(), 3u);
  EXPECT_EQ(l["channels"][0]["name"], "rayleigh.column");
  EXPECT_CONTAINS(l["channels"][0]["meaning"].get<std::string>(), "column density of rayleigh");
  EXPECT_EQ(l["channels"][1]["name"], "mie.column");
  EXPECT_EQ(l["channels"][2]["name"], "ozone.column");
  ASSERT_TRUE(l.contains("measured_error"));
  EXPECT_EQ(l["measured_error"]["transmittance_p50"], 2e-6);
  EXPECT_EQ(l["measured_error"]["transmittance_p99"], 3e-5);
  EXPECT_EQ(l["measured_error"]["transmittance_max"], 4e-4);
  EXPECT_EQ(l["measured_error"]["rays"], 4096);

  write_lut_set(earth_set(), d.string());  // not measured: no measured_error
  EXPECT_FALSE(read_json(d / kManifestFile)["luts"][0].contains("measured_error"));
}

TEST_F(ExrTest, ParamsHashHex) {
  const AtmosphereParams p = small_params("earth");
  const std::string h = params_hash_hex(p);
  ASSERT_EQ(h.size(), 16u);
  for (char c : h) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << h;
  char expected[17];
  std::snprintf(expected, sizeof expected, "%016llx", static_cast<unsigned long long>(params_hash(p)));
  EXPECT_EQ(h, expected);
  EXPECT_NE(h, params_hash_hex(other_params()));
}

TEST_F(ExrTest, DescribeBaked) {
  const fs::path d = good_set();
  BakeReport report;
  report.optical_depth_bake_seconds = 0.5;
  report.transmittance_error_p50 = 1e-6;
  report.transmittance_error_p99 = 2e-6;
  report.transmittance_error_max = 3e-6;
  report.error_rays = 77;
  write_lut_set(earth_set(), d.string(), report);
  const std::string hash = params_hash_hex(earth_set().params());
  const std::string text = describe_baked(d.string());
  EXPECT_CONTAINS(text, "format version: " + std::to_string(kFileFormatVersion));
  EXPECT_CONTAINS(text, hash);
  EXPECT_CONTAINS(text, "matches");
  EXPECT_CONTAINS(text, "optical_depth.exr");
  EXPECT_CONTAINS(text, "optical_depth");
  EXPECT_CONTAINS(text, "mu=32, r=16");
  EXPECT_CONTAINS(text, "rayleigh.column");
  EXPECT_CONTAINS(text, "6144");
  EXPECT_CONTAINS(text, "bake time: 0.5 s");
  EXPECT_CONTAINS(text, "77 rays");
  EXPECT_CONTAINS(text, "32 x 16");  // from the EXR header

  const std::string file_text = describe_baked((d / kOpticalDepthFile).string());
  EXPECT_CONTAINS(file_text, "kind: optical_depth");
  EXPECT_CONTAINS(file_text, "format version: " + std::to_string(kFileFormatVersion));
  EXPECT_CONTAINS(file_text, "axes: mu=32,r=16");
  EXPECT_CONTAINS(file_text, "size: 32 x 16");
  EXPECT_CONTAINS(file_text, "ozone.column");
  EXPECT_CONTAINS(file_text, hash);

  EXPECT_CONTAINS(error_of([&] { describe_baked((dir_ / "nothing").string()); }), "not found");
  // A damaged file inside a folder is reported, not fatal.
  fs::resize_file(d / kOpticalDepthFile, 20);
  EXPECT_CONTAINS(describe_baked(d.string()), "error:");
}

// ------------------------------------------------------------------------------ refusals

TEST_F(ExrTest, MissingFile) {
  const std::string f = (dir_ / "nope.exr").string();
  const std::string msg = error_of([&] { read_optical_depth_exr(f, small_params("earth")); });
  EXPECT_CONTAINS(msg, f);
  EXPECT_CONTAINS(msg, "not found");
  EXPECT_CONTAINS(error_of([&] { read_lut_file_info(f); }), "not found");

  // A manifest whose table is gone.
  const fs::path d = good_set();
  fs::remove(d / kOpticalDepthFile);
  const std::string msg2 = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg2, (d / kOpticalDepthFile).string());
  EXPECT_CONTAINS(msg2, "not found");
}

TEST_F(ExrTest, MissingManifest) {
  const std::string msg = error_of([&] { load_lut_set(dir_.string()); });
  EXPECT_CONTAINS(msg, (dir_ / kManifestFile).string());
  EXPECT_CONTAINS(msg, "not found");
  EXPECT_CONTAINS(error_of([&] { load_lut_set((dir_ / "no_such_folder").string()); }), "not found");
}

TEST_F(ExrTest, ManifestNotJson) {
  const fs::path d = good_set();
  write_bytes(d / kManifestFile, "{ \"format_version\": 1, oops");
  const std::string msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, (d / kManifestFile).string());
  EXPECT_CONTAINS(msg, "not valid JSON");
}

TEST_F(ExrTest, ManifestMissingKeys) {
  const fs::path d = good_set();
  const json good = read_json(d / kManifestFile);
  for (const char* key : {"format_version", "parameters", "params_hash", "luts"}) {
    json m = good;
    m.erase(key);
    write_json(d / kManifestFile, m);
    const std::string msg = error_of([&] { load_lut_set(d.string()); });
    EXPECT_CONTAINS(msg, (d / kManifestFile).string());
    EXPECT_CONTAINS(msg, std::string("missing key \"") + key + "\"");
  }
  json m = good;
  m["luts"][0].erase("file");
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "missing key \"luts[0].file\"");
  m = good;
  m["luts"] = json::array();
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "no \"optical_depth\" LUT");
  m = good;
  m["luts"][0]["file"] = "../elsewhere.exr";
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "inside the folder");
}

TEST_F(ExrTest, ManifestVersionMismatch) {
  const fs::path d = good_set();
  json m = read_json(d / kManifestFile);
  m["format_version"] = kFileFormatVersion + 1;
  write_json(d / kManifestFile, m);
  const std::string msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, (d / kManifestFile).string());
  EXPECT_CONTAINS(msg, "format version " + std::to_string(kFileFormatVersion + 1));
}

TEST_F(ExrTest, ManifestHashMismatch) {
  const fs::path d = good_set();
  const json good = read_json(d / kManifestFile);
  json m = good;
  m["params_hash"] = "0123456789abcdef";
  write_json(d / kManifestFile, m);
  std::string msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, (d / kManifestFile).string());
  EXPECT_CONTAINS(msg, "0123456789abcdef does not match");

  // Parameters edited, hash left as it was.
  m = good;
  m["parameters"]["rayleigh"]["density"]["scale_height"] = 8500.0;
  write_json(d / kManifestFile, m);
  msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, "does not match its \"parameters\"");

  // A consistent manifest for other parameters next to this table: the table's hash refuses it.
  m = good;
  m["parameters"] = json::parse(canonical_json(other_params()));
  m["params_hash"] = params_hash_hex(other_params());
  write_json(d / kManifestFile, m);
  msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, (d / kOpticalDepthFile).string());
  EXPECT_CONTAINS(msg, "baked for other parameters");
}

TEST_F(ExrTest, TruncatedExr) {
  const fs::path d = good_set();
  const fs::path f = d / kOpticalDepthFile;
  const std::string whole = read_bytes(f);
  for (size_t size : {whole.size() / 2, whole.size() - 1, whole.size() * 9 / 10, size_t(20)}) {
    write_bytes(f, whole);
    fs::resize_file(f, size);
    const std::string msg = error_of([&] { load_lut_set(d.string()); });
    EXPECT_CONTAINS(msg, f.string());
    EXPECT_CONTAINS(msg, "truncated") << " at size " << size << " of " << whole.size();
  }
}

TEST_F(ExrTest, CorruptedExr) {
  const fs::path d = good_set();
  const fs::path f = d / kOpticalDepthFile;
  std::string bytes = read_bytes(f);
  ASSERT_GT(bytes.size(), 1000u);
  // Garbage over the middle of the (compressed) pixel data.
  unsigned state = 12345;
  for (size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) {
    state = state * 1103515245u + 12345u;
    bytes[i] = static_cast<char>((state >> 16) & 0xff);
  }
  write_bytes(f, bytes);
  const std::string msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, f.string());
  EXPECT_CONTAINS(msg, "corrupted");

  // Not an EXR at all.
  write_bytes(f, "this is not an image");
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "not an OpenEXR file");
}

TEST_F(ExrTest, NegativeOrNonFiniteValuesAreCorruption) {
  const AtmosphereParams p = small_params("earth");
  RawExr raw;
  raw.hash = params_hash_hex(p);
  const fs::path f = dir_ / "raw.exr";
  raw.write(f);
  // The hand-made file is valid as it stands...
  const OpticalDepthLut lut = read_optical_depth_exr(f.string(), p);
  // ...channels are mapped by name: rayleigh is ComponentId 0 but the file's third channel.
  EXPECT_EQ(lut.texels()[0], 1000.0f + 20000.0f);  // rayleigh at (0, 0)
  EXPECT_EQ(lut.texels()[1], 1000.0f);             // mie
  EXPECT_EQ(lut.texels()[2], 1000.0f + 10000.0f);  // ozone
  EXPECT_EQ(lut.texels()[(size_t(3) * 32 + 5) * 3 + 1], 1000.0f + 5.0f + 300.0f);  // mie at mu 5, r 3
  // ...until a value is negative or not finite.
  for (float bad : {-1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    raw.value = [bad](int x, int y, int c) { return x == 7 && y == 3 && c == 0 ? bad : 1.0f; };
    raw.write(f);
    const std::string msg = error_of([&] { read_optical_depth_exr(f.string(), p); });
    EXPECT_CONTAINS(msg, f.string());
    EXPECT_CONTAINS(msg, "corrupted");
    EXPECT_CONTAINS(msg, "mie.column at (mu 7, r 3)");
  }
}

TEST_F(ExrTest, NotAnAtmolutFile) {
  RawExr raw;
  raw.version.reset();
  raw.kind.reset();
  raw.axes.reset();
  raw.hash.reset();
  const fs::path f = dir_ / "plain.exr";
  raw.write(f);
  const std::string msg = error_of([&] { read_optical_depth_exr(f.string(), small_params("earth")); });
  EXPECT_CONTAINS(msg, f.string());
  EXPECT_CONTAINS(msg, "not an atmolut file");
  EXPECT_CONTAINS(error_of([&] { read_lut_file_info(f.string()); }), "not an atmolut file");
}

TEST_F(ExrTest, WrongKind) {
  const AtmosphereParams p = small_params("earth");
  RawExr raw;
  raw.kind = "irradiance";
  raw.hash = params_hash_hex(p);
  const fs::path f = dir_ / "irradiance.exr";
  raw.write(f);
  EXPECT_EQ(read_lut_file_info(f.string()).kind, "irradiance");
  const std::string msg = error_of([&] { read_optical_depth_exr(f.string(), p); });
  EXPECT_CONTAINS(msg, f.string());
  EXPECT_CONTAINS(msg, "wrong kind");
  EXPECT_CONTAINS(msg, "\"irradiance\"");
  EXPECT_CONTAINS(msg, "\"optical_depth\"");
}

TEST_F(ExrTest, WrongFormatVersion) {
  const AtmosphereParams p = small_params("earth");
  RawExr raw;
  raw.version = kFileFormatVersion + 1;
  raw.hash = params_hash_hex(p);
  const fs::path f = dir_ / "future.exr";
  raw.write(f);
  const std::string msg = error_of([&] { read_optical_depth_exr(f.string(), p); });
  EXPECT_CONTAINS(msg, f.string());
  EXPECT_CONTAINS(msg, "format version " + std::to_string(kFileFormatVersion + 1));
}

TEST_F(ExrTest, WrongDimensions) {
  const fs::path d = good_set();
  const std::string f = (d / kOpticalDepthFile).string();
  AtmosphereParams p = small_params("earth");
  p.luts.transmittance_mu = 64;
  const std::string msg = error_of([&] { read_optical_depth_exr(f, p); });
  EXPECT_CONTAINS(msg, f);
  EXPECT_CONTAINS(msg, "dimensions 32 x 16");
  EXPECT_CONTAINS(msg, "64 x 16");
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string(), p); }),
                  "baked for other parameters than the configuration given");
}

TEST_F(ExrTest, WrongChannels) {
  const fs::path d = good_set();
  const std::string f = (d / kOpticalDepthFile).string();
  const AtmosphereParams seed = small_params("seed");
  ASSERT_NE(seed.modelled_components().size(), 3u);
  const std::string msg = error_of([&] { read_optical_depth_exr(f, seed); });
  EXPECT_CONTAINS(msg, f);
  EXPECT_CONTAINS(msg, "channels");
  EXPECT_CONTAINS(msg, "but the parameters model");
}

TEST_F(ExrTest, MismatchedParams) {
  const fs::path d = good_set();
  const std::string f = (d / kOpticalDepthFile).string();
  const AtmosphereParams other = other_params();
  std::string msg = error_of([&] { read_optical_depth_exr(f, other); });
  EXPECT_CONTAINS(msg, f);
  EXPECT_CONTAINS(msg, "baked for other parameters");
  msg = error_of([&] { load_lut_set(d.string(), other); });
  EXPECT_CONTAINS(msg, (d / kManifestFile).string());
  EXPECT_CONTAINS(msg, "baked for other parameters than the configuration given");
}

// ------------------------------------------------------------------------------ interrupted writes

TEST_F(ExrTest, StaleTemporariesDoNotDisturbAGoodSet) {
  const fs::path d = good_set();
  write_bytes(d / (std::string(kOpticalDepthFile) + ".tmp-123"), "half an EXR \x76\x2f\x31\x01 garbage");
  write_bytes(d / (std::string(kManifestFile) + ".tmp-123"), "{\"format_version\": 1, \"trunc");
  expect_same_set(earth_set(), load_lut_set(d.string()));
  // A later bake in the same folder still works and leaves other writers' temporaries alone.
  write_lut_set(earth_set(), d.string());
  expect_same_set(earth_set(), load_lut_set(d.string()));
  EXPECT_EQ(temporaries_in(d).size(), 2u);
}

TEST_F(ExrTest, TemporaryAloneDoesNotLoad) {
  const fs::path d = good_set();
  // An EXR written whole but not yet renamed is not the table.
  fs::rename(d / kOpticalDepthFile, d / (std::string(kOpticalDepthFile) + ".tmp-123"));
  std::string msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, (d / kOpticalDepthFile).string());
  EXPECT_CONTAINS(msg, "not found");
  // Nor is a manifest that was never renamed.
  fs::rename(d / kManifestFile, d / (std::string(kManifestFile) + ".tmp-123"));
  msg = error_of([&] { load_lut_set(d.string()); });
  EXPECT_CONTAINS(msg, (d / kManifestFile).string());
  EXPECT_CONTAINS(msg, "not found");
}

TEST_F(ExrTest, FailedWriteLeavesOlderFilesIntact) {
  // The table's final name is taken by a folder: the write fails before any rename, and the
  // older manifest is untouched.
  {
    const fs::path d = good_set("a");
    const std::string manifest = read_bytes(d / kManifestFile);
    fs::remove(d / kOpticalDepthFile);
    fs::create_directory(d / kOpticalDepthFile);
    write_bytes(d / kOpticalDepthFile / "keep", "x");
    const std::string msg = error_of([&] { write_lut_set(other_set(), d.string()); });
    EXPECT_CONTAINS(msg, (d / kOpticalDepthFile).string());
    EXPECT_EQ(read_bytes(d / kManifestFile), manifest);
    EXPECT_TRUE(fs::is_directory(d / kOpticalDepthFile));
    EXPECT_TRUE(temporaries_in(d).empty());
  }
  // The manifest's final name is taken by a folder: the older table is untouched and loads.
  {
    const fs::path d = good_set("b");
    const std::string table = read_bytes(d / kOpticalDepthFile);
    fs::remove(d / kManifestFile);
    fs::create_directory(d / kManifestFile);
    const std::string msg = error_of([&] { write_lut_set(other_set(), d.string()); });
    EXPECT_CONTAINS(msg, (d / kManifestFile).string());
    EXPECT_EQ(read_bytes(d / kOpticalDepthFile), table);
    const OpticalDepthLut lut = read_optical_depth_exr((d / kOpticalDepthFile).string(), earth_set().params());
    EXPECT_TRUE(same_bits(lut.texels(), earth_set().optical_depth().texels()));
    EXPECT_TRUE(temporaries_in(d).empty());
  }
  // One file onto a folder.
  {
    const fs::path f = dir_ / "folder.exr";
    fs::create_directory(f);
    EXPECT_CONTAINS(error_of([&] {
                      write_optical_depth_exr(earth_set().optical_depth(), earth_set().params(), f.string());
                    }),
                    f.string());
    EXPECT_TRUE(temporaries_in(dir_).empty());
  }
  // Into a folder that does not exist.
  {
    const fs::path f = dir_ / "missing" / "od.exr";
    EXPECT_CONTAINS(error_of([&] {
                      write_optical_depth_exr(earth_set().optical_depth(), earth_set().params(), f.string());
                    }),
                    f.string());
  }
  // A table that does not match the parameters given is refused, and nothing is written.
  {
    const fs::path f = dir_ / "mismatch.exr";
    EXPECT_CONTAINS(error_of([&] {
                      write_optical_depth_exr(earth_set().optical_depth(), seed_set().params(), f.string());
                    }),
                    "refusing to write");
    EXPECT_FALSE(fs::exists(f));
  }
}


// A real fast bake, float32 and float16, saved and loaded: the loaded set evaluates exactly as
// the baked one, whole rays, aerial-perspective segments (which read the transfer table's
// shape) and twilight, and the transfer table holds the light's shape with light that rises
// towards the sun at sunset (its first moment points sunward there).
TEST_F(ExrTest, FastBakeEvaluatesTheSameLoaded) {
  for (StorageFormat format : {StorageFormat::float32, StorageFormat::float16}) {
    AtmosphereParams p = inscatter_params(format);
    p.scene.multiple_scattering = MultipleScattering::fast;
    const LutSet baked = bake(p);
    ASSERT_TRUE(baked.multiple_transfer() && baked.multiple_transfer()->has_shape());
    const SunAngleTable& t = *baked.multiple_transfer();
    LightShape shape;
    t.lookup(t.radius_weights(p.bottom_radius + 1000.0), 0.02, &shape);
    for (int c = 0; c < 3; ++c) EXPECT_GT(shape.v[3 + c], 0.05f) << c;  // m_h
    const fs::path d = dir_ / (std::string("fast_") + format_name_for_test(format));
    write_lut_set(baked, d.string());
    const LutSet loaded = load_lut_set(d.string(), p);
    for (double zenith_deg : {10.0, 60.0, 89.0, 91.0, 120.0})
      for (double sun_deg : {30.0, 85.0, 95.0})
        for (double distance : {-1.0, 2e3, 5e4}) {
          const ViewRay ray = view_ray_from_angles(p.bottom_radius, 200.0, zenith_deg * std::numbers::pi / 180.0,
                                                   sun_deg * std::numbers::pi / 180.0, 0.7, distance);
          const RadianceTransmittance a = baked.sky(ray), b = loaded.sky(ray);
          for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(a.radiance[c], b.radiance[c]) << zenith_deg << " " << sun_deg << " " << distance;
            EXPECT_EQ(a.transmittance[c], b.transmittance[c]);
          }
        }
  }
}

}  // namespace
}  // namespace atmolut
