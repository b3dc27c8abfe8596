// atmolut-viewer's frame on the GL driver (llvmpipe in CI): every view preset read back as
// linear radiance against the same pixels in C++ from LutSet (apps/viewer/scene.h), and the
// pictures' plausibility.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include <atmolut/accuracy.h>
#include <atmolut/atmolut.h>
#include <atmolut/gl.h>
#include <atmolut/physics.h>
#include <atmolut/reference.h>

#include "gl_test_context.h"
#include "scene.h"
#include "scene_gl.h"

namespace atmolut {
namespace {

constexpr int kWidth = 96, kHeight = 54;

Rgb pixel(const viewer::LinearImage& image, int x, int y) {
  const float* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
  return Rgb(p[0], p[1], p[2]);
}
bool ground(const viewer::LinearImage& image, int x, int y) {
  return image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4 + 3] > 0.5f;
}

// p99 of the radiance error (accuracy.h's radiance_error: the largest channel, floored at 1e-3
// of the channel's p90 over the image): measured p99 6e-6 to 8.5e-5 on llvmpipe over the presets
// (max 2.9e-4, from space); bounded just above that, at p99 2e-4 and max 1e-3 (a GPU with 8-bit
// filter weights would need the 0.5 %, or ATMO_MANUAL_FILTER).
void check_parity(const LutSet& luts, const std::string& name) {
  viewer::SceneRenderer renderer(luts);
  const ViewPreset view = view_preset(name, luts.params());
  const viewer::LinearImage image = renderer.render(view, kWidth, kHeight);
  std::vector<RadianceTransmittance> got, want;
  int mismatched = 0, ground_pixels = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const viewer::ScenePixel cpu = viewer::cpu_pixel(luts, view, kWidth, kHeight, x, y);
      mismatched += cpu.ground != ground(image, x, y);
      ground_pixels += cpu.ground;
      got.push_back({pixel(image, x, y), Rgb(1.0)});
      want.push_back({cpu.radiance, Rgb(1.0)});
    }
  const RadianceErrors e = compare_radiance(got, want);
  std::printf("viewer parity %s (%dx%d, %d ground pixels): radiance p50 %.2e p99 %.2e max %.2e, %d pixels "
              "classified apart\n",
              name.c_str(), kWidth, kHeight, ground_pixels, e.radiance.p50, e.radiance.p99, e.radiance.max, mismatched);
  EXPECT_EQ(e.radiance.non_finite, 0u) << name;
  EXPECT_LE(e.radiance.p99, 2e-4) << name;
  EXPECT_LE(e.radiance.max, 1e-3) << name;
  EXPECT_LE(mismatched, kWidth * kHeight / 200) << name;
  gl::check_gl_error("the viewer parity test");
}

TEST(Viewer, ParityWithLutSetOnEveryPreset) {
  test_context();
  const LutSet earth = bake(preset("earth"));
  const LutSet seed = bake(preset("seed"));
  for (const std::string& name : view_preset_names()) {
    SCOPED_TRACE(name);
    check_parity(view_preset(name, earth.params()).atmosphere == "seed" ? seed : earth, name);
  }
}

// Radiance over the sun's colour, as the EXR screenshot holds it.
Rgb over_sun(const LutSet& luts, const Rgb& radiance) { return radiance / luts.params().solar_irradiance; }

