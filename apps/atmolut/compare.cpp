#include "compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <ostream>
#include <vector>

#include <OpenImageIO/imageio.h>

#include <atmolut/accuracy.h>
#include <atmolut/error.h>

#include "display.h"

namespace atmolut::cli {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // 3 floats a pixel, row 0 at the top
};

Image read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw Error(path + ": cannot read it as an image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.nchannels < 3) throw Error(path + ": has " + std::to_string(spec.nchannels) + " channels, needs 3 (RGB)");
  if (spec.width < 1 || spec.height < 1 || double(spec.width) * spec.height > 1e9)
    throw Error(path + ": size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " out of range");
  Image image{spec.width, spec.height, std::vector<float>(size_t(spec.width) * size_t(spec.height) * 3)};
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, image.rgb.data()))
    throw Error(path + ": " + in->geterror());
  return image;
}

// The heat map's ramp over t in [0, 1]: dark blue, light blue, green, yellow, red.
std::array<unsigned char, 3> ramp(double t) {
  static const double stops[5][3] = {{0.0, 0.0, 0.35}, {0.0, 0.55, 1.0}, {0.0, 0.85, 0.0}, {1.0, 0.9, 0.0}, {0.9, 0.0, 0.0}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(int(t), 3);
  const double f = t - i;
  std::array<unsigned char, 3> c{};
  for (int k = 0; k < 3; ++k) c[k] = static_cast<unsigned char>(255.0 * (stops[i][k] + f * (stops[i + 1][k] - stops[i][k])) + 0.5);
  return c;
}

// log10 of the relative error from 1e-5 (t = 0) to 1e-1 (t = 1).
constexpr double kHeatLow = -5.0, kHeatHigh = -1.0;
constexpr int kLegendRows = 12;

void write_heatmap(const std::string& path, int width, int height, const std::vector<double>& errors) {
  const int rows = height + kLegendRows;
  std::vector<unsigned char> pixels(size_t(width) * rows * 3, 255);
  for (size_t k = 0; k < errors.size(); ++k) {
    const double e = errors[k];
    const std::array<unsigned char, 3> c =
        std::isfinite(e) ? ramp((std::log10(std::max(e, 1e-30)) - kHeatLow) / (kHeatHigh - kHeatLow))
                         : std::array<unsigned char, 3>{255, 0, 255};
    std::copy(c.begin(), c.end(), pixels.begin() + std::ptrdiff_t(k * 3));
  }
  // The scale: the ramp from left (1e-5) to right (1e-1) under a white gap, a black tick at each
  // decade.
  for (int y = height + 2; y < rows; ++y)
    for (int x = 0; x < width; ++x) {
      const double t = width > 1 ? double(x) / (width - 1) : 0.0;
      const double decade = t * (kHeatHigh - kHeatLow);
      const bool tick = std::abs(decade - std::round(decade)) * (width - 1) / (kHeatHigh - kHeatLow) < 0.5;
      const std::array<unsigned char, 3> c = tick ? std::array<unsigned char, 3>{0, 0, 0} : ramp(t);
      std::copy(c.begin(), c.end(), pixels.begin() + std::ptrdiff_t((size_t(y) * width + x) * 3));
    }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw Error(path + ": cannot write this image format");
  const OIIO::ImageSpec spec(width, rows, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
    throw Error(path + ": " + out->geterror());
}

double percentile(const std::vector<double>& sorted, double q) {
  return sorted.empty() ? 0.0 : sorted[std::min(sorted.size() - 1, size_t(q * double(sorted.size())))];
}

}  // namespace

double ciede2000(const Lab& p, const Lab& q) {
  const double c1 = std::hypot(p.a, p.b), c2 = std::hypot(q.a, q.b), c_mean = 0.5 * (c1 + c2);
  const double c7 = std::pow(c_mean, 7.0), g = 0.5 * (1.0 - std::sqrt(c7 / (c7 + std::pow(25.0, 7.0))));
  const double a1 = (1.0 + g) * p.a, a2 = (1.0 + g) * q.a;
  const double cp1 = std::hypot(a1, p.b), cp2 = std::hypot(a2, q.b);
  const auto hue = [](double b, double a) {
    if (a == 0.0 && b == 0.0) return 0.0;
    const double h = std::atan2(b, a) / kDeg;
    return h < 0.0 ? h + 360.0 : h;
  };
  const double h1 = hue(p.b, a1), h2 = hue(q.b, a2);
  const double dl = q.L - p.L, dc = cp2 - cp1;
  double dh = 0.0;
  if (cp1 * cp2 != 0.0) {
    dh = h2 - h1;
    if (dh > 180.0) dh -= 360.0;
    if (dh < -180.0) dh += 360.0;
  }
  const double dH = 2.0 * std::sqrt(cp1 * cp2) * std::sin(0.5 * dh * kDeg);
  const double l_mean = 0.5 * (p.L + q.L), cp_mean = 0.5 * (cp1 + cp2);
  double h_mean = h1 + h2;
  if (cp1 * cp2 != 0.0) {
    if (std::abs(h1 - h2) <= 180.0)
      h_mean *= 0.5;
    else
      h_mean = h1 + h2 < 360.0 ? 0.5 * (h1 + h2 + 360.0) : 0.5 * (h1 + h2 - 360.0);
  }
  const double t = 1.0 - 0.17 * std::cos((h_mean - 30.0) * kDeg) + 0.24 * std::cos(2.0 * h_mean * kDeg) +
                   0.32 * std::cos((3.0 * h_mean + 6.0) * kDeg) - 0.20 * std::cos((4.0 * h_mean - 63.0) * kDeg);
  const double d_theta = 30.0 * std::exp(-std::pow((h_mean - 275.0) / 25.0, 2.0));
  const double cp7 = std::pow(cp_mean, 7.0), r_c = 2.0 * std::sqrt(cp7 / (cp7 + std::pow(25.0, 7.0)));
  const double l50 = (l_mean - 50.0) * (l_mean - 50.0);
  const double s_l = 1.0 + 0.015 * l50 / std::sqrt(20.0 + l50), s_c = 1.0 + 0.045 * cp_mean,
               s_h = 1.0 + 0.015 * cp_mean * t;
  const double r_t = -std::sin(2.0 * d_theta * kDeg) * r_c;
  const double x = dl / s_l, y = dc / s_c, z = dH / s_h;
  return std::sqrt(std::max(0.0, x * x + y * y + z * z + r_t * y * z));
}

Lab lab_from_srgb(double r, double g, double b) {
  const auto linear = [](double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); };
  const double lr = linear(r), lg = linear(g), lb = linear(b);
  // IEC 61966-2-1's matrix to XYZ, over D65's white.
  const double x = (0.4124564 * lr + 0.3575761 * lg + 0.1804375 * lb) / 0.95047;
  const double y = 0.2126729 * lr + 0.7151522 * lg + 0.0721750 * lb;
  const double z = (0.0193339 * lr + 0.1191920 * lg + 0.9503041 * lb) / 1.08883;
  const auto f = [](double t) {
    constexpr double d = 6.0 / 29.0;
    return t > d * d * d ? std::cbrt(t) : t / (3.0 * d * d) + 4.0 / 29.0;
  };
  return {116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))};
}

