// `atmolut query`: CSV in, CSV out, and a message naming the line for every malformed input.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include <atmolut/error.h>
#include <atmolut/exr.h>
#include <atmolut/geometry.h>

#include "commands.h"
#include "query.h"

using namespace atmolut;

namespace {

cli::QueryOptions options(cli::Method m = cli::Method::reference) {
  cli::QueryOptions o;
  o.params = preset("earth");
  o.params.luts.transmittance_mu = 64;
  o.params.luts.transmittance_r = 32;
  o.method = m;
  return o;
}

std::string run(const std::string& csv, const cli::QueryOptions& o) {
  std::istringstream in(csv);
  std::ostringstream out, err;
  cli::run_query(in, out, err, o);
  return out.str();
}

void expect_error(const std::string& csv, std::initializer_list<const char*> fragments,
                  const cli::QueryOptions& o = options()) {
  std::istringstream in(csv);
  std::ostringstream out, err;
  try {
    cli::run_query(in, out, err, o);
    ADD_FAILURE() << "accepted: " << csv;
  } catch (const Error& e) {
    for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << " lacks " << f;
  }
  EXPECT_TRUE(out.str().empty());
}

}  // namespace

TEST(Query, OutputsInputColumnsThenRadianceAndTransmittance) {
  const std::string out = run("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg,distance_m\n"
                              "0,90,45,0,\n0,180,45,0,\n1e8,0,45,0,\n100,80,30,10,5000\n",
                              options());
  std::istringstream lines(out);
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg,distance_m,radiance_r,radiance_g,radiance_b,"
            "transmittance_r,transmittance_g,transmittance_b");
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("0,90,45,0,,", 0), 0u) << line;
  std::getline(lines, line);  // from the ground downward: no air
  EXPECT_EQ(line, "0,180,45,0,,0,0,0,1,1,1");
  std::getline(lines, line);  // from space, looking away
  EXPECT_EQ(line, "1e8,0,45,0,,0,0,0,1,1,1");
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("100,80,30,10,5000,", 0), 0u);
}

TEST(Query, ColumnsAreFoundByName) {
  const std::string a = run("sun_zenith_deg,azimuth_deg,altitude_m,view_zenith_deg\n45,0,0,70\n", options());
  const std::string b = run("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,70,45,0\n", options());
  EXPECT_EQ(a.substr(a.find('\n') + 1 + std::string("45,0,0,70").size()),
            b.substr(b.find('\n') + 1 + std::string("0,70,45,0").size()));
}

TEST(Query, MalformedInputNamesTheLine) {
  const std::string h = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n";
  expect_error("", {"line 1", "empty"});
  expect_error("altitude_m,view_zenith_deg,azimuth_deg\n0,1,2\n", {"line 1", "missing column sun_zenith_deg"});
  expect_error("altitude_m,altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n", {"line 1", "twice"});
  expect_error(h + "0,90,45,0\n0,90,45\n", {"line 3", "expected 4 fields, got 3"});
  expect_error(h + "0,90,45,0,7\n", {"line 2", "expected 4 fields, got 5"});
  expect_error(h + "zero,90,45,0\n", {"line 2", "altitude_m", "not a number"});
  expect_error(h + "0,90x,45,0\n", {"line 2", "view_zenith_deg", "not a number"});
  expect_error(h + "0,,45,0\n", {"line 2", "view_zenith_deg"});
  expect_error(h + "0,nan,45,0\n", {"line 2", "view_zenith_deg", "finite"});
  expect_error(h + "0,90,inf,0\n", {"line 2", "sun_zenith_deg", "finite"});
  expect_error(h + "0,190,45,0\n", {"line 2", "view_zenith_deg", "[0, 180]"});
  expect_error(h + "0,90,-1,0\n", {"line 2", "sun_zenith_deg", "[0, 180]"});
  expect_error("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg,distance_m\n0,90,45,0,-5\n",
               {"line 2", "distance_m", ">= 0"});
  expect_error(h + "0,90,45,0\n\n0,90,45,0\n1,2\n", {"line 5"});
}

