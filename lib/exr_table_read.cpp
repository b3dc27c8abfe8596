// Reading one table's EXR file back (docs/file-format.md): the header's attributes, the
// checks against the parameters (kind, version, axes, channels, pixel type, hash, domain), and the
// texels, float16 scales divided out and each checked to be finite and >= 0.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <set>

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStringAttribute.h>

#include "atmolut/error.h"
#include "exr_internal.h"
#include "half_float.h"

namespace atmolut {

namespace exr_detail {

namespace {

std::string axes_form(const std::vector<std::string>& names) {
  std::vector<std::string> parts;
  for (const std::string& n : names) parts.push_back(n + "=N");
  return join(parts, ",");
}

constexpr ScatteringQuantity kAllQuantities[] = {ScatteringQuantity::rayleigh, ScatteringQuantity::mie,
                                                 ScatteringQuantity::multiple, ScatteringQuantity::multiple_mie};

void check_exists(const std::string& path) { require_regular_file(path, "an EXR file"); }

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

}  // namespace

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

}  // namespace exr_detail

using namespace exr_detail;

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

ScatteringLut read_scattering_exr(const std::string& path, const AtmosphereParams& params) {
  return read_4d_exr(path, params, kKindScattering);
}

ScatteringLut read_multiple_exr(const std::string& path, const AtmosphereParams& params) {
  return read_4d_exr(path, params, kKindMultiple);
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

}  // namespace atmolut
