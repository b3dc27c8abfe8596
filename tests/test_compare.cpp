// atmolut compare: CIEDE2000 against Sharma, Wu and Dalal's (2005) published test pairs, and the
// comparison of known images: identical, a known offset, one NaN pixel, mismatched sizes.
#include <cmath>
#include <filesystem>
#include <functional>
#include <unistd.h>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <atmolut/error.h>

#include "compare.h"

namespace atmolut::cli {
namespace {

namespace fs = std::filesystem;

TEST(Compare, Ciede2000MatchesSharmasTestPairs) {
  struct Pair {
    Lab p, q;
    double delta_e;
  };
  const Pair pairs[] = {{{50.0, 2.6772, -79.7751}, {50.0, 0.0, -82.7485}, 2.0425},
                        {{50.0, 0.0, 0.0}, {50.0, -1.0, 2.0}, 2.3669},
                        {{50.0, 2.5, 0.0}, {50.0, 3.2972, 0.0}, 1.0000},
                        {{50.0, 2.5, 0.0}, {73.0, 25.0, -18.0}, 27.1492}};
  for (const Pair& pair : pairs) {
    EXPECT_NEAR(ciede2000(pair.p, pair.q), pair.delta_e, 1e-4);
    EXPECT_NEAR(ciede2000(pair.q, pair.p), pair.delta_e, 1e-4);  // symmetric
  }
  const Lab white = lab_from_srgb(1.0, 1.0, 1.0);
  EXPECT_NEAR(white.L, 100.0, 1e-3);
  EXPECT_NEAR(white.a, 0.0, 1e-3);
  EXPECT_NEAR(white.b, 0.0, 1e-3);
}

fs::path write_exr(const std::string& name, int width, int height, const std::function<float(int, int, int)>& value) {
  const fs::path path = fs::temp_directory_path() / ("atmolut_compare_" + std::to_string(::getpid()) + "_" + name);
  Imf::Header header(width, height);
  const char* names[] = {"R", "G", "B"};
  for (const char* c : names) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
  std::vector<std::vector<float>> planes(3, std::vector<float>(size_t(width) * height));
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) planes[c][size_t(y) * width + x] = value(x, y, c);
  Imf::OutputFile out(path.string().c_str(), header);
  Imf::FrameBuffer fb;
  for (int c = 0; c < 3; ++c)
    fb.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes[c].data()), sizeof(float),
                                   sizeof(float) * size_t(width)));
  out.setFrameBuffer(fb);
  out.writePixels(height);
  return path;
}

// A sky-like gradient of radiance over the sun's colour.
float sky(int x, int y, int c) { return 0.02f * (1.0f + 0.5f * float(c)) * (1.0f + 0.01f * float(x + 3 * y)); }

TEST(Compare, IdenticalOffsetAndNonFiniteImages) {
  const fs::path ref = write_exr("ref.exr", 40, 30, sky);
  const fs::path same = write_exr("same.exr", 40, 30, sky);
  const fs::path off = write_exr("off.exr", 40, 30, [](int x, int y, int c) { return 1.02f * sky(x, y, c); });
  const fs::path nan = write_exr("nan.exr", 40, 30, [](int x, int y, int c) {
    return x == 7 && y == 5 ? std::numeric_limits<float>::quiet_NaN() : sky(x, y, c);
  });
  const fs::path small = write_exr("small.exr", 20, 30, sky);
  const fs::path heat = fs::temp_directory_path() / ("atmolut_compare_" + std::to_string(::getpid()) + "_heat.png");

  CompareOptions o;
  o.exposure = 10.0;
  o.reference_path = ref.string();
  o.test_path = same.string();
  CompareResult r = compare_images(o);
  EXPECT_EQ(r.non_finite, 0u);
  EXPECT_EQ(r.max, 0.0);
  EXPECT_EQ(r.delta_e_max, 0.0);
  EXPECT_EQ(r.within_delta_e_1, 1.0);

  o.test_path = off.string();
  o.heatmap_path = heat.string();
  r = compare_images(o);
  EXPECT_NEAR(r.mean, 0.02, 1e-6);  // 2 % of every channel of every pixel
  EXPECT_NEAR(r.p99, 0.02, 1e-6);
  EXPECT_NEAR(r.max, 0.02, 1e-6);
  EXPECT_GT(r.delta_e_p50, 0.05);   // a visible but small shift at exposure 10
  EXPECT_LT(r.delta_e_max, 1.0);
  EXPECT_TRUE(fs::exists(heat));

  o.test_path = nan.string();
  o.heatmap_path.clear();
  r = compare_images(o);
  EXPECT_EQ(r.non_finite, 1u);
  EXPECT_TRUE(std::isinf(r.max));
  EXPECT_EQ(r.p99, 0.0);  // the finite pixels are exact

  o.test_path = small.string();
  EXPECT_THROW(compare_images(o), Error);
  o.test_path = (fs::temp_directory_path() / "atmolut_compare_missing.exr").string();
  EXPECT_THROW(compare_images(o), Error);
  o.reference_path = nan.string();  // a reference with a NaN is refused
  o.test_path = ref.string();
  EXPECT_THROW(compare_images(o), Error);
  for (const fs::path& p : {ref, same, off, nan, small, heat}) fs::remove(p);
}

}  // namespace
}  // namespace atmolut::cli
