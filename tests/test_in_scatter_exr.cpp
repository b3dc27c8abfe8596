// Baked files (atmolut::exr) of the in-scatter tables: every table in float32 and float16, round
// trips, the manifest's entries, and every way loading must refuse one of their files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <half.h>
#include <nlohmann/json.hpp>

#include "atmolut/error.h"
#include "atmolut/exr.h"
#include "atmolut/lut_set.h"
#include "atmolut/params.h"
#include "../lib/half_float.h"
#include "test_exr.h"

namespace atmolut {
namespace {

using namespace test;

constexpr double kPi = 3.14159265358979323846;

// A smooth, deterministic value of realistic magnitude: from ~1 at the first texel down to ~1e-9
// at the last, per quantity and channel a little different (Mie ~20x dimmer than Rayleigh).
float pattern(size_t texel, size_t texels, size_t quantity, size_t channel) {
  const double x = double(texel) / double(texels > 1 ? texels - 1 : 1);
  const double shape = 0.55 + 0.35 * std::sin(3.0 * x + 0.7 * double(channel) + 1.3 * double(quantity));
  const double magnitude = quantity == 1 ? 0.05 : 1.0;
  return static_cast<float>(std::pow(10.0, -9.0 * x) * shape * magnitude);
}

std::vector<float> pattern_texels(size_t texels, size_t quantities) {
  std::vector<float> v(texels * quantities * 3);
  for (size_t t = 0; t < texels; ++t)
    for (size_t q = 0; q < quantities; ++q)
      for (size_t c = 0; c < 3; ++c) v[(t * quantities + q) * 3 + c] = pattern(t, texels, q, c);
  return v;
}

ScatteringDomain test_domain(const AtmosphereParams& p, bool one_altitude = false) {
  ScatteringDomain d;
  d.bottom_radius = p.bottom_radius;
  d.top_radius = p.top_radius;
  d.r_min = one_altitude ? p.bottom_radius + 1500.0 : p.bottom_radius;
  d.r_max = one_altitude ? d.r_min : p.top_radius;
  d.mu_s_min = std::cos(102.0 * kPi / 180.0);
  return d;
}

ScatteringLut make_scattering(const AtmosphereParams& p, std::vector<ScatteringQuantity> quantities,
                              bool one_altitude = false) {
  const ScatteringSizes sizes{p.luts.scattering_nu, p.luts.scattering_mu_s, p.luts.scattering_mu,
                              one_altitude ? 1 : p.luts.scattering_r};
  const size_t texels = size_t(sizes.nu) * size_t(sizes.mu_s) * size_t(sizes.mu) * size_t(sizes.r);
  std::vector<float> values = pattern_texels(texels, quantities.size());
  return ScatteringLut(test_domain(p, one_altitude), sizes, std::move(quantities), std::move(values));
}

// multiple_transfer has no size in the parameters: 6 x 5 texels, unlike the irradiance table.
// It holds the light's shape (kTransferQuantities quantities) unless `with_shape` is false, as
// in sets baked before the shape existed.
// With with_peak, order 1's Mie light's six quantities too (kTransferQuantitiesWithPeak).
SunAngleTable make_sun_table(const AtmosphereParams& p, SunAngleTableKind kind, bool with_shape = true,
                             bool with_peak = false) {
  const bool irradiance = kind == SunAngleTableKind::sky_irradiance;
  const int mu_s = irradiance ? p.luts.irradiance_mu_s : 6, r = irradiance ? p.luts.irradiance_r : 5;
  const int quantities = irradiance || !with_shape ? 1 : with_peak ? kTransferQuantitiesWithPeak : kTransferQuantities;
  return SunAngleTable(kind, p.bottom_radius, p.top_radius, irradiance ? -0.25 : -0.5, mu_s, r,
                       pattern_texels(size_t(mu_s) * size_t(r), size_t(quantities)), quantities);
}

const std::vector<ScatteringQuantity> kAll{ScatteringQuantity::rayleigh, ScatteringQuantity::mie,
                                           ScatteringQuantity::multiple};

InScatterTables all_tables(const AtmosphereParams& p) {
  InScatterTables t;
  t.scattering = make_scattering(p, kAll);
  t.irradiance = make_sun_table(p, SunAngleTableKind::sky_irradiance);
  t.multiple_transfer = make_sun_table(p, SunAngleTableKind::multiple_transfer);
  t.record.multiple_scattering = MultipleScattering::exact;
  t.record.orders = 5;
  t.record.optical_depth_seconds = 0.125;
  t.record.single_seconds = 1.25;
  t.record.multiple_seconds = 2.5;
  t.record.irradiance_seconds = 0.375;
  return t;
}

const OpticalDepthLut& inscatter_optical_depth() {
  static const OpticalDepthLut lut = bake_optical_depth_lut(inscatter_params());
  return lut;
}

// The params' format does not enter the optical-depth table, so one bake serves both formats.
LutSet inscatter_set(const AtmosphereParams& p, InScatterTables tables) {
  return LutSet(p, inscatter_optical_depth(), std::move(tables));
}

// What a float16 file must give back: the table after round_quantities_to_half.
std::vector<float> half_rounded(std::vector<float> values, size_t quantities, std::vector<double>* scales = nullptr) {
  std::vector<double> s;
  detail::round_quantities_to_half(values, static_cast<int>(quantities), s);
  if (scales) *scales = s;
  return values;
}

void expect_same_domain(const ScatteringDomain& a, const ScatteringDomain& b) {
  EXPECT_EQ(a.bottom_radius, b.bottom_radius);
  EXPECT_EQ(a.top_radius, b.top_radius);
  EXPECT_EQ(a.r_min, b.r_min);
  EXPECT_EQ(a.r_max, b.r_max);
  EXPECT_EQ(a.mu_s_min, b.mu_s_min);
}

// `loaded` holds what `original` holds; float16 values equal the original's after
// round_quantities_to_half, bit for bit.
void expect_same_scattering(const ScatteringLut& original, const ScatteringLut& loaded, bool half) {
  expect_same_domain(original.domain(), loaded.domain());
  EXPECT_EQ(original.sizes().nu, loaded.sizes().nu);
  EXPECT_EQ(original.sizes().mu_s, loaded.sizes().mu_s);
  EXPECT_EQ(original.sizes().mu, loaded.sizes().mu);
  EXPECT_EQ(original.sizes().r, loaded.sizes().r);
  EXPECT_EQ(original.quantities(), loaded.quantities());
  const std::vector<float> want =
      half ? half_rounded(original.texels(), original.quantities().size()) : original.texels();
  EXPECT_TRUE(same_bits(want, loaded.texels()));
}

void expect_same_sun_table(const SunAngleTable& original, const SunAngleTable& loaded, bool half) {
  EXPECT_EQ(original.kind(), loaded.kind());
  EXPECT_EQ(original.bottom_radius(), loaded.bottom_radius());
  EXPECT_EQ(original.top_radius(), loaded.top_radius());
  EXPECT_EQ(original.mu_s_min(), loaded.mu_s_min());
  EXPECT_EQ(original.mu_s_texels(), loaded.mu_s_texels());
  EXPECT_EQ(original.r_texels(), loaded.r_texels());
  EXPECT_EQ(original.quantities(), loaded.quantities());
  const std::vector<float> want = half ? half_rounded(original.texels(), size_t(original.quantities())) : original.texels();
  EXPECT_TRUE(same_bits(want, loaded.texels()));
}

void expect_same_tables(const LutSet& original, const LutSet& loaded, bool half) {
  expect_same_set(original, loaded);
  ASSERT_EQ(original.scattering().has_value(), loaded.scattering().has_value());
  ASSERT_EQ(original.irradiance().has_value(), loaded.irradiance().has_value());
  ASSERT_EQ(original.multiple_transfer().has_value(), loaded.multiple_transfer().has_value());
  ASSERT_EQ(original.multiple().has_value(), loaded.multiple().has_value());
  if (original.scattering()) expect_same_scattering(*original.scattering(), *loaded.scattering(), half);
  if (original.multiple()) expect_same_scattering(*original.multiple(), *loaded.multiple(), half);
  if (original.irradiance()) expect_same_sun_table(*original.irradiance(), *loaded.irradiance(), half);
  if (original.multiple_transfer())
    expect_same_sun_table(*original.multiple_transfer(), *loaded.multiple_transfer(), half);
  const BakeRecord &a = original.record(), &b = loaded.record();
  EXPECT_EQ(a.multiple_scattering, b.multiple_scattering);
  EXPECT_EQ(a.orders, b.orders);
  EXPECT_EQ(a.optical_depth_seconds, b.optical_depth_seconds);
  EXPECT_EQ(a.single_seconds, b.single_seconds);
  EXPECT_EQ(a.multiple_seconds, b.multiple_seconds);
  EXPECT_EQ(a.irradiance_seconds, b.irradiance_seconds);
}

// Reads every channel of an EXR as float32 planes, by name.
std::map<std::string, std::vector<float>> read_planes(const fs::path& path, int& width, int& height) {
  Imf::InputFile in(path.string().c_str());
  const Imath::Box2i dw = in.header().dataWindow();
  width = dw.max.x - dw.min.x + 1;
  height = dw.max.y - dw.min.y + 1;
  std::map<std::string, std::vector<float>> planes;
  Imf::FrameBuffer fb;
  for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
    std::vector<float>& plane = planes[it.name()];
    plane.assign(size_t(width) * size_t(height), 0.0f);
    fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.data()), sizeof(float),
                                    sizeof(float) * size_t(width)));
  }
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  return planes;
}

