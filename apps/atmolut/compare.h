#pragma once
// atmolut compare: two linear images of radiance over the solar colour (what `render` and the
// viewer write as EXR), the test against the reference: the tests' relative error, and the
// CIEDE2000 colour difference of their tone-mapped pictures.
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>

namespace atmolut::cli {

struct Lab {
  double L, a, b;
};
// CIEDE2000 (Sharma, Wu and Dalal 2005, the CIE's formula with kL = kC = kH = 1).
double ciede2000(const Lab& reference, const Lab& test);
// CIELAB (D65 white) of a pixel's sRGB-encoded display value, each channel 0 to 1.
Lab lab_from_srgb(double r, double g, double b);

struct CompareOptions {
  std::string reference_path, test_path;
  std::string heatmap_path;       // "": none
  // Of the tone-mapped pictures (display.glsl, without dither); none: the reference's automatic
  // exposure (display.h's auto_exposure), the one `render` gives a PNG.
  std::optional<double> exposure;
};
struct CompareResult {
  int width = 0, height = 0;
  std::size_t non_finite = 0;     // test pixels with a channel not finite (their error: infinite)
  // The relative radiance error per pixel (accuracy.h's radiance_error: the largest channel,
  // floored at 1e-3 of the reference's p90 per channel), over the finite pixels but for max.
  double mean = 0.0, p95 = 0.0, p99 = 0.0, max = 0.0;
  double delta_e_p50 = 0.0, delta_e_p99 = 0.0, delta_e_max = 0.0;
  double within_delta_e_1 = 0.0;  // the fraction of pixels with CIEDE2000 <= 1
  double exposure = 0.0;          // the tone-mapped pictures'
};
// Reads both images (the first three channels, as floats; the sizes must match) and compares
// them; writes the heat map where one is asked for. Throws Error on unreadable or mismatched
// input.
CompareResult compare_images(const CompareOptions& options);
void write_compare(const CompareResult& result, const CompareOptions& options, std::ostream& out);

}  // namespace atmolut::cli
