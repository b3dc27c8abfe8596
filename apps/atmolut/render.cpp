#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <thread>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>

#include <atmolut/error.h>
#include <atmolut/exr.h>
#include <atmolut/names.h>
#include <atmolut/methods.h>

#include "commands.h"
#include "display.h"

namespace atmolut::cli {

void run_render(const AtmosphereParams& params_in, const std::optional<std::string>& luts_dir,
                const RenderOptions& o, std::ostream& log) {
  if (o.size < 8 || o.size > 8192) throw Error("--size: must be 8 to 8192 pixels");
  if (o.view != "sky" && o.view != "space") throw Error("--view: expected sky or space");
  const LutSet luts = luts_dir ? load_lut_set(*luts_dir) : bake(params_in);
  const AtmosphereParams& p = luts.params();
  const double deg = std::numbers::pi / 180.0;
  const glm::dvec3 sun(std::sin(o.sun_zenith_deg * deg), 0.0, std::cos(o.sun_zenith_deg * deg));
  const int n = o.size;
  std::vector<unsigned char> pixels(size_t(n) * n * 3, 0);
  double altitude = o.altitude_m;
  if (o.view == "space" && altitude <= p.thickness()) altitude = 2.0 * p.top_radius;
  const glm::dvec3 camera(0.0, 0.0, p.bottom_radius + altitude);
  // Space view: looking at the planet's centre with a field of view that just holds the top.
  const double half_fov = std::asin(std::min(1.0, 1.05 * p.top_radius / glm::length(camera)));
  auto shade_row = [&](int y) {
    for (int x = 0; x < n; ++x) {
      const double sx = (x + 0.5) / n * 2.0 - 1.0, sy = 1.0 - (y + 0.5) / n * 2.0;
      glm::dvec3 dir;
      if (o.view == "sky") {
        // Equidistant fisheye: the zenith at the centre, the horizon on the circle.
        const double radius = std::sqrt(sx * sx + sy * sy);
        if (radius > 1.0) continue;
        const double zenith = radius * 0.5 * std::numbers::pi, azimuth = std::atan2(sy, sx);
        dir = glm::dvec3(std::sin(zenith) * std::cos(azimuth), std::sin(zenith) * std::sin(azimuth), std::cos(zenith));
      } else {
        const double t = std::tan(half_fov);
        dir = glm::normalize(glm::dvec3(sx * t, sy * t, -1.0));
      }
      const ViewRay ray{camera, dir, sun, -1.0};
      const AirSegment seg = clip_to_atmosphere(ray, glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      // The LUTs (all baked orders) when the set has them; else a single-scattering ray-march.
      const RadianceTransmittance result =
          luts.scattering() ? luts.radiance_along(seg) : raymarch_single_scattering(luts, seg, o.in_scatter_samples);
      const Rgb over_sun = result.radiance / p.solar_irradiance;
      const auto code = to_display(over_sun[0], over_sun[1], over_sun[2], o.exposure, x, y);
      std::copy(code.begin(), code.end(), pixels.begin() + std::ptrdiff_t((size_t(y) * n + x) * 3));
    }
  };
  const unsigned threads = o.threads > 0 ? unsigned(o.threads) : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int y = int(t); y < n; y += int(threads)) shade_row(y);
    });
  for (auto& t : pool) t.join();
  auto out = OIIO::ImageOutput::create(o.out_path);
  if (!out) throw Error(o.out_path + ": cannot write this image format");
  OIIO::ImageSpec spec(n, n, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(o.out_path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, pixels.data()) || !out->close())
    throw Error(o.out_path + ": " + out->geterror());
  log << "wrote " << o.out_path << " (" << n << "x" << n << ", " << o.view << " view, sun zenith "
      << o.sun_zenith_deg << " deg, "
      << (luts.scattering() ? "in-scatter LUTs, multiple scattering " + std::string(name_of(luts.record().multiple_scattering))
                            : "raymarch " + std::to_string(o.in_scatter_samples) + " samples")
      << ")\n";
}

}  // namespace atmolut::cli