// Rewrites an EXR in place with OpenEXR directly: `edit` may change the header (attributes,
// channels, pixel types); `value` may change a pixel of a channel the file keeps.
void rewrite_exr(const fs::path& path, const std::function<void(Imf::Header&)>& edit,
                 const std::function<float(const std::string&, int, int, float)>& value = {}) {
  int width = 0, height = 0;
  std::map<std::string, std::vector<float>> planes = read_planes(path, width, height);
  Imf::Header header = Imf::InputFile(path.string().c_str()).header();
  edit(header);
  Imf::FrameBuffer fb;
  std::map<std::string, std::vector<Imath::half>> half_planes;  // OpenEXR writes half from half
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    std::vector<float>& plane = planes[it.name()];
    plane.resize(size_t(width) * size_t(height), 0.5f);
    if (value)
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          float& v = plane[size_t(y) * size_t(width) + size_t(x)];
          v = value(it.name(), x, y, v);
        }
    if (it.channel().type == Imf::HALF) {
      std::vector<Imath::half>& h = half_planes[it.name()];
      h.assign(plane.begin(), plane.end());
      fb.insert(it.name(), Imf::Slice(Imf::HALF, reinterpret_cast<char*>(h.data()), sizeof(Imath::half),
                                      sizeof(Imath::half) * size_t(width)));
    } else {
      fb.insert(it.name(), Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(plane.data()), sizeof(float),
                                      sizeof(float) * size_t(width)));
    }
  }
  const fs::path tmp = path.string() + ".rewrite";
  {
    Imf::OutputFile out(tmp.string().c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(height);
  }
  fs::rename(tmp, path);
}

// Header edits for rewrite_exr.
std::function<void(Imf::Header&)> set_string(const std::string& name, const std::string& value) {
  return [=](Imf::Header& h) { h.insert(name, Imf::StringAttribute(value)); };
}
std::function<void(Imf::Header&)> set_double(const std::string& name, double value) {
  return [=](Imf::Header& h) { h.insert(name, Imf::DoubleAttribute(value)); };
}
// A copy of the header without the attribute (OpenEXR 3.1's Header::erase leaks it).
std::function<void(Imf::Header&)> erase_attribute(const std::string& name) {
  return [=](Imf::Header& h) {
    Imf::Header without(h.displayWindow(), h.dataWindow());
    for (auto it = h.begin(); it != h.end(); ++it)
      if (name != it.name()) without.insert(it.name(), it.attribute());
    h = without;
  };
}
std::function<void(Imf::Header&)> drop_channels(const std::set<std::string>& names) {
  return [=](Imf::Header& h) {
    Imf::ChannelList kept;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it)
      if (!names.count(it.name())) kept.insert(it.name(), it.channel());
    h.channels() = kept;
  };
}
std::function<void(Imf::Header&)> all_channels_as(Imf::PixelType type) {
  return [=](Imf::Header& h) {
    Imf::ChannelList changed;
    for (auto it = h.channels().begin(); it != h.channels().end(); ++it) changed.insert(it.name(), Imf::Channel(type));
    h.channels() = changed;
  };
}

class InScatterExrTest : public ExrTest {
 protected:
  // A folder with every table of `p` (all_tables) written into it.
  fs::path full_set(const AtmosphereParams& p, const std::string& name = "full") {
    const fs::path d = dir_ / name;
    write_lut_set(inscatter_set(p, all_tables(p)), d.string());
    return d;
  }
  // load_lut_set's error for folder `d`; it must name `file`.
  std::string load_error(const fs::path& d, const fs::path& file) {
    const std::string msg = error_of([&] { load_lut_set(d.string()); });
    EXPECT_CONTAINS(msg, file.string());
    return msg;
  }
};

// ------------------------------------------------------------------------------ round trips