// What spreadsheets and other systems write: a UTF-8 byte order mark, a quoted header, "\r\n"
// or a lone "\r" at the line ends. Each reads as the plain file does.
TEST(Query, ByteOrderMarkQuotesAndLineEndsAreRead) {
  const std::string plain = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,85,80,0\n0,60,80,0\n";
  const std::string expected = run(plain, options());
  auto rows_of = [](const std::string& out) { return out.substr(out.find('\n')); };  // the header is echoed as given
  for (const std::string& variant :
       {"\xEF\xBB\xBF" + plain,
        std::string("\"altitude_m\",\"view_zenith_deg\",\"sun_zenith_deg\",\"azimuth_deg\"\n0,85,80,0\n0,60,80,0\n"),
        std::string("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\r\n0,85,80,0\r\n0,60,80,0\r\n"),
        std::string("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\r0,85,80,0\r0,60,80,0\r")}) {
    const std::string got = run(variant, options());
    EXPECT_EQ(rows_of(got), rows_of(expected)) << variant;
  }
}

// A huge bad field is named by its start and its length, not echoed whole.
TEST(Query, AHugeBadFieldIsNotEchoedWhole) {
  const std::string field(2000000, '9');
  std::istringstream in("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,85,80," + field + "x\n");
  std::ostringstream out, err;
  try {
    cli::run_query(in, out, err, options());
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_LT(m.size(), 200u);
    EXPECT_NE(m.find("2000001 bytes"), std::string::npos) << m;
    EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  }
}

TEST(Query, OptionErrors) {
  cli::QueryOptions o = options();
  EXPECT_THROW(cli::parse_sample_counts("0"), Error);
  EXPECT_THROW(cli::parse_sample_counts("30,"), Error);
  EXPECT_THROW(cli::parse_sample_counts("a,b"), Error);
  const SeedSamples s = cli::parse_sample_counts("64,40");
  EXPECT_EQ(s.in_scatter, 64);
  EXPECT_EQ(s.optical_depth, 40);
  EXPECT_EQ(cli::parse_sample_counts("12").optical_depth, 20);
  EXPECT_EQ(cli::parse_path_count("4096"), 4096u);
  for (const char* bad : {"0", "-5", "+5", "1e3", "4096x", "", "1000000001"})
    EXPECT_THROW(cli::parse_path_count(bad), Error) << bad;
  EXPECT_THROW(cli::parse_method("magic"), Error);
  cli::QueryOptions seed_multiple = options(cli::Method::seed);
  seed_multiple.multiple_scattering = true;
  expect_error("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n", {"--scattering multiple", "single scattering only"},
               seed_multiple);
}

// --method glsl hands atmo_view() the camera's own altitude and cosines: those of
// clip_to_atmosphere() where the camera is in the air, the ground's below it, and in space the
// cosines at the camera itself (the shader moves it to the entry).
TEST(Query, CameraRayIsClipToAtmosphereAtTheCamera) {
  EXPECT_EQ(cli::parse_method("glsl"), cli::Method::glsl);
  const AtmosphereParams p = preset("earth");
  const double deg = 3.14159265358979323846 / 180.0;
  for (const double altitude : {0.0, 1234.5, 59000.0, -300.0}) {
    for (const double view : {0.0, 45.0, 90.5, 179.0}) {
      const double sun = 63.0, azimuth = 140.0, distance = view > 90.0 ? -1.0 : 2500.0;
      const cli::CameraRay c = cli::camera_ray(p.bottom_radius, altitude, view * deg, sun * deg, azimuth * deg, distance);
      const AirSegment seg = clip_to_atmosphere(
          view_ray_from_angles(p.bottom_radius, altitude, view * deg, sun * deg, azimuth * deg, distance),
          glm::dvec3(0.0), p.bottom_radius, p.top_radius);
      EXPECT_DOUBLE_EQ(c.altitude_m, std::max(altitude, 0.0));
      EXPECT_DOUBLE_EQ(c.mu, seg.mu) << altitude << " " << view;
      EXPECT_DOUBLE_EQ(c.mu_s, seg.mu_s) << altitude << " " << view;
      EXPECT_DOUBLE_EQ(c.nu, seg.nu) << altitude << " " << view;
      EXPECT_EQ(c.max_distance_m, distance);
    }
  }
  const cli::CameraRay space = cli::camera_ray(p.bottom_radius, 1e7, 180.0 * deg, 0.0, 0.0, -1.0);
  EXPECT_DOUBLE_EQ(space.altitude_m, 1e7);
  EXPECT_DOUBLE_EQ(space.mu, -1.0);
  EXPECT_DOUBLE_EQ(space.mu_s, 1.0);
}

