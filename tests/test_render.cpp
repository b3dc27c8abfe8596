// atmolut render's pictures: by the tables against the reference on whole views (the issue's
// bound: p99 relative error <= 1 %, CIEDE2000 <= 1 on 99 % of pixels), and the same image for
// any thread count.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include <atmolut/bake.h>
#include <atmolut/exr.h>

#include "commands.h"
#include "compare.h"

namespace atmolut {
namespace {

namespace fs = std::filesystem;

// Earth's tables for single scattering, baked once into a scratch folder.
const std::string& earth_single_dir() {
  static const std::string dir = [] {
    const fs::path d = fs::temp_directory_path() / ("atmolut_render_test_" + std::to_string(::getpid()));
    AtmosphereParams p = preset("earth");
    p.scene.multiple_scattering = MultipleScattering::none;
    write_lut_set(bake(p), d.string());
    return d.string();
  }();
  return dir;
}

std::string scratch(const std::string& name) {
  return (fs::temp_directory_path() / ("atmolut_render_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string render(cli::RenderOptions o, const std::string& name, bool luts = true) {
  o.out_path = scratch(name);
  o.progress = false;
  std::ostringstream log;
  cli::run_render(preset("earth"), luts ? std::optional(earth_single_dir()) : std::nullopt, o, log);
  return o.out_path;
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

class RenderAgainstReference : public testing::TestWithParam<const char*> {};

TEST_P(RenderAgainstReference, LutMeetsTheImageBound) {
  cli::RenderOptions o;
  o.view = GetParam();
  o.size = o.view == "twilight" ? "32x18" : "48x27";
  o.method = "lut";
  const std::string lut = render(o, o.view + "_lut.exr");
  o.method = "reference";
  const std::string ref = render(o, o.view + "_ref.exr");
  cli::CompareOptions c;
  c.reference_path = ref;
  c.test_path = lut;
  const cli::CompareResult r = cli::compare_images(c);
  EXPECT_EQ(r.non_finite, 0u);
  EXPECT_LE(r.p99, 0.01) << "mean " << r.mean << " max " << r.max;
  EXPECT_GE(r.within_delta_e_1, 0.99) << "CIEDE2000 p99 " << r.delta_e_p99;
  // The images are not both black: the reference has light to compare.
  EXPECT_GT(r.exposure, 0.0);
  for (const std::string& f : {lut, ref}) fs::remove(f);
}

// The horizon with the sun on it, twilight (the sun 6 degrees down) and the limb from orbit.
INSTANTIATE_TEST_SUITE_P(Views, RenderAgainstReference, testing::Values("sunset", "twilight", "orbit-400km"),
                         [](const testing::TestParamInfo<const char*>& param) {
                           std::string n = param.param;
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

TEST(Render, TheSameImageForOneAndTwoThreads) {
  cli::RenderOptions o;
  o.view = "sunset";
  o.size = "64x36";
  // The pixels (an EXR's header holds its date): compare's difference is exactly 0.
  auto same_pixels = [](const std::string& a, const std::string& b) {
    cli::CompareOptions c;
    c.reference_path = a;
    c.test_path = b;
    const cli::CompareResult r = cli::compare_images(c);
    return r.non_finite == 0 && r.max == 0.0;
  };
  for (const char* ext : {".exr", ".png"}) {
    o.threads = 1;
    const std::string one = render(o, std::string("one") + ext);
    o.threads = 2;
    const std::string two = render(o, std::string("two") + ext);
    EXPECT_TRUE(same_pixels(one, two)) << ext;
    if (std::string(ext) == ".png") {
      EXPECT_TRUE(bytes_of(one) == bytes_of(two));
    }
    EXPECT_GT(fs::file_size(one), 1000u);
    fs::remove(one);
    fs::remove(two);
  }
  // The Monte Carlo too: pixel k's paths are seeded by k, not by the thread that takes it.
  o.method = "reference";
  o.scattering = "multiple";
  o.samples = "64";
  o.size = "8x6";
  o.threads = 1;
  const std::string one = render(o, "mc_one.exr", false);
  o.threads = 2;
  const std::string two = render(o, "mc_two.exr", false);
  EXPECT_TRUE(same_pixels(one, two));
  fs::remove(one);
  fs::remove(two);
}

}  // namespace
}  // namespace atmolut