TEST_F(InScatterExrTest, EveryTableFloat32RoundTripIsBitExact) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float32);
  const LutSet set = inscatter_set(p, all_tables(p));
  const fs::path d = dir_ / "all32";
  write_lut_set(set, d.string());
  for (const char* f : {kOpticalDepthFile, kScatteringFile, kIrradianceFile, kMultipleTransferFile, kManifestFile})
    EXPECT_TRUE(fs::is_regular_file(d / f)) << f;
  EXPECT_TRUE(temporaries_in(d).empty());
  const LutSet loaded = load_lut_set(d.string());
  expect_same_tables(set, loaded, false);
  expect_same_tables(set, load_lut_set(d.string(), p), false);

  // The file layout, read with OpenEXR directly: x = nu_i * N_mu_s + mu_s_i, y = r_i * N_mu + mu_i.
  const ScatteringLut& s = *set.scattering();
  Imf::InputFile in((d / kScatteringFile).string().c_str());
  const Imf::Header& h = in.header();
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("atmolut.kind").value(), "scattering");
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("atmolut.axes").value(), "nu=4,mu_s=8,mu=16,r=6");
  EXPECT_EQ(h.typedAttribute<Imf::StringAttribute>("atmolut.params_hash").value(), params_hash_hex(p));
  EXPECT_EQ(h.typedAttribute<Imf::IntAttribute>("atmolut.format_version").value(), kFileFormatVersion);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("atmolut.r_min").value(), s.domain().r_min);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("atmolut.r_max").value(), s.domain().r_max);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("atmolut.mu_s_min").value(), s.domain().mu_s_min);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("atmolut.bottom_radius").value(), p.bottom_radius);
  EXPECT_EQ(h.typedAttribute<Imf::DoubleAttribute>("atmolut.top_radius").value(), p.top_radius);
  EXPECT_EQ(h.findTypedAttribute<Imf::DoubleAttribute>("atmolut.scale.rayleigh"), nullptr);
  int w = 0, hgt = 0;
  const auto planes = read_planes(d / kScatteringFile, w, hgt);
  EXPECT_EQ(w, 4 * 8);
  EXPECT_EQ(hgt, 6 * 16);
  EXPECT_EQ(planes.size(), 9u);
  for (auto it = h.channels().begin(); it != h.channels().end(); ++it) EXPECT_EQ(it.channel().type, Imf::FLOAT);
  const int nu_i = 3, mu_s_i = 5, mu_i = 11, r_i = 4;
  const size_t x = size_t(nu_i * 8 + mu_s_i), y = size_t(r_i * 16 + mu_i);
  EXPECT_EQ(planes.at("mie.G")[y * size_t(w) + x], s.texels()[((y * size_t(w) + x) * 3 + 1) * 3 + 1]);
  EXPECT_EQ(planes.at("multiple.B")[y * size_t(w) + x], s.texels()[((y * size_t(w) + x) * 3 + 2) * 3 + 2]);
  const auto irr = read_planes(d / kIrradianceFile, w, hgt);
  EXPECT_EQ(w, 8);
  EXPECT_EQ(hgt, 4);
  EXPECT_EQ(irr.at("irradiance.R")[size_t(3 * 8 + 2)], set.irradiance()->texels()[size_t(3 * 8 + 2) * 3]);
  const LutFileInfo mt = read_lut_file_info((d / kMultipleTransferFile).string());
  EXPECT_EQ(mt.kind, "multiple_transfer");
  EXPECT_EQ(mt.axes, "mu_s=6,r=5");
  EXPECT_EQ(mt.format, "float32");
  EXPECT_EQ(mt.values.at("mu_s_min"), -0.5);
  std::set<std::string> want{"multiple_transfer.R", "multiple_transfer.G", "multiple_transfer.B"};
  for (const char* q : kTransferMomentNames)
    for (const char* c : {".R", ".G", ".B"}) want.insert(std::string(q) + c);
  EXPECT_EQ(std::set<std::string>(mt.channels.begin(), mt.channels.end()), want);
  const auto planes_mt = read_planes(d / kMultipleTransferFile, w, hgt);
  EXPECT_EQ(planes_mt.at("transfer_zz.G")[size_t(2 * 6 + 4)],
            set.multiple_transfer()->texels()[(size_t(2 * 6 + 4) * kTransferQuantities + 3) * 3 + 1]);
}

// A multiple_transfer file of a set baked before the light's shape existed (Psi alone) loads,
// and its orders scatter isotropically; a file with part of the shape is refused.
TEST_F(InScatterExrTest, TransferTableWithoutShapeLoads) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float32);
  InScatterTables tables = all_tables(p);
  tables.multiple_transfer = make_sun_table(p, SunAngleTableKind::multiple_transfer, false);
  const LutSet set = inscatter_set(p, std::move(tables));
  const fs::path d = dir_ / "psi_only";
  write_lut_set(set, d.string());
  const LutSet loaded = load_lut_set(d.string());
  ASSERT_TRUE(loaded.multiple_transfer());
  EXPECT_FALSE(loaded.multiple_transfer()->has_shape());
  expect_same_tables(set, loaded, false);

  const fs::path full = dir_ / "shaped";
  write_lut_set(inscatter_set(p, all_tables(p)), full.string());
  rewrite_exr(full / kMultipleTransferFile, drop_channels({"transfer_zz.G"}));
  EXPECT_CONTAINS(error_of([&] {
                    read_sun_angle_exr((full / kMultipleTransferFile).string(), p, SunAngleTableKind::multiple_transfer);
                  }),
                  "holds part of the light's shape: missing channel transfer_zz.G");
}

// A transfer table holding order 1's Mie light apart writes its six quantities as transfer_mie*
// channels and loads back the same; a file with part of them is refused.
TEST_F(InScatterExrTest, TransferTableWithMiePeakRoundTrips) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float32);
  InScatterTables tables = all_tables(p);
  tables.multiple_transfer = make_sun_table(p, SunAngleTableKind::multiple_transfer, true, true);
  const LutSet set = inscatter_set(p, std::move(tables));
  const fs::path d = dir_ / "peak";
  write_lut_set(set, d.string());
  const LutFileInfo mt = read_lut_file_info((d / kMultipleTransferFile).string());
  EXPECT_EQ(mt.channels.size(), size_t(3 * kTransferQuantitiesWithPeak));
  const LutSet loaded = load_lut_set(d.string());
  ASSERT_TRUE(loaded.multiple_transfer());
  EXPECT_TRUE(loaded.multiple_transfer()->has_mie_peak());
  EXPECT_EQ(loaded.multiple_transfer()->texels(), set.multiple_transfer()->texels());
  expect_same_tables(set, loaded, false);
  rewrite_exr(d / kMultipleTransferFile, drop_channels({"transfer_mie_hh.B"}));
  EXPECT_CONTAINS(error_of([&] {
                    read_sun_angle_exr((d / kMultipleTransferFile).string(), p, SunAngleTableKind::multiple_transfer);
                  }),
                  "holds part of the Mie peak: missing channel transfer_mie_hh.B");
}

// Float32 files are stored raw and float16 files deflated (exr.h); with worker threads
// compressing and decompressing the blocks, both round trips are unchanged.
TEST_F(InScatterExrTest, FilesRoundTripTheSameWithWorkerThreads) {
  EXPECT_CONTAINS(error_of([] { set_file_threads(-1); }), "-1 worker threads");
  for (int workers : {0, 2}) {
    set_file_threads(workers);
    for (StorageFormat format : {StorageFormat::float32, StorageFormat::float16}) {
      const AtmosphereParams p = inscatter_params(format);
      const LutSet set = inscatter_set(p, all_tables(p));
      const fs::path d = dir_ / ("workers" + std::to_string(workers) + format_name_for_test(format));
      write_lut_set(set, d.string());
      expect_same_tables(set, load_lut_set(d.string()), format == StorageFormat::float16);
      for (const char* f : {kOpticalDepthFile, kScatteringFile, kIrradianceFile, kMultipleTransferFile}) {
        Imf::InputFile in((d / f).string().c_str());
        const bool half = format == StorageFormat::float16 && std::string(f) != kOpticalDepthFile;
        EXPECT_EQ(in.header().compression(), half ? Imf::ZIP_COMPRESSION : Imf::NO_COMPRESSION) << f << " " << workers;
      }
    }
  }
  set_file_threads(0);
}