namespace {
cli::QueryOptions small_lut_options(bool multiple) {
  cli::QueryOptions o = options(cli::Method::lut);
  o.params.luts.scattering_nu = 2;
  o.params.luts.scattering_mu_s = 8;
  o.params.luts.scattering_mu = 64;
  o.params.luts.scattering_r = 16;
  o.multiple_scattering = multiple;
  return o;
}
}  // namespace

// --method lut bakes in memory when no folder is given; multiple scattering adds light; a row
// below the scene's lowest sun is clamped and counted on stderr.
TEST(Query, LutMethodSingleAndMultiple) {
  const std::string csv = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,60,30,90\n0,180,30,0\n";
  auto field = [](const std::string& out, int row, int index) {
    std::istringstream lines(out);
    std::string line;
    for (int i = 0; i <= row; ++i) std::getline(lines, line);
    std::istringstream ss(line);
    std::string f;
    for (int i = 0; i <= index; ++i) std::getline(ss, f, ',');
    return std::stod(f);
  };
  const std::string ref = run(csv, options(cli::Method::reference));
  const std::string single = run(csv, small_lut_options(false));
  const std::string multiple = run(csv, small_lut_options(true));
  for (int c = 4; c < 7; ++c) {
    EXPECT_NEAR(field(single, 1, c), field(ref, 1, c), 0.03 * field(ref, 1, c));
    EXPECT_GT(field(multiple, 1, c), 1.1 * field(single, 1, c));  // multiple scattering adds > 10 % here
    EXPECT_EQ(field(single, 2, c), 0.0);                         // from the ground, looking down: no air
    EXPECT_EQ(field(single, 2, c + 3), 1.0);
  }
  cli::QueryOptions low_sun = small_lut_options(false);
  low_sun.params.scene.max_sun_zenith_deg = 90.0;
  std::istringstream in("altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,60,95,0\n0,60,30,0\n");
  std::ostringstream out, err;
  cli::run_query(in, out, err, low_sun);
  EXPECT_NE(err.str().find("1 of 2 rows"), std::string::npos) << err.str();
}

TEST(Query, MethodsAgreeOnAnEasyRay) {
  const std::string csv = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,60,30,90\n";
  auto radiance_r = [](const std::string& out) {
    std::string line = out.substr(out.find('\n') + 1);
    std::istringstream ss(line);
    std::string f;
    for (int i = 0; i < 5; ++i) std::getline(ss, f, ',');
    return std::stod(f);
  };
  const double ref = radiance_r(run(csv, options(cli::Method::reference)));
  EXPECT_NEAR(radiance_r(run(csv, options(cli::Method::seed))), ref, 0.03 * ref);
  EXPECT_NEAR(radiance_r(run(csv, options(cli::Method::raymarch))), ref, 0.03 * ref);
}

