// Writing one table's EXR file (docs/file-format.md): the checks against the parameters,
// the float16 scales, and OpenEXR's header and frame buffer.
#include <cmath>
#include <fstream>
#include <optional>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>

#include "atmolut/error.h"
#include "exr_internal.h"
#include "half_float.h"

namespace atmolut {

namespace exr_detail {

namespace {

std::string axes_string(int mu_texels, int r_texels) {
  return "mu=" + std::to_string(mu_texels) + ",r=" + std::to_string(r_texels);
}

void check_writable_values(const std::vector<float>& texels, const std::string& path) {
  for (float v : texels)
    if (!std::isfinite(v) || v < 0.0f) fail(path, "refusing to write a value that is not finite and >= 0");
}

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

void write_prepared(const PreparedTable& t, const AtmosphereParams& params, const std::string& path) {
  write_staged(path, [&](const fs::path& tmp) { write_image_to(tmp, t.image, params); });
}

}  // namespace

// Writes the EXR to `file` (no renaming); the stream is checked after OpenEXR closes it, since
// OutputFile's destructor swallows errors writing the line-offset table.
void write_image_to(const fs::path& file, const ExrImage& image, const AtmosphereParams& params) {
  const size_t nc = image.channels.size();
  Imf::Header header(image.width, image.height);
  // Half floats deflate to about half their size; float32 texels barely deflate, write several
  // times slower and load no faster: stored raw (docs/file-format.md section 5).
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

void check_scattering_matches(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path,
                              const std::string& kind) {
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

// `t` must stay where it is while its image is in use (image.values may point into it).
void prepare_scattering(PreparedTable& t, const ScatteringLut& lut, const AtmosphereParams& params,
                        const std::string& kind) {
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

}  // namespace exr_detail

using namespace exr_detail;

void set_file_threads(int workers) {
  if (workers < 0) throw Error("set_file_threads: " + std::to_string(workers) + " worker threads (0 or more)");
  Imf::setGlobalThreadCount(workers);
}

void write_optical_depth_exr(const OpticalDepthLut& lut, const AtmosphereParams& params, const std::string& path) {
  check_lut_matches(lut, params, path);
  write_staged(path, [&](const fs::path& tmp) { write_exr_to(tmp, lut, params); });
}

void write_scattering_exr(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path) {
  check_scattering_matches(lut, params, path);
  PreparedTable t;
  prepare_scattering(t, lut, params);
  write_prepared(t, params, path);
}

void write_multiple_exr(const ScatteringLut& lut, const AtmosphereParams& params, const std::string& path) {
  check_scattering_matches(lut, params, path, kKindMultiple);
  PreparedTable t;
  prepare_scattering(t, lut, params, kKindMultiple);
  write_prepared(t, params, path);
}

void write_sun_angle_exr(const SunAngleTable& table, const AtmosphereParams& params, const std::string& path) {
  check_sun_angle_matches(table, params, path);
  PreparedTable t;
  prepare_sun_angle(t, table, params);
  write_prepared(t, params, path);
}

}  // namespace atmolut