TEST_F(InScatterExrTest, EveryTableFloat16RoundTripEqualsTheRoundedTables) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  const LutSet set = inscatter_set(p, all_tables(p));
  const fs::path d = dir_ / "all16";
  write_lut_set(set, d.string());
  const LutSet loaded = load_lut_set(d.string());
  expect_same_tables(set, loaded, true);

  // Headers: float16 channels holding v * scale, the scale a header attribute per quantity.
  std::vector<double> scales;
  half_rounded(set.scattering()->texels(), 3, &scales);
  Imf::InputFile in((d / kScatteringFile).string().c_str());
  for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it)
    EXPECT_EQ(it.channel().type, Imf::HALF) << it.name();
  const char* names[] = {"rayleigh", "mie", "multiple"};
  for (size_t q = 0; q < 3; ++q)
    EXPECT_EQ(in.header().typedAttribute<Imf::DoubleAttribute>(std::string("atmolut.scale.") + names[q]).value(),
              scales[q]);
  EXPECT_EQ(scales[0], detail::half_storage_scale(0.9));  // Rayleigh's maximum is ~0.87
  int w = 0, h = 0;
  const auto planes = read_planes(d / kScatteringFile, w, h);
  for (size_t t = 0; t < size_t(w) * size_t(h); t += 37) {
    const float mie_b = set.scattering()->texels()[(t * 3 + 1) * 3 + 2];
    ASSERT_EQ(planes.at("mie.B")[t], detail::round_to_half(static_cast<float>(mie_b * scales[1])));
  }
  // The optical depth stays float32.
  Imf::InputFile od((d / kOpticalDepthFile).string().c_str());
  for (auto it = od.header().channels().begin(); it != od.header().channels().end(); ++it)
    EXPECT_EQ(it.channel().type, Imf::FLOAT);
  EXPECT_TRUE(same_bits(loaded.optical_depth().texels(), set.optical_depth().texels()));

  // The scaling keeps the dim twilight values: 11 bits down to ~4e-9 of each quantity's maximum,
  // and better than 2e-3 down to 1e-9 of it (the pattern reaches below that).
  const std::vector<float>& original = set.scattering()->texels();
  const std::vector<float>& back = loaded.scattering()->texels();
  double max[3] = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < original.size(); ++i) max[(i / 3) % 3] = std::max(max[(i / 3) % 3], double(original[i]));
  double worst_dim = 0.0;
  size_t dim_values = 0;
  for (size_t i = 0; i < original.size(); ++i) {
    const double v = original[i], err = std::fabs(double(back[i]) - v) / v, m = max[(i / 3) % 3];
    if (v >= 4e-9 * m) {
      ASSERT_LE(err, 0x1p-11) << i << " " << v;
    } else if (v >= 1e-9 * m) {
      worst_dim = std::max(worst_dim, err);
      ++dim_values;
    }
  }
  EXPECT_GT(dim_values, 100u);
  EXPECT_LE(worst_dim, 2e-3);
  EXPECT_GT(worst_dim, 0x1p-11);  // the dimmest are subnormal halves: a little coarser

  // Writing the loaded (rounded) set again changes nothing: same scales, same values.
  const fs::path d2 = dir_ / "again";
  write_lut_set(loaded, d2.string());
  const LutSet again = load_lut_set(d2.string());
  EXPECT_TRUE(same_bits(again.scattering()->texels(), loaded.scattering()->texels()));
  EXPECT_TRUE(same_bits(again.irradiance()->texels(), loaded.irradiance()->texels()));
  EXPECT_TRUE(same_bits(again.multiple_transfer()->texels(), loaded.multiple_transfer()->texels()));
  EXPECT_EQ(read_json(d2 / kManifestFile)["luts"][1]["scale"], read_json(d / kManifestFile)["luts"][1]["scale"]);
}

// A set sized by bake_to_error_budget: the manifest's size_search block, info's line, and a
// set without it (every earlier one) has no block and still loads.
TEST_F(InScatterExrTest, ManifestRecordsTheSizeSearch) {
  AtmosphereParams p = inscatter_params(StorageFormat::float32);
  p.scene.max_error = 0.005;
  const LutSet set = inscatter_set(p, all_tables(p));
  BakeReport report;
  report.size_search = {0.005, 0.0031, 0.0042, 2900, 9, 41.5, 123456, 654321};
  const fs::path d = dir_ / "searched";
  write_lut_set(set, d.string(), report);
  const json m = read_json(d / kManifestFile);
  const json& z = m["size_search"];
  EXPECT_EQ(z["max_error"], 0.005);
  EXPECT_EQ(z["radiance_p99"], 0.0031);
  EXPECT_EQ(z["radiance_p99_worst_part"], 0.0042);
  EXPECT_EQ(z["probe_views"], 2900);
  EXPECT_EQ(z["bakes"], 9);
  EXPECT_EQ(z["seconds"], 41.5);
  EXPECT_EQ(z["bytes"], 123456);
  EXPECT_EQ(z["default_bytes"], 654321);
  EXPECT_EQ(z["sizes"]["scattering"]["mu"], p.luts.scattering_mu);
  EXPECT_EQ(z["sizes"]["transmittance"]["r"], p.luts.transmittance_r);
  EXPECT_EQ(m["parameters"]["scene"]["max_error"], 0.005);
  EXPECT_EQ(load_lut_set(d.string(), p).params().scene.max_error, 0.005);
  EXPECT_CONTAINS(describe_baked(d.string()),
                  "size search: max_error 0.005, single-scattering radiance p99 0.0031 (worst part 0.0042) on 2900 probe "
                  "views, 9 bakes");

  const fs::path plain = full_set(inscatter_params(StorageFormat::float32), "plain");
  const json mp = read_json(plain / kManifestFile);
  EXPECT_FALSE(mp.contains("size_search"));
  EXPECT_FALSE(mp["parameters"]["scene"].contains("max_error"));
  EXPECT_EQ(load_lut_set(plain.string()).params().scene.max_error, 0.0);
}

TEST_F(InScatterExrTest, SetWithoutInScatterTables) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  const LutSet set = inscatter_set(p, {});
  const fs::path d = dir_ / "none";
  write_lut_set(set, d.string());
  EXPECT_FALSE(fs::exists(d / kScatteringFile));
  EXPECT_FALSE(fs::exists(d / kIrradianceFile));
  EXPECT_FALSE(fs::exists(d / kMultipleTransferFile));
  const json m = read_json(d / kManifestFile);
  EXPECT_EQ(m["luts"].size(), 1u);
  EXPECT_FALSE(m["modelled"].contains("scattering_domain"));
  EXPECT_EQ(m["modelled"]["lut_sizes"].size(), 1u);
  expect_same_tables(set, load_lut_set(d.string()), true);

  // A folder that held every table, rewritten with none: the old tables go with the old manifest.
  const fs::path full = full_set(p);
  write_lut_set(set, full.string());
  EXPECT_FALSE(fs::exists(full / kScatteringFile));
  EXPECT_FALSE(fs::exists(full / kMultipleTransferFile));
  const LutSet loaded = load_lut_set(full.string());
  EXPECT_FALSE(loaded.scattering());
  EXPECT_FALSE(loaded.irradiance());
  EXPECT_FALSE(loaded.multiple_transfer());
}

TEST_F(InScatterExrTest, SubsetOfTablesAndQuantities) {
  for (StorageFormat format : {StorageFormat::float32, StorageFormat::float16}) {
    const AtmosphereParams p = inscatter_params(format);
    InScatterTables t;
    t.scattering = make_scattering(p, {ScatteringQuantity::rayleigh});  // no mie, no multiple
    t.irradiance = make_sun_table(p, SunAngleTableKind::sky_irradiance);  // no multiple_transfer
    t.record.multiple_scattering = MultipleScattering::none;
    const LutSet set = inscatter_set(p, std::move(t));
    const fs::path d = dir_ / format_name_for_test(format);
    write_lut_set(set, d.string());
    EXPECT_FALSE(fs::exists(d / kMultipleTransferFile));
    const LutFileInfo info = read_lut_file_info((d / kScatteringFile).string());
    EXPECT_EQ(std::set<std::string>(info.channels.begin(), info.channels.end()),
              (std::set<std::string>{"rayleigh.B", "rayleigh.G", "rayleigh.R"}));
    const LutSet loaded = load_lut_set(d.string());
    expect_same_tables(set, loaded, format == StorageFormat::float16);
    EXPECT_EQ(loaded.scattering()->quantities(), std::vector<ScatteringQuantity>{ScatteringQuantity::rayleigh});
    EXPECT_EQ(loaded.scattering()->quantity_index(ScatteringQuantity::mie), -1);
  }
  // Mie and multiple without Rayleigh.
  const AtmosphereParams p = inscatter_params();
  InScatterTables t;
  t.scattering = make_scattering(p, {ScatteringQuantity::mie, ScatteringQuantity::multiple});
  const LutSet set = inscatter_set(p, std::move(t));
  write_lut_set(set, (dir_ / "mie").string());
  expect_same_tables(set, load_lut_set((dir_ / "mie").string()), false);
}