TEST(Query, ReferenceMultipleIsMonteCarloWithStandardErrors) {
  // --method reference --scattering multiple: the Monte Carlo reference, with three more
  // columns (its standard error) after the standard ones; --samples is paths per row.
  cli::QueryOptions o = options(cli::Method::reference);
  o.multiple_scattering = true;
  o.monte_carlo_paths = 512;
  const std::string csv = "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg\n0,60,30,90\n0,180,30,0\n";
  const std::string out = run(csv, o);
  std::istringstream lines(out);
  std::string header, line, empty_row;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "altitude_m,view_zenith_deg,sun_zenith_deg,azimuth_deg,radiance_r,radiance_g,radiance_b,transmittance_r,"
            "transmittance_g,transmittance_b,radiance_stderr_r,radiance_stderr_g,radiance_stderr_b");
  std::getline(lines, line);
  std::getline(lines, empty_row);
  EXPECT_EQ(empty_row, "0,180,30,0,0,0,0,1,1,1,0,0,0");  // from the ground downward: no air
  auto fields = [](const std::string& row) {
    std::vector<std::string> f;
    std::istringstream ss(row);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  const std::vector<std::string> mc = fields(line);
  ASSERT_EQ(mc.size(), 13u) << line;
  // Against single scattering of the same row: the same transmittance (the same deterministic
  // reference), more radiance (orders >= 2 add about 30-70 % here, far above 512 paths' noise),
  // and a standard error that is positive and a few percent.
  std::string single_out = run(csv, options(cli::Method::reference));
  single_out = single_out.substr(single_out.find('\n') + 1);
  const std::vector<std::string> single = fields(single_out.substr(0, single_out.find('\n')));
  ASSERT_EQ(single.size(), 10u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(mc[7 + c], single[7 + c]);
    const double radiance = std::stod(mc[4 + c]), stderr_c = std::stod(mc[10 + c]);
    EXPECT_GT(radiance, 1.15 * std::stod(single[4 + c])) << c;
    EXPECT_GT(stderr_c, 0.0);
    EXPECT_LT(stderr_c, 0.05 * radiance);
  }
  // Fixed seed: reproducible; another seed gives other numbers.
  EXPECT_EQ(run(csv, o), out);
  o.seed = 2;
  EXPECT_NE(run(csv, o), out);
}

// `atmolut bake`: the line it prints and the manifest's times. The whole bake's time is the
// line's; the manifest gives each table its own stage's time (the optical-depth table once
// carried the whole bake's).
TEST(Bake, ManifestTimesEachStageAndTheLineTheWhole) {
  AtmosphereParams p = preset("earth");
  p.luts.transmittance_mu = 64;
  p.luts.transmittance_r = 32;
  p.luts.scattering_nu = 2;
  p.luts.scattering_mu_s = 4;
  p.luts.scattering_mu = 16;
  p.luts.scattering_r = 4;
  p.luts.irradiance_mu_s = 8;
  p.luts.irradiance_r = 4;
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "atmolut_cli_bake";
  std::filesystem::remove_all(dir);
  cli::BakeCommandOptions o;
  o.out_dir = dir.string();
  o.threads = 1;
  o.check_rays = 50;
  std::ostringstream out;
  cli::run_bake(p, o, out);
  const std::string line = out.str();
  ASSERT_EQ(line.rfind("baked " + dir.string() + " in ", 0), 0u) << line;
  const double total = std::stod(line.substr(line.find(" in ") + 4));
  EXPECT_NE(line.find("multiple scattering fast"), std::string::npos) << line;
  EXPECT_NE(line.find("transmittance error on 50 rays"), std::string::npos) << line;

  const LutSet loaded = load_lut_set(dir.string());
  const BakeRecord& rec = loaded.record();
  const double stages = rec.optical_depth_seconds + rec.single_seconds + rec.multiple_seconds + rec.irradiance_seconds;
  EXPECT_GT(rec.single_seconds, 0.0);
  EXPECT_GT(rec.multiple_seconds, 0.0);
  // The stages run one after another inside the whole (the line rounds to 10 ms).
  EXPECT_LE(stages, total + 0.005) << line;
  std::filesystem::remove_all(dir);
}
