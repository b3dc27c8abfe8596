// atmolut render's options: each bad value is refused before any work, naming the option and
// its range.
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include <atmolut/error.h>

#include "commands.h"

namespace atmolut {
namespace {

cli::RenderOptions reference_options() {
  cli::RenderOptions o;
  o.method = "reference";  // needs no tables: an error after the checks would still be quick
  o.view = "sunset";
  o.size = "4x3";
  o.out_path = "/nonexistent-folder-of-atmolut/x.png";  // the last check: every case below fails before it
  return o;
}

void expect_refused(const cli::RenderOptions& o, std::initializer_list<std::string> parts) {
  std::ostringstream log;
  try {
    cli::run_render(preset("earth"), std::nullopt, o, log);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    for (const std::string& part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << part << " in: " << e.what();
  }
  EXPECT_EQ(log.str(), "");  // nothing rendered
}

TEST(RenderOptions, BadValuesAreRefusedWithTheirRange) {
  for (const char* size : {"0x5", "9000x10", "abc", "-5", "5x", "x5", "16x9x2", "+4x3"}) {
    cli::RenderOptions o = reference_options();
    o.size = size;
    expect_refused(o, {"--size", "1 to 8192"});
  }
  for (double z : {std::nan(""), -1.0, 180.5, 1e308 * 10}) {
    cli::RenderOptions o = reference_options();
    o.sun_zenith_deg = z;
    expect_refused(o, {"--sun-zenith-deg", "0 to 180"});
  }
  for (const char* e : {"nan", "0", "-1", "abc", "inf", "2e12", "5x"}) {
    cli::RenderOptions o = reference_options();
    o.exposure = e;
    expect_refused(o, {"--exposure", "auto"});
  }
  for (int t : {-1, 1000000}) {
    cli::RenderOptions o = reference_options();
    o.threads = t;
    expect_refused(o, {"--threads", "4096"});
  }
  cli::RenderOptions o = reference_options();
  o.view = "nowhere";
  expect_refused(o, {"nowhere", "ground-noon", "seed-scene"});
  o = reference_options();
  o.altitude_m = 100.0;
  expect_refused(o, {"--altitude-m", "only for --view sky"});
  o = reference_options();
  o.view = "sky";
  o.altitude_m = std::numeric_limits<double>::infinity();
  expect_refused(o, {"--altitude-m"});
  o = reference_options();
  o.view = "sky";
  o.position = glm::dvec3(0.0, 0.0, 7e6);
  expect_refused(o, {"--position and --direction"});
  o.direction = glm::dvec3(1.0, 0.0, 0.0);
  o.fov_deg = 180.0;
  expect_refused(o, {"--fov-deg"});
  o.fov_deg = 60.0;
  o.position = glm::dvec3(0.0, 0.0, 1e6);  // inside the planet
  expect_refused(o, {"--position", "below the ground"});
  o = reference_options();
  o.method = "glsl";
  expect_refused(o, {"--method", "lut, raymarch, seed or reference"});
  o = reference_options();
  o.scattering = "both";
  expect_refused(o, {"--scattering"});
  o = reference_options();
  o.samples = "64";  // reference with single scattering takes no samples
  expect_refused(o, {"--samples"});
  o = reference_options();
  o.method = "seed";
  o.samples = "0,20";
  expect_refused(o, {"--samples", "1 to 1000000"});
  o = reference_options();
  o.method = "seed";
  o.scattering = "multiple";
  expect_refused(o, {"single scattering only"});
  o = reference_options();
  expect_refused(o, {"does not exist"});
  o.out_path = "x.unknown-image-format";
  expect_refused(o, {"cannot write this image format"});
}

TEST(RenderOptions, VectorsAreThreeFiniteNumbers) {
  EXPECT_EQ(cli::parse_vector("--position", "1,-2.5,3e6"), glm::dvec3(1.0, -2.5, 3e6));
  for (const char* bad : {"1,2", "1,2,3,4", "a,b,c", "nan,0,0", "1e400,0,0", "1,,3", "", "1,2,3x"})
    EXPECT_THROW(cli::parse_vector("--position", bad), Error) << bad;
}

}  // namespace
}  // namespace atmolut