// A table of one altitude has r = 1 whatever params.luts.scattering_r says.
TEST_F(InScatterExrTest, OneAltitudeScatteringTable) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  ASSERT_NE(p.luts.scattering_r, 1);
  InScatterTables t;
  t.scattering = make_scattering(p, kAll, true);
  const LutSet set = inscatter_set(p, std::move(t));
  const fs::path d = dir_ / "one";
  write_lut_set(set, d.string());
  EXPECT_EQ(read_lut_file_info((d / kScatteringFile).string()).axes, "nu=4,mu_s=8,mu=16,r=1");
  EXPECT_EQ(read_json(d / kManifestFile)["luts"][1]["axes"]["r"], 1);
  expect_same_tables(set, load_lut_set(d.string()), true);
  // A one-altitude file that claims more r texels is refused.
  rewrite_exr(d / kScatteringFile, set_string("atmolut.axes", "nu=4,mu_s=8,mu=8,r=2"));
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "but the parameters ask for nu=4,mu_s=8,mu=16,r=1");
}

TEST_F(InScatterExrTest, SingleFileApi) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  const ScatteringLut s = make_scattering(p, kAll);
  const fs::path f = dir_ / "s.exr";
  write_scattering_exr(s, p, f.string());
  expect_same_scattering(s, read_scattering_exr(f.string(), p), true);
  const SunAngleTable irr = make_sun_table(p, SunAngleTableKind::sky_irradiance);
  const fs::path g = dir_ / "i.exr";
  write_sun_angle_exr(irr, p, g.string());
  expect_same_sun_table(irr, read_sun_angle_exr(g.string(), p, SunAngleTableKind::sky_irradiance), true);
  EXPECT_TRUE(temporaries_in(dir_).empty());
  const LutFileInfo info = read_lut_file_info(f.string());
  EXPECT_EQ(info.format, "float16");
  EXPECT_EQ(info.values.at("r_min"), s.domain().r_min);
  EXPECT_GT(info.values.at("scale.mie"), info.values.at("scale.rayleigh"));  // Mie is dimmer
  // The wrong kind for the slot.
  EXPECT_CONTAINS(error_of([&] { read_sun_angle_exr(g.string(), p, SunAngleTableKind::multiple_transfer); }),
                  "wrong kind");
}

// ------------------------------------------------------------------------------ the manifest

TEST_F(InScatterExrTest, ManifestDescribesEveryTable) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  const LutSet set = inscatter_set(p, all_tables(p));
  const fs::path d = dir_ / "m";
  BakeReport report;
  report.optical_depth_bake_seconds = 0.5;
  write_lut_set(set, d.string(), report);
  const json m = read_json(d / kManifestFile);
  EXPECT_EQ(m["format_version"], kFileFormatVersion);
  ASSERT_EQ(m["luts"].size(), 4u);
  const json& od = m["luts"][0];
  EXPECT_EQ(od["kind"], "optical_depth");
  EXPECT_EQ(od["format"], "float32");  // always
  EXPECT_EQ(od["bytes_on_disk"], fs::file_size(d / kOpticalDepthFile));

  const json& s = m["luts"][1];
  EXPECT_EQ(s["file"], kScatteringFile);
  EXPECT_EQ(s["kind"], "scattering");
  EXPECT_EQ(std::string(s["parametrization"]).rfind("atmolut-scattering-v1: ", 0), 0u);
  EXPECT_EQ(s["axes"], json({{"nu", 4}, {"mu_s", 8}, {"mu", 16}, {"r", 6}}));
  EXPECT_EQ(s["axes_order"], json({"nu", "mu_s", "mu", "r"}));
  EXPECT_EQ(s["width"], 32);
  EXPECT_EQ(s["height"], 96);
  EXPECT_EQ(s["format"], "float16");
  ASSERT_EQ(s["channels"].size(), 9u);
  EXPECT_EQ(s["channels"][0]["name"], "rayleigh.R");
  EXPECT_EQ(s["channels"][0]["meaning"],
            "single-scattered Rayleigh light without its phase function, unit solar irradiance, per sr");
  EXPECT_EQ(s["channels"][0]["wavelength_nm"], 680.0);
  EXPECT_EQ(s["channels"][4]["name"], "mie.G");
  EXPECT_EQ(s["channels"][8]["name"], "multiple.B");
  EXPECT_EQ(s["channels"][8]["meaning"], "orders >= 2 including ground-reflected light, unit solar irradiance, per sr");
  std::vector<double> scales;
  half_rounded(set.scattering()->texels(), 3, &scales);
  EXPECT_EQ(s["scale"]["rayleigh"], scales[0]);
  EXPECT_EQ(s["scale"]["mie"], scales[1]);
  EXPECT_EQ(s["scale"]["multiple"], scales[2]);
  EXPECT_EQ(s["bytes"], 32 * 96 * 9 * 4);
  EXPECT_EQ(s["bytes_on_disk"], fs::file_size(d / kScatteringFile));
  EXPECT_EQ(s["domain"]["r_min"], set.scattering()->domain().r_min);
  EXPECT_EQ(s["domain"]["mu_s_min"], set.scattering()->domain().mu_s_min);
  EXPECT_EQ(s["bake_seconds"], 1.25);
  EXPECT_EQ(s["multiple_bake_seconds"], 2.5);

  const json& irr = m["luts"][2];
  EXPECT_EQ(irr["kind"], "irradiance");
  EXPECT_EQ(irr["file"], kIrradianceFile);
  EXPECT_EQ(irr["parametrization"],
            "x_r = rho / H over the shell, x_mu_s affine in mu_s / (1 + |mu_s|) over [mu_s_min, 1], texel-centre rule; blended in "
            "log space");
  EXPECT_EQ(irr["axes"], json({{"mu_s", 8}, {"r", 4}}));
  EXPECT_EQ(irr["channels"][1]["name"], "irradiance.G");
  EXPECT_EQ(irr["channels"][1]["meaning"],
            "sky irradiance on a horizontal surface (no direct sun), unit solar irradiance");
  EXPECT_EQ(irr["mu_s_min"], -0.25);
  EXPECT_EQ(irr["bake_seconds"], 0.375);
  EXPECT_TRUE(irr["scale"].contains("irradiance"));
  const json& mt = m["luts"][3];
  EXPECT_EQ(mt["kind"], "multiple_transfer");
  EXPECT_EQ(mt["axes"], json({{"mu_s", 6}, {"r", 5}}));
  EXPECT_EQ(mt["channels"][2]["meaning"],
            "Hillaire 2020 Psi_ms: the mean over the sphere of the light of the orders, per unit scattering coefficient");
  EXPECT_EQ(mt["channels"][3]["name"], "transfer_up.R");
  EXPECT_EQ(mt["channels"].size(), size_t(3 * kTransferQuantities));
  EXPECT_EQ(mt["bake_seconds"], 2.5);
  EXPECT_EQ(mt["bytes"], 6 * 5 * 3 * kTransferQuantities * 4);

  const json& mod = m["modelled"];
  EXPECT_EQ(mod["components"], json({"rayleigh", "mie", "ozone"}));
  EXPECT_EQ(mod["multiple_scattering"]["mode"], "exact");
  EXPECT_EQ(mod["multiple_scattering"]["orders"], 5);
  const json& dom = mod["scattering_domain"];
  EXPECT_EQ(dom["r_min"], p.bottom_radius);
  EXPECT_EQ(dom["r_max"], p.top_radius);
  EXPECT_EQ(dom["camera_altitude_max_m"], p.top_radius - p.bottom_radius);
  EXPECT_NEAR(dom["max_sun_zenith_deg"].get<double>(), 102.0, 1e-9);
  EXPECT_EQ(mod["lut_sizes"]["scattering"], s["axes"]);
  EXPECT_EQ(mod["lut_sizes"]["optical_depth"], json({{"mu", 32}, {"r", 16}}));
  EXPECT_EQ(mod["lut_sizes"]["multiple_transfer"], mt["axes"]);
  EXPECT_EQ(m["bake_seconds"]["optical_depth"], 0.5);  // the report's, over the record's
  EXPECT_EQ(m["bake_seconds"]["multiple_scattering"], 2.5);
  EXPECT_EQ(load_lut_set(d.string()).record().optical_depth_seconds, 0.5);
}