TEST(Viewer, PicturesArePlausible) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  viewer::SceneRenderer renderer(luts);
  const auto render = [&](const char* name) {
    return renderer.render(view_preset(name, luts.params()), kWidth, kHeight);
  };
  const viewer::LinearImage noon = render("ground-noon"), sunset = render("sunset"), space = render("space");
  // The highest view in the noon frame (30 degrees up): blue over green over red.
  const Rgb top = over_sun(luts, pixel(noon, kWidth / 2, 0));
  EXPECT_GT(top.b, top.g);
  EXPECT_GT(top.g, top.r);
  // The row just above the horizon (mid-frame): redder at sunset than at noon.
  const auto horizon_red_over_blue = [&](const viewer::LinearImage& image) {
    Rgb sum(0.0);
    for (int x = 0; x < kWidth; ++x) {
      EXPECT_FALSE(ground(image, x, kHeight / 2 - 1));
      EXPECT_TRUE(ground(image, x, kHeight / 2));
      sum += over_sun(luts, pixel(image, x, kHeight / 2 - 1));
    }
    return sum.r / sum.b;
  };
  const double noon_ratio = horizon_red_over_blue(noon), sunset_ratio = horizon_red_over_blue(sunset);
  std::printf("horizon r/b: noon %.3f, sunset %.3f; noon's top pixel %.4f %.4f %.4f\n", noon_ratio, sunset_ratio,
              top.r, top.g, top.b);
  EXPECT_GT(sunset_ratio, 2.0 * noon_ratio);
  // From space: black corners (no air, no planet), a lit disc in the middle, its day side (the
  // sun is to the right, 60 degrees from the view's axis: the terminator at 0.5 of the disc's
  // radius left of the centre, which is 19 pixels) brighter than its night side (0.75 left).
  for (int x : {0, kWidth - 1})
    for (int y : {0, kHeight - 1}) {
      EXPECT_EQ(pixel(space, x, y), Rgb(0.0));
      EXPECT_FALSE(ground(space, x, y));
    }
  EXPECT_TRUE(ground(space, kWidth / 2, kHeight / 2));
  const Rgb centre = over_sun(luts, pixel(space, kWidth / 2, kHeight / 2));
  EXPECT_GT(centre.r + centre.g + centre.b, 0.01);
  const Rgb day = pixel(space, kWidth / 2 + 8, kHeight / 2), night = pixel(space, kWidth / 2 - 15, kHeight / 2);
  EXPECT_GT(day.g, 10.0 * night.g);
  gl::check_gl_error("the viewer plausibility test");
}

// The drift fix: the horizon and the limb where geometry puts them, within a pixel, from a camera
// 1 m and 10 km above the ground (the ground's first row against the horizon's dip) and 1e8 m
// from the centre (the atmosphere's edge along the middle row against asin(R_t / d)). Square
// frames; a pixel is on the ground or in the air by its centre's ray.
TEST(Viewer, HorizonAndLimbWhereGeometryPutsThem) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  const AtmosphereParams& p = luts.params();
  viewer::SceneRenderer renderer(luts);
  constexpr int kSize = 129;
  const double deg = std::acos(-1.0) / 180.0;
  // The first pixel (row from the top, or column from the left) whose centre's ray makes an
  // angle below `angle` with the axis, counted towards the top or the left: pixel i's ray makes
  // atan((1 - 2 (i + 0.5) / n) tan(fov / 2)).
  const auto first_inside = [&](double angle, double fov) {
    for (int i = 0; i < kSize; ++i)
      if (std::atan((1.0 - 2.0 * (i + 0.5) / kSize) * std::tan(0.5 * fov)) < angle) return i;
    return kSize;
  };
  for (double altitude : {1.0, 1e4}) {
    const double r = p.bottom_radius + altitude, dip = std::acos(p.bottom_radius / r);
    ViewPreset view;
    view.name = "horizon";
    view.position = glm::dvec3(0.0, 0.0, r);
    view.forward = glm::dvec3(1.0, 0.0, 0.0);
    view.up = glm::dvec3(0.0, 0.0, 1.0);
    // The dip spans 20 pixels: a pixel is a twentieth of it.
    view.vertical_fov_deg = dip * kSize / 20.0 / deg;
    view.sun_zenith_deg = 45.0;
    const viewer::LinearImage image = renderer.render(view, kSize, kSize);
    int first_ground = kSize;
    for (int y = 0; y < kSize && first_ground == kSize; ++y)
      if (ground(image, kSize / 2, y)) first_ground = y;
    const int predicted = first_inside(-dip, view.vertical_fov_deg * deg);
    std::printf("horizon from %.0f m: first ground row %d, geometry %d (of %d)\n", altitude, first_ground, predicted, kSize);
    EXPECT_LE(std::abs(first_ground - predicted), 1) << altitude;
  }
  {
    const double d = 1e8, limb = std::asin(p.top_radius / d);
    ViewPreset view;
    view.name = "far";
    view.position = glm::dvec3(d, 0.0, 0.0);
    view.forward = glm::dvec3(-1.0, 0.0, 0.0);
    view.up = glm::dvec3(0.0, 0.0, 1.0);
    view.vertical_fov_deg = 3.0 * limb / deg;  // the disc spans two thirds of the frame
    view.sun_zenith_deg = 0.0;                 // the sun behind the camera: the whole disc lit
    const viewer::LinearImage image = renderer.render(view, kSize, kSize);
    int first_lit = kSize;
    for (int x = 0; x < kSize && first_lit == kSize; ++x) {
      const Rgb c = pixel(image, x, kSize / 2);
      if (c.r + c.g + c.b > 0.0) first_lit = x;
    }
    const int predicted = first_inside(limb, view.vertical_fov_deg * deg);
    std::printf("limb from %.0e m: first lit column %d, geometry %d (of %d)\n", d, first_lit, predicted, kSize);
    EXPECT_LE(std::abs(first_lit - predicted), 1);
  }
  gl::check_gl_error("the viewer drift test");
}

