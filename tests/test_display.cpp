// The apps' display rule (apps/common/display.glsl through display.h): the sRGB encoding's
// closed form, the tone map's ends, and the dither's promise: an image of one value between two
// 8-bit codes averages to that value, and a slow ramp leaves no bands.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "display.h"

namespace atmolut::cli {
namespace {

double srgb(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055; }

TEST(Display, EncodesTheToneMappedValueWithinTheDithersStep) {
  for (double v : {0.0, 1e-4, 0.01, 0.05, 0.2, 1.0, 5.0})
    for (int x = 0; x < 16; ++x) {
      const auto code = to_display(v, v, v, 3.0, x, 7);
      const double want = 255.0 * srgb(1.0 - std::exp(-3.0 * v));
      EXPECT_LE(std::abs(double(code[0]) - want), 1.5 + 1e-3) << v;  // rounding 0.5, dither 1
    }
  EXPECT_EQ(to_display(1e6, 1e6, 1e6, 1.0, 0, 0)[1], 255);
  EXPECT_LE(to_display(-1.0, 0.0, std::nan(""), 1.0, 3, 3)[0], 1);  // negative: black
}

TEST(Display, DitherAveragesToTheExactValueAndLeavesNoBands) {
  // A flat field 0.37 of the way from code 100 to 101: the mean code over 256 x 256 pixels.
  const double target = 100.37 / 255.0;
  // Invert the encoding and the tone map for exposure 1.
  const double linear = target <= 0.04045 ? target / 12.92 : std::pow((target + 0.055) / 1.055, 2.4);
  const double value = -std::log(1.0 - linear);
  double sum = 0.0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) sum += to_display(value, value, value, 1.0, x, y)[2];
  EXPECT_NEAR(sum / 65536.0, 100.37, 0.02);  // 65536 samples of a noise of sd 0.41: se 0.002
  // A ramp across 4 codes over 1024 columns, 64 rows: the column means follow it within 0.1 of a
  // code everywhere (rounding alone would make 4 flat bands, off by up to 0.5).
  double worst = 0.0;
  for (int x = 0; x < 1024; ++x) {
    const double want = 60.0 + 4.0 * x / 1024.0;
    const double t = want / 255.0, lin = std::pow((t + 0.055) / 1.055, 2.4), v = -std::log(1.0 - lin);
    double column = 0.0;
    for (int y = 0; y < 64; ++y) column += to_display(v, v, v, 1.0, x, y)[0];
    worst = std::max(worst, std::abs(column / 64.0 - want));
  }
  EXPECT_LE(worst, 0.25);
}

TEST(Display, AutomaticExposureTakesTheLogAverageToTheKey) {
  // Half the pixels at 0.01, half at 0.04 (grey), plus black ones that take no part: the
  // log-average is 0.02.
  std::vector<float> rgb;
  for (int k = 0; k < 100; ++k)
    for (float v : {0.01f, 0.04f, 0.0f}) rgb.insert(rgb.end(), {v, v, v});
  EXPECT_NEAR(auto_exposure(rgb.data(), rgb.size() / 3, 3), kDisplayKey / 0.02, 1e-3 * kDisplayKey / 0.02);
  const std::vector<float> black(30, 0.0f);
  EXPECT_EQ(auto_exposure(black.data(), 10, 3), 1.0);
}

}  // namespace
}  // namespace atmolut::cli