TEST_F(InScatterExrTest, DescribeListsTheNewTables) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  const fs::path d = full_set(p);
  const std::string text = describe_baked(d.string());
  for (const char* part : {"scattering.exr", "kind: scattering", "axes: nu=4, mu_s=8, mu=16, r=6 (width 32, height 96)",
                           "rayleigh.R: single-scattered Rayleigh", "multiple.B", "(float16)", "on disk",
                           "float16 scales: ", "irradiance.exr", "kind: irradiance", "axes: mu_s=8, r=4",
                           "multiple_transfer.exr", "kind: multiple_transfer", "axes: mu_s=6, r=5",
                           "multiple scattering: exact, orders 5", "scattering domain: camera radii",
                           "bake time: 1.25 s", "multiple-scattering bake time: 2.5 s", "format: float16",
                           "axes: nu=4,mu_s=8,mu=16,r=6", "size: 32 x 96"})
    EXPECT_CONTAINS(text, part);
  EXPECT_CONTAINS(text, std::to_string(32 * 96 * 9 * 4));
  const std::string file_text = describe_baked((d / kScatteringFile).string());
  EXPECT_CONTAINS(file_text, "kind: scattering");
  EXPECT_CONTAINS(file_text, "format: float16");
  EXPECT_CONTAINS(file_text, "float16 scales: mie 2^");
  EXPECT_CONTAINS(file_text, "rayleigh 2^15");
  EXPECT_CONTAINS(file_text, "r_min");
}

// ------------------------------------------------------------------------------ refusals

TEST_F(InScatterExrTest, WrongKind) {
  const AtmosphereParams p = inscatter_params();
  const fs::path d = full_set(p);
  rewrite_exr(d / kScatteringFile, set_string("atmolut.kind", "irradiance"));
  std::string msg = load_error(d, d / kScatteringFile);
  EXPECT_CONTAINS(msg, "wrong kind");
  EXPECT_CONTAINS(msg, "\"irradiance\", expected \"scattering\"");
  // One table's file in another's place.
  const fs::path d2 = full_set(p, "swapped");
  fs::copy_file(d2 / kIrradianceFile, d2 / kMultipleTransferFile, fs::copy_options::overwrite_existing);
  msg = load_error(d2, d2 / kMultipleTransferFile);
  EXPECT_CONTAINS(msg, "\"irradiance\", expected \"multiple_transfer\"");
  // The optical-depth reader refuses an in-scatter file.
  EXPECT_CONTAINS(error_of([&] { read_optical_depth_exr((d2 / kIrradianceFile).string(), p); }), "wrong kind");
}

TEST_F(InScatterExrTest, WrongAxes) {
  const AtmosphereParams p = inscatter_params();
  {
    // Same image, other split of its width: the parameters ask for nu=4, mu_s=8.
    const fs::path d = full_set(p, "a");
    rewrite_exr(d / kScatteringFile, set_string("atmolut.axes", "nu=8,mu_s=4,mu=16,r=6"));
    const std::string msg = load_error(d, d / kScatteringFile);
    EXPECT_CONTAINS(msg, "axes nu=8,mu_s=4,mu=16,r=6, but the parameters ask for nu=4,mu_s=8,mu=16,r=6");
  }
  {
    const fs::path d = full_set(p, "b");
    rewrite_exr(d / kScatteringFile, set_string("atmolut.axes", "nu=4,mu_s=8,mu=16,r=7"));
    EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "do not match the image size 32 x 96");
    rewrite_exr(d / kScatteringFile, set_string("atmolut.axes", "mu=16,r=6"));
    EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "not of the form nu=N,mu_s=N,mu=N,r=N");
  }
  {
    // Parameters that ask for other sizes (a consistent folder baked for them is another hash).
    const fs::path d = full_set(p, "c");
    AtmosphereParams q = p;
    q.luts.scattering_mu = 32;
    EXPECT_CONTAINS(error_of([&] { read_scattering_exr((d / kScatteringFile).string(), q); }),
                    "but the parameters ask for nu=4,mu_s=8,mu=32,r=6");
    q = p;
    q.luts.irradiance_r = 8;
    EXPECT_CONTAINS(error_of([&] { read_sun_angle_exr((d / kIrradianceFile).string(), q,
                                                      SunAngleTableKind::sky_irradiance); }),
                    "axes mu_s=8,r=4, but the parameters ask for mu_s=8,r=8");
  }
  {
    // multiple_transfer has no size in the parameters: the manifest's axes decide.
    const fs::path d = full_set(p, "d");
    json m = read_json(d / kManifestFile);
    m["luts"][3]["axes"]["mu_s"] = 7;
    write_json(d / kManifestFile, m);
    EXPECT_CONTAINS(load_error(d, d / kMultipleTransferFile), "axes mu_s=6,r=5, but the manifest lists mu_s=7,r=5");
    m["luts"][3].erase("axes");
    write_json(d / kManifestFile, m);
    EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "missing key \"luts[3].axes\"");
  }
}

TEST_F(InScatterExrTest, MissingChannel) {
  for (StorageFormat format : {StorageFormat::float32, StorageFormat::float16}) {
    const AtmosphereParams p = inscatter_params(format);
    const fs::path d = full_set(p, format_name_for_test(format));
    const std::string whole = read_bytes(d / kScatteringFile);
    rewrite_exr(d / kScatteringFile, drop_channels({"mie.G"}));
    std::string msg = load_error(d, d / kScatteringFile);
    EXPECT_CONTAINS(msg, "missing channel mie.G");
    // A whole quantity gone: the file alone is a valid table, but the manifest lists it.
    write_bytes(d / kScatteringFile, whole);
    rewrite_exr(d / kScatteringFile, drop_channels({"mie.R", "mie.G", "mie.B"}));
    EXPECT_EQ(read_scattering_exr((d / kScatteringFile).string(), p).quantities(),
              (std::vector<ScatteringQuantity>{ScatteringQuantity::rayleigh, ScatteringQuantity::multiple}));
    msg = load_error(d, d / kScatteringFile);
    EXPECT_CONTAINS(msg, "missing channel mie.B, mie.G, mie.R that the manifest lists");
    // An unknown channel.
    write_bytes(d / kScatteringFile, whole);
    rewrite_exr(d / kScatteringFile, [&](Imf::Header& h) {
      h.channels().insert("ozone.R", Imf::Channel(format == StorageFormat::float16 ? Imf::HALF : Imf::FLOAT));
    });
    EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "unexpected channel ozone.R");
    // The 2D tables.
    rewrite_exr(d / kIrradianceFile, drop_channels({"irradiance.B"}));
    EXPECT_CONTAINS(error_of([&] {
                      read_sun_angle_exr((d / kIrradianceFile).string(), p, SunAngleTableKind::sky_irradiance);
                    }),
                    "missing channel irradiance.B");
    // A float16 file without its scale.
    if (format == StorageFormat::float16) {
      write_bytes(d / kScatteringFile, whole);
      rewrite_exr(d / kScatteringFile, erase_attribute("atmolut.scale.multiple"));
      EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "missing header attribute atmolut.scale.multiple (double)");
    }
  }
}