// The sky-view mode (a per-frame table, 192 x 108) against the C++ of every pixel on the presets
// whose camera is in the atmosphere: the table's interpolation error.
TEST(Viewer, SkyViewModeStaysCloseToThePerPixelFrame) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, 192, 108);
  for (const char* name : {"ground-noon", "sunset", "twilight", "flight-10km"}) {
    const ViewPreset view = view_preset(name, luts.params());
    const viewer::LinearImage image = renderer.render(view, kWidth, kHeight);
    std::vector<RadianceTransmittance> got, want;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        got.push_back({pixel(image, x, y), Rgb(1.0)});
        want.push_back({viewer::cpu_pixel(luts, view, kWidth, kHeight, x, y).radiance, Rgb(1.0)});
      }
    const RadianceErrors e = compare_radiance(got, want);
    std::printf("viewer sky-view %s: radiance p50 %.2e p99 %.2e max %.2e\n", name, e.radiance.p50, e.radiance.p99,
                e.radiance.max);
    EXPECT_EQ(e.radiance.non_finite, 0u) << name;
    EXPECT_LE(e.radiance.p99, 8e-3) << name;  // measured 1.6e-3 (noon) to 6.2e-3 (twilight)
  }
  gl::check_gl_error("the viewer sky-view test");
}

// The method switch: the seed paper's loops and the ray-march in the scene's shader against
// their C++ twins on the same pixels (earth without ozone: the shaders take Rayleigh and Mie),
// and the sky-view table refused for them.
TEST(Viewer, SeedAndRaymarchMethodsMatchTheirCppTwins) {
  test_context();
  AtmosphereParams p = preset("earth");
  p.ozone.reset();
  const LutSet luts = bake(p);
  EXPECT_THROW(viewer::SceneRenderer(luts, ShaderTextureFormat::float32, 192, 108, viewer::SceneMethod::seed), Error);
  constexpr int kW = 48, kH = 27;
  for (viewer::SceneMethod method : {viewer::SceneMethod::seed, viewer::SceneMethod::raymarch})
    for (const char* name : {"sunset", "orbit-400km"}) {
      viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, 0, 0, method);
      const ViewPreset view = view_preset(name, p);
      const viewer::LinearImage image = renderer.render(view, kW, kH);
      std::vector<RadianceTransmittance> got, want;
      for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
          got.push_back({pixel(image, x, y), Rgb(1.0)});
          want.push_back({viewer::cpu_pixel(luts, view, kW, kH, x, y, method).radiance, Rgb(1.0)});
        }
      const RadianceErrors e = compare_radiance(got, want);
      std::printf("viewer %s %s: radiance p50 %.2e p99 %.2e max %.2e\n", viewer::name_of(method), name, e.radiance.p50,
                  e.radiance.p99, e.radiance.max);
      EXPECT_EQ(e.radiance.non_finite, 0u);
      EXPECT_LE(e.radiance.p99, 2e-4);
      EXPECT_LE(e.radiance.max, 1e-3);
    }
  gl::check_gl_error("the viewer methods test");
}