CompareResult compare_images(const CompareOptions& o) {
  if (o.exposure && !(*o.exposure > 0.0 && std::isfinite(*o.exposure)))
    throw Error("--exposure: expected a finite number > 0");
  const Image ref = read_image(o.reference_path), test = read_image(o.test_path);
  if (ref.width != test.width || ref.height != test.height)
    throw Error("the images differ in size: " + std::to_string(ref.width) + "x" + std::to_string(ref.height) + " and " +
                std::to_string(test.width) + "x" + std::to_string(test.height));
  const size_t n = size_t(ref.width) * size_t(ref.height);
  std::vector<Rgb> reference(n);
  size_t bad_reference = 0;
  for (size_t k = 0; k < n; ++k) {
    reference[k] = Rgb(ref.rgb[k * 3], ref.rgb[k * 3 + 1], ref.rgb[k * 3 + 2]);
    bad_reference += !std::isfinite(reference[k].r + reference[k].g + reference[k].b);
  }
  if (bad_reference > 0)
    throw Error(o.reference_path + ": " + std::to_string(bad_reference) + " pixels are not finite: not a reference");
  const Rgb p90 = radiance_p90(reference);
  CompareResult r;
  r.exposure = o.exposure ? *o.exposure : auto_exposure(ref.rgb.data(), n, 3);
  r.width = ref.width;
  r.height = ref.height;
  std::vector<double> errors(n), finite, delta_e;
  finite.reserve(n);
  delta_e.reserve(n);
  const auto shown = [&](const Rgb& c) {
    const glm::vec3 s = display_glsl::display_srgb_encode(
        display_glsl::display_tone_map(glm::vec3(float(c.r), float(c.g), float(c.b)), float(r.exposure)));
    return lab_from_srgb(std::clamp(double(s.x), 0.0, 1.0), std::clamp(double(s.y), 0.0, 1.0), std::clamp(double(s.z), 0.0, 1.0));
  };
  for (size_t k = 0; k < n; ++k) {
    const Rgb t(test.rgb[k * 3], test.rgb[k * 3 + 1], test.rgb[k * 3 + 2]);
    if (!std::isfinite(t.r + t.g + t.b)) {
      errors[k] = std::numeric_limits<double>::infinity();
      ++r.non_finite;
      continue;
    }
    errors[k] = radiance_error(t, reference[k], p90);
    finite.push_back(errors[k]);
    delta_e.push_back(ciede2000(shown(reference[k]), shown(t)));
  }
  std::sort(finite.begin(), finite.end());
  std::sort(delta_e.begin(), delta_e.end());
  double sum = 0.0;
  for (double e : finite) sum += e;
  r.mean = finite.empty() ? 0.0 : sum / double(finite.size());
  r.p95 = percentile(finite, 0.95);
  r.p99 = percentile(finite, 0.99);
  r.max = r.non_finite > 0 ? std::numeric_limits<double>::infinity() : (finite.empty() ? 0.0 : finite.back());
  r.delta_e_p50 = percentile(delta_e, 0.5);
  r.delta_e_p99 = percentile(delta_e, 0.99);
  r.delta_e_max = delta_e.empty() ? 0.0 : delta_e.back();
  r.within_delta_e_1 =
      double(std::upper_bound(delta_e.begin(), delta_e.end(), 1.0) - delta_e.begin()) / double(std::max<size_t>(n, 1));
  if (!o.heatmap_path.empty()) write_heatmap(o.heatmap_path, ref.width, ref.height, errors);
  return r;
}

void write_compare(const CompareResult& r, const CompareOptions& o, std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%dx%d pixels, %zu not finite in the test\n"
                "relative error (largest channel, floor 1e-3 of the reference's p90): mean %.3e p95 %.3e p99 %.3e "
                "max %.3e\n"
                "CIEDE2000 of the tone-mapped pictures (exposure %g%s, no dither): p50 %.3f p99 %.3f max %.3f; %.2f %% "
                "of pixels <= 1\n",
                r.width, r.height, r.non_finite, r.mean, r.p95, r.p99, r.max, r.exposure, o.exposure ? "" : " auto", r.delta_e_p50, r.delta_e_p99,
                r.delta_e_max, 100.0 * r.within_delta_e_1);
  out << line;
  if (!o.heatmap_path.empty())
    out << "heat map " << o.heatmap_path
        << ": log10 of the relative error, the strip below the image from 1e-5 (left, dark blue) to 1e-1 (right, "
           "red), a black tick at each decade; magenta: not finite\n";
}

}  // namespace atmolut::cli
