#pragma once
// What the two suites of atmolut::exr's tests share (test_exr.cpp: ExrTest, test_in_scatter_exr.cpp:
// InScatterExrTest): small parameters and their optical-depth sets, file and error helpers, and
// the fixture with its scratch folder.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "atmolut/error.h"
#include "atmolut/exr.h"
#include "atmolut/lut_set.h"
#include "atmolut/params.h"

namespace atmolut::test {

namespace fs = std::filesystem;
using nlohmann::json;

inline AtmosphereParams small_params(const char* name) {
  AtmosphereParams p = preset(name);
  p.luts.transmittance_mu = 32;
  p.luts.transmittance_r = 16;
  return p;
}

// A set with only the optical-depth table, baked once per parameters for the whole binary; the
// in-scatter tables of the tests are made with their constructors, so that these tests do not
// depend on (or wait for) the in-scatter bakers.
inline LutSet optical_depth_set(const AtmosphereParams& p) { return LutSet(p, bake_optical_depth_lut(p)); }
inline const LutSet& earth_set() {
  static const LutSet set = optical_depth_set(small_params("earth"));
  return set;
}
inline AtmosphereParams other_params() {
  AtmosphereParams p = small_params("earth");
  p.rayleigh->density.scale_height = 8500.0;
  return p;
}

// The message of the atmolut::Error that `f` throws; a failure if it throws nothing or another type.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-atmolut exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "\"" << (text) << "\" lacks \"" << (part) << "\""

inline std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline json read_json(const fs::path& p) { return json::parse(read_bytes(p)); }
inline void write_json(const fs::path& p, const json& j) { write_bytes(p, j.dump(2)); }

inline std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path().string());
  return found;
}

inline bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

class ExrTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("atmolut_test_exr_" + std::string(info->name()) + "_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter++));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // A folder with the small earth set baked into it.
  fs::path good_set(const std::string& name = "set") {
    const fs::path d = dir_ / name;
    write_lut_set(earth_set(), d.string());
    return d;
  }
  fs::path dir_;
};

inline void expect_same_set(const LutSet& a, const LutSet& b) {
  EXPECT_EQ(a.optical_depth().mu_texels(), b.optical_depth().mu_texels());
  EXPECT_EQ(a.optical_depth().r_texels(), b.optical_depth().r_texels());
  EXPECT_EQ(a.optical_depth().channels(), b.optical_depth().channels());
  EXPECT_EQ(a.optical_depth().bottom_radius(), b.optical_depth().bottom_radius());
  EXPECT_EQ(a.optical_depth().top_radius(), b.optical_depth().top_radius());
  EXPECT_TRUE(same_bits(a.optical_depth().texels(), b.optical_depth().texels()));
  EXPECT_EQ(params_hash(a.params()), params_hash(b.params()));
  EXPECT_EQ(canonical_json(a.params()), canonical_json(b.params()));
}

inline const char* format_name_for_test(StorageFormat f) { return f == StorageFormat::float16 ? "float16" : "float32"; }

// Small in-scatter sizes, so that the tables are quick to write and every axis is distinct.
inline AtmosphereParams inscatter_params(StorageFormat format = StorageFormat::float32) {
  AtmosphereParams p = small_params("earth");
  p.luts.scattering_nu = 4;
  p.luts.scattering_mu_s = 8;
  p.luts.scattering_mu = 16;
  p.luts.scattering_r = 6;
  p.luts.irradiance_mu_s = 8;
  p.luts.irradiance_r = 4;
  p.luts.format = format;
  return p;
}

}  // namespace atmolut::test