TEST_F(InScatterExrTest, WrongPixelType) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float32);
  const fs::path d = full_set(p);
  rewrite_exr(d / kIrradianceFile, all_channels_as(Imf::HALF));
  EXPECT_CONTAINS(load_error(d, d / kIrradianceFile), "is float16, but the parameters ask for float32");
}

TEST_F(InScatterExrTest, MismatchedHash) {
  const AtmosphereParams p = inscatter_params();
  for (const char* file : {kScatteringFile, kIrradianceFile, kMultipleTransferFile}) {
    const fs::path d = full_set(p, file);
    rewrite_exr(d / file, set_string("atmolut.params_hash", params_hash_hex(other_params())));
    const std::string msg = load_error(d, d / file);
    EXPECT_CONTAINS(msg, "baked for other parameters");
    EXPECT_CONTAINS(msg, params_hash_hex(other_params()));
  }
  // A whole consistent set for other parameters, one table of this set dropped in.
  const fs::path mine = full_set(p, "mine");
  AtmosphereParams q = p;
  q.mie->g = 0.7;
  const fs::path theirs = dir_ / "theirs";
  write_lut_set(LutSet(q, bake_optical_depth_lut(q), all_tables(q)), theirs.string());
  fs::copy_file(mine / kScatteringFile, theirs / kScatteringFile, fs::copy_options::overwrite_existing);
  EXPECT_CONTAINS(load_error(theirs, theirs / kScatteringFile), "baked for other parameters");
}

TEST_F(InScatterExrTest, WrongDomain) {
  const AtmosphereParams p = inscatter_params();
  const fs::path d = full_set(p);
  const std::string whole = read_bytes(d / kScatteringFile);
  rewrite_exr(d / kScatteringFile, set_double("atmolut.bottom_radius", 6371e3));
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "baked for radii [6.371e+06, 6.42e+06] m");
  write_bytes(d / kScatteringFile, whole);
  rewrite_exr(d / kScatteringFile, set_double("atmolut.r_min", p.bottom_radius + 10.0));
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "domain r_min 6.36001e+06, but the manifest lists 6.36e+06");
  write_bytes(d / kScatteringFile, whole);
  rewrite_exr(d / kScatteringFile, erase_attribute("atmolut.r_max"));
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "missing header attribute atmolut.r_max");
  write_bytes(d / kScatteringFile, whole);
  rewrite_exr(d / kScatteringFile, set_double("atmolut.r_min", p.top_radius + 10.0));
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "radius range outside the shell");
  write_bytes(d / kScatteringFile, whole);
  rewrite_exr(d / kMultipleTransferFile, set_double("atmolut.mu_s_min", -0.4));
  EXPECT_CONTAINS(load_error(d, d / kMultipleTransferFile), "domain mu_s_min -0.4, but the manifest lists -0.5");
}

TEST_F(InScatterExrTest, TruncatedFiles) {
  const AtmosphereParams p = inscatter_params(StorageFormat::float16);
  const fs::path d = full_set(p);
  for (const char* file : {kScatteringFile, kIrradianceFile, kMultipleTransferFile}) {
    const fs::path f = d / file;
    const std::string whole = read_bytes(f);
    for (size_t size : {whole.size() / 2, whole.size() - 1, whole.size() * 9 / 10, size_t(20)}) {
      write_bytes(f, whole);
      fs::resize_file(f, size);
      const std::string msg = load_error(d, f);
      EXPECT_CONTAINS(msg, "truncated") << file << " at size " << size << " of " << whole.size();
    }
    write_bytes(f, whole);
    fs::remove(f);
    EXPECT_CONTAINS(load_error(d, f), "not found");
    write_bytes(f, whole);
  }
  expect_same_tables(inscatter_set(p, all_tables(p)), load_lut_set(d.string()), true);
}

TEST_F(InScatterExrTest, CorruptedValues) {
  const AtmosphereParams p = inscatter_params();
  const fs::path d = full_set(p);
  const std::string whole = read_bytes(d / kScatteringFile);
  // Texel (nu 1, mu_s 2, mu 3, r 4): x = 1 * 8 + 2, y = 4 * 16 + 3.
  for (float bad : {-1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    rewrite_exr(d / kScatteringFile, [](Imf::Header&) {}, [bad](const std::string& c, int x, int y, float v) {
      return c == "mie.G" && x == 10 && y == 67 ? bad : v;
    });
    const std::string msg = load_error(d, d / kScatteringFile);
    EXPECT_CONTAINS(msg, "corrupted: mie.G at (nu 1, mu_s 2, mu 3, r 4)");
  }
  write_bytes(d / kScatteringFile, whole);
  rewrite_exr(d / kIrradianceFile, [](Imf::Header&) {}, [](const std::string& c, int x, int y, float v) {
    return c == "irradiance.R" && x == 5 && y == 2 ? -2.0f : v;
  });
  EXPECT_CONTAINS(load_error(d, d / kIrradianceFile), "corrupted: irradiance.R at (mu_s 5, r 2)");
}

TEST_F(InScatterExrTest, ManifestEntryMismatches) {
  const AtmosphereParams p = inscatter_params();
  const fs::path d = full_set(p);
  const json good = read_json(d / kManifestFile);
  json m = good;
  m["luts"][1]["format"] = "float16";
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "stored as float32, but the manifest says float16");
  m = good;
  m["luts"][1]["channels"].erase(4);  // mie.G
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(load_error(d, d / kScatteringFile), "channel mie.G is not listed in the manifest");
  m = good;
  m["luts"].push_back(good["luts"][2]);
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "lists more than one \"irradiance\" LUT");
  m = good;
  m["luts"][1].erase("domain");
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "missing key \"luts[1].domain\"");
  m = good;
  m["modelled"]["multiple_scattering"]["orders"] = "many";
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }), "\"modelled.multiple_scattering.orders\"");
  m = good;
  m["modelled"]["multiple_scattering"]["mode"] = "approximate";
  write_json(d / kManifestFile, m);
  EXPECT_CONTAINS(error_of([&] { load_lut_set(d.string()); }),
                  "\"modelled.multiple_scattering.mode\" must be one of none, fast, exact");
  // A kind this build does not know is skipped; an entry removed means its table is not loaded.
  m = good;
  m["luts"][3]["kind"] = "aerial_perspective";
  write_json(d / kManifestFile, m);
  EXPECT_FALSE(load_lut_set(d.string()).multiple_transfer());
}