// High exposure at twilight (engines auto-expose at night; SpaceEngine saw blocky horizons and a
// glow that never fades in Bruneton's tables). The measure: the twilight preset's sky, single
// scattering, tone-mapped at 10^4 times the default exposure (1e5 over the sun's colour; no
// dither, float codes 0 to 255), from the GL frame and from the reference integration of each
// pixel's ray in double: their difference, and the difference of their discrete Laplacians (a
// block's edge or a band's step is a Laplacian spike the reference lacks), in codes, over sky
// pixels whose four neighbours are sky. Then every order: the zenith fades as the sun sinks
// through the baked range (6 to 12 degrees below the horizon), by a factor of at least 10 for
// each 3 degrees.
TEST(Viewer, HighExposureTwilightHasNoBlocksTheReferenceLacks) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  const AtmosphereParams& p = luts.params();
  constexpr int kW = 112, kH = 63;
  constexpr double kExposure = 10.0 * 1e4;
  const ViewPreset view = view_preset("twilight", p);
  viewer::SceneRenderer renderer(luts, ShaderTextureFormat::float32, 0, 0, viewer::SceneMethod::lut, false);
  const viewer::LinearImage image = renderer.render(view, kW, kH);
  const auto code = [&](const Rgb& radiance) {
    Rgb out;
    for (int c = 0; c < 3; ++c) {
      const double x = 1.0 - std::exp(-kExposure * std::max(radiance[c], 0.0) / p.solar_irradiance[c]);
      out[c] = 255.0 * (x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055);
    }
    return out;
  };
  std::vector<Rgb> gl_code(kW * kH), ref_code(kW * kH);
  std::vector<char> sky(kW * kH);
  const auto reference_rows = [&](int first, int step) {
    for (int y = first; y < kH; y += step)
      for (int x = 0; x < kW; ++x) {
        const size_t k = size_t(y) * kW + size_t(x);
        const ViewRay ray = pixel_ray(view, kW, kH, x, y);
        sky[k] = !ground(image, x, y) && viewer::ground_distance(ray.origin, ray.direction, p.bottom_radius) < 0.0;
        gl_code[k] = code(pixel(image, x, y));
        if (sky[k]) ref_code[k] = code(reference_single_scattering(p, ray).radiance);
      }
  };
  const int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(reference_rows, t, threads);
  for (std::thread& t : pool) t.join();
  std::vector<double> value_error, laplacian_error;
  double lightest = 0.0;
  for (int y = 1; y + 1 < kH; ++y)
    for (int x = 1; x + 1 < kW; ++x) {
      const size_t k = size_t(y) * kW + size_t(x);
      if (!sky[k] || !sky[k - 1] || !sky[k + 1] || !sky[k - kW] || !sky[k + kW]) continue;
      const auto laplacian = [&](const std::vector<Rgb>& c) { return c[k - 1] + c[k + 1] + c[k - kW] + c[k + kW] - 4.0 * c[k]; };
      const Rgb dv = glm::abs(gl_code[k] - ref_code[k]), dl = glm::abs(laplacian(gl_code) - laplacian(ref_code));
      value_error.push_back(std::max({dv.r, dv.g, dv.b}));
      laplacian_error.push_back(std::max({dl.r, dl.g, dl.b}));
      lightest = std::max(lightest, ref_code[k].g);
    }
  ASSERT_GT(value_error.size(), size_t(kW * kH / 3));
  std::sort(value_error.begin(), value_error.end());
  std::sort(laplacian_error.begin(), laplacian_error.end());
  const auto p99 = [](const std::vector<double>& v) { return v[v.size() * 99 / 100]; };
  std::printf("twilight x1e4 (%zu sky pixels, reference green up to code %.0f): code difference p99 %.3f max %.3f; "
              "Laplacian difference p99 %.3f max %.3f\n",
              value_error.size(), lightest, p99(value_error), value_error.back(), p99(laplacian_error),
              laplacian_error.back());
  EXPECT_GT(lightest, 100.0);  // the exposure shows the twilight sky, not black
  // Measured on llvmpipe (160 x 90): code difference p99 0.033, max 0.036; Laplacian p99 0.009,
  // max 0.012 (single scattering in the twilight band is integrated along the ray, not read
  // from the 4D table). Bounded a little above; one 8-bit step is 1.
  EXPECT_LE(p99(value_error), 0.1);
  EXPECT_LE(value_error.back(), 0.25);
  EXPECT_LE(p99(laplacian_error), 0.05);
  EXPECT_LE(laplacian_error.back(), 0.1);

  // Every order: the zenith's light fades with the sun's depression (no glow left behind).
  double previous = 0.0;
  for (double sun_zenith_deg : {96.0, 99.0, 102.0}) {
    ViewPreset up = view;
    up.sun_zenith_deg = sun_zenith_deg;
    const Rgb zenith = viewer::cpu_pixel(luts, up, kW, kH, kW / 2, 0).radiance;
    std::printf("sun %.0f deg: the frame's top pixel, all orders, green %.3e\n", sun_zenith_deg, zenith.g);
    if (previous > 0.0) {
      EXPECT_LT(zenith.g, 0.1 * previous) << sun_zenith_deg;
    }
    previous = zenith.g;
  }
  gl::check_gl_error("the viewer high-exposure test");
}

