// Baked files: OpenEXR tables and DIR/manifest.json (design.md, "Baked files").
#include "atmolut/exr.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <system_error>
#include <utility>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <nlohmann/json.hpp>

#include "atmolut/error.h"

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
constexpr const char* kKindOpticalDepth = "optical_depth";
constexpr const char* kOpticalDepthParametrization =
    "bruneton2017-transmittance: x_r = rho/H, x_mu = (d - d_min)/(d_max - d_min), texel-centre rule; "
    "log-bilinear blend";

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

// Writes the EXR to `file` (no renaming); the stream is checked after OpenEXR closes it, since
// OutputFile's destructor swallows errors writing the line-offset table.
void write_exr_to(const fs::path& file, const OpticalDepthLut& lut, const AtmosphereParams& params) {
  const int width = lut.mu_texels(), height = lut.r_texels();
  const std::vector<ComponentId>& ids = lut.channels();
  const size_t nc = ids.size();

  Imf::Header header(width, height);
  header.compression() = Imf::ZIP_COMPRESSION;
  header.lineOrder() = Imf::INCREASING_Y;
  for (ComponentId id : ids) header.channels().insert(channel_name(id), Imf::Channel(Imf::FLOAT));
  header.insert(kAttrVersion, Imf::IntAttribute(kFileFormatVersion));
  header.insert(kAttrKind, Imf::StringAttribute(kKindOpticalDepth));
  header.insert(kAttrAxes, Imf::StringAttribute(axes_string(width, height)));
  header.insert(kAttrHash, Imf::StringAttribute(params_hash_hex(params)));

  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) fail(file.string(), "cannot create");
  {
    Imf::StdOFStream stream(os, file.string().c_str());
    Imf::OutputFile out(stream, header);
    Imf::FrameBuffer fb;
    const size_t x_stride = nc * sizeof(float), y_stride = size_t(width) * x_stride;
    for (size_t c = 0; c < nc; ++c)
      fb.insert(channel_name(ids[c]), Imf::Slice::Make(Imf::FLOAT, lut.texels().data() + c, header.dataWindow(),
                                                       x_stride, y_stride));
    out.setFrameBuffer(fb);
    out.writePixels(height);
  }
  os.flush();
  os.close();
  if (os.fail()) fail(file.string(), "write failed (disk full?)");
}

void write_text_to(const fs::path& file, const std::string& text) {
  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) fail(file.string(), "cannot create");
  os.write(text.data(), static_cast<std::streamsize>(text.size()));
  os.flush();
  os.close();
  if (os.fail()) fail(file.string(), "write failed (disk full?)");
}

void check_exists(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "file not found");
  if (fs::is_directory(st)) fail(path, "is a folder, not an EXR file");
}

std::string describe_exception(const std::exception& e) {
  std::string what = e.what();
  if (what.empty()) what = "unknown error";
  return what;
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
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) info.channels.emplace_back(it.name());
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

struct ManifestLut {
  std::string file, kind;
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
    m.luts.push_back({file.get<std::string>(), kind.get<std::string>()});
  }
  return m;
}

LutSet load_from_manifest(const fs::path& dir, const Manifest& m) {
  const auto it = std::find_if(m.luts.begin(), m.luts.end(),
                               [](const ManifestLut& l) { return l.kind == kKindOpticalDepth; });
  if (it == m.luts.end()) fail(m.path, "lists no \"optical_depth\" LUT");
  OpticalDepthLut lut = read_optical_depth_exr((dir / it->file).string(), m.params);
  return LutSet(m.params, std::move(lut));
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
  s << indent << "params hash: " << info.params_hash << "\n";
  return s.str();
}