TEST_F(InScatterExrTest, RefusesToWriteMismatchedTables) {
  const AtmosphereParams p = inscatter_params();
  AtmosphereParams q = p;
  q.luts.scattering_nu = 8;
  const fs::path d = dir_ / "refused";
  // Sizes other than the parameters ask for.
  std::string msg = error_of([&] { write_lut_set(LutSet(q, inscatter_optical_depth(), all_tables(p)), d.string()); });
  EXPECT_CONTAINS(msg, (d / kScatteringFile).string());
  EXPECT_CONTAINS(msg, "refusing to write axes nu=4,mu_s=8,mu=16,r=6 for parameters that ask for nu=8");
  EXPECT_FALSE(fs::exists(d / kManifestFile));
  q = p;
  q.luts.irradiance_mu_s = 16;
  msg = error_of([&] { write_sun_angle_exr(make_sun_table(p, SunAngleTableKind::sky_irradiance), q, (dir_ / "i.exr").string()); });
  EXPECT_CONTAINS(msg, "refusing to write axes mu_s=8,r=4");
  // A table in the wrong slot.
  InScatterTables t;
  t.irradiance = make_sun_table(p, SunAngleTableKind::multiple_transfer);
  msg = error_of([&] { write_lut_set(inscatter_set(p, std::move(t)), d.string()); });
  EXPECT_CONTAINS(msg, (d / kIrradianceFile).string());
  EXPECT_CONTAINS(msg, "refusing to write a \"multiple_transfer\" table as the \"irradiance\" table");
  // Values that are not finite and >= 0.
  InScatterTables bad = all_tables(p);
  std::vector<float> texels = bad.scattering->texels();
  texels[17] = std::numeric_limits<float>::quiet_NaN();
  bad.scattering = ScatteringLut(bad.scattering->domain(), bad.scattering->sizes(), kAll, texels);
  EXPECT_CONTAINS(error_of([&] { write_lut_set(inscatter_set(p, std::move(bad)), d.string()); }),
                  "refusing to write a value that is not finite and >= 0");
  // Other radii.
  AtmosphereParams r = p;
  r.bottom_radius = 6371e3;
  r.top_radius = 6431e3;
  EXPECT_CONTAINS(error_of([&] { write_scattering_exr(make_scattering(p, kAll), r, (dir_ / "s.exr").string()); }),
                  "refusing to write a scattering table for radii");
  EXPECT_FALSE(fs::exists(d / kManifestFile));
  EXPECT_TRUE(temporaries_in(dir_).empty());
}

// A folder of this build's format before the in-scatter tables (no "modelled", no
// "bake_seconds") still loads, with the default record.
TEST_F(InScatterExrTest, ManifestWithoutModelledLoads) {
  const fs::path d = good_set();
  json m = read_json(d / kManifestFile);
  m.erase("modelled");
  m.erase("bake_seconds");
  m["luts"][0]["bake_seconds"] = 0.75;
  write_json(d / kManifestFile, m);
  const LutSet loaded = load_lut_set(d.string());
  EXPECT_FALSE(loaded.scattering());
  EXPECT_EQ(loaded.record().multiple_scattering, BakeRecord{}.multiple_scattering);
  EXPECT_EQ(loaded.record().optical_depth_seconds, 0.75);
}


// An exact set's orders of scattering are a table of their own (multiple.exr), the scattering
// table's layout at multiple_table_sizes: it round-trips, the manifest lists it, and a file
// whose axes or quantities do not fit is refused with its name.
TEST_F(InScatterExrTest, MultipleTableRoundTrips) {
  for (StorageFormat format : {StorageFormat::float32, StorageFormat::float16}) {
    const AtmosphereParams p = inscatter_params(format);
    InScatterTables t = all_tables(p);
    t.scattering = make_scattering(p, {ScatteringQuantity::rayleigh, ScatteringQuantity::mie});
    const ScatteringSizes z = multiple_table_sizes(p, false);
    EXPECT_EQ(z.nu, std::min(8, 4 * p.luts.scattering_nu));
    EXPECT_EQ(z.mu_s, std::min(32, 4 * p.luts.scattering_mu_s));
    const size_t texels = size_t(z.nu) * size_t(z.mu_s) * size_t(z.mu) * size_t(z.r);
    t.multiple = ScatteringLut(t.scattering->domain(), z, {ScatteringQuantity::multiple, ScatteringQuantity::multiple_mie},
                               pattern_texels(texels, 2));
    const LutSet set = inscatter_set(p, std::move(t));
    const fs::path d = dir_ / (format == StorageFormat::float16 ? "multiple16" : "multiple32");
    write_lut_set(set, d.string());
    ASSERT_TRUE(fs::is_regular_file(d / kMultipleFile));
    const LutSet loaded = load_lut_set(d.string());
    expect_same_tables(set, loaded, format == StorageFormat::float16);
    const LutFileInfo info = read_lut_file_info((d / kMultipleFile).string());
    EXPECT_EQ(info.kind, "multiple");
    EXPECT_EQ(info.axes, "nu=" + std::to_string(z.nu) + ",mu_s=" + std::to_string(z.mu_s) + ",mu=" + std::to_string(z.mu) +
                             ",r=" + std::to_string(z.r));
    const json m = read_json(d / kManifestFile);
    bool listed = false;
    for (const json& l : m["luts"])
      if (l["file"] == kMultipleFile) {
        listed = true;
        EXPECT_EQ(l["kind"], "multiple");
        EXPECT_EQ(l["channels"].size(), 6u);
        EXPECT_EQ(l["axes"]["mu_s"], z.mu_s);
        EXPECT_EQ(l["bytes_on_disk"], fs::file_size(d / kMultipleFile));
      }
    EXPECT_TRUE(listed);
    // The single-file API, and a file of the scattering table's sizes is refused.
    const fs::path f = d / "alone.exr";
    write_multiple_exr(*set.multiple(), p, f.string());
    expect_same_scattering(*set.multiple(), read_multiple_exr(f.string(), p), format == StorageFormat::float16);
    EXPECT_CONTAINS(error_of([&] { write_multiple_exr(*set.scattering(), p, f.string()); }), "refusing to write");
    EXPECT_CONTAINS(error_of([&] { read_scattering_exr(f.string(), p); }), "wrong kind");
    rewrite_exr(d / kMultipleFile, set_string("atmolut.axes", "nu=4,mu_s=8,mu=16,r=6"));
    EXPECT_CONTAINS(load_error(d, d / kMultipleFile), "axes nu=4,mu_s=8,mu=16,r=6");
    // Orders in both tables would be counted twice: such a set is refused.
    InScatterTables both = all_tables(p);  // its scattering table holds multiple
    both.multiple = *set.multiple();
    EXPECT_CONTAINS(error_of([&] { inscatter_set(p, std::move(both)); }), "both in the scattering table and in the multiple");
  }
}

// Order 2's kernel-free Mie-by-Mie light (multiple_mie) is a fourth quantity of the scattering
// table: it round-trips with the others, after them in the file, and the manifest says what it is.
TEST_F(InScatterExrTest, MultipleMieQuantityRoundTrips) {
  const AtmosphereParams p = inscatter_params();
  InScatterTables t = all_tables(p);
  t.scattering = make_scattering(p, {ScatteringQuantity::rayleigh, ScatteringQuantity::mie, ScatteringQuantity::multiple,
                                     ScatteringQuantity::multiple_mie});
  const LutSet set = inscatter_set(p, std::move(t));
  const fs::path d = dir_ / "multiple_mie";
  write_lut_set(set, d.string());
  const LutSet loaded = load_lut_set(d.string());
  expect_same_tables(set, loaded, false);
  ASSERT_EQ(loaded.scattering()->quantities().size(), 4u);
  EXPECT_EQ(loaded.scattering()->quantities()[3], ScatteringQuantity::multiple_mie);
  const json m = read_json(d / kManifestFile);
  const json& s = m["luts"][1];
  ASSERT_EQ(s["channels"].size(), 12u);
  EXPECT_EQ(s["channels"][9]["name"], "multiple_mie.R");
  EXPECT_NE(std::string(s["channels"][9]["meaning"]).find("without its kernel"), std::string::npos);
}

}  // namespace
}  // namespace atmolut