// The sun's disk, looked at through a 1.6 degree frame from the ground (sun 60 degrees from the
// zenith: 33 pixels across): each pixel against the C++, the disk's light (the frame less the
// sky, over each pixel's solid angle) the solar irradiance times the transmittance towards the
// sun, and Hestroffer and Magnan's limb darkening across it.
TEST(Viewer, SunDiskIsTheLimbDarkenedSunThroughTheAir) {
  test_context();
  const LutSet luts = bake(preset("earth"));
  const AtmosphereParams& p = luts.params();
  const double deg = std::acos(-1.0) / 180.0, elevation = 30.0 * deg;
  ViewPreset view;
  view.name = "sun-disk";
  view.position = glm::dvec3(0.0, 0.0, p.bottom_radius + 2.0);
  view.forward = glm::dvec3(std::cos(elevation), 0.0, std::sin(elevation));
  view.up = glm::dvec3(-std::sin(elevation), 0.0, std::cos(elevation));
  view.vertical_fov_deg = 1.6;
  view.sun_zenith_deg = 60.0;
  view.sun_azimuth_deg = 0.0;
  constexpr int kSize = 96;
  viewer::SceneRenderer renderer(luts);
  const viewer::LinearImage image = renderer.render(view, kSize, kSize);
  std::vector<RadianceTransmittance> got, want;
  Rgb disk_light(0.0);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      got.push_back({pixel(image, x, y), Rgb(1.0)});
      want.push_back({viewer::cpu_pixel(luts, view, kSize, kSize, x, y).radiance, Rgb(1.0)});
      // A pixel's solid angle: the frame's tangent-plane area over (1 + x^2 + y^2)^(3/2).
      const double t = std::tan(0.5 * view.vertical_fov_deg * deg), step = 2.0 * t / kSize;
      const double u = (x + 0.5) * step - t, v = t - (y + 0.5) * step;
      const double solid_angle = step * step / std::pow(1.0 + u * u + v * v, 1.5);
      disk_light += (pixel(image, x, y) - luts.sky(pixel_ray(view, kSize, kSize, x, y)).radiance) * solid_angle;
    }
  const RadianceErrors e = compare_radiance(got, want);
  EXPECT_EQ(e.radiance.non_finite, 0u);
  EXPECT_LE(e.radiance.p99, 2e-4);
  EXPECT_LE(e.radiance.max, 1e-3);
  const ViewRay centre_ray = pixel_ray(view, kSize, kSize, kSize / 2 - 0.5, kSize / 2 - 0.5);
  const Rgb t_sun = luts.sky(centre_ray).transmittance;
  const Rgb ratio = disk_light / (p.solar_irradiance * t_sun);
  std::printf("sun disk: radiance p99 %.2e max %.2e; its light over E T: %.4f %.4f %.4f\n", e.radiance.p99,
              e.radiance.max, ratio.r, ratio.g, ratio.b);
  // Pixel centres sample the limb: about 1 % at 33 pixels across.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(ratio[c], 1.0, 0.02) << "channel " << c;
  // The limb darker than the centre, and bluer light darker at the limb: 12 pixels from the
  // centre, 0.73 of the disk's radius (the air's transmittance across the disk changes by < 1 %).
  const Rgb middle = pixel(image, kSize / 2, kSize / 2), off = pixel(image, kSize / 2 + 12, kSize / 2);
  const auto mu_disk = [&](int x, int y) {
    const ViewRay ray = pixel_ray(view, kSize, kSize, x, y);
    const double rho = glm::length(glm::cross(ray.direction, ray.sun_direction)) / std::sin(p.sun_angular_radius);
    return std::sqrt(1.0 - rho * rho);
  };
  const double mu_ratio = mu_disk(kSize / 2 + 12, kSize / 2) / mu_disk(kSize / 2, kSize / 2);
  const Rgb alpha = sun_limb_darkening_exponent(p.wavelengths_nm);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(off[c] / middle[c], std::pow(mu_ratio, alpha[c]), 0.01) << "channel " << c;
  EXPECT_LT(off.b / middle.b, off.r / middle.r);
  gl::check_gl_error("the viewer sun-disk test");
}

}  // namespace
}  // namespace atmolut