std::string describe_folder(const fs::path& dir) {
  const std::string path = (dir / kManifestFile).string();
  const json j = read_manifest_json(path);
  std::ostringstream s;
  s << dir.string() << ": atmolut LUT set (" << kManifestFile << ")\n";
  const auto str = [](const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); };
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
      std::vector<std::string> axes;
      for (const auto& [k, v] : l["axes"].items()) axes.push_back(k + "=" + str(v));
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
    if (l.contains("bytes"))
      s << "    bytes: " << str(l["bytes"]) << (l.contains("format") ? " (" + str(l["format"]) + ")" : "") << "\n";
    if (l.contains("bake_seconds") && l["bake_seconds"].is_number())
      s << "    bake time: " << format_double(l["bake_seconds"].get<double>()) << " s\n";
    if (l.contains("measured_error") && l["measured_error"].is_object()) {
      const json& e = l["measured_error"];
      const auto num = [&](const char* key) {
        return e.contains(key) && e[key].is_number() ? format_double(e[key].get<double>()) : std::string("?");
      };
      s << "    measured transmittance error: p50 " << num("transmittance_p50") << ", p99 "
        << num("transmittance_p99") << ", max " << num("transmittance_max") << " over "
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
  try {
    const LutFileInfo info = info_from_header(in->header(), path);
    if (info.format_version != kFileFormatVersion)
      fail(path, "format version " + std::to_string(info.format_version) + ", but this build reads version " +
                     std::to_string(kFileFormatVersion) + " (re-bake it)");
    if (info.kind != kKindOpticalDepth)
      fail(path, "wrong kind of LUT: the file holds \"" + info.kind + "\", expected \"" + kKindOpticalDepth + "\"");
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
    for (auto it = in->header().channels().begin(); it != in->header().channels().end(); ++it)
      if (it.channel().type != Imf::FLOAT) fail(path, std::string("channel ") + it.name() + " is not float32");
    if (info.params_hash != params_hash_hex(params))
      fail(path, "baked for other parameters (file params_hash " + info.params_hash + ", the parameters hash to " +
                     params_hash_hex(params) + ")");
    if (!in->isComplete()) fail(path, "incomplete: the file is truncated or corrupted");

    const size_t nc = ids.size();
    std::vector<float> texels(size_t(width) * size_t(height) * nc, 0.0f);
    const Imath::Box2i& dw = in->header().dataWindow();
    const size_t x_stride = nc * sizeof(float), y_stride = size_t(width) * x_stride;
    // Slice::Make maps the data window's corner (which need not be (0, 0)) onto texels[0].
    Imf::FrameBuffer fb;
    for (size_t c = 0; c < nc; ++c)
      fb.insert(channel_name(ids[c]), Imf::Slice::Make(Imf::FLOAT, texels.data() + c, dw, x_stride, y_stride));
    in->setFrameBuffer(fb);
    try {
      in->readPixels(dw.min.y, dw.max.y);
    } catch (const std::exception& e) {
      fail(path, "cannot read the pixels (the file is truncated or corrupted): " + describe_exception(e));
    }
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
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "cannot read (truncated or corrupted): " + describe_exception(e));
  }
}

void write_lut_set(const LutSet& luts, const std::string& dir, const BakeReport& report) {
  const AtmosphereParams& params = luts.params();
  const OpticalDepthLut& lut = luts.optical_depth();
  const fs::path folder(dir);
  const fs::path exr_path = folder / kOpticalDepthFile;
  check_lut_matches(lut, params, exr_path.string());

  json channels = json::array();
  for (ComponentId id : lut.channels())
    channels.push_back({{"name", channel_name(id)},
                        {"meaning", std::string("column density of ") + component_name(id) +
                                        " from (r, mu) to the top of the atmosphere, metres at peak density"}});
  json entry = {
      {"file", kOpticalDepthFile},
      {"kind", kKindOpticalDepth},
      {"parametrization", kOpticalDepthParametrization},
      {"axes", json::object()},
      {"width", lut.mu_texels()},
      {"height", lut.r_texels()},
      {"channels", channels},
      {"format", "float32"},
      {"bytes", std::uint64_t(lut.mu_texels()) * std::uint64_t(lut.r_texels()) * lut.channels().size() * 4u},
      {"bake_seconds", report.optical_depth_bake_seconds},
  };
  // Insertion order is lost in nlohmann's sorted objects; "mu" (the width axis) sorts first.
  entry["axes"]["mu"] = lut.mu_texels();
  entry["axes"]["r"] = lut.r_texels();
  if (report.error_rays > 0)
    entry["measured_error"] = {{"transmittance_p50", report.transmittance_error_p50},
                               {"transmittance_p99", report.transmittance_error_p99},
                               {"transmittance_max", report.transmittance_error_max},
                               {"rays", report.error_rays}};
  json manifest = {
      {"format_version", kFileFormatVersion},
      {"generator", "atmolut"},
      {"parameters", json::parse(canonical_json(params))},
      {"params_hash", params_hash_hex(params)},
      {"luts", json::array({entry})},
  };

  try {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) fail(dir, "cannot create the folder" + (ec ? ": " + ec.message() : ""));
    // Everything is written under temporary names first and renamed only when all of it is
    // whole, the manifest last: a failure before the renames leaves an older set untouched.
    StagedFile exr{exr_path};
    StagedFile man{folder / kManifestFile};
    exr.check_target();
    man.check_target();
    write_exr_to(exr.tmp(), lut, params);
    write_text_to(man.tmp(), manifest.dump(2) + "\n");
    exr.commit();
    man.commit();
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
